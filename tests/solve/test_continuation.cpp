// Natural-parameter continuation with step control.
#include "primer/solve/continuation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace solve = primer::solve;

// y^3 + y - lambda = 0 has one real root for every lambda; follow it from lambda = 0 to 30.
solve::nonlinear_result cubic(double lambda, const Eigen::VectorXd& guess) {
  solve::nonlinear_options opt;
  opt.max_iterations = 3;  // short budget: large steps fail and must be shortened
  return solve::solve_nonlinear(
      [lambda](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
        F.resize(1);
        F(0) = y(0) * y(0) * y(0) + y(0) - lambda;
        if (J) {
          J->resize(1, 1);
          (*J)(0, 0) = 3 * y(0) * y(0) + 1;
        }
        return true;
      },
      guess, opt);
}

TEST(Continuation, FollowsTheRootToTheEnd) {
  const auto r = solve::continue_path(cubic, 0.0, 30.0, Eigen::VectorXd::Zero(1));
  ASSERT_TRUE(r.success);
  EXPECT_DOUBLE_EQ(r.lambda, 30.0);
  EXPECT_TRUE(near(r.y(0) * r.y(0) * r.y(0) + r.y(0), 30.0, 1e-12));
  EXPECT_GT(r.steps, 1);
}

TEST(Continuation, StopsWhereThePathEnds) {
  // y^2 = 1 - lambda has no real solution beyond lambda = 1.
  auto fold = [](double lambda, const Eigen::VectorXd& guess) {
    return solve::solve_nonlinear(
        [lambda](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
          F.resize(1);
          F(0) = y(0) * y(0) - (1.0 - lambda);
          if (J) {
            J->resize(1, 1);
            (*J)(0, 0) = 2 * y(0);
          }
          return true;
        },
        guess);
  };
  const auto r = solve::continue_path(fold, 0.0, 2.0, Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_FALSE(r.success);
  EXPECT_LE(r.lambda, 1.0);
  EXPECT_GT(r.lambda, 0.9);
}

}  // namespace
