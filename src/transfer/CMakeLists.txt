target_sources(primer PRIVATE rotating_frame.cpp departure.cpp closed_forms.cpp nonlinear.cpp bodies.cpp)
