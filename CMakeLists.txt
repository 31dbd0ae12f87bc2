cmake_minimum_required(VERSION 3.25)
project(primer VERSION 0.1.0 DESCRIPTION "Optimal spacecraft control by Pontryagin's maximum principle" LANGUAGES CXX)

option(PRIMER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PRIMER_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(PRIMER_BUILD_APPS "Build the primer command-line tool" ON)
option(PRIMER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

if(PRIMER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/primer/version.hpp @ONLY)

add_library(primer)
add_library(primer::primer ALIAS primer)
target_compile_features(primer PUBLIC cxx_std_20)
set_target_properties(primer PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON
                                        EXPORT_NAME primer)
# GCC 12 reports false (maybe-)uninitialized positives where Odeint copies its scratch Eigen
# vectors; they are silenced (the sanitizer run covers real ones), all other warnings stay on.
target_compile_options(primer PRIVATE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> $<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>)
target_include_directories(primer PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(primer
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp Threads::Threads)
# Each area lists its own sources (src/<area>/CMakeLists.txt).
foreach(area core ode pmp solve orbit attitude transfer thrust io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    add_subdirectory(src/${area})
  endif()
endforeach()

if(PRIMER_BUILD_APPS)
  find_package(CLI11 2 REQUIRED)
  add_subdirectory(apps/primer)
endif()

if(PRIMER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PRIMER_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installation: headers, the library, and a package config for find_package(primer CONFIG).
install(DIRECTORY include/primer DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/primer/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/primer)
install(TARGETS primer EXPORT primerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT primerTargets NAMESPACE primer:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primer)
configure_package_config_file(cmake/primerConfig.cmake.in ${PROJECT_BINARY_DIR}/primerConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primer)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/primerConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/primerConfig.cmake ${PROJECT_BINARY_DIR}/primerConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primer)
