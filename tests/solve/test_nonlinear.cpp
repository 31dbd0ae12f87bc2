// Powell's hybrid method through solve_nonlinear.
#include "primer/solve/nonlinear.hpp"

#include <gtest/gtest.h>

#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace solve = primer::solve;

// Powell's badly scaled function (More, Garbow & Hillstrom 1981, problem 3): root near
// (1.098e-5, 9.106); a classic hard case for Newton-like methods.
bool powell_badly_scaled(const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
  F.resize(2);
  F(0) = 1e4 * y(0) * y(1) - 1.0;
  F(1) = std::exp(-y(0)) + std::exp(-y(1)) - 1.0001;
  if (J) {
    J->resize(2, 2);
    *J << 1e4 * y(1), 1e4 * y(0), -std::exp(-y(0)), -std::exp(-y(1));
  }
  return true;
}

TEST(Nonlinear, SolvesPowellsBadlyScaledFunction) {
  solve::nonlinear_options opt;
  opt.tolerance = 1e-13;
  const auto r = solve::solve_nonlinear(powell_badly_scaled, Eigen::Vector2d(0.0, 1.0), opt);
  ASSERT_EQ(r.status, solve::nonlinear_status::converged) << solve::to_string(r.status);
  EXPECT_LE(r.residual_norm, 1e-13);
  EXPECT_TRUE(near(r.y(0) * r.y(1), 1e-4, 1e-9));
}

TEST(Nonlinear, ReportsNoProgressAtALocalMinimumOfTheResidual) {
  // F(y) = y^2 + 1 has no real root; the iteration must stop and say so.
  auto f = [](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
    F.resize(1);
    F(0) = y(0) * y(0) + 1.0;
    if (J) {
      J->resize(1, 1);
      (*J)(0, 0) = 2 * y(0);
    }
    return true;
  };
  const auto r = solve::solve_nonlinear(f, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_NE(r.status, solve::nonlinear_status::converged);
  EXPECT_GE(r.residual_norm, 1.0);
}

TEST(Nonlinear, ReportsEvaluationFailure) {
  auto f = [](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd*) {
    F.resize(1);
    F(0) = y(0) - 1.0;
    return y(0) < 0.5;  // cannot evaluate beyond 0.5
  };
  const auto r = solve::solve_nonlinear(f, Eigen::VectorXd::Constant(1, 0.7));
  EXPECT_EQ(r.status, solve::nonlinear_status::evaluation_failed);
}

}  // namespace
