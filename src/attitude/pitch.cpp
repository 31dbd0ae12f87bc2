#include "primer/attitude/pitch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "primer/error.hpp"
#include "primer/pmp/control_law.hpp"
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

Eigen::Vector2d pitch_apply(double x5, double x6, const std::vector<control_arc>& arcs) {
  double x = x5, v = x6;
  for (const auto& arc : arcs) {
    x += v * arc.duration + 0.5 * arc.u * arc.duration * arc.duration;
    v += arc.u * arc.duration;
  }
  return {x, v};
}

}  // namespace primer::attitude
