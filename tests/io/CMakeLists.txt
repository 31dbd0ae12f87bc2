primer_add_test(io_problem_file test_problem_file.cpp)
primer_add_test(io_report test_report.cpp)
primer_add_test(io_map test_map.cpp)
