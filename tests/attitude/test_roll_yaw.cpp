// Reaction-jet roll/yaw axes, seed 000 section 1.5(b) and Appendix I.1: the exact arc flow, the
// seed's first-order relations, and the time-optimal solution against the generic engine and a
// linear program.
#include "primer/attitude/roll_yaw.hpp"

#include <gtest/gtest.h>

#include <random>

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

// The state that the arcs of a Table 1.2 mode, with intervals tau, bring exactly to the origin.
vec4 exact_initial_state(const att::table_mode& m, const std::array<double, 4>& tau, double c) {
  const att::roll_yaw_jets model{c};
  vec4 x = vec4::Zero();
  for (int j = 3; j >= 0; --j) x = model.flow(-tau[j], x, Eigen::Vector2d(m.u[j][0], m.u[j][1]));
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

// LP feasibility of reaching the origin in time T (exact cell integrals from the flow).
bool reachable_lp(const vec4& x0, double c, double T, int cells) {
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
         }).has_value();
}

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

}  // namespace
