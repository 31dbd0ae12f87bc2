// Tests of ode::integrate: accuracy, convergence order, dense output and event location.
#include "primer/ode/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/tolerance.hpp"

namespace {

using primer::ode::vec;
using primer::test::near;
namespace ode = primer::ode;
constexpr double pi = std::numbers::pi;

// x'' = -x written as a first-order system; x(t) = cos t, v(t) = -sin t from (1, 0).
void oscillator(double, const vec<2>& x, vec<2>& dx) { dx << x(1), -x(0); }

TEST(Integrator, HarmonicOscillatorOverTenPeriods) {
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  const double t1 = 20 * pi;
  const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), t1, opt);
  ASSERT_EQ(out.status, ode::status::completed);
  EXPECT_DOUBLE_EQ(out.t, t1);
  EXPECT_TRUE(near(out.x(0), 1.0, 0.0, 1e-11));
  EXPECT_TRUE(near(out.x(1), 0.0, 0.0, 1e-11));
}

TEST(Integrator, BackwardIntegrationReturnsToStart) {
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  const auto fwd = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 7.0, opt);
  const auto back = ode::integrate<2>(oscillator, 7.0, fwd.x, 0.0, opt);
  ASSERT_EQ(back.status, ode::status::completed);
  EXPECT_DOUBLE_EQ(back.t, 0.0);
  EXPECT_TRUE(near(back.x(0), 1.0, 0.0, 1e-12));
  EXPECT_TRUE(near(back.x(1), 0.0, 0.0, 1e-12));
}

// With the error control switched off (huge tolerances) and the step capped, the integrator takes
// fixed steps; halving the step must reduce the error by about 2^8 (the Fehlberg 7(8) pair
// advances the 8th-order solution).
TEST(Integrator, ConvergenceOrderIsEight) {
  auto error_with_step = [](double h) {
    ode::options opt;
    opt.rtol = opt.atol = 1e10;
    opt.initial_step = opt.max_step = h;
    const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 4.0, opt);
    return std::hypot(out.x(0) - std::cos(4.0), out.x(1) + std::sin(4.0));
  };
  const double e1 = error_with_step(0.5), e2 = error_with_step(0.25), e3 = error_with_step(0.125);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  EXPECT_NEAR(p1, 8.0, 0.6) << e1 << " " << e2;
  EXPECT_NEAR(p2, 8.0, 0.6) << e2 << " " << e3;
}

TEST(Integrator, DenseOutputMatchesAnalyticSolution) {
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  ode::dense_trajectory<2> traj;
  const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 10.0, opt, {}, &traj);
  ASSERT_EQ(out.status, ode::status::completed);
  ASSERT_GT(traj.steps().size(), 5u);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ut(0.0, 10.0);
  for (int i = 0; i < 200; ++i) {
    const double t = ut(rng);
    const vec<2> x = traj.state(t);
    EXPECT_TRUE(near(x(0), std::cos(t), 0.0, 1e-12)) << "t = " << t;
    EXPECT_TRUE(near(x(1), -std::sin(t), 0.0, 1e-12)) << "t = " << t;
  }
  EXPECT_EQ(traj.state(10.0), out.x);
}

TEST(Integrator, EventDirectionsAreLocatedToTwelveDigits) {
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  using ev = ode::event<2>;
  auto g = [](double, const vec<2>& x) { return x(0); };  // cos t: falls at pi/2, rises at 3pi/2
  {
    const ev events[] = {{g, ode::direction::rising}};
    const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 10.0, opt, events);
    ASSERT_EQ(out.status, ode::status::event);
    EXPECT_TRUE(near(out.t, 1.5 * pi, 1e-12));
  }
  {
    const ev events[] = {{g, ode::direction::falling}};
    const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 10.0, opt, events);
    ASSERT_EQ(out.status, ode::status::event);
    EXPECT_TRUE(near(out.t, 0.5 * pi, 1e-12));
    EXPECT_TRUE(near(out.x(0), 0.0, 0.0, 1e-12));
  }
  {
    // Two events; the earlier one (x = 0.5 at t = pi/3) wins.
    const ev events[] = {{g, ode::direction::both},
                         {[](double, const vec<2>& x) { return x(0) - 0.5; }, ode::direction::both}};
    const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 10.0, opt, events);
    ASSERT_EQ(out.status, ode::status::event);
    EXPECT_EQ(out.event_index, 1);
    EXPECT_TRUE(near(out.t, pi / 3, 1e-12));
  }
}

TEST(Integrator, EventLocatedBackwardInTime) {
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  const double t0 = 3.0;
  const vec<2> x0(std::cos(t0), -std::sin(t0));
  const ode::event<2> events[] = {{[](double, const vec<2>& x) { return x(0); }, ode::direction::both}};
  const auto out = ode::integrate<2>(oscillator, t0, x0, 0.0, opt, events);
  ASSERT_EQ(out.status, ode::status::event);
  EXPECT_TRUE(near(out.t, 0.5 * pi, 1e-12));
}

TEST(Integrator, RestartAtAnEventDoesNotFindItAgain) {
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  const ode::event<2> events[] = {{[](double, const vec<2>& x) { return x(0); }, ode::direction::both}};
  const auto first = ode::integrate<2>(oscillator, 0.0, vec<2>(1.0, 0.0), 10.0, opt, events);
  ASSERT_EQ(first.status, ode::status::event);
  const auto second = ode::integrate<2>(oscillator, first.t, first.x, 10.0, opt, events);
  ASSERT_EQ(second.status, ode::status::event);
  EXPECT_TRUE(near(second.t, 1.5 * pi, 1e-12));
}

TEST(Integrator, EventTimeOnAPolynomialIsExact) {
  // x' = 1 - t: x = t - t^2 / 2 crosses 0.3 at t = 1 - sqrt(0.4).
  ode::options opt;
  auto rhs = [](double t, const vec<1>&, vec<1>& dx) { dx(0) = 1.0 - t; };
  const ode::event<1> events[] = {{[](double, const vec<1>& x) { return x(0) - 0.3; }, ode::direction::rising}};
  const auto out = ode::integrate<1>(rhs, 0.0, vec<1>(0.0), 5.0, opt, events);
  ASSERT_EQ(out.status, ode::status::event);
  EXPECT_TRUE(near(out.t, 1.0 - std::sqrt(0.4), 1e-13));
}

TEST(Integrator, BlowUpIsReportedNotHidden) {
  // x' = x^2, x(0) = 1: x = 1 / (1 - t) blows up at t = 1.
  ode::options opt;
  opt.max_steps = 5000;
  auto rhs = [](double, const vec<1>& x, vec<1>& dx) { dx(0) = x(0) * x(0); };
  const auto out = ode::integrate<1>(rhs, 0.0, vec<1>(1.0), 2.0, opt);
  EXPECT_NE(out.status, ode::status::completed);
  EXPECT_NEAR(out.t, 1.0, 1e-2);
}

TEST(Integrator, NonFiniteInitialStateIsReported) {
  const auto out = ode::integrate<2>(oscillator, 0.0, vec<2>(std::nan(""), 0.0), 1.0, ode::options{});
  EXPECT_EQ(out.status, ode::status::non_finite);
}

}  // namespace
