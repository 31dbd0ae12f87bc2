foreach(t polar huv max_radius coast relight)
  primer_add_test(thrust_${t} test_${t}.cpp)
endforeach()
