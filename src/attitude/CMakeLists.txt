target_sources(primer PRIVATE pitch.cpp problem_file.cpp)
