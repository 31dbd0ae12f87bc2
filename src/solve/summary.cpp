#include "primer/solve/summary.hpp"

#include <cstdio>

namespace primer::solve {

const char* to_string(status s) {
  switch (s) {
    case status::optimal: return "optimal";
    case status::infeasible: return "infeasible";
    case status::not_converged: return "not_converged";
    case status::error: return "error";
  }
  return "error";
}

std::string summary::report() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s: %d iterations, |F| = %.2e, H drift %.2e, max-condition %.2e, %.3g s",
                to_string(status), iterations, residual_norm, hamiltonian_drift,
                max_condition_violation, wall_time);
  std::string out(buf);
  if (!reason.empty()) out += " (" + reason + ")";
  return out;
}

}  // namespace primer::solve
