primer_add_test(orbit_kepler test_kepler.cpp)
primer_add_test(orbit_elements test_elements.cpp)
primer_add_test(orbit_propagate test_propagate.cpp)
