target_sources(primer PRIVATE error.cpp run.cpp)

# The orbit-transfer example files, built into the library so that `primer demo` solves each of
# them wherever it runs (src/core/examples.cpp.in).
file(GLOB primer_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/transfer/*.yaml
                                            ${PROJECT_SOURCE_DIR}/examples/thrust/*.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${primer_examples})
set(PRIMER_EXAMPLES "")
foreach(f ${primer_examples})
  file(READ ${f} text)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
  string(APPEND PRIMER_EXAMPLES "      {\"${rel}\", R\"primer_yaml(${text})primer_yaml\"},\n")
endforeach()
configure_file(examples.cpp.in ${PROJECT_BINARY_DIR}/src/core/examples.cpp @ONLY)
target_sources(primer PRIVATE ${PROJECT_BINARY_DIR}/src/core/examples.cpp)
