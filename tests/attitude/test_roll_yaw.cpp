// Reaction-jet roll/yaw axes, seed 000 section 1.5(b) and Appendix I.1: the exact arc flow, the
// seed's first-order relations, and the time-optimal solution against the generic engine and a
// linear program.
#include "primer/attitude/roll_yaw.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "primer/error.hpp"

#include "primer/attitude/pitch.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/optimal_control.hpp"
#include "support/lp.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace att = primer::attitude;
using primer::solve::status;
using vec4 = Eigen::Vector4d;

// Eq. (1.9) integrated numerically (independently of the closed-form flow).
vec4 integrate_eq_1_9(double c, vec4 x, const std::vector<att::jets_arc>& arcs) {
  primer::ode::options opt;
  opt.rtol = opt.atol = 1e-14;
  double t = 0.0;
  for (const auto& a : arcs) {
    auto rhs = [&](double, const vec4& y, vec4& dy) {
      dy << y(1), c * y(3) + a.u(0), y(3), -c * y(1) + a.u(1);
    };
    x = primer::ode::integrate<4>(rhs, t, x, t + a.duration, opt).x;
    t += a.duration;
  }
  return x;
}

TEST(RollYawFlow, MatchesNumericalIntegrationForBothSignsOfTime) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), ut(-3.0, 3.0);
  for (double c : {0.0, 1e-9, 0.1, 0.9}) {
    const att::roll_yaw_jets model{c};
    for (int k = 0; k < 50; ++k) {
      const vec4 x(ux(rng), ux(rng), ux(rng), ux(rng));
      const Eigen::Vector2d u(ux(rng) > 0 ? 1 : -1, ux(rng) > 0 ? 1 : -1);
      const double tau = ut(rng);
      primer::ode::options opt;
      opt.rtol = opt.atol = 1e-14;
      auto rhs = [&](double, const vec4& y, vec4& dy) { dy = model.rate(y, u); };
      const vec4 expected = primer::ode::integrate<4>(rhs, 0.0, x, tau, opt).x;
      const vec4 got = model.flow(tau, x, u);
      for (int i = 0; i < 4; ++i) EXPECT_TRUE(near(got(i), expected(i), 0.0, 1e-12)) << c << " " << tau;
    }
  }
}

// The state that the arcs of a Table 1.2 or 1.4 mode, with intervals tau, bring exactly to the
// origin.
template <class Mode, std::size_t K>
vec4 exact_initial_state(const Mode& m, const std::array<double, K>& tau, double c) {
  const att::roll_yaw_jets model{c};
  vec4 x = vec4::Zero();
  for (int j = K - 1; j >= 0; --j) x = model.flow(-tau[j], x, Eigen::Vector2d(m.u[j][0], m.u[j][1]));
  return x;
}

// Appendix I.1 (eqs. I.1-I.6) is the expansion of the exact relation (1.24) to first order in c:
// its error must fall like c^2. An OCR slip in any c-term would leave an O(c) error.
TEST(RollYawSeed, AppendixI1IsTheFirstOrderExpansionForAllTwelveModes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ut(0.05, 0.6);
  for (const auto& m : att::time_optimal_modes()) {
    for (int k = 0; k < 10; ++k) {
      const std::array<double, 4> tau{ut(rng), ut(rng), ut(rng), ut(rng)};
      auto err = [&](double c) {
        return (att::seed_time_optimal_initial_state(m.label, tau, c) - exact_initial_state(m, tau, c)).norm();
      };
      // c = 0 is exact; halving c must quarter the error.
      EXPECT_LE(err(0.0), 1e-14) << m.label;
      const double e1 = err(0.02), e2 = err(0.01);
      EXPECT_GT(e1 / e2, 3.5) << m.label << " " << e1 << " " << e2;
      EXPECT_LT(e1 / e2, 4.5) << m.label << " " << e1 << " " << e2;
    }
  }
}

