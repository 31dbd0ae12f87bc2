target_sources(primer PRIVATE error.cpp)
