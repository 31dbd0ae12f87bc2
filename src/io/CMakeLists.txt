target_sources(primer PRIVATE problem_file.cpp report.cpp map.cpp)