TEST(RollYawTime, ExampleOfFigure19) {
  // x0 of Fig. 1.9 (x5 handled by the pitch axis), c = 0.1: Mode I.2 of Table 1.2.
  const auto s = att::roll_yaw_time_optimal(vec4(0.087, 0, 0.099, 0), 0.1);
  ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
  EXPECT_EQ(s.mode, "I.2");
  EXPECT_LE(integrate_eq_1_9(0.1, vec4(0.087, 0, 0.099, 0), s.arcs).norm(), 1e-12);
}

TEST(RollYawTime, ZeroCouplingIsTheSlowerAxisAlone) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ux(-0.5, 0.5);
  for (int k = 0; k < 200; ++k) {
    const vec4 x0(ux(rng), ux(rng), ux(rng), ux(rng));
    const auto s = att::roll_yaw_time_optimal(x0, 0.0);
    ASSERT_EQ(s.summary.status, status::optimal);
    const double expected = std::max(att::pitch_min_settling_time(x0(0), x0(1)),
                                     att::pitch_min_settling_time(x0(2), x0(3)));
    EXPECT_TRUE(near(s.settling_time, expected, 1e-12));
  }
}

TEST(RollYawTime, CertifiedOnRandomStates) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> ux(-0.3, 0.3);
  for (int k = 0; k < primer::test::trials(2000); ++k) {
    const vec4 x0(ux(rng), ux(rng), ux(rng), ux(rng));
    const auto s = att::roll_yaw_time_optimal(x0, 0.1);
    ASSERT_EQ(s.summary.status, status::optimal) << x0.transpose() << ": " << s.summary.reason;
    EXPECT_LE(s.terminal_miss, 1e-12);
    EXPECT_LE(s.summary.max_condition_violation, 1e-10);
    EXPECT_LE(s.summary.switching_residual, 1e-10);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-10);
    // At most three switches in all (section 1.5b), and a Table 1.2 mode.
    EXPECT_LE(s.switch_times[0].size() + s.switch_times[1].size(), 3u);
    EXPECT_FALSE(s.mode.empty()) << x0.transpose();
    if (k % 50 == 0) {
      EXPECT_LE(integrate_eq_1_9(0.1, x0, s.arcs).norm(), 1e-12);
    }
  }
}

TEST(RollYawTime, AgreesWithTheGenericEngine) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> ux(-0.3, 0.3);
  for (int k = 0; k < primer::test::trials(10); ++k) {
    const vec4 x0(ux(rng), ux(rng), ux(rng), ux(rng));
    const auto s = att::roll_yaw_time_optimal(x0, 0.1);
    primer::solve::boundary_data<4> bc;
    bc.x0 = x0;
    bc.free_final_time = true;
    primer::pmp::box_set<2> set{{primer::pmp::scalar_law(-1, 1, 0, 0), primer::pmp::scalar_law(-1, 1, 0, 0)}};
    primer::solve::optimal_control_options opt;
    opt.time_scale = 0.5;
    const auto r = primer::solve::solve_optimal_control(att::roll_yaw_jets{0.1}, set, 1.0,
                                                        primer::solve::fixed_final_state<4>{}, bc, opt);
    ASSERT_EQ(r.summary.status, status::optimal) << r.summary.report();
    EXPECT_TRUE(near(r.solution.tf, s.settling_time, 1e-10)) << x0.transpose();
  }
}

// Minimum fuel of the LP transcription on `cells` equal cells (an upper bound converging to F).
std::optional<double> fuel_lp(const vec4& x0, double c, double T, int cells) {
  const att::roll_yaw_jets model{c};
  const double h = T / cells;
  const vec4 free = model.flow(T, x0, Eigen::Vector2d::Zero());
  return primer::test::min_fuel_lp(free, cells, h, [&](int k) {
    Eigen::MatrixXd mk(4, 2);
    for (int i = 0; i < 2; ++i) {
      const vec4 cell = model.flow(h, vec4::Zero(), Eigen::Vector2d::Unit(i));
      mk.col(i) = model.flow(T - (k + 1) * h, cell, Eigen::Vector2d::Zero());
    }
    return mk;
  });
}

