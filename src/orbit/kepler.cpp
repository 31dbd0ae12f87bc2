#include "primer/orbit/kepler.hpp"

#include <algorithm>
#include <array>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string_view>
#include <tuple>

#include "primer/error.hpp"

namespace primer::orbit {
namespace {

constexpr double pi = std::numbers::pi;
// 2 pi as an unevaluated sum hi + lo (Cody & Waite 1980), so that M - 2 pi k is exact to rounding.
constexpr double two_pi_hi = 2 * std::numbers::pi;
constexpr double two_pi_lo = 2.4492935982947064e-16;
// Beyond 2^53 consecutive doubles are >= 2 apart, more than |E - M| <= e < 1.
constexpr double no_reduction_limit = 0x1p53;

void require_eccentricity(std::string_view context, double e) {
  if (!(e >= 0 && e < 1)) throw_input_error(context, "e", "in [0, 1)", e);
}

// x = 2 pi revolutions + angle, with revolutions integral and |angle| <= pi to rounding.
struct reduced_angle {
  double angle;
  double revolutions;
};

reduced_angle reduce_two_pi(double x) {
  const double k = std::nearbyint(x / two_pi_hi);
  return {std::fma(-k, two_pi_hi, x) - k * two_pi_lo, k};
}

double add_revolutions(double angle, double revolutions) {
  return std::fma(revolutions, two_pi_hi, angle + revolutions * two_pi_lo);
}

// Taylor coefficients of (x - sin x) / x^3 and (1 - cos x) / x^2 in powers of x^2: nine terms
// reach double precision for |x| < 1.
constexpr int series_terms = 9;
constexpr std::array<double, series_terms> series(int first_factorial) {
  std::array<double, series_terms> c{};
  double factorial = 1;
  for (int n = 2; n <= first_factorial; ++n) factorial *= n;
  for (int k = 0; k < series_terms; ++k) {
    c[k] = (k % 2 == 0 ? 1.0 : -1.0) / factorial;
    factorial *= (first_factorial + 2 * k + 1) * (first_factorial + 2 * k + 2);
  }
  return c;
}
constexpr auto x_minus_sin_series = series(3);
constexpr auto one_minus_cos_series = series(2);

double horner(const std::array<double, series_terms>& c, double x2) {
  double sum = c.back();
  for (int k = series_terms - 2; k >= 0; --k) sum = sum * x2 + c[k];
  return sum;
}

// sin x, cos x and the cancellation-prone x - sin x, 1 - cos x, all to full relative precision:
// from the series for |x| < 1, directly beyond (where x - sin x loses under 3 bits).
struct trig_parts {
  double sin, cos, x_minus_sin, one_minus_cos;
};

trig_parts trig(double x) {
  if (std::abs(x) >= 1) {
    const double s = std::sin(x);
    const double c = std::cos(x);
    return {s, c, x - s, 1 - c};
  }
  const double x2 = x * x;
  const double xms = x * x2 * horner(x_minus_sin_series, x2);
  const double omc = x2 * horner(one_minus_cos_series, x2);
  return {x - xms, 1 - omc, xms, omc};
}

// Root of F(x) = linear x + cubic (x - sin x) + quadratic (1 - cos x) - target in [lo, hi] by
// Halley's method from guess. Ordinary Kepler's equation is linear = 1 - e, cubic = e,
// quadratic = 0; the difference form is linear = r0/a, cubic = e cos E0, quadratic = e sin E0.
// Writing F this way, not as x - e sin x, keeps it exact to rounding where F' = 1 - e cos E -> 0.
double halley_root(double guess, double lo, double hi, double linear, double cubic,
                   double quadratic, double target) {
  const auto f = [=](double x) {
    const trig_parts t = trig(x);
    return std::tuple{linear * x + cubic * t.x_minus_sin + quadratic * t.one_minus_cos - target,
                      linear + cubic * t.one_minus_cos + quadratic * t.sin,
                      cubic * t.sin + quadratic * t.cos};
  };
  // Halley triples the correct digits per step: once a step is below 2^-25 relative, the iterate
  // it produces is correct to rounding, so asking for half the digits costs no accuracy and saves
  // the step that would only confirm convergence.
  constexpr int digits = std::numeric_limits<double>::digits / 2;
  std::uintmax_t max_iterations = 20;
  return boost::math::tools::halley_iterate(f, std::clamp(guess, lo, hi), lo, hi, digits,
                                            max_iterations);
}

// Markley (1995), Celest. Mech. Dyn. Astron. 63, 101-111, eqs. (5), (9), (10), (14), (15), (20):
// the root of a cubic approximation to Kepler's equation for M in [0, pi], uniformly good
// including e -> 1, M -> 0, where simple starters (E = M, E = M + e) make Newton crawl.
double markley_starter(double m, double e) {
  constexpr double pi2 = pi * pi;
  const double one_minus_e = 1 - e;
  const double alpha = (3 * pi2 + 1.6 * pi * (pi - m) / (1 + e)) / (pi2 - 6);
  const double d = 3 * one_minus_e + alpha * e;
  const double q = 2 * alpha * d * one_minus_e - m * m;
  const double r = 3 * alpha * d * (d - one_minus_e) * m + m * m * m;
  const double root = std::abs(r) + std::sqrt(std::max(0.0, q * q * q + r * r));
  const double w = std::cbrt(root * root);
  return (2 * r * w / (w * w + w * q + q * q) + m) / d;
}

// beta = e / (1 + sqrt(1 - e^2)) of the true <-> eccentric relations, and 1 - beta without
// cancellation as e -> 1.
struct beta_parts {
  double beta, one_minus_beta;
};

beta_parts beta_of(double e) {
  const double s = std::sqrt((1 - e) * (1 + e));
  return {e / (1 + s), ((1 - e) + s) / (1 + s)};
}

}  // namespace

double solve_kepler(double mean_anomaly, double e) {
  constexpr std::string_view context = "orbit::solve_kepler";
  require_eccentricity(context, e);
  require_finite(context, "mean_anomaly", mean_anomaly);
  if (std::abs(mean_anomaly) >= no_reduction_limit) return mean_anomaly;
  const auto [m, revolutions] = reduce_two_pi(mean_anomaly);
  // E is odd in M; on [0, pi], E - M = e sin E lies in [0, e].
  const double lo = std::abs(m);
  const double hi = std::min(lo + e, pi);
  const double reduced =
      lo < hi ? halley_root(markley_starter(lo, e), lo, hi, 1 - e, e, 0, lo) : lo;
  return add_revolutions(std::copysign(reduced, m), revolutions);
}

double solve_kepler_difference(double mean_motion_dt, double r0_over_a, double e_sin_e0) {
  constexpr std::string_view context = "orbit::solve_kepler_difference";
  require_finite(context, "mean_motion_dt", mean_motion_dt);
  require_finite(context, "e_sin_e0", e_sin_e0);
  if (!(r0_over_a > 0 && r0_over_a < 2)) {
    throw_input_error(context, "r0_over_a", "in (0, 2)", r0_over_a);
  }
  const double e_cos_e0 = 1 - r0_over_a;
  const double e = std::hypot(e_cos_e0, e_sin_e0);
  if (!(e < 1)) {
    throw_input_error(context, "sqrt((1 - r0_over_a)^2 + e_sin_e0^2)", "< 1 (an ellipse)", e);
  }
  if (std::abs(mean_motion_dt) >= no_reduction_limit) return mean_motion_dt;
  // F(dE + 2 pi) = F(dE) + 2 pi, so solve for the reduced time and add the revolutions back.
  const auto [tau, revolutions] = reduce_two_pi(mean_motion_dt);
  // Start from the ordinary solve through E0 and M0; it may be off where M0 = E0 - e sin E0
  // cancels, which the Halley steps on the difference form then remove.
  const double e0 = std::atan2(e_sin_e0, e_cos_e0);
  const double guess = solve_kepler(mean_from_eccentric(e0, e) + tau, e) - e0;
  // F(x) - x = e (sin E0 - sin(E0 + x)), so the root lies within 2e of tau.
  const double reduced = halley_root(guess, tau - 2, tau + 2, r0_over_a, e_cos_e0, e_sin_e0, tau);
  return add_revolutions(reduced, revolutions);
}

double mean_from_eccentric(double eccentric_anomaly, double e) {
  constexpr std::string_view context = "orbit::mean_from_eccentric";
  require_eccentricity(context, e);
  require_finite(context, "eccentric_anomaly", eccentric_anomaly);
  return (1 - e) * eccentric_anomaly + e * trig(eccentric_anomaly).x_minus_sin;
}

double true_from_eccentric(double eccentric_anomaly, double e) {
  constexpr std::string_view context = "orbit::true_from_eccentric";
  require_eccentricity(context, e);
  require_finite(context, "eccentric_anomaly", eccentric_anomaly);
  const auto [beta, one_minus_beta] = beta_of(e);
  // 1 - beta cos E = (1 - beta) + 2 beta sin^2(E/2), positive and free of cancellation.
  const double half = std::sin(0.5 * eccentric_anomaly);
  return eccentric_anomaly + 2 * std::atan2(beta * std::sin(eccentric_anomaly),
                                            one_minus_beta + 2 * beta * half * half);
}

double eccentric_from_true(double true_anomaly, double e) {
  constexpr std::string_view context = "orbit::eccentric_from_true";
  require_eccentricity(context, e);
  require_finite(context, "true_anomaly", true_anomaly);
  const auto [beta, one_minus_beta] = beta_of(e);
  // 1 + beta cos nu = (1 - beta) + 2 beta cos^2(nu/2).
  const double half = std::cos(0.5 * true_anomaly);
  return true_anomaly -
         2 * std::atan2(beta * std::sin(true_anomaly), one_minus_beta + 2 * beta * half * half);
}

double mean_from_true(double true_anomaly, double e) {
  return mean_from_eccentric(eccentric_from_true(true_anomaly, e), e);
}

double true_from_mean(double mean_anomaly, double e) {
  return true_from_eccentric(solve_kepler(mean_anomaly, e), e);
}

}  // namespace primer::orbit
