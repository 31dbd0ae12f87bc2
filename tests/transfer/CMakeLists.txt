foreach(t lq rotating_frame closed_forms departure elliptic_linear nonlinear)
  primer_add_test(transfer_${t} test_${t}.cpp)
endforeach()
