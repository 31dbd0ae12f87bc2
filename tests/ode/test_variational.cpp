// Tests of the state-transition matrix from the AD-driven variational equations.
#include "primer/ode/variational.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/tolerance.hpp"

namespace {

using primer::ode::vec;
using primer::test::near;
namespace ode = primer::ode;

// Van der Pol oscillator, a nonlinear test system with a non-trivial STM.
struct van_der_pol {
  double mu = 1.3;
  template <class S>
  Eigen::Matrix<S, 2, 1> operator()(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    Eigen::Matrix<S, 2, 1> dx;
    dx(0) = x(1);
    dx(1) = mu * (1.0 - x(0) * x(0)) * x(1) - x(0);
    return dx;
  }
};

TEST(Variational, JacobianMatchesHandDerivative) {
  const van_der_pol f;
  vec<2> fx;
  Eigen::Matrix2d jac;
  const vec<2> x(0.7, -0.4);
  ode::value_and_jacobian<2>(f, 0.0, x, fx, jac);
  EXPECT_DOUBLE_EQ(jac(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(jac(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(jac(1, 0), -2.0 * f.mu * x(0) * x(1) - 1.0);
  EXPECT_DOUBLE_EQ(jac(1, 1), f.mu * (1.0 - x(0) * x(0)));
}

TEST(Variational, StmMatchesCentralDifferences) {
  const van_der_pol f;
  ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  const vec<2> x0(1.5, 0.2);
  const double t1 = 6.0;
  const auto out = ode::integrate_with_stm<2>(f, 0.0, x0, t1, opt);
  ASSERT_EQ(out.status, ode::status::completed);
  auto flow = [&](const vec<2>& x) {
    auto rhs = [&f](double t, const vec<2>& y, vec<2>& dy) { dy = f(t, y); };
    return ode::integrate<2>(rhs, 0.0, x, t1, opt).x;
  };
  const double h = 1e-5;
  for (int j = 0; j < 2; ++j) {
    vec<2> e = vec<2>::Zero();
    e(j) = h;
    const vec<2> col = (flow(x0 + e) - flow(x0 - e)) / (2 * h);
    for (int i = 0; i < 2; ++i)
      EXPECT_TRUE(near(out.stm(i, j), col(i), 1e-6, 1e-7)) << i << "," << j;
  }
  // The state part must agree with a plain integration.
  EXPECT_TRUE(near(out.x(0), flow(x0)(0), 0.0, 1e-11));
}

TEST(Variational, LinearSystemStmIsTheMatrixExponential) {
  // x' = A x with A = [[0, 1], [-1, 0]]: Phi(t) is the rotation by -t.
  auto f = [](const auto&, const auto& x) {
    using V = std::decay_t<decltype(x)>;
    V dx;
    dx(0) = x(1);
    dx(1) = -x(0);
    return dx;
  };
  ode::options opt;
  opt.rtol = opt.atol = 1e-14;
  const double t = 2.3;
  const auto out = ode::integrate_with_stm<2>(f, 0.0, vec<2>(0.1, 0.2), t, opt);
  EXPECT_TRUE(near(out.stm(0, 0), std::cos(t), 0.0, 1e-12));
  EXPECT_TRUE(near(out.stm(0, 1), std::sin(t), 0.0, 1e-12));
  EXPECT_TRUE(near(out.stm(1, 0), -std::sin(t), 0.0, 1e-12));
  EXPECT_TRUE(near(out.stm(1, 1), std::cos(t), 0.0, 1e-12));
}

}  // namespace
