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

// Adapts a residual_function to the functor interface of Eigen's HybridNonLinearSolver.
struct functor {
  const residual_function& f;
  bool failed = false;
  int operator()(const Eigen::VectorXd& y, Eigen::VectorXd& fvec) {
    if (!f(y, fvec, nullptr) || !fvec.allFinite()) {
      failed = true;
      return -1;
    }
    return 0;
  }
  int df(const Eigen::VectorXd& y, Eigen::MatrixXd& fjac) {
    Eigen::VectorXd fvec(y.size());
    // f may write only the nonzero entries: the Jacobian is passed in as an n x n zero matrix.
    fjac.setZero(y.size(), y.size());
    if (!f(y, fvec, &fjac) || fjac.rows() != y.size() || fjac.cols() != y.size() || !fjac.allFinite()) {
      failed = true;
      return -1;
    }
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
  // Known defect, not guarded here (see tests/solve/test_nonlinear.cpp, DISABLED_Decoupled...):
  // Eigen 3.4's Broyden update (r1updt.h) sets v_givens[j] to the identity where it should set
  // w_givens[j] when the spike element w[j] is exactly zero, so r1mpyq then applies a rotation
  // left uninitialised by JacobiRotation's default constructor to Q and Q^T F. Exact zeros arise
  // when the system decouples (e.g. the out-of-plane part of a coplanar transfer); the result
  // then depends on the heap (valgrind: uninitialised reads in dogleg.h).
  functor fn{f};
  Eigen::HybridNonLinearSolver<functor> solver(fn);
  solver.parameters.factor = opt.step_bound;
  solver.parameters.maxfev = 20 * opt.max_iterations;
  solver.parameters.xtol = 1e-15;
  Eigen::VectorXd y = y0;
  using namespace Eigen::HybridNonLinearSolverSpace;
  Status st = solver.solveInit(y);
  Eigen::VectorXd best = y0;
  double best_norm = res.residual_norm;
  while (st == Running || st == RelativeErrorTooSmall) {
    st = solver.solveOneStep(y);
    if (fn.failed) break;
    if (solver.fnorm < best_norm) {
      best_norm = solver.fnorm;
      best = y;
    }
    if (solver.fnorm <= opt.tolerance || st != Running) break;
    if (solver.njev >= opt.max_iterations) break;
  }
  res.iterations = static_cast<int>(solver.njev);
  res.evaluations += static_cast<int>(solver.nfev);
  res.y = best;
  if (!f(best, res.residual, nullptr)) res.residual.setConstant(std::numeric_limits<double>::quiet_NaN());
  res.residual_norm = res.residual.norm();
  if (res.residual_norm <= opt.tolerance)
    res.status = nonlinear_status::converged;
  else if (fn.failed)
    res.status = nonlinear_status::evaluation_failed;
  else if (solver.njev >= opt.max_iterations)
    res.status = nonlinear_status::max_iterations;
  else
    res.status = nonlinear_status::no_progress;
  return res;
}

}  // namespace primer::solve
