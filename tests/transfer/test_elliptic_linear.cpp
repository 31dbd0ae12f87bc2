// The Tschauner-Hempel model (primer/transfer/elliptic_linear.hpp): its state-transition matrix,
// integrated by the LQ engine, against differenced nonlinear two-body motion (orbit::propagate,
// Lagrange f and g) for a strongly eccentric reference orbit; and the LQ solve on it against a
// direct transcription.
#include <gtest/gtest.h>

#include <cstdio>

#include "primer/orbit/elements.hpp"
#include "primer/orbit/propagate.hpp"
#include "primer/transfer/elliptic_linear.hpp"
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

}  // namespace
