// Tests of hybrid (mode-switching) propagation and the saltation matrix.
#include "primer/ode/hybrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "support/tolerance.hpp"

namespace {

using primer::ode::vec;
using primer::test::near;
namespace ode = primer::ode;

// Double integrator x'' = u under the relay law u = -sgn(x + k v): mode 0 has u = -1 while
// s = x + k v >= 0, mode 1 has u = +1 while -s >= 0. The right-hand side jumps at every switch.
struct relay {
  static constexpr int dim = 2;
  double k = 0.5;
  template <class S>
  Eigen::Matrix<S, 2, 1> rhs(int m, const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    Eigen::Matrix<S, 2, 1> dx;
    dx(0) = x(1);
    dx(1) = S(m == 0 ? -1.0 : 1.0);
    return dx;
  }
  int guard_count(int) const { return 1; }
  template <class S>
  S guard(int m, int, const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    const S s = x(0) + k * x(1);
    return m == 0 ? s : S(-s);
  }
  int next_mode(int m, int) const { return 1 - m; }
};

TEST(Hybrid, FirstSwitchTimeIsAnalytic) {
  // From (1, 0) with u = -1: x = 1 - t^2/2, v = -t; s = 0 at 1 - t^2/2 - k t = 0.
  const relay sys;
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-13;
  opt.keep_trajectory = true;
  const auto out = ode::propagate(sys, 0, 0.0, vec<2>(1.0, 0.0), 2.0, opt);
  ASSERT_EQ(out.status, ode::status::completed);
  ASSERT_GE(out.switches.size(), 1u);
  const double ts = -sys.k + std::sqrt(sys.k * sys.k + 2.0);
  EXPECT_TRUE(near(out.switches[0].t, ts, 1e-12));
  // After the switch u = +1: analytic continuation to t = 2 if no second switch occurred before.
  if (out.switches.size() == 1) {
    const double xs = 1 - ts * ts / 2, vs = -ts, d = 2.0 - ts;
    EXPECT_TRUE(near(out.x(0), xs + vs * d + d * d / 2, 0.0, 1e-12));
    EXPECT_TRUE(near(out.x(1), vs + d, 0.0, 1e-12));
  }
  EXPECT_EQ(out.mode_at(0.1), 0);
  EXPECT_EQ(out.mode_at(ts + 0.01), 1);
  const vec<2> mid = out.state(0.5);
  EXPECT_TRUE(near(mid(0), 1 - 0.125, 0.0, 1e-12));
}

// The STM across switches (saltation) must equal central differences of the whole hybrid flow.
TEST(Hybrid, SaltationStmMatchesFiniteDifferences) {
  relay sys;
  sys.k = 0.1;  // small enough that the relay does not reach its sliding line within t1
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-13;
  opt.stm = true;
  const vec<2> x0(1.0, 0.3);
  const double t1 = 6.0;
  const auto out = ode::propagate(sys, 0, 0.0, x0, t1, opt);
  ASSERT_EQ(out.status, ode::status::completed);
  ASSERT_GE(out.switches.size(), 2u);
  ode::hybrid_options plain = opt;
  plain.stm = false;
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    vec<2> e = vec<2>::Zero();
    e(j) = h;
    const auto up = ode::propagate(sys, 0, 0.0, vec<2>(x0 + e), t1, plain);
    const auto dn = ode::propagate(sys, 0, 0.0, vec<2>(x0 - e), t1, plain);
    ASSERT_EQ(up.switches.size(), out.switches.size());
    ASSERT_EQ(dn.switches.size(), out.switches.size());
    const vec<2> col = (up.x - dn.x) / (2 * h);
    for (int i = 0; i < 2; ++i)
      EXPECT_TRUE(near(out.stm(i, j), col(i), 1e-6, 1e-6)) << i << "," << j;
  }
  // Without saltation the STM would be that of the smooth flow: make sure the test can tell.
  Eigen::Matrix2d smooth;
  smooth << 1, t1, 0, 1;
  EXPECT_GT((out.stm - smooth).norm(), 0.1);
}

TEST(Hybrid, SlidingModeIsStoppedWithAReason) {
  // The relay with k > 0 reaches the line x + k v = 0 with |v| < k and would chatter along it for
  // ever; propagation must stop there and say so.
  const relay sys;
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-12;
  const auto out = ode::propagate(sys, 0, 0.0, vec<2>(1.0, 0.0), 50.0, opt);
  EXPECT_EQ(out.status, ode::status::sliding);
  EXPECT_LT(out.t, 50.0);
  EXPECT_TRUE(near(out.x(0) + sys.k * out.x(1), 0.0, 0.0, 1e-10));
  EXPECT_LT(std::abs(out.x(1)), sys.k);
}

// Regression: the dense output of kept segments called the system by reference after the
// caller's system had gone (the demo's roll/yaw row read freed memory under AddressSanitizer).
TEST(Hybrid, KeptTrajectoryOutlivesTheSystem) {
  auto sys = std::make_unique<relay>();
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-13;
  opt.keep_trajectory = true;
  const auto out = ode::propagate(*sys, 0, 0.0, vec<2>(1.0, 0.0), 2.0, opt);
  sys.reset();
  EXPECT_TRUE(near(out.state(0.5)(0), 1 - 0.125, 0.0, 1e-12));
}

// Regression: x' = 1 integrates exactly, so the integrator takes the whole span in one step, and
// a guard that is positive at both ends but negative on (0.3, 0.6) went unseen.
struct two_crossings {
  static constexpr int dim = 1;
  template <class S>
  Eigen::Matrix<S, 1, 1> rhs(int, const S&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.0));
  }
  int guard_count(int) const { return 1; }
  template <class S>
  S guard(int m, int, const S&, const Eigen::Matrix<S, 1, 1>& x) const {
    const S g = (x(0) - 0.3) * (x(0) - 0.6);
    return m == 0 ? g : S(-g);
  }
  int next_mode(int m, int) const { return 1 - m; }
};

TEST(Hybrid, GuardCrossingTwiceWithinTheSpanIsFoundWithAStepLimit) {
  ode::hybrid_options opt;
  const auto unlimited = ode::propagate(two_crossings{}, 0, 0.0, vec<1>(0.0), 1.0, opt);
  EXPECT_TRUE(unlimited.switches.empty());  // the limitation the option exists for
  opt.max_step_fraction = 1.0 / 32;
  const auto limited = ode::propagate(two_crossings{}, 0, 0.0, vec<1>(0.0), 1.0, opt);
  ASSERT_EQ(limited.switches.size(), 2u);
  EXPECT_TRUE(near(limited.switches[0].t, 0.3, 1e-12));
  EXPECT_TRUE(near(limited.switches[1].t, 0.6, 1e-12));
}

}  // namespace
