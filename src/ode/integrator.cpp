#include "primer/ode/integrator.hpp"

namespace primer::ode {

const char* to_string(status s) {
  switch (s) {
    case status::completed: return "completed";
    case status::event: return "event";
    case status::max_steps: return "max_steps";
    case status::step_underflow: return "step_underflow";
    case status::non_finite: return "non_finite";
    case status::too_many_switches: return "too_many_switches";
    case status::sliding: return "sliding";
  }
  return "unknown";
}

}  // namespace primer::ode