// LP feasibility of reaching the origin in time T.
bool reachable_lp(const vec4& x0, double c, double T, int cells) { return fuel_lp(x0, c, T, cells).has_value(); }

TEST(RollYawTime, MinimumTimeIsBracketedByALinearProgram) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-0.3, 0.3);
  for (int k = 0; k < primer::test::trials(6); ++k) {
    const vec4 x0(ux(rng), ux(rng), ux(rng), ux(rng));
    const double T = att::roll_yaw_time_optimal(x0, 0.1).settling_time;
    EXPECT_TRUE(reachable_lp(x0, 0.1, T * 1.002, 1000)) << x0.transpose();
    EXPECT_FALSE(reachable_lp(x0, 0.1, T * 0.998, 1000)) << x0.transpose();
  }
}

TEST(RollYawSeed, FirstOrderSettlingTimeIsCloseForSmallC) {
  const vec4 x0(0.087, 0, 0.099, 0);
  const auto exact = att::roll_yaw_time_optimal(x0, 0.1);
  const auto seed = att::roll_yaw_time_optimal(x0, 0.1, att::roll_yaw_model::seed);
  ASSERT_EQ(seed.summary.status, status::optimal) << seed.summary.reason;
  EXPECT_EQ(seed.mode, exact.mode);
  // The first-order theory is off by O(c^2 T^3): here about 1e-4 in T and 5e-4 in the miss.
  EXPECT_TRUE(near(seed.settling_time, exact.settling_time, 1e-3));
  EXPECT_GT(seed.terminal_miss, 1e-6);
  EXPECT_LT(seed.terminal_miss, 5e-3);
}

TEST(RollYawTime, AtRestNeedsNoControl) {
  const auto s = att::roll_yaw_time_optimal(vec4::Zero(), 0.1);
  EXPECT_EQ(s.summary.status, status::optimal);
  EXPECT_EQ(s.mode, "rest");
}

// ---- Fuel-optimal control (section 1.6b, Table 1.4, Appendix I.2) ----

// Appendix I.2 (eqs. I.7-I.10 with I.4-I.6) is the expansion of eq. (1.35) to first order in c.
TEST(RollYawFuelSeed, AppendixI2IsTheFirstOrderExpansionForAllSixteenModes) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> ut(0.05, 0.5);
  for (const auto& m : att::fuel_optimal_modes()) {
    for (int k = 0; k < 10; ++k) {
      const std::array<double, 5> tau{ut(rng), ut(rng), ut(rng), ut(rng), ut(rng)};
      auto err = [&](double c) {
        return (att::seed_fuel_optimal_initial_state(m.label, tau, c) - exact_initial_state(m, tau, c)).norm();
      };
      EXPECT_LE(err(0.0), 1e-14) << m.label;
      const double e1 = err(0.02), e2 = err(0.01);
      EXPECT_GT(e1 / e2, 3.5) << m.label << " " << e1 << " " << e2;
      EXPECT_LT(e1 / e2, 4.5) << m.label << " " << e1 << " " << e2;
    }
  }
}

// The body rates b1 = x2 - c x3, b2 = x4 + c x1 obey b1' = u1, b2' = u2: a lower bound on fuel.
double rate_bound(const vec4& x, double c) { return std::abs(x(1) - c * x(2)) + std::abs(x(3) + c * x(0)); }

