foreach(t lq rotating_frame closed_forms departure elliptic_linear nonlinear seed_expansion element_model)
  primer_add_test(transfer_${t} test_${t}.cpp)
endforeach()
