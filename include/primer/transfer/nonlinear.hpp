#pragma once
// The nonlinear power-limited transfer (issue 4, model 4): the inverse-square field in 3-D,
//     r' = v,   v' = -mu r / |r|^3 + a,   J = 1/2 int_{tau0}^{tau0+T} |a|^2 dtau,
// a unbounded, fixed transfer time T from the departure time tau0, between two elliptic orbits.
// Seed 000_1a232b0191bd1e3e.txt, chapter 3: this is the exact problem whose linearisations are
// eqs. 3.11-3.12 (rotating frame) and 3.65 (orbital elements); eqs. 3.19-3.20 are its cost.
//
// Frames and units. The state (r, v) is Cartesian in the problem's inertial frame (the frame of
// the elements: i from +z, raan from +x about +z, argp from the node, orbit/elements.hpp), centred
// on the attracting body. Inside, and in every result, lengths are in the initial orbit's
// semimajor axis a0 and time is the seed's normalised time tau = n0 t (n0 = sqrt(mu / a0^3), the
// initial orbit's mean motion), tau = 0 at the initial perigee (section 3.2a), so mu = 1,
// velocities are in a0 n0, accelerations in a0 n0^2 and J is the seed's dimensionless J* of
// eq. 3.78: J_SI = mu^(3/2) a0^(-5/2) J (eq. 3.79; bodies.hpp converts). tau0 is the initial
// orbit's mean anomaly at departure; the vehicle starts on the initial orbit there.
//
// Maximum principle (the seed's form, eqs. 3.21-3.24): H = p_r . v + p_v . g(r) + p_v . a - |a|^2/2
// is maximised by a = p_v (the minimum-principle costate is -p), and
//     p_r' = -G(r) p_v,   p_v' = -p_r,   G = dg/dr = (3 r r^T / |r|^2 - I) / |r|^3,
// H = p_r . v + p_v . g + |p_v|^2 / 2 is constant (the problem is autonomous).
//
// Targets. `rendezvous`: x(tauf) = X_t(tauf), the target body's state at the arrival time, the
// body being at mean anomaly target_phase at tau = 0 and moving with its own mean motion.
// `orbit`: the target orbit's five elements fixed, the position along it free. The terminal
// manifold is the curve X(l) of the target orbit's states parametrised by its mean longitude l
// (= mean anomaly + longitude of perigee raan + argp); with l a free parameter the terminal
// conditions are x(tauf) = X(l), and the transversality condition (the seed's eq. 3.43 for this
// manifold; eq. 3.72 in the element model) is
//     p(tauf) . dX/dl = 0,   dX/dl = f_kepler(X) / n_t = [v; -r / |r|^3] / n_t,
// p(tauf) orthogonal to the tangent of the target orbit. Since H = p . f_kepler + |a|^2 / 2 at
// every instant, the transversality condition is equivalently H = |a(tauf)|^2 / 2. The second
// derivative of the cost along the target orbit, d2J/dl2 = X'^T P_p X_p^-1 X' + p_f . X'' (X_p,
// P_p the sensitivities of x(tauf), p(tauf) to p(tau0); X'' = Df_kepler f_kepler / n_t^2), must
// be > 0 at a minimum over the arrival point; it is reported. Derivations: docs/SEEDS.md,
// "Nonlinear power-limited transfer".
//
// Method: indirect shooting, Newton's method with backtracking (solve/nonlinear.hpp's result
// type) on the 6 initial costates (and l for `orbit`), the Jacobian from the variational
// equations with the right-hand side's Jacobian by forward automatic differentiation
// (ode/variational.hpp). Start, no user
// guess: the exact linear solution about the initial orbit (the Tschauner-Hempel model of
// transfer/elliptic_linear.hpp solved by the LQ engine, terminal state mapped exactly into its
// rotating frame; for `orbit` the minimum of that J along the target orbit, linear_start), its costate mapped
// to the inertial one by p(tau0) = M(tau0)^T p_frame(tau0), M the Jacobian of the frame map
// (rotation and frame rate) at tau0. No length scale enters: the linear model is homogeneous, so
// expressed in units of a0 it gives the a0-unit costate directly (in the rotating-frame model's
// units l = a0 (1 - e0^2) the costate and J carry factors (1 - e0^2) and (1 - e0^2)^2). If Newton
// fails from there (or ends at a maximum of J along the target orbit, or at an extremal whose J
// is not within linear_trust of the linear J: then Newton from the linear J's other local minima
// along the target orbit too, and the cheapest certified extremal is kept), homotopy in the boundary
// conditions: the target's equinoctial elements (a, e sin w~, e cos w~, tan(i/2) sin raan, tan(i/2) cos raan, w~ = raan + argp) and, for a
// rendezvous, its mean longitude at tauf, blended from the initial orbit's (where a = 0 solves
// it) to the target's, natural-parameter continuation (solve/continuation.hpp).
#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "primer/ode/integrator.hpp"
#include "primer/solve/continuation.hpp"
#include "primer/solve/nonlinear.hpp"
#include "primer/solve/summary.hpp"
#include "primer/transfer/lq.hpp"

