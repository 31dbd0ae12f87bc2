#include "primer/thrust/relight.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <boost/math/tools/toms748_solve.hpp>

#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"

namespace primer::thrust {

namespace {

constexpr const char* context = "thrust relight";
constexpr double pi = std::numbers::pi;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

// Angle in (-pi, pi].
double wrap(double a) {
  a = std::remainder(a, 2 * pi);
  return a <= -pi ? a + 2 * pi : a;
}

relight_result not_applicable(std::string reason) {
  relight_result r;
  r.reason = std::move(reason);
  return r;
}

// The rate of the primer magnitude lambda = |(lambda_u_r, lambda_u_theta)| (eq. 3.4) on a coast,
// which is dHbar_1/dt there, by the adjoint equations (3.8) written out at the end of seed
// section 3:
//   lambda_u_r' = -lambda_r + lambda_u_theta u_theta / r,
//   lambda_u_theta' = -lambda_theta / r - 2 lambda_u_r u_theta / r + lambda_u_theta u_r / r.
double primer_rate(const vec5& x, const vec5& l) {
  const double r = x(polar::r), ur = x(polar::u_r), ut = x(polar::u_theta);
  const double lur = l(polar::u_r), lut = l(polar::u_theta);
  const double dlur = -l(polar::r) + lut * ut / r;
  const double dlut = -l(polar::theta) / r - 2 * lur * ut / r + lut * ur / r;
  return (lur * dlur + lut * dlut) / std::hypot(lur, lut);
}

// The numerical fallback. Events on z = [x; lambda]: 0 the signal Hbar_1 rising (the relight),
// 1 its maximum, 2 its minimum (the rate of lambda falling / rising through 0). A positive
// maximum reached without event 0 means a short positive arc fell inside one step (near an apse
// of an eccentric coast, or at a loose tolerance): the signal is increasing from the preceding
// minimum to that maximum, so the relight is bracketed there and located by TOMS 748
// (Boost.Math) on integrations from the minimum.
relight_result numerical_relight(const polar_point& p, const rocket& engine,
                                 const relight_options& opt) {
  const double r = p.x(polar::r), v2 = p.x.segment<2>(polar::u_r).squaredNorm();
  const double energy = 0.5 * v2 - 1 / r;
  if (!(energy < 0)) {
    return not_applicable("the coast is not elliptic (energy " + format_number(energy) +
                          " >= 0): no period to bound the search");
  }
  // A cutoff: the signal must not be rising (to first order) at the start.
  const double scale = std::hypot(p.lambda(polar::u_r), p.lambda(polar::u_theta));
  const double rate = primer_rate(p.x, p.lambda);
  if (rate > opt.cutoff_tol * scale * (1 + std::sqrt(v2) / r)) {
    return not_applicable("not a cutoff: the switching signal rises at this point (dHbar_1/dt = " +
                          format_number(rate) + " > 0)");
  }
  const double period = 2 * pi * std::pow(-2 * energy, -1.5);
  const double c = engine.c;
  using vec10 = Eigen::Matrix<double, 10, 1>;
  auto h1 = [c](const polar_point& q) { return polar_h1_max<double>(q.x, q.lambda, c); };
  auto rate_of = [](double, const vec10& z) {
    const vec5 x = z.head<5>(), l = z.tail<5>();
    return primer_rate(x, l);
  };
  const std::array<ode::event<10>, 3> events{
      ode::event<10>{[c](double, const vec10& z) {
                       const vec5 x = z.head<5>(), l = z.tail<5>();
                       return polar_h1_max<double>(x, l, c);
                     },
                     ode::direction::rising},
      ode::event<10>{rate_of, ode::direction::falling},
      ode::event<10>{rate_of, ode::direction::rising}};
  relight_result res;
  res.rule = relight_rule::numerical;
  res.sigma = res.cos_f2 = res.f_cutoff = res.f_relight = nan;
  const double t_end = p.t + opt.max_revolutions * period;
  polar_point from = p;
  std::optional<polar_point> low;  // the last minimum of the signal
  for (;;) {
    const auto out = integrate_coast(from, t_end, opt.integration_tol, events);
    if (out.status == ode::status::completed) {
      res.status = relight_status::no_relight;
      res.reason = "no relight within " + format_number(opt.max_revolutions) +
                   " revolutions (numerical search)";
      return res;
    }
    if (out.status != ode::status::event) {
      res.reason = std::string("the coast integration failed: ") + ode::to_string(out.status);
      return res;
    }
    if (out.event_index == 0) {
      res.point = out.point;
      break;
    }
    if (out.event_index == 2) low = out.point;
    if (out.event_index == 1 && h1(out.point) > 0) {
      if (!low || !(h1(*low) < 0)) {
        res.reason = "the numerical search lost the signal's minimum before a positive maximum";
        return res;
      }
      const polar_point a = *low;
      auto g = [&](double t) { return h1(integrate_coast(a, t, opt.integration_tol).point); };
      std::uintmax_t iters = 100;
      const auto [t0, t1] = boost::math::tools::toms748_solve(
          g, a.t, out.point.t, h1(a), h1(out.point),
          boost::math::tools::eps_tolerance<double>(50), iters);
      res.point = integrate_coast(a, 0.5 * (t0 + t1), opt.integration_tol).point;
      break;
    }
    from = out.point;
  }
  res.status = relight_status::found;
  res.duration = res.point.t - p.t;
  res.polar_angle = res.point.x(polar::theta) - p.x(polar::theta);
  res.signal = h1(res.point);
  return res;
}

// The anomaly, P0 and R0 of the cutoff (see the header: from the state or the primer direction,
// whichever is better conditioned).
struct cutoff_reading {
  double e, f_geo, f, P0, R0;
};
cutoff_reading read_cutoff(const orbital_linear_point& o) {
  cutoff_reading c{};
  const double ecos = (o.u_theta - o.z) / o.z, esin = o.u_r / o.z;
  c.e = std::hypot(ecos, esin);
  c.f_geo = std::atan2(esin, ecos);
  c.R0 = o.Lambda_z + o.Lambda_u_theta;  // (7.28)
  const double prim = std::hypot(o.Lambda_u_r, o.Lambda_u_theta);
  if (c.e >= prim / (prim + std::abs(c.R0))) {
    c.f = c.f_geo;
    c.P0 = o.Lambda_u_r * std::sin(c.f) + o.Lambda_u_theta * std::cos(c.f);  // (7.15) inverted
  } else {
    double g = std::atan2(o.Lambda_u_r, o.Lambda_u_theta);
    c.P0 = prim;
    if (std::cos(g - c.f_geo) < 0) {  // Lambda = P0 (sin f, cos f) with P0 < 0
      g += pi;
      c.P0 = -prim;
    }
    c.f = wrap(g);
  }
  c.f = wrap(c.f);
  return c;
}

}  // namespace

const char* to_string(relight_status s) {
  switch (s) {
    case relight_status::found: return "found";
    case relight_status::no_relight: return "no_relight";
    case relight_status::not_applicable: return "not_applicable";
  }
  return "?";
}

const char* to_string(relight_rule r) {
  switch (r) {
    case relight_rule::none: return "none";
    case relight_rule::symmetric: return "symmetric";
    case relight_rule::asymmetric: return "asymmetric";
    case relight_rule::circular: return "circular";
    case relight_rule::zero_p0: return "zero_p0";
    case relight_rule::numerical: return "numerical";
  }
  return "?";
}

void relight_options::validate() const {
  require_in_range(context, "zero_tol", zero_tol, 0.0, 1.0);
  require_in_range(context, "cutoff_tol", cutoff_tol, 0.0, 1.0);
  require_finite(context, "max_revolutions", max_revolutions);
  if (!(max_revolutions > 0)) throw_input_error(context, "max_revolutions", "> 0", max_revolutions);
  require_finite(context, "integration_tol", integration_tol);
  if (!(integration_tol > 0 && integration_tol <= 1e-3))
    throw_input_error(context, "integration_tol", "in (0, 1e-3]", integration_tol);
}

orbital_linear_point free_coast_at(double Z, double e, double f, double P0, double R0) {
  orbital_linear_point o;
  const double s = std::sin(f), c = std::cos(f);
  o.z = Z;                    // (7.9)
  o.u_r = Z * e * s;          // (7.10)
  o.u_theta = Z * (1 + e * c);  // (7.11)
  o.Lambda_u_r = P0 * s;      // (7.28)
  o.Lambda_u_theta = P0 * c;
  o.Lambda_z = R0 - P0 * c;
  return o;
}

double sigma_8_17(double z, double x, double e, double P0, double R0) {
  const double k = 1 + e * R0 / P0;
  return 0.25 * std::pow(z / x, 3) * k * k;
}

double sigma_8_19(const orbital_linear_point& o) {
  // (8.19) with the printed z / (4 u_theta^2) read as z / (4 u_theta^3): with
  // sgn(u_r Lambda_u_r) = sgn(P0), sqrt(u_r^2 + (u_theta - z)^2) = z e and
  // sqrt(Lambda_u_r^2 + Lambda_u_theta^2) = |P0| the bracket is z k, and (8.17) is
  // z^3 k^2 / (4 x^3).
  const double ze = std::hypot(o.u_r, o.u_theta - o.z);
  const double b = o.z + sgn(o.u_r * o.Lambda_u_r) * (o.Lambda_z + o.Lambda_u_theta) * ze /
                             std::hypot(o.Lambda_u_r, o.Lambda_u_theta);
  return o.z / (4 * std::pow(o.u_theta, 3)) * b * b;
}

double y_8_16(double x, double sigma) { return x * (sigma + std::sqrt(sigma * sigma + 2 * sigma)); }

double cos_relight_8_5(double cos_f_c, double P0, double R0) {
  return -cos_f_c + 4 * R0 / (3 * P0);
}

orbital_linear_point asymmetric_relight_8_19(const orbital_linear_point& c) {
  orbital_linear_point r = c;
  const double sigma = sigma_8_19(c);
  r.u_theta = y_8_16(c.u_theta, sigma);  // (8.19)
  r.u_r = sgn(c.u_r) * std::sqrt(c.u_r * c.u_r + c.u_theta * c.u_theta - r.u_theta * r.u_theta +
                                 2 * c.z * (r.u_theta - c.u_theta));  // (8.20)
  // (8.21): Lambda_u_theta / (u_theta - z), Lambda_u_r / u_r, Lambda_z + Lambda_u_theta invariant.
  r.Lambda_u_theta = c.Lambda_u_theta / (c.u_theta - c.z) * (r.u_theta - c.z);
  r.Lambda_u_r = c.Lambda_u_r / c.u_r * r.u_r;
  r.Lambda_z = c.Lambda_z + c.Lambda_u_theta - r.Lambda_u_theta;
  return r;
}

orbital_linear_point symmetric_relight_8_15(const orbital_linear_point& c) {
  orbital_linear_point r = c;
  r.u_r = -c.u_r;
  r.Lambda_u_r = -c.Lambda_u_r;
  return r;
}

relight_result relight_anomaly(double e, double f_c, double P0, double R0, double u_r_sign) {
  relight_result res;
  res.f_cutoff = f_c;
  const double cc = std::cos(f_c), sc = std::sin(f_c);
  if (P0 == 0 && (e == 0 || R0 == 0)) {
    res.reason = "the switching signal is constant on this coast (P0 = 0 and e R0 = 0): a "
                 "singular arc, not a cutoff";
    return res;
  }
  const double wc = 1 + e * cc;
  // sigma (8.17) as kappa^2 / (4 P0^2 w_c^3), kappa = P0 k; D P0^2 = (w_c^3 - k^2) P0^2 / e.
  const double kappa = P0 + e * R0;
  res.sigma = kappa * kappa / (4 * P0 * P0 * wc * wc * wc);
  const double DP2 = P0 * P0 * (3 * cc + 3 * e * cc * cc + e * e * cc * cc * cc) - 2 * P0 * R0 -
                     e * R0 * R0;
  const double g = 1 + 2 / (std::sqrt(1 + 2 / res.sigma) + 1);  // 1 + sqrt(s^2 + 2s) - s
  const double dc = -DP2 / (P0 * P0 * wc * wc * g);  // cos f'' - cos f_c from (8.16)
  res.cos_f2 = cc + dc;
  res.root_exists = std::abs(res.cos_f2) <= 1;  // (8.18)
  // sgn((sigma - 1/4) u_r): sigma - 1/4 = -e D / (4 w_c^3).
  res.selection = static_cast<int>(-sgn(DP2) * u_r_sign);
  // The signal is negative strictly between cos f_c and cos f''; cos f moves as -sin f.
  // At an apse (|sin f_c| at rounding level, f_c = pi included) cos f moves away from +-1.
  const bool apse = std::abs(sc) <= 8 * std::numeric_limits<double>::epsilon();
  const double motion = apse ? -cc : -sc;
  if (!(dc * motion > 0)) {
    res.reason = dc == 0 ? "not a cutoff: the switching signal touches zero from above (double "
                           "root, sigma = 1/4)"
                         : "not a cutoff: the switching signal rises at this point "
                           "((sigma - 1/4) u_r > 0, the seed's case (1))";
    return res;
  }
  res.status = relight_status::found;
  if (res.root_exists) {
    const double a = std::acos(res.cos_f2);
    res.rule = relight_rule::asymmetric;
    if (apse ? cc > 0 : sc > 0) {
      res.f_relight = a;  // f_c in [0, pi): down to cos f'' before the apocentre
    } else {
      res.f_relight = f_c < 0 ? -a : 2 * pi - a;  // up to cos f'' before the pericentre
    }
  } else {
    res.rule = relight_rule::symmetric;
    if (apse) {
      res.status = relight_status::no_relight;
      res.f_relight = f_c + 2 * pi;
      res.reason = "the cutoff is at an apse and the other root lies beyond the opposite apse: "
                   "the signal is negative all round and only touches zero, the coast goes on "
                   "forever";
      return res;
    }
    res.f_relight = f_c > 0 ? 2 * pi - f_c : -f_c;
  }
  if (e == 0) res.rule = relight_rule::circular;
  if (P0 == 0) res.rule = relight_rule::zero_p0;
  return res;
}

relight_result next_relight(const polar_point& p, const rocket& engine,
                            const relight_options& opt) {
  engine.validate();
  opt.validate();
  require_finite(context, "t", p.t);
  for (int k = 0; k < 5; ++k) {
    require_finite(context, "x", p.x(k));
    require_finite(context, "lambda", p.lambda(k));
  }
  require_finite(context, "H", p.H);
  if (!(p.x(polar::r) > 0)) throw_input_error(context, "r", "> 0", p.x(polar::r));
  if (!(p.x(polar::mu) > 0)) throw_input_error(context, "mu", "> 0", p.x(polar::mu));
  const double lam = std::hypot(p.lambda(polar::u_r), p.lambda(polar::u_theta));
  const double mass_term = p.x(polar::mu) * p.lambda(polar::mu) / engine.c;
  const double h1 = lam + mass_term;  // (3.5)
  if (!(std::abs(h1) <= opt.cutoff_tol * (lam + std::abs(mass_term)))) {
    throw_input_error(context, "lambda_mu",
                      "such that Hbar_1 = lambda + mu lambda_mu / c = 0 at a cutoff (to " +
                          format_number(opt.cutoff_tol) + " relative), Hbar_1 =",
                      h1);
  }
  if (lam == 0) return not_applicable("the primer vector (lambda_u_r, lambda_u_theta) is zero");

  const double scale = p.lambda.head<4>().norm();
  const double H0 = polar_h0<double>(p.x, p.lambda);
  const bool free_free = std::abs(p.lambda(polar::theta)) <= opt.zero_tol * scale &&
                         std::abs(H0) <= opt.zero_tol * scale;
  // The closed form needs the orbital-linear variables (7.1), u_theta > 0, and an elliptic coast.
  const double energy = 0.5 * p.x.segment<2>(polar::u_r).squaredNorm() - 1 / p.x(polar::r);
  if (!opt.closed_form || !free_free || !(p.x(polar::u_theta) > 0) || !(energy < 0)) {
    return numerical_relight(p, engine, opt);
  }

  polar_point q = p;
  q.H = H0;
  const orbital_linear_point o = to_orbital_linear(q);
  const cutoff_reading c = read_cutoff(o);
  relight_result res = relight_anomaly(c.e, c.f, c.P0, c.R0, sgn(o.u_r));
  if (res.status != relight_status::found) return res;

  // The coast at f_r by (7.28), (8.20)-(8.21); the time by Kepler (7.24) from the state's own
  // anomaly, so that the duration is that of the geometric arc f_geo -> f_geo + (f_r - f_c).
  const double df = res.f_relight - res.f_cutoff;
  orbital_linear_point r = free_coast_at(o.z, c.e, res.f_relight, c.P0, c.R0);
  r.theta = o.theta + df;
  r.mu = o.mu;
  r.Lambda_mu = o.Lambda_mu;
  r.Lambda_t = o.Lambda_t;
  r.K = o.K;
  const double n = o.z * o.z * o.z * std::pow(1 - c.e * c.e, 1.5);
  const double dM =
      orbit::mean_from_true(c.f_geo + df, c.e) - orbit::mean_from_true(c.f_geo, c.e);
  r.t = o.t + dM / n;
  res.point = to_polar(r);
  res.duration = r.t - o.t;
  res.polar_angle = df;
  res.signal = polar_h1_max<double>(res.point.x, res.point.lambda, engine.c);
  return res;
}

}  // namespace primer::thrust
