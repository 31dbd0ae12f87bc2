target_sources(primer PRIVATE rotating_frame.cpp departure.cpp closed_forms.cpp problem_file.cpp elliptic_linear.cpp
                              nonlinear.cpp bodies.cpp seed_expansion.cpp element_model.cpp)
