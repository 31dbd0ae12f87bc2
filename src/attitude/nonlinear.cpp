#include "primer/attitude/nonlinear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "primer/attitude/detail/linear_blocks.hpp"
#include "primer/attitude/detail/receding_horizon.hpp"
#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/lti.hpp"

namespace primer::attitude {

template Eigen::Matrix<double, 6, 1> rigid_body::rate<double>(double, const vec6&,
                                                              const Eigen::Vector3d&) const;

using detail::fuel_of;
using detail::max_abs_angle;
using detail::max_abs_rate;

namespace {

constexpr const char* context = "attitude";

// The seed's constants of integration enter eq. (1.37) linearly; this is its roll/yaw part and
// its derivative in tau.
vec6 seed_roll_yaw_response(double t, double eps, const elliptic_free_constants& k) {
  const double r = k.r, al = k.alpha, p0 = k.psi0, q0 = k.theta0;
  const double s = std::sin(t), c = std::cos(t);
  const double s1 = std::sin(t + al), c1 = std::cos(t + al), s2 = std::sin(2 * t + al), c2 = std::cos(2 * t + al);
  vec6 x = vec6::Zero();
  // Eq. (1.37), psi and theta.
  x(0) = r * s1 + p0 +
         eps * (-2 * r * s1 - q0 * s - 2 * p0 * c - p0 * t * s + q0 * t * c + r * s2 + r * std::sin(al) + 2 * p0);
  x(1) = r * c1 + eps * (-2 * r * c1 - q0 * c + 2 * p0 * s - p0 * (s + t * c) + q0 * (c - t * s) + 2 * r * c2);
  x(2) = r * c1 + q0 +
         eps * (-2 * r * c1 + p0 * s - 2 * q0 * c - q0 * t * s - p0 * t * c + r * c2 + r * std::cos(al) + 2 * q0);
  x(3) = -r * s1 + eps * (2 * r * s1 + p0 * c + 2 * q0 * s - q0 * (s + t * c) - p0 * (c - t * s) - 2 * r * s2);
  return x;
}

}  // namespace

void orbit_motion::validate() const {
  require_in_range(context, "orbit.c", c, 0.0, 10.0);
  require_finite(context, "orbit.perigee_time", perigee_time);
  switch (model) {
    case orbit_rate_model::circular:
      require_in_range(context, "orbit.eccentricity", eccentricity, 0.0, 0.0);
      break;
    case orbit_rate_model::seed:
      if (!(eccentricity >= 0.0 && eccentricity < 0.5))
        throw_input_error(context, "orbit.eccentricity", "in [0, 0.5) for the first-order rate of eq. (1.36)",
                          eccentricity);
      break;
    case orbit_rate_model::kepler:
      if (!(eccentricity >= 0.0 && eccentricity < 1.0))
        throw_input_error(context, "orbit.eccentricity", "in [0, 1) for an elliptic orbit", eccentricity);
      break;
  }
}

double seed_orbit_rate(double cbar, double e, double tau_minus_perigee) {
  // Eq. (1.36), t_m Omega with Omega_bar t = cbar tau.
  return cbar * (1.0 + 2.0 * e * std::cos(cbar * tau_minus_perigee));
}

double kepler_orbit_rate(double cbar, double e, double tau_minus_perigee) {
  const double nu = orbit::true_from_mean(cbar * tau_minus_perigee, e);
  const double k = 1.0 + e * std::cos(nu);
  return cbar * k * k / std::pow(1.0 - e * e, 1.5);
}

orbit_point orbit_motion::at(double tau) const {
  orbit_point o;
  const double dt = tau - perigee_time;
  switch (model) {
    case orbit_rate_model::circular:
      o.rate = c;
      o.gravity = c * c;
      break;
    case orbit_rate_model::seed: {
      const double m = c * dt;
      o.rate = seed_orbit_rate(c, eccentricity, dt);
      o.rate_derivative = -2.0 * eccentricity * c * c * std::sin(m);
      // mu / r^3 = n^2 (1 + e cos nu)^3 / (1 - e^2)^3 to first order in e.
      o.gravity = c * c * (1.0 + 3.0 * eccentricity * std::cos(m));
      break;
    }
    case orbit_rate_model::kepler: {
      const double e = eccentricity;
      const double nu = orbit::true_from_mean(c * dt, e);
      const double k = 1.0 + e * std::cos(nu);
      const double p = 1.0 - e * e;
      o.rate = c * k * k / std::pow(p, 1.5);
      // d/dtau of the rate through nu' = rate.
      o.rate_derivative = -2.0 * c * k * e * std::sin(nu) * o.rate / std::pow(p, 1.5);
      o.gravity = c * c * k * k * k / (p * p * p);
      break;
    }
  }
  return o;
}

void rigid_body::validate() const {
  orbit.validate();
  const double b = inertia_b, g = inertia_c;
  if (!(b > 0.0) || !std::isfinite(b)) throw_input_error(context, "inertia_b", "a finite B / A > 0", b);
  if (!(g > 0.0) || !std::isfinite(g)) throw_input_error(context, "inertia_c", "a finite C / A > 0", g);
  // A rigid body's principal moments satisfy the triangle inequalities (A = 1 here).
  const double slack = 1e-12;
  if (1.0 > b + g + slack) throw_input_error(context, "inertia_b", "with inertia_c such that B + C >= A", b);
  if (b > 1.0 + g + slack) throw_input_error(context, "inertia_b", "<= 1 + C / A (triangle inequality)", b);
  if (g > 1.0 + b + slack) throw_input_error(context, "inertia_c", "<= 1 + B / A (triangle inequality)", g);
}

Eigen::Vector3d rigid_body::body_rate(double tau, const vec6& x) const {
  const double q = orbit.at(tau).rate + x(5);
  const double sps = std::sin(x(0)), cps = std::cos(x(0)), sth = std::sin(x(2)), cth = std::cos(x(2));
  // Eq. (1.4).
  return {x(1) - q * sth, q * sps * cth + x(3) * cps, q * cps * cth - x(3) * sps};
}

linear_plant linearise(const rigid_body& body, double tau, linearisation kind) {
  const orbit_point o = body.orbit.at(tau);
  const double b = body.inertia_b, g = body.inertia_c, c = o.rate, dc = o.rate_derivative;
  const double G = body.gravity_gradient ? o.gravity : 0.0;
  linear_plant p;
  p.a(0, 1) = p.a(2, 3) = p.a(4, 5) = 1.0;
  // Roll: eq. (1.7) first row plus the gyroscopic (B - C) w2 w3 and gravity-gradient terms.
  p.a(1, 0) = (b - g) * c * c + 3.0 * G * (b - g);
  if (kind == linearisation::seed) p.a(1, 2) = dc;  // eq. (1.7): Omega' theta
  p.a(1, 3) = c + (b - g) * c;
  // Yaw: eq. (1.7) second row plus (C - A) w3 w1.
  if (kind == linearisation::seed) p.a(3, 0) = -dc;  // eq. (1.7): -Omega' psi
  p.a(3, 1) = -c + (g - 1.0) * c / b;
  p.a(3, 2) = -(g - 1.0) * c * c / b;
  // Pitch: eq. (1.7) third row plus the gravity-gradient restoring term.
  p.a(5, 4) = 3.0 * G * (b - 1.0) / g;
  p.b(1, 0) = 1.0;
  p.b(3, 1) = 1.0 / b;
  p.b(5, 2) = 1.0 / g;
  p.f0(5) = -dc;
  return p;
}

std::vector<jet_arc> merge_arcs(const std::vector<jets_arc>& roll_yaw, const std::vector<control_arc>& pitch) {
  // The union of both channels' boundaries.
  std::vector<double> cuts{0.0};
  double t = 0.0;
  for (const auto& a : roll_yaw) cuts.push_back(t += a.duration);
  t = 0.0;
  for (const auto& a : pitch) cuts.push_back(t += a.duration);
  std::sort(cuts.begin(), cuts.end());
  std::vector<jet_arc> out;
  for (std::size_t k = 1; k < cuts.size(); ++k) {
    const double d = cuts[k] - cuts[k - 1];
    if (!(d > 0.0)) continue;
    const double mid = 0.5 * (cuts[k] + cuts[k - 1]);
    jet_arc arc;
    arc.duration = d;
    double end = 0.0;
    for (const auto& a : roll_yaw) {
      end += a.duration;
      if (mid < end) {
        arc.u.head<2>() = a.u;
        break;
      }
    }
    end = 0.0;
    for (const auto& a : pitch) {
      end += a.duration;
      if (mid < end) {
        arc.u(2) = a.u;
        break;
      }
    }
    if (!out.empty() && out.back().u == arc.u) {
      out.back().duration += d;
    } else {
      out.push_back(arc);
    }
  }
  return out;
}

void plant_options::validate() const {
  if (!(sample_step >= 0.0) || !std::isfinite(sample_step))
    throw_input_error(context, "sample_step", "a finite value >= 0", sample_step);
  if (!(integration.rtol > 0.0)) throw_input_error(context, "integration.rtol", "> 0", integration.rtol);
  if (!(integration.atol > 0.0)) throw_input_error(context, "integration.atol", "> 0", integration.atol);
}

plant_response apply_open_loop(const rigid_body& body, const vec6& x0, const std::vector<jet_arc>& arcs,
                               const plant_options& options, double tau0) {
  body.validate();
  options.validate();
  for (int i = 0; i < 6; ++i) require_finite(context, "x0[" + std::to_string(i) + "]", x0(i));
  require_finite(context, "tau0", tau0);
  for (std::size_t k = 0; k < arcs.size(); ++k) {
    const auto& a = arcs[k];
    const std::string field = "arcs[" + std::to_string(k) + "]";
    if (!(a.duration >= 0.0) || !std::isfinite(a.duration))
      throw_input_error(context, field + ".duration", "a finite value >= 0", a.duration);
    for (int i = 0; i < 3; ++i) require_finite(context, field + ".u[" + std::to_string(i) + "]", a.u(i));
  }

  plant_response res;
  res.trajectory.tau.push_back(tau0);
  res.trajectory.x.push_back(x0);
  vec6 x = x0;
  double t = tau0;
  linear_plant lin;
  const bool nonlinear = options.model == plant_model::nonlinear;
  const bool circular = body.orbit.model == orbit_rate_model::circular;
  const linearisation kind =
      options.model == plant_model::seed_linear ? linearisation::seed : linearisation::jacobian;
  if (!nonlinear && circular) lin = linearise(body, tau0, kind);
  // On an elliptic orbit the pitch forcing -c'(tau) enters x6' alone; RKF78's error estimate
  // 41/840 (k1 + k11 - k12 - k13) vanishes for a forcing that depends on tau only, so the step
  // is bounded by 1/100 of the orbital period (local error of order (2 pi / 100)^9 there).
  ode::options integration = options.integration;
  if (!circular && body.orbit.c > 0.0)
    integration.max_step = std::min(integration.max_step, 2.0 * std::acos(-1.0) / body.orbit.c / 100.0);
  for (const auto& a : arcs) {
    if (a.duration == 0.0) continue;
    auto rhs = [&](double tt, const vec6& y, vec6& dy) {
      if (nonlinear) {
        dy = body.rate<double>(tt, y, a.u);
      } else {
        const linear_plant l = circular ? lin : linearise(body, tt, kind);
        dy = l.f0 + l.a * y + l.b * a.u;
      }
    };
    ode::dense_trajectory<6> dense;
    const bool sample = options.sample_step > 0.0;
    const auto out = ode::integrate<6>(rhs, t, x, t + a.duration, integration, {},
                                       sample ? &dense : nullptr);
    res.steps += out.accepted_steps;
    res.rhs_evaluations += out.rhs_evaluations;
    if (out.status != ode::status::completed) {
      res.status = out.status;
      res.reason = std::string("integration stopped at tau = ") + format_number(out.t) + ": " +
                   ode::to_string(out.status);
      x = out.x;
      t = out.t;
      break;
    }
    if (sample) {
      for (double s = t + options.sample_step; s < out.t; s += options.sample_step) {
        res.trajectory.tau.push_back(s);
        res.trajectory.x.push_back(dense.state(s));
      }
    }
    x = out.x;
    t = out.t;
    res.trajectory.tau.push_back(t);
    res.trajectory.x.push_back(x);
    res.fuel += a.duration * a.u.cwiseAbs().sum();
  }
  res.final_time = t;
  res.x_final = x;
  res.miss = x.norm();
  return res;
}

solve::summary combine_axes(const solve::summary& ry, const solve::summary& p) {
  if (ry.status != solve::status::optimal) return ry;
  if (p.status != solve::status::optimal) return p;
  solve::summary s = p;
  s.reason = "roll/yaw: " + ry.reason + "; pitch: " + p.reason;
  s.iterations = ry.iterations + p.iterations;
  s.residual_norm = std::hypot(ry.residual_norm, p.residual_norm);
  s.max_condition_violation = std::max(ry.max_condition_violation, p.max_condition_violation);
  s.switching_residual = std::max(ry.switching_residual, p.switching_residual);
  s.hamiltonian_drift = std::max(ry.hamiltonian_drift, p.hamiltonian_drift);
  s.wall_time = ry.wall_time + p.wall_time;
  return s;
}

namespace {

// Both axes' controls merged, with the combined summary.
linear_time_optimal merge_axes(const roll_yaw_solution& ry, const pitch_solution& pt) {
  linear_time_optimal out;
  out.summary = combine_axes(ry.summary, pt.summary);
  if (out.summary.status != solve::status::optimal) return out;
  out.arcs = merge_arcs(ry.arcs, pt.arcs);
  out.settling_time = std::max(ry.settling_time, pt.settling_time);
  out.fuel = fuel_of(out.arcs);
  return out;
}

}  // namespace

linear_time_optimal linear_time_optimal_control(const vec6& x0, double c) {
  const auto ry = roll_yaw_time_optimal(x0.head<4>(), c);
  const auto pt = pitch_time_optimal(x0(4), x0(5));
  return merge_axes(ry, pt);
}

void closed_loop_options::validate() const {
  if (!(sample_period > 0.0) || !std::isfinite(sample_period))
    throw_input_error(context, "sample_period", "a finite value > 0", sample_period);
  if (!(angle_tolerance > 0.0)) throw_input_error(context, "angle_tolerance", "> 0", angle_tolerance);
  if (!(rate_tolerance > 0.0)) throw_input_error(context, "rate_tolerance", "> 0", rate_tolerance);
  if (!(max_time > 0.0) || !std::isfinite(max_time))
    throw_input_error(context, "max_time", "a finite value > 0", max_time);
  if (max_solves < 1) throw_input_error(context, "max_solves", ">= 1", static_cast<double>(max_solves));
  plant.validate();
}

namespace {

// The jets closed loop's plant: apply_open_loop from (tau, x).
auto jets_plant(const rigid_body& body, const plant_options& options) {
  return [&body, &options](const vec6& x, const std::vector<jet_arc>& arcs, double tau) {
    const plant_response r = apply_open_loop(body, x, arcs, options, tau);
    return detail::piece_of(r, r.x_final);
  };
}

}  // namespace

namespace {

using detail::blocks_of;
using detail::linear_blocks;
using detail::spherical;

pitch_solution pitch_at_rest() {
  pitch_solution pt;
  pt.summary.status = solve::status::optimal;
  pt.summary.reason = "at rest";
  return pt;
}

}  // namespace

linear_time_optimal linear_time_optimal_control(const rigid_body& body, const vec6& x0, double tau) {
  body.validate();
  const double c = body.orbit.at(tau).rate;
  if (spherical(body)) return linear_time_optimal_control(x0, c);
  const linear_blocks m = blocks_of(body, tau);
  // Roll/yaw: the 4 x 4 block, from the A = B = C solution's arcs.
  const Eigen::Vector4d x_ry = x0.head<4>();
  const auto sphere = roll_yaw_time_optimal(x_ry, c);
  const auto ry = roll_yaw_time_optimal(
      m.roll_yaw, x_ry, sphere.summary.status == solve::status::optimal ? sphere.arcs : std::vector<jets_arc>{});
  // Pitch: x6' = u3 / g (+ the gravity-gradient stiffness): switching-time Newton from the closed
  // form of the scaled double integrator (exact without the gravity gradient), certified.
  const Eigen::Vector2d x_p = x0.tail<2>();
  const auto pt = x_p.isZero(0.0) ? pitch_at_rest() : pitch_time_optimal(m.pitch, x_p);
  return merge_axes(ry, pt);
}

closed_loop_result closed_loop_time_optimal(const rigid_body& body, const vec6& x0,
                                            const closed_loop_options& options) {
  body.validate();
  return detail::receding_horizon(
      x0, options, "time-optimal",
      [&](const vec6& x, double tau) {
        return options.model == loop_model::spherical ? linear_time_optimal_control(x, body.orbit.at(tau).rate)
                                                      : linear_time_optimal_control(body, x, tau);
      },
      jets_plant(body, options.plant));
}

namespace {

// Each axis's fuel optimum for T, or, when T <= 0 or the fuel solve is not optimal (T below the
// axis's minimum settling time, or no certified solution), its time-optimal control, counted in
// *fallbacks. An axis at rest needs no solve (and the fuel solvers' T check would be for nothing).
template <class RollYawFuel, class RollYawTime, class PitchFuel, class PitchTime>
linear_time_optimal fuel_or_time_per_axis(const vec6& x0, double T, int* fallbacks, const RollYawFuel& ry_fuel,
                                          const RollYawTime& ry_time, const PitchFuel& p_fuel,
                                          const PitchTime& p_time) {
  roll_yaw_solution ry;
  ry.summary.status = solve::status::optimal;
  ry.summary.reason = "at rest";
  if (!x0.head<4>().isZero(0.0)) {
    ry = T > 0.0 ? ry_fuel() : roll_yaw_solution{};
    if (T <= 0.0 || ry.summary.status != solve::status::optimal) {
      ry = ry_time();
      if (fallbacks) ++*fallbacks;
    }
  }
  pitch_solution pt = pitch_at_rest();
  if (!x0.tail<2>().isZero(0.0)) {
    pt = T > 0.0 ? p_fuel() : pitch_solution{};
    if (T <= 0.0 || pt.summary.status != solve::status::optimal) {
      pt = p_time();
      if (fallbacks) ++*fallbacks;
    }
  }
  return merge_axes(ry, pt);
}

}  // namespace

linear_time_optimal linear_fuel_optimal_control(const vec6& x0, double c, double T, int* fallbacks) {
  const Eigen::Vector4d x_ry = x0.head<4>();
  return fuel_or_time_per_axis(
      x0, T, fallbacks, [&] { return roll_yaw_fuel_optimal(x_ry, c, T); },
      [&] { return roll_yaw_time_optimal(x_ry, c); }, [&] { return pitch_fuel_optimal(x0(4), x0(5), T); },
      [&] { return pitch_time_optimal(x0(4), x0(5)); });
}

linear_time_optimal linear_fuel_optimal_control(const rigid_body& body, const vec6& x0, double tau, double T,
                                                int* fallbacks) {
  body.validate();
  const double c = body.orbit.at(tau).rate;
  if (spherical(body)) return linear_fuel_optimal_control(x0, c, T, fallbacks);
  const linear_blocks m = blocks_of(body, tau);
  const Eigen::Vector4d x_ry = x0.head<4>();
  const Eigen::Vector2d x_p = x0.tail<2>();
  // Roll/yaw from the A = B = C fuel optimum's arcs (when it has one for this T) and the A = B = C
  // time-optimal arcs (for the minimum settling time); pitch from the scaled closed forms.
  std::vector<jets_arc> sphere_time;
  auto sphere_time_arcs = [&]() -> const std::vector<jets_arc>& {
    if (sphere_time.empty()) {
      const auto t = roll_yaw_time_optimal(x_ry, c);
      if (t.summary.status == solve::status::optimal) sphere_time = t.arcs;
    }
    return sphere_time;
  };
  return fuel_or_time_per_axis(
      x0, T, fallbacks,
      [&] {
        const auto sphere = roll_yaw_fuel_optimal(x_ry, c, T);
        return roll_yaw_fuel_optimal(m.roll_yaw, x_ry, T,
                                     sphere.summary.status == solve::status::optimal ? sphere.arcs
                                                                                     : std::vector<jets_arc>{},
                                     sphere_time_arcs());
      },
      [&] { return roll_yaw_time_optimal(m.roll_yaw, x_ry, sphere_time_arcs()); },
      [&] { return pitch_fuel_optimal(m.pitch, x_p, T); }, [&] { return pitch_time_optimal(m.pitch, x_p); });
}

closed_loop_result closed_loop_fuel_optimal(const rigid_body& body, const vec6& x0, double T,
                                            const closed_loop_options& options) {
  if (!(T > 0.0) || !std::isfinite(T)) throw_input_error(context, "T", "a finite settling time > 0", T);
  int fallbacks = 0;
  body.validate();
  auto res = detail::receding_horizon(
      x0, options, "fuel-optimal",
      [&](const vec6& x, double tau) {
        return options.model == loop_model::spherical
                   ? linear_fuel_optimal_control(x, body.orbit.at(tau).rate, T - tau, &fallbacks)
                   : linear_fuel_optimal_control(body, x, tau, T - tau, &fallbacks);
      },
      jets_plant(body, options.plant));
  res.time_optimal_fallbacks = fallbacks;
  return res;
}

vec6 seed_elliptic_free_response(double tau, double eps, const elliptic_free_constants& k) {
  vec6 x = seed_roll_yaw_response(tau, eps, k);
  // Eq. (1.37), phi, as printed.
  x(4) = k.phi1 * tau + k.phi0 - 2.0 * eps * (std::cos(tau) - 1.0);
  x(5) = k.phi1 + 2.0 * eps * std::sin(tau);
  return x;
}

vec6 corrected_elliptic_free_response(double tau, double eps, const elliptic_free_constants& k) {
  vec6 x = seed_roll_yaw_response(tau, eps, k);
  // phi'' = -Omega' = 2 eps sin tau (in tau = Omega_bar (t - t_p)).
  x(4) = k.phi1 * tau + k.phi0 - 2.0 * eps * std::sin(tau);
  x(5) = k.phi1 - 2.0 * eps * std::cos(tau);
  return x;
}

}  // namespace primer::attitude
