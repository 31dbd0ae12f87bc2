#pragma once
// The `limited_thrust` family of problem files (seed 002, Fraeijs de Veubeke 1965; Bryson and Ho).
//
// Keys (docs/PROBLEM_FILES.md):
//   problem: limited_thrust
//   criterion: final_radius        maximise r(t_f) on a circular arrival (Bryson and Ho)
//   formulation: polar | huv       section 3 (eqs. 3.1-3.9) or section 4 (eqs. 4.1-4.7)
//   a, c                           acceleration factor and exhaust velocity (section 2)
//   initial_orbit: {apocenter, pericenter} | {energy, angular_momentum}
//   target_orbit: circular         (radius free)
//   duration: number               t_f
//   polar_angle: free
//   throttle: bang_bang | always_on
// Result fields: cost, final_radius, final_mass, burns, switch_times, pmp_checks;
// trajectory.csv with t, r, theta, u_r, u_theta, mass, thrust angle psi, Hbar_1, throttle.
#include "primer/io/report.hpp"

namespace primer::thrust {

// Solves a limited_thrust problem file. Throws primer::input_error for invalid keys or values.
io::report solve_file(const io::json& doc);

// An orbit of the unit field (mu = 1) by its apse radii.
struct apse_radii {
  double apocenter = 1.0;
  double pericenter = 1.0;
};

// Reads `key` of `doc` as {apocenter, pericenter} or {energy, angular_momentum} (bound orbits:
// energy < 0, 0 < angular_momentum^2 <= -1 / (2 energy)); throws input_error naming the nested key.
apse_radii read_orbit(const io::json& doc, const std::string& key);

}  // namespace primer::thrust
