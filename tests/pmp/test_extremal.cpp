// The extremal system: costate equations, Hamiltonian and maximum condition, against
// hand-derived and finite-difference values.
#include "primer/pmp/extremal.hpp"

#include <gtest/gtest.h>

#include <random>

#include "primer/ode/hybrid.hpp"
#include "support/problems.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace pmp = primer::pmp;
template <int N>
using vec = Eigen::Matrix<double, N, 1>;

// The forced pendulum of tests/support/problems.hpp with a state cost L0 = x1^2 / 2.
struct pendulum : primer::test::pendulum {
  template <class S>
  S state_cost(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    return 0.5 * x(0) * x(0);
  }
};

// A 2-D thruster with mass: x = (r (2), v (2), m); v' = u / m, m' = -|u| / c.
struct rocket {
  static constexpr int state_dim = 5;
  static constexpr int control_dim = 2;
  double c = 2.0;
  template <class S>
  Eigen::Matrix<S, 5, 1> drift(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 5, 1> f;
    f << x(2), x(3), S(0.0), S(-1.0) , S(0.0);  // uniform gravity -1 in y
    return f;
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 5, 2> g = Eigen::Matrix<S, 5, 2>::Zero();
    g(2, 0) = 1.0 / x(4);
    g(3, 1) = 1.0 / x(4);
    return g;
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> norm_input(const S&, const Eigen::Matrix<S, 5, 1>&) const {
    Eigen::Matrix<S, 5, 1> g = Eigen::Matrix<S, 5, 1>::Zero();
    g(4) = -1.0 / c;
    return g;
  }
};

using pitch = primer::test::double_integrator;  // seed 000, eq. (1.10)

TEST(Extremal, DoubleIntegratorCostateEquationsAreThoseOfTheSeed) {
  // Seed eq. (1.13): p5' = 0, p6' = -p5, and H of eq. (1.11) minus the time weight.
  pmp::box_set<1> set{{pmp::scalar_law(-1, 1, 0, 0)}};
  const pmp::extremal_system<pitch, pmp::box_set<1>> sys(pitch{}, set, 1.0);
  vec<4> z;
  z << 0.3, -0.2, 0.7, -0.4;  // x5, x6, p5, p6
  const int mode = sys.mode_at(0.0, z);
  EXPECT_EQ(sys.control(mode, 0.0, z)(0), -1.0);  // sgn p6, eq. (1.15)
  const vec<4> dz = sys.rhs(mode, 0.0, z);
  EXPECT_DOUBLE_EQ(dz(0), -0.2);
  EXPECT_DOUBLE_EQ(dz(1), -1.0);
  EXPECT_DOUBLE_EQ(dz(2), 0.0);
  EXPECT_DOUBLE_EQ(dz(3), -0.7);
  EXPECT_DOUBLE_EQ(sys.hamiltonian(mode, 0.0, z), 0.7 * -0.2 + 0.4 - 1.0);
}

TEST(Extremal, CostateEquationsMatchFiniteDifferencesOfH) {
  // For each mode of a saturated-linear law, p' = -dH/dx with u held fixed and x' = dH/dp.
  pmp::box_set<1> set{{pmp::scalar_law(-0.8, 0.8, 0.3, 1.5)}};
  const pmp::extremal_system<pendulum, pmp::box_set<1>> sys(pendulum{}, set, 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    vec<4> z;
    for (int k = 0; k < 4; ++k) z(k) = ux(rng);
    const int mode = sys.mode_at(0.0, z);
    const vec<4> dz = sys.rhs(mode, 0.0, z);
    const double u = sys.control(mode, 0.0, z)(0);
    // H with u frozen, differenced in each variable.
    auto h_fixed = [&](const vec<4>& w) {
      const vec<2> x = w.head<2>(), p = w.tail<2>();
      const vec<2> f = pendulum{}.drift(0.0, x) + pendulum{}.input(0.0, x) * u;
      return p.dot(f) - set.laws[0].cost(u) - pendulum{}.state_cost(0.0, x);
    };
    const double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      vec<4> e = vec<4>::Zero();
      e(k) = h;
      const double d = (h_fixed(z + e) - h_fixed(z - e)) / (2 * h);
      const double expected = k < 2 ? -d : d;  // p' = -H_x for k < 2 ... x' = H_p for k >= 2
      const int idx = k < 2 ? k + 2 : k - 2;
      EXPECT_TRUE(near(dz(idx), expected, 1e-7, 1e-8)) << "trial " << trial << " k " << k;
    }
    EXPECT_EQ(sys.max_condition_violation(mode, 0.0, z), 0.0);
  }
}

