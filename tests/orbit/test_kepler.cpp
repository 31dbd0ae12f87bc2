#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer::orbit;
using primer::test::eps;
using primer::test::near;
constexpr double pi = std::numbers::pi;

const std::vector<double> eccentricities = {
    0,    1e-12, 0.01,     0.1,      0.5,       0.9,
    0.99, 0.999, 1 - 1e-6, 1 - 1e-9, 1 - 1e-12, std::nextafter(1.0, 0.0)};

// Hard spots (tiny M, both sides of pi, far revolutions), a dense sweep of [0, 2 pi), and their
// negatives.
std::vector<double> mean_anomalies() {
  std::vector<double> m = {0,      1e-300,
                           1e-200, 1e-100,
                           1e-30,  1e-12,
                           1e-9,   1e-6,
                           1e-3,   0.1,
                           1,      pi / 2,
                           3,      std::nextafter(pi, 0),
                           pi,     std::nextafter(pi, 4),
                           4,      2 * pi - 1e-9};
  for (int k = 0; k < 400; ++k) m.push_back(2 * pi * (k + 0.5) / 400);
  for (const double revolutions : {1.0, 7.0, 1e3, 1e6, 1e12}) {
    for (const double offset : {-1.0, -1e-9, 0.0, 1e-9, 1.0, pi}) {
      m.push_back(2 * pi * revolutions + offset);
    }
  }
  const auto positive = m.size();
  for (std::size_t k = 0; k < positive; ++k) m.push_back(-m[k]);
  return m;
}

// Independent reference: c1 x + c3 (x - sin x) + c2 (1 - cos x) = target solved by bisection in
// long double (11 more bits than double), with its own Taylor series for x - sin x and 1 - cos x.
// Ordinary Kepler's equation is c1 = 1 - e, c3 = e, c2 = 0.
long double bisect(long double target, long double c1, long double c3, long double c2) {
  const auto f = [&](long double x) {
    long double x_minus_sin = x - std::sin(x), one_minus_cos = 1 - std::cos(x);
    if (std::fabs(x) < 1) {
      long double term3 = x * x * x / 6, term2 = x * x / 2;
      x_minus_sin = one_minus_cos = 0;
      for (int k = 1; k < 14; ++k) {
        x_minus_sin += term3;
        one_minus_cos += term2;
        term3 *= -x * x / ((2 * k + 2) * (2 * k + 3));
        term2 *= -x * x / ((2 * k + 1) * (2 * k + 2));
      }
    }
    return c1 * x + c3 * x_minus_sin + c2 * one_minus_cos - target;
  };
  // The root lies within c3 + 2 |c2| of the target (|F(x) - x| <= e (1 + ...) <= 2).
  long double lo = target - 2, hi = target + 2;
  for (;;) {
    const long double mid = lo + (hi - lo) / 2;
    if (mid == lo || mid == hi) return mid;
    (f(mid) < 0 ? lo : hi) = mid;
  }
}

// Kepler's equation for any M: reduced modulo a 2 pi correct to about 2^-125 (a long double sum),
// since near E = 2 pi k with e -> 1, dE/dM = 1 / (1 - e) turns any error in the reduction into
// a large error in E.
long double kepler_reference(double m, double e) {
  constexpr long double two_pi_hi = 0xc.90fdaa22168c235p-1L;
  constexpr long double two_pi_lo = -1.003311522533666404711e-19L;
  const long double k = std::nearbyint(m / two_pi_hi);
  const long double reduced = std::fma(-k, two_pi_hi, static_cast<long double>(m)) - k * two_pi_lo;
  return std::fma(k, two_pi_hi, bisect(reduced, 1.0L - e, e, 0) + k * two_pi_lo);
}

TEST(Kepler, ResidualWithinAFewUlps) {
  // The residual of the rounded E, evaluated in double, cannot beat eps * (|E| + |M|); 2 of those
  // allow for the rounding of E itself and of the three operations.
  double worst = 0;
  for (const double e : eccentricities) {
    for (const double m : mean_anomalies()) {
      const double big_e = solve_kepler(m, e);
      const double residual = big_e - e * std::sin(big_e) - m;
      const double scale = eps * (std::abs(big_e) + std::abs(m));
      EXPECT_LE(std::abs(residual), 2 * scale) << "M = " << m << ", e = " << e;
      if (scale > 0) worst = std::max(worst, std::abs(residual) / scale);
    }
  }
  RecordProperty("worst_residual_over_eps_scale", std::to_string(worst));
}

