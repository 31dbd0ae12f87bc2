#include "primer/attitude/wheels_pitch.hpp"

#include <boost/math/tools/roots.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "primer/error.hpp"
#include "primer/pmp/control_law.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// phi1(t) = (1 - e^{-kt}) / k and phi2(t) = (t - phi1(t)) / k: the response of y' = -k y + 1
// from rest, and its integral. Series for small |kt|, where the closed forms cancel.
double phi1(double k, double t) {
  const double s = k * t;
  if (std::abs(s) < 1e-3) return t * (1.0 - s / 2 + s * s / 6 - s * s * s / 24 + s * s * s * s / 120);
  return -std::expm1(-s) / k;
}
double phi2(double k, double t) {
  const double s = k * t;
  if (std::abs(s) < 1e-2)
    return t * t * (0.5 - s / 6 + s * s / 24 - s * s * s / 120 + s * s * s * s / 720 - s * s * s * s * s / 5040);
  return (s + std::expm1(-s)) / (k * k);
}

// State after tau of x5' = x6, x6' = -k x6 + v (v = u3 + k b3): the closed form of eq. (2.5).
Eigen::Vector2d flow_v(double k, double tau, const Eigen::Vector2d& x, double v) {
  return {x(0) + x(1) * phi1(k, tau) + v * phi2(k, tau), x(1) * std::exp(-k * tau) + v * phi1(k, tau)};
}

