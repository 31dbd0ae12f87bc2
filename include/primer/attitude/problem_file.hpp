#pragma once
// The `attitude` family of problem files.
//
// Keys (docs/PROBLEM_FILES.md):
//   problem: attitude
//   actuator: jets            reaction jets (section 1.4)
//   axes: pitch               the pitch axis, eq. (1.10)
//   criterion: time | fuel    eq. (1.15) / eq. (1.26)
//   x0: [x5, x6]              initial pitch angle and rate (normalised, eq. 1.8)
//   T: number                 prescribed settling time (criterion fuel only), > 0
//   method: closed_form | shooting   (default closed_form)
// Result fields: cost, settling_time, fuel, switch_times, mode (Table 1.1 / 1.3), arcs,
// min_settling_time; trajectory.csv with tau, x5, x6, u3.
#include "primer/io/report.hpp"

namespace primer::attitude {

// Solves an attitude problem file. Throws primer::input_error for invalid keys or values.
io::report solve_file(const io::json& doc);

// The attitude section of `primer demo`: rows of (problem, method, x0, T, status, cost, detail).
std::vector<std::vector<std::string>> demo_rows();

}  // namespace primer::attitude
