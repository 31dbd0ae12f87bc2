target_sources(primer PRIVATE pitch.cpp roll_yaw.cpp wheels_pitch.cpp wheels_roll_yaw.cpp nonlinear.cpp elliptic.cpp wheels_nonlinear.cpp
                              problem_file.cpp)
