#pragma once
// The `power_limited` family of problem files (seed 000, chapter 3): minimum J = 1/2 int |u|^2
// between neighbouring orbits in a prescribed time T from the departure tau0.
//
// Keys (docs/PROBLEM_FILES.md):
//   problem: power_limited
//   model: rotating_frame          eqs. 3.11-3.12 with the terminal conditions 3.40-3.42
//          (or elements, elliptic_linear, nonlinear: docs/PROBLEM_FILES.md)
//   expansion: exact               the exact LQ solution of those equations (no series in eps)
//   T: number > 0                  transfer time in tau = n t of the initial orbit
//   tau0: number | optimal         departure (mean anomaly of O); optimal: global minimum of J
//   lambda, eps0, E, omega_f, i_f, Omega_f   the target (section 3.4, Fig. 3.2)
//   target: orbit                  arrival anywhere on the target orbit (Delta-theta free, eq. 3.43)
// Result fields: cost (J), tau0, delta_theta, cost_in_plane, cost_out_of_plane, pmp_checks,
// departure (with tau0: optimal), seed_closed_forms (where the seed has one for the case);
// trajectory.csv with tau, x1..x6, u1..u3.
#include "primer/io/report.hpp"

namespace primer::transfer {

// Solves a power_limited problem file. Throws primer::input_error for invalid keys or values.
io::report solve_file(const io::json& doc);

}  // namespace primer::transfer