TEST(Kepler, MatchesLongDoubleBisection) {
  // The relative condition number of E(M), (M / E) / (1 - e cos E), is at most 1 on [-pi, pi]
  // for 0 <= e < 1, so a solver that evaluates the equation without cancellation can land within
  // an ulp of the exact root: 2 eps relative.
  double worst = 0;
  for (const double e : eccentricities) {
    for (const double m : mean_anomalies()) {
      const double reference = static_cast<double>(kepler_reference(m, e));
      const double big_e = solve_kepler(m, e);
      EXPECT_TRUE(near(big_e, reference, 2 * eps)) << "M = " << m << ", e = " << e;
      if (reference != 0)
        worst = std::max(worst, std::abs(big_e - reference) / std::abs(reference));
    }
  }
  RecordProperty("worst_relative_error_over_eps", std::to_string(worst / eps));
}

TEST(Kepler, TextbookValue) {
  // Vallado (2013), Fundamentals of Astrodynamics and Applications, 4th ed., example 2-1:
  // M = 235.4 deg, e = 0.4 gives E = 220.512074767522 deg (printed to 15 digits).
  const double deg = pi / 180;
  EXPECT_TRUE(near(solve_kepler(235.4 * deg, 0.4) / deg, 220.512074767522, 1e-14));
}

TEST(Kepler, ExactSpecialValues) {
  for (const double e : eccentricities) {
    EXPECT_EQ(solve_kepler(0, e), 0);
    EXPECT_EQ(solve_kepler(pi, e), pi);
  }
  for (const double m : {1e-300, 0.3, 3.0, -2.0}) EXPECT_EQ(solve_kepler(m, 0), m);
}

TEST(Kepler, OddAndContinuousAcrossRevolutions) {
  for (const double e : eccentricities) {
    for (const double m : mean_anomalies()) {
      EXPECT_EQ(solve_kepler(-m, e), -solve_kepler(m, e));
    }
    // E(M + 2 pi k) = E(M) + 2 pi k. The sum m + 2 pi k is rounded, by up to eps |M| with the
    // rounding of 2 pi k, and dE/dM = 1 / (1 - e cos E) magnifies that.
    for (const double k : {1.0, 3.0, 1e4}) {
      for (const double m : {1e-6, 0.5, 3.0}) {
        const double shift = 2 * pi * k;
        const double big_e = solve_kepler(m, e);
        const double magnification = 1 / (1 - e * std::cos(big_e));
        EXPECT_TRUE(near(solve_kepler(m + shift, e), big_e + shift, 4 * eps,
                         eps * (m + shift) * magnification))
            << "k = " << k << ", M = " << m << ", e = " << e;
      }
    }
  }
}

TEST(Kepler, MonotoneAndLipschitzWhereTheReductionSwitches) {
  // Reduction modulo 2 pi changes branch at odd multiples of pi and wraps at multiples of 2 pi.
  // Across both, E must be non-decreasing with dE/dM = 1 / (1 - e cos E) <= 1 / (1 - e).
  for (const double e : eccentricities) {
    for (const double base : {pi, 2 * pi, 3 * pi, 4 * pi, 2e3 * pi + pi}) {
      for (const double step : {1e-10, 1e-3}) {
        double previous_m = base - 50 * step;
        double previous_e = solve_kepler(previous_m, e);
        for (int j = -49; j <= 50; ++j) {
          const double m = base + j * step;
          const double big_e = solve_kepler(m, e);
          EXPECT_GE(big_e, previous_e) << "M = " << m << ", e = " << e;
          const double rounding = 4 * eps * std::abs(big_e);
          EXPECT_LE(big_e - previous_e, (m - previous_m) / (1 - e) + rounding)
              << "M = " << m << ", e = " << e;
          previous_m = m;
          previous_e = big_e;
        }
      }
      // And ulp by ulp through the switch itself, where the ulp-level rounding of E allows no
      // strict monotonicity but any jump shows: each step must stay within its Lipschitz bound.
      double m = base;
      for (int j = 0; j < 8; ++j) m = std::nextafter(m, 0.0);
      double previous_m = m;
      double previous_e = solve_kepler(m, e);
      for (int j = 0; j < 16; ++j) {
        m = std::nextafter(m, 1e300);
        const double big_e = solve_kepler(m, e);
        EXPECT_LE(std::abs(big_e - previous_e), (m - previous_m) / (1 - e) + 4 * eps * big_e)
            << "M = " << m << ", e = " << e;
        previous_m = m;
        previous_e = big_e;
      }
    }
  }
}

