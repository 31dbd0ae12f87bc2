target_sources(primer PRIVATE integrator.cpp)
