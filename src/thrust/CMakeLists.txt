target_sources(primer PRIVATE polar.cpp huv.cpp max_radius.cpp coast.cpp problem_file.cpp orbit_transfer.cpp
                              psi_state.cpp orbital_linear.cpp steering.cpp singular.cpp relight.cpp
                              coast_jump.cpp formulation_shooting.cpp)
