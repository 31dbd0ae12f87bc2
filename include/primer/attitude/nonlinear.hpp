#pragma once
// The nonlinear attitude plant of an orbiting rigid satellite with reaction jets, its
// linearisation, the elliptic-orbit rate, and open- and closed-loop application of the linear
// optimal controls to it.
//
// Seed 000_1a232b0191bd1e3e.txt (Sannomiya 1968), sections 1.3-1.4 and 1.7.
//
// Frames (section 1.3, Fig. 1.2): the orbiting reference triad I, J, K has J radially outward,
// I opposite to the direction of motion and K = I x J along the orbit normal; it turns about K at
// the true-anomaly rate Omega. The body axes i, j, k are principal axes with moments A, B, C.
// Modified Euler angles (Fig. 1.3): pitch phi about K, then yaw theta about the new J, then roll
// psi about i, so that the direction cosines from reference to body are
//     C_br = R1(psi) R2(theta) R3(phi)    (passive rotations; a 3-2-1 sequence).
// Body rate (eqs. 1.1-1.4), with q = Omega + phi':
//     w1 = psi' - q sin(theta)
//     w2 = q sin(psi) cos(theta) + theta' cos(psi)
//     w3 = q cos(psi) cos(theta) - theta' sin(psi)
// Euler's equations (eq. 1.6): A w1' = M1 + (B - C) w2 w3, and cyclically.
// Inverting the kinematics (derived in docs/drafts/nonlinear.md; singular at cos(theta) = 0):
//     q'      = (sin(psi) w2' + cos(psi) w3' + q sin(theta) theta' + theta' psi') / cos(theta)
//     theta'' = cos(psi) w2' - sin(psi) w3' - q cos(theta) psi'
//     psi''   = w1' + q' sin(theta) + q cos(theta) theta'
//     phi''   = q' - Omega'.
//
// Units (eq. 1.8, normalised by the roll inertia A as the seed does): tau = t / t_m,
// t_m = sqrt(A / M0), u_i = M_i / M0, c = t_m Omega, body rates t_m w, and the inertia ratios
// b = B / A, g = C / A. A jet command u_i thus gives the angular acceleration u_i, u_i / b, u_i / g
// about the three axes. State x = (x1..x6) = (psi, psi_dot, theta, theta_dot, phi, phi_dot) with
// dots d/dtau (eq. 1.8): x1 roll, x3 yaw, x5 pitch.
//
// Gravity gradient (off by default; the seed has none, and it vanishes for A = B = C):
//     M_gg = 3 (mu / r^3) r_hat x (J r_hat),   r_hat = C_br (0, 1, 0),
// in normalised form 3 t_m^2 mu / r^3 (r_hat x diag(1, b, g) r_hat); t_m^2 mu / r^3 = c^2 on a
// circular orbit.
//
// Orbit rate (section 1.7): circular (c constant), the seed's first-order eq. (1.36)
//     c(tau) = cbar (1 + 2 e cos(cbar (tau - tau_p))),
// or the exact Kepler rate c = cbar (1 + e cos nu)^2 / (1 - e^2)^(3/2) with nu the true anomaly of
// mean anomaly cbar (tau - tau_p) (orbit/kepler.hpp). cbar = t_m n is the mean rate.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/attitude/pitch.hpp"
#include "primer/attitude/roll_yaw.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/summary.hpp"

namespace primer::attitude {

using vec6 = Eigen::Matrix<double, 6, 1>;

enum class orbit_rate_model {
  circular,  // c constant
  seed,      // eq. (1.36): first order in the eccentricity
  kepler,    // exact true-anomaly rate
};

// The orbit's rate and gravity at one instant (normalised).
struct orbit_point {
  double rate = 0.0;             // c(tau) = t_m Omega
  double rate_derivative = 0.0;  // dc / dtau
  double gravity = 0.0;          // t_m^2 mu / r^3 (the gravity-gradient factor)
};

// Motion of the orbiting reference frame.
struct orbit_motion {
  orbit_rate_model model = orbit_rate_model::circular;
  double c = 0.1;             // mean normalised rate cbar = t_m n (= c of eq. 1.8 when circular)
  double eccentricity = 0.0;  // e: [0, 1) for kepler, [0, 0.5) for seed, 0 for circular
  double perigee_time = 0.0;  // tau_p, the normalised time of perigee passage

