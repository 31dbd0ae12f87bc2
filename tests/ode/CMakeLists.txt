primer_add_test(ode_integrator test_integrator.cpp)
primer_add_test(ode_variational test_variational.cpp)
primer_add_test(ode_hybrid test_hybrid.cpp)
primer_add_test(ode_series test_series.cpp)