void check_common(double x5, double x6, double k) {
  require_finite("attitude", "x0[0]", x5);
  require_finite("attitude", "x0[1]", x6);
  require_finite("attitude", "k", k);
  if (!(k > 0.0)) throw_input_error("attitude", "k", "> 0", k);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---- time-optimal ----------------------------------------------------------------------------

// Mode I (u3 = -1 for tau1, +1 for tau2) of (x5, x6) with the body rate b3, |k b3| < 1. The wheel
// speed y = x6 - b3 obeys y' = -k y + u3 from y0 = x6 - b3 (0 when the wheel starts at rest, the
// seed's case b3 = x6) to y(T) = -b3, so the second interval follows from the first:
//     e^{k tau2} = (2 - (1 + k y0) e^{-k tau1}) / (1 + k b3),
// and tau1 is the root of the final angle x5(T)(tau1) = 0 (decreasing in tau1). Returns nothing
// when Mode I does not apply (x5(T) < 0 already at the smallest admissible tau1).
std::optional<std::array<double, 2>> mode_one_intervals(double x5, double x6, double k, double b) {
  const double kb = k * b, ky0 = k * (x6 - b);
  if (!(std::abs(kb) < 1.0)) return std::nullopt;
  auto tau2_of = [&](double t1) {
    return std::max(0.0, std::log((2.0 - (1.0 + ky0) * std::exp(-k * t1)) / (1.0 + kb)) / k);
  };
  auto final_angle = [&](double t1) {
    const Eigen::Vector2d x1 = flow_v(k, t1, {x5, x6}, -1.0 + kb);
    return flow_v(k, tau2_of(t1), x1, 1.0 + kb)(0);
  };
  // tau2 >= 0 needs (1 + k y0) e^{-k tau1} <= 1 - k b3.
  const double lo = 1.0 + ky0 > 0.0 ? std::max(0.0, std::log((1.0 + ky0) / (1.0 - kb)) / k) : 0.0;
  const double f_lo = final_angle(lo);
  if (f_lo < 0.0) return std::nullopt;
  if (f_lo == 0.0) return std::array<double, 2>{lo, tau2_of(lo)};
  double hi = lo + std::max(1.0 / k, std::sqrt(std::abs(x5)));
  for (int grow = 0; grow < 200 && final_angle(hi) > 0.0; ++grow) hi = lo + 2.0 * (hi - lo);
  boost::uintmax_t it = 200;
  const auto r = boost::math::tools::toms748_solve(final_angle, lo, hi, f_lo, final_angle(hi),
                                                   boost::math::tools::eps_tolerance<double>(52), it);
  const double t1 = 0.5 * (r.first + r.second);
  return std::array<double, 2>{t1, tau2_of(t1)};
}

struct time_intervals {
  double sign = 1.0;  // +1: Mode I (-1 then +1); -1: Mode II
  double tau1 = 0.0, tau2 = 0.0;
};

// The time-optimal intervals of the general-x6 relation; nothing when the origin is unreachable.
std::optional<time_intervals> time_optimal_intervals(double x5, double x6, double k, double b) {
  if (!(std::abs(k * b) < 1.0)) return std::nullopt;
  if (auto one = mode_one_intervals(x5, x6, k, b)) return time_intervals{1.0, (*one)[0], (*one)[1]};
  // Mode II of (x5, x6, b3) is Mode I of (-x5, -x6, -b3).
  if (auto two = mode_one_intervals(-x5, -x6, k, -b)) return time_intervals{-1.0, (*two)[0], (*two)[1]};
  return std::nullopt;
}

// Eqs. (2.16)-(2.17) (x6 = 0).
time_intervals seed_zero_rate_intervals(double x5, double k) {
  const double a = k * k * std::abs(x5);
  const double L = std::log(1.0 + std::sqrt(-std::expm1(-a)));  // eq. (2.16)
  return {x5 >= 0.0 ? 1.0 : -1.0, (a + L) / k, L / k};
}

void push_segment(std::vector<wheels_segment>& segs, double start, double duration, int kind,
                  const Eigen::Vector2d& x, double p6) {
  if (!(duration > 0.0)) return;
  segs.push_back({start, duration, kind, x(0), x(1), p6});
}

wheels_pitch_solution rest_solution(double k) {
  wheels_pitch_solution s;
  s.k = k;
  s.summary.status = solve::status::optimal;
  s.summary.reason = "already at rest: no control";
  s.mode = "rest";
  return s;
}

// Builds the bang-bang solution from its intervals and certifies it with p6 = P6 e^{k tau} +
// p5 / k (eq. 2.14): p6(tau1) = 0 at the switch, H(T) = 0, sgn p6 = u3 on every arc.
void fill_time_solution(wheels_pitch_solution& s, double x5, double x6, double k, double b,
                        const time_intervals& iv) {
  const double sg = iv.sign;
  s.k = k;
  s.b3 = b;
  s.x0 = {x5, x6};
  s.mode = sg > 0 ? "I" : "II";
  const std::array<double, 2> tau{iv.tau1, iv.tau2};
  const std::array<double, 2> u{-sg, sg};
  Eigen::Vector2d x = s.x0;
  double t = 0.0;
  s.segments.clear();
  s.switch_times.clear();
  s.energy = 0.0;
  for (int j = 0; j < 2; ++j) {
    if (j == 1 && tau[0] > 0.0 && tau[1] > 0.0) s.switch_times.push_back(t);
    push_segment(s.segments, t, tau[j], static_cast<int>(u[j]), x, 0.0);
    // Energy of eq. (2.21) on a saturated arc: int (1 - k u y) with y = x6 - b3.
    const double y0 = x(1) - b;
    s.energy += tau[j] - k * u[j] * (y0 * phi1(k, tau[j]) + u[j] * phi2(k, tau[j]));
    x = flow_v(k, tau[j], x, u[j] + k * b);
    t += tau[j];
  }
  s.settling_time = t;
  s.terminal_miss = x.norm();
  const double u_last = s.segments.empty() ? sg : static_cast<double>(s.segments.back().kind);
  double P6 = 0.0, p5 = 0.0;
  const double end_rate = k * b + u_last;  // x6' at the origin; H(T) = p6(T) end_rate - 1 = 0
  if (s.segments.size() == 2) {
    P6 = 1.0 / (end_rate * (std::exp(k * t) - std::exp(k * iv.tau1)));
    p5 = -k * P6 * std::exp(k * iv.tau1);
  } else {
    p5 = k / end_rate;  // p6 = p5 / k constant, of the sign of the single arc's control
  }
  s.p5 = p5;
  s.p6_0 = P6 + p5 / k;
  auto p6 = [&](double tt) { return P6 * std::exp(k * tt) + p5 / k; };
  for (auto& seg : s.segments) seg.p6 = p6(seg.start);
  auto H = [&](double tt, const Eigen::Vector2d& xx, double uu) {
    return p5 * xx(1) + p6(tt) * (-k * xx(1) + k * b + uu) - 1.0;
  };
  const double h0 = s.segments.empty() ? 0.0 : H(0.0, s.x0, s.segments.front().kind);
  double drift = 0.0, violation = 0.0;
  for (const auto& seg : s.segments) {
    constexpr int samples = 16;
    for (int i = 0; i <= samples; ++i) {
      const double dt = seg.duration * i / samples;
      const Eigen::Vector2d xx = flow_v(k, dt, {seg.x5, seg.x6}, seg.kind + k * b);
      drift = std::max(drift, std::abs(H(seg.start + dt, xx, seg.kind) - h0));
      violation = std::max(violation, std::max(0.0, -seg.kind * p6(seg.start + dt)));
    }
  }
  s.summary.residual_norm = s.terminal_miss;
  s.summary.hamiltonian_drift = drift;
  s.summary.max_condition_violation = violation;
  s.summary.switching_residual = s.switch_times.empty() ? 0.0 : std::abs(p6(s.switch_times.front()));
  s.cost = s.settling_time;
}

// ---- energy: the extremal of the seed's gauge (eqs. 2.23-2.26) in closed form ----------------

// One step of the extremal: state (x5, x6), p6 at the start of a segment of the given kind, to
// its end (at most `limit`), returning the duration actually run. The kind changes where q6 =
// (p6 + k y) / 2 reaches the boundary of the segment's piece.
struct extremal_point {
  double x5, x6, p6;
};

struct energy_extremal {
  double k, b, p5;

  [[nodiscard]] double q6(const extremal_point& z) const { return 0.5 * (z.p6 + k * (z.x6 - b)); }

  // The point after s on a segment of the given kind, in closed form.
  [[nodiscard]] extremal_point advance(const extremal_point& z, int kind, double s) const {
    const double y0 = z.x6 - b;
    if (kind != 0) {
      const double sg = kind;
      const double y = y0 * std::exp(-k * s) + sg * phi1(k, s);
      const double x5 = z.x5 + b * s + y0 * phi1(k, s) + sg * phi2(k, s);
      // p6' = k p6 - (p5 + k u3): p6 = e^{ks} p6_0 - (p5 + k u3) (e^{ks} - 1) / k.
      const double p6 = std::exp(k * s) * z.p6 - (p5 + k * sg) * std::expm1(k * s) / k;
      return {x5, y + b, p6};
    }
    // Unsaturated: y'' = -p5 / 2, u3 = q6 = y' + k y, p6 = 2 y' + k y.
    const double d0 = q6(z) - k * y0;
    const double y = y0 + d0 * s - 0.25 * p5 * s * s;
    const double dy = d0 - 0.5 * p5 * s;
    const double x5 = z.x5 + b * s + y0 * s + 0.5 * d0 * s * s - p5 * s * s * s / 12.0;
    return {x5, y + b, 2.0 * dy + k * y};
  }

  [[nodiscard]] double control(const extremal_point& z, int kind) const {
    return kind != 0 ? double(kind) : q6(z);
  }

  // Energy of eq. (2.21) over s: int u3 (u3 - k y) = int u3 y' (y' = u3 - k y).
  [[nodiscard]] double energy(const extremal_point& z, int kind, double s) const {
    const double y0 = z.x6 - b;
    if (kind != 0) return s - k * kind * (y0 * phi1(k, s) + kind * phi2(k, s));
    // Unsaturated: int (y' + k y) y' = int y'^2 + k (y(s)^2 - y0^2) / 2.
    const double d0 = q6(z) - k * y0;
    const double y1 = advance(z, 0, s).x6 - b;
    return d0 * d0 * s - 0.5 * d0 * p5 * s * s + p5 * p5 * s * s * s / 12.0 + 0.5 * k * (y1 * y1 - y0 * y0);
  }

  // The first s in (0, limit] at which the segment ends (q6 leaves the piece), or +inf.
  [[nodiscard]] double exit_time(const extremal_point& z, int kind, double limit) const {
    double best = inf;
    auto consider = [&](double s) {
      if (s > 0.0 && s <= limit && s < best) best = s;
    };
    // Real roots of a s^2 + b s + c = 0, with the root at 0 removed when c is (within rounding) 0.
    auto roots = [&](double a, double bq, double c, double scale) {
      if (std::abs(c) <= 1e-14 * scale) {
        if (a != 0.0) consider(-bq / a);
        return;
      }
      if (a == 0.0) {
        if (bq != 0.0) consider(-c / bq);
        return;
      }
      const double disc = bq * bq - 4 * a * c;
      if (disc < 0.0) return;
      const double qq = -0.5 * (bq + std::copysign(std::sqrt(disc), bq));
      if (qq != 0.0) {
        consider(qq / a);
        consider(c / qq);
      }
    };
    if (kind == 0) {
      // u3(s) = u0 + (k d0 - p5 / 2) s - (k p5 / 4) s^2 reaching +-1.
      const double y0 = z.x6 - b, u0 = q6(z), d0 = u0 - k * y0;
      const double a = -0.25 * k * p5, bq = k * d0 - 0.5 * p5;
      for (double level : {-1.0, 1.0}) roots(a, bq, u0 - level, 1.0);
      return best;
    }
    // Saturated at sg: q6 = sg again where A E^2 + (p5 / k) E + B = 0, E = e^{ks} > 1, with
    // A = p6_0 - (p5 + k sg) / k and B = k y0 - sg.
    const double sg = kind, y0 = z.x6 - b;
    const double A = z.p6 - (p5 + k * sg) / k, B = k * y0 - sg;
    const double scale = std::abs(A) + std::abs(p5 / k) + std::abs(B);
    double E_best = inf;
    auto consider_E = [&](double E) {
      if (E > 1.0 && E < E_best) E_best = E;
    };
    if (std::abs(A + p5 / k + B) <= 1e-13 * scale) {
      if (A != 0.0) consider_E(B / A);  // (E - 1)(A E - B) = 0
    } else if (A == 0.0) {
      if (p5 != 0.0) consider_E(-B * k / p5);
    } else {
      const double bq = p5 / k, disc = bq * bq - 4 * A * B;
      if (disc >= 0.0) {
        const double qq = -0.5 * (bq + std::copysign(std::sqrt(disc), bq));
        if (qq != 0.0) {
          consider_E(qq / A);
          consider_E(B / qq);
        }
      }
    }
    if (std::isfinite(E_best)) consider(std::log(E_best) / k);
    return best;
  }

  // The kind at tau = 0: on a boundary, the side q6 moves to over a short step.
  [[nodiscard]] int initial_kind(const extremal_point& z, double T) const {
    const double q = q6(z);
    if (q > 1.0) return 1;
    if (q < -1.0) return -1;
    if (std::abs(q) < 1.0) return 0;
    const int sat = q > 0 ? 1 : -1;
    const double h = 1e-9 * T;
    return std::abs(q6(advance(z, sat, h))) >= 1.0 ? sat : 0;
  }
};

struct extremal_run {
  bool ok = false;
  Eigen::Vector2d xf = Eigen::Vector2d::Zero();
  double energy = 0.0;
  double p6f = 0.0;
  std::vector<wheels_segment> segments;
};

extremal_run run_extremal(const energy_extremal& ex, const Eigen::Vector2d& x0, double p6_0, double T,
                          bool keep, double t0 = 0.0) {
  extremal_run r;
  extremal_point z{x0(0), x0(1), p6_0};
  int kind = ex.initial_kind(z, T);
  double t = 0.0;
  for (int count = 0; count < 16; ++count) {
    const double rest = T - t;
    const double s = std::min(rest, ex.exit_time(z, kind, rest));
    if (keep) r.segments.push_back({t0 + t, s, kind, z.x5, z.x6, z.p6});
    r.energy += ex.energy(z, kind, s);
    z = ex.advance(z, kind, s);
    t += s;
    if (s >= rest) {
      r.ok = true;
      r.xf = {z.x5, z.x6};
      r.p6f = z.p6;
      return r;
    }
    // Crossing out of the unsaturated piece goes to the saturation it reached; out of a
    // saturation, back to the unsaturated piece.
    kind = kind == 0 ? (ex.q6(z) > 0 ? 1 : -1) : 0;
  }
  return r;  // more pieces than an extremal of this problem has: reject the costate
}

// The extremal over a given pattern of segment kinds and durations (no event search): for
// costates known from a mode's switching relations, where locating the exits from the costate
// alone is ill-conditioned (near the time-optimal limit the exit times move by O(1 / tau2) per
// unit of costate).
extremal_run run_pattern(const energy_extremal& ex, const Eigen::Vector2d& x0, double p6_0,
                         const std::vector<std::pair<int, double>>& pattern) {
  extremal_run r;
  extremal_point z{x0(0), x0(1), p6_0};
  double t = 0.0;
  for (const auto& [kind, s] : pattern) {
    if (!(s > 0.0)) continue;
    r.segments.push_back({t, s, kind, z.x5, z.x6, z.p6});
    r.energy += ex.energy(z, kind, s);
    z = ex.advance(z, kind, s);
    t += s;
  }
  r.ok = true;
  r.xf = {z.x5, z.x6};
  return r;
}

// The non-saturating solution (eqs. 2.27-2.29, general b3 and wheel speed y0 = x6 - b3):
// x6 = x6^0 + d0 tau - (p5 / 4) tau^2 with x6(T) = 0 and x5(T) = 0 (b3 drops out of both).
std::array<double, 2> unsaturated_costate(double x5, double x6, double b, double k, double T) {
  // x6 + d0 T - p5 T^2 / 4 = 0,   x5 + x6 T + d0 T^2 / 2 - p5 T^3 / 12 = 0.
  Eigen::Matrix2d M;
  M << T, -T * T / 4, T * T / 2, -T * T * T / 12;
  const Eigen::Vector2d sol = M.partialPivLu().solve(Eigen::Vector2d(-x6, -x5 - x6 * T));
  return {sol(1), 2.0 * sol(0) + k * (x6 - b)};  // p5, p6(0) = 2 y'(0) + k y0
}

std::string pattern_label(const std::vector<wheels_segment>& segs) {
  std::string out;
  for (std::size_t j = 0; j < segs.size(); ++j) {
    if (j > 0 && segs[j].kind == segs[j - 1].kind) continue;
    if (!out.empty()) out += ",";
    out += segs[j].kind == 0 ? "q" : (segs[j].kind > 0 ? "+1" : "-1");
  }
  return out;
}

// Tables 2.1 and 2.2.
std::string energy_mode_label(const std::vector<wheels_segment>& segs) {
  const std::string p = pattern_label(segs);
  if (p == "q") return "unsaturated";
  if (p == "-1,q,+1") return "I.2";
  if (p == "+1,q,-1") return "II.2";
  if (p == "q,-1,q") return "I.1";
  if (p == "q,+1,q") return "II.1";
  return p;
}

// Fills the figures and evidence of an energy solution from its costate (p5, p6(0)): segments,
// switch times, energy, terminal miss, the maximum condition, H drift (seed gauge) and the
// switching residual (|q6| - 1 at the saturation junctions).
bool fill_energy_solution(wheels_pitch_solution& s, double x5, double x6, double b, double T, double k, double p5,
                          double p6_0, const extremal_run* given = nullptr) {
  const energy_extremal ex{k, b, p5};
  const auto run = given ? *given : run_extremal(ex, {x5, x6}, p6_0, T, true);
  if (!run.ok) return false;
  s.k = k;
  s.b3 = b;
  s.x0 = {x5, x6};
  s.p5 = p5;
  s.p6_0 = p6_0;
  s.segments = run.segments;
  s.settling_time = T;
  s.energy = run.energy;
  s.cost = run.energy;
  s.terminal_miss = run.xf.norm();
  s.mode = energy_mode_label(s.segments);
  s.switch_times.clear();
  for (std::size_t j = 1; j < s.segments.size(); ++j)
    if (s.segments[j].kind != s.segments[j - 1].kind) s.switch_times.push_back(s.segments[j].start);
  // H = p5 x6 + p6 (u - k y) - u (u - k y) (eq. 2.21 as running cost), maximised by u = sat(q6).
  auto H = [&](const extremal_point& z, double u) {
    const double y = z.x6 - b;
    return p5 * z.x6 + z.p6 * (u - k * y) - u * (u - k * y);
  };
  double h0 = 0.0, drift = 0.0, violation = 0.0, sw = 0.0;
  for (std::size_t j = 0; j < s.segments.size(); ++j) {
    const auto& seg = s.segments[j];
    const extremal_point z0{seg.x5, seg.x6, seg.p6};
    if (j > 0 && seg.kind != s.segments[j - 1].kind) sw = std::max(sw, std::abs(std::abs(ex.q6(z0)) - 1.0));
    constexpr int samples = 16;
    for (int i = 0; i <= samples; ++i) {
      const auto z = ex.advance(z0, seg.kind, seg.duration * i / samples);
      const double u = ex.control(z, seg.kind);
      if (j == 0 && i == 0) h0 = H(z, u);
      drift = std::max(drift, std::abs(H(z, u) - h0));
      // The maximiser of H over [-1, 1] is sat(q6); its distance from u is the violation.
      violation = std::max(violation, std::abs(std::clamp(ex.q6(z), -1.0, 1.0) - u));
    }
  }
  s.summary.residual_norm = s.terminal_miss;
  s.summary.hamiltonian_drift = drift;
  s.summary.max_condition_violation = violation;
  s.summary.switching_residual = sw;
  return true;
}

// ---- energy, seed form ------------------------------------------------------------------------

// Costate of Mode I.2 (x6 = 0) from tau1, tau2: a = y'(tau1) = -e^{-k tau1}, the unsaturated arc
// y = y1 + a s + c s^2 with u3(tau2) = 1, p5 = -4 c, p6 carried back over the first arc.
std::array<double, 2> mode_i2_costate(double tau1, double tau2, double k) {
  const double a = -std::exp(-k * tau1);
  const double y1 = -phi1(k, tau1);
  const double c = (2.0 - k * a * tau2) / (2.0 * tau2 + k * tau2 * tau2);
  const double p5 = -4.0 * c;
  const double p6_1 = 2.0 * a + k * y1;
  // p6(tau1) = e^{k tau1} p6_0 - (p5 - k) (e^{k tau1} - 1) / k.
  const double p6_0 = std::exp(-k * tau1) * (p6_1 + (p5 - k) * std::expm1(k * tau1) / k);
  return {p5, p6_0};
}

// Mode I.2 (u3 = -1, q6, +1) for any b3 = x6, |k b3| < 1: with the first interval from the
// middle one by the final rate,
//     e^{k tau1} = [(2 - k tau2) + (1 + k b3)(2 + k tau2) e^{k (T - tau2)}] / 4
// (for b3 = 0 this is the second line of eq. 2.33), the final angle is a function of tau2 alone,
// whose root is bracketed on a grid. Returns the costate (p5, p6(0)) in the seed gauge.
struct mode_solution {
  double p5, p6_0, tau1, tau2, tau3;
};

std::optional<mode_solution> mode_i2_general(double x5, double b, double T, double k) {
  auto intervals = [&](double t2, double& t1, double& t3) {
    t1 = std::log(((2.0 - k * t2) + (1.0 + k * b) * (2.0 + k * t2) * std::exp(k * (T - t2))) / 4.0) / k;
    t3 = T - t1 - t2;
    return t1 >= 0.0 && t3 >= 0.0;
  };
  auto final_angle = [&](double t2) {
    double t1, t3;
    intervals(t2, t1, t3);
    const Eigen::Vector2d x1 = flow_v(k, t1, {x5, b}, -1.0 + k * b);
    const double y1 = x1(1) - b, a = -1.0 - k * y1;
    const double c = (2.0 - k * a * t2) / (2.0 * t2 + k * t2 * t2);
    const Eigen::Vector2d x2(x1(0) + (b + y1) * t2 + a * t2 * t2 / 2 + c * t2 * t2 * t2 / 3,
                             b + y1 + a * t2 + c * t2 * t2);
    return flow_v(k, t3, x2, 1.0 + k * b)(0);
  };
  auto solution_between = [&](double lo, double hi, double f_lo, double f_hi) {
    boost::uintmax_t it = 200;
    const auto r = boost::math::tools::toms748_solve(final_angle, lo, hi, f_lo, f_hi,
                                                     boost::math::tools::eps_tolerance<double>(52), it);
    const double root = 0.5 * (r.first + r.second);
    double t1, t3;
    intervals(root, t1, t3);
    const auto c = mode_i2_costate(t1, root, k);
    return mode_solution{c[0], c[1], t1, root, t3};
  };
  constexpr int grid = 256;
  double prev_t = 0.0, prev_f = 0.0;
  bool have_prev = false;
  for (int i = 1; i <= grid; ++i) {
    const double t2 = T * i / grid;
    double t1, t3;
    if (!intervals(t2, t1, t3)) {
      have_prev = false;
      continue;
    }
    const double f = final_angle(t2);
    if (have_prev && std::isfinite(f) && prev_f * f <= 0.0) return solution_between(prev_t, t2, prev_f, f);
    prev_t = t2;
    prev_f = f;
    have_prev = std::isfinite(f);
  }
  // Near the time-optimal limit the root lies below the first grid point: halve towards 0.
  double t2 = T / grid, t1, t3;
  if (!intervals(t2, t1, t3)) return std::nullopt;
  double f_hi = final_angle(t2);
  for (int i = 0; i < 40; ++i, t2 *= 0.5) {
    if (!intervals(0.5 * t2, t1, t3)) return std::nullopt;
    const double f_lo = final_angle(0.5 * t2);
    if (f_lo * f_hi <= 0.0) return solution_between(0.5 * t2, t2, f_lo, f_hi);
    f_hi = f_lo;
  }
  return std::nullopt;
}

// Costate of Mode I.1 (x6 = 0) from tau1, tau2, tau3: y = a1 s + c s^2 on the first arc with
// u3(tau1) = -1, u3 = -1 for tau2, the last arc with the same c ending at y(T) = 0 (both linear in
// a1, c); p5 = -4 c, p6(0) = 2 a1.
std::array<double, 2> mode_i1_costate(double tau1, double tau2, double tau3, double k) {
  // u(tau1) = a1 (1 + k tau1) + c (2 tau1 + k tau1^2) = -1.
  // y_A = a1 tau1 + c tau1^2; y_B = y_A e^{-k tau2} - phi1(tau2); y_B' = -1 - k y_B;
  // y(T) = y_B (1 - k tau3) - tau3 + c tau3^2 = 0.
  const double e = std::exp(-k * tau2), g = 1.0 - k * tau3;
  Eigen::Matrix2d M;
  M << 1.0 + k * tau1, 2.0 * tau1 + k * tau1 * tau1, tau1 * e * g, tau1 * tau1 * e * g + tau3 * tau3;
  const Eigen::Vector2d rhs(-1.0, tau3 + phi1(k, tau2) * g);
  const Eigen::Vector2d ac = M.partialPivLu().solve(rhs);
  return {-4.0 * ac(1), 2.0 * ac(0)};
}

struct shooting_outcome {
  bool converged = false;
  double p5 = 0.0, p6_0 = 0.0;
  int iterations = 0;
  double miss = inf;
  extremal_run run;  // the extremal found, segment by segment
  std::string method;
};

// Damped Newton on f(y) = 0 with a central-difference Jacobian (f is C^1: u3 = sat(q6) is
// continuous in the costate). f returns false where the extremal cannot be formed.
template <class F>
bool newton_fd(const F& f, Eigen::VectorXd& y, Eigen::VectorXd& r, double tol, int max_iterations, int& iterations) {
  if (!f(y, r)) return false;
  for (iterations = 0; iterations < max_iterations; ++iterations) {
    if (r.norm() <= tol) return true;
    Eigen::MatrixXd J(r.size(), y.size());
    for (int j = 0; j < y.size(); ++j) {
      const double h = 1e-7 * (1.0 + std::abs(y(j)));
      Eigen::VectorXd yp = y, ym = y, fp, fm;
      yp(j) += h;
      ym(j) -= h;
      if (!f(yp, fp) || !f(ym, fm)) return false;
      J.col(j) = (fp - fm) / (2 * h);
    }
    const Eigen::VectorXd step = J.colPivHouseholderQr().solve(-r);
    if (!step.allFinite()) return false;
    double lambda = 1.0;
    bool accepted = false;
    for (int bt = 0; bt < 40 && !accepted; ++bt, lambda *= 0.5) {
      Eigen::VectorXd rt;
      const Eigen::VectorXd yt = y + lambda * step;
      if (f(yt, rt) && rt.norm() < r.norm()) {
        y = yt;
        r = rt;
        accepted = true;
      }
    }
    if (!accepted) return r.norm() <= tol;
  }
  return r.norm() <= tol;
}

// Multiple shooting with M equal intervals: unknowns p5, p6(0) and (x5, x6, p6) at the inner
// nodes; residuals the jumps at the nodes and x(T). M = 1 is single shooting on (p5, p6(0)),
// which for large kT suffers from the e^{k tau} growth of p6 on saturated arcs (eq. 2.23); the
// nodes keep every propagation short. The guess is the non-saturating extremal (eq. 2.29).
shooting_outcome shoot_energy(const Eigen::Vector2d& x0, double b, double T, double k, int M,
                              const Eigen::Vector2d& c0, int max_iterations = 60) {
  shooting_outcome out;
  const double h = T / M;
  const int n = 2 + 3 * (M - 1);
  Eigen::VectorXd y(n);
  y.head<2>() = c0;
  {
    const energy_extremal ex{k, b, c0(0)};
    for (int j = 1; j < M; ++j) {
      const auto z = ex.advance({x0(0), x0(1), c0(1)}, 0, j * h);
      y.segment<3>(2 + 3 * (j - 1)) << z.x5, z.x6, z.p6;
    }
  }
  auto node = [&](const Eigen::VectorXd& v, int j, Eigen::Vector2d& x, double& p6) {
    if (j == 0) {
      x = x0;
      p6 = v(1);
    } else {
      x = v.segment<2>(2 + 3 * (j - 1));
      p6 = v(2 + 3 * (j - 1) + 2);
    }
  };
  auto F = [&](const Eigen::VectorXd& v, Eigen::VectorXd& r) {
    r.resize(n);
    const energy_extremal ex{k, b, v(0)};
    for (int j = 0; j < M; ++j) {
      Eigen::Vector2d x;
      double p6;
      node(v, j, x, p6);
      const auto run = run_extremal(ex, x, p6, h, false);
      if (!run.ok || !run.xf.allFinite()) return false;
      if (j + 1 < M) {
        Eigen::Vector2d xn;
        double pn;
        node(v, j + 1, xn, pn);
        r.segment<3>(3 * j) << run.xf - xn, run.p6f - pn;
      } else {
        r.tail<2>() = run.xf;
      }
    }
    return true;
  };
  Eigen::VectorXd r;
  out.converged = newton_fd(F, y, r, 1e-14 * (1.0 + x0.norm()), max_iterations, out.iterations);
  out.miss = r.size() ? r.norm() : inf;
  out.p5 = y(0);
  out.p6_0 = y(1);
  if (!out.converged) return out;
  // The extremal, node by node. Pieces of the same kind either side of a node stay separate,
  // each from its node's state: one piece evaluated across many nodes would carry the costate
  // through the e^{k tau} growth again.
  const energy_extremal ex{k, b, y(0)};
  out.run.ok = true;
  for (int j = 0; j < M; ++j) {
    Eigen::Vector2d x;
    double p6;
    node(y, j, x, p6);
    const auto run = run_extremal(ex, x, p6, h, true, j * h);
    out.run.energy += run.energy;
    out.run.xf = run.xf;
    out.run.segments.insert(out.run.segments.end(), run.segments.begin(), run.segments.end());
  }
  return out;
}

// Shooting on a fixed pattern of segment kinds (saturated and unsaturated alternating), for long
// saturated arcs (large kT), where p6 of eq. (2.23) grows like e^{k tau} and single shooting
// cannot reach x(T) = 0: unknowns p5, p6(0) and the durations but the last; one condition at each
// junction and x(T) = 0. p6 is never carried forward through a saturated arc of duration d: at
// its exit q6 = sg fixes p6_end = 2 sg - k y_end, and the costate equation over the arc,
//     p6_start - e^{-kd} p6_end - (p5 + k sg)(1 - e^{-kd}) / k = 0,
// is imposed in this stable (decaying) form. The guess: the non-saturating extremal (eq. 2.29),
// its pattern and durations from where |u3| > 1.
struct pattern_guess {
  std::vector<int> kinds;
  std::vector<double> starts;  // where each piece begins
  double p5 = 0.0, p6_0 = 0.0;
};

// The pattern of the non-saturating extremal (eq. 2.29): its pieces where |u3| > 1.
pattern_guess unsaturated_pattern_guess(const Eigen::Vector2d& x0, double b, double T, double k) {
  const auto c0 = unsaturated_costate(x0(0), x0(1), b, k, T);
  std::vector<int> kinds;
  std::vector<double> starts;  // where each piece of the guess begins
  {
    const energy_extremal ex{k, b, c0[0]};
    const extremal_point z0{x0(0), x0(1), c0[1]};
    constexpr int samples = 2048;
    for (int i = 0; i < samples; ++i) {
      const double t = T * (i + 0.5) / samples;
      const double u = ex.q6(ex.advance(z0, 0, t));
      const int kind = u > 1.0 ? 1 : (u < -1.0 ? -1 : 0);
      if (kinds.empty() || kind != kinds.back()) {
        if (!kinds.empty() && kind != 0 && kinds.back() != 0) {  // -1 -> +1 directly: insert a free piece
          kinds.push_back(0);
          starts.push_back(T * i / samples);
        }
        kinds.push_back(kind);
        starts.push_back(T * i / samples);
      }
    }
  }
  return {kinds, starts, c0[0], c0[1]};
}

shooting_outcome shoot_pattern(const Eigen::Vector2d& x0, double b, double T, double k, const pattern_guess& g,
                               int& iterations) {
  shooting_outcome out;
  out.method = "pattern shooting on (p5, p6(0), durations) with the saturated arcs' costate in decaying form";
  const std::vector<int>& kinds = g.kinds;
  const int n = static_cast<int>(kinds.size());
  if (n < 2) return out;  // the guess does not saturate: nothing for this method
  Eigen::VectorXd v(n + 1);
  v(0) = g.p5;
  v(1) = g.p6_0;
  for (int j = 0; j + 1 < n; ++j) v(2 + j) = g.starts[j + 1] - g.starts[j];
  // The extremal for the unknowns v; segments split so that k * duration <= 1 on saturated arcs,
  // each piece starting from the p6 of the stable backward form.
  auto evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* r, extremal_run* run) {
    const double p5 = w(0);
    std::vector<double> d(n);
    double used = 0.0;
    for (int j = 0; j + 1 < n; ++j) {
      d[j] = w(2 + j);
      if (!(d[j] > 0.0)) return false;
      used += d[j];
    }
    d[n - 1] = T - used;
    if (!(d[n - 1] > 0.0)) return false;
    const energy_extremal ex{k, b, p5};
    extremal_point z{x0(0), x0(1), w(1)};
    if (r) r->resize(n + 1);
    int ri = 0;
    double t = 0.0;
    for (int j = 0; j < n; ++j) {
      const int kind = kinds[j];
      if (kind == 0) {
        if (run) {
          run->segments.push_back({t, d[j], 0, z.x5, z.x6, z.p6});
          run->energy += ex.energy(z, 0, d[j]);
        }
        z = ex.advance(z, 0, d[j]);
        if (j + 1 < n && r) (*r)(ri++) = ex.q6(z) - kinds[j + 1];
      } else {
        const double sg = kind, p6_start = z.p6, fixed = (p5 + k * sg) / k;
        extremal_point end = ex.advance(z, kind, d[j]);
        const double p6_end = j + 1 < n ? 2.0 * sg - k * (end.x6 - b) : nan;
        if (j + 1 < n && r)
          (*r)(ri++) = p6_start - std::exp(-k * d[j]) * p6_end + fixed * std::expm1(-k * d[j]);
        if (run) {
          const int pieces = std::max(1, static_cast<int>(std::ceil(k * d[j])));
          for (int i = 0; i < pieces; ++i) {
            const double s0 = d[j] * i / pieces;
            extremal_point zi = ex.advance(z, kind, s0);
            // p6 at s0: from the exit (stable) except on a final arc, whose exit is free.
            zi.p6 = j + 1 < n ? fixed + (p6_end - fixed) * std::exp(-k * (d[j] - s0))
                              : fixed + (p6_start - fixed) * std::exp(k * s0);
            run->segments.push_back({t + s0, d[j] / pieces, kind, zi.x5, zi.x6, zi.p6});
            run->energy += ex.energy(zi, kind, d[j] / pieces);
          }
        }
        z = end;
        z.p6 = p6_end;
      }
      t += d[j];
    }
    if (r) r->tail<2>() << z.x5, z.x6;
    if (run) {
      run->ok = true;
      run->xf = {z.x5, z.x6};
    }
    return std::isfinite(z.x5) && std::isfinite(z.x6);
  };
  Eigen::VectorXd r;
  out.converged = newton_fd([&](const Eigen::VectorXd& w, Eigen::VectorXd& rr) { return evaluate(w, &rr, nullptr); }, v, r,
                            1e-14 * (1.0 + x0.norm()), 60, iterations);
  out.miss = r.size() ? r.norm() : inf;
  out.p5 = v(0);
  out.p6_0 = v(1);
  out.iterations = iterations;
  if (out.converged) out.converged = evaluate(v, nullptr, &out.run);
  // The pattern was a guess: accept only an extremal that keeps u3 = sat(q6) on every piece.
  const energy_extremal ex{k, b, out.p5};
  for (const auto& seg : out.run.segments) {
    for (int i = 0; i <= 8 && out.converged; ++i) {
      const double q = ex.q6(ex.advance({seg.x5, seg.x6, seg.p6}, seg.kind, seg.duration * i / 8));
      if (seg.kind == 0 ? std::abs(q) > 1.0 + 1e-8 : seg.kind * q < 1.0 - 1e-8) out.converged = false;
    }
  }
  return out;
}

