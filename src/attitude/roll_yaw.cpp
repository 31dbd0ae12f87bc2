#include "primer/attitude/roll_yaw.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>

#include "primer/attitude/pitch.hpp"
#include "primer/error.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude {

namespace {

using cplx = std::complex<double>;

// phi1(s) = (e^s - 1) / s and phi2(s) = (e^s - 1 - s) / s^2, by their series for small |s|.
void phi12(cplx s, cplx& p1, cplx& p2) {
  if (std::abs(s) < 0.25) {
    // phi_k(s) = sum_j s^j / (j + k)!; 14 terms reach double precision for |s| < 0.25.
    cplx term1 = 1.0, term2 = 0.5;
    p1 = 0.0;
    p2 = 0.0;
    for (int j = 0; j < 14; ++j) {
      p1 += term1;
      p2 += term2;
      term1 *= s / double(j + 2);
      term2 *= s / double(j + 3);
    }
    return;
  }
  const cplx e = std::exp(s);
  p1 = (e - 1.0) / s;
  p2 = (e - 1.0 - s) / (s * s);
}

std::vector<double> channel_switches(const std::vector<jets_arc>& arcs, int channel) {
  std::vector<double> out;
  double t = 0.0;
  for (std::size_t j = 0; j < arcs.size(); ++j) {
    if (j > 0 && arcs[j].u(channel) != arcs[j - 1].u(channel)) out.push_back(t);
    t += arcs[j].duration;
  }
  return out;
}

// Consecutive arcs with the same control merged, zero-length arcs dropped.
std::vector<jets_arc> compress(const std::vector<jets_arc>& arcs) {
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

// Bang-bang double integrator x'' = a u from (x, v) to rest in exactly T with three arcs
// a, -a, a (durations d1, d2, d3): d2 = (T + v/a)/2, d1 + d3 = S = (T - v/a)/2 and the position
// condition x + v T + a (2 T S - S^2 - T^2/2 + 2 d3 (S - T)) = 0 (derived in docs/SEEDS.md).
bool three_arcs(double x, double v, double T, double a, std::array<double, 3>& d) {
  const double S = 0.5 * (T - v / a);
  d[1] = 0.5 * (T + v / a);
  if (S == T) return false;
  d[2] = (-(x + v * T) / a - (2 * T * S - S * S - 0.5 * T * T)) / (2 * (S - T));
  d[0] = S - d[2];
  return d[0] >= -1e-15 && d[1] >= -1e-15 && d[2] >= -1e-15;
}

// Per-channel arcs (duration, u) merged into joint arcs.
std::vector<jets_arc> merge(const std::array<std::vector<std::pair<double, double>>, 2>& channel) {
  std::vector<jets_arc> out;
  std::array<std::size_t, 2> k{0, 0};
  std::array<double, 2> left{channel[0].empty() ? 0 : channel[0][0].first,
                             channel[1].empty() ? 0 : channel[1][0].first};
  while (k[0] < channel[0].size() && k[1] < channel[1].size()) {
    const double d = std::min(left[0], left[1]);
    out.push_back({d, Eigen::Vector2d(channel[0][k[0]].second, channel[1][k[1]].second)});
    for (int i = 0; i < 2; ++i) {
      left[i] -= d;
      if (left[i] <= 1e-15 * (1 + d) && ++k[i] < channel[i].size()) left[i] = channel[i][k[i]].first;
    }
  }
  return compress(out);
}

// Appendix I.1 for Modes I.1-I.3, templated so that AD gives the Jacobian in tau.
template <class S>
Eigen::Matrix<S, 4, 1> seed_mode_one(int sub, const std::array<S, 4>& t, double c) {
  const S& t1 = t[0];
  const S& t2 = t[1];
  const S& t3 = t[2];
  const S& t4 = t[3];
  const S tau = t1 + t2 + t3 + t4;
  const S tau2 = tau * tau, tau3 = tau2 * tau;
  auto cube = [](const S& v) { return v * v * v; };
  auto sq = [](const S& v) { return v * v; };
  Eigen::Matrix<S, 4, 1> x;
  switch (sub) {
    case 1:  // eq. (I.1)
      x(0) = 0.5 * tau2 - t2 * (2.0 * t1 + t2) - c / 6 * (tau3 - 2.0 * cube(tau - t4));
      x(1) = -tau + 2.0 * t2 + c / 2 * (tau2 - 2.0 * sq(tau - t4));
      x(2) = 0.5 * tau2 - sq(tau - t4) + c / 6 * (tau3 + 2.0 * cube(t1) - 2.0 * cube(t1 + t2));
      x(3) = tau - 2.0 * t4 - c / 2 * (tau2 - 2.0 * t2 * (2.0 * t1 + t2));
      break;
    case 2:  // eq. (I.2)
      x(0) = 0.5 * tau2 + sq(t1) - sq(tau - t4) - c / 6 * (tau3 - 2.0 * cube(t1 + t2));
      x(1) = -t1 + t2 + t3 - t4 + c / 2 * (tau2 - 2.0 * sq(t1 + t2));
      x(2) = 0.5 * tau2 - sq(t1 + t2) + c / 6 * (tau3 + 2.0 * cube(t1) - 2.0 * cube(tau - t4));
      x(3) = t1 + t2 - t3 - t4 - c / 2 * (tau2 + 2.0 * sq(t1) - 2.0 * sq(tau - t4));
      break;
    default:  // eq. (I.3)
      x(0) = 0.5 * tau2 - t3 * (2.0 * t1 + 2.0 * t2 + t3) - c / 6 * (tau3 - 2.0 * cube(t1));
      x(1) = -tau + 2.0 * t3 + c / 2 * (tau2 - 2.0 * sq(t1));
      x(2) = 0.5 * tau2 - sq(t1) + c / 6 * (tau3 + 2.0 * cube(t1 + t2) - 2.0 * cube(tau - t4));
      x(3) = -tau + 2.0 * t1 - c / 2 * (tau2 - 2.0 * t3 * (2.0 * t1 + 2.0 * t2 + t3));
      break;
  }
  return x;
}

// Eqs. (I.4)-(I.6): Mode II is Mode I rotated by +90 degrees in the (x1, x3) plane, III by 180,
// IV by 270 (the dynamics of eq. 1.9 are invariant under these rotations, controls rotating too).
template <class S>
Eigen::Matrix<S, 4, 1> rotate_quadrant(int quadrant, const Eigen::Matrix<S, 4, 1>& x) {
  switch (quadrant) {
    case 2: return {-x(2), -x(3), x(0), x(1)};
    case 3: return {-x(0), -x(1), -x(2), -x(3)};
    case 4: return {x(2), x(3), -x(0), -x(1)};
    default: return x;
  }
}

bool parse_mode(const std::string& mode, int& quadrant, int& sub) {
  static const char* names[] = {"I", "II", "III", "IV"};
  const auto dot = mode.find('.');
  if (dot == std::string::npos) return false;
  const std::string q = mode.substr(0, dot);
  quadrant = 0;
  for (int k = 0; k < 4; ++k)
    if (q == names[k]) quadrant = k + 1;
  sub = std::atoi(mode.c_str() + dot + 1);
  return quadrant > 0 && sub >= 1 && sub <= 3;
}

template <class S>
Eigen::Matrix<S, 4, 1> seed_state(int quadrant, int sub, const std::array<S, 4>& tau, double c) {
  return rotate_quadrant(quadrant, seed_mode_one(sub, tau, c));
}

std::vector<Eigen::Vector2d> controls_of(const std::vector<jets_arc>& arcs) {
  std::vector<Eigen::Vector2d> u;
  for (const auto& a : arcs) u.push_back(a.u);
  return u;
}
std::vector<double> durations_of(const std::vector<jets_arc>& arcs) {
  std::vector<double> d;
  for (const auto& a : arcs) d.push_back(a.duration);
  return d;
}

void fill_figures(roll_yaw_solution& s, const roll_yaw_jets& model, const Eigen::Vector4d& x0) {
  s.settling_time = 0.0;
  s.fuel = 0.0;
  for (const auto& a : s.arcs) {
    s.settling_time += a.duration;
    s.fuel += a.duration * (std::abs(a.u(0)) + std::abs(a.u(1)));
  }
  s.cost = s.settling_time;
  for (int i = 0; i < 2; ++i) s.switch_times[i] = channel_switches(s.arcs, i);
  s.terminal_miss = solve::flow_arcs(model, x0, controls_of(s.arcs), durations_of(s.arcs)).norm();
  s.mode = time_optimal_mode_label(s.arcs);
}

const std::array<pmp::scalar_law, 2> bang_bang = {pmp::scalar_law(-1, 1, 0, 0), pmp::scalar_law(-1, 1, 0, 0)};

// Exact durations from a guess of the arcs, then the certificate. Returns true when certified.
bool exact_from_guess(const roll_yaw_jets& model, const Eigen::Vector4d& x0,
                      std::vector<jets_arc> arcs, roll_yaw_solution& out) {
  const auto u = controls_of(arcs);
  const auto r = solve::solve_durations(model, x0, u, durations_of(arcs));
  out.summary.iterations += r.iterations;
  if (!r.converged) return false;
  for (std::size_t j = 0; j < arcs.size(); ++j) arcs[j].duration = r.durations[j];
  const auto cert = solve::certify_arcs(model, x0, u, r.durations, bang_bang, 1.0, true);
  const double tol = 1e-10;
  if (!cert.determined || cert.max_condition_violation > tol || cert.switching_residual > tol) return false;
  out.arcs = compress(arcs);
  out.costate0 = cert.p0;
  out.summary.residual_norm = r.miss;
  out.summary.hamiltonian_drift = cert.hamiltonian_drift;
  out.summary.max_condition_violation = cert.max_condition_violation;
  out.summary.switching_residual = cert.switching_residual;
  return true;
}

}  // namespace

Eigen::Vector4d roll_yaw_jets::rate(const Eigen::Vector4d& x, const Eigen::Vector2d& u) const {
  return {x(1), c * x(3) + u(0), x(3), -c * x(1) + u(1)};
}

Eigen::Vector4d roll_yaw_jets::flow(double tau, const Eigen::Vector4d& x, const Eigen::Vector2d& u) const {
  const cplx w0(x(1), x(3)), z0(x(0), x(2)), U(u(0), u(1));
  const cplx s(0.0, -c * tau);
  cplx p1, p2;
  phi12(s, p1, p2);
  const cplx w = std::exp(s) * w0 + U * tau * p1;
  const cplx z = z0 + w0 * tau * p1 + U * tau * tau * p2;
  return {z.real(), w.real(), z.imag(), w.imag()};
}

const std::array<table_mode, 12>& time_optimal_modes() {
  // Table 1.2 of seed 000: (u1, u2) during tau1 .. tau4.
  static const std::array<table_mode, 12> modes = {{
      {"I.1", {{{1, -1}, {-1, -1}, {1, -1}, {1, 1}}}},
      {"I.2", {{{1, -1}, {-1, -1}, {-1, 1}, {1, 1}}}},
      {"I.3", {{{1, -1}, {1, 1}, {-1, 1}, {1, 1}}}},
      {"II.1", {{{1, 1}, {1, -1}, {1, 1}, {-1, 1}}}},
      {"II.2", {{{1, 1}, {1, -1}, {-1, -1}, {-1, 1}}}},
      {"II.3", {{{1, 1}, {-1, 1}, {-1, -1}, {-1, 1}}}},
      {"III.1", {{{-1, 1}, {1, 1}, {-1, 1}, {-1, -1}}}},
      {"III.2", {{{-1, 1}, {1, 1}, {1, -1}, {-1, -1}}}},
      {"III.3", {{{-1, 1}, {-1, -1}, {1, -1}, {-1, -1}}}},
      {"IV.1", {{{-1, -1}, {-1, 1}, {-1, -1}, {1, -1}}}},
      {"IV.2", {{{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}}},
      {"IV.3", {{{-1, -1}, {1, -1}, {1, 1}, {1, -1}}}},
  }};
  return modes;
}

std::string time_optimal_mode_label(const std::vector<jets_arc>& arcs) {
  const auto seq = compress(arcs);
  std::string exact, partial;
  for (const auto& m : time_optimal_modes()) {
    // Is seq the table row with some intervals removed (and neighbours merged)?
    std::vector<jets_arc> row;
    for (const auto& uu : m.u) row.push_back({1.0, Eigen::Vector2d(uu[0], uu[1])});
    if (seq.size() == 4) {
      bool same = true;
      for (int j = 0; j < 4; ++j) same = same && seq[j].u == row[j].u;
      if (same) return m.label;
      continue;
    }
    for (int mask = 1; mask < 16; ++mask) {
      std::vector<jets_arc> kept;
      for (int j = 0; j < 4; ++j)
        if (!(mask & (1 << j))) kept.push_back(row[j]);
      kept = compress(kept);
      if (kept.size() != seq.size()) continue;
      bool same = true;
      for (std::size_t j = 0; j < kept.size(); ++j) same = same && kept[j].u == seq[j].u;
      if (same) {
        partial += (partial.empty() ? "" : "/") + std::string(m.label);
        break;
      }
    }
  }
  return partial;
}

std::vector<jets_arc> roll_yaw_decoupled_guess(const Eigen::Vector4d& x0) {
  // Each axis alone (c = 0) is the pitch problem of eq. (1.10).
  const auto roll = pitch_time_optimal(x0(0), x0(1));
  const auto yaw = pitch_time_optimal(x0(2), x0(3));
  const double T = std::max(roll.settling_time, yaw.settling_time);
  std::array<std::vector<std::pair<double, double>>, 2> channel;
  const std::array<const pitch_solution*, 2> axis = {&roll, &yaw};
  const std::array<Eigen::Vector2d, 2> x = {Eigen::Vector2d(x0(0), x0(1)), Eigen::Vector2d(x0(2), x0(3))};
  for (int i = 0; i < 2; ++i) {
    const bool slow = axis[i]->settling_time == T;
    if (slow) {
      for (const auto& a : axis[i]->arcs) channel[i].push_back({a.duration, a.u});
      continue;
    }
    // The faster axis must arrive exactly at T: three arcs a, -a, a. At c = 0 both signs of a
    // may do; the coupling (the costate circle of Fig. 1.5 turning one way) selects, as Table 1.2
    // shows: a double-switching u1 starts with -u2(0) (Modes I, III), a double-switching u2
    // starts with +u1(0) (Modes II, IV).
    const double slow_first = axis[1 - i]->arcs.empty() ? 1.0 : axis[1 - i]->arcs.front().u;
    const double preferred = i == 0 ? -slow_first : slow_first;
    std::array<double, 3> d{};
    for (double a : {preferred, -preferred}) {
      if (!three_arcs(x[i](0), x[i](1), T, a, d)) continue;
      channel[i] = {{std::max(0.0, d[0]), a}, {std::max(0.0, d[1]), -a}, {std::max(0.0, d[2]), a}};
      break;
    }
  }
  if (channel[0].empty() || channel[1].empty()) return {};
  return merge(channel);
}

roll_yaw_solution roll_yaw_time_optimal(const Eigen::Vector4d& x0, double c, roll_yaw_model model) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_in_range("attitude", "c", c, 0.0, 10.0);
  const roll_yaw_jets dyn{c};
  roll_yaw_solution s;
  auto finish = [&]() -> roll_yaw_solution& {
    s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  };
  if (x0.isZero()) {
    s.summary.status = solve::status::optimal;
    s.summary.reason = "already at rest: no control";
    s.mode = "rest";
    return finish();
  }

  // Exact: Newton on the switching times from the c = 0 solution; then every mode of Table 1.2
  // from equal intervals; then the generic engine.
  bool ok = false;
  const auto guess = roll_yaw_decoupled_guess(x0);
  if (!guess.empty()) ok = exact_from_guess(dyn, x0, guess, s);
  if (!ok) {
    double T = 0.0;
    for (const auto& a : guess) T += a.duration;
    if (!(T > 0.0)) T = std::max(1e-3, std::sqrt(x0.norm()));
    roll_yaw_solution best;
    for (const auto& m : time_optimal_modes()) {
      std::vector<jets_arc> arcs;
      for (const auto& uu : m.u) arcs.push_back({T / 4, Eigen::Vector2d(uu[0], uu[1])});
      roll_yaw_solution trial;
      if (exact_from_guess(dyn, x0, arcs, trial)) {
        double Tt = 0.0;
        for (const auto& a : trial.arcs) Tt += a.duration;
        if (!ok || Tt < best.settling_time) {
          trial.summary.iterations += s.summary.iterations;
          best = trial;
          best.settling_time = Tt;
          ok = true;
        }
      }
      s.summary.iterations += trial.summary.iterations;
    }
    if (ok) s = best;
  }
  if (!ok) {
    // The generic engine, then the exact durations from its arcs.
    const auto engine = roll_yaw_time_optimal_shooting(x0, c);
    s.summary.iterations += engine.summary.iterations;
    if (engine.summary.status == solve::status::optimal) ok = exact_from_guess(dyn, x0, engine.arcs, s);
    if (!ok) {
      s.summary.status = solve::status::not_converged;
      s.summary.reason = "no certified time-optimal control found (switching-time Newton on every mode of "
                         "Table 1.2 and the generic engine: " + engine.summary.reason + ")";
      return finish();
    }
  }
  fill_figures(s, dyn, x0);
  s.summary.status = solve::status::optimal;
  s.summary.reason = "exact: switching-time Newton on eq. (1.24), certified by the maximum principle";
  if (model == roll_yaw_model::exact) return finish();

  // Seed: the first-order relations of Appendix I.1, solved for tau1..tau4 by Newton from the
  // exact intervals, in the exact solution's mode.
  int quadrant = 0, sub = 0;
  if (s.arcs.size() != 4 || !parse_mode(s.mode, quadrant, sub)) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "Appendix I.1 has relations for the four-interval modes only; the exact solution "
                       "here has " + std::to_string(s.arcs.size()) + " intervals (mode " + s.mode + ")";
    return finish();
  }
  using ad = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  std::array<double, 4> tau{};
  for (int j = 0; j < 4; ++j) tau[j] = s.arcs[j].duration;
  int it = 0;
  double res = 0.0;
  for (; it < 50; ++it) {
    std::array<ad, 4> ta;
    for (int j = 0; j < 4; ++j) ta[j] = ad(tau[j], 4, j);
    const auto xa = seed_state(quadrant, sub, ta, c);
    Eigen::Vector4d F;
    Eigen::Matrix4d J;
    for (int i = 0; i < 4; ++i) {
      F(i) = xa(i).value() - x0(i);
      J.row(i) = xa(i).derivatives().transpose();
    }
    res = F.norm();
    if (res <= 1e-14 * (1 + x0.norm())) break;
    const Eigen::Vector4d step = J.colPivHouseholderQr().solve(-F);
    for (int j = 0; j < 4; ++j) tau[j] += step(j);
  }
  bool positive = true;
  for (double t : tau) positive = positive && t >= 0.0;
  if (res > 1e-12 * (1 + x0.norm()) || !positive) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "the relations of Appendix I.1 have no non-negative intervals for this x0 in mode " + s.mode;
    return finish();
  }
  for (int j = 0; j < 4; ++j) s.arcs[j].duration = tau[j];
  const std::string exact_mode = s.mode;
  fill_figures(s, dyn, x0);
  s.summary = {};
  s.summary.status = solve::status::optimal;
  s.summary.iterations = it;
  s.summary.residual_norm = res;
  s.summary.reason = "seed model: Appendix I.1, eqs. (I.1)-(I.6), first order in c (mode " + exact_mode +
                     " from the exact solution); terminal_miss is the exact-model miss of this control";
  return finish();
}

