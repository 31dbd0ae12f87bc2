#pragma once
// Helpers shared by the roll/yaw models (jets: roll_yaw.cpp, wheels: wheels_roll_yaw.cpp) for
// piecewise-constant two-channel controls: merging arcs, switch times, the exact durations from a
// guess with their maximum-principle certificate, and the figures of a solution.
#include <unsupported/Eigen/AutoDiff>

#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "primer/attitude/roll_yaw.hpp"
#include "primer/error.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude::detail {

// Consecutive arcs with the same control merged, zero-length arcs dropped.
inline std::vector<jets_arc> compress(const std::vector<jets_arc>& arcs) {
  std::vector<jets_arc> out;
  for (const auto& a : arcs) {
    if (!(a.duration > 0.0)) continue;
    if (!out.empty() && out.back().u == a.u)
      out.back().duration += a.duration;
    else
      out.push_back(a);
  }
  return out;
}

inline std::vector<double> channel_switches(const std::vector<jets_arc>& arcs, int channel) {
  std::vector<double> out;
  double t = 0.0;
  for (std::size_t j = 0; j < arcs.size(); ++j) {
    if (j > 0 && arcs[j].u(channel) != arcs[j - 1].u(channel)) out.push_back(t);
    t += arcs[j].duration;
  }
  return out;
}

inline std::vector<Eigen::Vector2d> controls_of(const std::vector<jets_arc>& arcs) {
  std::vector<Eigen::Vector2d> u;
  for (const auto& a : arcs) u.push_back(a.u);
  return u;
}
inline std::vector<double> durations_of(const std::vector<jets_arc>& arcs) {
  std::vector<double> d;
  for (const auto& a : arcs) d.push_back(a.duration);
  return d;
}

inline const std::array<pmp::scalar_law, 2>& bang_bang_laws() {
  static const std::array<pmp::scalar_law, 2> laws = {pmp::scalar_law(-1, 1, 0, 0),
                                                      pmp::scalar_law(-1, 1, 0, 0)};
  return laws;
}

// Settling time, fuel, switch times, the exact-flow miss and the Table 1.2 (time) or Table 1.4
// (fuel) label of s.arcs; cost is the settling time or the fuel.
template <class Model>
void fill_figures(roll_yaw_solution& s, const Model& model, const Eigen::Vector4d& x0, bool fuel_problem = false) {
  s.settling_time = 0.0;
  s.fuel = 0.0;
  for (const auto& a : s.arcs) {
    s.settling_time += a.duration;
    s.fuel += a.duration * (std::abs(a.u(0)) + std::abs(a.u(1)));
  }
  s.cost = fuel_problem ? s.fuel : s.settling_time;
  for (int i = 0; i < 2; ++i) s.switch_times[i] = channel_switches(s.arcs, i);
  s.terminal_miss = solve::flow_arcs(model, x0, controls_of(s.arcs), durations_of(s.arcs)).norm();
  s.mode = fuel_problem ? fuel_optimal_mode_label(s.arcs) : time_optimal_mode_label(s.arcs);
}

// Exact durations from a guess of the arcs, then the certificate (time-optimal, H(T) = 0).
// Returns true when certified; out then holds the arcs, p0 and the evidence.
template <class Model>
bool exact_from_guess(const Model& model, const Eigen::Vector4d& x0, std::vector<jets_arc> arcs,
                      roll_yaw_solution& out, double tolerance = 1e-10) {
  const auto u = controls_of(arcs);
  const auto r = solve::solve_durations(model, x0, u, durations_of(arcs));
  out.summary.iterations += r.iterations;
  if (!r.converged) return false;
  for (std::size_t j = 0; j < arcs.size(); ++j) arcs[j].duration = r.durations[j];
  const auto cert = solve::certify_arcs(model, x0, u, r.durations, bang_bang_laws(), 1.0, true);
  if (!cert.determined || cert.max_condition_violation > tolerance || cert.switching_residual > tolerance)
    return false;
  out.arcs = compress(arcs);
  out.costate0 = cert.p0;
  out.summary.residual_norm = r.miss;
  out.summary.hamiltonian_drift = cert.hamiltonian_drift;
  out.summary.max_condition_violation = cert.max_condition_violation;
  out.summary.switching_residual = cert.switching_residual;
  return true;
}

inline roll_yaw_solution& at_rest(roll_yaw_solution& s) {
  s.summary.status = solve::status::optimal;
  s.summary.reason = "already at rest: no control";
  s.mode = "rest";
  return s;
}

// "III.2" -> quadrant 3, sub-mode 2; false unless a label with sub-mode 1..subs (3: Table 1.2,
// 4: Table 1.4).
inline bool parse_mode(const std::string& mode, int& quadrant, int& sub, int subs = 3) {
  static const char* names[] = {"I", "II", "III", "IV"};
  const auto dot = mode.find('.');
  if (dot == std::string::npos || mode.size() != dot + 2) return false;
  const std::string q = mode.substr(0, dot);
  quadrant = 0;
  for (int k = 0; k < 4; ++k)
    if (q == names[k]) quadrant = k + 1;
  sub = std::atoi(mode.c_str() + dot + 1);
  return quadrant > 0 && sub >= 1 && sub <= subs;
}

