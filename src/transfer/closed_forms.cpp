#include "primer/transfer/closed_forms.hpp"

#include <cmath>
#include <numbers>

#include "primer/error.hpp"

namespace primer::transfer {

namespace {
constexpr double pi = std::numbers::pi;

void require_duration(const char* context, double T) {
  require_finite(context, "T", T);
  if (!(T > 0.0)) throw_input_error(context, "T", "> 0", T);
}

// Reduces to [0, 2 pi).
double wrap(double a) {
  const double w = std::fmod(a, 2.0 * pi);
  return w < 0.0 ? w + 2.0 * pi : w;
}

// n with 2 (n - 1) pi < T < 2 n pi, or none when T is a multiple of 2 pi (to 1e-12 relative).
std::optional<double> revolution(double T) {
  const double r = T / (2.0 * pi);
  if (std::abs(r - std::round(r)) <= 1e-12 * std::max(1.0, r)) return std::nullopt;
  return std::floor(r) + 1.0;
}
}  // namespace

double circle_in_plane_cost(double lambda, double T) {
  require_duration("circle_in_plane_cost", T);
  const double s2 = std::sin(0.5 * T);
  return lambda * lambda * (5.0 * T + 3.0 * std::sin(T)) /
         (8.0 * (5.0 * T * T + 3.0 * T * std::sin(T) - 32.0 * s2 * s2));
}

double circle_out_of_plane_cost(double alpha, double phi1, double tau0, double T) {
  require_duration("circle_out_of_plane_cost", T);
  const double s = std::sin(T);
  return alpha * alpha * (T - s * std::cos(2.0 * (phi1 - tau0) - T)) / (T * T - s * s);
}

double elements_cost(const elements_cost_parameters& p) {
  require_duration("elements_cost", p.T);
  const double T = p.T, st = std::sin(T), sh = std::sin(0.5 * T);
  const double a = 5.0 * T - 3.0 * st;
  const double den = 5.0 * T * T + 3.0 * T * st - 32.0 * sh * sh;
  const double e0 = p.eps0, E = p.E, w = p.omega_f, t0 = p.tau0;
  const double in_plane =
      0.25 * p.lambda * p.lambda * (25.0 * T * T - 9.0 * st * st) -
      8.0 * e0 * p.lambda * sh * a * (E * std::cos(t0 - w + 0.5 * T) - std::cos(t0 + 0.5 * T)) +
      2.0 * e0 * e0 *
          ((5.0 * T * T - 16.0 * sh * sh) * (1.0 - 2.0 * E * std::cos(w) + E * E) -
           (3.0 * T * st - 16.0 * sh * sh) *
               (std::cos(2.0 * t0 + T) - 2.0 * E * std::cos(2.0 * t0 + T - w) +
                E * E * std::cos(2.0 * t0 + T - 2.0 * w)));
  const double out =
      p.i_f * p.i_f * (T - st * std::cos(2.0 * t0 + T - 2.0 * p.Omega_f)) / (T * T - st * st);
  return in_plane / (2.0 * a * den) + out;
}

std::optional<double> departure_rule_aligned(double T) {
  require_duration("departure_rule_aligned", T);
  const auto n = revolution(T);
  if (!n) return std::nullopt;
  return wrap(-0.5 * T + (*n - 1.0) * pi);
}

std::optional<double> departure_rule_opposite(double T) {
  require_duration("departure_rule_opposite", T);
  const auto n = revolution(T);
  if (!n) return std::nullopt;
  return wrap(-0.5 * T + *n * pi);
}

}  // namespace primer::transfer