TEST(RollYawFuel, CertifiedOnRandomStatesAndSettlingTimes) {
  std::mt19937_64 rng(2027);
  std::uniform_real_distribution<double> ux(-0.3, 0.3), ur(-0.1, 0.1), uT(1.001, 2.5);
  int switches_seen[8] = {0};
  for (int k = 0; k < primer::test::trials(1000); ++k) {
    const vec4 x0(ux(rng), ur(rng), ux(rng), ur(rng));
    const double Tmin = att::roll_yaw_time_optimal(x0, 0.1).settling_time;
    const double T = Tmin * uT(rng);
    const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, T);
    ASSERT_EQ(s.summary.status, status::optimal) << x0.transpose() << " T " << T << ": " << s.summary.reason;
    EXPECT_TRUE(near(s.min_settling_time, Tmin, 1e-14));
    EXPECT_LE(s.terminal_miss, 1e-10);
    EXPECT_LE(s.summary.max_condition_violation, 1e-10);
    EXPECT_LE(s.summary.switching_residual, 1e-10);
    // Weak duality: the dual at the costate found is a lower bound, so a zero gap proves the
    // control globally optimal.
    EXPECT_LE(std::abs(s.duality_gap), 1e-10) << x0.transpose() << " T " << T;
    EXPECT_GE(s.fuel, rate_bound(x0, 0.1) - 1e-12);
    double total = 0.0;
    for (const auto& a : s.arcs) total += a.duration;
    EXPECT_TRUE(near(total, T, 1e-13));
    const auto n = s.switch_times[0].size() + s.switch_times[1].size();
    EXPECT_LE(n, 6u) << x0.transpose();  // at most six switches (section 1.6b)
    ++switches_seen[std::min<std::size_t>(n, 7)];
    if (k % 50 == 0) {
      EXPECT_LE(integrate_eq_1_9(0.1, x0, s.arcs).norm(), 1e-10);
    }
  }
  EXPECT_GT(switches_seen[4], 0);
}

TEST(RollYawFuel, AgreesWithALinearProgram) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ux(-0.25, 0.25), ur(-0.1, 0.1), uT(1.05, 2.0);
  for (int k = 0; k < primer::test::trials(8); ++k) {
    const vec4 x0(ux(rng), ur(rng), ux(rng), ur(rng));
    const double T = att::roll_yaw_time_optimal(x0, 0.1).settling_time * uT(rng);
    const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, T);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
    const auto coarse = fuel_lp(x0, 0.1, T, 250), fine = fuel_lp(x0, 0.1, T, 1000);
    ASSERT_TRUE(coarse.has_value() && fine.has_value()) << x0.transpose() << " T " << T;
    // The LP restricts the control to equal cells: its optimum is above F and tends to it as
    // the cells shrink. (GLPK's simplex stops within its own tolerances, so on the finer, nested
    // grid it can return a vertex a little worse than the coarse one: the better of the two is
    // the LP's bound.)
    const double best = std::min(*coarse, *fine);
    EXPECT_GE(best, s.fuel - 1e-9) << x0.transpose();
    EXPECT_LE(best - s.fuel, 5e-5) << x0.transpose();
  }
}

TEST(RollYawFuel, AgreesWithTheGenericEngine) {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> ux(-0.25, 0.25), uT(1.1, 2.0);
  int compared = 0;
  for (int k = 0; k < primer::test::trials(6); ++k) {
    const vec4 x0(ux(rng), 0.0, ux(rng), 0.0);
    const double T = att::roll_yaw_time_optimal(x0, 0.1).settling_time * uT(rng);
    const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, T);
    const auto e = att::roll_yaw_fuel_optimal_shooting(x0, 0.1, T);
    ASSERT_EQ(s.summary.status, status::optimal);
    if (e.summary.status != status::optimal) continue;  // the engine's own limits, reported
    ++compared;
    EXPECT_TRUE(near(e.fuel, s.fuel, 1e-9)) << x0.transpose();
    ASSERT_EQ(e.switch_times[0].size(), s.switch_times[0].size());
    for (std::size_t j = 0; j < s.switch_times[0].size(); ++j)
      EXPECT_TRUE(near(e.switch_times[0][j], s.switch_times[0][j], 0.0, 1e-8));
  }
  EXPECT_GT(compared, 0);
}

