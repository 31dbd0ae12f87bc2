#include "primer/orbit/elements.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

#include "primer/error.hpp"

namespace primer::orbit {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2 * std::numbers::pi;

double wrap_two_pi(double x) {
  const double w = std::fmod(x, two_pi);
  const double positive = w < 0 ? w + two_pi : w;
  return positive < two_pi ? positive : 0.0;
}

void require_positive(std::string_view context, std::string_view field, double value) {
  if (!(value > 0 && std::isfinite(value))) {
    throw_input_error(context, field, "> 0 and finite", value);
  }
}

template <class Vector>
std::string format_vector(const Vector& x) {
  std::string text = "[";
  for (Eigen::Index k = 0; k < x.size(); ++k) text += (k == 0 ? "" : ", ") + format_number(x[k]);
  return text + "]";
}

template <class State>
void validate_state(const State& state, double mu, std::string_view context) {
  require_positive(context, "mu", mu);
  if (!state.r.allFinite()) throw_input_error(context, "state.r", "finite", format_vector(state.r));
  if (!state.v.allFinite()) throw_input_error(context, "state.v", "finite", format_vector(state.v));
  if (state.r.isZero(0)) throw_input_error(context, "state.r", "nonzero", format_vector(state.r));
}

// Orthonormal basis of the orbit plane: p along the ascending node, q = h x p.
struct plane_basis {
  Eigen::Vector3d p, q;
};

plane_basis plane_basis_of(double i, double raan) {
  const double ci = std::cos(i), si = std::sin(i);
  const double co = std::cos(raan), so = std::sin(raan);
  return {{co, so, 0}, {-ci * so, ci * co, si}};
}

}  // namespace

void validate(const state2& state, double mu, std::string_view context) {
  validate_state(state, mu, context);
}

void validate(const state3& state, double mu, std::string_view context) {
  validate_state(state, mu, context);
}

// Vallado (2013), Fundamentals of Astrodynamics and Applications, 4th ed., algorithm COE2RV,
// rotated straight into the node basis with the argument of latitude u = argp + nu, so that argp
// enters only multiplied by e and drops out of circular orbits.
state3 to_state(const elements3& elements, double mu) {
  constexpr std::string_view context = "orbit::to_state";
  const auto& [a, e, i, raan, argp, nu] = elements;
  require_positive(context, "mu", mu);
  require_positive(context, "a", a);
  if (!(e >= 0 && e < 1)) throw_input_error(context, "e", "in [0, 1)", e);
  require_in_range(context, "i", i, 0, pi);
  require_finite(context, "raan", raan);
  require_finite(context, "argp", argp);
  require_finite(context, "nu", nu);
  const double p = a * (1 - e) * (1 + e);
  // 1 + e cos nu = (1 - e) + 2 e cos^2(nu/2): a sum of non-negative terms, exact near apoapsis.
  const double half = std::cos(0.5 * nu);
  const double r = p / ((1 - e) + 2 * e * half * half);
  const double speed = std::sqrt(mu / p);
  const double u = argp + nu;
  const double su = std::sin(u), cu = std::cos(u);
  const auto [bp, bq] = plane_basis_of(i, raan);
  return {r * (cu * bp + su * bq),
          speed * ((cu + e * std::cos(argp)) * bq - (su + e * std::sin(argp)) * bp)};
}

state2 to_state(const elements2& elements, double mu) {
  const state3 s =
      to_state(elements3{elements.a, elements.e, 0, 0, elements.argp, elements.nu}, mu);
  return {s.r.head<2>(), s.v.head<2>()};
}

// Vallado (2013), algorithm RV2COE, with every angle from atan2 of two projections (never acos),
// so each keeps full precision over its whole range.
elements3 to_elements(const state3& state, double mu) {
  constexpr std::string_view context = "orbit::to_elements";
  validate(state, mu, context);
  const double r = state.r.norm();
  const double energy = 0.5 * state.v.squaredNorm() - mu / r;
  if (!(energy < 0)) {
    throw_input_error(context, "state", "on an ellipse, specific energy v^2/2 - mu/r < 0", energy);
  }
  const Eigen::Vector3d h = state.r.cross(state.v);
  const Eigen::Vector3d e_vector = state.v.cross(h) / mu - state.r / r;
  elements3 el;
  el.a = -mu / (2 * energy);
  el.e = e_vector.norm();
  // Energy < 0 but e >= 1 happens only within rounding of a rectilinear (h = 0) orbit.
  if (!(el.e < 1)) throw_input_error(context, "state", "on an ellipse, eccentricity < 1", el.e);
  const double h_xy = std::hypot(h.x(), h.y());
  if (h_xy < singular_tolerance * h.norm()) {
    el.i = h.z() > 0 ? 0 : pi;
  } else {
    el.i = std::atan2(h_xy, h.z());
    el.raan = wrap_two_pi(std::atan2(h.x(), -h.y()));
  }
  // Project on the basis to_state rebuilds from (i, raan), so the angles land where it expects.
  const auto [bp, bq] = plane_basis_of(el.i, el.raan);
  if (el.e < singular_tolerance) {
    el.e = 0;
  } else {
    el.argp = wrap_two_pi(std::atan2(e_vector.dot(bq), e_vector.dot(bp)));
  }
  el.nu = wrap_two_pi(std::atan2(state.r.dot(bq), state.r.dot(bp)) - el.argp);
  return el;
}

elements2 to_elements(const state2& state, double mu) {
  validate(state, mu, "orbit::to_elements");
  const elements3 el =
      to_elements(state3{{state.r.x(), state.r.y(), 0}, {state.v.x(), state.v.y(), 0}}, mu);
  if (el.i != 0) {
    throw_input_error("orbit::to_elements", "state",
                      "moving counter-clockwise, r_x v_y - r_y v_x > 0", angular_momentum(state));
  }
  return {el.a, el.e, el.argp, el.nu};
}

double mean_motion(double a, double mu) {
  constexpr std::string_view context = "orbit::mean_motion";
  require_positive(context, "a", a);
  require_positive(context, "mu", mu);
  return std::sqrt(mu / a) / a;
}

double period(double a, double mu) { return two_pi / mean_motion(a, mu); }

double specific_energy(const state2& state, double mu) {
  validate(state, mu, "orbit::specific_energy");
  return 0.5 * state.v.squaredNorm() - mu / state.r.norm();
}

double specific_energy(const state3& state, double mu) {
  validate(state, mu, "orbit::specific_energy");
  return 0.5 * state.v.squaredNorm() - mu / state.r.norm();
}

double angular_momentum(const state2& state) {
  return state.r.x() * state.v.y() - state.r.y() * state.v.x();
}

Eigen::Vector3d angular_momentum(const state3& state) { return state.r.cross(state.v); }

}  // namespace primer::orbit
