target_sources(primer PRIVATE pitch.cpp)
