// The orbital-element model of seed 000 sections 3.6-3.10 (primer/transfer/element_model.hpp):
// eq. 3.65's thrust terms against the exact sensitivity of the osculating elements of a Kepler
// orbit, the closed forms 3.73-3.75 against the exact LQ solution of eq. 3.65, and the cases of
// section 3.10 (Figs. 3.15-3.18, the special case 3.10a) against the rotating-frame theory.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "primer/orbit/elements.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/element_model.hpp"
#include "primer/transfer/seed_expansion.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

// The element state (x1, x3, x4, x5, x6) of eq. 3.59 of an inertial state (mu = 1), from the
// eccentricity vector e = v x h - r/|r| and the unit normal h/|h| = (sin i sin Omega,
// -sin i cos Omega, cos i) in the initial orbit's frame (x towards its perigee, z along its h).
Eigen::Matrix<double, 5, 1> element_state(const primer::orbit::state3& s) {
  const Eigen::Vector3d h = s.r.cross(s.v);
  const Eigen::Vector3d e = s.v.cross(h) - s.r.normalized();
  const double a = 1.0 / (2.0 / s.r.norm() - s.v.squaredNorm());
  const Eigen::Vector3d n = h.normalized();
  Eigen::Matrix<double, 5, 1> x;
  x << a - 1.0, e(1), e(0), n(0), -n(1);  // a0 = 1
  return x;
}

// Eq. 3.65's B(tau) against d(elements)/d(Delta v) of the exact Kepler orbit, by central
// differences of an impulse in the frame (i along-track, j radial, k = -h), on the initial orbit
// (a0 = 1, eccentricity e0) at mean anomaly tau, per unit of a0 n. Returns max |B - B_exact|.
double thrust_matrix_error(double e0) {
  using namespace primer::orbit;
  double worst = 0.0;
  const double d = 1e-6;
  for (double tau : {0.3, 1.7, 3.0, 4.4, 5.9}) {
    const state3 o = to_state(elements3{1.0, e0, 0.0, 0.0, 0.0, true_from_mean(tau, e0)}, 1.0);
    const Eigen::Vector3d j = o.r.normalized();
    const Eigen::Vector3d hz = o.r.cross(o.v).normalized();
    const Eigen::Vector3d i = hz.cross(j);
    const Eigen::Vector3d k = i.cross(j);
    const Eigen::Vector3d dirs[3] = {i, j, k};
    Eigen::Matrix<double, 5, 3> fd;
    for (int c = 0; c < 3; ++c) {
      state3 up = o, down = o;
      up.v += d * dirs[c];
      down.v -= d * dirs[c];
      fd.col(c) = (element_state(up) - element_state(down)) / (2 * d);
    }
    const matrix<6, 3> b = element_linear_model{}.b(tau);
    Eigen::Matrix<double, 5, 3> seed;
    seed << b.row(0), b.row(2), b.row(3), b.row(4), b.row(5);
    worst = std::max(worst, (seed - fd).cwiseAbs().maxCoeff());
  }
  return worst;
}

// The thrust terms of eq. 3.65 are the exact sensitivities for a circular initial orbit and
// differ by O(eps0) otherwise (the seed drops the eps0-terms, section 3.11 (a)): ratio 2.
TEST(ElementModel, Eq365ThrustTermsAreTheKeplerSensitivitiesAtZeroEccentricity) {
  const double e0 = thrust_matrix_error(0.0), e1 = thrust_matrix_error(0.02),
               e2 = thrust_matrix_error(0.01);
  std::printf(
      "[ measured ] eq. 3.65 B vs Kepler sensitivities: max error %.2e (eps0 = 0), %.3e, %.3e "
      "(eps0 = 0.02, 0.01)\n",
      e0, e1, e2);
  EXPECT_LT(e0, 1e-8);
  EXPECT_GT(e1 / e2, 1.8);
  EXPECT_LT(e1 / e2, 2.2);
}

element_problem random_problem(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  element_problem p;
  p.lambda = 0.2 * (u(rng) - 0.5);
  p.eps0 = 0.2 * u(rng);
  p.E = 2.0 * u(rng);
  p.omega_f = 2 * pi * u(rng);
  p.i_f = 0.1 * u(rng);
  p.Omega_f = 2 * pi * u(rng);
  p.T = 0.5 + 12.0 * u(rng);
  p.tau0 = 2 * pi * u(rng);
  return p;
}