// Newton on the K intervals of a seed relation x0 = rel(tau) (with sum tau = T when `total`), from
// the exact solution's intervals; the Jacobian by forward AD. Returns the residual norm.
template <int K, class Relation>
inline double solve_seed_intervals(const Relation& rel, const Eigen::Vector4d& x0, std::optional<double> total,
                            std::array<double, K>& tau, int& it) {
  using ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, K, 1>>;
  constexpr int rows = 4 + (K > 4 ? 1 : 0);
  const double scale = 1 + x0.norm() + total.value_or(0.0);
  double res = 0.0;
  for (it = 0; it < 50; ++it) {
    std::array<ad, K> ta;
    for (int j = 0; j < K; ++j) ta[j] = ad(tau[j], K, j);
    const auto xa = rel(ta);
    Eigen::Matrix<double, rows, 1> F;
    Eigen::Matrix<double, rows, K> J;
    for (int i = 0; i < 4; ++i) {
      F(i) = xa(i).value() - x0(i);
      J.row(i) = xa(i).derivatives().transpose();
    }
    if constexpr (rows > 4) {
      F(4) = -*total;
      for (double t : tau) F(4) += t;
      J.row(4).setOnes();
    }
    res = F.norm();
    if (res <= 1e-14 * scale) break;
    const Eigen::Matrix<double, K, 1> step = J.colPivHouseholderQr().solve(-F);
    for (int j = 0; j < K; ++j) tau[j] += step(j);
  }
  for (double t : tau)
    if (t < 0.0) return std::numeric_limits<double>::infinity();
  return res / scale;
}

// A solution of the generic engine (solve/optimal_control.hpp) as roll/yaw arcs.
template <class Model>
roll_yaw_solution engine_solution(const Model& dyn, const std::array<pmp::scalar_law, 2>& laws,
                                  double time_weight, const solve::boundary_data<4>& bc,
                                  const solve::optimal_control_options& opt, bool fuel_problem) {
  roll_yaw_solution s;
  const pmp::box_set<2> set{laws};
  const auto r = solve::solve_optimal_control(dyn, set, time_weight, solve::fixed_final_state<4>{}, bc, opt);
  s.summary = r.summary;
  if (r.summary.status != solve::status::optimal) return s;
  using system = pmp::extremal_system<Model, pmp::box_set<2>>;
  const system sys(dyn, set, time_weight);
  for (const auto& seg : r.solution.flow.segments) {
    const auto& tr = seg.trajectory;
    const double mid = 0.5 * (tr.t_begin() + tr.t_end());
    s.arcs.push_back({tr.t_end() - tr.t_begin(), sys.control(seg.mode, mid, tr.state(mid))});
  }
  s.arcs = compress(s.arcs);
  s.costate0 = r.unknowns.head(4);
  fill_figures(s, dyn, bc.x0, fuel_problem);
  return s;
}

// The seed model of a time-optimal solution s (exact, certified, mode s.mode): the seed's
// first-order relations relations(quadrant, sub, tau) = target (tau1..tau4 as AD numbers) solved
// by Newton from the exact intervals; s then holds the seed's arcs with the exact-model miss.
// `source` names the relations in the reasons, e.g. "Appendix I.1, eqs. (I.1)-(I.6)".
template <class Model, class Relations>
void seed_intervals(roll_yaw_solution& s, const Model& dyn, const Eigen::Vector4d& x0,
                    const Eigen::Vector4d& target, const Relations& relations, const std::string& source) {
  int quadrant = 0, sub = 0;
  if (s.arcs.size() != 4 || !parse_mode(s.mode, quadrant, sub)) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = source + " has relations for the four-interval modes only; the exact solution here has " +
                       std::to_string(s.arcs.size()) + " intervals (mode " + s.mode + ")";
    return;
  }
  std::array<double, 4> tau{};
  for (int j = 0; j < 4; ++j) tau[j] = s.arcs[j].duration;
  int it = 0;
  const double res = solve_seed_intervals<4>([&](const auto& t) { return relations(quadrant, sub, t); }, target,
                                             std::nullopt, tau, it);
  if (res > 1e-12) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "the relations of " + source + " have no non-negative intervals for this x0 in mode " + s.mode;
    return;
  }
  for (int j = 0; j < 4; ++j) s.arcs[j].duration = tau[j];
  const std::string exact_mode = s.mode;
  fill_figures(s, dyn, x0);
  s.mode = exact_mode;
  s.summary = {};
  s.summary.status = solve::status::optimal;
  s.summary.iterations = it;
  s.summary.residual_norm = res;
  s.summary.reason = "seed model: " + source + ", first order in c (mode " + exact_mode +
                     " from the exact solution); terminal_miss is the exact-model miss of this control";
}

// Time-optimal control to the origin by the generic PMP engine alone (linear guess, homotopy,
// event-driven shooting), with the engine's evidence. x0 is validated by the caller.
template <class Model>
roll_yaw_solution engine_time_optimal(const Model& dyn, const Eigen::Vector4d& x0) {
  roll_yaw_solution s;
  if (x0.isZero()) return at_rest(s);
  solve::boundary_data<4> bc;
  bc.x0 = x0;
  bc.free_final_time = true;
  solve::optimal_control_options opt;
  opt.time_scale = std::max(1e-3, std::sqrt(x0.norm()));
  bc.tf = opt.time_scale;
  return engine_solution(dyn, bang_bang_laws(), 1.0, bc, opt, false);
}

}  // namespace primer::attitude::detail
