#include "primer/solve/continuation.hpp"

#include <algorithm>
#include <cmath>

namespace primer::solve {

continuation_result continue_path(
    const std::function<nonlinear_result(double, const Eigen::VectorXd&)>& solve_at,
    double lambda0, double lambda1, const Eigen::VectorXd& y0, const continuation_options& opt,
    const std::function<bool(double, const Eigen::VectorXd&)>& stop) {
  continuation_result res;
  res.lambda = lambda0;
  res.y = y0;
  const double span = lambda1 - lambda0;
  if (span == 0.0) {
    res.success = true;
    return res;
  }
  double step = opt.initial_step;
  // Previous solution for the secant predictor.
  bool have_prev = false;
  double lambda_prev = lambda0;
  Eigen::VectorXd y_prev = y0;
  int attempts = 0;
  while (res.lambda != lambda1) {
    if (attempts++ >= opt.max_steps) break;
    const double remaining = (lambda1 - res.lambda) / span;  // fraction left, in (0, 1]
    const double frac = std::min(step, remaining);
    const double lambda = (frac == remaining) ? lambda1 : res.lambda + frac * span;
    Eigen::VectorXd guess = res.y;
    if (have_prev) guess += (res.y - y_prev) * ((lambda - res.lambda) / (res.lambda - lambda_prev));
    nonlinear_result r = solve_at(lambda, guess);
    // A secant prediction can overshoot into a region where F fails; retry from the last point.
    if (r.status != nonlinear_status::converged && have_prev) r = solve_at(lambda, res.y);
    res.iterations += r.iterations;
    res.last = r;
    if (r.status == nonlinear_status::converged) {
      have_prev = true;
      lambda_prev = res.lambda;
      y_prev = res.y;
      res.lambda = lambda;
      res.y = r.y;
      ++res.steps;
      if (stop && stop(res.lambda, res.y)) {
        res.success = true;
        return res;
      }
      if (r.iterations <= opt.easy_iterations) step = std::min(step * opt.grow, opt.max_step);
    } else {
      ++res.failures;
      step *= opt.shrink;
      if (step < opt.min_step) break;
    }
  }
  res.success = res.lambda == lambda1;
  return res;
}

}  // namespace primer::solve
