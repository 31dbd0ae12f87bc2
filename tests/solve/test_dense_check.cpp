// The maximum condition between step points (solve/dense_check.hpp) on a synthetic extremal
// whose switching function crosses its threshold and comes back inside one step: the step-point
// check (solve::shooting::evaluate) misses it, the dense check finds it; both against the closed
// form of the harmonic oscillator's costate.
// GCC 12 misreads Eigen's copies of zero-size fixed vectors (no free parameters) as overreads.
#pragma GCC diagnostic ignored "-Wstringop-overread"

#include "primer/solve/dense_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "primer/solve/shooting.hpp"

namespace {

namespace solve = primer::solve;
namespace pmp = primer::pmp;
namespace ode = primer::ode;

// x1' = x2, x2' = -x1 + u, |u| <= 1 with cost |u| (l1 = 1): sigma = p2, and with p1' = p2,
// p2' = -p1 the costate rotates, p2(t) = A cos(t - t_peak), p1(t) = A sin(t - t_peak).
struct oscillator {
  static constexpr int state_dim = 2;
  static constexpr int control_dim = 1;
  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    return {x(1), -x(0)};
  }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>&) const {
    return {S(0.0), S(1.0)};
  }
};
using system = pmp::extremal_system<oscillator, pmp::box_set<1>>;

struct shot {
  solve::extremal<4> e;
  double violation = 0.0;  // dense
};

// The extremal from p(0) on [0, T] with steps of at most h (the step grid is limited by h: the
// RKF78 error of a step of 0.25 on this linear flow, ~h^9 / 9!, is far below rtol 1e-8).
shot run(double A, double t_peak, double T, double h) {
  const system sys(oscillator{}, {{pmp::scalar_law(-1.0, 1.0, 1.0, 0.0)}}, 0.0);
  solve::boundary_data<2> bc;
  bc.x0 << 0.3, 0.0;
  bc.tf = T;
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-8;
  opt.ode.initial_step = h;
  opt.ode.max_step = h;
  const solve::shooting<system, solve::fixed_final_state<2>> sh(sys, {}, bc, opt);
  Eigen::VectorXd y(4);
  y << -A * std::sin(t_peak), A * std::cos(t_peak), 0.0, 0.0;  // p(0), then nu (unused here)
  shot s;
  s.e = sh.evaluate(y);
  s.violation = solve::dense_max_condition_violation(sys, s.e.flow);
  return s;
}

TEST(DenseCheck, FindsAThresholdCrossingInsideOneStepThatTheStepPointsMiss) {
  const double A = 1.001, h = 0.25, T = 3.0;
  // The step grid first (with sigma below its threshold everywhere): steps of h from 0.
  const shot grid = run(0.9, 1.0, T, h);
  ASSERT_EQ(grid.e.flow.segments.size(), 1u);
  const auto& steps = grid.e.flow.segments.front().trajectory.steps();
  ASSERT_GE(steps.size(), 8u);
  // sigma > 1 for |t - t_peak| < acos(1/A) = 0.0447, placed at 0.3 of the fifth step: the step
  // points (0.075 and 0.175 away) and its midpoint (0.05 away) all see sigma < 1.
  const auto& st = steps[4];
  ASSERT_NEAR(st.h, h, 1e-15);
  const double t_peak = st.t + 0.3 * st.h;
  const shot s = run(A, t_peak, T, h);
  ASSERT_EQ(s.e.flow.segments.size(), 1u);  // no switch located: the coast runs through
  ASSERT_EQ(s.e.flow.segments.front().mode, 1);  // the dead-zone piece, u = 0
  ASSERT_EQ(s.e.flow.segments.front().trajectory.steps().size(), steps.size());
  ASSERT_NEAR(s.e.flow.segments.front().trajectory.steps()[4].t, st.t, 1e-15);
  // The step-point check of the engine's evidence sees nothing ...
  EXPECT_EQ(s.e.max_condition_violation, 0.0);
  // ... the dense check finds sigma - l1 = A - 1 (closed form; to the propagation's rtol 1e-8),
  // refined where its one-pass bound (the Hermite model's error subtracted, ~2 h^4 |z^(4)| / 384
  // = 2e-5 here) leaves it ambiguous.
  EXPECT_NEAR(s.violation, A - 1.0, 1e-8);
  // The one-pass bound (no refinement) is above A - 1 by about that margin.
  const auto& tr = s.e.flow.segments.front().trajectory;
  const double one_pass = -solve::min_between_steps<4>(
      tr, tr.x_end(), [](double, const Eigen::Vector4d& z) { return 1.0 - z(3); },
      [](double, const Eigen::Vector4d&) { return Eigen::Vector4d(0, 0, 0, -1); },
      [](double, const Eigen::Vector4d& z) { return Eigen::Vector4d(z(1), -z(0), z(3), -z(2)); });
  EXPECT_GE(one_pass, A - 1.0 - 1e-8);
  EXPECT_LE(one_pass, A - 1.0 + 1e-4);
  // Steps of h / 4 (shorter than the window): a step point falls in the window, the event is
  // located and the short burn flown (u = 1 on it); then neither check finds a violation.
  const shot fine = run(A, t_peak, T, h / 4);
  ASSERT_EQ(fine.e.flow.segments.size(), 3u);
  EXPECT_EQ(fine.e.flow.segments[1].mode, 2);
  EXPECT_NEAR(fine.e.switches.at(0).t, t_peak - std::acos(1 / A), 1e-9);
  EXPECT_NEAR(fine.e.switches.at(1).t, t_peak + std::acos(1 / A), 1e-9);
  EXPECT_EQ(fine.e.max_condition_violation, 0.0);
  EXPECT_LE(fine.violation, 1e-12);
  // Just below the threshold (A = 0.999): no violation either way.
  const shot below = run(0.999, t_peak, T, h);
  EXPECT_EQ(below.e.max_condition_violation, 0.0);
  EXPECT_EQ(below.violation, 0.0);
}

// min_between_steps of a smooth function against its closed-form minimum: f = p2 = A cos(t -
// t_peak + pi) has its minimum -A at t_peak, inside a step.
TEST(DenseCheck, MinimumBetweenStepsIsABoundSharpToTheModelError) {
  const shot s = run(0.5, 1.37, 3.0, 0.25);
  const auto& tr = s.e.flow.segments.front().trajectory;
  const system sys(oscillator{}, {{pmp::scalar_law(-1.0, 1.0, 1.0, 0.0)}}, 0.0);
  auto f = [](double, const Eigen::Vector4d& z) { return -z(3); };
  auto grad = [](double, const Eigen::Vector4d&) { return Eigen::Vector4d(0, 0, 0, -1); };
  auto rate = [&](double t, const Eigen::Vector4d& z) { return Eigen::Vector4d(sys.rhs(1, t, z)); };
  const double m = solve::min_between_steps<4>(tr, tr.x_end(), f, grad, rate);
  EXPECT_LE(m, -0.5 + 1e-12);
  EXPECT_GE(m, -0.5 - 1e-4);
}

}  // namespace
