find_package(GTest 1.10 REQUIRED)
include(GoogleTest)

# primer_add_test(<name> <sources>...): one GoogleTest executable, its cases registered with CTest.
function(primer_add_test name)
  add_executable(test_${name} ${ARGN})
  target_link_libraries(test_${name} PRIVATE primer::primer GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_options(test_${name} PRIVATE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> $<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>)
  target_compile_definitions(test_${name} PRIVATE PRIMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
                       PROPERTIES TIMEOUT 600)
endfunction()

foreach(area ode pmp solve orbit attitude transfer thrust io cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# find_package(primer CONFIG) from an installed tree: install into the build tree, then configure,
# build and run the tiny consumer project in tests/consumer against it.
if(NOT PRIMER_SANITIZE)
  set(consumer_prefix ${PROJECT_BINARY_DIR}/consumer-install)
  add_test(NAME consumer_install
           COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${consumer_prefix})
  add_test(NAME consumer_configure
           COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -B ${PROJECT_BINARY_DIR}/consumer-build -DCMAKE_PREFIX_PATH=${consumer_prefix}
                   -DCMAKE_BUILD_TYPE=Release)
  add_test(NAME consumer_build COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}/consumer-build)
  add_test(NAME consumer_run COMMAND ${PROJECT_BINARY_DIR}/consumer-build/primer_consumer)
  set_tests_properties(consumer_install PROPERTIES FIXTURES_SETUP consumer_installed)
  set_tests_properties(consumer_configure PROPERTIES FIXTURES_REQUIRED consumer_installed
                                                     FIXTURES_SETUP consumer_configured)
  set_tests_properties(consumer_build PROPERTIES FIXTURES_REQUIRED consumer_configured
                                                 FIXTURES_SETUP consumer_built TIMEOUT 600)
  set_tests_properties(consumer_run PROPERTIES FIXTURES_REQUIRED consumer_built
                                               PASS_REGULAR_EXPRESSION "consumer ok")
endif()