// Fig. 1.12 (c = 0.1, T = 1, x2 = x4 = 0): the square |x1|, |x3| <= 0.25 takes four switches in
// one of the sixteen Table 1.4 modes, the label's quadrant that of (x1, x3); the narrow band just
// outside it, still reachable in T = 1, takes five or six.
TEST(RollYawFuel, FourSwitchSquareOfFigure112) {
  const char* quadrant[4] = {"I.", "II.", "III.", "IV."};
  for (int i = -7; i <= 7; ++i)
    for (int j = -7; j <= 7; ++j) {
      const vec4 x0(0.0349 * i, 0.0, 0.0349 * j, 0.0);
      if (i == 0 && j == 0) continue;
      const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, 1.0);
      ASSERT_EQ(s.summary.status, status::optimal) << x0.transpose();
      EXPECT_EQ(s.switch_times[0].size() + s.switch_times[1].size(), 4u) << x0.transpose();
      ASSERT_FALSE(s.mode.empty()) << x0.transpose();
      if (i != 0 && j != 0) {
        const int q = i > 0 ? (j > 0 ? 0 : 3) : (j > 0 ? 1 : 2);
        EXPECT_EQ(s.mode.rfind(quadrant[q], 0), 0u) << x0.transpose() << " " << s.mode;
      }
    }
  int outside = 0;
  for (double x1 : {0.251, 0.2515, 0.252})
    for (double x3 : {-0.1, 0.0, 0.05}) {
      const auto s = att::roll_yaw_fuel_optimal(vec4(x1, 0.0, x3, 0.0), 0.1, 1.0);
      if (s.summary.status == status::infeasible) continue;
      ASSERT_EQ(s.summary.status, status::optimal);
      const auto n = s.switch_times[0].size() + s.switch_times[1].size();
      EXPECT_GE(n, 5u) << x1 << " " << x3;
      EXPECT_LE(n, 6u) << x1 << " " << x3;
      EXPECT_TRUE(s.mode.empty());
      ++outside;
    }
  EXPECT_GE(outside, 5);
}

// Both axes already drifting towards the origin with time to spare: the optimum is singular and
// costs exactly the body-rate bound |x2 - c x3| + |x4 + c x1| (cf. pitch, fuel |x6|).
TEST(RollYawFuel, SingularOptimumCostsTheBodyRates) {
  for (const vec4& x0 : {vec4(0.02, -0.05, -0.01, 0.04), vec4(-0.0185, 0.0312, -0.0401, 0.0709)}) {
    const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, 1.5);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
    EXPECT_TRUE(s.singular);
    EXPECT_TRUE(near(s.fuel, rate_bound(x0, 0.1), 1e-12));
    EXPECT_LE(s.terminal_miss, 1e-10);
    EXPECT_LE(integrate_eq_1_9(0.1, x0, s.arcs).norm(), 1e-10);
    const auto lp = fuel_lp(x0, 0.1, 1.5, 600);
    ASSERT_TRUE(lp.has_value());
    EXPECT_TRUE(near(*lp, s.fuel, 1e-7));
  }
}

TEST(RollYawFuel, BelowTheMinimumSettlingTimeIsInfeasible) {
  const vec4 x0(0.2, 0.0, -0.1, 0.0);
  const double Tmin = att::roll_yaw_time_optimal(x0, 0.1).settling_time;
  const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, 0.9 * Tmin);
  EXPECT_EQ(s.summary.status, status::infeasible);
  EXPECT_NE(s.summary.reason.find(primer::format_number(Tmin)), std::string::npos) << s.summary.reason;
  // At the minimum itself the fuel-optimal control is the time-optimal one.
  const auto at = att::roll_yaw_fuel_optimal(x0, 0.1, Tmin);
  ASSERT_EQ(at.summary.status, status::optimal);
  EXPECT_TRUE(near(at.fuel, 2 * Tmin, 1e-12));  // both jets on throughout
}

TEST(RollYawFuel, RejectsBadInput) {
  EXPECT_THROW(att::roll_yaw_fuel_optimal(vec4(0.1, 0, 0, 0), 0.1, 0.0), primer::input_error);
  EXPECT_THROW(att::roll_yaw_fuel_optimal(vec4(NAN, 0, 0, 0), 0.1, 1.0), primer::input_error);
  EXPECT_THROW(att::roll_yaw_fuel_optimal(vec4(0.1, 0, 0, 0), -0.1, 1.0), primer::input_error);
}

