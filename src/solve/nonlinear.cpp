#include "primer/solve/nonlinear.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <cmath>
#include <vector>

// Eigen 3.4's Broyden update of the QR factors, internal::r1updt (r1updt.h), has a slip in its
// second loop: when the spike element w[j] is exactly zero it sets v_givens[j] to the identity
// where it should set w_givens[j]. So the rotation of the first loop is lost and r1mpyq then
// applies to Q and Q^T F a rotation w_givens[j] that JacobiRotation's default constructor left
// uninitialised (valgrind: "depends on uninitialised value(s)" in dogleg.h). Exact zeros arise
// when the system decouples (the out-of-plane part of a coplanar transfer, an equation met at the
// start); the iterates then depend on what the heap holds. Eigen has no option to avoid the
// routine, so this explicit specialisation for double, declared before HybridNonLinearSolver is
// instantiated below (the only instantiation in primer), replaces it with MINPACK's r1updt
// (More, Garbow, Hillstrom 1980) for the square case the solver uses: the same two sweeps of
// Givens rotations, with an exact zero stored as the identity in the set it belongs to. Tested by
// tests/solve/test_nonlinear.cpp (DecoupledSystem...WhateverTheHeapHolds), which fails with the
// library's routine.
namespace Eigen::internal {
template <>
void r1updt<double>(Matrix<double, Dynamic, Dynamic>& s, const Matrix<double, Dynamic, 1>& u,
                    std::vector<JacobiRotation<double>>& v_givens, std::vector<JacobiRotation<double>>& w_givens,
                    Matrix<double, Dynamic, 1>& v, Matrix<double, Dynamic, 1>& w, bool* sing) {
  const Index n = s.cols();
  eigen_assert(s.rows() == n && u.size() == n && v.size() == n && w.size() == n);
  const JacobiRotation<double> identity(1.0, 0.0);
  JacobiRotation<double> g;
  // Sweep 1: rotate v onto the last unit vector, which turns the upper triangle s into upper
  // Hessenberg form with a spike in the last column, kept in w.
  w[n - 1] = s(n - 1, n - 1);
  for (Index j = n - 2; j >= 0; --j) {
    w[j] = 0.0;
    if (v[j] == 0.0) {
      v_givens[j] = identity;
      continue;
    }
    g.makeGivens(-v[n - 1], v[j]);
    v[n - 1] = g.s() * v[j] + g.c() * v[n - 1];
    v_givens[j] = g;
    for (Index i = j; i < n; ++i) {
      const double sji = s(j, i);
      s(j, i) = g.c() * sji - g.s() * w[i];
      w[i] = g.s() * sji + g.c() * w[i];
    }
  }
  // The rank-one update enters the spike.
  w += v[n - 1] * u;
  // Sweep 2: eliminate the spike, restoring the upper triangle.
  *sing = false;
  for (Index j = 0; j < n - 1; ++j) {
    if (w[j] == 0.0) {
      w_givens[j] = identity;  // Eigen 3.4 writes v_givens[j] here
    } else {
      g.makeGivens(-s(j, j), w[j]);
      for (Index i = j; i < n; ++i) {
        const double sji = s(j, i);
        s(j, i) = g.c() * sji + g.s() * w[i];
        w[i] = -g.s() * sji + g.c() * w[i];
      }
      w_givens[j] = g;
    }
    if (s(j, j) == 0.0) *sing = true;
  }
  s(n - 1, n - 1) = w[n - 1];
  if (s(n - 1, n - 1) == 0.0) *sing = true;
}
}  // namespace Eigen::internal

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