// Single shooting from the non-saturating costate; near the time-optimal limit the Mode I.2 / II.2
// relation (derived for the wheel at rest at the start, b = x6); otherwise multiple shooting.
shooting_outcome solve_energy_costate(const Eigen::Vector2d& x0, double b, double T, double k, int& steps) {
  const auto c = unsaturated_costate(x0(0), x0(1), b, k, T);
  const Eigen::Vector2d guess(c[0], c[1]);
  steps = 0;
  auto direct = shoot_energy(x0, b, T, k, 1, guess);
  direct.method = "shooting on (p5, p6(0)) through the closed-form arcs";
  if (direct.converged) return direct;
  int total = direct.iterations;
  const auto iv = time_optimal_intervals(x0(0), x0(1), k, b);
  const double sg = iv ? iv->sign : 1.0;
  if (const auto m = b == x0(1) ? mode_i2_general(sg * x0(0), sg * x0(1), T, k) : std::nullopt) {
    auto r = shoot_energy(x0, b, T, k, 1, Eigen::Vector2d(sg * m->p5, sg * m->p6_0));
    total += r.iterations;
    r.iterations = total;
    r.method = "shooting on (p5, p6(0)) from the Mode I.2 / II.2 relation";
    if (r.converged) return r;
    // Newton on the costate cannot settle this close to the limit: keep the mode's own solution
    // on its fixed segments.
    shooting_outcome o;
    o.p5 = sg * m->p5;
    o.p6_0 = sg * m->p6_0;
    const std::vector<std::pair<int, double>> pattern{
        {static_cast<int>(-sg), m->tau1}, {0, m->tau2}, {static_cast<int>(sg), m->tau3}};
    o.run = run_pattern(energy_extremal{k, b, o.p5}, x0, o.p6_0, pattern);
    o.miss = o.run.xf.norm();
    o.converged = o.miss <= 1e-12 * (1.0 + x0.norm());
    o.iterations = total;
    o.method = "Mode I.2 / II.2 relation in tau2 (near the time-optimal limit)";
    if (o.converged) return o;
  }
  {
    int it = 0;
    auto r = shoot_pattern(x0, b, T, k, unsaturated_pattern_guess(x0, b, T, k), it);
    total += it;
    r.iterations = total;
    if (r.converged) return r;
  }
  for (int M = std::clamp(static_cast<int>(std::ceil(k * T / 1.5)), 2, 32); M <= 64; M *= 2) {
    auto r = shoot_energy(x0, b, T, k, M, guess);
    ++steps;
    total += r.iterations;
    r.iterations = total;
    r.method = "multiple shooting with " + std::to_string(M) + " intervals on the closed-form arcs";
    if (r.converged) return r;
  }
  direct.iterations = total;
  return direct;
}

