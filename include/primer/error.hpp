#pragma once
// Errors for bad input. Numerical outcomes (non-convergence, infeasibility) are results, never
// exceptions; an exception means the caller asked for something outside the allowed input.
//
// Messages name the field, the allowed range and the value given, in the form
//   attitude: 'T' must be >= the minimum settling time 1.0954 for this x0, got 0.5
#include <stdexcept>
#include <string>
#include <string_view>

namespace primer {

class input_error : public std::invalid_argument {
 public:
  input_error(std::string field, const std::string& message)
      : std::invalid_argument(message), m_field(std::move(field)) {}
  // The offending field (a problem-file key, or a function argument name).
  [[nodiscard]] const std::string& field() const noexcept { return m_field; }

 private:
  std::string m_field;
};

// Formats a number for an error message: shortest form that round-trips ("0.5", "1e-12", "nan").
std::string format_number(double value);

// Throws input_error("<context>: '<field>' must be <allowed>, got <value>").
[[noreturn]] void throw_input_error(std::string_view context, std::string_view field,
                                    std::string_view allowed, std::string_view got);
[[noreturn]] void throw_input_error(std::string_view context, std::string_view field,
                                    std::string_view allowed, double got);

// Throws unless lo <= value <= hi and value is finite.
void require_in_range(std::string_view context, std::string_view field, double value, double lo,
                      double hi);
// Throws unless value is finite.
void require_finite(std::string_view context, std::string_view field, double value);

}  // namespace primer
