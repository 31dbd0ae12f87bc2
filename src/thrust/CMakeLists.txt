target_sources(primer PRIVATE polar.cpp max_radius.cpp coast.cpp)