roll_yaw_solution roll_yaw_time_optimal_shooting(const Eigen::Vector4d& x0, double c) {
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_in_range("attitude", "c", c, 0.0, 10.0);
  const roll_yaw_jets dyn{c};
  roll_yaw_solution s;
  if (x0.isZero()) {
    s.summary.status = solve::status::optimal;
    s.summary.reason = "already at rest: no control";
    s.mode = "rest";
    return s;
  }
  solve::boundary_data<4> bc;
  bc.x0 = x0;
  bc.free_final_time = true;
  const pmp::box_set<2> set{bang_bang};
  solve::optimal_control_options opt;
  opt.time_scale = std::max(1e-3, std::sqrt(x0.norm()));
  bc.tf = opt.time_scale;
  const auto r = solve::solve_optimal_control(dyn, set, 1.0, solve::fixed_final_state<4>{}, bc, opt);
  s.summary = r.summary;
  if (r.summary.status != solve::status::optimal) return s;
  using system = pmp::extremal_system<roll_yaw_jets, pmp::box_set<2>>;
  const system sys(dyn, set, 1.0);
  for (const auto& seg : r.solution.flow.segments) {
    const auto& tr = seg.trajectory;
    const double mid = 0.5 * (tr.t_begin() + tr.t_end());
    s.arcs.push_back({tr.t_end() - tr.t_begin(), sys.control(seg.mode, mid, tr.state(mid))});
  }
  s.arcs = compress(s.arcs);
  s.costate0 = r.unknowns.head(4);
  fill_figures(s, dyn, x0);
  return s;
}

Eigen::Vector4d seed_time_optimal_initial_state(const std::string& mode, const std::array<double, 4>& tau,
                                                double c) {
  int quadrant = 0, sub = 0;
  if (!parse_mode(mode, quadrant, sub))
    throw_input_error("attitude", "mode", "a Table 1.2 label I.1 ... IV.3", "'" + mode + "'");
  return seed_state(quadrant, sub, tau, c);
}

}  // namespace primer::attitude
