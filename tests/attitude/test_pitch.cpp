// Reaction-jet pitch axis, seed 000 sections 1.5(a) and 1.6(a): the closed forms against the
// seed's own relations and numbers, against exact integration of the response, against a linear
// program (an independent optimiser), and against the generic shooting engine.
#include "primer/attitude/pitch.hpp"

#include <gtest/gtest.h>

#include <random>

#include "primer/error.hpp"
#include "support/lp.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace att = primer::attitude;
using primer::solve::status;

// Exact response of x5'' = u3 to the arcs, written here independently of the library.
Eigen::Vector2d respond(double x5, double x6, const std::vector<att::control_arc>& arcs) {
  for (const auto& a : arcs) {
    x5 += x6 * a.duration + 0.5 * a.u * a.duration * a.duration;
    x6 += a.u * a.duration;
  }
  return {x5, x6};
}

// Eq. (1.20) as printed: plus signs for Mode I, minus signs for Mode II.
double seed_settling_time(double x5, double x6, bool mode_one) {
  const double s = mode_one ? 1.0 : -1.0;
  return std::sqrt(2 * x6 * x6 + s * 4 * x5) + s * x6;
}

bool above_switching_curve(double x5, double x6) { return x5 + 0.5 * x6 * std::abs(x6) > 0; }

TEST(PitchTime, SatisfiesEquations118To120ForRandomStates) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  for (int k = 0; k < primer::test::trials(10000); ++k) {
    const double x5 = ux(rng), x6 = ux(rng);
    const auto s = att::pitch_time_optimal(x5, x6);
    ASSERT_EQ(s.summary.status, status::optimal);
    const bool one = above_switching_curve(x5, x6);
    EXPECT_EQ(s.mode, one ? "I" : "II");
    EXPECT_TRUE(near(s.settling_time, seed_settling_time(x5, x6, one), 1e-14, 1e-15));
    ASSERT_EQ(s.arcs.size(), 2u);
    // Eq. (1.18): tau1 and tau2 of Mode I (signs of x0 reversed for Mode II).
    const double t1 = s.arcs[0].duration, t2 = s.arcs[1].duration, sg = one ? 1.0 : -1.0;
    EXPECT_EQ(s.arcs[0].u, -sg);
    EXPECT_TRUE(near(sg * x5, (t2 * t2 - t1 * t1) / 2 + t1 * t2, 0.0, 1e-14));
    EXPECT_TRUE(near(sg * x6, t1 - t2, 0.0, 1e-14));
    const Eigen::Vector2d xf = respond(x5, x6, s.arcs);
    EXPECT_LE(xf.norm(), 1e-14);
    EXPECT_LE(s.summary.residual_norm, 1e-14);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-12);  // rounding of p5 = -1/tau2 times x6
    EXPECT_EQ(s.summary.max_condition_violation, 0.0);
  }
}

TEST(PitchTime, ExampleOfTheIssue) {
  // x0 = (0.3, -0.1): Mode I, eq. (1.20) gives sqrt(2 * 0.01 + 1.2) - 0.1.
  const auto s = att::pitch_time_optimal(0.3, -0.1);
  EXPECT_EQ(s.mode, "I");
  EXPECT_TRUE(near(s.settling_time, std::sqrt(1.22) - 0.1, 4 * primer::test::eps));
}

TEST(PitchTime, OnTheSwitchingCurveOneArcSuffices) {
  const auto s = att::pitch_time_optimal(0.5 * 0.36, -0.6);  // x5 = x6^2 / 2, x6 < 0
  ASSERT_EQ(s.arcs.size(), 1u);
  EXPECT_EQ(s.arcs[0].u, 1.0);
  EXPECT_TRUE(near(s.settling_time, 0.6, 1e-15));
  const auto r = att::pitch_time_optimal(0.0, 0.0);
  EXPECT_EQ(r.mode, "rest");
  EXPECT_EQ(r.settling_time, 0.0);
}