TEST(Extremal, BallSetSteersAlongThePrimerVectorAndMaximisesH) {
  rocket prob;
  pmp::ball_set<2> set{pmp::scalar_law(0.0, 1.0, 0.0, 0.0)};  // on-off throttle, no cost weight
  const pmp::extremal_system<rocket, pmp::ball_set<2>> sys(prob, set, 0.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    vec<10> z;
    for (int k = 0; k < 10; ++k) z(k) = ux(rng);
    z(4) = 1.0 + 0.5 * std::abs(z(4));  // positive mass
    const int mode = sys.mode_at(0.0, z);
    const vec<2> u = sys.control(mode, 0.0, z);
    const vec<2> primer_vector(z(7) / z(4), z(8) / z(4));  // G^T p = p_v / m
    const double sigma = primer_vector.norm() - z(9) / prob.c;  // engine switching function
    EXPECT_TRUE(near(sys.switching(0.0, z)(0), sigma, 1e-14, 1e-14));
    if (sigma > 0) {
      EXPECT_TRUE(near(u.norm(), 1.0, 1e-14));
      EXPECT_TRUE(near(u.dot(primer_vector) / primer_vector.norm(), 1.0, 1e-14));
    } else {
      EXPECT_EQ(u.norm(), 0.0);
    }
    // No admissible control gives a larger H.
    auto h_with = [&](const vec<2>& w) {
      const vec<5> x = z.head<5>(), p = z.tail<5>();
      const vec<5> f = prob.drift(0.0, x) + prob.input(0.0, x) * w + prob.norm_input(0.0, x) * w.norm();
      return p.dot(f);
    };
    const double h_star = sys.hamiltonian(mode, 0.0, z);
    EXPECT_TRUE(near(h_star, h_with(u), 1e-14, 1e-14));
    for (int k = 0; k < 20; ++k) {
      const double ang = 2 * M_PI * k / 20, mag = (k % 4) / 3.0;
      EXPECT_LE(h_with(vec<2>(mag * std::cos(ang), mag * std::sin(ang))), h_star + 1e-14);
    }
  }
}

TEST(Extremal, ExtremalFlowStmMatchesFiniteDifferences) {
  // The STM through saturation and dead-zone switches (saltation of the costate-driven modes).
  pmp::box_set<1> set{{pmp::scalar_law(-1, 1, 0.2, 0.5)}};
  using sys_t = pmp::extremal_system<pendulum, pmp::box_set<1>>;
  const sys_t sys(pendulum{}, set, 0.0);
  primer::ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-13;
  opt.stm = true;
  vec<4> z0;
  z0 << 0.5, 0.0, 0.9, 1.4;
  const double t1 = 3.0;
  const auto out = primer::ode::propagate(sys, sys.mode_at(0.0, z0), 0.0, z0, t1, opt);
  ASSERT_EQ(out.status, primer::ode::status::completed);
  ASSERT_GE(out.switches.size(), 2u);
  opt.stm = false;
  const double h = 1e-6;
  for (int j = 0; j < 4; ++j) {
    vec<4> e = vec<4>::Zero();
    e(j) = h;
    const vec<4> zp = z0 + e, zm = z0 - e;
    const auto up = primer::ode::propagate(sys, sys.mode_at(0.0, zp), 0.0, zp, t1, opt);
    const auto dn = primer::ode::propagate(sys, sys.mode_at(0.0, zm), 0.0, zm, t1, opt);
    const vec<4> col = (up.x - dn.x) / (2 * h);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(near(out.stm(i, j), col(i), 1e-5, 1e-6)) << i << "," << j;
  }
}

}  // namespace
