#pragma once
// Reaction-jet control of the coupled roll and yaw axes of a satellite in a circular orbit.
//
// Seed 000_1a232b0191bd1e3e.txt, eq. (1.9), normalised as in eq. (1.8) (c = t_m Omega):
//     x1' = x2,   x2' = c x4 + u1,   x3' = x4,   x4' = -c x2 + u2,   |u1|, |u2| <= 1,
// x1 = roll psi, x3 = yaw theta, x2 and x4 their rates; to be brought to the origin.
// Time-optimal control (section 1.5b): bang-bang, sigma = (p2, p4) of eq. (1.16), at most three
// switches in all, the twelve modes of Table 1.2.
// Fuel-optimal control with a prescribed settling time T (section 1.6b): F = int (|u1| + |u2|)
// (eq. 1.26), on-off controls of eq. (1.28), usually four switches (the sixteen modes of Table 1.4),
// at most six. The costate (p2, p4) = zeta, with P = p1 + i p3 constant, obeys
// zeta' = -P - i c zeta: a circle at rate c, nearly a straight line for small c T.
// Since (x2 - c x3)' = u1 and (x4 + c x1)' = u2 (the inertial body rates b1, b2 of eq. 2.7), every
// control that reaches the origin uses at least |x2 - c x3| + |x4 + c x1| fuel; where one-signed
// burns suffice this bound is the optimum, and it is singular (p2, p4 = const = -sgn b1, -sgn b2).
//
// The exact flow over an arc of constant u is written with w = x2 + i x4, z = x1 + i x3,
// U = u1 + i u2 (then w' = -i c w + U, z' = w):
//     w(t) = e^{-ict} w0 + U t phi1(-ict),   z(t) = z0 + w0 t phi1(-ict) + U t^2 phi2(-ict),
// phi1(s) = (e^s - 1) / s, phi2(s) = (e^s - 1 - s) / s^2 (series near s = 0, so c = 0 is exact).
// This is the fundamental matrix of eq. (1.23) applied to the state and integrated over the arc.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/solve/summary.hpp"

namespace primer::solve {
template <int N, int M>
struct lti_model;  // solve/lti.hpp
}  // namespace primer::solve

namespace primer::attitude {

// The roll/yaw dynamics, both as a control-affine problem for the PMP engine and with its exact
// arc flow for the switching-time fast path (solve/arcs.hpp).
struct roll_yaw_jets {
  static constexpr int state_dim = 4;
  static constexpr int control_dim = 2;
  static constexpr int n = 4;
  static constexpr int m = 2;
  double c = 0.1;  // normalised orbital rate t_m Omega (eq. 1.8)

