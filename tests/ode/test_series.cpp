// The Taylor-series integrator (ode/series.hpp) on equations with closed-form solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "primer/ode/series.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::ode::vec;
using primer::test::near;
constexpr int K = 24;

// y' = cos(t) y, y = y0 exp(sin t - sin t0). The series of cos(t0 + s) is written from its
// derivatives cos, -sin, -cos, sin, ... here, independently of the LQ engine's table.
struct cos_growth {
  std::array<double, K + 1> c{};
  void start(double t0) {
    double f = 1.0;
    for (int j = 0; j <= K; ++j) {
      if (j > 0) f /= j;
      const double d[4] = {std::cos(t0), -std::sin(t0), -std::cos(t0), std::sin(t0)};
      c[j] = d[j % 4] * f;
    }
  }
  void next(int k, std::span<const vec<1>> y, vec<1>& out) const {
    double s = 0.0;
    for (int j = 0; j <= k; ++j) s += c[j] * y[k - j](0);
    out(0) = s / (k + 1);
  }
};

// y' = lambda y.
struct exponential {
  double lambda;
  void start(double) {}
  void next(int k, std::span<const vec<1>> y, vec<1>& out) const { out(0) = lambda * y[k](0) / (k + 1); }
};

// y' = y^2 (Cauchy product), y = 1 / (1 - t) from y(0) = 1: a pole at t = 1.
struct riccati {
  void start(double) {}
  void next(int k, std::span<const vec<1>> y, vec<1>& out) const {
    double s = 0.0;
    for (int i = 0; i <= k; ++i) s += y[i](0) * y[k - i](0);
    out(0) = s / (k + 1);
  }
};

TEST(Series, PeriodicCoefficientAgreesWithTheClosedFormAtTheEndAndInside) {
  cos_growth rec;
  primer::ode::series_trajectory<1, K> traj;
  const double t0 = 0.3, t1 = 20.0;
  const auto out = primer::ode::integrate_series<K>(rec, t0, vec<1>{2.0}, t1, {}, &traj);
  ASSERT_EQ(out.status, primer::ode::status::completed);
  EXPECT_EQ(out.t, t1);
  auto exact = [&](double t) { return 2.0 * std::exp(std::sin(t) - std::sin(t0)); };
  EXPECT_TRUE(near(out.x(0), exact(t1), 1e-13));
  double worst = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double t = t0 + (t1 - t0) * i / 200.0;
    worst = std::max(worst, std::abs(traj.state(t)(0) - exact(t)) / exact(t));
  }
  std::printf("[ measured ] y' = cos(t) y over [0.3, 20]: %zu steps, dense error %.2e\n", traj.size(),
              worst);
  EXPECT_LT(worst, 1e-13);
  EXPECT_GT(traj.size(), 1u);
}

TEST(Series, FastGrowthKeepsItsRelativeAccuracy) {
  exponential rec{30.0};
  const auto out = primer::ode::integrate_series<K>(rec, 0.0, vec<1>{1.0}, 1.0);
  ASSERT_EQ(out.status, primer::ode::status::completed);
  EXPECT_TRUE(near(out.x(0), std::exp(30.0), 1e-13));
}

TEST(Series, AZeroSpanReturnsTheInitialState) {
  exponential rec{1.0};
  primer::ode::series_trajectory<1, K> traj;
  const auto out = primer::ode::integrate_series<K>(rec, 1.5, vec<1>{3.0}, 1.5, {}, &traj);
  EXPECT_EQ(out.status, primer::ode::status::completed);
  EXPECT_EQ(out.x(0), 3.0);
  EXPECT_EQ(traj.state(1.5)(0), 3.0);
  // A span below the resolution of t is taken as one step, not refused.
  const double t1 = std::nextafter(1.5, 2.0);
  const auto sliver = primer::ode::integrate_series<K>(rec, 1.5, vec<1>{3.0}, t1);
  EXPECT_EQ(sliver.status, primer::ode::status::completed);
  EXPECT_EQ(sliver.t, t1);
}

TEST(Series, APoleStopsTheIntegrationWithAReason) {
  riccati rec;
  const auto out =
      primer::ode::integrate_series<K>(rec, 0.0, vec<1>{1.0}, 2.0, {.max_steps = 2000});
  EXPECT_NE(out.status, primer::ode::status::completed) << primer::ode::to_string(out.status);
  EXPECT_LT(out.t, 1.0);
  // Short of the pole it is exact.
  const auto before = primer::ode::integrate_series<K>(rec, 0.0, vec<1>{1.0}, 0.9);
  ASSERT_EQ(before.status, primer::ode::status::completed);
  EXPECT_TRUE(near(before.x(0), 10.0, 1e-12));
}

TEST(Series, NonFiniteStartAndBackwardSpanAreRefused) {
  exponential rec{1.0};
  const auto out = primer::ode::integrate_series<K>(rec, 0.0, vec<1>{std::nan("")}, 1.0);
  EXPECT_EQ(out.status, primer::ode::status::non_finite);
  EXPECT_THROW(primer::ode::integrate_series<K>(rec, 1.0, vec<1>{1.0}, 0.0), std::invalid_argument);
}

}  // namespace