TEST(Kepler, DifferenceFormMatchesTheOrdinarySolve) {
  // dE from (E0, e, n dt) against E1 - E0 with E1 = solve_kepler(M0 + n dt): agreement to the
  // rounding of the larger angle.
  for (const double e : {0.0, 0.1, 0.7, 0.95}) {
    for (const double e0 : {0.0, 0.4, 2.0, -3.0}) {
      for (const double n_dt : {1e-6, 0.3, -2.5, 20.0, -1e3}) {
        const double m0 = mean_from_eccentric(e0, e);
        const double expected = solve_kepler(m0 + n_dt, e) - e0;
        const double de = solve_kepler_difference(n_dt, 1 - e * std::cos(e0), e * std::sin(e0));
        EXPECT_NEAR(de, expected, 16 * eps * (std::abs(expected) + std::abs(e0) + 1))
            << "e = " << e << ", E0 = " << e0 << ", n dt = " << n_dt;
      }
    }
  }
}

TEST(Kepler, DifferenceFormPreciseNearPeriapsisOfANearlyParabolicOrbit) {
  // Where M0 = E0 - e sin E0 cancels, the difference form keeps relative precision in dE.
  for (const double e : {1 - 1e-6, 1 - 1e-9, 1 - 1e-12}) {
    for (const double e0 : {-1e-3, 0.0, 1e-5}) {
      const double r0_over_a = (1 - e) + e * 2 * std::pow(std::sin(0.5 * e0), 2);
      const double e_sin_e0 = e * std::sin(e0);
      for (const double n_dt : {1e-15, 1e-12, -1e-9, 1e-6}) {
        const double reference = static_cast<double>(
            bisect(n_dt, r0_over_a, 1.0L - static_cast<long double>(r0_over_a), e_sin_e0));
        EXPECT_TRUE(near(solve_kepler_difference(n_dt, r0_over_a, e_sin_e0), reference, 16 * eps))
            << "e = " << e << ", E0 = " << e0 << ", n dt = " << n_dt;
      }
    }
  }
}

// Long double references for the anomaly conversions away from E = pi, where tan(E/2) is benign.
long double true_from_eccentric_reference(double big_e, double e) {
  const long double k = std::sqrt((1.0L + e) / (1.0L - e));
  return 2 * std::atan(k * std::tan(0.5L * big_e));
}

TEST(Kepler, TrueAndEccentricMatchHalfAngleForm) {
  for (const double e : eccentricities) {
    for (int j = -99; j <= 99; ++j) {
      const double big_e = (pi - 1e-3) * j / 99.0;
      const double nu = true_from_eccentric(big_e, e);
      EXPECT_TRUE(near(nu, static_cast<double>(true_from_eccentric_reference(big_e, e)), 8 * eps))
          << "E = " << big_e << ", e = " << e;
      // The inverse, tested where its condition number (1 - e cos E) / sqrt(1 - e^2) is modest.
      if ((1 - e * std::cos(big_e)) / std::sqrt(1 - e * e) < 10) {
        EXPECT_TRUE(near(eccentric_from_true(nu, e), big_e, 32 * eps, 4 * eps))
            << "E = " << big_e << ", e = " << e;
      }
    }
  }
}

