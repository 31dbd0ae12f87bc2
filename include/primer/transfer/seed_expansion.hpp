#pragma once
// The seed's small-parameter solution of the rotating-frame transfer (`expansion: seed`): seed
// 000_1a232b0191bd1e3e.txt, sections 3.3-3.4 with Appendix III. The exact LQ answer of the same
// equations is transfer/rotating_frame.hpp (`expansion: exact`); this is its first order in eps.
//
// Frame, units, time origin and the problem's parameters are those of rotating_frame.hpp
// (tau = n t, tau = 0 at the initial perigee, lengths in l, x(tau0) = 0, target eqs. 3.41-3.42).
//
// Method (eqs. 3.25-3.39): the state and costate are expanded as x = x^0 + eps x^1, p = p^0 + eps
// p^1 (eqs. 3.25, 3.33). Each order is a constant-coefficient system (eqs. 3.26-3.29, 3.34-3.37)
// whose general solution is a combination of the seed's basis functions:
//     z^0 = sum_j c_j^0 Z_j^0(tau),   z^1 = sum_j [c_j^1 Z_j^0(tau) + c_j^0 Z_j^1(tau)]
// (eqs. 3.38-3.39), z = (x1..x4, p1..p4) with j = 1..8 in the plane and z = (x5, x6, p5, p6) with
// j = 9..12 out of it. The x rows of Z^0, Z^1 are Appendix III's X^0(i,j), X^1(i,j); the p rows
// are eq. 3.31 (p2, p4, p6; p1, p3, p5 follow from eqs. 3.26-3.29, docs/SEEDS.md). The basis
// functions take the absolute tau (the eps-terms of eq. 3.11 are tied to the perigee). The 26
// unknowns c_j^0, c_j^1 (j = 1..12), Delta-theta^0, Delta-theta^1 solve the 26 linear equations
// of section 3.4: eq. 3.40 at orders 0 and 1 (12), eqs. 3.41-3.42 at tauf expanded to orders 0
// and 1 (12), and the transversality condition eq. 3.44 (2). Controls: u = p^0 + eps p^1 (eq.
// 3.30, with u1 = p2, u2 = p4, u3 = p6 of eq. 3.24); cost J = J^0 + eps J^1 (eq. 3.32), with
//     J^0 = 1/2 int |u^0|^2,   J^1 = int u^0 . u^1,
// integrated by Gauss-Legendre quadrature (exact to rounding for these trigonometric polynomials).
//
// Accuracy: J^0 is the exact cost at eps = 0 (the circle-to-circle transfer) and J^1 = dJ/deps at
// eps = 0, so J^0 + eps J^1 differs from the exact J of eqs. 3.11-3.12 by O(eps^2), and so do the
// controls; the first-order state meets eq. 3.41 only to O(eps^2) (`truncation_miss`).
#include <Eigen/Dense>

#include "primer/solve/summary.hpp"
#include "primer/transfer/rotating_frame.hpp"

namespace primer::transfer {

// The basis functions at tau: column j - 1 is function j.
struct seed_basis {
  Eigen::Matrix<double, 8, 8> in_plane0;      // Z^0_j, j = 1..8: rows x1..x4, p1..p4
  Eigen::Matrix<double, 8, 8> in_plane1;      // Z^1_j
  Eigen::Matrix<double, 4, 4> out_of_plane0;  // Z^0_j, j = 9..12: rows x5, x6, p5, p6
  Eigen::Matrix<double, 4, 4> out_of_plane1;  // Z^1_j
};

// Appendix III (x rows) and eq. 3.31 (p rows) at tau.
seed_basis seed_basis_at(double tau);

// The 26 linear equations of section 3.4 for a problem: M z = b with
//   z = (c_1^0..c_8^0, Delta-theta^0, c_1^1..c_8^1, Delta-theta^1, c_9^0..c_12^0, c_9^1..c_12^1).
// Rows: in-plane order 0 (eq. 3.40 at tau0, 3.41 at tauf, 3.44 first line), order 1 (the same,
// 3.44 second line), then out-of-plane order 0 and order 1 (eqs. 3.40, 3.42).
struct seed_linear_system {
  Eigen::Matrix<double, 26, 26> lhs;  // M
  Eigen::Matrix<double, 26, 1> rhs;   // b
};
seed_linear_system seed_equations(const rotating_frame_problem& pb);

struct seed_expansion_solution {
  solve::summary summary;
  double eps = 0.0;
  double tau0 = 0.0, tauf = 0.0;
  double J0 = 0.0;           // eq. 3.32: J^0
  double J1 = 0.0;           // eq. 3.32: J^1
  double cost = 0.0;         // J = J^0 + eps J^1
  double J0_in_plane = 0.0;  // from u1, u2
  double J1_in_plane = 0.0;
  double J0_out_of_plane = 0.0;  // J3^0 (eq. 3.55)
  double J1_out_of_plane = 0.0;  // J3^1
  double delta_theta0 = 0.0, delta_theta1 = 0.0;
  double delta_theta = 0.0;             // Delta-theta^0 + eps Delta-theta^1
  Eigen::Matrix<double, 12, 1> c0, c1;  // c_j^0, c_j^1 at index j - 1
  double linear_residual = 0.0;         // |M z - b| / (|M| |z| + |b|) of the 26 equations
  double condition = 0.0;               // reciprocal-condition estimate of M, inverted
  double truncation_miss = 0.0;  // |x^0 + eps x^1 - eq. 3.41-3.42 at Delta-theta| at tauf: O(eps^2)

  // u^0, u^1 and u = u^0 + eps u^1 (eq. 3.30) at tau: (u1, u2, u3).
  [[nodiscard]] matrix<3> control0(double tau) const;
  [[nodiscard]] matrix<3> control1(double tau) const;
  [[nodiscard]] matrix<3> control(double tau) const;
  // x^0, x^1 and x = x^0 + eps x^1 (eqs. 3.38-3.39) at tau: (x1..x6).
  [[nodiscard]] matrix<6> state0(double tau) const;
  [[nodiscard]] matrix<6> state1(double tau) const;
  [[nodiscard]] matrix<6> state(double tau) const;
};

// The seed's first-order solution of a transfer; pb.validate() first (throws input_error). A
// singular system (it is not for T > 0) is reported infeasible with J = +inf.
seed_expansion_solution solve_seed_expansion(const rotating_frame_problem& pb);

}  // namespace primer::transfer
