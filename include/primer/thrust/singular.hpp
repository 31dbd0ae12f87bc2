#pragma once
// Intermediate-thrust (singular) arcs by Lawden's relations, in the psi-state variables of seed
// 002 section 6 (thrust/psi_state.hpp), and a test whether a computed extremal contains one.
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), eqs. (6.9)-(6.14):
//   (6.9)  H1 = 0 on [t1, t2] (chattering condition); then mu lambda_mu and lambda are constant;
//   (6.10) lambda = 1 (the scale of the multipliers);
//   (6.11) lambda_r sin psi + (lambda_theta + lambda_psi) cos psi / r = 0;
//   (6.12) sin^2 psi (1 - 3 sin^2 psi) = r (lambda_theta + lambda_psi)^2;
//   (6.13) sin psi (sin psi + r^2 H) = r lambda_psi (lambda_theta + lambda_psi);
//   (6.14) tan psi (3 - 5 sin^2 psi) u_lambda + 4 lambda_theta + (3 + 5 sin^2 psi) lambda_psi = 0;
//   the next derivative gives the thrust level a xi mu; the time-only case lambda_theta = 0 gives
//   3 sin^3 psi = -r^2 H (seed, end of section 6). Each relation re-derived in docs/SEEDS.md.
// With sigma = lambda_theta + lambda_psi, (6.12) gives r = sin^2 psi (1 - 3 sin^2 psi) / sigma^2
// (so |sin psi| < 1/sqrt 3 on any singular arc) and (6.13) then the quartic
//   P(sigma) = 3 s^2 sigma^4 + lambda_theta (1 - 3 s^2) sigma^3 + H s^3 (1 - 3 s^2)^2 = 0,
// s = sin psi: sigma, lambda_psi, r, u_lambda (6.14), lambda_r (6.11) are algebraic in psi for
// given isoperimetric constants (lambda_theta, H). The thrust level T = a xi mu makes d/dt (6.14)
// vanish along the simplified equations of section 6:
//   u_lambda' = -lambda_psi sigma / (r sin psi) - sin psi / r^2 + T,
//   psi' = sigma / (r sin psi) + (u_lambda cos psi + lambda_psi sin psi) / r,
//   lambda_psi' = u_lambda sigma / (r sin psi) + cos psi / r^2.
// t, theta and ln(1 / mu) follow by quadratures in psi: dt = dpsi / psi', dtheta = (u_theta / r)
// dt, d ln(1 / mu) = -(T / c) dt; here integrated together with sigma (dsigma/dpsi = -P_psi /
// P_sigma, polished by Newton at every output) by the project's RKF78.
#include <string>
#include <vector>

#include "primer/solve/summary.hpp"
#include "primer/thrust/psi_state.hpp"

namespace primer::thrust {

// The residual of the quartic P(sigma) above.
double lawden_quartic(double lambda_theta, double H, double psi, double sigma);

// A point of a singular arc: the psi-state variables with lambda = 1, and the thrust needed.
struct lawden_point {
  double psi = 0.0;
  double sigma = 0.0;       // lambda_theta + lambda_psi
  double r = 0.0;           // (6.12)
  double lambda_psi = 0.0;  // sigma - lambda_theta
  double u_lambda = 0.0;    // (6.14)
  double lambda_r = 0.0;    // (6.11)
  double thrust = 0.0;      // T = a xi mu, from d/dt (6.14) = 0
  double psi_dot = 0.0;     // dpsi/dt on the arc
};
// The point for a root sigma of the quartic at psi (sigma is not checked: see lawden_quartic).
lawden_point lawden_point_at(double lambda_theta, double psi, double sigma);

// The thrust level T = a xi mu that keeps (6.14) on the arc at (r, psi, u_lambda, lambda_psi).
double singular_thrust(double lambda_theta, double r, double psi, double u_lambda,
                       double lambda_psi);

struct singular_arc_problem {
  rocket engine;              // a (admissibility: 0 <= xi <= 1) and c (mass flow)
  double lambda_theta = 0.0;  // isoperimetric constant of the polar angle (-Lawden's A)
  double H = 0.0;             // isoperimetric constant of the duration (-Lawden's C)
  double psi0 = 0.3;          // thrust angle at the start of the arc, |sin psi0| < 1/sqrt 3
  double psi1 = 0.4;          // thrust angle at the end of the arc (either side of psi0)
  double sigma_guess = 1.0;   // picks the branch: the root of P nearest (by Newton) at psi0
  double t0 = 0.0, theta0 = 0.0, mu0 = 1.0;  // time, polar angle, mu = M* / M at psi0
  int samples = 64;                          // output points, >= 2
  // Throws primer::input_error naming the field, the allowed range and the value.
  void validate() const;
};

struct singular_arc_sample {
  double t = 0.0, theta = 0.0, mu = 0.0;
  lawden_point point;
  double xi = 0.0;  // T / (a mu): the throttle the arc needs
};

struct singular_arc {
  solve::status status = solve::status::not_converged;
  std::string reason;
  std::vector<singular_arc_sample> samples;  // psi0 -> psi1
  bool admissible = false;                   // 0 <= xi <= 1 at every sample
  double max_quartic_residual = 0.0;
  double max_6_13_residual = 0.0;  // (6.13) re-evaluated with the given H (a check of the solve)
};

// Constructs the arc by the algebraic relations and quadratures. Numerical failure (no root near
// sigma_guess, the branch leaving |sin psi| < 1/sqrt 3, psi' = 0) is a status with a reason.
singular_arc construct_singular_arc(const singular_arc_problem& problem);

// The psi-state point of a sample (lambda = 1, lambda_mu = -c / mu so that H1 = 0, H given).
psi_state_point psi_state_of(const singular_arc_sample& s, double lambda_theta, double H, double c);

// Whether a computed extremal contains an intermediate-thrust arc: maximal runs of at least
// `min_run` consecutive samples where |Hbar_1| / lambda <= tolerance and Lawden's (6.11)-(6.14)
// hold to `tolerance` (multipliers scaled by 1 / lambda, (6.10)); the samples are polar points in
// time order with their H.
struct singular_arc_report {
  double t_begin = 0.0, t_end = 0.0;
  int samples = 0;
  double max_switching = 0.0;  // max |Hbar_1| / lambda over the run
  double max_relation = 0.0;   // max residual of (6.11)-(6.14) over the run
};
std::vector<singular_arc_report> find_singular_arcs(const std::vector<polar_point>& samples,
                                                    double c, double tolerance = 1e-6,
                                                    int min_run = 3);

// Residuals of (6.11), (6.12), (6.13), (6.14) at a psi-state point scaled to lambda = 1.
Eigen::Vector4d lawden_residuals(const psi_state_point& q);

}  // namespace primer::thrust