wheels_pitch_solution infeasible_energy(double T, double t_min, double k, double x5, double x6,
                                        std::optional<double> b3 = std::nullopt) {
  wheels_pitch_solution s;
  s.k = k;
  s.b3 = b3.value_or(x6);
  s.x0 = {x5, x6};
  s.min_settling_time = t_min;
  s.settling_time = T;
  s.summary.status = solve::status::infeasible;
  if (std::isinf(t_min) && b3)
    s.summary.reason = "the origin is unreachable with the body rate b3 = " + format_number(*b3) +
                       ": the back-EMF limits it to |b3| < 1/k = " + format_number(1.0 / k);
  else if (std::isinf(t_min))
    s.summary.reason = "the origin is unreachable from x6 = " + format_number(x6) +
                       ": the back-EMF limits the rate change to |x6| < 1/k = " + format_number(1.0 / k);
  else
    s.summary.reason = "'T' = " + format_number(T) + " is below the minimum settling time " +
                       format_number(t_min) + " for this x0 (eq. 2.17); any T >= " +
                       format_number(t_min) + " is feasible";
  s.summary.residual_norm = s.summary.hamiltonian_drift = s.summary.max_condition_violation = nan;
  return s;
}

}  // namespace

// ---- arcs.hpp model ---------------------------------------------------------------------------

