target_sources(primer PRIVATE polar.cpp huv.cpp max_radius.cpp coast.cpp relight.cpp)
