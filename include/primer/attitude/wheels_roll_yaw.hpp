#pragma once
// Reaction-wheel control of the coupled roll and yaw axes of a satellite in a circular orbit.
//
// Seed 000_1a232b0191bd1e3e.txt, eq. (2.4), normalised by eq. (2.6) (tau = t / t_m, c = t_m Omega,
// k = t_m K_t / (K_s I_w R_a), u_i = V_i / V_0):
//     x1' = x2,   x2' = -k x2 + k c x3 + c x4 + k b1 + u1,
//     x3' = x4,   x4' = -k c x1 - c x2 - k x4 + k b2 + u2,        |u1|, |u2| <= 1,
// x1 = roll psi, x3 = yaw theta, x2, x4 their rates; b1 = x2^0 - c x3^0, b2 = x4^0 + c x1^0
// (eq. 2.7) are the initial body rates, fixed by x0 for the whole manoeuvre. Target: the origin.
//
// With z = x1 + i x3, w = x2 + i x4, U = u1 + i u2, b = b1 + i b2 the model is the complex system
//     z' = w,   w' = -(k + i c) w - i k c z + k b + U,
// whose matrix M = [[0, 1], [-i k c, -(k + i c)]] has the eigenvalues -k and -i c. The exact flow
// over an arc of constant U is f(M) applied to (z, w) with f(M) = f(-k) I + f[-k, -ic] (M + k I)
// (Lagrange-Sylvester, divided differences evaluated without cancellation), for f = exp(. t) and
// for f = (exp(. t) - 1) / . (the integral of the constant input). The wheel speeds are
// y1 = x2 - c x3 - b1, y2 = x4 + c x1 - b2, which obey y_i' = -k y_i + u_i.
//
// Time-optimal (section 2.3b): u = sgn(p2, p4) (eq. 2.11), p from eq. (2.9); at most three
// switches, the twelve modes of Table 1.2 (attitude::time_optimal_modes of roll_yaw.hpp).
// Seed model: Appendix II.1, eqs. (II.1)-(II.7), first order in c; Appendix II.2, Table II.1.
//
// Minimum energy (section 2.4b), prescribed T: the motor input energy of eqs. (2.20), (2.1)-(2.3),
// (2.6) for any initial state,
//     E = int u1 (u1 - k y1) + u2 (u2 - k y2) dtau,   y = (x2 - c x3 - b1, x4 + c x1 - b2),
// in units of V_0^2 t_m / R_a, where y = -t_m I_w J / A is the wheel speed J of eq. (2.3)
// normalised (t_m omega_1 = x2 - c x3 by eq. 1.4, so J / (K_s V_0) = -k y by eq. 2.6). For b = 0 (eq. 2.18, the seed's case) this is eq. (2.21) as printed. With
// y(0) = 0 and y(T) = -b, E = int |y'|^2 dtau + (k / 2) |b|^2 >= k |b|^2 / 2 (the wheels' final
// kinetic energy): a convex problem, so the PMP extremal is the global optimum. The maximum
// principle (eqs. 2.22, 2.24-2.26) gives u_i = sat(q_i), q = ((p2, p4) + k y) / 2.
// Reachable in some T only if |k b_i| < 1 (|y_i| < 1/k under |u_i| <= 1).
// Seed model (k = 1, b = 0): eqs. (2.37)-(2.42), nonsaturating only, first order in c.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/attitude/roll_yaw.hpp"
#include "primer/solve/summary.hpp"

namespace primer::attitude {

// The roll/yaw wheel dynamics of eq. (2.4): a control-affine problem for the PMP engine (drift,
// input templated on the scalar) and its exact arc flow for solve/arcs.hpp (flow, rate, input,
// propagate).
struct roll_yaw_wheels {
  static constexpr int state_dim = 4;
  static constexpr int control_dim = 2;
  static constexpr int n = 4;
  static constexpr int m = 2;
  double k = 1.0;  // motor damping t_m K_t / (K_s I_w R_a) (eq. 2.6)
  double c = 0.1;  // normalised orbital rate t_m Omega (eq. 2.6)
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // initial body rates (b1, b2) of eq. (2.7)