Eigen::Vector2d wheels_pitch_arcs::rate(const Eigen::Vector2d& x, const Eigen::Matrix<double, 1, 1>& v) const {
  return {x(1), -k * x(1) + v(0)};
}
Eigen::Vector2d wheels_pitch_arcs::flow(double tau, const Eigen::Vector2d& x,
                                        const Eigen::Matrix<double, 1, 1>& v) const {
  return flow_v(k, tau, x, v(0));
}

// ---- solution evaluators ----------------------------------------------------------------------

namespace {
const wheels_segment* segment_at(const std::vector<wheels_segment>& segs, double tau) {
  if (segs.empty()) return nullptr;
  for (const auto& s : segs)
    if (tau < s.start + s.duration) return &s;
  return &segs.back();
}
}  // namespace

double wheels_pitch_solution::control(double tau) const {
  const auto* seg = segment_at(segments, tau);
  if (!seg) return -k * b3;  // at rest: the voltage that cancels the back-EMF (zero motor torque)
  if (seg->kind != 0) return seg->kind;
  const energy_extremal ex{k, b3, p5};
  return ex.control(ex.advance({seg->x5, seg->x6, seg->p6}, 0, tau - seg->start), 0);
}

Eigen::Vector2d wheels_pitch_solution::state(double tau) const {
  const auto* seg = segment_at(segments, tau);
  if (!seg) return x0;
  const double s = std::clamp(tau - seg->start, 0.0, seg->duration);
  if (seg->kind != 0) return flow_v(k, s, {seg->x5, seg->x6}, seg->kind + k * b3);
  const auto z = energy_extremal{k, b3, p5}.advance({seg->x5, seg->x6, seg->p6}, 0, s);
  return {z.x5, z.x6};
}

