#include "primer/error.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace primer {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

void throw_input_error(std::string_view context, std::string_view field, std::string_view allowed,
                       std::string_view got) {
  std::string msg;
  if (!context.empty()) msg.append(context).append(": ");
  msg.append("'").append(field).append("' must be ").append(allowed).append(", got ").append(got);
  throw input_error(std::string(field), msg);
}

void throw_input_error(std::string_view context, std::string_view field, std::string_view allowed,
                       double got) {
  throw_input_error(context, field, allowed, format_number(got));
}

void require_finite(std::string_view context, std::string_view field, double value) {
  if (!std::isfinite(value)) throw_input_error(context, field, "a finite number", value);
}

void require_in_range(std::string_view context, std::string_view field, double value, double lo,
                      double hi) {
  require_finite(context, field, value);
  if (value < lo || value > hi) {
    std::string allowed;
    if (std::isinf(hi))
      allowed = ">= " + format_number(lo);
    else if (std::isinf(lo))
      allowed = "<= " + format_number(hi);
    else
      allowed = "in [" + format_number(lo) + ", " + format_number(hi) + "]";
    throw_input_error(context, field, allowed, value);
  }
}

}  // namespace primer