  // Throws primer::input_error naming the field.
  void validate() const;
  [[nodiscard]] orbit_point at(double tau) const;
};

// Eq. (1.36) in normalised time: cbar (1 + 2 e cos(cbar (tau - tau_p))).
double seed_orbit_rate(double cbar, double e, double tau_minus_perigee);
// The exact true-anomaly rate of a Kepler orbit, cbar (1 + e cos nu)^2 / (1 - e^2)^(3/2).
double kepler_orbit_rate(double cbar, double e, double tau_minus_perigee);

// The rigid satellite on its orbit: the nonlinear plant.
struct rigid_body {
  double inertia_b = 1.0;  // B / A; with inertia_c must satisfy the triangle inequalities
  double inertia_c = 1.0;  // C / A
  bool gravity_gradient = false;
  orbit_motion orbit;

  // Throws primer::input_error naming the field.
  void validate() const;

  // dx/dtau of the nonlinear plant (eqs. 1.4, 1.6 and the inverse kinematics above).
  template <class S>
  Eigen::Matrix<S, 6, 1> rate(double tau, const Eigen::Matrix<S, 6, 1>& x,
                              const Eigen::Matrix<S, 3, 1>& u) const;

  // Normalised body rate t_m w of eq. (1.4).
  [[nodiscard]] Eigen::Vector3d body_rate(double tau, const vec6& x) const;
};

template <class S>
Eigen::Matrix<S, 6, 1> rigid_body::rate(double tau, const Eigen::Matrix<S, 6, 1>& x,
                                        const Eigen::Matrix<S, 3, 1>& u) const {
  using std::cos;
  using std::sin;
  const orbit_point o = orbit.at(tau);
  const double b = inertia_b, g = inertia_c;
  const S sps = sin(x(0)), cps = cos(x(0)), sth = sin(x(2)), cth = cos(x(2));
  const S q = o.rate + x(5);
  // Eq. (1.4).
  const S w1 = x(1) - q * sth;
  const S w2 = q * sps * cth + x(3) * cps;
  const S w3 = q * cps * cth - x(3) * sps;
  Eigen::Matrix<S, 3, 1> m = u;
  if (gravity_gradient) {
    const S sph = sin(x(4)), cph = cos(x(4));
    const S r1 = cth * sph, r2 = cps * cph + sps * sth * sph, r3 = cps * sth * sph - sps * cph;
    const double k = 3.0 * o.gravity;
    m(0) += k * (g - b) * r2 * r3;
    m(1) += k * (1.0 - g) * r3 * r1;
    m(2) += k * (b - 1.0) * r1 * r2;
  }
  // Eq. (1.6), solved for the body accelerations.
  const S dw1 = m(0) + (b - g) * w2 * w3;
  const S dw2 = (m(1) + (g - 1.0) * w3 * w1) / b;
  const S dw3 = (m(2) + (1.0 - b) * w1 * w2) / g;
  // Inverse of the differentiated eq. (1.4).
  const S dq = (sps * dw2 + cps * dw3 + q * sth * x(3) + x(3) * x(1)) / cth;
  const S ddtheta = cps * dw2 - sps * dw3 - q * cth * x(1);
  const S ddpsi = dw1 + dq * sth + q * cth * x(3);
  Eigen::Matrix<S, 6, 1> dx;
  dx << x(1), ddpsi, x(3), ddtheta, x(5), dq - o.rate_derivative;
  return dx;
}

extern template Eigen::Matrix<double, 6, 1> rigid_body::rate<double>(double, const vec6&,
                                                                     const Eigen::Vector3d&) const;

// x' = f0 + a x + b u: the plant linearised about x = 0, u = 0 at time tau.
struct linear_plant {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 3> b = Eigen::Matrix<double, 6, 3>::Zero();
  vec6 f0 = vec6::Zero();  // (0, 0, 0, 0, 0, -c'): the pitch forcing of an elliptic orbit
};

enum class linearisation {
  jacobian,  // the exact Jacobian of the plant at x = 0, u = 0
  seed,      // eq. (1.7): the Jacobian plus the seed's Omega' theta, -Omega' psi terms in roll/yaw
};

// The linearisation derived by hand (docs/drafts/nonlinear.md), G = t_m^2 mu / r^3 when the
// gravity gradient is on:
//   x2' = c x4 + (b - g)(c x4 + c^2 x1) + 3 G (b - g) x1 + u1           [+ c' x3, seed]
//   x4' = -c x2 + ((g - 1)(c x2 - c^2 x3) + u2) / b                       [- c' x1, seed]
//   x6' = -c' + (3 G (b - 1) x5 + u3) / g
// For A = B = C on a circular orbit both are eqs. (1.9)-(1.10). On an elliptic orbit the
// Jacobian has no c' term in the roll/yaw rows: the pitch rate is forced at zeroth order
// (phi'' = -c'), so the body's spin rate q = c + x6 has q' = 0 at the origin, and eq. (1.7)'s
// Omega' terms belong to a pitch held on the frame (M3 = A Omega'), not to M3 = 0.
linear_plant linearise(const rigid_body& body, double tau, linearisation kind = linearisation::jacobian);

// A stretch of constant jet commands (u1, u2, u3).
struct jet_arc {
  double duration = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
};

// Merges a roll/yaw and a pitch control (each from tau = 0) into three-channel arcs; a channel
// whose control has ended is 0. Zero-length arcs are dropped.
std::vector<jet_arc> merge_arcs(const std::vector<jets_arc>& roll_yaw,
                                const std::vector<control_arc>& pitch);

enum class plant_model {
  nonlinear,    // eqs. (1.4), (1.6)
  linearised,   // linearise(..., jacobian)
  seed_linear,  // linearise(..., seed): eq. (1.7) with the gyroscopic and gravity terms
};

struct plant_options {
  plant_model model = plant_model::nonlinear;
  ode::options integration{};  // RKF78 tolerances (default 1e-12)
  double sample_step = 0.0;    // spacing of trajectory samples within arcs; 0: arc ends only
  // Throws primer::input_error naming the field.
  void validate() const;
};

// Sampled states (always including the start and every arc boundary).
struct plant_trajectory {
  std::vector<double> tau;
  std::vector<vec6> x;
};

// The plant's response to an open-loop control.
struct plant_response {
  ode::status status = ode::status::completed;  // of the first arc that did not complete
  std::string reason;           // "" when completed
  double final_time = 0.0;      // tau at the end of the last arc
  vec6 x_final = vec6::Zero();
  double miss = 0.0;            // |x(T)| (Euclidean, all six components)
  double fuel = 0.0;            // int (|u1| + |u2| + |u3|) dtau
  plant_trajectory trajectory;
  std::int64_t steps = 0;       // accepted integration steps
  std::int64_t rhs_evaluations = 0;
};

// Integrates the plant from (tau0, x0) under the arcs, restarting the integrator at every arc
// boundary so that the discontinuities of u fall on step ends.
plant_response apply_open_loop(const rigid_body& body, const vec6& x0, const std::vector<jet_arc>& arcs,
                               const plant_options& options = {}, double tau0 = 0.0);

// The summary of a two-axis solve: the first non-optimal of (roll/yaw, pitch), or, when both are
// optimal, both reasons, the iterations summed, the residual norms combined and the certificate
// figures the worse of the two.
solve::summary combine_axes(const solve::summary& roll_yaw, const solve::summary& pitch);

// The linear time-optimal control of x0 (eqs. 1.9-1.10 at rate c): roll/yaw exact solver and the
// pitch closed form, merged. summary: the worse of the two statuses.
struct linear_time_optimal {
  solve::summary summary;
  std::vector<jet_arc> arcs;
  double settling_time = 0.0;  // max of the two axes' settling times
  double fuel = 0.0;
};
linear_time_optimal linear_time_optimal_control(const vec6& x0, double c);
// The same for the body's own linearisation at tau (linearise(body, tau), jacobian; the elliptic
// forcing f0 is left out, the rate frozen): roll/yaw by roll_yaw_time_optimal on the 4 x 4 block
// (lti_model, matrix-exponential flow) from the A = B = C arcs, pitch by switching-time Newton from
// the scaled closed form. For A = B = C without gravity gradient it is the function above.
linear_time_optimal linear_time_optimal_control(const rigid_body& body, const vec6& x0, double tau);

// The linear model a closed loop re-solves.
enum class loop_model {
  linearised,  // the body's own linearisation (linearise(), general inertia, gravity gradient)
  spherical,   // eqs. (1.9)-(1.10), A = B = C, whatever the body (the seed's model)
};

struct closed_loop_options {
  loop_model model = loop_model::linearised;  // both criteria (time and fuel loops)
  double sample_period = 0.05;     // h: re-solve interval
  double angle_tolerance = 1e-6;   // stop when max |x1|, |x3|, |x5| <= this ...
  double rate_tolerance = 1e-6;    // ... and max |x2|, |x4|, |x6| <= this
  double max_time = 20.0;          // give up after this much tau
  int max_solves = 100000;         // give up after this many re-solves
  plant_options plant{};           // the plant integrated between samples
  // Throws primer::input_error naming the field.
  void validate() const;
};

// Receding-horizon time-optimal control of the nonlinear plant.
struct closed_loop_result {
  // optimal: reached the tolerances; otherwise the reason. iterations, max_condition_violation,
  // switching_residual, hamiltonian_drift: sums / maxima over the linear solves (their PMP
  // certificates); evaluations: the number of solves; residual_norm: |x| at the end.
  solve::summary summary;
  double time = 0.0;               // tau at which the tolerances were met
  double fuel = 0.0;               // int (|u1| + |u2| + |u3|) dtau
  double energy = 0.0;             // wheels: the motors' input energy int u . (u + y) dtau; jets: 0
  int solves = 0;                  // linear time-optimal solves
  int exact_finishes = 0;          // solves whose whole remaining control was applied (< h)
  int time_optimal_fallbacks = 0;  // fuel loop: axis solves that fell back to time-optimal (T - tau too short)
  vec6 x_final = vec6::Zero();
  double angle_error = 0.0;        // max |x1|, |x3|, |x5| at the end
  double rate_error = 0.0;         // max |x2|, |x4|, |x6| at the end
  std::vector<jet_arc> applied;    // the control actually applied, from tau = 0
  plant_trajectory trajectory;
  // The open-loop figures from x0 for comparison: the linear optimum applied to the same plant.
  double open_loop_settling_time = 0.0;
  double open_loop_fuel = 0.0;
  double open_loop_miss = 0.0;     // |x(T)| of the plant under the open-loop control
  double open_loop_energy = 0.0;   // wheels: the open-loop control's motor energy on the plant
};

// Every sample period h, solves the LINEAR time-optimal problem (options.model: the body's
// linearisation, or eqs. 1.9-1.10; with the current orbit rate c(tau) frozen, the seed's remark of
// section 1.7) from the current plant state and
// applies its first h. When the remaining linear settling time is below h, the whole remaining
// control is applied exactly and the problem is re-solved at its end: near the origin this
// replaces chattering by a sequence of exact finishes whose error falls quadratically.
closed_loop_result closed_loop_time_optimal(const rigid_body& body, const vec6& x0,
                                            const closed_loop_options& options = {});

// The linear fuel-optimal control with settling time T (eq. 1.26: roll/yaw exact solver and the
// pitch closed form of eqs. 1.30-1.34), axis by axis; an axis whose T is below its minimum
// settling time (infeasible), whose fuel solve does not converge, or T <= 0, takes its
// time-optimal control instead, counted in *fallbacks.
// settling_time: the end of the merged control.
linear_time_optimal linear_fuel_optimal_control(const vec6& x0, double c, double T, int* fallbacks = nullptr);
// The same for the body's own linearisation at tau (linearise(body, tau), jacobian; the elliptic
// forcing f0 left out, the rate frozen): roll/yaw by roll_yaw_fuel_optimal on the 4 x 4 block
// (lti_model, matrix-exponential flow) from the A = B = C fuel optimum's arcs, pitch
// (x5' = x6, x6' = k x5 + u3 / g) by pitch_fuel_optimal on the 2 x 2 block from the scaled closed
// form; both certified by the maximum principle to 1e-10. The time-optimal fallbacks are those of
// linear_time_optimal_control(body, ...). For A = B = C without gravity gradient it is the
// function above.
linear_time_optimal linear_fuel_optimal_control(const rigid_body& body, const vec6& x0, double tau, double T,
                                                int* fallbacks = nullptr);

// Receding-horizon FUEL-optimal control of the nonlinear plant with the overall settling time T:
// every sample period h the fixed-time fuel problem is re-solved with the remaining time T - tau
// from the current state (linear_fuel_optimal_control of options.model: the body's
// linearisation, or eqs. 1.9-1.10; orbit rate frozen), its first h applied;
// once T - tau is below an axis's minimum settling time that axis re-solves time-optimally, with
// the exact finishes of closed_loop_time_optimal. The open-loop figures are the first solve's.
closed_loop_result closed_loop_fuel_optimal(const rigid_body& body, const vec6& x0, double T,
                                            const closed_loop_options& options = {});

// The free response of eq. (1.37) (seed form), in tau = cbar (t - t_p) units, for A = B = C and
// no torque: (x1..x6) with rates d/dtau. constants: r, alpha, psi0, theta0, phi0, phi1.
struct elliptic_free_constants {
  double r = 0.0, alpha = 0.0, psi0 = 0.0, theta0 = 0.0, phi0 = 0.0, phi1 = 0.0;
};
vec6 seed_elliptic_free_response(double tau, double eps, const elliptic_free_constants& k);
// The same with the pitch term re-derived (phi'' = -Omega' gives -2 eps sin tau, not the seed's
// -2 eps (cos tau - 1); see docs/drafts/nonlinear.md).
vec6 corrected_elliptic_free_response(double tau, double eps, const elliptic_free_constants& k);

}  // namespace primer::attitude
