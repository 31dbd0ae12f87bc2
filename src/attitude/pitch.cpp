#include "primer/attitude/pitch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "primer/attitude/detail/fuel_arcs.hpp"
#include "primer/error.hpp"
#include "primer/pmp/control_law.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/lti.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude {

namespace {

// s > 0 above the time-optimal switching curve x5 = -x6 |x6| / 2 (Fig. 1.4), where Mode I applies.
double switching_curve_side(double x5, double x6) { return x5 + 0.5 * x6 * std::abs(x6); }

// Mode I applies above the curve, and on its branch x6 < 0 (where Mode I has tau1 = 0).
bool mode_one(double x5, double x6) {
  const double s = switching_curve_side(x5, x6);
  return s > 0.0 || (s == 0.0 && x6 < 0.0);
}

void push_arc(std::vector<control_arc>& arcs, double duration, double u) {
  if (!(duration > 0.0)) return;
  if (!arcs.empty() && arcs.back().u == u) {
    arcs.back().duration += duration;
    return;
  }
  arcs.push_back({duration, u});
}

void fill_figures(pitch_solution& s) {
  s.fuel = 0.0;
  s.settling_time = 0.0;
  s.switch_times.clear();
  for (std::size_t k = 0; k < s.arcs.size(); ++k) {
    if (k > 0) s.switch_times.push_back(s.settling_time);
    s.fuel += s.arcs[k].duration * std::abs(s.arcs[k].u);
    s.settling_time += s.arcs[k].duration;
  }
}

// Optimality evidence of a closed-form pitch control with costate p6(tau) = a + b tau (p5 = -b,
// eqs. 1.13 and 1.17): terminal miss of the exact response, drift of H along the arcs (H of
// eq. 1.11 minus 1 for time, eq. 1.27 for fuel), and the maximum condition at every arc end.
void verify(pitch_solution& s, double x5, double x6, double a, double b, criterion c) {
  const pmp::scalar_law law = c == criterion::time ? pmp::scalar_law(-1.0, 1.0, 0.0, 0.0)
                                                   : pmp::scalar_law(-1.0, 1.0, 1.0, 0.0);
  const double w_t = c == criterion::time ? 1.0 : 0.0;
  auto hamiltonian = [&](double tau, double v, double u) {
    const double p5 = -b, p6 = a + b * tau;
    return p5 * v + p6 * u - law.cost(u) - w_t;
  };
  double tau = 0.0, x = x5, v = x6;
  const double h0 = s.arcs.empty() ? 0.0 : hamiltonian(0.0, x6, s.arcs.front().u);
  double drift = 0.0, violation = 0.0;
  for (const auto& arc : s.arcs) {
    int piece = 0;  // the (constant) piece of the law that applies this arc's control
    while (piece + 1 < law.piece_count() && law.at(piece).a != arc.u) ++piece;
    for (int end = 0; end < 2; ++end) {
      const double t = tau + end * arc.duration;
      const double vv = v + end * arc.duration * arc.u;
      drift = std::max(drift, std::abs(hamiltonian(t, vv, arc.u) - h0));
      violation = std::max(violation, law.violation(piece, a + b * t));
    }
    x += v * arc.duration + 0.5 * arc.u * arc.duration * arc.duration;
    v += arc.u * arc.duration;
    tau += arc.duration;
  }
  s.summary.residual_norm = std::hypot(x, v);
  s.summary.hamiltonian_drift = drift;
  s.summary.max_condition_violation = violation;
}

pitch_solution rest_solution() {
  pitch_solution s;
  s.summary.status = solve::status::optimal;
  s.summary.reason = "already at rest: no control";
  s.mode = "rest";
  return s;
}

}  // namespace

double pitch_min_settling_time(double x5, double x6) {
  require_finite("attitude", "x0[0]", x5);
  require_finite("attitude", "x0[1]", x6);
  // Eq. (1.20), written for Mode I on (x5, x6) and Mode II on (-x5, -x6).
  const double sgn = mode_one(x5, x6) ? 1.0 : -1.0;
  const double a = sgn * x5, v = sgn * x6;
  return std::sqrt(std::max(0.0, 2.0 * v * v + 4.0 * a)) + v;
}