  template <class S>
  Eigen::Matrix<S, 4, 1> drift(const S&, const Eigen::Matrix<S, 4, 1>& x) const {
    return {x(1), c * x(3), x(3), -c * x(1)};
  }
  template <class S>
  Eigen::Matrix<S, 4, 2> input(const S&, const Eigen::Matrix<S, 4, 1>&) const {
    Eigen::Matrix<S, 4, 2> g = Eigen::Matrix<S, 4, 2>::Zero();
    g(1, 0) = S(1.0);
    g(3, 1) = S(1.0);
    return g;
  }
  Eigen::Matrix<double, 4, 2> input() const { return input(0.0, Eigen::Vector4d::Zero().eval()); }
  Eigen::Vector4d rate(const Eigen::Vector4d& x, const Eigen::Vector2d& u) const;
  Eigen::Vector4d flow(double tau, const Eigen::Vector4d& x, const Eigen::Vector2d& u) const;
};

// A stretch of constant (u1, u2).
struct jets_arc {
  double duration = 0.0;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
};

enum class roll_yaw_model { exact, seed };

// A roll/yaw manoeuvre with its figures and optimality evidence.
struct roll_yaw_solution {
  solve::summary summary;
  std::string mode;                  // Table 1.2 label, e.g. "I.2"; "" when none applies
  double settling_time = 0.0;       // the prescribed T for the fuel problem
  double min_settling_time = 0.0;    // the time-optimal settling time from x0 (fuel problem)
  double fuel = 0.0;                 // int (|u1| + |u2|)
  double cost = 0.0;
  std::vector<jets_arc> arcs;
  std::array<std::vector<double>, 2> switch_times;  // per channel u1, u2
  Eigen::Vector4d costate0 = Eigen::Vector4d::Zero();  // p(0) (normal, H = 0)
  double terminal_miss = 0.0;        // |x(T)| of the exact flow under the arcs
  // Fuel problem: cost minus the Lagrange dual at costate0 (solve/arcs.hpp costate_dual), a lower
  // bound on the fuel of every control; 0 (to rounding) proves global optimality.
  double duality_gap = 0.0;
  bool singular = false;             // fuel optimum with |p2| = |p4| = 1 throughout (not unique)
};

// The twelve modes of Table 1.2: the (u1, u2) of the four intervals.
struct table_mode {
  const char* label;
  std::array<std::array<int, 2>, 4> u;
};
const std::array<table_mode, 12>& time_optimal_modes();

// The Table 1.2 label of an arc sequence (zero-length intervals allowed to vanish); "" if none.
std::string time_optimal_mode_label(const std::vector<jets_arc>& arcs);

// The sixteen modes of Table 1.4: the (u1, u2) of the five intervals.
struct fuel_table_mode {
  const char* label;
  std::array<std::array<int, 2>, 5> u;
};
const std::array<fuel_table_mode, 16>& fuel_optimal_modes();

// The Table 1.4 label of an arc sequence (zero-length intervals allowed to vanish); "" if none.
std::string fuel_optimal_mode_label(const std::vector<jets_arc>& arcs);

// Time-optimal roll/yaw control. model exact: the switching times solve the exact equations of
// eq. (1.24) by Newton from the c = 0 solution, certified by the maximum principle (p0 from the
// switches and H = 0, sign of p2, p4 on every arc); the generic PMP engine is the fallback.
// model seed: the first-order-in-c relations of Appendix I.1, eqs. (I.1)-(I.6).
roll_yaw_solution roll_yaw_time_optimal(const Eigen::Vector4d& x0, double c,
                                        roll_yaw_model model = roll_yaw_model::exact);

// The same problem by the generic PMP engine alone (linear guess, homotopy, event-driven
// shooting), with the engine's own evidence: the independent check of the exact path.
roll_yaw_solution roll_yaw_time_optimal_shooting(const Eigen::Vector4d& x0, double c);

// Time-optimal control (|u1|, |u2| <= 1) of a general roll/yaw model x' = A x + B u, e.g. the
// general-inertia linearisation of attitude/nonlinear.hpp: switching-time Newton on the exact
// matrix-exponential flow from `guess` (the decoupled guess when empty), then the modes of
// Table 1.2, then the generic engine; certified by the maximum principle. mode is the Table 1.2
// label of the switching sequence.
roll_yaw_solution roll_yaw_time_optimal(const solve::lti_model<4, 2>& model, const Eigen::Vector4d& x0,
                                        const std::vector<jets_arc>& guess = {});

// Fuel-optimal roll/yaw control for settling time T. model exact: Newton on the initial costate
// with the arcs built exactly from it (solve/arcs.hpp shoot_costate), so the number of switches
// (four, five or more) comes out of the solve; started from the decoupled c = 0 solution of each
// axis (eqs. 1.30-1.34), by BFGS ascent of the dual from there where Newton stalls (long
// manoeuvres), with the singular optimum tried and the generic engine as the fallback;
// certified by the maximum principle (p0 rebuilt from the switches, |p2|, |p4| against the
// controls on every arc). T below the minimum settling time gives status infeasible with the
// minimum stated. model seed: the first-order relations of Appendix I.2, eqs. (I.7)-(I.10) with
// (I.4)-(I.6), solved for tau1..tau5 in the exact solution's Table 1.4 mode.
roll_yaw_solution roll_yaw_fuel_optimal(const Eigen::Vector4d& x0, double c, double T,
                                        roll_yaw_model model = roll_yaw_model::exact);

// Fuel-optimal control (eq. 1.26, |u1|, |u2| <= 1) with settling time T of a general roll/yaw model
// x' = A x + B u, e.g. the general-inertia linearisation of attitude/nonlinear.hpp, from `guess`
// (the arcs of a nearby fuel optimum, e.g. the A = B = C one; the time-optimal control of this
// model when empty): the guess's switch sequence re-timed by switching-time Newton with p0
// rebuilt from its switches, else Newton on p0 from that p0 (arcs built exactly from the
// costate, so the switch count comes out of the solve), else ascent of the dual, else the generic
// engine; certified by the maximum principle (|sigma_i| = 1 at the switches, the on-off law on
// every arc, |x(T)| <= 1e-10 (1 + |x0|)). time_guess starts the time-optimal solve that gives
// the minimum settling time (T below it: infeasible, the minimum stated). No singular optimum is
// sought: on a singular arc sigma_i = b_i . p(t) is constant, so p is orthogonal to A b_i, ...,
// A^4 b_i, which span R^4 when det A != 0 and (A, b_i) is controllable (the general-inertia
// linearisation for B != C, C != A, c > 0); the A = B = C model (det A = 0) has them.
roll_yaw_solution roll_yaw_fuel_optimal(const solve::lti_model<4, 2>& model, const Eigen::Vector4d& x0, double T,
                                        const std::vector<jets_arc>& guess = {},
                                        const std::vector<jets_arc>& time_guess = {});

// The same fuel problem by the generic PMP engine alone (energy guess, homotopy to L1).
roll_yaw_solution roll_yaw_fuel_optimal_shooting(const Eigen::Vector4d& x0, double c, double T);

// The initial state of Appendix I.2 (first order in c) for a Table 1.4 mode and intervals
// tau1..tau5 (T = their sum).
Eigen::Vector4d seed_fuel_optimal_initial_state(const std::string& mode, const std::array<double, 5>& tau,
                                                double c);

// The initial state of Appendix I.1 (first order in c) for a mode and its intervals tau1..tau4:
// eqs. (I.1)-(I.3) for Modes I.1-I.3, transformed by eqs. (I.4)-(I.6) for Modes II-IV.
Eigen::Vector4d seed_time_optimal_initial_state(const std::string& mode, const std::array<double, 4>& tau,
                                                double c);

// The time-optimal solution of each axis alone at c = 0: the starting point of the exact solve.
std::vector<jets_arc> roll_yaw_decoupled_guess(const Eigen::Vector4d& x0);

}  // namespace primer::attitude
