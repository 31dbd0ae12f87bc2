foreach(t polar huv max_radius coast orbit_transfer)
  primer_add_test(thrust_${t} test_${t}.cpp)
endforeach()
