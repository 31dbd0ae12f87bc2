target_sources(primer PRIVATE nonlinear.cpp continuation.cpp summary.cpp)
