#include "primer/thrust/steering.hpp"

#include <cmath>

#include "primer/error.hpp"

namespace primer::thrust {

vec8 steering_state(const huv_point& q, double c, steering_form form) {
  for (int k = 0; k < 5; ++k) {
    require_finite("thrust steering", "x", q.x(k));
    require_finite("thrust steering", "lambda", q.lambda(k));
  }
  const double L = std::hypot(q.lambda(huv::u), q.lambda(huv::v));
  if (!(L > 0)) throw_input_error("thrust steering", "Lambda", "> 0 (psi undefined)", L);
  if (!(std::abs(q.lambda(huv::theta)) <= 1e-12 * q.lambda.norm()))
    throw_input_error("thrust steering", "lambda_theta", "0 (free polar angle, eq. 3.19)",
                      q.lambda(huv::theta));
  vec8 y;
  y.head<5>() = q.x;
  y.tail<3>() = steering_variables<double>(q.x, q.lambda, c, form);
  return y;
}

double initial_value_constraint(const vec8& y, steering_form form) {
  const double h = y(huv::h), u = y(huv::u), v = y(huv::v), psi = y(steering::psi);
  const double w = y(steering::w), sp = std::sin(psi), cp = std::cos(psi);
  if (form == steering_form::faulders)
    return u * (w + v) - 2 * u * v * cp * cp + (v * v - u * u - h * h * h) * sp * cp;  // (5.10)
  return u * w + (v * v - u * u - h * h * h) * sp - 2 * u * v * cp;
}

double faulders_psi_ddot(double h, double u, double v, double mu, double psi, double psi_dot,
                         double a_xi) {
  return -2 * (psi_dot - v) * (psi_dot - 2 * v) * std::tan(psi) - 2 * u * psi_dot +
         3 * h * h * h * std::sin(psi) * std::cos(psi) + a_xi * mu * h * std::cos(psi);  // (5.8)
}

ode::hybrid_outcome<8> integrate_steering(const steering_system& sys, const vec8& y0, double t0,
                                          double t1, const ode::hybrid_options& options) {
  for (int k = 0; k < 8; ++k) require_finite("thrust steering", "y0", y0(k));
  return ode::propagate(sys, steering_system::mode_at(y0), t0, y0, t1, options);
}

}  // namespace primer::thrust
