// Shooting residuals and exact Jacobians, against closed-form linear-quadratic solutions and
// finite differences.
// GCC 12 misreads Eigen's copies of zero-size fixed vectors (no free parameters) as overreads.
#pragma GCC diagnostic ignored "-Wstringop-overread"

#include "primer/solve/shooting.hpp"

#include <gtest/gtest.h>

#include <random>

#include "support/problems.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace solve = primer::solve;
namespace pmp = primer::pmp;
constexpr double inf = std::numeric_limits<double>::infinity();

using primer::test::double_integrator;
// Control matrix 1 + 0.3 cos x1, never zero.
const primer::test::pendulum pendulum_problem{1.0, 0.3};
using pendulum = primer::test::pendulum;

using energy_system = pmp::extremal_system<double_integrator, pmp::box_set<1>>;
energy_system energy(double time_weight) {
  return energy_system(double_integrator{}, {{pmp::scalar_law(-inf, inf, 0.0, 1.0)}}, time_weight);
}

// Minimum energy of x'' = u from (x0, v0) to (xf, vf) in time T: d^T W^-1 d / 2 with the
// Gramian W of the double integrator (written out here, independently of the library).
double min_energy(double x0, double v0, double xf, double vf, double T) {
  Eigen::Matrix2d W;
  W << T * T * T / 3, T * T / 2, T * T / 2, T;
  const Eigen::Vector2d d(xf - x0 - v0 * T, vf - v0);
  return 0.5 * d.dot(W.inverse() * d);
}

double golden_min(const std::function<double(double)>& f, double a, double b) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  for (int k = 0; k < 200; ++k) {
    if (f(c) < f(d)) b = d; else a = c;
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  return 0.5 * (a + b);
}

TEST(Shooting, FixedFinalStateMatchesTheLinearQuadraticSolution) {
  const double x0 = 0.7, v0 = -0.3, T = 1.7;
  solve::boundary_data<2> bc;
  bc.x0 << x0, v0;
  bc.tf = T;
  const solve::shooting sh(energy(0.0), solve::fixed_final_state<2>{}, bc, {});
  const auto r = sh.solve(sh.complete_guess(Eigen::Vector2d::Zero(), {}, T), {});
  ASSERT_EQ(r.status, solve::nonlinear_status::converged);
  // u = p2(t) = b - a t with p1 = a constant: the two terminal conditions, solved by hand.
  Eigen::Matrix2d M;
  M << -T * T * T / 6, T * T / 2, -T * T / 2, T;
  const Eigen::Vector2d ab = M.inverse() * Eigen::Vector2d(-x0 - v0 * T, -v0);
  EXPECT_TRUE(near(r.y(0), ab(0), 1e-11));
  EXPECT_TRUE(near(r.y(1), ab(1), 1e-11));
  const auto e = sh.evaluate(r.y);
  EXPECT_TRUE(near(e.cost, min_energy(x0, v0, 0, 0, T), 1e-12));
  EXPECT_LE(e.hamiltonian_drift, 1e-12);
}

TEST(Shooting, FreeFinalTimeMeetsTheHamiltonianCondition) {
  const double x0 = 1.0, v0 = 0.4, w = 0.8;
  solve::boundary_data<2> bc;
  bc.x0 << x0, v0;
  bc.free_final_time = true;
  bc.tf = 2.0;
  const solve::shooting sh(energy(w), solve::fixed_final_state<2>{}, bc, {});
  const auto r = sh.solve(sh.complete_guess(Eigen::Vector2d(1.0, -1.0), {}, 2.0), {});
  ASSERT_EQ(r.status, solve::nonlinear_status::converged) << solve::to_string(r.status);
  const double T_best = golden_min([&](double T) { return w * T + min_energy(x0, v0, 0, 0, T); }, 0.1, 20.0);
  EXPECT_TRUE(near(sh.tf(r.y), T_best, 1e-7));
  const auto e = sh.evaluate(r.y);
  EXPECT_TRUE(near(e.cost, w * T_best + min_energy(x0, v0, 0, 0, T_best), 1e-12));
  EXPECT_TRUE(near(e.hamiltonian, 0.0, 0.0, 1e-12));
}

// x(T) = (theta, 0) with theta free: the minimum-energy stop lands at x0 + v0 T / 2.
struct stop_anywhere {
  static constexpr int count = 2, parameters = 1;
  template <class S>
  Eigen::Matrix<S, 2, 1> operator()(const S&, const Eigen::Matrix<S, 2, 1>& x, const Eigen::Matrix<S, 1, 1>& th) const {
    return {x(0) - th(0), x(1)};
  }
};

