#pragma once
// The summary every solve returns: its status with a reason, and the evidence of optimality.
#include <string>

namespace primer::solve {

// Outcome of a solve, as reported to users (`status` in JSON).
enum class status {
  optimal,        // the necessary conditions hold to the stated residuals
  infeasible,     // the problem has no solution (e.g. T below the minimum settling time)
  not_converged,  // the solver stopped without meeting its tolerances; `reason` says why
  error,          // an internal failure
};

const char* to_string(status s);

struct summary {
  solve::status status = status::not_converged;
  std::string reason;            // one sentence: why not optimal, or what the method was
  int iterations = 0;            // nonlinear iterations over all stages
  int evaluations = 0;           // shooting-function evaluations
  int continuation_steps = 0;    // homotopy steps taken
  double residual_norm = 0.0;    // Euclidean norm of the boundary and transversality residuals
  double hamiltonian_drift = 0.0;      // max |H(t) - H(t0)| along the solution
  double max_condition_violation = 0.0;  // max distance of a switching value outside its mode
  double switching_residual = 0.0;     // max |switching function - threshold| at the switches
  double wall_time = 0.0;        // seconds spent in the solve itself

  // e.g. "optimal: 5 iterations, |F| = 3.1e-15, H drift 2.2e-16, max-condition 0, 0.0012 s"
  [[nodiscard]] std::string report() const;
};

}  // namespace primer::solve
