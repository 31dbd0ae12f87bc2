#pragma once
// Power-limited transfer in orbital elements (`model: elements`): seed 000_1a232b0191bd1e3e.txt,
// sections 3.6-3.10. The linear model eq. 3.65, its boundary conditions 3.70-3.72, solved exactly
// by the LQ engine (lq.hpp), beside the seed's closed forms eq. 3.73 (controls) and 3.74 (cost).
//
// Reference: the initial orbit's plane and its line of apsides (Fig. 3.14). Frame of the controls:
// as rotating_frame.hpp (i along-track, j radially out, k = i x j = -h). Units: tau = n t with n
// the initial mean motion, tau = 0 at the initial perigee; u = A / (a0 n^2) (eq. 3.60).
// State (eq. 3.59): x1 = (a - a0)/a0, x2 = x/a0 (along-track displacement), x3 = e sin varpi,
// x4 = e cos varpi, x5 = sin i sin Omega, x6 = sin i cos Omega, with varpi = Omega + omega the
// longitude of perigee. Dynamics (eq. 3.65, zeroth order in eps0 in the thrust terms):
//     x1' = 2 u1,   x2' = -1.5 x1 + 2 sin tau x3 + 2 cos tau x4 - 2 eps0 cos tau,
//     x3' = 2 sin tau u1 - cos tau u2,   x4' = 2 cos tau u1 + sin tau u2,
//     x5' = -sin tau u3,   x6' = -cos tau u3.
// Boundary conditions: x(tau0) = (0, 0, 0, eps0, 0, 0) (eq. 3.70); at tauf = tau0 + T, x1 = lambda,
// x3 = eps0 E sin varpi_f, x4 = eps0 E cos varpi_f, x5 = i_f sin Omega_f, x6 = i_f cos Omega_f
// (eq. 3.71); x2(tauf) free, so p2 = 0 (eq. 3.72). Cost J = 1/2 int |u|^2 (eq. 3.66).
// The drift -2 eps0 cos tau enters x2 only, which no other component sees and which is free at
// tauf: the LQ problem is solved without it and it is added to x2(tau) (it cancels the free
// motion's 2 cos tau x4 = 2 eps0 cos tau, so that x2 stays 0 without thrust).
#include <cmath>

#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/lq.hpp"

namespace primer::transfer {

// Eq. 3.65 without its drift term: x' = A(tau) x + B(tau) u.
struct element_linear_model {
  static constexpr int state_dim = 6;
  static constexpr int control_dim = 3;

  [[nodiscard]] matrix<6, 6> a(double tau) const {
    matrix<6, 6> m = matrix<6, 6>::Zero();
    m(1, 0) = -1.5;
    m(1, 2) = 2.0 * std::sin(tau);
    m(1, 3) = 2.0 * std::cos(tau);
    return m;
  }
  [[nodiscard]] matrix<6, 3> b(double tau) const {
    const double s = std::sin(tau), c = std::cos(tau);
    matrix<6, 3> m = matrix<6, 3>::Zero();
    m(0, 0) = 2.0;
    m(2, 0) = 2.0 * s;
    m(2, 1) = -c;
    m(3, 0) = 2.0 * c;
    m(3, 1) = s;
    m(4, 2) = -s;
    m(5, 2) = -c;
    return m;
  }
  // Phi(t, s): x1, x3..x6 are constant without thrust; x2 integrates them.
  [[nodiscard]] matrix<6, 6> transition(double t, double s) const {
    matrix<6, 6> m = matrix<6, 6>::Identity();
    m(1, 0) = -1.5 * (t - s);
    m(1, 2) = -2.0 * (std::cos(t) - std::cos(s));
    m(1, 3) = 2.0 * (std::sin(t) - std::sin(s));
    return m;
  }
};

// One transfer of sections 3.6-3.10 in the seed's parameters.
struct element_problem {
  double lambda = 0.0;           // (a_f - a0) / a0, > -1
  double eps0 = 0.0;             // initial eccentricity, in [0, 1)
  double E = 1.0;                // eccentricity ratio e_f / eps0, >= 0 with eps0 E < 1
  double omega_f = 0.0;          // target longitude of perigee varpi_f, from the initial perigee
  double i_f = 0.0;              // target inclination to the initial plane
  double Omega_f = 0.0;          // target ascending node, from the initial perigee
  double T = 3.141592653589793;  // transfer time in tau, > 0
  double tau0 = 0.0;             // departure: mean anomaly on the initial orbit

  // Throws primer::input_error naming the field, its allowed range and the value.
  void validate() const;
};

// Eqs. 3.70-3.72 as an LQ problem: rows x1, x3, x4, x5, x6 fixed at tauf, x2 free.
lq_problem<6> element_lq_problem(const element_problem& pb);

struct osculating_elements {
  double a_ratio = 0.0;  // (a - a0) / a0
  double e = 0.0;        // eccentricity
  double varpi = 0.0;    // longitude of perigee (atan2(x3, x4); 0 when e = 0)
  double i = 0.0;        // inclination (asin of |(x5, x6)|)
  double Omega = 0.0;    // node (atan2(x5, x6); 0 when i = 0)
};

struct element_solution {
  solve::summary summary;
  double cost = 0.0;               // J (eq. 3.66)
  double cost_in_plane = 0.0;      // from u1, u2 (x1, x3, x4)
  double cost_out_of_plane = 0.0;  // from u3 (x5, x6)
  double eps0 = 0.0;
  lq_solution<6, 3> lq;

  // u = (u1, u2, u3) and x = (x1..x6) at tau in [tau0, tauf] (x2 with the drift of eq. 3.65).
  [[nodiscard]] matrix<3> control(double tau) const;
  [[nodiscard]] matrix<6> state(double tau) const;
  [[nodiscard]] osculating_elements elements(double tau) const;  // from state(tau), eq. 3.59
};

// The exact LQ solution of eq. 3.65 with eqs. 3.70-3.72.
element_solution solve_elements(const element_problem& pb, const lq_options& opt = {});

// Eq. 3.73: the closed-form optimal controls at tau (with the term in eps0 E sin varpi_f of u1
// that the OCR copy lost, docs/SEEDS.md).
matrix<3> element_control_closed_form(const element_problem& pb, double tau);

// Eq. 3.74 (elements_cost of closed_forms.hpp) for the problem.
double element_cost_closed_form(const element_problem& pb);

}  // namespace primer::transfer
