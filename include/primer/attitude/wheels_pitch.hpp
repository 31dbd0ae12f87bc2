#pragma once
// Reaction-wheel control of the pitch axis of an orbiting satellite.
//
// Seed 000_1a232b0191bd1e3e.txt (Sannomiya 1968), eq. (2.5), normalised by eq. (2.6)
// (x5 = pitch angle phi, x6 = its rate, tau = t / t_m, t_m = sqrt(A R_a / (K_t V_0)),
// u3 = V3 / V0, k = t_m K_t / (K_s I_w R_a) > 0):
//     x5' = x6,   x6' = -k x6 + k b3 + u3,   |u3| <= 1,   b3 = x6(0)  (eq. 2.8),
// to be brought to x5 = x6 = 0. With y = x6 - b3 the rate relative to its initial value (the
// wheel speed, eq. 2.3, up to the factor -A / I_w), y' = -k y + u3, y(0) = 0: the back-EMF of the
// motor limits the change of the body rate to |y| < 1/k, so the origin is reachable only from
// |k x6(0)| < 1 (primer reports status infeasible otherwise).
//
//   - Time-optimal (section 2.3a): p6 = P6 e^{k tau} + P5 (eq. 2.14) is monotone, u3 = sgn p6
//     (eq. 2.12) switches once at most; modes of Table 1.1: I is u3 = -1 then +1, II is +1 then
//     -1. Eqs. (2.15)-(2.17). Eq. (2.15) as printed holds for x6 = 0 only; the general-x6 relation
//     is derived in docs/drafts/wheels_pitch.md and used here.
//   - Minimum energy with a prescribed T (section 2.4a): the motor's input energy (eqs. 2.20-2.21)
//         E = int_0^T u3 (u3 - k (x6 - b3)) d tau          (eq. 2.21 is the case b3 = 0)
//     which equals int (x6')^2 d tau + k b3^2 / 2 on any path from (x5, b3) to the origin; the
//     maximum principle (eqs. 2.23-2.26) gives u3 = sat(q6), q6 = (p6 + k (x6 - b3)) / 2, with
//     p5 constant and p6' = -p5 + k p6 - k u3 (so p6 is NOT the eq. 2.14 exponential here).
//     Unsaturated arcs are cubic in x5 (x6'' = -p5 / 2), saturated arcs exponential; the
//     non-saturating solution is eqs. (2.27)-(2.31), the partly saturating ones Modes I.1 / I.2 /
//     II.1 / II.2 of Tables 2.1 and 2.2, eqs. (2.33)-(2.36), up to (x5^0)max of eq. (2.32).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/solve/summary.hpp"

namespace primer::attitude {

// The pitch wheel as a control-affine problem for the PMP engine (pmp/extremal.hpp), eq. (2.5).
// The constant k b3 is part of the drift. For the energy criterion give `energy_gauge = true`:
// the state cost -(k^2 / 2) (x6 - b3)^2 then makes the engine's cost (1/2) int u^2 + state cost
// equal E / 2 + k b3^2 / 4 (see docs/drafts/wheels_pitch.md), so scalar_law(-1, 1, 0, 1) is the
// seed's problem.
struct wheels_pitch_axis {
  static constexpr int state_dim = 2;
  static constexpr int control_dim = 1;
  double k = 1.0;
  double b3 = 0.0;
  bool energy_gauge = false;
  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    return {x(1), -k * x(1) + k * b3};
  }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>&) const {
    return {S(0.0), S(1.0)};
  }
  template <class S>
  S state_cost(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    if (!energy_gauge) return S(0.0);
    const S y = x(1) - b3;
    return -0.5 * k * k * y * y;
  }
};

// The exact flow of eq. (2.5) for the switching-time fast path (solve/arcs.hpp). arcs.hpp needs
// a linear system x' = A x + B v (it propagates tangent vectors with flow(t, dx, 0) and forms
// exp(-A t) B as flow(-t, B, 0)), so the drift's constant k b3 is carried by the arc input:
//     v = u3 + k b3,   x' = A x + B v,   A = [0 1; 0 -k],  B = [0; 1].
// Arcs of u3 = +-1 are given to arcs.hpp as v = +-1 + k b3.
struct wheels_pitch_arcs {
  static constexpr int n = 2;
  static constexpr int m = 1;
  double k = 1.0;
  Eigen::Vector2d input() const { return {0.0, 1.0}; }
  Eigen::Vector2d rate(const Eigen::Vector2d& x, const Eigen::Matrix<double, 1, 1>& v) const;
  // The state after tau (either sign) under constant v, in closed form.
  Eigen::Vector2d flow(double tau, const Eigen::Vector2d& x, const Eigen::Matrix<double, 1, 1>& v) const;
};

enum class wheels_model { exact, seed };

// One piece of the control: u3 = -1, u3 = +1 (saturated) or u3 = q6 (unsaturated, kind 0), with
// the state and the costate p6 (energy gauge of eq. 2.23) at its start.
struct wheels_segment {
  double start = 0.0;
  double duration = 0.0;
  int kind = 0;  // -1, +1: saturated at that value; 0: u3 = q6 inside (-1, 1)
  double x5 = 0.0, x6 = 0.0, p6 = 0.0;
};

