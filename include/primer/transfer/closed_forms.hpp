#pragma once
// Closed forms printed in seed 000_1a232b0191bd1e3e.txt, chapter 3, as named functions with their
// equation numbers: the references the exact LQ solutions are tested against.
// Units as in transfer/rotating_frame.hpp: tau = n t, tau = 0 at the initial perigee, J
// dimensionless (J_SI = mu^(3/2) a0^(-5/2) J, eq. 3.79).
#include <optional>

namespace primer::transfer {

// Eq. 3.75 (= J^0 of eq. 3.76, Gobetz's circle-to-circle cost): coplanar transfer between circles
// of radii l and l (1 + lambda) in time T, arrival angle free,
//   J = lambda^2 (5T + 3 sin T) / (8 [5T^2 + 3T sin T - 32 sin^2(T/2)]).
double circle_in_plane_cost(double lambda, double T);

// Eq. 3.56: J3^0, the out-of-plane cost between circles inclined by alpha with the line of
// intersection at phi1,
//   J3 = alpha^2 (T - sin T cos[2 (phi1 - tau0) - T]) / (T^2 - sin^2 T).
double circle_out_of_plane_cost(double alpha, double phi1, double tau0, double T);

// Eq. 3.74: the orbital-element theory's cost (sections 3.6-3.9), second order in lambda, eps0,
// i_f. The OCR prints cos(2 tau0 + T - 2 omega_f) in the i_f^2 term; by eq. 3.56 and the footnote
// of section 3.10b (phi1 <-> Omega_f) it is Omega_f, used here.
struct elements_cost_parameters {
  double lambda = 0.0;   // (a_f - a0) / a0
  double eps0 = 0.0;     // initial eccentricity
  double E = 1.0;        // eccentricity ratio e_f / e0
  double omega_f = 0.0;  // target longitude of perigee (from the initial perigee)
  double i_f = 0.0;      // target inclination
  double Omega_f = 0.0;  // target node (from the initial perigee)
  double tau0 = 0.0;
  double T = 3.141592653589793;
};
double elements_cost(const elements_cost_parameters& p);

// Eq. 3.50: the optimal departure for aligned apse lines (psi = 0, E = 1), reduced to [0, 2 pi):
// tau0 = -T/2 + (n - 1) pi for 2 (n - 1) pi < T < 2 n pi; none when T = 2 n pi (J independent of
// tau0 to first order in eps).
std::optional<double> departure_rule_aligned(double T);

// Eq. 3.54: opposite apse lines (psi = pi, E = 1): tau0 = -T/2 + n pi; none when T = 2 n pi.
std::optional<double> departure_rule_opposite(double T);

}  // namespace primer::transfer
