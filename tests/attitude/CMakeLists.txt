primer_add_test(attitude_pitch test_pitch.cpp)
# The linear-programming cross-check (tests/support/lp.hpp) uses GLPK.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
target_include_directories(test_attitude_pitch PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(test_attitude_pitch PRIVATE ${GLPK_LIBRARY})
