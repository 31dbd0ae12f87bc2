// The rotating-frame model of seed 000 chapter 3 (primer/transfer/rotating_frame.hpp):
// eq. 3.11-3.12 against the exact linearisation about a Kepler ellipse, the terminal
// conditions 3.41-3.42 against the exact geometry of two Kepler ellipses (Appendix IV), and the
// exact LQ solution against a direct transcription.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "primer/orbit/elements.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/transfer/rotating_frame.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"
#include "transcription.hpp"

namespace {

using primer::test::near;
using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

// The state of a vehicle on the target ellipse, Delta-theta ahead of O, in O's rotating frame,
// from exact Kepler orbits (mu = 1, l = 1): positions / l, velocities / (l n) with n the initial
// orbit's mean motion. The target: semilatus rectum 1 + lambda, eccentricity eps E, inclined by
// alpha about the line at true anomaly phi1 (initial) and phi2 = phi1 - psi (target), on the +k
// side after that line (k = i x j = -h): node at phi1 + pi, argument of perigee pi - phi2.
// (The angle from O to the vehicle is Delta-theta exactly when alpha = 0, to first order else.)
matrix<6> exact_relative_state(const rotating_frame_problem& p, double delta_theta) {
  using namespace primer::orbit;
  const double tf = p.tau0 + p.T;
  const double a0 = 1.0 / (1.0 - p.eps * p.eps);
  const double n = mean_motion(a0, 1.0);
  const double theta = true_from_mean(tf, p.eps);
  const state3 o = to_state(elements3{a0, p.eps, 0.0, 0.0, 0.0, theta}, 1.0);
  const double e2 = p.eps * p.E, phi2 = p.phi1 - p.psi;
  // alpha < 0: on the -k side after the line, i.e. an ascending node (about h) at phi1.
  const bool up = p.alpha >= 0.0;
  const state3 s = to_state(
      elements3{(1.0 + p.lambda) / (1.0 - e2 * e2), e2, std::abs(p.alpha),
                up ? p.phi1 + pi : p.phi1, up ? pi - phi2 : -phi2, theta + delta_theta - p.psi},
      1.0);
  const Eigen::Vector3d j = o.r.normalized();
  const Eigen::Vector3d hv = o.r.cross(o.v);
  const Eigen::Vector3d i = hv.normalized().cross(j);
  const Eigen::Vector3d k = i.cross(j);
  const Eigen::Vector3d omega = hv / o.r.squaredNorm();  // theta' about h
  const Eigen::Vector3d rho = s.r - o.r;
  const Eigen::Vector3d rho_dot = (s.v - o.v - omega.cross(rho)) / n;
  matrix<6> x;
  x << rho.dot(i), rho_dot.dot(i), rho.dot(j), rho_dot.dot(j), rho.dot(k), rho_dot.dot(k);
  return x;
}

// Relative error of eq. 3.41-3.42's linear coefficients against central differences of the
// exact geometry, for one eps: returns the largest absolute difference.
double terminal_coefficient_error(double eps) {
  double worst = 0.0;
  const double h = 1e-5;
  for (double tf : {0.4, 2.1, 3.9, 5.5}) {
    for (double psi : {0.0, 0.7, pi}) {
      rotating_frame_problem p;
      p.eps = eps;
      p.E = 1.6;
      p.psi = psi;
      p.phi1 = 1.1;
      p.tau0 = tf - 1.0;
      p.T = 1.0;
      // lambda = 0, Delta-theta = 0: the eps-only terms of eq. 3.41.
      const matrix<4> base = in_plane_terminal(p).base;
      worst =
          std::max(worst, (exact_relative_state(p, 0.0).head<4>() - base).cwiseAbs().maxCoeff());
      // d/dDelta-theta.
      const matrix<4> dth =
          (exact_relative_state(p, h) - exact_relative_state(p, -h)).head<4>() / (2 * h);
      worst = std::max(worst, (dth - in_plane_terminal(p).per_delta_theta).cwiseAbs().maxCoeff());
      // d/dlambda (eq. 3.41 is affine in lambda).
      rotating_frame_problem up = p, down = p;
      up.lambda = h;
      down.lambda = -h;
      const matrix<4> dl =
          (exact_relative_state(up, 0.0) - exact_relative_state(down, 0.0)).head<4>() / (2 * h);
      up.lambda = 1.0;
      const matrix<4> seed_dl = in_plane_terminal(up).base - base;
      worst = std::max(worst, (dl - seed_dl).cwiseAbs().maxCoeff());
      // d/dalpha, eq. 3.42 (linear in alpha).
      up = p;
      down = p;
      up.alpha = h;
      down.alpha = -h;
      const matrix<2> da =
          (exact_relative_state(up, 0.0) - exact_relative_state(down, 0.0)).tail<2>() / (2 * h);
      up.alpha = 1.0;
      worst = std::max(worst, (da - out_of_plane_terminal(up)).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

// Eqs. 3.41-3.42 are first order in eps: every coefficient (the eps-only terms, d/dDelta-theta,
// d/dlambda, d/dalpha) differs from the exact geometry by O(eps^2). A wrong first-order term
// would leave an O(eps) difference (ratio 2 on halving eps, not 4).
TEST(RotatingFrameTerminal, Eqs341And342AreTheExactGeometryToFirstOrderInEps) {
  const double e1 = terminal_coefficient_error(0.02), e2 = terminal_coefficient_error(0.01),
               e3 = terminal_coefficient_error(0.005);
  std::printf(
      "[ measured ] eqs. 3.41-3.42 vs exact geometry: max coefficient error %.3e, %.3e, %.3e "
      "(eps 0.02, 0.01, 0.005)\n",
      e1, e2, e3);
  EXPECT_LT(e1, 10.0 * 0.02 * 0.02);
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_GT(e2 / e3, 3.5);
  EXPECT_LT(e2 / e3, 4.5);
}

// Eq. 3.11-3.12 against the exact linearisation about the Kepler ellipse (docs/SEEDS.md):
//   x'' = -2 w y' - w' y + (w^2 - k) x,  y'' = 2 w x' + w' x + (w^2 + 2k) y,  z'' = -k z,
// w = dtheta/dtau, k = mu / (r^3 n^2), exact in eps: the model is its first order.
TEST(RotatingFrameModel, Eqs311And312AreTheFirstOrderOfTheExactLinearisation) {
  auto worst = [](double eps) {
    double err = 0.0;
    const double a = 1.0 / (1.0 - eps * eps), n = std::pow(a, -1.5);
    for (int s = 0; s < 16; ++s) {
      const double tau = 0.4 * s;
      const double th = primer::orbit::true_from_mean(tau, eps);
      const double r = 1.0 / (1.0 + eps * std::cos(th));
      const double w = 1.0 / (r * r * n);                                 // h / (r^2 n), h = 1
      const double wd = -2.0 * eps * std::sin(th) / (r * r * r * n * n);  // -2 h r' / (r^3 n^2)
      const double k = 1.0 / (r * r * r * n * n);
      matrix<4, 4> ex;
      ex << 0, 1, 0, 0, w * w - k, 0, -wd, -2 * w, 0, 0, 0, 1, wd, 2 * w, w * w + 2 * k, 0;
      err = std::max(err, (rotating_frame_in_plane{eps}.a(tau) - ex).cwiseAbs().maxCoeff());
      err = std::max(err, std::abs(rotating_frame_out_of_plane{eps}.a(tau)(1, 0) + k));
    }
    return err;
  };
  const double e1 = worst(0.02), e2 = worst(0.01);
  std::printf(
      "[ measured ] eqs. 3.11-3.12 vs exact linearisation: max |A - A_exact| %.3e, %.3e (eps 0.02, "
      "0.01)\n",
      e1, e2);
  EXPECT_LT(e1, 40.0 * 0.02 * 0.02);
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_LT(e1 / e2, 4.5);
}

TEST(RotatingFrame, ExactSolutionAgreesWithADirectTranscription) {
  rotating_frame_problem p;
  p.eps = 0.3;
  p.lambda = 0.05;
  p.E = 1.4;
  p.psi = 0.8;
  p.alpha = 0.03;
  p.phi1 = 0.6;
  p.tau0 = 1.2;
  p.T = 2.5;
  const auto sol = solve_rotating_frame(p);
  ASSERT_EQ(sol.summary.status, primer::solve::status::optimal) << sol.summary.reason;
  EXPECT_LT(sol.in_plane.terminal_residual, 1e-11);
  EXPECT_LT(sol.in_plane.transversality_residual, 1e-9);
  EXPECT_LT(sol.out_of_plane.terminal_residual, 1e-11);
  EXPECT_LT(sol.in_plane.cost_residual, 1e-9);
  EXPECT_TRUE(near(sol.cost, rotating_frame_cost(p), 1e-12));
  EXPECT_TRUE(near(sol.cost, sol.cost_in_plane + sol.cost_out_of_plane, 1e-15));
  // The arrival point: x(tauf) equals eq. 3.41 at the optimal Delta-theta.
  const auto target = in_plane_terminal(p);
  const matrix<4> xf = target.base + sol.delta_theta * target.per_delta_theta;
  EXPECT_LT((sol.state(p.tau0 + p.T).head<4>() - xf).norm(), 1e-10);
  EXPECT_LT(sol.state(p.tau0).norm(), 1e-15);
  const auto pin = in_plane_lq_problem(p);
  const auto pout = out_of_plane_lq_problem(p);
  const rotating_frame_in_plane mi{p.eps};
  const rotating_frame_out_of_plane mo{p.eps};
  const double e40 = primer::test::transcribe_lq(mi, pin, 40).cost +
                     primer::test::transcribe_lq(mo, pout, 40).cost - sol.cost;
  const auto t80 = primer::test::transcribe_lq(mi, pin, 80);
  const double e80 = t80.cost + primer::test::transcribe_lq(mo, pout, 80).cost - sol.cost;
  std::printf("[ measured ] J = %.12e, transcription excess %.3e (40 cells), %.3e (80 cells)\n",
              sol.cost, e40, e80);
  EXPECT_GT(e80, 0.0);
  EXPECT_GT(e40 / e80, 3.5);  // h^2
  EXPECT_LT(e40 / e80, 4.5);
  EXPECT_LT(e80 / sol.cost, 2e-3);
  EXPECT_TRUE(near(t80.q(0), sol.delta_theta, 1e-2));
}

// Regression: a 16-revolution transfer has a reduced Gramian of condition 5e10; the rounding of
// the projected equations (1.8e-7 relative) was judged "not reachable" although the Gramian has
// full rank. It is solvable, but only to about 1e-5 (J moves by 1e-5 relative between
// integration tolerances 1e-12 and 1e-14, the check propagation misses by 2e-5): reported as
// not_converged with the reason, and J close to the tighter solve.
TEST(RotatingFrame, LongTransferWithAnIllConditionedGramianIsNotCalledUnreachable) {
  rotating_frame_problem p;
  p.eps = 0.1;
  p.lambda = 0.1;
  p.alpha = 0.05;
  p.T = 100.0;
  p.tau0 = 0.3;
  const auto s = solve_rotating_frame(p);
  EXPECT_EQ(s.summary.status, primer::solve::status::not_converged) << s.summary.reason;
  EXPECT_NE(s.summary.reason.find("ill-conditioned"), std::string::npos) << s.summary.reason;
  EXPECT_GT(s.in_plane.gramian_condition, 1e9);
  EXPECT_EQ(s.in_plane.gramian_rank, 3);
  lq_options tight;
  tight.integration.rtol = 1e-14;
  tight.integration.atol = 1e-15;
  EXPECT_TRUE(near(s.cost, rotating_frame_cost(p, tight), 1e-4));
  // Ten revolutions fewer, the same problem is well within the tolerance.
  p.T = 30.0;
  EXPECT_EQ(solve_rotating_frame(p).summary.status, primer::solve::status::optimal);
}

TEST(RotatingFrame, BadInputNamesTheFieldTheRangeAndTheValue) {
  using primer::test::input_error_message;
  rotating_frame_problem p;
  p.eps = 1.0;
  EXPECT_EQ(input_error_message([&] { solve_rotating_frame(p); }),
            "rotating_frame: 'eps' must be in [0, 1), got 1");
  p.eps = 0.5;
  p.E = 2.5;
  EXPECT_EQ(input_error_message([&] { rotating_frame_cost(p); }),
            "rotating_frame: 'E' must be >= 0 with eps * E < 1 (eps = 0.5), got 2.5");
  p.E = 1.0;
  p.T = -1.0;
  EXPECT_EQ(input_error_message([&] { solve_rotating_frame(p); }),
            "rotating_frame: 'T' must be > 0, got -1");
  p.T = 1.0;
  p.lambda = std::nan("");
  EXPECT_EQ(input_error_message([&] { solve_rotating_frame(p); }),
            "rotating_frame: 'lambda' must be a finite number, got nan");
}

}  // namespace
