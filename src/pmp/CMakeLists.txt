target_sources(primer PRIVATE control_law.cpp)
