// The Tschauner-Hempel model (primer/transfer/elliptic_linear.hpp): its state-transition matrix,
// integrated by the LQ engine, against differenced nonlinear two-body motion (orbit::propagate,
// Lagrange f and g) for a strongly eccentric reference orbit; and the LQ solve on it against a
// direct transcription. The transfer model built on it (nonlinear.hpp, solve_elliptic_linear:
// problem files' model elliptic_linear) against the minimum over the target orbit computed here
// from the Gramian alone (integrated, not the closed form; at e = 0 Hill's equations of
// rotating_frame.hpp) with the target mapped into O's frame by this file's own frame, and its
// optimal control flown through the equations by another integrator (Boost.Odeint).
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/numeric/odeint.hpp>

#include <array>
#include <cstdio>
#include <numbers>

#include "primer/orbit/elements.hpp"
#include "primer/orbit/propagate.hpp"
#include "primer/transfer/elliptic_linear.hpp"
#include "primer/transfer/nonlinear.hpp"
#include "primer/transfer/rotating_frame.hpp"
#include "support/tolerance.hpp"
#include "transcription.hpp"

namespace {

using namespace primer::transfer;
using primer::orbit::state3;

// The frame of O (i along-track, j radial, k = -h) and its rate, at an inertial state of O.
struct frame {
  Eigen::Matrix3d axes;  // rows i, j, k
  Eigen::Vector3d omega;
  explicit frame(const state3& o) {
    const Eigen::Vector3d j = o.r.normalized();
    const Eigen::Vector3d h = o.r.cross(o.v);
    const Eigen::Vector3d i = h.normalized().cross(j);
    axes.row(0) = i;
    axes.row(1) = j;
    axes.row(2) = i.cross(j);
    omega = h / o.r.squaredNorm();
  }
};

// Reference orbit mu = 1, l = 1, eccentricity e; O at mean anomaly tau.
state3 reference(double e, double tau) {
  return primer::orbit::to_state(primer::orbit::elements3{1.0 / (1.0 - e * e), e, 0.0, 0.0, 0.0,
                                                          primer::orbit::true_from_mean(tau, e)},
                                 1.0);
}

// The rotating-frame state x (units l, l n) of the inertial state s relative to O, and back.
matrix<6> to_frame(const state3& o, const state3& s, double n) {
  const frame f(o);
  const Eigen::Vector3d rho = s.r - o.r;
  const Eigen::Vector3d rate = (s.v - o.v - f.omega.cross(rho)) / n;
  const Eigen::Vector3d p = f.axes * rho, v = f.axes * rate;
  return (matrix<6>() << p(0), v(0), p(1), v(1), p(2), v(2)).finished();
}
state3 from_frame(const state3& o, const matrix<6>& x, double n) {
  const frame f(o);
  const Eigen::Vector3d rho = f.axes.transpose() * Eigen::Vector3d(x(0), x(2), x(4));
  const Eigen::Vector3d rate = f.axes.transpose() * Eigen::Vector3d(x(1), x(3), x(5));
  return {o.r + rho, o.v + n * rate + f.omega.cross(rho)};
}

// Phi(tau0 + T, tau0) of the nonlinear relative motion by central differences of Kepler flows.
matrix<6, 6> differenced_transition(double e, double tau0, double T, double delta) {
  const double n = std::pow(1.0 - e * e, 1.5);
  const state3 o0 = reference(e, tau0), o1 = reference(e, tau0 + T);
  matrix<6, 6> phi;
  for (int c = 0; c < 6; ++c) {
    matrix<6> dx = matrix<6>::Zero();
    dx(c) = delta;
    const state3 up = primer::orbit::propagate(from_frame(o0, dx, n), T / n, 1.0);
    const state3 down = primer::orbit::propagate(from_frame(o0, -dx, n), T / n, 1.0);
    phi.col(c) = (to_frame(o1, up, n) - to_frame(o1, down, n)) / (2 * delta);
  }
  return phi;
}

// Central differences leave O(delta^2) of the nonlinearity (and 1e-16 / delta of rounding): if
// the model is the exact linearisation, the difference falls like delta^2 (16 when delta is
// quartered), for e = 0 .. 0.8, across perigee. The first-order model (eqs. 3.11-3.12) is shown
// for contrast: its error is O(e^2) and does not fall with delta.
TEST(EllipticLinear, TransitionMatrixIsTheLinearisedKeplerFlowForAnyEccentricity) {
  for (double e : {0.0, 0.3, 0.6, 0.8}) {
    const double tau0 = 5.9, T = 2.2;  // through perigee (tau = 2 pi)
    matrix<6, 6> phi, w;
    ASSERT_TRUE(detail::integrate_transition(elliptic_linear{e}, tau0, tau0 + T,
                                             lq_options{}.integration, phi, w));
    const matrix<6, 6> coarse = differenced_transition(e, tau0, T, 2e-5);
    const matrix<6, 6> fine = differenced_transition(e, tau0, T, 5e-6);
    const double err_coarse = (phi - coarse).norm() / coarse.norm();
    const double err_fine = (phi - fine).norm() / fine.norm();
    matrix<4, 4> p4, w4;
    detail::integrate_transition(rotating_frame_in_plane{e}, tau0, tau0 + T,
                                 lq_options{}.integration, p4, w4);
    const matrix<4, 4> ref4 = fine.topLeftCorner<4, 4>();
    std::printf(
        "[ measured ] e = %.1f: |Phi_TH - Phi_Kepler| / |Phi| = %.2e, %.2e (delta 2e-5, 5e-6); "
        "eqs. 3.11: %.2e\n",
        e, err_coarse, err_fine, (p4 - ref4).norm() / ref4.norm());
    EXPECT_LT(err_fine, 4e-9) << "e = " << e;
    EXPECT_GT(err_coarse / err_fine, 8.0) << "e = " << e;
  }
}

// The closed-form Phi(t, s) = Psi(t) Psi(s)^{-1} against the integrated one (RKF78 at 1e-14,
// independent of the closed form), over perigee and several revolutions, e = 0 ... 0.95; each
// column of Psi is also checked against the model's ODE by central differences in tau.
TEST(EllipticLinear, ClosedFormTransitionIsTheIntegratedOne) {
  for (double e : {0.0, 0.1, 0.3, 0.6, 0.8, 0.95}) {
    const elliptic_linear model{e};
    for (const auto& [tau0, T] : {std::pair{5.9, 2.2}, std::pair{0.3, 13.0}, std::pair{-1.0, 0.4}}) {
      matrix<6, 6> phi, w;
      primer::ode::options tight = lq_options{}.integration;
      tight.rtol = tight.atol = 1e-14;
      ASSERT_TRUE(detail::integrate_transition(model, tau0, tau0 + T, tight, phi, w));
      const matrix<6, 6> closed = model.transition(tau0 + T, tau0);
      const double err = (closed - phi).norm() / phi.norm();
      // e = 0.95 over two perigee passes: measured 1.3e-9 (the inverse of Psi(s) loses a digit).
      EXPECT_LT(err, e > 0.9 ? 1e-8 : 1e-9) << "e = " << e << ", tau0 = " << tau0 << ", T = " << T;
    }
    const double h = 1e-5;
    for (double tau : {0.2, 3.0, 6.1}) {
      const matrix<6, 6> d = (model.fundamental(tau + h) - model.fundamental(tau - h)) / (2 * h);
      const matrix<6, 6> f = model.a(tau) * model.fundamental(tau);
      EXPECT_LT((d - f).norm() / f.norm(), 1e-8) << "e = " << e << ", tau = " << tau;
    }
  }
}

// A rendezvous on the eccentric reference orbit (all six terminal components fixed): the exact
// LQ cost against a direct transcription, from above at h^2.
TEST(EllipticLinear, RendezvousAgreesWithADirectTranscription) {
  lq_problem<6> pb;
  pb.tau0 = 2.0;
  pb.T = 3.0;
  pb.x0 << 0.01, 0.0, -0.02, 0.005, 0.01, 0.0;
  pb.c = Eigen::Matrix<double, 6, 6>::Identity();
  pb.d = Eigen::VectorXd::Zero(6);
  pb.dq.resize(6, 0);
  const elliptic_linear model{0.6};
  const auto s = solve_lq(model, pb);
  ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
  EXPECT_LT(s.terminal_residual, 1e-11);
  EXPECT_LT(s.cost_residual, 1e-8);
  const double e40 = primer::test::transcribe_lq(model, pb, 40).cost - s.cost;
  const double e80 = primer::test::transcribe_lq(model, pb, 80).cost - s.cost;
  std::printf("[ measured ] e = 0.6 rendezvous: J = %.10e, transcription excess %.3e, %.3e\n",
              s.cost, e40, e80);
  EXPECT_GT(e80, 0.0);
  EXPECT_GT(e40 / e80, 3.5);
  EXPECT_LT(e40 / e80, 4.5);
}

// ---- The transfer model (solve_elliptic_linear) ----

constexpr double two_pi = 2 * std::numbers::pi;

// A state on an orbit of the problem, normalised (a0 = 1, mu = 1, so n0 = 1).
state3 on_orbit(const nonlinear_problem& pb, const orbit_elements& o, double mean_anomaly) {
  return primer::orbit::to_state(
      primer::orbit::elements3{o.a / pb.initial_orbit.a, o.e, o.i, o.raan, o.argp,
                               primer::orbit::true_from_mean(mean_anomaly, o.e)},
      1.0);
}

// W(tauf) of the linearisation about the initial orbit, integrated (RKF78 at 1e-13): Hill's
// equations of rotating_frame.hpp at e0 = 0 (eqs. 3.11-3.12 at eps = 0; rows x, x', y, y' and
// z, z' as in elliptic_linear), else elliptic_linear's a(tau), b(tau) (not its closed form).
matrix<6, 6> integrated_gramian(double e, double tau0, double tauf) {
  primer::ode::options tight = lq_options{}.integration;
  tight.rtol = tight.atol = 1e-13;
  matrix<6, 6> phi, w = matrix<6, 6>::Zero();
  if (e == 0.0) {
    matrix<4, 4> p4, w4;
    matrix<2, 2> p2, w2;
    EXPECT_TRUE(detail::integrate_transition(rotating_frame_in_plane{0.0}, tau0, tauf, tight, p4, w4));
    EXPECT_TRUE(detail::integrate_transition(rotating_frame_out_of_plane{0.0}, tau0, tauf, tight, p2, w2));
    w.topLeftCorner<4, 4>() = w4;
    w.bottomRightCorner<2, 2>() = w2;
  } else {
    EXPECT_TRUE(detail::integrate_transition(elliptic_linear{e}, tau0, tauf, tight, phi, w));
  }
  return w;
}

// From x(tau0) = 0 (the vehicle at O) to x(tauf) = d: J = d^T W^-1 d / 2. The target's point at
// mean anomaly m mapped into O(tauf)'s frame.
struct reference_transfer {
  nonlinear_problem pb;
  matrix<6, 6> w_inv;
  state3 o_f;
  matrix<6> d(double m) const { return to_frame(o_f, on_orbit(pb, pb.target_orbit, m), 1.0); }
  double cost(double m) const {
    const matrix<6> x = d(m);
    return 0.5 * x.dot(w_inv * x);
  }
  explicit reference_transfer(const nonlinear_problem& p)
      : pb(p),
        w_inv(integrated_gramian(p.initial_orbit.e, p.tau0, p.tau0 + p.T).inverse()),
        o_f(on_orbit(p, p.initial_orbit, p.tau0 + p.T)) {}
  // The orbit target: the global minimum over m by a 360-point scan and Brent's method.
  std::pair<double, double> minimum() const {
    double best = 1e300, arg = 0.0;
    for (int k = 0; k < 360; ++k)
      if (const double j = cost(two_pi * k / 360); j < best) best = j, arg = two_pi * k / 360;
    const auto r = boost::math::tools::brent_find_minima([this](double m) { return cost(m); },
                                                         arg - two_pi / 360, arg + two_pi / 360, 40);
    return {std::fmod(r.first + two_pi, two_pi), r.second};
  }
};

double circular_gap(double a, double b) { return std::abs(std::remainder(a - b, two_pi)); }

nonlinear_problem transfer_case(double e0, double lambda, double inclination) {
  nonlinear_problem pb;
  pb.initial_orbit = {1.0, e0, 0.2, 0.4, 1.1};
  pb.target_orbit = {1.0 + lambda, e0 + 0.3 * lambda, 0.2 + inclination, 0.5, 1.3};
  pb.T = 2.3;
  pb.tau0 = 5.5;  // through perigee
  return pb;
}

// The first-order target of the model (solve_elliptic_linear), computed here: first order in the
// equinoctial elements (a, e sin w~, e cos w~, tan(i/2) sin raan, tan(i/2) cos raan) and the mean
// longitude l = w~ + M, the seed's choice in eqs. 3.41-3.42 (linear in the eccentricity vector
// difference, exact in its angle psi): d = d/ds to_frame(X(q0 + s dq, l_O + s dl)) at s = 0 by
// central differences, with X from the classical elements (orbit::to_state) and this file's
// frame; D = d/dl to_frame(X(q0, l)) at l_O; dl = 0 for an orbit target.
struct first_order_target {
  matrix<6> d, D;
  first_order_target(const reference_transfer& ref, double dl) {
    const nonlinear_problem& pb = ref.pb;
    const double lo = pb.initial_orbit.raan + pb.initial_orbit.argp + pb.tau0 + pb.T, h = 1e-5;
    using vec5 = Eigen::Matrix<double, 5, 1>;
    auto equinoctial = [](const orbit_elements& o) {
      const double w = o.raan + o.argp, t = std::tan(o.i / 2);
      return (vec5() << o.a, o.e * std::sin(w), o.e * std::cos(w), t * std::sin(o.raan), t * std::cos(o.raan))
          .finished();
    };
    const vec5 q0 = equinoctial(pb.initial_orbit), dq = equinoctial(pb.target_orbit) - q0;
    auto state = [&](const vec5& q, double l) {
      const double e = std::hypot(q(1), q(2)), w = std::atan2(q(1), q(2));
      const double raan = std::atan2(q(3), q(4)), i = 2 * std::atan(std::hypot(q(3), q(4)));
      return to_frame(ref.o_f, on_orbit(pb, orbit_elements{q(0), e, i, raan, w - raan}, l - w), 1.0);
    };
    d = (state(q0 + h * dq, lo + h * dl) - state(q0 - h * dq, lo - h * dl)) / (2 * h);
    D = (state(q0, lo + h) - state(q0, lo - h)) / (2 * h);
  }
  // min over dl of J = (d + D dl)^T W^-1 (d + D dl) / 2: (J, dl).
  std::pair<double, double> minimum(const matrix<6, 6>& w_inv) const {
    const double dl = -D.dot(w_inv * d) / D.dot(w_inv * D);
    const matrix<6> x = d + D * dl;
    return {0.5 * x.dot(w_inv * x), dl};
  }
};

double eq_3_75(double lambda, double T) {
  const double s = std::sin(T / 2);
  return lambda * lambda * (5 * T + 3 * std::sin(T)) / (8 * (5 * T * T + 3 * T * std::sin(T) - 32 * s * s));
}
double eq_3_56(double alpha, double phi1, double tau0, double T) {
  return alpha * alpha * (T - std::sin(T) * std::cos(2 * (phi1 - tau0) - T)) / (T * T - std::sin(T) * std::sin(T));
}

// Circles (e0 = 0): Gobetz's eq. 3.75 for the radius ratio plus eq. 3.56 for the inclination (the
// line of intersection at the node, phi1 = raan - the initial perigee's longitude), written out
// here; the model is exactly the linear theory of the seed there, with alpha = 2 tan(i/2) (first
// order in tan(i/2), the equinoctial element; i itself differs at third order, 8e-6 relative at
// i = 0.01).
TEST(EllipticLinearTransfer, CirclesAreEq375PlusEq356) {
  for (const auto& [i, node] : {std::pair{0.0, 0.0}, std::pair{0.01, 0.7}}) {
    for (double T : {1.0, 4.71238898038469, 9.0}) {
      nonlinear_problem pb;
      pb.target_orbit = {1.02, 0.0, i, node, 0.0};
      pb.T = T;
      pb.tau0 = 0.3;
      const elliptic_linear_solution s = solve_elliptic_linear(pb);
      ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
      const double alpha = 2 * std::tan(i / 2);
      EXPECT_TRUE(primer::test::near(s.cost, eq_3_75(0.02, T) + eq_3_56(alpha, node, pb.tau0, T), 1e-9)) << T;
      EXPECT_LT(s.terminal_residual, 1e-12);
      EXPECT_LT(s.transversality_residual, 1e-9);
    }
  }
}

// Whole revolutions (T = 2 pi, 4 pi), a change of the semi-major axis alone (same e, same apse
// line, coplanar), arrival point free: to first order the cost is Delta-a^2 / (2 W_aa) when the
// Gramian's cross terms between a and the other elements vanish over whole periods, with
// W_aa = int |da/dv|^2 dt = int (2 a^2 v / mu)^2 dt = 4 a^4 T <v^2> / mu^2 and the time average
// <v^2> = mu / a of every Kepler orbit (virial theorem): W_aa = 4 T (a0 = mu = 1), so
// J = lambda^2 / (8 T), whatever e0 and tau0. It is eq. 3.75 at T = 2 n pi (sin T = 0), which the
// seed's theory reaches only to first order in eps (its J^1 vanishes at T = 2 n pi, sec. 3.5a).
// Off whole periods the same transfer depends on e0 and tau0 (checked, so that the equality above
// is not the model ignoring e0).
TEST(EllipticLinearTransfer, WholeRevolutionsChangeTheSemiMajorAxisAtTheCircularCostForAnyEccentricity) {
  const double lambda = 0.05;
  for (const double e0 : {0.2, 0.6}) {
    for (const double tau0 : {0.0, 1.3}) {
      for (const double T : {two_pi, 2 * two_pi, 5.0}) {
        nonlinear_problem pb;
        pb.initial_orbit = {1.0, e0, 0.0, 0.0, 0.0};
        pb.target_orbit = {1.0 + lambda, e0, 0.0, 0.0, 0.0};
        pb.T = T;
        pb.tau0 = tau0;
        const elliptic_linear_solution s = solve_elliptic_linear(pb);
        ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
        const double whole = lambda * lambda / (8 * T);
        if (T == 5.0)
          EXPECT_GT(std::abs(s.cost / eq_3_75(lambda, T) - 1), 1e-3) << "e0 = " << e0 << ", tau0 = " << tau0;
        else
          EXPECT_TRUE(primer::test::near(s.cost, whole, 1e-9)) << "e0 = " << e0 << ", tau0 = " << tau0 << ", T = " << T;
      }
    }
  }
}

// Ellipses (e0 = 0.3, 0.7, through perigee, non-coplanar): the J and arrival angle of the
// first-order target computed here with the Gramian integrated from a(tau) (not the closed form);
// a rendezvous likewise (dl: the body's mean longitude at tauf past O's).
TEST(EllipticLinearTransfer, EllipsesAreTheGramianQuadraticFormOfTheFirstOrderTarget) {
  for (const double e0 : {0.3, 0.7}) {
    const nonlinear_problem pb = transfer_case(e0, 0.05, 0.03);
    const elliptic_linear_solution s = solve_elliptic_linear(pb);
    ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
    const reference_transfer ref(pb);
    const auto [j, dl] = first_order_target(ref, 0.0).minimum(ref.w_inv);
    std::printf("[ measured ] e0 = %.1f: J = %.12e (reference %.12e), dl = %.9f (%.9f)\n", e0, s.cost, j,
                s.arrival_angle, dl);
    EXPECT_TRUE(primer::test::near(s.cost, j, 1e-8)) << "e0 = " << e0;
    EXPECT_NEAR(s.arrival_angle, dl, 1e-7) << "e0 = " << e0;
    EXPECT_LT(s.terminal_residual, 1e-10);
    EXPECT_LT(s.transversality_residual, 1e-9);
    nonlinear_problem rdv = pb;
    rdv.target = transfer_target::rendezvous;
    rdv.target_phase = 0.4;
    const elliptic_linear_solution r = solve_elliptic_linear(rdv);
    ASSERT_EQ(r.summary.status, primer::solve::status::optimal) << r.summary.reason;
    const double n_t = std::pow(rdv.target_orbit.a, -1.5);
    const double w0 = pb.initial_orbit.raan + pb.initial_orbit.argp, w1 = pb.target_orbit.raan + pb.target_orbit.argp;
    const double dlb = std::remainder(w1 + rdv.target_phase + n_t * (rdv.tau0 + rdv.T) - w0 - (rdv.tau0 + rdv.T), two_pi);
    const first_order_target t(ref, dlb);
    EXPECT_TRUE(primer::test::near(r.cost, 0.5 * t.d.dot(ref.w_inv * t.d), 1e-8)) << "e0 = " << e0;
  }
}

// The linear start of the nonlinear model (solve_linear_start, the same linear dynamics to the
// exact target orbit): the minimum over the target orbit of the linear rendezvous J, at the same
// arrival point; at e0 = 0 through Hill's equations, else the model's a(tau) integrated.
TEST(EllipticLinearTransfer, LinearStartIsTheMinimumOverTheExactTargetOrbit) {
  for (const double e0 : {0.0, 0.3, 0.7}) {
    const nonlinear_problem pb = transfer_case(e0, 0.05, 0.03);
    const linear_start s = solve_linear_start(pb);
    ASSERT_EQ(s.status, primer::solve::status::optimal) << s.reason;
    const reference_transfer ref(pb);
    const auto [m, j] = ref.minimum();
    const double ms = s.arrival_longitude - pb.target_orbit.raan - pb.target_orbit.argp;
    std::printf("[ measured ] e0 = %.1f: start J = %.12e (reference %.12e), arrival M = %.9f (%.9f), "
                "%d Newton steps\n", e0, s.cost, j, ms, m, s.arrival_iterations);
    EXPECT_TRUE(primer::test::near(s.cost, j, 1e-9)) << "e0 = " << e0;
    EXPECT_LT(circular_gap(ms, m), 1e-6) << "e0 = " << e0;
    EXPECT_TRUE(s.arrival_converged);
    // d2J/dl2 against central differences of the reference J.
    const double h = 1e-3;
    const double curvature = (ref.cost(m + h) - 2 * ref.cost(m) + ref.cost(m - h)) / (h * h);
    EXPECT_TRUE(primer::test::near(s.arrival_curvature, curvature, 1e-5));
    nonlinear_problem rdv = pb;
    rdv.target = transfer_target::rendezvous;
    rdv.target_phase = 0.4;
    const double n_t = std::pow(rdv.target_orbit.a, -1.5);
    EXPECT_TRUE(primer::test::near(solve_linear_start(rdv).cost, ref.cost(0.4 + n_t * (pb.tau0 + pb.T)), 1e-9));
  }
}

// The optimal control u(tau) of the model flown through x' = A x + B u by Dormand-Prince 5(4)
// from x = 0 reaches the first-order target computed here at the reported arrival angle; J by
// Gauss-Legendre quadrature of |u|^2 / 2 is the reported J.
TEST(EllipticLinearTransfer, OptimalControlFlownThroughTheEquationsReachesTheTarget) {
  namespace odeint = boost::numeric::odeint;
  const nonlinear_problem pb = transfer_case(0.6, 0.05, 0.03);
  const elliptic_linear_solution s = solve_elliptic_linear(pb);
  ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
  const elliptic_linear model{pb.initial_orbit.e};
  using state = std::array<double, 6>;
  state x{};
  auto sys = [&](const state& y, state& dy, double t) {
    const matrix<6> v = Eigen::Map<const matrix<6>>(y.data());
    Eigen::Map<matrix<6>>(dy.data()) = model.a(t) * v + model.b(t) * s.control(t);
  };
  odeint::integrate_adaptive(odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_dopri5<state>()),
                             sys, x, s.tau0, s.tauf, 1e-3);
  const matrix<6> xf = Eigen::Map<const matrix<6>>(x.data());
  const first_order_target t(reference_transfer(pb), 0.0);
  const matrix<6> target = t.d + t.D * s.arrival_angle;
  EXPECT_LT((xf - target).norm() / target.norm(), 1e-7) << (xf - target).transpose();
  using rule = boost::math::quadrature::gauss<double, 30>;
  double j = 0.0;
  constexpr int panels = 8;
  for (int k = 0; k < panels; ++k) {
    const double a = s.tau0 + (s.tauf - s.tau0) * k / panels, b = a + (s.tauf - s.tau0) / panels;
    j += rule::integrate([&](double t) { return 0.5 * s.control(t).squaredNorm(); }, a, b);
  }
  EXPECT_TRUE(primer::test::near(j, s.cost, 1e-9));
}

}  // namespace
