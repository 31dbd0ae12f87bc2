#include "primer/solve/nonlinear.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <cmath>

namespace primer::solve {

const char* to_string(nonlinear_status s) {
  switch (s) {
    case nonlinear_status::converged: return "converged";
    case nonlinear_status::max_iterations: return "max_iterations";
    case nonlinear_status::no_progress: return "no_progress";
    case nonlinear_status::evaluation_failed: return "evaluation_failed";
  }
  return "unknown";
}

namespace {

// Adapts a residual_function to the functor interface of Eigen's HybridNonLinearSolver. The
// Jacobian is evaluated by f only at a new point: after a rejected trial step the solver asks again
// at the same y (see solve_nonlinear), and gets the stored copy (Eigen overwrites its own with Q).
struct functor {
  const residual_function& f;
  bool failed = false;
  int jacobians = 0;       // evaluations of the Jacobian by f
  double last_norm = 0.0;  // |F| at the last evaluation (the last trial point)
  Eigen::VectorXd last_y{};
  Eigen::VectorXd jacobian_at{};
  Eigen::MatrixXd jacobian{};
  int operator()(const Eigen::VectorXd& y, Eigen::VectorXd& fvec) {
    if (!f(y, fvec, nullptr) || fvec.size() != y.size() || !fvec.allFinite()) {
      failed = true;
      return -1;
    }
    last_norm = fvec.norm();
    last_y = y;
    return 0;
  }
  int df(const Eigen::VectorXd& y, Eigen::MatrixXd& fjac) {
    if (jacobians == 0 || jacobian_at != y) {
      Eigen::VectorXd fvec(y.size());
      jacobian.setZero(y.size(), y.size());
      ++jacobians;
      if (!f(y, fvec, &jacobian) || jacobian.rows() != y.size() || jacobian.cols() != y.size() ||
          !jacobian.allFinite()) {
        failed = true;
        return -1;
      }
      jacobian_at = y;
    }
    fjac = jacobian;
    return 0;
  }
};

}  // namespace

nonlinear_result solve_nonlinear(const residual_function& f, const Eigen::VectorXd& y0,
                                 const nonlinear_options& opt) {
  nonlinear_result res;
  res.y = y0;
  res.residual.resize(y0.size());
  if (!f(y0, res.residual, nullptr) || !res.residual.allFinite()) {
    res.status = nonlinear_status::evaluation_failed;
    res.evaluations = 1;
    res.residual_norm = std::numeric_limits<double>::infinity();
    return res;
  }
  res.residual_norm = res.residual.norm();
  res.evaluations = 1;
  if (res.residual_norm <= opt.tolerance) {
    res.status = nonlinear_status::converged;
    return res;
  }
  functor fn{f};
  Eigen::HybridNonLinearSolver<functor> solver(fn);
  solver.parameters.factor = opt.step_bound;
  solver.parameters.xtol = 1e-15;
  Eigen::VectorXd y = y0;
  using namespace Eigen::HybridNonLinearSolverSpace;
  Status st = solver.solveInit(y);
  Eigen::VectorXd best = y0;
  double best_norm = res.residual_norm;
  // One trial step per solveOneStep: maxfev is set to stop it right after its trial evaluation,
  // when x, |F| and the trust radius are updated but before the Broyden rank-1 update of Q and R.
  // That update is wrong in Eigen 3.4 (r1updt.h: where a spike element w[j] is exactly zero it
  // sets v_givens[j] to the identity instead of w_givens[j], so r1mpyq then applies
  // w_givens[j] as left uninitialised by JacobiRotation's default constructor to Q and Q^T F).
  // Exact zeros arise whenever the system decouples, e.g. the out-of-plane part of a coplanar
  // transfer; valgrind showed the next dogleg step reading that memory (tests/solve/
  // test_nonlinear.cpp, DecoupledSystem...). Each step therefore uses the exact Jacobian at
  // the current point: a dogleg trust-region Newton iteration.
  // No progress, as MINPACK's hybrj's nslow1: 10 consecutive trial steps that reduce |F|^2 by
  // less than 0.1 % (its nslow2, counted in Jacobians, has no counterpart here).
  int slow = 0;
  while (st == Running || st == RelativeErrorTooSmall || st == TooManyFunctionEvaluation) {
    const double before = solver.fnorm;
    solver.parameters.maxfev = solver.nfev + 1;
    st = solver.solveOneStep(y);
    if (fn.failed) break;
    if (solver.fnorm < best_norm) {
      best_norm = solver.fnorm;
      best = y;
    }
    if (solver.fnorm <= opt.tolerance || fn.jacobians >= opt.max_iterations) break;
    slow = fn.last_norm < before && 1.0 - std::pow(fn.last_norm / before, 2) >= 1e-3 ? 0 : slow + 1;
    // Until a step is accepted, solveOneStep resets the trust radius to factor |D y0| (capped by
    // the step): shrink it here to half the rejected step, as hybrj's inner loop would.
    if (solver.iter == 1) {
      const double xnorm = solver.diag.cwiseProduct(y).stableNorm();
      const double pnorm = solver.diag.cwiseProduct(fn.last_y - y).stableNorm();
      solver.parameters.factor = 0.5 * pnorm / (xnorm > 0.0 ? xnorm : 1.0);
    }
    if (slow >= 10 || solver.nfev >= 20 * opt.max_iterations) break;
  }
  res.iterations = fn.jacobians;
  res.evaluations += static_cast<int>(solver.nfev);
  res.y = best;
  if (!f(best, res.residual, nullptr)) res.residual.setConstant(std::numeric_limits<double>::quiet_NaN());
  res.residual_norm = res.residual.norm();
  if (res.residual_norm <= opt.tolerance)
    res.status = nonlinear_status::converged;
  else if (fn.failed)
    res.status = nonlinear_status::evaluation_failed;
  else if (fn.jacobians >= opt.max_iterations)
    res.status = nonlinear_status::max_iterations;
  else
    res.status = nonlinear_status::no_progress;
  return res;
}

}  // namespace primer::solve
