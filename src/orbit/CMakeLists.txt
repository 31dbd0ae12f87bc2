target_sources(primer PRIVATE kepler.cpp elements.cpp propagate.cpp)