TEST(PitchFuel, ZeroRateMatchesEquations131To134) {
  for (double x5 : {0.3, -0.3, 0.01, -0.9}) {
    for (double factor : {1.0, 1.01, 1.5, 3.0}) {
      const double T = factor * 2 * std::sqrt(std::abs(x5));  // eq. (1.32) at factor 1
      const auto s = att::pitch_fuel_optimal(x5, 0.0, T);
      ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
      const double root = std::sqrt(std::max(0.0, T * T - 4 * std::abs(x5)));
      EXPECT_TRUE(near(s.fuel, T - root, 1e-12, 1e-14)) << x5 << " " << T;  // eq. (1.34)
      const double tau13 = (T - root) / 2;                                  // eq. (1.31)
      EXPECT_TRUE(near(s.arcs.front().duration, tau13, 1e-12, 1e-14));
      EXPECT_TRUE(near(s.arcs.back().duration, tau13, 1e-12, 1e-14));
      EXPECT_EQ(s.mode, x5 > 0 ? "I" : "II");
      EXPECT_TRUE(near(s.min_settling_time, 2 * std::sqrt(std::abs(x5)), 1e-15));
      if (factor > 1.0) {
        ASSERT_EQ(s.switch_times.size(), 2u);
        // Eq. (1.33): the switch states lie on l1 and l2 (Mode I; mirrored for Mode II).
        const double sg = x5 > 0 ? 1.0 : -1.0;
        const auto at1 = respond(x5, 0.0, {s.arcs[0]});
        const auto at2 = respond(x5, 0.0, {s.arcs[0], s.arcs[1]});
        EXPECT_TRUE(near(sg * at1(0), -1.5 * at1(1) * at1(1) - T * sg * at1(1), 0.0, 1e-13));
        EXPECT_TRUE(near(sg * at2(0), 0.5 * at2(1) * at2(1), 0.0, 1e-13));
      }
    }
  }
}

TEST(PitchFuel, GeneralRateSatisfiesEquation130AndReachesRestAtT) {
  std::mt19937_64 rng(1968);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uf(1.0, 3.0);
  int singular = 0;
  for (int k = 0; k < primer::test::trials(10000); ++k) {
    const double x5 = ux(rng), x6 = ux(rng);
    const double t_min = seed_settling_time(x5, x6, above_switching_curve(x5, x6));
    const double T = t_min * uf(rng);
    const auto s = att::pitch_fuel_optimal(x5, x6, T);
    ASSERT_EQ(s.summary.status, status::optimal);
    EXPECT_LE(respond(x5, x6, s.arcs).norm(), 1e-13);
    double total = 0;
    for (const auto& a : s.arcs) total += a.duration;
    EXPECT_LE(total, T + 1e-13);
    EXPECT_GE(s.fuel, std::abs(x6) - 1e-14);  // |int u| = |x6| bounds the fuel from below
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-13);
    EXPECT_LE(s.summary.max_condition_violation, 1e-13);
    if (s.mode == "I.s" || s.mode == "II.s") {
      ++singular;
      EXPECT_TRUE(near(s.fuel, std::abs(x6), 1e-14));
      continue;
    }
    // Eq. (1.30) with tau1, tau2, tau3 of the on-off-on control (signs of x0 reversed for II).
    ASSERT_EQ(s.arcs.size(), 3u) << x5 << " " << x6 << " " << T;
    const double sg = s.mode == "I" ? 1.0 : -1.0;
    const double t2 = s.arcs[1].duration, t3 = s.arcs[2].duration, t1 = s.arcs[0].duration;
    EXPECT_TRUE(near(sg * x5, -(t2 * t2 / 2 + t2 * t3 + t3 * t3) + (t2 + 2 * t3) * T - T * T / 2, 0.0, 1e-13));
    EXPECT_TRUE(near(sg * x6, t1 - t3, 0.0, 1e-13));
    EXPECT_TRUE(near(T, t1 + t2 + t3, 1e-14));
  }
  EXPECT_GT(singular, 0);  // the sample reaches the singular region
}

TEST(PitchFuel, FuelFallsWithTAndEqualsTAtTheMinimum) {
  const double x5 = 0.4, x6 = 0.3;
  const double t_min = att::pitch_min_settling_time(x5, x6);
  EXPECT_TRUE(near(att::pitch_fuel_optimal(x5, x6, t_min).fuel, t_min, 1e-12));
  double last = t_min;
  for (double T = t_min; T < 5 * t_min; T += 0.05) {
    const double f = att::pitch_fuel_optimal(x5, x6, T).fuel;
    EXPECT_LE(f, last + 1e-14);
    last = f;
  }
}

// Direct transcription of the pitch fuel problem as an LP: cell k of width h moves the final
// state by (h (T - t_k - h/2), h) per unit control.
std::optional<double> pitch_fuel_lp(double x5, double x6, double T, int cells) {
  const double h = T / cells;
  return primer::test::min_fuel_lp(Eigen::Vector2d(x5 + x6 * T, x6), cells, h, [&](int k) {
    const double tk = k * h;
    return Eigen::MatrixXd(Eigen::Vector2d(h * (T - tk - h / 2), h));
  });
}