TEST(Kepler, AnomaliesContinuousThroughApoapsisAndRevolutions) {
  for (const double e : {0.0, 0.5, 0.99, 1 - 1e-9}) {
    EXPECT_EQ(true_from_eccentric(pi, e), pi);
    EXPECT_LT(true_from_eccentric(pi - 1e-9, e), true_from_eccentric(pi + 1e-9, e));
    EXPECT_LT(eccentric_from_true(pi - 1e-9, e), eccentric_from_true(pi + 1e-9, e));
    for (const double angle : {0.3, 2.0, -1.0}) {
      const double shift = 2 * pi * 5;
      EXPECT_TRUE(near(true_from_eccentric(angle + shift, e), true_from_eccentric(angle, e) + shift,
                       8 * eps));
      EXPECT_TRUE(near(eccentric_from_true(angle + shift, e), eccentric_from_true(angle, e) + shift,
                       8 * eps));
    }
  }
}

TEST(Kepler, MeanFromEccentricInvertsSolveKepler) {
  // E -> M -> E is well conditioned in relative terms (see matches_long_double_bisection).
  for (const double e : eccentricities) {
    for (const double big_e : {1e-200, 1e-8, 1e-3, 0.5, 1.0, 2.5, -3.1, 40.0}) {
      EXPECT_TRUE(near(solve_kepler(mean_from_eccentric(big_e, e), e), big_e, 8 * eps))
          << "E = " << big_e << ", e = " << e;
    }
    // M -> nu -> M loses what the rounding of nu hides: dM/dnu = (1 - e^2)^1.5 / (1 + e cos nu)^2
    // is huge near apoapsis as e -> 1. Elsewhere four conversions of a few eps each, magnified
    // up to 3 times where the cubic term of Kepler's equation dominates (dM/M = 3 dE/E).
    for (const double m : {1e-9, 0.7, -2.0, 13.0}) {
      const double nu = true_from_mean(m, e);
      const double dm_dnu = std::pow(1 - e * e, 1.5) / std::pow(1 + e * std::cos(nu), 2);
      EXPECT_TRUE(near(mean_from_true(nu, e), m, 32 * eps, 8 * eps * std::abs(nu) * dm_dnu))
          << "M = " << m << ", e = " << e;
    }
  }
}


TEST(Kepler, ErrorsNameTheArgumentRangeAndValue) {
  EXPECT_EQ(primer::test::input_error_message([] { solve_kepler(1.0, 1.0); }),
            "orbit::solve_kepler: 'e' must be in [0, 1), got 1");
  EXPECT_EQ(primer::test::input_error_message([] { solve_kepler(1.0, -0.25); }),
            "orbit::solve_kepler: 'e' must be in [0, 1), got -0.25");
  EXPECT_EQ(primer::test::input_error_message([] { solve_kepler(1.0, std::nan("")); }),
            "orbit::solve_kepler: 'e' must be in [0, 1), got nan");
  EXPECT_EQ(primer::test::input_error_message([] { solve_kepler(INFINITY, 0.5); }),
            "orbit::solve_kepler: 'mean_anomaly' must be a finite number, got inf");
  EXPECT_EQ(primer::test::input_error_message([] { true_from_eccentric(0.0, 1.5); }),
            "orbit::true_from_eccentric: 'e' must be in [0, 1), got 1.5");
  EXPECT_EQ(primer::test::input_error_message([] { eccentric_from_true(NAN, 0.5); }),
            "orbit::eccentric_from_true: 'true_anomaly' must be a finite number, got nan");
  EXPECT_EQ(primer::test::input_error_message([] { mean_from_eccentric(0.0, 2.0); }),
            "orbit::mean_from_eccentric: 'e' must be in [0, 1), got 2");
  EXPECT_EQ(primer::test::input_error_message([] { solve_kepler_difference(1.0, 0.0, 0.1); }),
            "orbit::solve_kepler_difference: 'r0_over_a' must be in (0, 2), got 0");
  EXPECT_EQ(primer::test::input_error_message([] { solve_kepler_difference(1.0, 1.0, 1.5); }),
            "orbit::solve_kepler_difference: 'sqrt((1 - r0_over_a)^2 + e_sin_e0^2)' must be < 1 "
            "(an ellipse), got 1.5");
  try {
    solve_kepler(0.0, 1.0);
  } catch (const primer::input_error& error) {
    EXPECT_EQ(error.field(), "e");
  }
}

}  // namespace
