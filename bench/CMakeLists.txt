find_package(benchmark REQUIRED)
# One benchmark program per file bench/bench_<area>.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE primer::primer benchmark::benchmark benchmark::benchmark_main)
endforeach()
# The roll/yaw benchmark times the tests' independent LP (GLPK) beside the exact solvers.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
target_include_directories(bench_roll_yaw PRIVATE ${PROJECT_SOURCE_DIR}/tests ${GLPK_INCLUDE_DIR})
target_link_libraries(bench_roll_yaw PRIVATE ${GLPK_LIBRARY})