struct wheels_pitch_solution {
  solve::summary summary;
  // Time: "I" / "II" (Table 1.1). Energy: "unsaturated", or "I.1", "I.2", "II.1", "II.2"
  // (Tables 2.1, 2.2); another saturation pattern (possible for x6 != 0) is labelled by its
  // sequence, e.g. "-1,q".
  std::string mode;
  double k = 1.0, b3 = 0.0;
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();
  double settling_time = 0.0;      // T (given for energy, found for time)
  double energy = 0.0;             // E of eq. (2.21) (generalised to b3 != 0) for the control applied
  double cost = 0.0;               // settling time or energy
  double min_settling_time = 0.0;  // eq. (2.17) / its general-x6 form
  double p5 = 0.0;                 // constant costate (energy gauge for the energy problem)
  double p6_0 = 0.0;               // p6(0); for the time problem p6 = P6 e^{k tau} + P5 (eq. 2.14)
  // From tau = 0, in order, zero lengths omitted. Consecutive segments may share a kind (the
  // nodes of multiple shooting); each evaluates from its own start state.
  std::vector<wheels_segment> segments;
  std::vector<double> switch_times;      // instants where u3 switches or enters/leaves saturation
  double terminal_miss = 0.0;            // |x(T)| of the exact response to the control reported

  // The control u3 and the state at tau in [0, T], from the segments in closed form (no segments:
  // at rest, u3 = -k b3).
  [[nodiscard]] double control(double tau) const;
  [[nodiscard]] Eigen::Vector2d state(double tau) const;
};

// ---- time-optimal (section 2.3a) -------------------------------------------------------------

// b3: the body rate of eq. (2.8), x6 by default (the wheel at rest at the start, as the seed
// assumes); a state met later in a manoeuvre has its own (closed loops: b3 = x6 + y3 / k from the
// wheel speed, wheels_nonlinear.hpp). Reachable only if |k b3| < 1.

// Minimum settling time from (x5, x6): eq. (2.17) for x6 = 0, its general form otherwise;
// +infinity when |k b3| >= 1 (origin unreachable). Throws input_error for k <= 0 or non-finite x.
double wheels_pitch_min_settling_time(double x5, double x6, double k, std::optional<double> b3 = std::nullopt);

// Time-optimal control. exact: Newton on the two arc durations (solve/arcs.hpp) from the closed
// form, certified by p6 of eq. (2.14). seed: eqs. (2.16)-(2.17) (x6 = 0) or the general-x6
// relation (the printed eq. 2.15 does not hold for x6 != 0); b3 must then be x6.
wheels_pitch_solution wheels_pitch_time_optimal(double x5, double x6, double k,
                                                wheels_model model = wheels_model::exact,
                                                std::optional<double> b3 = std::nullopt);

// Eq. (2.15) as printed: (x5^0, x6^0) of Mode I from tau1, tau2 (signs reversed for Mode II).
Eigen::Vector2d seed_time_optimal_initial_state(double tau1, double tau2, double k);

// ---- minimum energy (section 2.4a) -----------------------------------------------------------

// The largest |x5^0| (x6 = 0) steerable to the origin in T, eq. (2.32).
double wheels_pitch_max_initial_angle(double T, double k);
// The largest |x5^0| (x6 = 0) for which the energy-optimal control does not saturate, eq. (2.30):
// T^2 / 6 for kT <= 2, (x5^0)_1 = (2 / 3k^2) kT / (1 + 4 / k^2 T^2) for kT > 2.
double wheels_pitch_unsaturated_limit(double T, double k);
// (x5^0)_2 = (1 / 3k^2) (3kT - 5 + e^{2 - kT}) of section 2.4a Case 2 (kT > 2): Modes I.1 / I.2.
double wheels_pitch_mode_boundary(double T, double k);

// Minimum-energy control over T. exact: shooting on (p5, p6(0)) through the closed-form arcs,
// Newton from the non-saturating solution (with continuation in the initial state when needed);
// any x6 with |k x6| < 1. seed: eqs. (2.29)-(2.31), (2.33)-(2.36) by Tables 2.1-2.2, x6 = 0
// only (input_error otherwise). T below the minimum settling time: status infeasible.
// b3: the body rate of eq. (2.5), x6 by default (the wheel at rest at the start); a state met
// later in a manoeuvre (closed loops) has the wheel speed y0 = x6 - b3 != 0 (exact model only).
// At rest (x5 = x6 = 0) the control is u3 = -k b3, the voltage that cancels the back-EMF.
wheels_pitch_solution wheels_pitch_energy_optimal(double x5, double x6, double T, double k,
                                                  wheels_model model = wheels_model::exact,
                                                  std::optional<double> b3 = std::nullopt);

// Eq. (2.33) as printed (Mode I.2, x6 = 0): x5^0 and tau3 from tau2.
Eigen::Vector2d seed_mode_i2_initial_angle(double tau2, double T, double k);
// Eq. (2.34) as printed: E3 of Mode I.2 from tau2, tau3.
double seed_mode_i2_energy(double tau2, double tau3, double T, double k);
// Eq. (2.35) as printed (Mode I.1, x6 = 0): x5^0 and tau3 from tau2.
Eigen::Vector2d seed_mode_i1_initial_angle(double tau2, double T, double k);
// Eq. (2.36) as printed: E3 of Mode I.1 from tau2, tau3 (garbled in the OCR; kept for the record).
double seed_mode_i1_energy(double tau2, double tau3, double T, double k);
// The Mode I.1 energy derived in its place (docs/drafts/wheels_pitch.md): with q = k tau3,
// e = e^{k tau2}, D = e q^2 + (q - 2)^2,
//   E3 = 8 (q - 1) [e^2 (q^2 + q + 1) + 2 e (q^2 - 2q - 2) + q^2 - 5q + 7] / (3 k D^2).
double derived_mode_i1_energy(double tau2, double tau3, double k);

// The same problems by the generic engine (solve_optimal_control): time with the bang-bang law,
// energy with scalar_law(-1, 1, 0, 1) on the energy gauge of wheels_pitch_axis.
wheels_pitch_solution wheels_pitch_shooting(bool energy, double x5, double x6, double k, double T = 0.0);

}  // namespace primer::attitude