  template <class S>
  Eigen::Matrix<S, 4, 1> drift(const S&, const Eigen::Matrix<S, 4, 1>& x) const {
    return {x(1), -k * x(1) + k * c * x(2) + c * x(3) + k * b(0), x(3),
            -k * c * x(0) - c * x(1) - k * x(3) + k * b(1)};
  }
  template <class S>
  Eigen::Matrix<S, 4, 2> input(const S&, const Eigen::Matrix<S, 4, 1>&) const {
    Eigen::Matrix<S, 4, 2> g = Eigen::Matrix<S, 4, 2>::Zero();
    g(1, 0) = S(1.0);
    g(3, 1) = S(1.0);
    return g;
  }
  Eigen::Matrix<double, 4, 2> input() const { return input(0.0, Eigen::Vector4d::Zero().eval()); }
  Eigen::Matrix4d system_matrix() const;  // A of x' = A x + B u + d
  Eigen::Vector4d rate(const Eigen::Vector4d& x, const Eigen::Vector2d& u) const;
  // Exact state after tau (either sign) under constant u, including the drift k b.
  Eigen::Vector4d flow(double tau, const Eigen::Vector4d& x, const Eigen::Vector2d& u) const;
  // exp(A tau) v (no drift, no input): carries variations and costates.
  Eigen::Vector4d propagate(double tau, const Eigen::Vector4d& v) const;
};

// Eq. (2.7): the (b1, b2) that x0 fixes.
Eigen::Vector2d wheels_initial_rates(const Eigen::Vector4d& x0, double c);

// ---- Time-optimal (section 2.3b, Appendix II) ----

// Time-optimal control to the origin. model exact: switching-time Newton on the exact flow,
// carried by continuation in k from the reaction-jet solution (k = 0, roll_yaw_time_optimal),
// certified by the maximum principle (solve::certify_arcs); the twelve modes of Table 1.2 and then
// the generic engine are the fallbacks. model seed: eqs. (II.1)-(II.7) (first order in c) solved
// for tau1..tau4 in the exact solution's mode; terminal_miss is then the exact-model miss.
// rates: the body rates b of eq. (2.4); by default eq. (2.7)'s (the wheels at rest at the start,
// as the seed assumes; the seed model requires it). A state met later in a manoeuvre, with the
// wheels spinning (wheel speeds y), has b = (x2 - c x3 - y1, x4 + c x1 - y2).
roll_yaw_solution wheels_time_optimal(const Eigen::Vector4d& x0, double k, double c,
                                      roll_yaw_model model = roll_yaw_model::exact,
                                      std::optional<Eigen::Vector2d> rates = std::nullopt);

// The same problem by the generic PMP engine alone: the independent check of the exact path.
roll_yaw_solution wheels_time_optimal_shooting(const Eigen::Vector4d& x0, double k, double c,
                                               std::optional<Eigen::Vector2d> rates = std::nullopt);

// The exact x0 that the arcs of a Table 1.2 mode with intervals tau1..tau4 bring to the origin
// (b depends on x0 through eq. 2.7, so this solves a 4 x 4 linear system).
Eigen::Vector4d wheels_mode_initial_state(const std::string& mode, const std::array<double, 4>& tau,
                                          double k, double c);

// Eqs. (II.1)-(II.7): (b1, b2, x1^0, x3^0) of a mode and its intervals, first order in c.
// (II.5) and (II.7) as printed swap the b-rows of Modes II and IV; the code uses the rotation the
// dynamics obey (docs/drafts/wheels_roll_yaw.md).
Eigen::Vector4d seed_wheels_time_optimal_relations(const std::string& mode,
                                                   const std::array<double, 4>& tau, double k,
                                                   double c);

// Appendix II.2, Table II.1: the region (A, B, C, D) of (b1, b2) and the modes it admits, e.g.
// {"I.2", "II.2", "III.2", "III.3", "IV.1", "IV.2"} for b = (0.2, 0.2).
char wheels_rate_region(double b1, double b2);
std::vector<std::string> wheels_admissible_modes(double b1, double b2);

// ---- Minimum energy (section 2.4b) ----

// A minimum-energy manoeuvre of prescribed duration T. roll_yaw_solution's arcs do not fit
// a continuous control, hence this struct (same field names where the meaning is the same).
struct wheels_energy_solution {
  solve::summary summary;
  std::string mode;                  // "nonsaturating", "saturating", "rest" or "" (not solved)
  double T = 0.0;
  double energy = 0.0;               // E of eq. (2.21), with y = C x - b for b != 0
  double max_control = 0.0;          // max |u_i| over [0, T]
  double min_settling_time = 0.0;    // filled when T had to be checked against it
  Eigen::Vector4d x0 = Eigen::Vector4d::Zero();
  Eigen::Vector2d rates = Eigen::Vector2d::Zero();     // the body rates b of eq. (2.4) used
  Eigen::Vector4d costate0 = Eigen::Vector4d::Zero();  // p(0) of eq. (2.22)
  std::array<std::vector<double>, 2> switch_times;     // where |u_i| enters or leaves 1
  double terminal_miss = 0.0;        // |x(T)| of the exact dynamics under the control
  double bound_scale = 1.0;          // control bound of the result (1 unless continuation stopped)
  // Saturating exact solutions: the extremal (x, p) at interior steps of its integration, from
  // which wheels_energy_control integrates a short way (increasing knot_times, the first 0).
  std::vector<double> knot_times;
  std::vector<Eigen::Matrix<double, 8, 1>> knots;
  // The seed's first-order constants alpha, beta of eq. (2.39) (model seed only).
  double alpha = 0.0, beta = 0.0;
};

// Minimum-energy control from any state x0 = (x1, x2, x3, x4) to rest in T (b of eq. 2.7).
// model exact: the Hamiltonian system of eqs. (2.4), (2.22), (2.26) with the drift k b by the
// matrix exponential of its 10 x 10 affine form (x, p, 1, e) (the exact LQ solution:
// p0 = -Phi_xp^-1 (Phi_xx x0 + Phi_x1), E = -p0.x0 / 2 + e(T)); if that control exceeds 1,
// shooting on p0 with u = sat(q) and the exact Jacobian, by continuation in the bound from the
// unbounded solution down to 1. Status infeasible when |k b_i| >= 1 (no T suffices) or T is below
// the minimum settling time of wheels_time_optimal. model seed (k = 1, b = 0 only, input_error
// otherwise): eqs. (2.39) and (2.41); status not_converged when eq. (2.40) says the seed's control
// saturates (the seed leaves that case out).
// rates: the body rates b of eq. (2.4), eq. (2.7)'s by default (wheels at rest at the start); a
// state met later in a manoeuvre (closed loops) has b = (x2 - c x3 - y1, x4 + c x1 - y2) with the
// wheel speeds y (model exact only). At x0 = 0 the control is u = -k b (zero motor torque).
wheels_energy_solution wheels_min_energy_from_state(const Eigen::Vector4d& x0, double T, double k,
                                                    double c,
                                                    roll_yaw_model model = roll_yaw_model::exact,
                                                    std::optional<Eigen::Vector2d> rates = std::nullopt);

// The seed's case b = 0: from the angles (x1^0, x3^0), the rates by eq. (2.18).
wheels_energy_solution wheels_min_energy(const Eigen::Vector2d& angles0, double T, double k,
                                         double c, roll_yaw_model model = roll_yaw_model::exact);

// The control u(tau) of a solution (either model), at 0 <= tau <= T.
Eigen::Vector2d wheels_energy_control(const wheels_energy_solution& s, double k, double c,
                                      double tau);

// Seed eqs. (2.39) at tau = 0 solved for alpha and beta from (x1^0, x3^0) (first order in c).
Eigen::Vector2d seed_energy_constants(const Eigen::Vector2d& angles0, double T, double c);
// Eqs. (2.39): (x1..x4, p1..p4) at tau for the constants alpha, beta.
Eigen::Matrix<double, 8, 1> seed_energy_extremal(double tau, double alpha, double beta, double T,
                                                 double c);
// Eqs. (2.37) with (2.39): the seed's nonsaturating control at tau.
Eigen::Vector2d seed_energy_control(double tau, double alpha, double beta, double T, double c);
// Eq. (2.40): the two polynomials whose magnitude must stay <= 1 on [0, T] (= -u1, u2).
Eigen::Vector2d seed_saturation_polynomials(double tau, double alpha, double beta, double T, double c);
// Eq. (2.40) over [0, T] (extrema of the cubics): true when the seed's control does not saturate.
bool seed_nonsaturating(double alpha, double beta, double T, double c);
// Eq. (2.42): eq. (2.40) for c = 0.1, T = 1 as printed.
bool seed_region_2_42(double alpha, double beta);
// Eq. (2.41): E = 12 (x1^0^2 + x3^0^2) / T^3.
double seed_energy(const Eigen::Vector2d& angles0, double T);

}  // namespace primer::attitude