namespace primer::transfer {

using vec6 = Eigen::Matrix<double, 6, 1>;

// What the transfer must reach at tauf.
enum class transfer_target {
  rendezvous,  // the target body's position and velocity at the arrival time
  orbit,       // the target orbit's five elements; the position along it free
};
const char* to_string(transfer_target t);
// "rendezvous" or "orbit"; anything else throws input_error naming `field`.
transfer_target transfer_target_from_string(std::string_view name,
                                            std::string_view field = "target");

// The five elements fixing an ellipse in space (orbit/elements.hpp conventions, any length unit
// consistent with nonlinear_problem::mu).
struct orbit_elements {
  double a = 1.0;     // semimajor axis, > 0
  double e = 0.0;     // eccentricity, in [0, 1)
  double i = 0.0;     // inclination, in [0, pi) (pi excluded: the equinoctial homotopy needs it)
  double raan = 0.0;  // longitude of the ascending node
  double argp = 0.0;  // argument of perigee, from the node

  // Throws primer::input_error naming `<name>.a` etc.
  void validate(std::string_view context, std::string_view name) const;
};

struct nonlinear_problem {
  orbit_elements initial_orbit;  // departure orbit; a0 = initial_orbit.a is the length unit
  orbit_elements target_orbit;   // the orbit (and, for a rendezvous, the body) to reach
  transfer_target target = transfer_target::orbit;
  double target_phase = 0.0;  // rendezvous: the target body's mean anomaly at tau = 0
  double mu = 1.0;            // gravitational parameter, > 0, in the unit of a cubed per time^2
  double T = 3.141592653589793;  // transfer time in tau = n0 t, > 0
  double tau0 = 0.0;             // departure: the initial orbit's mean anomaly

