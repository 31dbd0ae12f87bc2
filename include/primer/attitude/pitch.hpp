#pragma once
// Reaction-jet control of the pitch axis of an orbiting satellite.
//
// Seed 000_1a232b0191bd1e3e.txt (Sannomiya 1968), eq. (1.10): in the normalised variables of
// eq. (1.8) (x5 = pitch angle phi, x6 = its rate, tau = t / t_m, t_m = sqrt(A / M0), u3 = M3 / M0)
//     x5' = x6,   x6' = u3,   |u3| <= 1,
// to be brought to x5 = x6 = 0.
//   - Time-optimal (section 1.5a): bang-bang with at most one switch, eqs. (1.18)-(1.20),
//     Table 1.1: Mode I is u3 = -1 then +1, Mode II is +1 then -1.
//   - Fuel-optimal with a prescribed settling time T (section 1.6a): F = int |u3| (eq. 1.26),
//     on-off with at most two switches, eqs. (1.30)-(1.34), Table 1.3: Mode I is -1, 0, +1 and
//     Mode II is +1, 0, -1. The seed solves x6 = 0 only (eq. 1.31); the general case is derived in
//     docs/SEEDS.md. Where the initial rate already carries the state towards the origin and T is
//     long enough, the optimum is singular (p6 = const = +-1, fuel = |x6|, many optimal
//     controls); primer reports mode "I.s" / "II.s" with the canonical control: coast to the
//     time-optimal switching curve, brake to rest with one burn, then stay at rest.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/solve/summary.hpp"

namespace primer::solve {
template <int N, int M>
struct lti_model;  // solve/lti.hpp
}  // namespace primer::solve

namespace primer::attitude {

// The pitch axis as a control-affine problem for the PMP engine (pmp/extremal.hpp), eq. (1.10).
struct pitch_axis {
  static constexpr int state_dim = 2;
  static constexpr int control_dim = 1;
  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    return {x(1), S(0.0)};
  }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>&) const {
    return {S(0.0), S(1.0)};
  }
};

// A stretch of constant control.
struct control_arc {
  double duration = 0.0;
  double u = 0.0;
};

enum class criterion { time, fuel };
enum class method { closed_form, shooting };

// A pitch manoeuvre: status, the piecewise-constant control and its figures.
struct pitch_solution {
  solve::summary summary;       // status, and for shooting the solver's evidence
  std::string mode;             // "I", "II", "I.s", "II.s" (singular fuel optimum) or "rest"
  double settling_time = 0.0;   // time at which the control ends (T for the fuel problem)
  double fuel = 0.0;            // int |u3| d tau
  double cost = 0.0;            // settling time (time) or fuel (fuel)
  double min_settling_time = 0.0;  // eq. (1.20) for this x0
  std::vector<control_arc> arcs;   // from tau = 0, in order (arcs of zero duration omitted)
  std::vector<double> switch_times;  // instants at which u3 changes
};

// Minimum settling time of eq. (1.20) from (x5, x6).
double pitch_min_settling_time(double x5, double x6);

// Time-optimal closed form, eqs. (1.18)-(1.20).
pitch_solution pitch_time_optimal(double x5, double x6);

// Table 1.1's label by the first burn: Mode I starts with u3 = -1 (eq. 1.19), Mode II with +1.
std::string pitch_mode_label(const std::vector<control_arc>& arcs);

// Fuel-optimal closed form for settling time T (any x0): eqs. (1.30)-(1.34) and their general-x6
// extension. T below the minimum settling time gives status infeasible, with the minimum stated.
pitch_solution pitch_fuel_optimal(double x5, double x6, double T);

// The same problems solved by the generic engine (solve/optimal_control.hpp): indirect shooting
// with switching-function events, initialised automatically.
pitch_solution pitch_shooting(criterion c, double x5, double x6, double T = 0.0);

// Time-optimal control (|u3| <= 1) of a general pitch model x' = A x + b u3, e.g. the linearised
// pitch axis x5' = x6, x6' = k x5 + u3 / g of attitude/nonlinear.hpp (k the gravity-gradient
// stiffness, g = C / A): switching-time Newton on the exact matrix-exponential flow from the
// closed form of the scaled double integrator (g x5, g x6), g = 1 / b(1) (exact when k = 0),
// certified by the maximum principle (H = 0, sigma = p6 / g against u3 on every arc).
pitch_solution pitch_time_optimal(const solve::lti_model<2, 1>& model, const Eigen::Vector2d& x0);

// Fuel-optimal control (eq. 1.26, on-off, bang-off-bang) of the same model with settling time T,
// from the scaled closed form of eqs. (1.30)-(1.34) (attitude/detail/fuel_arcs.hpp: its switch
// sequence re-timed with p0 rebuilt from its switches, else Newton on p0, else ascent of the
// dual), certified to 1e-10 (|sigma| = 1 at the switches, the on-off law on every arc, x(T) = 0).
// T below the minimum settling time (pitch_time_optimal of the model) gives status infeasible.
pitch_solution pitch_fuel_optimal(const solve::lti_model<2, 1>& model, const Eigen::Vector2d& x0, double T);

// Final state of the pitch dynamics under piecewise-constant control, integrated exactly.
Eigen::Vector2d pitch_apply(double x5, double x6, const std::vector<control_arc>& arcs);

}  // namespace primer::attitude