// Eqs. 3.73-3.74 are the exact optimum of eq. 3.65 with eqs. 3.70-3.72: against the LQ engine
// (transition matrix and Gramian, no closed form inside) on random problems.
TEST(ElementModel, ClosedFormsEq373And374AreTheExactLqOptimum) {
  std::mt19937 rng(7);
  double worst_j = 0.0, worst_u = 0.0;
  for (int k = 0; k < 20; ++k) {
    const element_problem p = random_problem(rng);
    const element_solution s = solve_elements(p);
    ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
    EXPECT_LT(s.lq.terminal_residual, 1e-12);
    worst_j = std::max(worst_j, std::abs(s.cost - element_cost_closed_form(p)) / s.cost);
    EXPECT_TRUE(near(s.cost, s.cost_in_plane + s.cost_out_of_plane, 1e-13));
    double umax = 0.0, du = 0.0;
    for (double f : {0.0, 0.2, 0.45, 0.7, 1.0}) {
      const double tau = p.tau0 + f * p.T;
      umax = std::max(umax, s.control(tau).norm());
      du = std::max(du, (s.control(tau) - element_control_closed_form(p, tau)).norm());
    }
    worst_u = std::max(worst_u, du / umax);
  }
  std::printf("[ measured ] eqs. 3.73-3.74 vs exact LQ: max rel. J error %.2e, control %.2e\n",
              worst_j, worst_u);
  EXPECT_LT(worst_j, 1e-10);
  EXPECT_LT(worst_u, 1e-9);
}

// Section 3.10a, first case (E = 1, varpi_f = 0): eq. 3.74 reduces to eq. 3.75, independent of
// tau0 and of eps0 (the element method loses the eccentricity effect), while the rotating-frame
// theory keeps a first-order term J^1 that varies with tau0 (Fig. 3.3).
TEST(SeedSection310a, AlignedEllipsesLoseTheEccentricityEffect) {
  const double lambda = 0.1, eps0 = 0.2;
  for (double T : {pi, 5.0}) {
    double j_lo = 1e300, j_hi = 0.0, j1_lo = 1e300, j1_hi = -1e300;
    for (int i = 0; i < 12; ++i) {
      element_problem p;
      p.lambda = lambda;
      p.eps0 = eps0;
      p.T = T;
      p.tau0 = i * pi / 6;
      const double j = solve_elements(p).cost;
      j_lo = std::min(j_lo, j);
      j_hi = std::max(j_hi, j);
      rotating_frame_problem r;
      r.eps = eps0;
      r.lambda = lambda;
      r.T = T;
      r.tau0 = p.tau0;
      const auto seed = solve_seed_expansion(r);
      j1_lo = std::min(j1_lo, seed.J1);
      j1_hi = std::max(j1_hi, seed.J1);
      EXPECT_TRUE(near(j, seed.J0, 1e-10));  // = J^0 of eq. 3.76
    }
    std::printf(
        "[ measured ] sec. 3.10a, T = %.4f: element J/lambda^2 in [%.9f, %.9f] (eq. 3.75: %.9f); "
        "rotating-frame J1/lambda^2 in [%.5f, %.5f]\n",
        T, j_lo / (lambda * lambda), j_hi / (lambda * lambda),
        circle_in_plane_cost(lambda, T) / (lambda * lambda), j1_lo / (lambda * lambda),
        j1_hi / (lambda * lambda));
    EXPECT_TRUE(near(j_lo, circle_in_plane_cost(lambda, T), 1e-10));
    EXPECT_TRUE(near(j_hi, circle_in_plane_cost(lambda, T), 1e-10));
    EXPECT_GT(j1_hi - j1_lo, 0.1 * j_hi);
  }
}

