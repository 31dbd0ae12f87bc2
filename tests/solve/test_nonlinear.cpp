// Powell's hybrid method through solve_nonlinear.
#include "primer/solve/nonlinear.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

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

// A decoupled system whose first equation is already met at the start, as the out-of-plane part of
// a coplanar transfer is: F = (y0 + y0^3 / 10, atan(y1) - 1.2), root (0, tan 1.2). The y0 parts
// of every step and residual are exactly zero, which made Eigen 3.4's Broyden update (r1updt)
// leave a Givens rotation uninitialised; the result then depended on what the heap held
// (valgrind: "depends on uninitialised value(s)" in dogleg.h, created in HybridNonLinearSolver.h
// by std::vector<JacobiRotation>). The heap is filled with three patterns first; each run must
// converge to the closed-form root.
bool decoupled(const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
  F.resize(2);
  F(0) = y(0) + 0.1 * y(0) * y(0) * y(0);
  F(1) = std::atan(y(1)) - 1.2;
  if (J) {
    J->setZero(2, 2);
    (*J)(0, 0) = 1.0 + 0.3 * y(0) * y(0);
    (*J)(1, 1) = 1.0 / (1.0 + y(1) * y(1));
  }
  return true;
}

// Leaves freed blocks of the size of small solver work arrays holding `byte`.
void dirty_heap(unsigned char byte) {
  std::vector<std::unique_ptr<unsigned char[]>> blocks;
  for (int i = 0; i < 64; ++i) {
    blocks.emplace_back(new unsigned char[32]);
    volatile unsigned char* p = blocks.back().get();
    for (int k = 0; k < 32; ++k) p[k] = byte;
  }
}

// With Eigen 3.4's own r1updt this fails for some heap patterns; src/solve/nonlinear.cpp replaces it.
TEST(Nonlinear, DecoupledSystemWithAnEquationMetAtTheStartConvergesWhateverTheHeapHolds) {
  for (const unsigned char byte : {0x00, 0x3f, 0xff}) {
    dirty_heap(byte);
    const auto r = solve::solve_nonlinear(decoupled, Eigen::Vector2d(0.0, 0.0));
    ASSERT_EQ(r.status, solve::nonlinear_status::converged) << solve::to_string(r.status) << " heap byte " << int(byte);
    EXPECT_EQ(r.y(0), 0.0);
    EXPECT_TRUE(near(r.y(1), std::tan(1.2), 1e-10)) << r.y(1);
    EXPECT_LE(r.residual_norm, 1e-11);
  }
}

TEST(Nonlinear, JacobianArrivesAsAZeroMatrixSoOnlyNonzeroEntriesNeedBeWritten) {
  // The same system, writing only the diagonal (the documented contract of residual_function).
  auto f = [](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
    F.resize(2);
    F(0) = y(0) + 0.1 * y(0) * y(0) * y(0) - 0.5;
    F(1) = std::atan(y(1)) - 1.2;
    if (J) {
      EXPECT_EQ(J->rows(), 2);
      EXPECT_EQ(J->cols(), 2);
      EXPECT_TRUE(J->isZero(0.0));
      (*J)(0, 0) = 1.0 + 0.3 * y(0) * y(0);
      (*J)(1, 1) = 1.0 / (1.0 + y(1) * y(1));
    }
    return true;
  };
  const auto r = solve::solve_nonlinear(f, Eigen::Vector2d(1.0, 1.0));
  ASSERT_EQ(r.status, solve::nonlinear_status::converged) << solve::to_string(r.status);
  // y0 + y0^3/10 = 1/2: Cardano's real root of y^3 + 10 y - 5 = 0.
  const double q = 2.5, p3 = 10.0 / 3.0, d = std::sqrt(q * q + p3 * p3 * p3);
  EXPECT_TRUE(near(r.y(0), std::cbrt(q + d) + std::cbrt(q - d), 1e-10)) << r.y(0);
  EXPECT_TRUE(near(r.y(1), std::tan(1.2), 1e-10)) << r.y(1);
}

}  // namespace