  // Throws primer::input_error naming the field, its allowed range and the value.
  void validate() const;
};

struct nonlinear_options {
  // Propagation of the extremal and its sensitivities (RKF7(8), ode/integrator.hpp).
  ode::options integration = [] {
    ode::options o;
    o.rtol = 1e-12;
    o.atol = 1e-12;
    // A transfer takes tens to hundreds of steps; an iterate that dives at the attracting centre
    // takes millions. Such a trial counts as a failed evaluation (Newton's trust region shrinks).
    o.max_steps = 5000;
    return o;
  }();
  // Newton on the shooting equations: tolerance on |F| in normalised units, max_iterations
  // Jacobians (step_bound unused).
  solve::nonlinear_options newton = [] {
    solve::nonlinear_options o;
    o.tolerance = 1e-10;
    o.max_iterations = 40;  // Jacobians
    return o;
  }();
  solve::continuation_options continuation;
  // Newton from the linear start first (off: straight to the homotopy, e.g. to cross-check).
  bool use_linear_start = true;
  // Homotopy in the boundary conditions when Newton fails from the linear start (or converges to
  // a stationary point that is not a minimum over the arrival point), and for a rendezvous the
  // arrival continuation to the body on the revolutions the first stages did not reach
  // (solve_nonlinear's stage 3, src/transfer/nonlinear.cpp).
  bool allow_continuation = true;
  // Also run the homotopy when the linear start converged, and keep the lower J: shooting finds
  // a local extremal, and far from the linear regime (long T, orbits far apart) the one the
  // linear start leads to need not be the cheapest (docs/VALIDATION.md).
  bool compare_homotopy = false;
  // The linear start is trusted to lead to the cheapest extremal only when that extremal's J is
  // within this relative of the linear start's J (|J / J_lin - 1| <= linear_trust) and its
  // revolutions are within half a revolution of the linear start's (linear_start::revolutions;
  // that test is off when linear_trust is infinite). Otherwise Newton is also run from the linear
  // J's other local minima along the target orbit, and the homotopy, and the cheapest certified
  // extremal is kept (nonlinear_solution::extremals). Far from the linear regime Newton from the
  // linear start can end on an extremal with another number of revolutions: e0 = 0.1 to a = 2,
  // e = 0.3, argp = 2 in T = 9 from tau0 = 2.45, 2.08 revolutions and J = 0.0513 from the linear
  // start (J_lin = 0.033, the linear path 1.27 revolutions), 1.11 revolutions and J = 0.00532 by
  // the homotopy. Even when trusted, another linear minimum whose linear J is below
  // (1 + linear_trust) J is tried. >= 0; NaN: always explore; infinity: never (the homotopy then
  // runs only when stage 1 fails or compare_homotopy is set: the logic before these tests).
  double linear_trust = 0.25;
  // Orbit target: at most this many Newton steps for the arrival point of the linear start
  // (linear_start), which stop when a step is below linear_tolerance in mean longitude.
  int linear_iterations = 20;
  double linear_tolerance = 1e-10;
};

// The linear start of the shooting: the Tschauner-Hempel equations about the initial orbit (the
// dynamics linearised about O), solved exactly by the LQ engine, with the target mapped exactly
// into O's rotating frame: x(tauf) = d = M_f (X - X_O(tauf)), M_f the Jacobian of the frame map at
// O(tauf) (affine in the inertial state, so exact). Rendezvous: X is the body's state. Orbit: X(l)
// is the target orbit's state at mean longitude l, and the start is the minimum over l of the
// linear rendezvous J(l) = r^T W^-1 r / 2 (r = d(l) - Phi x0, W the Gramian, x0 = 0): a 72-point
// scan of the target orbit, then Newton's method on dJ/dl = 0 with the exact derivatives (X'(l),
// X''(l) of the Kepler flow; a Gauss-Newton step where J'' <= 0; steps halved until J falls),
// until |dl| < linear_tolerance; the LQ engine's solve there, with D = M_f X'(l*), gives the
// costate (its transversality condition, eq. 3.43, holds against the exact tangent). The exact
// target geometry with first-order dynamics is not a consistent linear theory: its J is off the
// nonlinear J by O(lambda) with a large coefficient at T >= pi (docs/ACCURACY.md); the linear
// theory is solve_elliptic_linear below. As a start for the shooting it serves well in the linear
// regime; far from it, where J(l) has several local minima, solve_linear_starts gives one start
// per minimum and solve_nonlinear tries them when the first is not trusted (linear_trust).
struct linear_start {
  solve::status status = solve::status::not_converged;
  std::string reason;
  double cost = 0.0;               // J of this LQ solution, units of a0
  vec6 p0 = vec6::Zero();          // its costate mapped to the inertial p(tau0) = (p_r, p_v)
  double arrival_longitude = 0.0;  // orbit: mean longitude of the arrival point it predicts
  int arrival_iterations = 0;      // orbit: Newton steps
  bool arrival_converged = true;   // orbit: the last step was below linear_tolerance
  double arrival_curvature = 0.0;  // orbit: d2J/dl2 at the arrival point (> 0: a minimum)
  // The revolutions of a path near the initial orbit O to this arrival point: O's true-anomaly
  // advance over the transfer plus the arrival position's angle ahead of O(tauf), over 2 pi.
  double revolutions = 0.0;
};
linear_start solve_linear_start(const nonlinear_problem& pb, const nonlinear_options& opt = {});
// Orbit: one linear start per local minimum of the 72-point scan of J(l), each refined by the
// Newton steps above (two that reach the same point count once), by increasing J (the first is
// solve_linear_start's). Rendezvous: the one start.
std::vector<linear_start> solve_linear_starts(const nonlinear_problem& pb,
                                              const nonlinear_options& opt = {});

// The exact linear theory of the transfer (issue 4, model 3; problem files `model:
// elliptic_linear`): the Tschauner-Hempel equations about the initial orbit (exact in its
// eccentricity), x(tau0) = 0, and terminal conditions first order in the separation of the orbits
// and in the arrival angle, as the seed's eqs. 3.41-3.42 are (but without their truncation in
// eps): with q the equinoctial elements (a, e sin w~, e cos w~, tan(i/2) sin raan, tan(i/2) cos
// raan) and l the mean longitude,
//     x(tauf) = M_f [dX/dq (q0, l_O) (q_target - q0) + X'(l_O) dl],
// X(q, l) the orbit's state, l_O O's mean longitude at tauf, M_f the frame map at O(tauf); orbit:
// dl free (its transversality condition eq. 3.43); rendezvous: dl = l_body - l_O (unwrapped to
// within pi). dX/dq (q1 - q0) is the directional derivative, by the 5-point central difference
// with step 1e-3 along the unit direction (eq. 3.75 is met to 5e-12 relative). At e0 = 0 this is
// the rotating-frame model exactly (Hill's equations, eqs. 3.40-3.42; eq. 3.75 for circles).
// Simplification (the linear theory's): the separation enters to first order only, so the J is
// not the J of the same linear dynamics to the exact target orbit (linear_start's), and differs
// from the nonlinear J by O(separation).
struct elliptic_linear_solution {
  solve::summary summary;
  transfer_target target = transfer_target::orbit;
  double cost = 0.0;  // J, units of a0 (the nonlinear model's units)
  double arrival_angle = 0.0;  // dl: the arrival point's mean longitude past O's (orbit: free)
  // The check propagation of x' = A x + B B^T p, p' = -A^T p through the Tschauner-Hempel
  // equations (lq.hpp): terminal miss, |D^T nu| / |nu| from the propagated p(tauf), the
  // quadrature J against the algebraic one, and the reduced Gramian's condition number. The
  // Hamiltonian is not conserved (A depends on tau): no H check.
  double terminal_residual = 0.0;
  double transversality_residual = 0.0;
  double cost_residual = 0.0;
  double gramian_condition = 1.0;
  double arrival_mean_anomaly = 0.0;  // l_O + dl less the target's w~, wrapped to [0, 2 pi)
  double arrival_true_anomaly = 0.0;  // on the target orbit
  double delta_theta = 0.0;  // the linear arrival position's angle ahead of O(tauf) about h0
  double tau0 = 0.0, tauf = 0.0;
  // In O's rotating frame (i along-track, j radial, k = i x j; elliptic_linear.hpp), units a0,
  // a0 n0 and a0 n0^2: x = (x, x', y, y', z, z'), u the thrust acceleration.
  lq_solution<6, 3> lq;
  [[nodiscard]] matrix<6> state(double tau) const { return lq.state(tau); }
  [[nodiscard]] matrix<3> control(double tau) const { return lq.control(tau); }
};
// Never throws for numerical failure; throws primer::input_error for bad input. verify = false
// skips the check propagation (J, dl and the arrival point only; no trajectory), for searches.
elliptic_linear_solution solve_elliptic_linear(const nonlinear_problem& pb, bool verify = true);

// One start solve_nonlinear tried and the extremal it led to.
struct nonlinear_extremal {
  // "linear start", "linear start k of n" (the k-th linear minimum), "homotopy", or (rendezvous)
  // "arrival continuation" (from the position-free optimum to the body on another revolution)
  std::string origin;
  solve::status status = solve::status::not_converged;  // optimal: converged and certified
  double start_cost = 0.0;  // linear starts: the linear J there
  double cost = 0.0;        // J of the extremal (when Newton converged)
  double arrival_mean_anomaly = 0.0;
  double revolutions = 0.0;  // as nonlinear_solution::revolutions
  int iterations = 0;        // Newton iterations (Jacobians) of this start
};

struct nonlinear_solution {
  solve::summary summary;
  transfer_target target = transfer_target::orbit;
  double cost = 0.0;         // J = 1/2 int |a|^2 dtau by quadrature along the extremal
  double linear_cost = 0.0;  // J of the linear start (Tschauner-Hempel, exact LQ)
  double terminal_residual = 0.0;        // |x(tauf) - X| of the final propagation
  double transversality_residual = 0.0;  // orbit: |p_f . X'| / (|p_f| |X'|)
  double hamiltonian = 0.0;              // H(tau0)
  double arrival_mean_anomaly = 0.0;     // on the target orbit, wrapped to [0, 2 pi)
  double arrival_true_anomaly = 0.0;     // wrapped to [0, 2 pi)
  double delta_theta = 0.0;  // angle of r(tauf) ahead of O (the initial orbit's point at tauf)
                             // about the initial orbit's angular momentum, in (-pi, pi]
  double arrival_curvature = 0.0;  // orbit: d2J/dl2 along the target orbit (> 0: a minimum)
  double revolutions = 0.0;  // angle swept by r about the initial angular momentum / (2 pi)
  bool continued = false;          // the solution is the homotopy's
  vec6 p0 = vec6::Zero();          // p(tau0)
  double tau0 = 0.0, tauf = 0.0;
  std::vector<std::string> stages;  // one line per stage
  std::vector<nonlinear_extremal> extremals;  // every start tried, in order; the solution is
                                              // the cheapest certified one

