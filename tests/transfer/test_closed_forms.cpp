// The seed's closed forms of chapter 3 (primer/transfer/closed_forms.hpp) against the exact LQ
// solutions of the rotating-frame model (an independent computation: no closed form inside).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/rotating_frame.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

// At eps = 0 eqs. 3.11-3.12 are Hill's (Clohessy-Wiltshire) equations and the rotating-frame
// problem is the circle-to-circle transfer, for which eq. 3.75 and eq. 3.56 are exact: agreement
// to the integration accuracy (1e-10 relative allows for the Gramian's integration and the
// conditioning of its inverse at short T).
TEST(SeedClosedForms, Eq375IsTheExactCircleToCircleCost) {
  for (double T : {0.5, 1.0, pi, 5.0, 2 * pi, 10.0, 4 * pi}) {
    for (double tau0 : {0.0, 1.3, 4.0}) {
      rotating_frame_problem p;
      p.lambda = 0.1;
      p.T = T;
      p.tau0 = tau0;
      EXPECT_TRUE(near(rotating_frame_cost(p), circle_in_plane_cost(0.1, T), 1e-10)) << "T = " << T;
    }
  }
}

TEST(SeedClosedForms, Eq356IsTheExactOutOfPlaneCircleCostWithPeriodPi) {
  for (double T : {0.5, 2.0, pi, 7.0}) {
    for (double tau0 : {0.0, 1.3, 4.0}) {
      for (double phi1 : {0.0, 0.5 * pi, 2.0}) {
        rotating_frame_problem p;
        p.alpha = 0.05;
        p.phi1 = phi1;
        p.T = T;
        p.tau0 = tau0;
        const double j3 = solve_rotating_frame(p).cost_out_of_plane;
        EXPECT_TRUE(near(j3, circle_out_of_plane_cost(0.05, phi1, tau0, T), 1e-10)) << "T = " << T;
        p.tau0 = tau0 + pi;  // half a revolution later: the same cost (between circles)
        EXPECT_TRUE(near(solve_rotating_frame(p).cost_out_of_plane, j3, 1e-10));
      }
    }
  }
}

// Section 3.11 (c): the two linear theories agree at second order in the small parameters
// (lambda, eps, alpha); their difference is third order, so the relative difference of J falls
// linearly when all three are scaled down together (relative to the largest J over tau0: J
// comes close to 0 at some tau0 when lambda = eps). Eq. 3.74 vs the exact rotating-frame J,
// over a tau0 grid, for opposite apse lines (section 3.5b / 3.10a, second case) and a general
// non-coplanar case. (Here lambda of eq. 3.74 is Delta-a / a, of eq. 3.41 Delta-l / l; they differ
// by O(eps^2), which moves J at third order only.)
TEST(SeedClosedForms, Eq374AgreesWithTheExactRotatingFrameAtSecondOrder) {
  struct geometry {
    double E, psi, alpha_per_s, phi1;
  };
  for (const geometry g : {geometry{1.0, pi, 0.0, 0.0}, geometry{1.5, 0.7, 1.0, 0.5}}) {
    double rel[3];
    int k = 0;
    for (double s : {0.01, 0.005, 0.0025}) {
      double worst = 0.0;
      for (double T : {1.0, 0.8 * pi, 5.0}) {
        double diff = 0.0, scale = 0.0;
        for (int i = 0; i < 12; ++i) {
          rotating_frame_problem p;
          p.eps = s;
          p.lambda = s;
          p.E = g.E;
          p.psi = g.psi;
          p.alpha = g.alpha_per_s * s;
          p.phi1 = g.phi1;
          p.T = T;
          p.tau0 = i * pi / 6;
          elements_cost_parameters e;
          e.lambda = s;
          e.eps0 = s;
          e.E = g.E;
          e.omega_f = g.psi;
          e.i_f = p.alpha;
          e.Omega_f = g.phi1;
          e.tau0 = p.tau0;
          e.T = T;
          const double je = elements_cost(e), jr = rotating_frame_cost(p);
          diff = std::max(diff, std::abs(jr - je));
          scale = std::max(scale, je);
        }
        worst = std::max(worst, diff / scale);
      }
      rel[k++] = worst;
    }
    std::printf(
        "[ measured ] eq. 3.74 vs exact rotating frame, E = %g, psi = %g: max rel. diff "
        "%.3e, %.3e, %.3e at s = 0.01, 0.005, 0.0025\n",
        g.E, g.psi, rel[0], rel[1], rel[2]);
    // Measured constant: rel ~ 18 s for psi = pi (at T = 5, where J / s^2 is smallest, 0.17), so
    // the bound is 25 s; the orders are the test: ratio 2 per halving (a second-order mismatch
    // would give a ratio near 1).
    const double s0 = 0.01;
    for (int i = 0; i < 3; ++i) EXPECT_LT(rel[i], 25.0 * s0 / (1 << i));
    EXPECT_GT(rel[0] / rel[1], 1.6);
    EXPECT_LT(rel[0] / rel[1], 2.6);
    EXPECT_GT(rel[1] / rel[2], 1.6);
    EXPECT_LT(rel[1] / rel[2], 2.6);
  }
}

TEST(SeedClosedForms, DepartureRulesAndBadInput) {
  // Eq. 3.50 / 3.54 for T in the first and second revolution, reduced to [0, 2 pi).
  EXPECT_TRUE(near(*departure_rule_aligned(pi), 1.5 * pi, 1e-15));       // -pi/2
  EXPECT_TRUE(near(*departure_rule_aligned(3 * pi), 1.5 * pi, 1e-15));   // -3pi/2 + pi
  EXPECT_TRUE(near(*departure_rule_opposite(pi), 0.5 * pi, 1e-15));      // -pi/2 + pi
  EXPECT_TRUE(near(*departure_rule_opposite(3 * pi), 0.5 * pi, 1e-15));  // -3pi/2 + 2pi
  EXPECT_FALSE(departure_rule_aligned(2 * pi).has_value());
  EXPECT_FALSE(departure_rule_opposite(4 * pi).has_value());
  using primer::test::input_error_message;
  EXPECT_EQ(input_error_message([] { circle_in_plane_cost(0.1, 0.0); }),
            "circle_in_plane_cost: 'T' must be > 0, got 0");
  EXPECT_EQ(input_error_message([] { departure_rule_aligned(std::nan("")); }),
            "departure_rule_aligned: 'T' must be a finite number, got nan");
}

}  // namespace