TEST(Shooting, FreeTerminalParameterMeetsItsTransversalityCondition) {
  const double x0 = 0.2, v0 = 1.1, T = 2.5;
  solve::boundary_data<2> bc;
  bc.x0 << x0, v0;
  bc.tf = T;
  const solve::shooting sh(energy(0.0), stop_anywhere{}, bc, {});
  const auto r = sh.solve(sh.complete_guess(Eigen::Vector2d::Zero(), Eigen::Matrix<double, 1, 1>(0.0), T), {});
  ASSERT_EQ(r.status, solve::nonlinear_status::converged);
  EXPECT_TRUE(near(sh.theta(r.y)(0), x0 + v0 * T / 2, 1e-11));
}

// Reach the circle x^2 + v^2 = R^2 (a curved terminal manifold, psi_xx != 0).
struct reach_circle {
  static constexpr int count = 1, parameters = 0;
  double R = 0.5;
  template <class S>
  Eigen::Matrix<S, 1, 1> operator()(const S&, const Eigen::Matrix<S, 2, 1>& x, const Eigen::Matrix<S, 0, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(x(0) * x(0) + x(1) * x(1) - R * R);
  }
};

TEST(Shooting, CurvedTerminalManifoldMatchesBruteForceOverItsPoints) {
  const double x0 = 2.0, v0 = 0.0, T = 1.5;
  const reach_circle psi;
  solve::boundary_data<2> bc;
  bc.x0 << x0, v0;
  bc.tf = T;
  const solve::shooting sh(energy(0.0), psi, bc, {});
  const auto r = sh.solve(sh.complete_guess(Eigen::Vector2d(-1.0, -1.0), {}, T), {});
  ASSERT_EQ(r.status, solve::nonlinear_status::converged);
  auto energy_at = [&](double phi) { return min_energy(x0, v0, psi.R * std::cos(phi), psi.R * std::sin(phi), T); };
  // The closest-energy point lies in the lower half (arriving with negative velocity).
  const double phi = golden_min(energy_at, -M_PI, 0.0);
  const auto e = sh.evaluate(r.y);
  EXPECT_TRUE(near(e.cost, energy_at(phi), 1e-10));
  EXPECT_TRUE(near(e.flow.x(0), psi.R * std::cos(phi), 1e-6));
}

// Nonlinear psi depending on t, x and theta, to exercise every block of the Jacobian.
struct mixed_terminal {
  static constexpr int count = 2, parameters = 1;
  template <class S>
  Eigen::Matrix<S, 2, 1> operator()(const S& t, const Eigen::Matrix<S, 2, 1>& x, const Eigen::Matrix<S, 1, 1>& th) const {
    using std::sin;
    return {x(0) * x(0) + x(1) - th(0) * t, x(1) * th(0) - sin(th(0))};
  }
};

TEST(Shooting, JacobianMatchesFiniteDifferencesThroughSwitches) {
  using sys_t = pmp::extremal_system<pendulum, pmp::box_set<1>>;
  const sys_t sys(pendulum_problem, {{pmp::scalar_law(-1.0, 1.0, 0.2, 0.5)}}, 0.5);
  solve::boundary_data<2> bc;
  bc.x0 << 0.4, -0.2;
  bc.free_final_time = true;
  primer::ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-13;
  const solve::shooting sh(sys, mixed_terminal{}, bc, opt);
  Eigen::VectorXd y(6);
  y << 0.9, 1.3, 0.4, -0.3, 0.7, 2.2;  // p0 (2), nu (2), theta (1), tf
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  ASSERT_TRUE(sh.residual(y, F, &J));
  // The control must switch along this extremal for the test to cover saltation.
  const auto e = sh.evaluate(y);
  ASSERT_GE(e.switches.size(), 2u);
  const double h = 1e-6;
  for (int j = 0; j < y.size(); ++j) {
    Eigen::VectorXd yp = y, ym = y, Fp, Fm;
    yp(j) += h;
    ym(j) -= h;
    ASSERT_TRUE(sh.residual(yp, Fp, nullptr));
    ASSERT_TRUE(sh.residual(ym, Fm, nullptr));
    const Eigen::VectorXd col = (Fp - Fm) / (2 * h);
    for (int i = 0; i < y.size(); ++i)
      EXPECT_TRUE(near(J(i, j), col(i), 1e-6, 1e-6)) << "d F" << i << " / d y" << j;
  }
}

}  // namespace
