// The maximising control laws against brute-force maximisation of the Hamiltonian's control part.
#include "primer/pmp/control_law.hpp"

#include <gtest/gtest.h>

#include <random>

#include "primer/error.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::pmp::scalar_law;
using primer::test::near;
constexpr double inf = std::numeric_limits<double>::infinity();

// max over a fine grid of u in [lo, hi] of sigma u - l1 |u| - l2/2 u^2 (the independent answer).
double brute_force_argmax(double sigma, double lo, double hi, double l1, double l2) {
  const double a = std::isinf(lo) ? -50.0 : lo, b = std::isinf(hi) ? 50.0 : hi;
  double best = a, best_v = -inf;
  const int n = 200000;
  for (int k = 0; k <= n; ++k) {
    const double u = a + (b - a) * k / n;
    const double v = sigma * u - l1 * std::abs(u) - 0.5 * l2 * u * u;
    if (v > best_v) {
      best_v = v;
      best = u;
    }
  }
  return best;
}

struct law_case {
  const char* name;
  double lo, hi, l1, l2;
  int pieces;
};

TEST(ControlLaw, PieceCountsOfTheStandardSets) {
  const law_case cases[] = {
      {"bang-bang (eq 1.15)", -1, 1, 0, 0, 2},     {"on-off L1 fuel (eq 1.29)", -1, 1, 1, 0, 3},
      {"saturated linear", -1, 1, 0, 2, 3},        {"unbounded quadratic", -inf, inf, 0, 1, 1},
      {"L1 + quadratic in a box", -1, 1, 0.5, 2, 5}, {"throttle [0, 1] with L1", 0, 1, 0.3, 0, 2},
      {"throttle [0, 1] quadratic", 0, 1, 0, 1, 3},
  };
  for (const auto& c : cases) {
    const scalar_law law(c.lo, c.hi, c.l1, c.l2);
    EXPECT_EQ(law.piece_count(), c.pieces) << c.name;
  }
}

TEST(ControlLaw, MaximiserAgreesWithBruteForce) {
  const law_case cases[] = {
      {"bang-bang", -1, 1, 0, 0, 0},        {"on-off", -1, 1, 1, 0, 0},
      {"saturated", -2, 1.5, 0, 2, 0},      {"unbounded", -inf, inf, 0, 1.3, 0},
      {"L1 + quadratic", -1, 1, 0.5, 2, 0}, {"throttle L1", 0, 1, 0.3, 0, 0},
      {"throttle quadratic", 0, 1, 0, 1, 0},
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> us(-4.0, 4.0);
  for (const auto& c : cases) {
    const scalar_law law(c.lo, c.hi, c.l1, c.l2);
    for (int k = 0; k < 60; ++k) {
      const double sigma = us(rng);
      const double u = law.control(law.piece_of(sigma), sigma);
      const double grid_step = 4.0 * ((std::isinf(c.hi) ? 100.0 : c.hi - c.lo) / 200000);
      EXPECT_TRUE(near(u, brute_force_argmax(sigma, c.lo, c.hi, c.l1, c.l2), 0.0, grid_step))
          << c.name << " sigma " << sigma;
      EXPECT_EQ(law.violation(law.piece_of(sigma), sigma), 0.0);
    }
  }
}

TEST(ControlLaw, ViolationMeasuresDistanceOutsideThePiece) {
  const scalar_law law(-1, 1, 1, 0);  // pieces: (-inf,-1] -1, [-1,1] 0, [1,inf) +1
  EXPECT_DOUBLE_EQ(law.violation(1, 1.25), 0.25);
  EXPECT_DOUBLE_EQ(law.violation(2, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(law.violation(0, -3.0), 0.0);
}

TEST(ControlLaw, BadBoundsNameTheField) {
  try {
    scalar_law(0.5, 1.0, 0.0, 0.0, "u3");
    FAIL() << "accepted lo > 0";
  } catch (const primer::input_error& e) {
    EXPECT_STREQ(e.what(), "control 'u3': 'lower bound' must be <= 0, got 0.5");
  }
  EXPECT_THROW(scalar_law(-inf, inf, 1.0, 0.0), primer::input_error);  // linear cost, no bound
  EXPECT_THROW(scalar_law(-1, 1, -1.0, 0.0), primer::input_error);
  EXPECT_THROW(scalar_law(-1, 1, 0.0, std::nan("")), primer::input_error);
}

}  // namespace