TEST(PitchFuel, AgreesWithALinearProgram) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uf(1.05, 3.0);
  for (int k = 0; k < primer::test::trials(40); ++k) {
    const double x5 = ux(rng), x6 = ux(rng);
    const double T = att::pitch_min_settling_time(x5, x6) * uf(rng);
    const auto s = att::pitch_fuel_optimal(x5, x6, T);
    const auto lp = pitch_fuel_lp(x5, x6, T, 2000);
    ASSERT_TRUE(lp.has_value());
    // The LP restricts the control to a grid: its fuel is above the optimum by O(h^2).
    EXPECT_GE(*lp, s.fuel - 1e-9) << x5 << " " << x6 << " " << T;
    EXPECT_LE(*lp - s.fuel, 1e-5) << x5 << " " << x6 << " " << T;
  }
  // Below the minimum settling time the LP has no solution either.
  EXPECT_FALSE(pitch_fuel_lp(0.3, 0.0, 0.98 * std::sqrt(1.2), 2000).has_value());
}

TEST(PitchFuel, BelowTheMinimumSettlingTimeIsInfeasible) {
  const auto s = att::pitch_fuel_optimal(0.3, 0.0, 0.5);
  EXPECT_EQ(s.summary.status, status::infeasible);
  EXPECT_NE(s.summary.reason.find("1.0954"), std::string::npos) << s.summary.reason;
  EXPECT_TRUE(near(s.min_settling_time, std::sqrt(1.2), 1e-15));
}

TEST(Pitch, NonFiniteInputNamesTheField) {
  try {
    att::pitch_time_optimal(std::nan(""), 0.0);
    FAIL();
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "x0[0]");
    EXPECT_NE(std::string(e.what()).find("got nan"), std::string::npos);
  }
  EXPECT_THROW(att::pitch_fuel_optimal(0.1, 0.0, std::nan("")), primer::input_error);
}

// The generic engine (linear guess, homotopy, event-driven shooting) against the closed forms.
TEST(PitchShooting, TimeOptimalAgreesWithClosedFormOnRandomStates) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  for (int k = 0; k < primer::test::trials(1000); ++k) {
    const double x5 = ux(rng), x6 = ux(rng);
    const auto cf = att::pitch_time_optimal(x5, x6);
    const auto sh = att::pitch_shooting(att::criterion::time, x5, x6);
    ASSERT_EQ(sh.summary.status, status::optimal) << x5 << " " << x6 << ": " << sh.summary.report();
    EXPECT_TRUE(near(sh.settling_time, cf.settling_time, 1e-10)) << x5 << " " << x6;
    EXPECT_EQ(sh.mode, cf.mode);
    ASSERT_EQ(sh.switch_times.size(), cf.switch_times.size()) << x5 << " " << x6;
    for (std::size_t j = 0; j < cf.switch_times.size(); ++j)
      EXPECT_TRUE(near(sh.switch_times[j], cf.switch_times[j], 1e-10, 1e-12));
    EXPECT_LE(sh.summary.residual_norm, 1e-10);
    EXPECT_LE(sh.summary.hamiltonian_drift, 1e-10);
  }
}

TEST(PitchShooting, FuelOptimalAgreesWithClosedFormOnRandomStates) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uf(1.02, 3.0);
  int compared = 0;
  for (int k = 0; compared < primer::test::trials(1000) && k < 10000; ++k) {
    const double x5 = ux(rng), x6 = ux(rng);
    const double T = att::pitch_min_settling_time(x5, x6) * uf(rng);
    const auto cf = att::pitch_fuel_optimal(x5, x6, T);
    if (cf.mode.size() > 2 && cf.mode.substr(cf.mode.size() - 2) == ".s") continue;  // singular
    ++compared;
    const auto sh = att::pitch_shooting(att::criterion::fuel, x5, x6, T);
    ASSERT_EQ(sh.summary.status, status::optimal) << x5 << " " << x6 << " " << T << ": " << sh.summary.report();
    EXPECT_TRUE(near(sh.fuel, cf.fuel, 1e-10)) << x5 << " " << x6 << " " << T;
    EXPECT_EQ(sh.mode, cf.mode);
    ASSERT_EQ(sh.switch_times.size(), cf.switch_times.size()) << x5 << " " << x6 << " " << T;
    for (std::size_t j = 0; j < cf.switch_times.size(); ++j)
      EXPECT_TRUE(near(sh.switch_times[j], cf.switch_times[j], 1e-10, 1e-12));
    EXPECT_LE(sh.summary.residual_norm, 1e-10);
  }
  EXPECT_EQ(compared, primer::test::trials(1000));
}

TEST(PitchShooting, InfeasibleSettlingTimeIsNotOptimal) {
  const auto sh = att::pitch_shooting(att::criterion::fuel, 0.3, 0.0, 0.5);
  EXPECT_EQ(sh.summary.status, status::infeasible);
  EXPECT_NE(sh.summary.reason.find("1.0954"), std::string::npos);
}

}  // namespace
