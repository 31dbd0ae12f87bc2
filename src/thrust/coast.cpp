#include "primer/thrust/coast.hpp"

#include <cmath>

#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/pmp/extremal.hpp"

namespace primer::thrust {

namespace {

constexpr const char* context = "thrust coast";

// The bracketed functions of E in eqs. (7.18) and (7.22), each zero at the pericentre E = 0.
double g_p(double E, double e) {
  return (1 + e * e) * std::sin(E) - 1.5 * e * E - 0.25 * e * std::sin(2 * E);
}
double g_q(double E, double e) { return 1 - std::cos(E) - 0.25 * e * (1 - std::cos(2 * E)); }
double g_r(double E, double e) {
  return 3 * E + e * (e * e - 5) * std::sin(E) + 0.5 * e * e * std::sin(2 * E);
}

// Coefficients of the Lambda_t terms: P, Q, R (7.18), (7.22).
struct lambda_t_coefficients {
  double p, q, r;
};
lambda_t_coefficients coefficients(const coast_elements& c) {
  const double z4 = std::pow(c.Z, 4), s = 1 - c.e * c.e;
  return {2 * c.Lambda_t / (z4 * s * s * std::sqrt(s)), 2 * c.Lambda_t / (z4 * s * s),
          c.Lambda_t / (z4 * s * s * std::sqrt(s))};
}

void require_polar_domain(const vec5& x) {
  require_finite(context, "r", x(polar::r));
  if (!(x(polar::r) > 0)) throw_input_error(context, "r", "> 0", x(polar::r));
  require_finite(context, "u_theta", x(polar::u_theta));
  if (!(x(polar::u_theta) > 0))
    throw_input_error(context, "u_theta", "> 0 (prograde)", x(polar::u_theta));
}

}  // namespace

double coast_elements::mean_motion() const { return Z * Z * Z * std::pow(1 - e * e, 1.5); }

orbital_linear_point to_orbital_linear(const polar_point& p) {
  require_polar_domain(p.x);
  orbital_linear_point o;
  const double r = p.x(polar::r), ut = p.x(polar::u_theta);
  o.theta = p.x(polar::theta);
  o.z = 1 / (r * ut);  // (7.1)
  o.t = p.t;
  o.u_r = p.x(polar::u_r);
  o.u_theta = ut;
  o.mu = p.x(polar::mu);
  // (7.2) solved for the new multipliers.
  o.Lambda_z = -p.lambda(polar::r) / (o.z * o.z * ut);
  o.Lambda_u_r = p.lambda(polar::u_r);
  o.Lambda_u_theta = p.lambda(polar::u_theta) + (o.z / ut) * o.Lambda_z;
  o.Lambda_mu = p.lambda(polar::mu);
  o.Lambda_t = -p.H;
  o.K = -p.lambda(polar::theta);
  return o;
}

polar_point to_polar(const orbital_linear_point& o) {
  polar_point p;
  p.t = o.t;
  p.x << 1 / (o.z * o.u_theta), o.theta, o.u_r, o.u_theta, o.mu;
  p.lambda << -o.z * o.z * o.u_theta * o.Lambda_z, -o.K, o.Lambda_u_r,
      o.Lambda_u_theta - (o.z / o.u_theta) * o.Lambda_z, o.Lambda_mu;  // (7.2)
  p.H = -o.Lambda_t;
  return p;
}

coast_elements coast_elements_of(const polar_point& p) {
  for (int k = 0; k < 5; ++k) {
    require_finite(context, "x", p.x(k));
    require_finite(context, "lambda", p.lambda(k));
  }
  require_finite(context, "H", p.H);
  require_finite(context, "t", p.t);
  const orbital_linear_point o = to_orbital_linear(p);
  coast_elements c;
  c.Z = o.z;
  // (7.10)-(7.13): u_r = Z e sin f, u_theta - Z = Z e cos f.
  const double ecos = (o.u_theta - o.z) / o.z, esin = o.u_r / o.z;
  c.e = std::hypot(ecos, esin);
  if (!(c.e < 1)) throw_input_error(context, "eccentricity", "< 1 (an elliptic coast)", c.e);
  const double f = std::atan2(esin, ecos);
  c.theta0 = o.theta - f;
  const double E = orbit::eccentric_from_true(f, c.e);
  c.t0 = o.t - orbit::mean_from_eccentric(E, c.e) / c.mean_motion();  // (7.24)
  c.Lambda_t = o.Lambda_t;
  c.K = o.K;
  c.mu = o.mu;
  c.Lambda_mu = o.Lambda_mu;
  // (7.15) inverted (a rotation by f), then the pericentre values by (7.18), (7.22).
  const double P = o.Lambda_u_r * std::sin(f) + o.Lambda_u_theta * std::cos(f);
  const double Q = o.Lambda_u_r * std::cos(f) - o.Lambda_u_theta * std::sin(f);
  const auto k = coefficients(c);
  c.P0 = P - k.p * g_p(E, c.e);
  c.Q0 = Q + k.q * g_q(E, c.e);
  c.R0 = o.Lambda_z + o.Lambda_u_theta - k.r * g_r(E, c.e);
  return c;
}

orbital_linear_point coast_orbital_linear_at(const coast_elements& c, double t) {
  require_finite(context, "t", t);
  const double E = orbit::solve_kepler(c.mean_motion() * (t - c.t0), c.e);  // (7.24)
  const double f = orbit::true_from_eccentric(E, c.e);
  orbital_linear_point o;
  o.theta = c.theta0 + f;
  o.t = t;
  o.z = c.Z;                                  // (7.9)
  o.u_r = c.Z * c.e * std::sin(f);            // (7.10)
  o.u_theta = c.Z * (1 + c.e * std::cos(f));  // (7.11)
  o.mu = c.mu;                                // (7.12)
  const auto k = coefficients(c);
  const double P = c.P0 + k.p * g_p(E, c.e);  // (7.18)
  const double Q = c.Q0 - k.q * g_q(E, c.e);
  o.Lambda_u_r = P * std::sin(f) + Q * std::cos(f);  // (7.15)
  o.Lambda_u_theta = P * std::cos(f) - Q * std::sin(f);
  o.Lambda_z = c.R0 + k.r * g_r(E, c.e) - o.Lambda_u_theta;  // (7.22)
  o.Lambda_t = c.Lambda_t;
  o.Lambda_mu = c.Lambda_mu;
  o.K = c.K;
  return o;
}

polar_point coast_at(const coast_elements& c, double t) {
  return to_polar(coast_orbital_linear_at(c, t));
}

double coast_k(const coast_elements& c) {
  return c.e * c.Z * c.Q0 + c.Lambda_t / (c.Z * c.Z * c.Z * (1 + c.e) * (1 + c.e));  // (7.23)
}

double q0_angle_free(double Z, double e, double Lambda_t) {
  require_finite(context, "Z", Z);
  if (!(e > 0 && e < 1)) throw_input_error(context, "e", "in (0, 1) for (7.25)", e);
  return -Lambda_t / (e * std::pow(Z, 4) * (1 + e) * (1 + e));  // (7.23) with K = 0
}

Eigen::Vector3d multipliers_time_free(double P0, double Q0, double R0, double f) {
  const double lur = P0 * std::sin(f) + Q0 * std::cos(f);  // (7.27)
  const double lut = P0 * std::cos(f) - Q0 * std::sin(f);
  return {lur, lut, R0 - lut};
}

Eigen::Vector3d multipliers_free(double P0, double R0, double f) {
  return {P0 * std::sin(f), P0 * std::cos(f), R0 - P0 * std::cos(f)};  // (7.28)
}

Eigen::Vector2d eq_7_19(const coast_elements& c, double E) {
  const double e = c.e, s = 1 - e * e, rs = std::sqrt(s), cE = std::cos(E), sE = std::sin(E);
  const double a = c.Lambda_t / (std::pow(c.Z, 4) * s * s);
  // (7.15) x (7.18) multiplied out; the printed (7.19) lacks the factor e of the secular terms
  // and has a different sin E coefficient in Lambda_u_theta (docs/SEEDS.md).
  const double ur =
      c.P0 * rs * sE + c.Q0 * (cE - e) +
      a * (2 * (1 + e) * (1 - cE) + 0.5 * e * e * (1 - std::cos(2 * E)) - 3 * e * E * sE);
  const double ut =
      c.P0 * (cE - e) - c.Q0 * rs * sE +
      (a / rs) * (3 * e * e * E - 3 * e * E * cE + (2 - 3 * e - 2 * e * e - 1.25 * e * e * e) * sE +
                  2.5 * e * e * std::sin(2 * E) - 0.25 * e * e * e * std::sin(3 * E));
  return {ur, ut};
}

numerical_coast integrate_coast(const polar_point& p, double t1, double tol,
                                std::span<const ode::event<10>> events) {
  const polar_model model;
  const pmp::extremal_system<polar_model, pmp::ball_set<2>> sys(model, {pmp::scalar_law(0.0, 0.1, 0.0, 0.0)}, 0.0);
  using vec10 = Eigen::Matrix<double, 10, 1>;
  vec10 z0;
  z0 << p.x, p.lambda;
  ode::options o;
  o.rtol = o.atol = tol;
  o.max_steps = 10000000;
  auto rhs = [&](double t, const vec10& z, vec10& dz) { dz = sys.rhs(0, t, z); };
  const auto out = ode::integrate<10>(rhs, p.t, z0, t1, o, events);
  numerical_coast r;
  r.status = out.status;
  r.event_index = out.event_index;
  r.point.t = out.t;
  r.point.x = out.x.head<5>();
  r.point.lambda = out.x.tail<5>();
  r.point.H = polar_h0<double>(r.point.x, r.point.lambda);
  return r;
}

}  // namespace primer::thrust