// The seed's first-order theory (Appendix I.2) against the exact solution: the fuel differs by
// O(c^2) (halving c quarters the difference), and the seed's control misses the origin.
TEST(RollYawFuelSeed, FirstOrderFuelErrorFallsLikeCSquared) {
  const vec4 x0(0.103, 0.0, 0.100, 0.0);  // Fig. 1.14
  double diff[2];
  int k = 0;
  for (double c : {0.1, 0.05}) {
    const auto exact = att::roll_yaw_fuel_optimal(x0, c, 1.0);
    const auto seed = att::roll_yaw_fuel_optimal(x0, c, 1.0, att::roll_yaw_model::seed);
    ASSERT_EQ(seed.summary.status, status::optimal) << seed.summary.reason;
    EXPECT_EQ(seed.mode, exact.mode);
    EXPECT_GT(seed.terminal_miss, 1e-7);
    diff[k++] = std::abs(seed.fuel - exact.fuel);
  }
  EXPECT_GT(diff[0] / diff[1], 3.0) << diff[0] << " " << diff[1];
  EXPECT_LT(diff[0] / diff[1], 5.0) << diff[0] << " " << diff[1];
}

}  // namespace

// ---- Long manoeuvres (T up to 30 T_min, c T up to and beyond 2 pi) ----

// The LP fuel of a long manoeuvre on enough cells that each is short against the orbit (c h small).
double long_lp_fuel(const vec4& x0, double c, double T) {
  const int cells = std::max(400, static_cast<int>(std::ceil(8.0 * T)));
  const auto lp = fuel_lp(x0, c, T, cells);
  return lp.value_or(std::numeric_limits<double>::quiet_NaN());
}

// Fig. 1.14's angles x0 = (0.103, 0, 0.100, 0), c = 0.1, held for T = 20, 30, 60 (c T = 2, 3, 6):
// the optimum is singular, fuel = |x2 - c x3| + |x4 + c x1| = 0.0203; the one-burn-per-channel
// control does not reach the origin here, so these need the two-burn members.
TEST(RollYawFuelLong, Figure114StateHeldTwentyThirtySixty) {
  const vec4 x0(0.103, 0.0, 0.100, 0.0);
  for (double T : {20.0, 30.0, 60.0}) {
    const auto s = att::roll_yaw_fuel_optimal(x0, 0.1, T);
    ASSERT_EQ(s.summary.status, status::optimal) << T << ": " << s.summary.reason;
    EXPECT_TRUE(s.singular) << T;
    EXPECT_TRUE(near(s.fuel, rate_bound(x0, 0.1), 1e-10)) << T;
    EXPECT_LE(s.terminal_miss, 1e-10);
    EXPECT_LE(std::abs(s.duality_gap), 1e-10 * s.fuel);
    EXPECT_LE(s.summary.max_condition_violation, 1e-10);
    EXPECT_LE(integrate_eq_1_9(0.1, x0, s.arcs).norm(), 1e-10) << T;
    // Every burn one-signed: u1 >= 0, u2 <= 0 (b1 = -0.01 < 0, b2 = 0.0103 > 0).
    for (const auto& a : s.arcs) {
      EXPECT_GE(a.u(0), 0.0);
      EXPECT_LE(a.u(1), 0.0);
    }
    const double lp = long_lp_fuel(x0, 0.1, T);
    EXPECT_GE(lp, s.fuel - 1e-9) << T;
    EXPECT_LE(lp - s.fuel, 1e-6) << T;
  }
}