// ---- time-optimal -----------------------------------------------------------------------------

double wheels_pitch_min_settling_time(double x5, double x6, double k, std::optional<double> b3) {
  check_common(x5, x6, k);
  if (b3) require_finite("attitude", "b3", *b3);
  if (x5 == 0.0 && x6 == 0.0) return 0.0;
  const auto iv = time_optimal_intervals(x5, x6, k, b3.value_or(x6));
  return iv ? iv->tau1 + iv->tau2 : inf;
}

Eigen::Vector2d seed_time_optimal_initial_state(double tau1, double tau2, double k) {
  // Eq. (2.15) as printed.
  const double alpha = std::exp(k * (tau1 + tau2)) - 2.0 * std::exp(k * tau1) + 1.0;
  const double g = k * (1.0 - tau1 + tau2);
  const double x5 = (alpha * (g + k * k * (tau1 * tau1 - 2 * tau1 * tau2 - tau2 * tau2) / 2) +
                     k * k * (1.0 - tau1 + tau2) * (tau1 - tau2)) /
                    (k * k * (g - alpha));
  const double x6 = alpha / (alpha - g);
  return {x5, x6};
}

wheels_pitch_solution wheels_pitch_time_optimal(double x5, double x6, double k, wheels_model model,
                                                std::optional<double> b3) {
  const auto start = std::chrono::steady_clock::now();
  check_common(x5, x6, k);
  if (b3) require_finite("attitude", "b3", *b3);
  if (model == wheels_model::seed && b3 && *b3 != x6)
    throw_input_error("attitude", "b3", "equal to x6 for the seed model (section 2.3a starts the wheel at rest)", *b3);
  if (x5 == 0.0 && x6 == 0.0) return rest_solution(k);
  wheels_pitch_solution s;
  const double b = b3.value_or(x6);
  const auto closed = time_optimal_intervals(x5, x6, k, b);
  if (!closed) {
    s = infeasible_energy(0.0, inf, k, x5, x6, b3);
    s.summary.wall_time = seconds_since(start);
    return s;
  }
  time_intervals iv = *closed;
  if (model == wheels_model::seed && x6 == 0.0) {
    iv = seed_zero_rate_intervals(x5, k);  // eqs. (2.16)-(2.17)
    s.summary.reason = "seed closed form, eqs. (2.16)-(2.17)";
  } else if (model == wheels_model::seed) {
    s.summary.reason = "general-x6 form of eq. (2.15) (derived; the printed form holds for x6 = 0)";
  } else {
    // Newton on the two durations (solve/arcs.hpp) with the exact flow, from the closed form.
    const wheels_pitch_arcs arcs{k};
    std::vector<solve::dmat<1>> v(2);
    v[0](0) = -iv.sign + k * b;
    v[1](0) = iv.sign + k * b;
    const auto r = solve::solve_durations(arcs, Eigen::Vector2d(x5, x6), v, {iv.tau1, iv.tau2});
    s.summary.iterations = r.iterations;
    if (r.converged) {
      iv.tau1 = r.durations[0];
      iv.tau2 = r.durations[1];
    }
    s.summary.reason = r.converged ? "exact: switching-time Newton (arcs.hpp) from the closed form"
                                   : "switching-time Newton did not converge; closed form kept";
  }
  fill_time_solution(s, x5, x6, k, b, iv);
  s.min_settling_time = closed->tau1 + closed->tau2;
  s.summary.status = s.terminal_miss <= 1e-10 * (1.0 + std::hypot(x5, x6)) ? solve::status::optimal
                                                                          : solve::status::not_converged;
  s.summary.wall_time = seconds_since(start);
  return s;
}

