#pragma once
// The `limited_thrust` family of problem files (seed 002, Fraeijs de Veubeke 1965; Bryson and Ho).
//
// Keys (docs/PROBLEM_FILES.md):
//   problem: limited_thrust
//   criterion: fuel | final_radius  minimum propellant between orbits (orbit_transfer.hpp), or
//                                   maximum r(t_f) on a circular arrival (Bryson and Ho)
//   formulation: polar | huv       section 3 (eqs. 3.1-3.9) or section 4 (eqs. 4.1-4.7; final_radius)
//   a, c                           acceleration factor and exhaust velocity (section 2)
//   initial_orbit: {apocenter, pericenter} | {energy, angular_momentum}
//   initial_state: {r, theta, u_r, u_theta}   (fuel: a fixed departure point instead)
//   target_orbit: {...} | circular (final_radius: radius free)
//   duration: free | number        (final_radius: a number)
//   polar_angle: free | number     (final_radius: free)
//   throttle: bang_bang | always_on
// Result fields: cost, final_radius, final_mass, burns, switch_times, pmp_checks;
// trajectory.csv with t, r, theta, u_r, u_theta, mass, thrust angle psi, Hbar_1, throttle.
#include "primer/io/report.hpp"
#include "primer/thrust/orbit_transfer.hpp"

namespace primer::thrust {

// Solves a limited_thrust problem file. Throws primer::input_error for invalid keys or values.
io::report solve_file(const io::json& doc);

// Reads `key` of `doc` as {apocenter, pericenter} or {energy, angular_momentum}, validated by
// orbit_spec::validate; throws input_error naming the nested key.
orbit_spec read_orbit(const io::json& doc, const std::string& key);

}  // namespace primer::thrust
