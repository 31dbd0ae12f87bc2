target_sources(primer PRIVATE pitch.cpp roll_yaw.cpp wheels_roll_yaw.cpp problem_file.cpp)