// ---- energy -----------------------------------------------------------------------------------

double wheels_pitch_max_initial_angle(double T, double k) {
  // Eq. (2.32): (2 / k^2) log cosh(kT / 2), the inverse of eq. (2.17); log cosh by a stable form.
  const double h = 0.5 * k * T;
  const double log_cosh = h + std::log1p(std::exp(-2.0 * h)) - std::log(2.0);
  return 2.0 / (k * k) * log_cosh;
}

double wheels_pitch_unsaturated_limit(double T, double k) {
  if (k * T <= 2.0) return T * T / 6.0;  // eq. (2.30), first line
  return 2.0 / (3.0 * k * k) * (k * T) / (1.0 + 4.0 / (k * k * T * T));
}

double wheels_pitch_mode_boundary(double T, double k) {
  return (3.0 * k * T - 5.0 + std::exp(2.0 - k * T)) / (3.0 * k * k);
}

Eigen::Vector2d seed_mode_i2_initial_angle(double tau2, double T, double k) {
  // Eq. (2.33) as printed.
  const double tau3 = -std::log(0.25 * ((2.0 + k * tau2) + (2.0 - k * tau2) * std::exp(k * (tau2 - T)))) / k;
  const double kt2 = k * tau2;
  const double x5 = (std::exp(k * tau3) * (kt2 * kt2 + 4 * kt2 + 6 - 2 * std::exp(k * (tau2 - T)) * (kt2 - 3)) +
                     2 * k * (3 * T - 4 * tau2 - 6 * tau3) - 12) /
                    (6 * k * k);
  return {x5, tau3};
}

double seed_mode_i2_energy(double tau2, double tau3, double T, double k) {
  // Eq. (2.34) as printed.
  const double e = std::exp(k * (tau2 - T));
  return std::exp(k * tau3) / (12 * k) * (k * tau2 * (e + 1) * (e + 1) * std::exp(k * tau3) - 12 * e + 12);
}

Eigen::Vector2d seed_mode_i1_initial_angle(double tau2, double T, double k) {
  // Eq. (2.35) as printed.
  const double tau3 = (k * (T - tau2) + 2.0) / (2.0 * k);
  const double kt3 = k * tau3, e = std::exp(k * tau2);
  const double x5 = (e * (kt3 * kt3 * kt3 - 4) + kt3 * kt3 * kt3 - 12 * kt3 + 20) /
                        (3 * k * k * ((kt3 - 2) * (kt3 - 2) + kt3 * kt3 * e)) +
                    (T - tau3) / k;
  return {x5, tau3};
}

double seed_mode_i1_energy(double tau2, double tau3, double, double k) {
  // Eq. (2.36) as printed (the OCR's "e^{k tau3} - 1 [...]" read as (e^{k tau3} - 1) [...]).
  const double kt3 = k * tau3, e = std::exp(k * tau2);
  const double den = 3 * k * (kt3 * kt3 * e + (kt3 - 2) * (kt3 - 2));
  return 4.0 / den *
         (std::expm1(k * tau3) * ((kt3 - 3) * (e * e - 1) + 2 * (e - 1) * (e - 1) - 4) +
          (e + 1) * (e + 1) * (kt3 * kt3 * kt3 + (kt3 - 2) * (kt3 - 2) * (kt3 - 2)));
}

double derived_mode_i1_energy(double tau2, double tau3, double k) {
  const double q = k * tau3, e = std::exp(k * tau2), D = e * q * q + (q - 2) * (q - 2);
  const double P = e * e * (q * q + q + 1) + 2 * e * (q * q - 2 * q - 2) + q * q - 5 * q + 7;
  return 8 * (q - 1) * P / (3 * k * D * D);
}