// Section 3.10a, second case (E = 1, varpi_f = pi, eps0 = lambda; Fig. 3.15 against Fig. 3.8):
// "the discrepancy between J of eq. 3.74 and that of eq. 3.76 is due to disregard of terms of
// order eps0^2 in the previous analysis". The dropped term eps^2 J^2 is the exact rotating-frame
// J at lambda = 0 (then J^0 = J^1 = 0); with it, the two theories agree at second order: the
// remainder J_elements - (J^0 + eps J^1) - eps^2 J^2 is third order (relative O(s), ratio 2).
TEST(SeedSection310a, OppositeEllipsesDiscrepancyIsTheEpsSquaredTerm) {
  for (double T : {2.0, pi}) {
    double rel[2], gap[2];
    int k = 0;
    for (double s : {0.01, 0.005}) {
      double worst = 0.0, worst_gap = 0.0, scale = 0.0;
      for (int i = 0; i < 12; ++i) {
        element_problem p;
        p.lambda = s;
        p.eps0 = s;
        p.omega_f = pi;
        p.T = T;
        p.tau0 = i * pi / 6;
        const double je = solve_elements(p).cost;
        rotating_frame_problem r;
        r.eps = s;
        r.lambda = s;
        r.psi = pi;
        r.T = T;
        r.tau0 = p.tau0;
        const double js = solve_seed_expansion(r).cost;
        r.lambda = 0.0;
        const double j2 = rotating_frame_cost(r);  // eps^2 J^2 + O(eps^3)
        worst = std::max(worst, std::abs(je - js - j2));
        worst_gap = std::max(worst_gap, std::abs(je - js));
        scale = std::max(scale, je);
      }
      rel[k] = worst / scale;
      gap[k++] = worst_gap / scale;
    }
    std::printf(
        "[ measured ] Fig. 3.15 vs 3.8, T = %.4f: max |J_el - J_seed| / max J = %.3e, %.3e; after "
        "adding eps^2 J^2: %.3e, %.3e (s = 0.01, 0.005)\n",
        T, gap[0], gap[1], rel[0], rel[1]);
    EXPECT_GT(gap[1], 0.1);  // a second-order discrepancy: it does not fall with s
    EXPECT_GT(rel[0] / rel[1], 1.7);
    EXPECT_LT(rel[0] / rel[1], 2.4);
  }
}

// Section 3.10b (Fig. 3.18: i_f = lambda, Omega_f = pi/2, varpi_f = 0, E = 1, eps0 = 0.2): the
// element method's J is J^0 of the rotating-frame theory (in-plane eq. 3.75, out-of-plane eq. 3.56
// = J3^0, with alpha = i_f, phi1 = Omega_f), so the "slight disagreement" of Fig. 3.18 with the
// solid line (Fig. 3.12) is exactly eps0 J^1.
TEST(SeedSection310b, Figure318ElementCostIsTheZeroOrderRotatingFrameCost) {
  const double lambda = 0.1, eps0 = 0.2;
  for (double T : {pi, 5.0}) {
    double lo = 1e300, hi = 0.0, worst = 0.0;
    for (int i = 0; i < 12; ++i) {
      element_problem p;
      p.lambda = lambda;
      p.eps0 = eps0;
      p.i_f = lambda;
      p.Omega_f = 0.5 * pi;
      p.T = T;
      p.tau0 = i * pi / 6;
      const element_solution e = solve_elements(p);
      rotating_frame_problem r;
      r.eps = eps0;
      r.lambda = lambda;
      r.alpha = lambda;
      r.phi1 = 0.5 * pi;
      r.T = T;
      r.tau0 = p.tau0;
      const auto s = solve_seed_expansion(r);
      EXPECT_TRUE(near(e.cost_out_of_plane, s.J0_out_of_plane, 1e-10));
      EXPECT_TRUE(
          near(e.cost_out_of_plane, circle_out_of_plane_cost(lambda, 0.5 * pi, p.tau0, T), 1e-10));
      EXPECT_TRUE(near(s.cost - e.cost, eps0 * s.J1, 1e-9, 1e-15));
      lo = std::min(lo, e.cost);
      hi = std::max(hi, e.cost);
      worst = std::max(worst, std::abs(s.cost - e.cost) / e.cost);
    }
    std::printf(
        "[ measured ] Fig. 3.18, T = %.4f: element J/lambda^2 in [%.6f, %.6f]; max |J_seed - J_el| "
        "/ J_el = %.3f\n",
        T, lo / (lambda * lambda), hi / (lambda * lambda), worst);
  }
}