pitch_solution pitch_time_optimal(double x5, double x6) {
  const auto start = std::chrono::steady_clock::now();
  const double t_min = pitch_min_settling_time(x5, x6);
  if (x5 == 0.0 && x6 == 0.0) return rest_solution();
  pitch_solution s;
  const bool one = mode_one(x5, x6);
  const double sgn = one ? 1.0 : -1.0;  // Mode II is Mode I of (-x5, -x6) with u reversed
  const double a = sgn * x5, v = sgn * x6;
  // Eq. (1.19), plus signs (Mode I of the mirrored state).
  const double tau2 = std::sqrt(std::max(0.0, 0.5 * v * v + a));
  const double tau1 = std::max(0.0, tau2 + v);
  push_arc(s.arcs, tau1, -sgn);
  push_arc(s.arcs, tau2, sgn);
  s.mode = one ? "I" : "II";
  fill_figures(s);
  s.min_settling_time = t_min;
  s.cost = s.settling_time;
  // Costate: p6 changes sign at the switch and |p6(T)| = 1 (H = 0 at the free final time).
  const double u_last = sgn;
  double a6, b6;
  if (tau1 > 0.0 && tau2 > 0.0) {
    b6 = u_last / tau2;
    a6 = -b6 * tau1;
  } else {  // single arc on the switching curve: p6 = u constant satisfies every condition
    a6 = s.arcs.front().u;
    b6 = 0.0;
  }
  verify(s, x5, x6, a6, b6, criterion::time);
  s.summary.status = solve::status::optimal;
  s.summary.reason = "closed form, eqs. (1.18)-(1.20)";
  s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

pitch_solution pitch_fuel_optimal(double x5, double x6, double T) {
  const auto start = std::chrono::steady_clock::now();
  require_finite("attitude", "T", T);
  const double t_min = pitch_min_settling_time(x5, x6);
  if (T < 0.0) throw_input_error("attitude", "T", ">= 0", T);
  pitch_solution s;
  s.min_settling_time = t_min;
  // Settling times within rounding of the minimum are accepted as the minimum.
  const double slack = 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, t_min);
  if (T < t_min - slack) {
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "'T' = " + format_number(T) + " is below the minimum settling time " +
                       format_number(t_min) + " for this x0 (eq. 1.20); any T >= " +
                       format_number(t_min) + " is feasible";
    s.mode = "";
    // No control exists, so there is nothing to check.
    s.summary.residual_norm = s.summary.hamiltonian_drift = s.summary.max_condition_violation =
        std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  if (x5 == 0.0 && x6 == 0.0) {
    s = rest_solution();
    s.min_settling_time = 0.0;
    s.settling_time = T;
    return s;
  }
  const bool one = mode_one(x5, x6);
  const double sgn = one ? 1.0 : -1.0;
  const double a = sgn * x5, v = sgn * x6;  // Mode I of the mirrored state
  // General-x6 form of eqs. (1.30): tau3^2 - (T - x6) tau3 + (x5 + x6^2/2) = 0, smaller root;
  // tau1 = tau3 + x6, tau2 = sqrt(D). With x6 = 0 it is eq. (1.31).
  const double disc = std::max(0.0, (T - v) * (T - v) - 4.0 * a - 2.0 * v * v);
  const double root = std::sqrt(disc);
  double tau3 = 0.5 * ((T - v) - root);
  double tau1 = tau3 + v;
  double a6, b6;
  if (tau1 >= 0.0) {
    const double tau2 = root;
    tau1 = std::max(tau1, 0.0);
    push_arc(s.arcs, tau1, -sgn);
    push_arc(s.arcs, tau2, 0.0);
    push_arc(s.arcs, tau3, sgn);
    s.mode = one ? "I" : "II";
    // p6 (mirrored) runs linearly from -1 at the end of arc 1 to +1 at the start of arc 3.
    if (tau2 > 0.0) {
      b6 = 2.0 / tau2;
      a6 = -1.0 - b6 * tau1;
    } else {  // T at its minimum: the time-optimal control, p6 through 0 at the switch
      b6 = tau3 > 0 ? 1.0 / tau3 : 0.0;
      a6 = -b6 * tau1;
    }
  } else {
    // Singular: the rate already carries the state towards the origin (v < 0 above the curve) and
    // T exceeds T_c = (x5 + x6^2/2) / |x6|. Fuel |x6| is the least possible; canonical control:
    // coast to the switching curve, brake with u = +1 for |x6|, rest.
    const double coast = (a - 0.5 * v * v) / (-v);
    push_arc(s.arcs, coast, 0.0);
    push_arc(s.arcs, -v, sgn);
    s.mode = one ? "I.s" : "II.s";
    a6 = 1.0;
    b6 = 0.0;
  }
  fill_figures(s);
  s.settling_time = T;
  s.cost = s.fuel;
  verify(s, x5, x6, sgn * a6, sgn * b6, criterion::fuel);  // costate back in the original sense
  s.summary.status = solve::status::optimal;
  s.summary.reason = s.mode.find(".s") != std::string::npos
                         ? "closed form, singular fuel optimum (fuel = |x6|, control not unique)"
                         : "closed form, eqs. (1.30)-(1.34) for general x6";
  s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

pitch_solution pitch_shooting(criterion c, double x5, double x6, double T) {
  const double t_min = pitch_min_settling_time(x5, x6);
  if (c == criterion::fuel) {
    require_finite("attitude", "T", T);
    if (T < 0.0) throw_input_error("attitude", "T", ">= 0", T);
  }
  if (x5 == 0.0 && x6 == 0.0) {
    auto s = rest_solution();
    if (c == criterion::fuel) s.settling_time = T;
    return s;
  }
  solve::boundary_data<2> bc;
  bc.x0 << x5, x6;
  pmp::box_set<1> set;
  solve::optimal_control_options opt;
  opt.time_scale = std::max({std::sqrt(std::abs(x5)), std::abs(x6), 1e-3});
  double w_t;
  if (c == criterion::time) {
    set.laws[0] = pmp::scalar_law(-1.0, 1.0, 0.0, 0.0);  // eq. (1.15)
    w_t = 1.0;
    bc.free_final_time = true;
    bc.tf = opt.time_scale;
  } else {
    set.laws[0] = pmp::scalar_law(-1.0, 1.0, 1.0, 0.0);  // eq. (1.29)
    w_t = 0.0;
    bc.tf = T;
  }
  const auto r = solve::solve_optimal_control(pitch_axis{}, set, w_t, solve::fixed_final_state<2>{}, bc, opt);
  pitch_solution s;
  s.summary = r.summary;
  s.min_settling_time = t_min;
  if (c == criterion::fuel && T < t_min && r.summary.status != solve::status::optimal) {
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "no fuel-optimal control found for 'T' = " + format_number(T) +
                       "; T is below the minimum settling time " + format_number(t_min) + " (eq. 1.20)";
  }
  if (r.summary.status != solve::status::optimal) return s;
  using system = pmp::extremal_system<pitch_axis, pmp::box_set<1>>;
  const system sys(pitch_axis{}, set, w_t);
  for (const auto& seg : r.solution.flow.segments) {
    const auto& tr = seg.trajectory;
    const double mid = 0.5 * (tr.t_begin() + tr.t_end());
    push_arc(s.arcs, tr.t_end() - tr.t_begin(), sys.control(seg.mode, mid, tr.state(mid))(0));
  }
  fill_figures(s);
  if (c == criterion::fuel) s.settling_time = r.solution.tf;
  s.cost = c == criterion::time ? s.settling_time : s.fuel;
  s.mode = pitch_mode_label(s.arcs);
  return s;
}

std::string pitch_mode_label(const std::vector<control_arc>& arcs) {
  for (const auto& arc : arcs)
    if (arc.u != 0.0) return arc.u < 0 ? "I" : "II";
  return "II";
}

namespace {

using control1 = Eigen::Matrix<double, 1, 1>;

// The arcs as controls and durations (solve/arcs.hpp), a rest arc appended up to `total`.
void split_arcs(const std::vector<control_arc>& arcs, std::vector<control1>& u, std::vector<double>& d,
                double total = 0.0) {
  double t = 0.0;
  for (const auto& a : arcs) {
    u.push_back(control1(a.u));
    d.push_back(a.duration);
    t += a.duration;
  }
  if (total > t) {
    u.push_back(control1(0.0));
    d.push_back(total - t);
  }
}

// s takes the arcs (zero-length ones dropped), their figures and the Table 1.1 / 1.3 label.
void take_arcs(pitch_solution& s, const std::vector<control1>& u, const std::vector<double>& d) {
  s.arcs.clear();
  for (std::size_t j = 0; j < u.size(); ++j) push_arc(s.arcs, d[j], u[j](0));
  fill_figures(s);
  s.mode = pitch_mode_label(s.arcs);
}

// Throws primer::input_error naming the field for a non-finite x0 or model.
void validate(const solve::lti_model<2, 1>& model, const Eigen::Vector2d& x0) {
  require_finite("attitude", "x0[0]", x0(0));
  require_finite("attitude", "x0[1]", x0(1));
  if (!model.a.allFinite() || !model.b.allFinite() || !(model.b(1) != 0.0))
    throw input_error("model", "attitude: the pitch model's A and b must be finite, with b(1) != 0");
}

}  // namespace

pitch_solution pitch_time_optimal(const solve::lti_model<2, 1>& model, const Eigen::Vector2d& x0) {
  const auto start = std::chrono::steady_clock::now();
  validate(model, x0);
  if (x0.isZero(0.0)) return rest_solution();
  // The scaled double integrator (g x5)'' = u3 is exact without the gravity-gradient stiffness.
  const double g = 1.0 / model.b(1);
  std::vector<control1> u;
  std::vector<double> d;
  split_arcs(pitch_time_optimal(g * x0(0), g * x0(1)).arcs, u, d);
  const auto r = solve::solve_durations(model, x0, u, d);
  const std::array<pmp::scalar_law, 1> law{pmp::scalar_law(-1, 1, 0, 0)};
  const auto cert = r.converged ? solve::certify_arcs(model, x0, u, r.durations, law, 1.0, true)
                                : solve::arc_certificate<2>{};
  pitch_solution s;
  s.summary.iterations = r.iterations;
  if (!r.converged || !cert.determined || cert.max_condition_violation > 1e-10 || cert.switching_residual > 1e-10) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "pitch: switching-time Newton on the linearised pitch axis did not certify";
  } else {
    s.summary.status = solve::status::optimal;
    s.summary.reason = "exact (general linear model): switching-time Newton, certified";
    s.summary.residual_norm = r.miss;
    s.summary.max_condition_violation = cert.max_condition_violation;
    s.summary.switching_residual = cert.switching_residual;
    s.summary.hamiltonian_drift = cert.hamiltonian_drift;
    take_arcs(s, u, r.durations);
    s.min_settling_time = s.settling_time;
    s.cost = s.settling_time;
  }
  s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

pitch_solution pitch_fuel_optimal(const solve::lti_model<2, 1>& model, const Eigen::Vector2d& x0, double T) {
  const auto start = std::chrono::steady_clock::now();
  validate(model, x0);
  require_finite("attitude", "T", T);
  if (T < 0.0) throw_input_error("attitude", "T", ">= 0", T);
  auto finish = [&](pitch_solution& s) -> pitch_solution& {
    s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  };
  pitch_solution s;
  if (x0.isZero(0.0)) {
    s = rest_solution();
    s.settling_time = T;
    return finish(s);
  }
  const auto fastest = pitch_time_optimal(model, x0);
  if (fastest.summary.status != solve::status::optimal) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "the minimum settling time could not be found: " + fastest.summary.reason;
    return finish(s);
  }
  const double t_min = fastest.settling_time;
  s.min_settling_time = t_min;
  if (T < t_min * (1.0 - 1e-12)) {
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "'T' = " + format_number(T) + " is below the minimum settling time " + format_number(t_min) +
                       " of the linearised pitch axis for this x0; any T >= " + format_number(t_min) + " is feasible";
    s.summary.residual_norm = s.summary.hamiltonian_drift = s.summary.max_condition_violation =
        std::numeric_limits<double>::quiet_NaN();
    return finish(s);
  }
  if (T <= t_min * (1.0 + 1e-9)) {
    // At the minimum time the only admissible control is the time-optimal one.
    s = fastest;
    s.settling_time = T;
    s.cost = s.fuel;
    s.summary.reason = "T equals the minimum settling time: the fuel-optimal control is the time-optimal one";
    return finish(s);
  }
  // From the scaled closed form (exact without the gravity-gradient stiffness), else from the
  // time-optimal control, its rest to T appended.
  const double g = 1.0 / model.b(1);
  const auto scaled = pitch_fuel_optimal(g * x0(0), g * x0(1), T);
  std::vector<control1> u;
  std::vector<double> d;
  split_arcs(scaled.summary.status == solve::status::optimal ? scaled.arcs : fastest.arcs, u, d, T);
  detail::fuel_arcs<2, 1> f;
  const bool ok = detail::fuel_from_guess(model, x0, T, detail::on_off_laws<1>(), detail::costate_cells(model, T), u,
                                          d, f);
  s.summary.iterations = fastest.summary.iterations + f.iterations;
  if (!ok) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "no certified fuel-optimal control of the linearised pitch axis found (the scaled closed "
                       "form's switch sequence, Newton on p0 and ascent of the dual from its switches)";
    return finish(s);
  }
  take_arcs(s, f.u, f.tau);
  s.settling_time = T;
  s.cost = s.fuel;
  s.summary.status = solve::status::optimal;
  s.summary.reason = "exact (general linear model): " + f.path + " (guess: " +
                     (scaled.summary.status == solve::status::optimal ? "the scaled closed form"
                                                                      : "the time-optimal control") +
                     "), certified by the maximum principle";
  s.summary.residual_norm = f.miss;
  s.summary.max_condition_violation = f.max_condition_violation;
  s.summary.switching_residual = f.switching_residual;
  s.summary.hamiltonian_drift = f.hamiltonian_drift;
  return finish(s);
}

Eigen::Vector2d pitch_apply(double x5, double x6, const std::vector<control_arc>& arcs) {
  double x = x5, v = x6;
  for (const auto& arc : arcs) {
    x += v * arc.duration + 0.5 * arc.u * arc.duration * arc.duration;
    v += arc.u * arc.duration;
  }
  return {x, v};
}

}  // namespace primer::attitude
