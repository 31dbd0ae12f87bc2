#include "primer/thrust/polar.hpp"

#include "primer/error.hpp"

namespace primer::thrust {

void rocket::validate() const {
  require_finite("limited_thrust", "a", a);
  if (!(a > 0.0)) throw_input_error("limited_thrust", "a", "> 0", a);
  require_finite("limited_thrust", "c", c);
  if (!(c > 0.0)) throw_input_error("limited_thrust", "c", "> 0", c);
}

}  // namespace primer::thrust
