target_sources(primer PRIVATE rotating_frame.cpp departure.cpp closed_forms.cpp seed_expansion.cpp element_model.cpp)
