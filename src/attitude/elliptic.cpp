#include "primer/attitude/elliptic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "primer/attitude/detail/arc_sequences.hpp"
#include "primer/attitude/detail/linear_blocks.hpp"
#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/continuation.hpp"
#include "primer/solve/optimal_control.hpp"
#include "primer/solve/shooting.hpp"

#include <boost/math/tools/toms748_solve.hpp>

namespace primer::attitude {

namespace {

constexpr const char* context = "attitude";
// The maximum principle's conditions must hold to this (issue: "exact" means 1e-10).
constexpr double certificate_tolerance = 1e-9;

// RKF78's error estimate vanishes for terms that depend on t alone (the pitch forcing -c'), so the
// step is capped at a tenth of the orbit's fastest time scale 1 / c_max (c_max = c at perigee).
double orbit_step(const elliptic_plant& plant) {
  const auto& orbit = plant.body.orbit;
  const double e = orbit.model == orbit_rate_model::circular ? 0.0 : orbit.eccentricity;
  const double c_max = orbit.c * (1.0 + e) * (1.0 + e) / std::pow(1.0 - e * e, 1.5);
  return c_max > 0.0 ? 0.1 / c_max : std::numeric_limits<double>::infinity();
}

template <class Model>
using control_of = Eigen::Matrix<double, Model::control_dim, 1>;

// A solved time-varying problem: the arcs of the extremal and its evidence.
template <class Model>
struct ltv_outcome {
  solve::summary summary;
  std::vector<std::pair<double, control_of<Model>>> arcs;  // (duration, u) from tau = 0
  Eigen::Matrix<double, Model::state_dim, 1> p0 = Eigen::Matrix<double, Model::state_dim, 1>::Zero();
};

// The extremal through the evidence of optimality: arcs and summary from the unknowns y.
template <class Model, class Shooter>
void read_extremal(const Shooter& fin, const Eigen::VectorXd& y, ltv_outcome<Model>& out) {
  constexpr int n = Model::state_dim;
  Eigen::VectorXd F;
  fin.residual(y, F, nullptr);
  const auto e = fin.evaluate(y);
  auto& s = out.summary;
  s.residual_norm = F.norm();
  s.hamiltonian_drift = e.hamiltonian_drift;
  s.max_condition_violation = e.max_condition_violation;
  s.switching_residual = e.switching_residual;
  out.p0 = y.head(n);
  out.arcs.clear();
  for (const auto& seg : e.flow.segments) {
    const auto& tr = seg.trajectory;
    const double mid = 0.5 * (tr.t_begin() + tr.t_end());
    const control_of<Model> u = fin.system().control(seg.mode, mid, tr.state(mid));
    if (!out.arcs.empty() && out.arcs.back().second == u)
      out.arcs.back().first += tr.t_end() - tr.t_begin();
    else if (tr.t_end() > tr.t_begin())
      out.arcs.emplace_back(tr.t_end() - tr.t_begin(), u);
  }
}

// Shooting on the time-varying problem from the constant-rate costate p0_guess (exact at blend 0),
// directly at blend 1 and, failing that, by the homotopy in the blend (`guess_name` names the guess). time_weight 1 with
// free_time: time-optimal, T the starting value; otherwise T fixed. Without a guess the engine's
// own path (linear guess, homotopies) is used.
template <class Model>
ltv_outcome<Model> shoot_time_varying(elliptic_plant plant, const Eigen::Matrix<double, Model::state_dim, 1>& x0,
                                      const std::array<pmp::scalar_law, Model::control_dim>& laws, bool free_time,
                                      double T,
                                      const std::optional<Eigen::Matrix<double, Model::state_dim, 1>>& p0_guess,
                                      const std::string& guess_name = "the constant-rate solution") {
  constexpr int n = Model::state_dim, m = Model::control_dim;
  using set_type = pmp::box_set<m>;
  using system = pmp::extremal_system<Model, set_type>;
  using shooter = solve::shooting<system, solve::fixed_final_state<n>>;
  const auto start = std::chrono::steady_clock::now();
  const double time_weight = free_time ? 1.0 : 0.0;
  const set_type set{laws};
  solve::optimal_control_options opt;
  opt.propagation.ode.max_step = orbit_step(plant);
  solve::boundary_data<n> bc;
  bc.x0 = x0;
  bc.free_final_time = free_time;
  bc.tf = T;
  auto make = [&](double blend) {
    plant.blend = blend;
    return shooter(system(Model{plant}, set, time_weight), solve::fixed_final_state<n>{}, bc, opt.propagation);
  };
  ltv_outcome<Model> out;
  auto& s = out.summary;
  auto solve_at = [&](double blend, const Eigen::VectorXd& guess) {
    auto r = make(blend).solve(guess, opt.nonlinear);
    s.iterations += r.iterations;
    s.evaluations += r.evaluations;
    return r;
  };
  auto finish = [&](solve::status st, std::string reason) {
    s.status = st;
    s.reason = std::move(reason);
    s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  const auto converged = [](const solve::nonlinear_result& r) {
    return r.status == solve::nonlinear_status::converged;
  };
  Eigen::VectorXd y;
  std::string path;
  if (p0_guess) {
    const auto direct = solve_at(1.0, make(1.0).complete_guess(*p0_guess, {}, T));
    if (converged(direct)) {
      y = direct.y;
      path = "shooting from " + guess_name;
    } else {
      const auto base = solve_at(0.0, make(0.0).complete_guess(*p0_guess, {}, T));
      if (!converged(base))
        return finish(solve::status::not_converged,
                      guess_name + " does not start the homotopy (blend 0: " +
                          std::string(solve::to_string(base.status)) + ")");
      const auto path_result = solve::continue_path(solve_at, 0.0, 1.0, base.y);
      s.continuation_steps = path_result.steps;
      if (!path_result.success)
        return finish(solve::status::not_converged,
                      "the homotopy from " + guess_name + " stopped at blend = " +
                          format_number(path_result.lambda));
      y = path_result.y;
      path = "homotopy in the blend from " + guess_name + " (" + std::to_string(path_result.steps) +
             " steps)";
    }
  } else {
    plant.blend = 1.0;
    solve::optimal_control_options o = opt;
    o.time_scale = std::max(1e-3, std::sqrt(x0.norm()));
    bc.tf = free_time ? o.time_scale : T;
    const auto r = solve::solve_optimal_control(Model{plant}, set, time_weight, solve::fixed_final_state<n>{}, bc, o);
    s.iterations += r.summary.iterations;
    s.evaluations += r.summary.evaluations;
    s.continuation_steps += r.summary.continuation_steps;
    if (r.summary.status != solve::status::optimal)
      return finish(solve::status::not_converged, "the generic engine failed: " + r.summary.reason);
    y = r.unknowns;
    path = "the generic engine (linear guess and homotopy)";
  }
  read_extremal<Model>(make(1.0), y, out);
  if (s.max_condition_violation > certificate_tolerance || s.switching_residual > certificate_tolerance)
    return finish(solve::status::not_converged,
                  "the shooting converged to an extremal that fails the maximum principle (violation " +
                      format_number(s.max_condition_violation) + ")");
  return finish(solve::status::optimal, path + "; time-varying plant, H(T) = 0 / fixed T");
}

// RKF78 through piecewise-constant controls on the time-varying plant (blend 1).
template <class Model>
Eigen::Matrix<double, Model::state_dim, 1> apply_arcs(const Model& model,
                                                      Eigen::Matrix<double, Model::state_dim, 1> x,
                                                      const std::vector<std::pair<double, control_of<Model>>>& arcs) {
  constexpr int n = Model::state_dim;
  using vec = Eigen::Matrix<double, n, 1>;
  ode::options o;
  o.rtol = o.atol = 1e-13;
  double t = 0.0;
  for (const auto& [duration, u] : arcs) {
    if (!(duration > 0.0)) continue;
    o.max_step = std::min(duration / 32, orbit_step(model.plant));
    auto rhs = [&](double tt, const vec& xx, vec& dx) { dx = model.drift(tt, xx) + model.input(tt, xx) * u; };
    const auto r = ode::integrate<n>(rhs, t, x, t + duration, o);
    x = r.x;
    t += duration;
  }
  return x;
}

std::vector<std::pair<double, Eigen::Vector2d>> pairs_of(const std::vector<jets_arc>& arcs) {
  std::vector<std::pair<double, Eigen::Vector2d>> out;
  for (const auto& a : arcs) out.emplace_back(a.duration, a.u);
  return out;
}
std::vector<std::pair<double, Eigen::Matrix<double, 1, 1>>> pairs_of(const std::vector<control_arc>& arcs) {
  std::vector<std::pair<double, Eigen::Matrix<double, 1, 1>>> out;
  for (const auto& a : arcs) out.emplace_back(a.duration, Eigen::Matrix<double, 1, 1>(a.u));
  return out;
}

// Figures of a roll/yaw outcome; miss by an independent integration of the plant.
roll_yaw_solution roll_yaw_of(const ltv_outcome<elliptic_roll_yaw>& r, const elliptic_plant& plant,
                              const Eigen::Vector4d& x0, bool fuel_problem) {
  roll_yaw_solution s;
  s.summary = r.summary;
  if (s.summary.status != solve::status::optimal) return s;
  for (const auto& [d, u] : r.arcs) s.arcs.push_back({d, u});
  s.costate0 = r.p0;
  for (const auto& a : s.arcs) {
    s.settling_time += a.duration;
    s.fuel += a.duration * (std::abs(a.u(0)) + std::abs(a.u(1)));
  }
  s.cost = fuel_problem ? s.fuel : s.settling_time;
  for (int i = 0; i < 2; ++i) s.switch_times[i] = detail::channel_switches(s.arcs, i);
  s.mode = fuel_problem ? fuel_optimal_mode_label(s.arcs) : time_optimal_mode_label(s.arcs);
  s.terminal_miss = elliptic_roll_yaw_apply(plant, x0, s.arcs).norm();
  return s;
}

pitch_solution pitch_of(const ltv_outcome<elliptic_pitch>& r, bool fuel_problem) {
  pitch_solution s;
  s.summary = r.summary;
  if (s.summary.status != solve::status::optimal) return s;
  double t = 0.0;
  for (const auto& [d, u] : r.arcs) {
    if (!s.arcs.empty()) s.switch_times.push_back(t);
    s.arcs.push_back({d, u(0)});
    t += d;
    s.fuel += d * std::abs(u(0));
  }
  s.settling_time = t;
  s.cost = fuel_problem ? s.fuel : s.settling_time;
  s.mode = pitch_mode_label(s.arcs);
  return s;
}

// Time-optimal pitch costate of the constant-rate arcs: p6 = p6(0) - p5 tau vanishes at the switch
// and p6(T) u(T) = 1 (H(T) = 0 at the origin).
Eigen::Vector2d pitch_time_costate(const std::vector<control_arc>& arcs) {
  if (arcs.size() < 2) return {0.0, arcs.empty() ? 0.0 : arcs.front().u};
  const double sigma = arcs[0].u, t1 = arcs[0].duration, t2 = arcs[1].duration;
  return {sigma / t2, sigma * t1 / t2};
}

// Fuel-optimal pitch costate of burn-coast-burn arcs: p6 = sigma at the first switch, -sigma at the
// second (the on-off law's boundaries |p6| = 1).
std::optional<Eigen::Vector2d> pitch_fuel_costate(const std::vector<control_arc>& arcs) {
  if (arcs.size() != 3 || arcs[1].u != 0.0 || arcs[0].u == 0.0) return std::nullopt;
  const double sigma = arcs[0].u, t1 = arcs[0].duration, t2 = arcs[1].duration;
  const double p5 = 2.0 * sigma / t2;
  return Eigen::Vector2d(p5, sigma + p5 * t1);
}

const std::array<pmp::scalar_law, 1> pitch_bang_bang{pmp::scalar_law(-1, 1, 0, 0)};  // eq. (1.15)
const std::array<pmp::scalar_law, 1> pitch_on_off{pmp::scalar_law(-1, 1, 1, 0)};      // eq. (1.29)
const std::array<pmp::scalar_law, 2> roll_yaw_on_off{pmp::scalar_law(-1, 1, 1, 0), pmp::scalar_law(-1, 1, 1, 0)};

void validate_state(const Eigen::VectorXd& x0) {
  for (int i = 0; i < x0.size(); ++i) require_finite(context, "x0[" + std::to_string(i) + "]", x0(i));
}
void validate_duration(double T) {
  require_finite(context, "T", T);
  if (!(T > 0.0)) throw_input_error(context, "T", "> 0", format_number(T));
}

// Feasibility and the minimum-time shortcut of a fixed-T problem from its time-optimal solution:
// returns true when `s` is final.
template <class Solution>
bool settle_fixed_time(Solution& s, const Solution& fastest, double T, bool& at_minimum) {
  at_minimum = false;
  if (fastest.summary.status != solve::status::optimal) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "the minimum settling time of the time-varying plant could not be found: " +
                       fastest.summary.reason;
    return true;
  }
  s.min_settling_time = fastest.settling_time;
  if (T < fastest.settling_time * (1.0 - 1e-12)) {
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "T = " + format_number(T) + " is below the minimum settling time " +
                       format_number(fastest.settling_time) + " of the time-varying plant for this x0";
    return true;
  }
  if (T <= fastest.settling_time * (1.0 + 1e-9)) {
    const double Tmin = fastest.settling_time;
    s = fastest;
    s.min_settling_time = Tmin;
    s.cost = s.fuel;  // the time-optimal control's fuel, the cost of the fixed-T problem
    s.summary.reason = "T equals the minimum settling time: the fuel-optimal control is the time-optimal one";
    at_minimum = true;
    return true;
  }
  return false;
}

// The roll/yaw rows of the body's own linearisation at tau = 0 with the rate frozen: on a circular
// orbit the time-varying plant itself (constant coefficients), on an elliptic one the start
// nearest to it for a general inertia.
solve::lti_model<4, 2> frozen_roll_yaw(const elliptic_plant& plant) {
  return detail::blocks_of(plant.body, 0.0).roll_yaw;
}

// A body other than the sphere of eqs. (1.9)-(1.10): its frozen linearisation is a better start
// than the constant-rate sphere's solution.
bool general_body(const elliptic_plant& plant) { return plant.blend == 1.0 && !detail::spherical(plant.body); }

constexpr const char* frozen_start = "the frozen linearisation's optimum";

// The plant with its inertia held through the blend homotopy: blend 0 is the frozen linearisation.
elliptic_plant held_inertia(elliptic_plant plant) {
  plant.blend_inertia = false;
  return plant;
}

// The pitch needs no shooting when its costate is that of eq. (1.10): no gravity-gradient term.
bool pitch_is_forced_double_integrator(const elliptic_plant& plant) {
  return !plant.body.gravity_gradient || plant.body.inertia_b == 1.0;
}

// The unit-bound constant-rate state equivalent to x0 for arrival at T (elliptic.hpp).
Eigen::Vector2d equivalent_pitch_state(const elliptic_plant& plant, const Eigen::Vector2d& x0, double T) {
  const auto& o = plant.body.orbit;
  const double c0 = o.at(0.0).rate, cT = o.at(T).rate, g = plant.body.inertia_c;
  return g * Eigen::Vector2d(x0(0) + cT * T - orbit_rate_integral(o, T), x0(1) - cT + c0);
}

// The forced plant's time-optimal settling time: the first root of T_min(equivalent(T)) - T, by a
// scan in steps of a tenth of the constant-rate minimum and of the orbit's time scale, then TOMS 748.
std::optional<double> forced_pitch_min_time(const elliptic_plant& plant, const Eigen::Vector2d& x0) {
  auto phi = [&](double T) {
    const Eigen::Vector2d y = equivalent_pitch_state(plant, x0, T);
    return pitch_min_settling_time(y(0), y(1)) - T;
  };
  const double t0 = pitch_min_settling_time(x0(0), x0(1));
  const double h = std::max(1e-6, std::min(0.1 * t0, orbit_step(plant)));
  double a = 0.0, fa = phi(0.0);
  for (int k = 1; k <= 100000; ++k) {
    const double b = k * h, fb = phi(b);
    if (fb <= 0.0) {
      if (fb == 0.0) return b;
      boost::math::tools::eps_tolerance<double> tol(52);
      std::uintmax_t it = 100;
      const auto r = boost::math::tools::toms748_solve(phi, a, b, fa, fb, tol, it);
      return r.second;  // the upper end: feasible
    }
    a = b;
    fa = fb;
  }
  return std::nullopt;
}

}  // namespace

elliptic_plant plant_from(const rigid_body& body, double tau) {
  elliptic_plant plant;
  plant.body = body;
  plant.body.orbit.perigee_time = body.orbit.perigee_time - tau;
  plant.kind = linearisation::jacobian;
  return plant;
}

double orbit_rate_integral(const orbit_motion& o, double T) {
  const double c = o.c, e = o.eccentricity, tp = o.perigee_time;
  switch (o.model) {
    case orbit_rate_model::circular:
      return c * T;
    case orbit_rate_model::seed:  // eq. (1.36) integrated
      return c * T + 2.0 * e * (std::sin(c * (T - tp)) - std::sin(-c * tp));
    case orbit_rate_model::kepler:
      return orbit::true_from_mean(c * (T - tp), e) - orbit::true_from_mean(-c * tp, e);
  }
  return c * T;
}

void elliptic_plant::validate() const {
  body.validate();
  if (!(blend >= 0.0 && blend <= 1.0)) throw_input_error(context, "blend", "in [0, 1]", blend);
}

Eigen::Vector4d elliptic_roll_yaw_apply(const elliptic_plant& plant, const Eigen::Vector4d& x0,
                                        const std::vector<jets_arc>& arcs) {
  return apply_arcs(elliptic_roll_yaw{plant}, x0, pairs_of(arcs));
}

Eigen::Vector2d elliptic_pitch_apply(const elliptic_plant& plant, const Eigen::Vector2d& x0,
                                     const std::vector<control_arc>& arcs) {
  return apply_arcs(elliptic_pitch{plant}, x0, pairs_of(arcs));
}

elliptic_roll_yaw_solution elliptic_roll_yaw_time_optimal(const elliptic_plant& plant, const Eigen::Vector4d& x0) {
  plant.validate();
  validate_state(x0);
  elliptic_roll_yaw_solution out;
  out.departure_rate = plant.departure_rate();
  if (x0.isZero()) {
    detail::at_rest(out.exact);
    detail::at_rest(out.constant_rate);
    return out;
  }
  out.constant_rate = roll_yaw_time_optimal(x0, out.departure_rate);
  if (out.constant_rate.summary.status != solve::status::optimal) {
    out.exact.summary.status = solve::status::not_converged;
    out.exact.summary.reason = "the constant-rate start failed: " + out.constant_rate.summary.reason;
    return out;
  }
  out.constant_rate_miss = elliptic_roll_yaw_apply(plant, x0, out.constant_rate.arcs).norm();
  // A general body: first from the optimum of its frozen linearisation (matrix-exponential
  // switching-time Newton; on a circular orbit the shooting then only re-verifies it on the
  // time-varying plant), directly or by the homotopy in the rate with the inertia held, where the
  // blend homotopy from the sphere can stop short.
  std::optional<ltv_outcome<elliptic_roll_yaw>> r;
  if (general_body(plant)) {
    const auto frozen = roll_yaw_time_optimal(frozen_roll_yaw(plant), x0, out.constant_rate.arcs);
    if (frozen.summary.status == solve::status::optimal)
      r = shoot_time_varying<elliptic_roll_yaw>(held_inertia(plant), x0, detail::bang_bang_laws(), true,
                                                frozen.settling_time, frozen.costate0, frozen_start);
  }
  if (!r || r->summary.status != solve::status::optimal)
    r = shoot_time_varying<elliptic_roll_yaw>(plant, x0, detail::bang_bang_laws(), true,
                                              out.constant_rate.settling_time, out.constant_rate.costate0);
  out.exact = roll_yaw_of(*r, plant, x0, false);
  return out;
}

elliptic_roll_yaw_solution elliptic_roll_yaw_fuel_optimal(const elliptic_plant& plant, const Eigen::Vector4d& x0,
                                                          double T) {
  plant.validate();
  validate_state(x0);
  validate_duration(T);
  elliptic_roll_yaw_solution out;
  out.departure_rate = plant.departure_rate();
  if (x0.isZero()) {
    detail::at_rest(out.exact);
    out.exact.arcs = {{T, Eigen::Vector2d::Zero()}};
    out.exact.settling_time = T;
    out.constant_rate = out.exact;
    return out;
  }
  out.constant_rate = roll_yaw_fuel_optimal(x0, out.departure_rate, T);
  if (out.constant_rate.summary.status == solve::status::optimal)
    out.constant_rate_miss = elliptic_roll_yaw_apply(plant, x0, out.constant_rate.arcs).norm();
  const auto fastest = elliptic_roll_yaw_time_optimal(plant, x0).exact;
  bool at_minimum = false;
  auto& s = out.exact;
  s.settling_time = T;
  if (settle_fixed_time(s, fastest, T, at_minimum)) {
    if (at_minimum) s.mode = fuel_optimal_mode_label(s.arcs);
    return out;
  }
  std::optional<ltv_outcome<elliptic_roll_yaw>> r;
  if (general_body(plant)) {
    const auto frozen = roll_yaw_fuel_optimal(frozen_roll_yaw(plant), x0, T,
                                              out.constant_rate.summary.status == solve::status::optimal
                                                  ? out.constant_rate.arcs
                                                  : std::vector<jets_arc>{},
                                              fastest.arcs);
    if (frozen.summary.status == solve::status::optimal && !frozen.singular)
      r = shoot_time_varying<elliptic_roll_yaw>(held_inertia(plant), x0, roll_yaw_on_off, false, T, frozen.costate0,
                                                frozen_start);
  }
  if (!r || r->summary.status != solve::status::optimal) {
    // A singular constant-rate optimum (|p2| = |p4| = 1) is no start for the bang-off-bang shooting.
    std::optional<Eigen::Vector4d> guess;
    if (out.constant_rate.summary.status == solve::status::optimal && !out.constant_rate.singular)
      guess = out.constant_rate.costate0;
    r = shoot_time_varying<elliptic_roll_yaw>(plant, x0, roll_yaw_on_off, false, T, guess);
    if (r->summary.status != solve::status::optimal && guess)
      r = shoot_time_varying<elliptic_roll_yaw>(plant, x0, roll_yaw_on_off, false, T, std::nullopt);
  }
  const double Tmin = s.min_settling_time;
  s = roll_yaw_of(*r, plant, x0, true);
  s.settling_time = T;
  s.min_settling_time = Tmin;
  return out;
}

elliptic_pitch_solution elliptic_pitch_time_optimal(const elliptic_plant& plant, const Eigen::Vector2d& x0,
                                                    method m) {
  plant.validate();
  validate_state(x0);
  elliptic_pitch_solution out;
  out.departure_rate = plant.departure_rate();
  out.constant_rate = pitch_time_optimal(x0(0), x0(1));
  if (x0.isZero()) {
    out.exact = out.constant_rate;  // at the origin at tau = 0: settled, whatever the forcing
    return out;
  }
  out.constant_rate_miss = elliptic_pitch_apply(plant, x0, out.constant_rate.arcs).norm();
  if (m == method::closed_form && pitch_is_forced_double_integrator(plant)) {
    const auto start = std::chrono::steady_clock::now();
    const auto T = forced_pitch_min_time(plant, x0);
    if (T) {
      const Eigen::Vector2d y = equivalent_pitch_state(plant, x0, *T);
      out.exact = pitch_time_optimal(y(0), y(1));
      out.exact.min_settling_time = out.exact.settling_time;
      out.exact.summary.residual_norm = elliptic_pitch_apply(plant, x0, out.exact.arcs).norm();
      out.exact.summary.reason = "closed form (eq. 1.20) from the equivalent constant-rate state at T = " +
                                 format_number(*T) + " (first root of T_min(equivalent(T)) = T)";
      out.exact.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return out;
    }
  }
  const auto r = shoot_time_varying<elliptic_pitch>(plant, x0, pitch_bang_bang, true,
                                                    out.constant_rate.settling_time,
                                                    pitch_time_costate(out.constant_rate.arcs));
  out.exact = pitch_of(r, false);
  out.exact.min_settling_time = out.exact.settling_time;
  return out;
}

elliptic_pitch_solution elliptic_pitch_fuel_optimal(const elliptic_plant& plant, const Eigen::Vector2d& x0,
                                                    double T, method m) {
  plant.validate();
  validate_state(x0);
  validate_duration(T);
  elliptic_pitch_solution out;
  out.departure_rate = plant.departure_rate();
  out.constant_rate = pitch_fuel_optimal(x0(0), x0(1), T);
  if (out.constant_rate.summary.status == solve::status::optimal)
    out.constant_rate_miss = elliptic_pitch_apply(plant, x0, out.constant_rate.arcs).norm();
  const auto fastest = elliptic_pitch_time_optimal(plant, x0, m).exact;
  if (m == method::closed_form && pitch_is_forced_double_integrator(plant) &&
      fastest.summary.status == solve::status::optimal) {
    const auto start = std::chrono::steady_clock::now();
    bool at_minimum = false;
    if (!x0.isZero() && settle_fixed_time(out.exact, fastest, T, at_minimum)) return out;
    const double Tmin = x0.isZero() ? 0.0 : fastest.settling_time;
    const Eigen::Vector2d y = equivalent_pitch_state(plant, x0, T);
    if (const double ty = pitch_min_settling_time(y(0), y(1)); ty > T * (1.0 + 1e-9)) {
      // Reachable at Tmin but not at T: the jets cannot hold the pitch against the forcing -c'.
      out.exact.summary.status = solve::status::infeasible;
      out.exact.summary.reason = "T = " + format_number(T) + " is not reachable although above the minimum settling time " +
                                 format_number(Tmin) + ": the orbit's angular acceleration c' exceeds what the jets can hold";
    } else {
      // At T within rounding of the minimum the equivalent problem is at its own minimum.
      out.exact = pitch_fuel_optimal(y(0), y(1), std::max(T, ty));
      // The constant-rate control may end at the origin before T and rest there; on the forced
      // plant the rest of [0, T] is part of the control (u3 = 0 until T).
      double end = 0.0;
      for (const auto& a : out.exact.arcs) end += a.duration;
      if (end < T) {
        if (!out.exact.arcs.empty() && out.exact.arcs.back().u == 0.0)
          out.exact.arcs.back().duration += T - end;
        else
          out.exact.arcs.push_back({T - end, 0.0});
      }
      out.exact.summary.residual_norm = elliptic_pitch_apply(plant, x0, out.exact.arcs).norm();
      out.exact.summary.reason = "closed form (eqs. 1.30-1.34) from the equivalent constant-rate state";
    }
    out.exact.min_settling_time = Tmin;
    out.exact.settling_time = T;
    out.exact.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }
  auto& s = out.exact;
  s.settling_time = T;
  if (x0.isZero() && plant.body.orbit.eccentricity == 0.0) {
    s = out.constant_rate;
    return out;
  }
  bool at_minimum = false;
  if (!x0.isZero() && settle_fixed_time(s, fastest, T, at_minimum)) return out;
  std::optional<Eigen::Vector2d> guess;
  if (out.constant_rate.summary.status == solve::status::optimal) guess = pitch_fuel_costate(out.constant_rate.arcs);
  auto r = shoot_time_varying<elliptic_pitch>(plant, x0, pitch_on_off, false, T, guess);
  if (r.summary.status != solve::status::optimal && guess)
    r = shoot_time_varying<elliptic_pitch>(plant, x0, pitch_on_off, false, T, std::nullopt);
  const double Tmin = x0.isZero() ? 0.0 : s.min_settling_time;
  s = pitch_of(r, true);
  s.settling_time = T;
  s.min_settling_time = Tmin;
  return out;
}

}  // namespace primer::attitude
