# The linear-programming cross-check (tests/support/lp.hpp) uses GLPK.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
foreach(t pitch roll_yaw wheels_pitch wheels_roll_yaw nonlinear elliptic wheels_nonlinear wheels_energy_loop)
  primer_add_test(attitude_${t} test_${t}.cpp)
  target_include_directories(test_attitude_${t} PRIVATE ${GLPK_INCLUDE_DIR})
  target_link_libraries(test_attitude_${t} PRIVATE ${GLPK_LIBRARY})
endforeach()
