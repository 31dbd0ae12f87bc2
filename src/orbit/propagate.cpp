#include "primer/orbit/propagate.hpp"

#include <cmath>
#include <string_view>

#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"

namespace primer::orbit {
namespace {

// Battin (1999), ch. 4, with sigma0 = r0 . v0, and everything scaled by alpha = 1 / a:
//   f  = 1 - (a / r0)(1 - cos dE),
//   g  = (sigma0 a / mu)(1 - cos dE) + r0 sqrt(a / mu) sin dE,
//   f' = -sqrt(mu a) sin dE / (r r0),
//   g' = 1 - (a / r)(1 - cos dE),
//   r / a = r0 / a + (1 - r0 / a)(1 - cos dE) + (sigma0 / sqrt(mu a)) sin dE.
template <class State>
State propagate_fg(const State& state, double dt, double mu) {
  constexpr std::string_view context = "orbit::propagate";
  validate(state, mu, context);
  require_finite(context, "dt", dt);
  const double r0 = state.r.norm();
  const double alpha = 2 / r0 - state.v.squaredNorm() / mu;
  if (!(alpha > 0)) {
    throw_input_error(context, "state", "on an ellipse, specific energy v^2/2 - mu/r < 0",
                      0.5 * state.v.squaredNorm() - mu / r0);
  }
  const double sqrt_mu_alpha = std::sqrt(mu * alpha);
  const double n = alpha * sqrt_mu_alpha;
  const double r0_over_a = r0 * alpha;
  const double e_sin_e0 = state.r.dot(state.v) * std::sqrt(alpha / mu);
  const double de = solve_kepler_difference(n * dt, r0_over_a, e_sin_e0);
  const double sin_de = std::sin(de);
  const double half = std::sin(0.5 * de);
  const double one_minus_cos = 2 * half * half;  // exact to rounding for small dE, unlike 1 - cos
  const double r_over_a = r0_over_a + (1 - r0_over_a) * one_minus_cos + e_sin_e0 * sin_de;
  const double f = 1 - one_minus_cos / r0_over_a;
  const double g = (e_sin_e0 * one_minus_cos + r0_over_a * sin_de) / n;
  const double f_dot = -sqrt_mu_alpha * sin_de / (r_over_a * r0);
  const double g_dot = 1 - one_minus_cos / r_over_a;
  return {f * state.r + g * state.v, f_dot * state.r + g_dot * state.v};
}

}  // namespace

state2 propagate(const state2& state, double dt, double mu) { return propagate_fg(state, dt, mu); }

state3 propagate(const state3& state, double dt, double mu) { return propagate_fg(state, dt, mu); }

template Eigen::Matrix<double, 4, 1> two_body_rhs<double, 2>(const Eigen::Matrix<double, 4, 1>& y,
                                                             double mu);
template Eigen::Matrix<double, 6, 1> two_body_rhs<double, 3>(const Eigen::Matrix<double, 6, 1>& y,
                                                             double mu);

}  // namespace primer::orbit
