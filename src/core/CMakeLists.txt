target_sources(primer PRIVATE error.cpp run.cpp)
