#pragma once
// Natural-parameter continuation of a family F(y; lambda) = 0 from lambda0 (solved) to lambda1,
// with a secant predictor and step-size control: a step that converges easily lengthens the next
// one, a step that fails is halved and retried from the last solution.
#include <Eigen/Core>

#include <functional>

#include "primer/solve/nonlinear.hpp"

namespace primer::solve {

struct continuation_options {
  double initial_step = 0.25;  // first |d lambda| as a fraction of |lambda1 - lambda0|
  double min_step = 1e-6;      // below this fraction the path is abandoned
  double max_step = 1.0;       // largest fraction per step
  double grow = 2.0;           // step factor after an easy step
  double shrink = 0.5;         // step factor after a failure
  int easy_iterations = 4;     // a converged step with at most this many iterations is easy
  int max_steps = 400;         // successful plus failed steps
};

struct continuation_result {
  bool success = false;
  double lambda = 0.0;      // last parameter value solved
  Eigen::VectorXd y;        // its solution
  int steps = 0;            // successful steps
  int failures = 0;         // rejected steps
  int iterations = 0;       // nonlinear iterations over the whole path
  nonlinear_result last;    // the last nonlinear solve attempted
};

// solve_at(lambda, guess) solves F(.; lambda) = 0 from the guess. y0 solves F(.; lambda0) = 0.
// `stop(lambda, y)`, when given, is asked after each successful step whether the path has gone
// far enough; if it says yes the continuation ends there with success.
continuation_result continue_path(
    const std::function<nonlinear_result(double lambda, const Eigen::VectorXd& guess)>& solve_at,
    double lambda0, double lambda1, const Eigen::VectorXd& y0,
    const continuation_options& opt = {},
    const std::function<bool(double lambda, const Eigen::VectorXd& y)>& stop = {});

}  // namespace primer::solve
