#include "primer/thrust/coast_jump.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "primer/error.hpp"
#include "primer/thrust/coast.hpp"

namespace primer::thrust {

namespace {

polar_point point_of(double t, const vec10& z) {
  polar_point p;
  p.t = t;
  p.x = z.head<5>();
  p.lambda = z.tail<5>();
  p.H = polar_h0<double>(p.x, p.lambda);  // on a coast H = H0, eq. (3.2)
  return p;
}

vec10 z_of(const polar_point& p) {
  vec10 z;
  z << p.x, p.lambda;
  return z;
}

// The coast's constants, or nullopt outside the closed form's domain.
std::optional<coast_elements> elements_of(double t, const vec10& z) {
  if (!z.allFinite() || !(z(polar::r) > 0.0) || !(z(polar::u_theta) > 0.0)) return std::nullopt;
  try {
    const coast_elements c = coast_elements_of(point_of(t, z));
    if (!(c.e < 1.0)) return std::nullopt;
    return c;
  } catch (const input_error&) {
    return std::nullopt;  // e >= 1 and the like: integrated instead
  }
}

}  // namespace

std::optional<ode::closed_segment<10>> closed_form_coast(double t, const vec10& z, double t1, bool stm,
                                                         const std::function<double(int, double, const vec10&)>& guard,
                                                         int guard_count) {
  if (!(t1 > t)) return std::nullopt;
  const std::optional<coast_elements> c = elements_of(t, z);
  if (!c) return std::nullopt;
  auto at = [&](double tt) { return z_of(coast_at(*c, tt)); };
  const double period = 2.0 * std::numbers::pi / c->mean_motion();
  const double step = std::min(t1 - t, period) / 64.0;
  const int samples = static_cast<int>(std::ceil((t1 - t) / step));
  ode::closed_segment<10> out;
  out.t = t1;
  out.fired = -1;
  // Guard j's value along the coast (the start counts as >= 0: the mode holds there by definition,
  // a rounding-level negative value included).
  auto g = [&](int j, double tt) { return tt <= t ? std::max(0.0, guard(j, t, z)) : guard(j, tt, at(tt)); };
  // Where guard j first falls through zero in [a, b] with g(a) >= 0 > g(b): TOMS 748 to rounding,
  // the right end of the final bracket (the guard has fallen there).
  auto root = [&](int j, double a, double b, double ga, double gb) {
    std::uintmax_t iterations = 60;
    const auto r = boost::math::tools::toms748_solve([&](double tt) { return g(j, tt); }, a, b, ga, gb,
                                                     boost::math::tools::eps_tolerance<double>(52), iterations);
    return g(j, r.second) <= 0.0 ? r.second : r.first;
  };
  std::vector<double> g0(guard_count), g1(guard_count), g2(guard_count);
  for (int j = 0; j < guard_count; ++j) g0[j] = g1[j] = g(j, t);
  double t0s = t, t1s = t;  // the two previous sample times
  for (int k = 1; k <= samples && out.fired < 0; ++k) {
    const double b = k == samples ? t1 : t + k * step;
    const vec10 zb = at(b);
    if (!zb.allFinite()) return std::nullopt;
    double first = b;
    for (int j = 0; j < guard_count; ++j) {
      g2[j] = guard(j, b, zb);
      double found = -1.0;
      if (g2[j] < 0.0) {
        found = root(j, t1s, b, g1[j], g2[j]);
      } else if (k >= 2 && g1[j] < g0[j] && g1[j] <= g2[j]) {
        // A local minimum of the guard between samples: a short excursion below zero (a burn
        // narrower than the sampling) would leave every sample positive. Brent's minimum in
        // [t0s, b], and the root before it when the minimum is negative.
        const auto m = boost::math::tools::brent_find_minima([&](double tt) { return g(j, tt); }, t0s, b, 52);
        if (m.second < 0.0) found = root(j, t0s, m.first, g0[j], m.second);
      }
      if (found >= 0.0 && (out.fired < 0 || found < first)) {
        first = found;
        out.fired = j;
      }
    }
    if (out.fired >= 0) out.t = first;
    t0s = t1s;
    t1s = b;
    g0 = g1;
    g1 = g2;
  }
  out.x = at(out.t);
  if (stm) {
    // Central differences of the closed-form flow at the fixed end time (see the header).
    for (int i = 0; i < 10; ++i) {
      const double h = 1e-6 * (1.0 + std::abs(z(i)));
      vec10 zp = z, zm = z;
      zp(i) += h;
      zm(i) -= h;
      const std::optional<coast_elements> cp = elements_of(t, zp), cm = elements_of(t, zm);
      if (!cp || !cm) return std::nullopt;
      out.stm.col(i) = (z_of(coast_at(*cp, out.t)) - z_of(coast_at(*cm, out.t))) / (2.0 * h);
    }
    if (!out.stm.allFinite()) return std::nullopt;
  }
  return out;
}

}  // namespace primer::thrust
