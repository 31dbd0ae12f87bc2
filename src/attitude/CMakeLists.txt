target_sources(primer PRIVATE pitch.cpp roll_yaw.cpp wheels_pitch.cpp problem_file.cpp)
