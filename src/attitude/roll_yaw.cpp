#include "primer/attitude/roll_yaw.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>

#include "primer/attitude/detail/arc_sequences.hpp"
#include "primer/attitude/pitch.hpp"
#include "primer/error.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude {

namespace {

using detail::compress;
using detail::controls_of;
using detail::durations_of;
using detail::exact_from_guess;
using detail::fill_figures;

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

template <class S>
Eigen::Matrix<S, 4, 1> seed_state(int quadrant, int sub, const std::array<S, 4>& tau, double c) {
  return rotate_quadrant(quadrant, seed_mode_one(sub, tau, c));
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
  detail::seed_intervals(
      s, dyn, x0, x0,
      [c](int quadrant, int sub, const auto& tau) { return seed_state(quadrant, sub, tau, c); },
      "Appendix I.1, eqs. (I.1)-(I.6)");
  return finish();
}

roll_yaw_solution roll_yaw_time_optimal_shooting(const Eigen::Vector4d& x0, double c) {
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_in_range("attitude", "c", c, 0.0, 10.0);
  return detail::engine_time_optimal(roll_yaw_jets{c}, x0);
}

Eigen::Vector4d seed_time_optimal_initial_state(const std::string& mode, const std::array<double, 4>& tau,
                                                double c) {
  int quadrant = 0, sub = 0;
  if (!detail::parse_mode(mode, quadrant, sub))
    throw_input_error("attitude", "mode", "a Table 1.2 label I.1 ... IV.3", "'" + mode + "'");
  return seed_state(quadrant, sub, tau, c);
}

}  // namespace primer::attitude
