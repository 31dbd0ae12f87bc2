find_package(benchmark REQUIRED)
# One benchmark program per file bench/bench_<area>.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE primer::primer benchmark::benchmark benchmark::benchmark_main)
endforeach()