// Figs. 3.16-3.17 (i_f = 0, varpi_f = pi, E = 1, eps0 = lambda, T = pi, tau0 = 0): the controls
// are eq. 3.73 and the osculating elements go from the initial orbit to the target one.
TEST(SeedSection310a, Figures316And317ControlsAndElementHistory) {
  element_problem p;
  p.lambda = 0.1;
  p.eps0 = 0.1;
  p.omega_f = pi;
  p.T = pi;
  const element_solution s = solve_elements(p);
  ASSERT_EQ(s.summary.status, primer::solve::status::optimal);
  double e_min = 1e300;
  for (int i = 0; i <= 40; ++i) {
    const double tau = p.T * i / 40;
    EXPECT_LT((s.control(tau) - element_control_closed_form(p, tau)).norm(), 1e-9);
    e_min = std::min(e_min, s.elements(tau).e);
  }
  const osculating_elements a = s.elements(0.0), b = s.elements(p.T);
  EXPECT_NEAR(a.a_ratio, 0.0, 1e-15);
  EXPECT_NEAR(a.e, p.eps0, 1e-15);
  EXPECT_NEAR(a.varpi, 0.0, 1e-15);
  EXPECT_NEAR(b.a_ratio / p.lambda, 1.0, 1e-10);
  EXPECT_NEAR(b.e / p.eps0, 1.0, 1e-9);
  EXPECT_NEAR(std::abs(b.varpi) / pi, 1.0, 1e-9);
  std::printf("[ measured ] Fig. 3.17: min e/eps0 along the transfer %.4f; J/lambda^2 = %.6f\n",
              e_min / p.eps0, s.cost / (p.lambda * p.lambda));
  // Without thrust the along-track displacement stays 0 (the drift of eq. 3.65 cancels).
  element_problem rest;
  rest.eps0 = 0.1;
  rest.E = 1.0;
  const element_solution r = solve_elements(rest);
  matrix<6> x0;
  x0 << 0.0, 0.0, 0.0, rest.eps0, 0.0, 0.0;
  EXPECT_LT((r.state(1.3) - x0).norm(), 1e-10);  // the check propagation integrates x2 to 1e-12
  EXPECT_LT(r.cost, 1e-30);
}

// Eq. 3.78 (Mars to Earth with eqs. 3.77: lambda = -0.344, eps0 = 0.093, E = 0, i_f = 0) is eq.
// 3.74 with those values, its coefficients rounded to three digits.
TEST(SeedSection310c, Eq378IsEq374WithTheMarsEarthParameters) {
  for (double T : {1.0, 2.5, 4.0}) {
    for (double tau0 : {0.0, 2.0, 4.5}) {
      const double st = std::sin(T), sh = std::sin(0.5 * T), a = 5 * T - 3 * st;
      const double printed = (0.413 * T * T - 0.133 * st * st - 0.138 * sh * sh -
                              0.128 * a * sh * std::cos(tau0 + 0.5 * T) -
                              0.009 * (3 * T * st - 16 * sh * sh) * std::cos(2 * tau0 + T)) /
                             (a * (5 * T * T + 3 * T * st - 32 * sh * sh));
      element_problem p;
      p.lambda = -0.344;
      p.eps0 = 0.093;
      p.E = 0.0;
      p.T = T;
      p.tau0 = tau0;
      EXPECT_TRUE(near(printed, solve_elements(p).cost, 5e-3)) << "T " << T << " tau0 " << tau0;
    }
  }
}

TEST(ElementModel, BadInputNamesTheField) {
  using primer::test::input_error_message;
  element_problem p;
  p.eps0 = 1.2;
  EXPECT_EQ(input_error_message([&] { solve_elements(p); }),
            "elements: 'eps0' must be in [0, 1), got 1.2");
  p.eps0 = 0.1;
  p.T = -2.0;
  EXPECT_EQ(input_error_message([&] { element_control_closed_form(p, 0.0); }),
            "elements: 'T' must be > 0, got -2");
  p.T = 1.0;
  p.lambda = -1.0;
  EXPECT_EQ(input_error_message([&] { element_cost_closed_form(p); }),
            "elements: 'lambda' must be > -1, got -1");
}

}  // namespace
