#pragma once
// Square nonlinear systems F(y) = 0 by Powell's hybrid (dogleg) method with a user Jacobian:
// MINPACK's hybrj as ported in Eigen's unsupported NonLinearOptimization module. The iteration is
// driven step by step so that it stops on the residual norm, which is what a shooting problem
// must meet, rather than only on the relative size of the step.
#include <Eigen/Core>

#include <functional>
#include <string>

namespace primer::solve {

enum class nonlinear_status {
  converged,          // ||F|| <= tolerance
  max_iterations,     // iteration budget exhausted
  no_progress,        // the dogleg steps stopped reducing ||F|| (a local minimum of ||F||, or a
                      // Jacobian too poor for the trust region)
  evaluation_failed,  // F could not be evaluated at an iterate (e.g. the propagation failed)
};

const char* to_string(nonlinear_status s);

struct nonlinear_options {
  double tolerance = 1e-11;   // on the Euclidean norm of F
  int max_iterations = 100;   // Jacobian evaluations
  double step_bound = 10.0;   // MINPACK's `factor`: initial trust radius relative to |D y0|
};

struct nonlinear_result {
  nonlinear_status status = nonlinear_status::no_progress;
  Eigen::VectorXd y;         // last iterate (the solution when converged)
  Eigen::VectorXd residual;  // F(y)
  double residual_norm = 0.0;
  int iterations = 0;        // Jacobian evaluations
  int evaluations = 0;       // F evaluations
};

// F(y, residual, jacobian): fills the residual and, when `jacobian` is not null, the Jacobian;
// returns false when F cannot be evaluated at y.
using residual_function =
    std::function<bool(const Eigen::VectorXd& y, Eigen::VectorXd& residual, Eigen::MatrixXd* jacobian)>;

nonlinear_result solve_nonlinear(const residual_function& f, const Eigen::VectorXd& y0,
                                 const nonlinear_options& opt = {});

}  // namespace primer::solve