// A state whose body rates are zero, x2 = c x3, x4 = -c x1 (it circles the origin unforced): the
// bound is 0, so the optimum can never be singular, however long T is; its fuel falls with T.
// (At 30 T_min it ended not_converged until a Newton stall near a tangency was finished on the
// arc durations.)
TEST(RollYawFuelLong, ZeroBodyRateStateIsNeverSingular) {
  const double c = 0.1;
  const vec4 x0(0.1, c * 0.05, 0.05, -c * 0.1);
  const double Tmin = att::roll_yaw_time_optimal(x0, c).settling_time;
  double previous = std::numeric_limits<double>::infinity();
  for (double f : {2.0, 10.0, 30.0}) {
    const double T = f * Tmin;
    const auto s = att::roll_yaw_fuel_optimal(x0, c, T);
    ASSERT_EQ(s.summary.status, status::optimal) << f << ": " << s.summary.reason;
    EXPECT_FALSE(s.singular);
    EXPECT_GT(s.fuel, 1e-3);
    EXPECT_LT(s.fuel, previous);
    previous = s.fuel;
    EXPECT_LE(s.terminal_miss, 1e-10);
    EXPECT_LE(std::abs(s.duality_gap), 1e-10 * s.fuel) << f;
    EXPECT_LE(s.summary.max_condition_violation, 1e-10);
    const double lp = long_lp_fuel(x0, c, T);
    EXPECT_GE(lp, s.fuel - 1e-9) << f;
    // The LP's grid (8 cells per unit time) costs it 1.8e-3 F at 30 T_min, where the burns are
    // short: the random long test's allowance.
    EXPECT_LE(lp - s.fuel, 2e-3 * s.fuel) << f;
  }
}

// Random states and T in [T_min, 30 T_min] for c = 0.05, 0.1, 0.3 (c T up to about 9): every
// optimal result certified (miss, maximum condition, duality gap), singular ones at the bound; a
// sample against the LP. Not all are solved: the failures are counted and bounded.
TEST(RollYawFuelLong, RandomStatesUpToThirtyMinimumTimes) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> ux(-0.3, 0.3), ur(-0.1, 0.1), uT(1.0, 30.0);
  int singular = 0, regular = 0, compared = 0, failed = 0;
  for (double c : {0.05, 0.1, 0.3}) {
    for (int k = 0; k < primer::test::trials(60); ++k) {
      const vec4 x0(ux(rng), ur(rng), ux(rng), ur(rng));
      const double Tmin = att::roll_yaw_time_optimal(x0, c).settling_time;
      const double T = Tmin * uT(rng);
      const auto s = att::roll_yaw_fuel_optimal(x0, c, T);
      if (s.summary.status != status::optimal) {
        // A failure is a status with its reason (the bound stated), never a number.
        ++failed;
        EXPECT_EQ(s.summary.status, status::not_converged);
        EXPECT_NE(s.summary.reason.find("|x2 - c x3| + |x4 + c x1|"), std::string::npos);
        continue;
      }
      EXPECT_LE(s.terminal_miss, 1e-10);
      EXPECT_LE(s.summary.max_condition_violation, 1e-10);
      EXPECT_LE(s.summary.switching_residual, 1e-10);
      EXPECT_LE(std::abs(s.duality_gap), 1e-10 * std::max(1.0, s.fuel)) << x0.transpose() << " T " << T;
      EXPECT_GE(s.fuel, rate_bound(x0, c) - 1e-12);
      if (s.singular) {
        ++singular;
        EXPECT_TRUE(near(s.fuel, rate_bound(x0, c), 1e-10));
      } else {
        ++regular;
      }
      if (k % 12 == 0) {
        ++compared;
        EXPECT_LE(integrate_eq_1_9(c, x0, s.arcs).norm(), 1e-10);
        const double lp = long_lp_fuel(x0, c, T);
        EXPECT_GE(lp, s.fuel - 1e-9) << x0.transpose() << " T " << T;
        EXPECT_LE(lp - s.fuel, 2e-3 * s.fuel + 1e-6) << x0.transpose() << " T " << T;
      }
    }
  }
  EXPECT_GT(singular, 0);
  EXPECT_GT(regular, 0);
  EXPECT_GT(compared, 0);
  // Measured: all 180 optimal (72 singular). Until the dual ascent and the chord start for the
  // singular burns, 4 ended not_converged: two regular ones (c = 0.05, 0.1) whose optimum has short
  // burns on long coasts, and two singular ones at c = 0.3 that no burn start reached.
  EXPECT_EQ(failed, 0);
}
