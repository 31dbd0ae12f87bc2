foreach(t polar huv max_radius max_radius_fast coast coast_jump orbit_transfer psi_state orbital_linear steering singular relight formulation_shooting)
  primer_add_test(thrust_${t} test_${t}.cpp)
endforeach()