  // Along the solution, tau in [tau0, tauf] (clamped), normalised units: the thrust acceleration
  // a = p_v, the state (r, v), the costate (p_r, p_v), H. Throw std::logic_error when the
  // solution has no trajectory (a failed solve).
  [[nodiscard]] Eigen::Vector3d control(double tau) const;
  [[nodiscard]] vec6 state(double tau) const;
  [[nodiscard]] vec6 costate(double tau) const;
  [[nodiscard]] double hamiltonian_at(double tau) const;

  // Internal: [r; v; p_r; p_v; j], set by solve_nonlinear.
  std::shared_ptr<const ode::dense_trajectory<13>> m_path;

 private:
  [[nodiscard]] Eigen::Matrix<double, 13, 1> point(double tau) const;
};

// The optimal transfer with its quality report; never throws for numerical failure (the status
// and reason say it), throws primer::input_error for bad input.
nonlinear_solution solve_nonlinear(const nonlinear_problem& pb, const nonlinear_options& opt = {});

// The inverse-square extremal right-hand side z' = [v; g + p_v; -G p_v; -p_r] (mu = 1), for
// automatic-differentiation scalars too.
template <class S>
Eigen::Matrix<S, 12, 1> extremal_rhs(const Eigen::Matrix<S, 12, 1>& z) {
  using std::sqrt;
  const Eigen::Matrix<S, 3, 1> r = z.template head<3>();
  const Eigen::Matrix<S, 3, 1> pv = z.template tail<3>();
  const S r2 = r.squaredNorm();
  const S r3 = r2 * sqrt(r2);
  const S rp = r.dot(pv);
  Eigen::Matrix<S, 12, 1> dz;
  dz.template segment<3>(0) = z.template segment<3>(3);
  dz.template segment<3>(3) = pv - r / r3;
  dz.template segment<3>(6) = pv / r3 - r * (S(3.0) * rp / (r2 * r3));
  dz.template segment<3>(9) = -z.template segment<3>(6);
  return dz;
}

}  // namespace primer::transfer