wheels_pitch_solution wheels_pitch_energy_optimal(double x5, double x6, double T, double k, wheels_model model,
                                                  std::optional<double> b3) {
  const auto start = std::chrono::steady_clock::now();
  check_common(x5, x6, k);
  require_finite("attitude", "T", T);
  if (!(T > 0.0)) throw_input_error("attitude", "T", "> 0", T);
  if (b3) require_finite("attitude", "b3", *b3);
  if (model == wheels_model::seed && x6 != 0.0)
    throw_input_error("attitude", "x0[1]",
                      "0 for the seed's minimum-energy relations (section 2.4 assumes b3 = x6 = 0; use the exact model)",
                      x6);
  if (model == wheels_model::seed && b3 && *b3 != x6)
    throw_input_error("attitude", "b3", "equal to x6 for the seed model (section 2.4a starts the wheel at rest)", *b3);
  const double b = b3.value_or(x6);
  const double t_min = wheels_pitch_min_settling_time(x5, x6, k, b3);
  const double slack = 1e-12 * std::max(1.0, t_min);
  if (!(T >= t_min - slack)) {
    auto s = infeasible_energy(T, t_min, k, x5, x6, b3);
    s.summary.wall_time = seconds_since(start);
    return s;
  }
  wheels_pitch_solution s;
  if (x5 == 0.0 && x6 == 0.0) {
    s = rest_solution(k);
    s.b3 = b;  // control(): u3 = -k b3 holds the origin
    s.settling_time = T;
    return s;
  }
  const double tol = 1e-10 * (1.0 + std::hypot(x5, x6));
  if (T <= t_min * (1.0 + 1e-12)) {
    // At the minimum settling time the only admissible control is the time-optimal one.
    s = wheels_pitch_time_optimal(x5, x6, k, wheels_model::exact, b3);
    s.settling_time = T;
    s.cost = s.energy;
    s.summary.reason = "T equals the minimum settling time: the time-optimal control is the only one";
    s.min_settling_time = t_min;
    s.summary.wall_time = seconds_since(start);
    return s;
  }
  auto finish = [&](wheels_pitch_solution& out) {
    out.min_settling_time = t_min;
    out.summary.wall_time = seconds_since(start);
    return out;
  };
  if (model == wheels_model::seed) {
    const double a = std::abs(x5), sg = x5 >= 0 ? 1.0 : -1.0;
    const double x1 = wheels_pitch_unsaturated_limit(T, k);
    const bool case2 = k * T > 2.0;
    const double x2 = case2 ? wheels_pitch_mode_boundary(T, k) : x1;
    std::array<double, 2> c{};
    std::vector<std::pair<int, double>> pattern{{0, T}};
    double energy = 0.0;
    std::string source;
    if (a <= x1) {
      // Eqs. (2.29): p5 = -24 x5 / T^3, p6(0) = -12 x5 / T^2; eq. (2.31) E3 = 12 x5^2 / T^3.
      c = {-24.0 * x5 / (T * T * T), -12.0 * x5 / (T * T)};
      energy = 12.0 * x5 * x5 / (T * T * T);
      source = "eqs. (2.29)-(2.31)";
    } else {
      // Tables 2.1 / 2.2: the mode from the thresholds, tau2 by a root of the printed relation.
      const bool i1 = case2 && a < x2;
      auto angle = [&](double t2) {
        return (i1 ? seed_mode_i1_initial_angle(t2, T, k) : seed_mode_i2_initial_angle(t2, T, k))(0) - a;
      };
      // Mode I.2: tau2 from T (x5 at the limit x1 or x2) down to 0 (x5max); Mode I.1: tau2 from
      // 0 (x5 = x1) to T - 2/k (x5 = x2).
      // (Mode I.2 meets Mode I.1 at x5 = (x5)2 with tau2 = 2/k, tau3 = 0.)
      const double lo = 1e-12 * T, hi = i1 ? T - 2.0 / k : (case2 ? 2.0 / k : T) * (1 - 1e-12);
      const double flo = angle(lo), fhi = angle(hi);
      if (!(flo * fhi <= 0.0) || !std::isfinite(flo) || !std::isfinite(fhi)) {
        s.k = k;
        s.x0 = {x5, x6};
        s.settling_time = T;
        s.summary.status = solve::status::not_converged;
        s.summary.reason = std::string("the printed eq. ") + (i1 ? "(2.35)" : "(2.33)") +
                           " has no root tau2 in its range for this x5";
        return finish(s);
      }
      boost::uintmax_t it = 200;
      const auto r = boost::math::tools::toms748_solve(angle, lo, hi, flo, fhi,
                                                       boost::math::tools::eps_tolerance<double>(50), it);
      const double t2 = 0.5 * (r.first + r.second);
      const double t3 = (i1 ? seed_mode_i1_initial_angle(t2, T, k) : seed_mode_i2_initial_angle(t2, T, k))(1);
      const double t1 = T - t2 - t3;
      c = i1 ? mode_i1_costate(t1, t2, t3, k) : mode_i2_costate(t1, t2, k);
      c[0] *= sg;
      c[1] *= sg;
      const int s_ = static_cast<int>(sg);
      pattern = i1 ? std::vector<std::pair<int, double>>{{0, t1}, {-s_, t2}, {0, t3}}
                   : std::vector<std::pair<int, double>>{{-s_, t1}, {0, t2}, {s_, t3}};
      // Eq. (2.36) as printed does not reproduce the energy of its own Mode I.1 control (OCR; see
      // docs/drafts/wheels_pitch.md): Mode I.1 uses the energy derived in its place.
      energy = i1 ? derived_mode_i1_energy(t2, t3, k) : seed_mode_i2_energy(t2, t3, T, k);
      source = i1 ? "eq. (2.35), Table 2.2, energy derived in place of the garbled eq. (2.36)"
                  : (case2 ? "eqs. (2.33)-(2.34), Table 2.2" : "eqs. (2.33)-(2.34), Table 2.1");
      s.summary.iterations = static_cast<int>(it);
    }
    const auto run = run_pattern(energy_extremal{k, 0.0, c[0]}, {x5, x6}, c[1], pattern);
    if (!fill_energy_solution(s, x5, x6, b, T, k, c[0], c[1], &run)) {
      s.summary.status = solve::status::error;
      s.summary.reason = "the seed's costate gives no extremal";
      return finish(s);
    }
    s.energy = energy;  // the seed's energy (eq. 2.31, 2.34, or the derived Mode I.1 form)
    s.cost = s.energy;
    s.summary.status = s.terminal_miss <= tol ? solve::status::optimal : solve::status::not_converged;
    s.summary.reason = "seed closed form, " + source +
                       (s.terminal_miss <= tol ? std::string()
                                               : "; its control misses the origin by " + format_number(s.terminal_miss));
    return finish(s);
  }
  int steps = 0;
  const auto r = solve_energy_costate({x5, x6}, b, T, k, steps);
  s.summary.iterations = r.iterations;
  s.summary.continuation_steps = steps;
  if (!r.converged || !fill_energy_solution(s, x5, x6, b, T, k, r.p5, r.p6_0, &r.run)) {
    s.k = k;
    s.x0 = {x5, x6};
    s.settling_time = T;
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "shooting on (p5, p6(0)) stopped with |x(T)| = " + format_number(r.miss) +
                       (T - t_min < 1e-6 * t_min ? " (T is within 1e-6 of the minimum settling time, where the "
                                                    "energy optimum tends to the bang-bang control)"
                                                  : "");
    return finish(s);
  }
  s.summary.status = s.terminal_miss <= tol ? solve::status::optimal : solve::status::not_converged;
  s.summary.reason = "exact: " + r.method;
  return finish(s);
}

// ---- the generic engine -----------------------------------------------------------------------

wheels_pitch_solution wheels_pitch_shooting(bool energy, double x5, double x6, double k, double T) {
  check_common(x5, x6, k);
  if (energy) {
    require_finite("attitude", "T", T);
    if (!(T > 0.0)) throw_input_error("attitude", "T", "> 0", T);
  }
  const double t_min = wheels_pitch_min_settling_time(x5, x6, k);
  if (std::isinf(t_min) || (energy && T < t_min)) return infeasible_energy(T, t_min, k, x5, x6);
  if (x5 == 0.0 && x6 == 0.0) return rest_solution(k);
  const wheels_pitch_axis axis{k, x6, energy};
  solve::boundary_data<2> bc;
  bc.x0 << x5, x6;
  pmp::box_set<1> set;
  solve::optimal_control_options opt;
  opt.time_scale = std::max({std::sqrt(std::abs(x5)), std::abs(x6), 1e-3});
  double w_t;
  if (!energy) {
    set.laws[0] = pmp::scalar_law(-1.0, 1.0, 0.0, 0.0);  // eq. (2.12)
    w_t = 1.0;
    bc.free_final_time = true;
    bc.tf = t_min;
  } else {
    set.laws[0] = pmp::scalar_law(-1.0, 1.0, 0.0, 1.0);  // u3 = sat(p6) in the engine's gauge
    w_t = 0.0;
    bc.tf = T;
  }
  const auto r = solve::solve_optimal_control(axis, set, w_t, solve::fixed_final_state<2>{}, bc, opt);
  wheels_pitch_solution s;
  s.k = k;
  s.b3 = x6;
  s.x0 = {x5, x6};
  s.summary = r.summary;
  s.min_settling_time = t_min;
  if (r.summary.status != solve::status::optimal) return s;
  const Eigen::Vector2d p0 = r.unknowns.head<2>();
  s.settling_time = r.solution.tf;
  for (const auto& sw : r.solution.switches) s.switch_times.push_back(sw.t);
  if (energy) {
    // Seed gauge: p5 = 2 p5_e, p6 = 2 p6_e - k (x6 - b3); E = 2 J_e - k b3^2 / 2.
    const double p5 = 2.0 * p0(0), p6_0 = 2.0 * p0(1);
    const auto sw = s.switch_times;
    const double J = r.solution.cost;
    fill_energy_solution(s, x5, x6, x6, T, k, p5, p6_0);
    s.summary = r.summary;
    s.switch_times = sw;
    s.energy = 2.0 * J - 0.5 * k * x6 * x6;
    s.cost = s.energy;
  } else {
    const auto& segs = r.solution.flow.segments;
    using system = pmp::extremal_system<wheels_pitch_axis, pmp::box_set<1>>;
    const system sys(axis, set, w_t);
    double t = 0.0;
    for (const auto& seg : segs) {
      const auto& tr = seg.trajectory;
      const double mid = 0.5 * (tr.t_begin() + tr.t_end());
      const double u = sys.control(seg.mode, mid, tr.state(mid))(0);
      const Eigen::Vector2d xs = tr.state(tr.t_begin()).head<2>();
      push_segment(s.segments, t, tr.t_end() - tr.t_begin(), u > 0 ? 1 : -1, xs, 0.0);
      t += tr.t_end() - tr.t_begin();
    }
    s.mode = (!s.segments.empty() && s.segments.front().kind < 0) ? "I" : "II";
    s.cost = s.settling_time;
    s.terminal_miss = r.solution.flow.x.head<2>().norm();
  }
  return s;
}

}  // namespace primer::attitude
