#include "primer/attitude/roll_yaw.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <random>

#include "primer/attitude/detail/arc_sequences.hpp"
#include "primer/attitude/detail/fuel_arcs.hpp"
#include "primer/attitude/pitch.hpp"
#include "primer/error.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/lti.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude {

namespace {

using detail::at_rest;
using detail::bang_bang_laws;
using detail::channel_switches;
using detail::compress;
using detail::controls_of;
using detail::durations_of;
using detail::engine_solution;
using detail::exact_from_guess;
using detail::fill_figures;
using detail::parse_mode;
using detail::solve_seed_intervals;

using cplx = std::complex<double>;

// e^s, phi1(s) = (e^s - 1) / s and phi2(s) = (e^s - 1 - s) / s^2 on the imaginary axis s = i theta
// (every use here: the flow of eq. 1.9 is a rotation at the rate c), in real arithmetic from one
// sincos:
//     phi1 = sin(theta) / theta + i (1 - cos theta) / theta,
//     phi2 = (1 - cos theta) / theta^2 + i (theta - sin theta) / theta^2,
// that is phi1 = A1 + i theta A2, phi2 = A2 + i theta A3 with A_m = sum_k (-theta^2)^k / (2k + m)!,
// summed by Horner below |theta| = 1 (10 terms reach double precision), where the closed forms
// cancel. Measured (callgrind, 1024 roll/yaw time-optimal solves): the earlier complex series took
// 61 % of the instructions, std::complex's operator* going through __muldc3.
struct phi_values {
  cplx e, p1, p2;
};
phi_values phi12(double theta) {
  phi_values v;
  const double sn = std::sin(theta), cs = std::cos(theta);
  v.e = cplx(cs, sn);
  if (std::abs(theta) < 1.0) {
    constexpr int terms = 10;
    static constexpr auto inverse_factorial = [] {
      std::array<double, 2 * terms + 4> f{};
      f[0] = 1.0;
      for (int j = 1; j < 2 * terms + 4; ++j) f[j] = f[j - 1] / j;
      return f;
    }();
    const double q = -theta * theta;
    auto series = [&](int m) {
      double acc = inverse_factorial[2 * (terms - 1) + m];
      for (int k = terms - 2; k >= 0; --k) acc = acc * q + inverse_factorial[2 * k + m];
      return acc;
    };
    const double a1 = series(1), a2 = series(2), a3 = series(3);
    v.p1 = cplx(a1, theta * a2);
    v.p2 = cplx(a2, theta * a3);
    return v;
  }
  const double half = std::sin(0.5 * theta), one_minus_cos = 2.0 * half * half;
  v.p1 = cplx(sn / theta, one_minus_cos / theta);
  v.p2 = cplx(one_minus_cos / (theta * theta), (theta - sn) / (theta * theta));
  return v;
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

// The label of the table row that the arc sequence is, or is with some intervals of zero length
// (then every such row, joined by '/'); "" if none.
template <class Modes>
std::string label_in_table(const std::vector<jets_arc>& arcs, const Modes& modes) {
  const auto seq = compress(arcs);
  std::string partial;
  for (const auto& m : modes) {
    const int K = static_cast<int>(m.u.size());
    std::vector<jets_arc> row;
    for (const auto& uu : m.u) row.push_back({1.0, Eigen::Vector2d(uu[0], uu[1])});
    if (static_cast<int>(seq.size()) == K) {
      bool same = true;
      for (int j = 0; j < K; ++j) same = same && seq[j].u == row[j].u;
      if (same) return m.label;
      continue;
    }
    for (int mask = 1; mask < (1 << K); ++mask) {
      std::vector<jets_arc> kept;
      for (int j = 0; j < K; ++j)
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

// Throws primer::input_error naming the field for a non-finite x0, c outside [0, 10] or T <= 0.
void validate(const Eigen::Vector4d& x0, double c, std::optional<double> T = std::nullopt) {
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_in_range("attitude", "c", c, 0.0, 10.0);
  if (!T) return;
  require_finite("attitude", "T", *T);
  if (!(*T > 0.0)) throw_input_error("attitude", "T", "> 0", format_number(*T));
}

// Appendix I.2 for Modes I.1-I.4 (eqs. I.7-I.10), templated for AD in the intervals.
template <class S>
Eigen::Matrix<S, 4, 1> seed_fuel_mode_one(int sub, const std::array<S, 5>& t, double c) {
  const S T = t[0] + t[1] + t[2] + t[3] + t[4];
  const S a = t[0], ab = t[0] + t[1], abc = t[0] + t[1] + t[2], e = T - t[4];
  auto sq = [](const S& v) { return v * v; };
  auto cube = [](const S& v) { return v * v * v; };
  const S T2 = T * T, T3 = T2 * T;
  Eigen::Matrix<S, 4, 1> x;
  switch (sub) {
    case 1:  // eq. (I.7)
      x(0) = 0.5 * (T2 - sq(ab) - sq(abc)) - c / 6 * (T3 - cube(a) - cube(e));
      x(1) = ab - t[3] - t[4] + c / 2 * (T2 - sq(a) - sq(e));
      x(2) = 0.5 * (T2 - sq(a) - sq(e)) + c / 6 * (T3 - cube(ab) - cube(abc));
      x(3) = a - t[4] - c / 2 * (T2 - sq(ab) - sq(abc));
      break;
    case 2:  // eq. (I.8)
      x(0) = 0.5 * (T2 - sq(a) - sq(abc)) - c / 6 * (T3 - cube(ab) - cube(e));
      x(1) = a - t[3] - t[4] + c / 2 * (T2 - sq(ab) - sq(e));
      x(2) = 0.5 * (T2 - sq(ab) - sq(e)) + c / 6 * (T3 - cube(a) - cube(abc));
      x(3) = ab - t[4] - c / 2 * (T2 - sq(a) - sq(abc));
      break;
    case 3:  // eq. (I.9)
      x(0) = 0.5 * (T2 - sq(a) - sq(e)) - c / 6 * (T3 - cube(ab) - cube(abc));
      x(1) = a - t[4] + c / 2 * (T2 - sq(ab) - sq(abc));
      x(2) = 0.5 * (T2 - sq(ab) - sq(abc)) + c / 6 * (T3 - cube(a) - cube(e));
      x(3) = ab - t[3] - t[4] - c / 2 * (T2 - sq(a) - sq(e));
      break;
    default:  // eq. (I.10)
      x(0) = 0.5 * (T2 + sq(a) - sq(e)) - c / 6 * (T3 - cube(ab) - cube(abc));
      x(1) = -a - t[4] + c / 2 * (T2 - sq(ab) - sq(abc));
      x(2) = 0.5 * (T2 - sq(ab) - sq(abc)) + c / 6 * (T3 + cube(a) - cube(e));
      x(3) = ab - t[3] - t[4] - c / 2 * (T2 + sq(a) - sq(e));
      break;
  }
  return x;
}

const std::array<pmp::scalar_law, 2>& on_off = detail::on_off_laws<2>();  // eq. (1.28)

// Grid cells for the extrema of p2, p4 on [0, T]: they are sinusoids of angular frequency c
// (eq. 1.16) (detail::costate_cells).
int costate_cells(const roll_yaw_jets& model, double T) { return detail::costate_cells(model.c, T); }
using detail::costate_cells;  // of an lti_model: from the eigenvalues of A

// The switching function of one axis alone (c = 0, linear in tau: sigma = alpha + beta tau) from
// its fuel-optimal arcs: it equals u_before + u_after (+-1) at each switch of the on-off law.
Eigen::Vector2d axis_switching_line(const pitch_solution& s, double T) {
  // The singular optimum (modes I.s, II.s) holds the costate at the level of its one burn.
  if (s.mode.size() > 2 && s.mode.substr(s.mode.size() - 2) == ".s") {
    for (const auto& a : s.arcs)
      if (a.u != 0.0) return {a.u, 0.0};
  }
  std::vector<std::pair<double, double>> pts;  // (tau, sigma)
  double t = 0.0;
  for (std::size_t j = 0; j + 1 < s.arcs.size(); ++j) {
    t += s.arcs[j].duration;
    const double ua = s.arcs[j].u, ub = s.arcs[j + 1].u;
    if (ua != ub) pts.push_back({t, ua + ub});
  }
  if (pts.size() == 1) {
    // One switch: the other boundary is crossed at an end (its interval has vanished).
    const double ua = s.arcs.front().u, ub = s.arcs.back().u, d = ub > ua ? 1.0 : -1.0;
    if (ua == 0.0) pts.insert(pts.begin(), {0.0, pts[0].second - 2 * d});
    else pts.push_back({T, pts[0].second + 2 * d});
  }
  if (pts.size() < 2) return Eigen::Vector2d(pts.empty() ? 0.0 : pts[0].second, 0.0);
  const double beta = (pts[1].second - pts[0].second) / (pts[1].first - pts[0].first);
  return {pts[0].second - beta * pts[0].first, beta};
}

// Integrals of the rate v over [0, T] along piecewise-constant arcs: int v and int tau v.
Eigen::Vector2d rate_moments(double v, const std::vector<control_arc>& arcs) {
  double I0 = 0.0, I1 = 0.0, t0 = 0.0;
  for (const auto& a : arcs) {
    const double d = a.duration, u = a.u;
    I0 += v * d + 0.5 * u * d * d;
    I1 += t0 * v * d + 0.5 * t0 * u * d * d + 0.5 * v * d * d + u * d * d * d / 3.0;
    v += u * d;
    t0 += d;
  }
  return {I0, I1};
}

// The initial costate of the decoupled problem: each axis a pitch fuel problem (eqs. 1.30-1.34,
// general x6), started from the state that, with the other axis' coupling force c x4 (roll) or
// -c x2 (yaw) of the previous pass treated as known, reaches the same end (x_e = x - int tau f,
// v_e = v + int f). At c = 0 this is the exact costate (p2 = p2(0) - p1 tau, p4 = p4(0) - p3 tau).
// An axis that alone cannot settle in T (the coupling can make it possible) takes the costate of
// its own slightly longer manoeuvre.
pitch_solution axis_fuel_guess(double x, double v, double T) {
  const double Tmin = pitch_min_settling_time(x, v);
  return pitch_fuel_optimal(x, v, std::max(T, 1.02 * Tmin));
}

Eigen::Vector4d decoupled_fuel_costate(const Eigen::Vector4d& x0, double c, double T, int passes) {
  std::array<pitch_solution, 2> axis{axis_fuel_guess(x0(0), x0(1), T), axis_fuel_guess(x0(2), x0(3), T)};
  for (int pass = 0; pass < passes; ++pass) {
    const Eigen::Vector2d yaw = rate_moments(x0(3), axis[1].arcs), roll = rate_moments(x0(1), axis[0].arcs);
    const auto r = axis_fuel_guess(x0(0) - c * yaw(1), x0(1) + c * yaw(0), T);
    const auto w = axis_fuel_guess(x0(2) + c * roll(1), x0(3) - c * roll(0), T);
    if (r.summary.status == solve::status::optimal) axis[0] = r;
    if (w.summary.status == solve::status::optimal) axis[1] = w;
  }
  const Eigen::Vector2d l1 = axis_switching_line(axis[0], T), l2 = axis_switching_line(axis[1], T);
  return {-l1(1), l1(0), -l2(1), l2(0)};
}

// A certified fuel_arcs result into a roll/yaw solution: the arcs, p0 and the certificate.
void take_fuel_arcs(const detail::fuel_arcs<4, 2>& f, roll_yaw_solution& out) {
  out.arcs.clear();
  for (std::size_t j = 0; j < f.u.size(); ++j) out.arcs.push_back({f.tau[j], f.u[j]});
  out.costate0 = f.p0;
  out.summary.hamiltonian_drift = f.hamiltonian_drift;
  out.summary.max_condition_violation = f.max_condition_violation;
  out.summary.switching_residual = f.switching_residual;
}

// Newton on p0 from p0 (modified), then the certificate of its arcs (detail::shoot_and_certify:
// a stall just above the target near a tangency has found the switch sequence, and the
// durations are finished by switching-time Newton); out takes the arcs when certified.
// out.summary.residual_norm: the shooting's miss. The terminal miss of the finished arcs is the
// caller's to check (fill_figures).
template <class Model>
bool shoot_fuel(const Model& model, const Eigen::Vector4d& x0, double T, Eigen::Vector4d& p0, roll_yaw_solution& out) {
  detail::fuel_arcs<4, 2> f;
  const bool ok =
      detail::shoot_and_certify(model, x0, T, on_off, p0, costate_cells(model, T), f, &out.summary.residual_norm);
  out.summary.iterations += f.iterations;
  if (ok) take_fuel_arcs(f, out);
  return ok;
}

// The body rates b1 = x2 - c x3, b2 = x4 + c x1 of eq. (2.7): b' = u under eq. (1.9).
Eigen::Vector2d body_rates(const Eigen::Vector4d& x, double c) { return {x(1) - c * x(2), x(3) + c * x(0)}; }

// The singular costate: (p2, p4) = (-sgn b1, -sgn b2) stationary, (p1, p3) = (c p4, -c p2).
Eigen::Vector4d singular_costate(const Eigen::Vector4d& x0, double c) {
  const Eigen::Vector2d b = body_rates(x0, c);
  const double s1 = b(0) > 0 ? -1.0 : 1.0, s2 = b(1) > 0 ? -1.0 : 1.0;
  return {c * s2, s1, -c * s1, s2};
}

// The singular fuel optimum: p2 = s1, p4 = s2 throughout (s_i = -sgn b_i), so the costate is
// stationary on the circle of eq. (1.16) (p1 = c s2, p3 = -c s1) and the dual g(p0) = -p0 . x0
// equals the bound |b1| + |b2|. Every one-signed control (u_i in s_i [0, 1]) that reaches the
// origin is then optimal, and these form a convex family, usually infinite.
//
// Which members exist follows from z = x1 + i x3, b = b1 + i b2 (b' = U = u1 + i u2, z' = b - i c z):
// with b(T) = 0, z(T) = e^{-icT} (z0 - int_0^T U(t) k(t) dt), k(t) = (e^{ict} - 1) / (ic) = t phi1(ict).
// A burn of channel i on [a, a + e] contributes (s1 or i s2) (kappa(a + e) - kappa(a)),
// kappa(t) = t^2 phi2(ict) (kappa' = k). Burns of total length d_i = |b_i| per channel empty b, and
// z(T) = 0 is two real equations in the burn times. primer takes the fewest burns that solve them:
// one per channel (two unknowns, the burn starts; enough at c = 0, where the angle moment
// int u t of one burn spans all that any one-signed control reaches), else two per channel (six
// unknowns: starts and the split of d_i; in the short-burn limit a channel's moment lies in
// d_i conv{k(t)}, a circular segment, or the disc once c T >= 2 pi, every point of which is a
// combination of two points of the arc). Gauss-Newton with minimum-norm steps on the exact
// relation, from a few starts (chord_burns builds the two-burn one); the result is then checked by the exact flow of the arcs and the
// maximum-principle certificate with the singular costate.
struct burn_plan {
  Eigen::Vector2d s, d;  // sign and total burn length per channel
  // theta = (a_i1, e_i, a_i2) per channel: burns [a_i1, a_i1 + e_i] and [a_i2, a_i2 + d_i - e_i].
};

cplx kappa(double c, double t) { return t * t * phi12(c * t).p2; }
cplx kernel(double c, double t) { return t * phi12(c * t).p1; }

// The residual z0 - int U k (complex) of the burns theta and its Jacobian (2 x 6, real rows).
cplx burn_residual(double c, const cplx& z0, const burn_plan& plan, const Eigen::Matrix<double, 6, 1>& th,
                   Eigen::Matrix<double, 2, 6>* J) {
  cplx r = z0;
  for (int i = 0; i < 2; ++i) {
    const cplx f = i == 0 ? cplx(plan.s(0), 0.0) : cplx(0.0, plan.s(1));
    const double a1 = th(3 * i), e = th(3 * i + 1), a2 = th(3 * i + 2), e2 = plan.d(i) - e;
    r -= f * (kappa(c, a1 + e) - kappa(c, a1) + kappa(c, a2 + e2) - kappa(c, a2));
    if (!J) continue;
    const std::array<cplx, 3> col = {-f * (kernel(c, a1 + e) - kernel(c, a1)),
                                     -f * (kernel(c, a1 + e) - kernel(c, a2 + e2)),
                                     -f * (kernel(c, a2 + e2) - kernel(c, a2))};
    for (int k = 0; k < 3; ++k) {
      (*J)(0, 3 * i + k) = col[k].real();
      (*J)(1, 3 * i + k) = col[k].imag();
    }
  }
  return r;
}

// Keeps the burns inside [0, T], ordered, with 0 <= e_i <= d_i; `two` false holds e_i = d_i.
void clamp_burns(const burn_plan& plan, double T, bool two, Eigen::Matrix<double, 6, 1>& th) {
  for (int i = 0; i < 2; ++i) {
    const double d = plan.d(i);
    double& a1 = th(3 * i);
    double& e = th(3 * i + 1);
    double& a2 = th(3 * i + 2);
    e = two ? std::clamp(e, 0.0, d) : d;
    a1 = std::clamp(a1, 0.0, T - d);
    a2 = two ? std::clamp(a2, a1 + e, T - (d - e)) : T - 0.0 * a2;
  }
}

// Gauss-Newton (minimum-norm steps, backtracking, projected on the constraints) on the burns.
bool solve_burns(double c, const cplx& z0, const burn_plan& plan, double T, bool two,
                 Eigen::Matrix<double, 6, 1>& th, int& iterations) {
  const double scale = 1.0 + std::abs(z0);
  clamp_burns(plan, T, two, th);
  Eigen::Matrix<double, 2, 6> J;
  cplx r = burn_residual(c, z0, plan, th, &J);
  for (int it = 0; it < 60; ++it, ++iterations) {
    if (std::abs(r) <= 1e-15 * scale) return true;
    if (!two) {  // only the burn starts move
      J.col(1).setZero();
      J.col(2).setZero();
      J.col(4).setZero();
      J.col(5).setZero();
    }
    const Eigen::Matrix<double, 6, 1> step = J.completeOrthogonalDecomposition().solve(Eigen::Vector2d(-r.real(), -r.imag()));
    if (!step.allFinite()) return false;
    bool accepted = false;
    for (double lambda = 1.0; lambda > 1e-6 && !accepted; lambda *= 0.5) {
      Eigen::Matrix<double, 6, 1> trial = th + lambda * step;
      clamp_burns(plan, T, two, trial);
      const cplx rt = burn_residual(c, z0, plan, trial, nullptr);
      if (std::abs(rt) < std::abs(r)) {
        th = trial;
        r = burn_residual(c, z0, plan, th, &J);
        accepted = true;
      }
    }
    if (!accepted) break;
  }
  return std::abs(r) <= 1e-13 * scale;
}

// A start for two burns per channel from the short-burn limit, where a burn of length e at t has
// the moment e k(t) and k(t) runs on the circle |k - i / c| = 1 / c. The normalised moments
// q_i = m_i / d_i (m_i = int v_i k) must satisfy s1 d1 q1 + i s2 d2 q2 = z0 (so q2 = a + b q1) and
// lie in S = conv{k(t), 0 <= t <= T}: the disc cut by the base chord from k(0) = 0 to k(T) (the
// whole disc once c T >= 2 pi). From the q_i nearest (least squares) to kbar = kappa(T) / T, the
// moment of a thrust spread evenly over [0, T], cyclic projections onto the disc and the half
// plane, for q1 and (through the similarity q2 = a + b q1) for q2, each shrunk by a margin, reach
// a point of the intersection when it is not empty. Each q_i is then a point of the chord through
// it parallel to the base chord (for c T >= 2 pi the chord with q_i its midpoint): two burns at
// the chord's ends, their lengths in the ratio that makes q_i. Newton then corrects for the
// finite burn lengths. false when no q_i inside S is found.
bool chord_burns(double c, const cplx& z0, const burn_plan& plan, double T, Eigen::Matrix<double, 6, 1>& th) {
  if (!(c * T > 1e-3)) return false;
  const double R = 1.0 / c;
  const cplx centre(0.0, R), kbar = kappa(c, T) / T, base = kernel(c, T);
  const bool segment = c * T < 2 * M_PI && std::abs(base) > 1e-12 * R;
  // Unit normal of the base chord towards the arc.
  cplx normal = segment ? cplx(0.0, 1.0) * base / std::abs(base) : cplx(0.0, 1.0);
  if ((std::conj(normal) * kernel(c, 0.5 * T)).real() < 0.0) normal = -normal;
  // Keeps the q_i off the boundary, by 1 % of the radius or of the segment's height (sagitta).
  const double margin = 0.01 * std::min(R, R * (1.0 - std::cos(0.5 * std::min(c * T, 2 * M_PI))));
  auto project = [&](cplx q, bool disc) {
    if (disc) {
      const cplx w = q - centre;
      const double rr = R - margin;
      return std::abs(w) > rr ? centre + w * (rr / std::abs(w)) : q;
    }
    const double h = (std::conj(normal) * q).real() - margin;  // distance beyond the shrunk chord
    return segment && h < 0.0 ? q - h * normal : q;
  };
  const cplx alpha1(plan.s(0) * plan.d(0), 0.0), alpha2(0.0, plan.s(1) * plan.d(1));
  if (!(plan.d(0) > 0.0) || !(plan.d(1) > 0.0)) return false;
  const cplx r = z0 - (alpha1 + alpha2) * kbar;
  const cplx b = -alpha1 / alpha2, a = z0 / alpha2;  // q2 = a + b q1
  cplx q1 = kbar + std::conj(alpha1) * r / (std::norm(alpha1) + std::norm(alpha2));
  auto inside = [&](const cplx& q) { return std::abs(project(project(q, true), false) - q) <= 1e-12 * R; };
  for (int k = 0; k < 400 && !(inside(q1) && inside(a + b * q1)); ++k) {
    q1 = project(project(q1, true), false);
    q1 = (project(project(a + b * q1, true), false) - a) / b;
  }
  const std::array<cplx, 2> q = {q1, a + b * q1};
  if (!inside(q[0]) || !inside(q[1])) return false;
  for (int i = 0; i < 2; ++i) {
    const cplx w = q[i] - centre;
    const cplx u = segment ? base / std::abs(base) : cplx(0.0, 1.0) * w / std::abs(w);
    // q + s u on the circle: s^2 + 2 s Re(conj(u) w) + |w|^2 - R^2 = 0.
    const double bq = (std::conj(u) * w).real(), disc = bq * bq - std::norm(w) + R * R;
    if (!(disc > 0.0)) return false;
    const double sm = -bq - std::sqrt(disc), sp = -bq + std::sqrt(disc);
    std::array<double, 2> t{}, e{};
    for (int k = 0; k < 2; ++k) {
      const cplx point = q[i] + (k == 0 ? sm : sp) * u;
      // point - centre = R e^{i (c t - pi / 2)}
      double angle = std::arg((point - centre) * c * cplx(0.0, 1.0));
      if (angle < 0.0) angle += 2 * M_PI;
      t[k] = std::min(angle / c, T);
    }
    e[0] = plan.d(i) * sp / (sp - sm);  // q = (sp P- - sm P+) / (sp - sm)
    e[1] = plan.d(i) - e[0];
    const int first = t[0] <= t[1] ? 0 : 1;
    th(3 * i) = t[first] - 0.5 * e[first];
    th(3 * i + 1) = e[first];
    th(3 * i + 2) = t[1 - first] - 0.5 * e[1 - first];
  }
  return true;
}

bool singular_fuel(const roll_yaw_jets& model, const Eigen::Vector4d& x0, double T, roll_yaw_solution& out) {
  const double c = model.c;
  const Eigen::Vector2d b = body_rates(x0, c);
  burn_plan plan;
  plan.s << (b(0) > 0 ? -1.0 : 1.0), (b(1) > 0 ? -1.0 : 1.0);
  plan.d = b.cwiseAbs();
  if (plan.d(0) > T || plan.d(1) > T) return false;
  const cplx z0(x0(0), x0(2));
  // Starts: one burn per channel at a fraction f of the free time; two burns per channel, the
  // halves at fractions (f1, f2).
  Eigen::Matrix<double, 6, 1> th;
  bool solved = false;
  for (double f : {0.5, 0.1, 0.9, 0.3, 0.7}) {
    for (int i = 0; i < 2; ++i) th.segment<3>(3 * i) << f * (T - plan.d(i)), plan.d(i), T;
    if ((solved = solve_burns(c, z0, plan, T, false, th, out.summary.iterations))) break;
  }
  if (!solved && chord_burns(c, z0, plan, T, th)) solved = solve_burns(c, z0, plan, T, true, th, out.summary.iterations);
  for (double f1 : {0.0, 0.25, 0.5, 0.75}) {
    for (double f2 : {1.0, 0.75, 0.5}) {
      if (solved) break;
      for (int i = 0; i < 2; ++i) {
        const double h = 0.5 * plan.d(i), free = T - plan.d(i);
        th.segment<3>(3 * i) << f1 * free, h, h + f2 * free;
      }
      solved = solve_burns(c, z0, plan, T, true, th, out.summary.iterations);
    }
  }
  // Then fixed pseudo-random starts (positions and splits), the same on every call.
  std::mt19937 rng(1968);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 32 && !solved; ++k) {
    for (int i = 0; i < 2; ++i) {
      const double e = unit(rng) * plan.d(i), free = T - plan.d(i), f1 = unit(rng);
      th.segment<3>(3 * i) << f1 * free, e, e + (f1 + (1.0 - f1) * unit(rng)) * free;
    }
    solved = solve_burns(c, z0, plan, T, true, th, out.summary.iterations);
  }
  if (!solved) return false;
  std::array<std::vector<std::pair<double, double>>, 2> ch;
  for (int i = 0; i < 2; ++i) {
    const double a1 = th(3 * i), e = th(3 * i + 1), a2 = th(3 * i + 2), e2 = plan.d(i) - e;
    ch[i] = {{a1, 0.0}, {e, plan.s(i)}, {a2 - a1 - e, 0.0}, {e2, plan.s(i)}, {T - a2 - e2, 0.0}};
    for (auto& piece : ch[i]) piece.first = std::max(0.0, piece.first);
  }
  const auto arcs = merge(ch);
  const auto u = controls_of(arcs);
  const auto tau = durations_of(arcs);
  const double miss = solve::flow_arcs(model, x0, u, tau).norm();
  const Eigen::Vector4d p0 = singular_costate(x0, c);
  // The certificate of the fuel problem itself, with the singular costate.
  const auto cert = solve::certify_arcs(model, x0, u, tau, on_off, 0.0, false, 24, std::optional<Eigen::Vector4d>(p0));
  if (miss > 1e-12 * (1.0 + x0.norm()) || cert.max_condition_violation > 1e-10 || cert.switching_residual > 1e-10)
    return false;
  out.arcs = arcs;
  out.costate0 = p0;
  out.singular = true;
  out.summary.residual_norm = miss;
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
  const phi_values f = phi12(-c * tau);
  const cplx w = f.e * w0 + U * tau * f.p1;
  const cplx z = z0 + w0 * tau * f.p1 + U * tau * tau * f.p2;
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
  return label_in_table(arcs, time_optimal_modes());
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

namespace {

// The certified time-optimal arcs of a roll/yaw model (jets, or any lti_model<4, 2>): Newton on
// the switching times from `guess`; then every mode of Table 1.2 from equal intervals; then the
// generic engine. false (with s.summary saying why) when none certifies.
template <class Model>
bool certified_time_optimal(const Model& dyn, const Eigen::Vector4d& x0, const std::vector<jets_arc>& guess,
                            roll_yaw_solution& s) {
  bool ok = false;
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
    const auto engine = detail::engine_time_optimal(dyn, x0);
    s.summary.iterations += engine.summary.iterations;
    if (engine.summary.status == solve::status::optimal) ok = exact_from_guess(dyn, x0, engine.arcs, s);
    if (!ok) {
      s.summary.status = solve::status::not_converged;
      s.summary.reason = "no certified time-optimal control found (switching-time Newton on every mode of "
                         "Table 1.2 and the generic engine: " + engine.summary.reason + ")";
      return false;
    }
  }
  return true;
}

}  // namespace

namespace {

// The exact time-optimal solution of a roll/yaw model from a guess, its figures and `reason`.
template <class Model>
roll_yaw_solution exact_time_optimal(const Model& dyn, const Eigen::Vector4d& x0, const std::vector<jets_arc>& guess,
                                     const char* reason) {
  roll_yaw_solution s;
  if (x0.isZero()) return at_rest(s);
  if (!certified_time_optimal(dyn, x0, guess, s)) return s;
  fill_figures(s, dyn, x0);
  s.summary.status = solve::status::optimal;
  s.summary.reason = reason;
  return s;
}

}  // namespace

roll_yaw_solution roll_yaw_time_optimal(const Eigen::Vector4d& x0, double c, roll_yaw_model model) {
  const auto start = std::chrono::steady_clock::now();
  validate(x0, c);
  const roll_yaw_jets dyn{c};
  // Exact: Newton on the switching times from the c = 0 solution; then every mode of Table 1.2
  // from equal intervals; then the generic engine.
  roll_yaw_solution s = exact_time_optimal(dyn, x0, roll_yaw_decoupled_guess(x0),
                                           "exact: switching-time Newton on eq. (1.24), certified by the maximum principle");
  if (model == roll_yaw_model::seed && s.summary.status == solve::status::optimal && s.mode != "rest") {
    // Seed: the first-order relations of Appendix I.1, solved for tau1..tau4 by Newton from the
    // exact intervals, in the exact solution's mode.
    detail::seed_intervals(
        s, dyn, x0, x0,
        [c](int quadrant, int sub, const auto& tau) { return seed_state(quadrant, sub, tau, c); },
        "Appendix I.1, eqs. (I.1)-(I.6)");
  }
  s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

namespace {

// Throws primer::input_error naming the field for a non-finite x0 or model.
void validate(const solve::lti_model<4, 2>& model, const Eigen::Vector4d& x0) {
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  if (!model.a.allFinite() || !model.b.allFinite())
    throw input_error("model", "attitude: the roll/yaw model's A and B must be finite");
}

}  // namespace

roll_yaw_solution roll_yaw_time_optimal(const solve::lti_model<4, 2>& model, const Eigen::Vector4d& x0,
                                        const std::vector<jets_arc>& guess) {
  const auto start = std::chrono::steady_clock::now();
  validate(model, x0);
  roll_yaw_solution s = exact_time_optimal(model, x0, guess.empty() ? roll_yaw_decoupled_guess(x0) : guess,
                                           "exact (general linear model): switching-time Newton on the "
                                           "matrix-exponential flow, certified by the maximum principle");
  s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

roll_yaw_solution roll_yaw_time_optimal_shooting(const Eigen::Vector4d& x0, double c) {
  validate(x0, c);
  return detail::engine_time_optimal(roll_yaw_jets{c}, x0);
}

Eigen::Vector4d seed_time_optimal_initial_state(const std::string& mode, const std::array<double, 4>& tau,
                                                double c) {
  int quadrant = 0, sub = 0;
  if (!parse_mode(mode, quadrant, sub))
    throw_input_error("attitude", "mode", "a Table 1.2 label I.1 ... IV.3", "'" + mode + "'");
  return seed_state(quadrant, sub, tau, c);
}

const std::array<fuel_table_mode, 16>& fuel_optimal_modes() {
  // Table 1.4 of seed 000: (u1, u2) during tau1 .. tau5.
  static const std::array<fuel_table_mode, 16> modes = {{
      {"I.1", {{{-1, -1}, {-1, 0}, {0, 0}, {1, 0}, {1, 1}}}},
      {"I.2", {{{-1, -1}, {0, -1}, {0, 0}, {1, 0}, {1, 1}}}},
      {"I.3", {{{-1, -1}, {0, -1}, {0, 0}, {0, 1}, {1, 1}}}},
      {"I.4", {{{1, -1}, {0, -1}, {0, 0}, {0, 1}, {1, 1}}}},
      {"II.1", {{{1, -1}, {0, -1}, {0, 0}, {0, 1}, {-1, 1}}}},
      {"II.2", {{{1, -1}, {1, 0}, {0, 0}, {0, 1}, {-1, 1}}}},
      {"II.3", {{{1, -1}, {1, 0}, {0, 0}, {-1, 0}, {-1, 1}}}},
      {"II.4", {{{1, 1}, {1, 0}, {0, 0}, {-1, 0}, {-1, 1}}}},
      {"III.1", {{{1, 1}, {1, 0}, {0, 0}, {-1, 0}, {-1, -1}}}},
      {"III.2", {{{1, 1}, {0, 1}, {0, 0}, {-1, 0}, {-1, -1}}}},
      {"III.3", {{{1, 1}, {0, 1}, {0, 0}, {0, -1}, {-1, -1}}}},
      {"III.4", {{{-1, 1}, {0, 1}, {0, 0}, {0, -1}, {-1, -1}}}},
      {"IV.1", {{{-1, 1}, {0, 1}, {0, 0}, {0, -1}, {1, -1}}}},
      {"IV.2", {{{-1, 1}, {-1, 0}, {0, 0}, {0, -1}, {1, -1}}}},
      {"IV.3", {{{-1, 1}, {-1, 0}, {0, 0}, {1, 0}, {1, -1}}}},
      {"IV.4", {{{-1, -1}, {-1, 0}, {0, 0}, {1, 0}, {1, -1}}}},
  }};
  return modes;
}

std::string fuel_optimal_mode_label(const std::vector<jets_arc>& arcs) {
  return label_in_table(arcs, fuel_optimal_modes());
}

namespace {

// The fixed-T fuel problem by the generic engine alone (energy guess, homotopy to L1), x0
// validated by the caller.
template <class Model>
roll_yaw_solution engine_fuel_optimal(const Model& dyn, const Eigen::Vector4d& x0, double T) {
  roll_yaw_solution s;
  s.settling_time = T;
  if (x0.isZero()) return at_rest(s);
  solve::boundary_data<4> bc;
  bc.x0 = x0;
  bc.tf = T;
  bc.free_final_time = false;
  s = engine_solution(dyn, on_off, 0.0, bc, solve::optimal_control_options{}, true);
  s.settling_time = T;
  return s;
}

// The fuel problem's cases before any fuel solve, for a roll/yaw model with its time-optimal
// solution from x0 (time_optimal(), its arcs into *fastest_arcs): at rest, the minimum settling
// time not found, T below it (infeasible), or T at it (the time-optimal control). true when s is
// then the answer.
template <class Model, class TimeOptimal>
bool fuel_settled_by_time_optimal(const Model& dyn, const Eigen::Vector4d& x0, double T,
                                  const TimeOptimal& time_optimal, roll_yaw_solution& s,
                                  std::vector<jets_arc>* fastest_arcs = nullptr) {
  s.settling_time = T;
  if (x0.isZero()) {
    at_rest(s);
    s.arcs = {{T, Eigen::Vector2d::Zero()}};
    return true;
  }
  // Feasibility: T must be at least the minimum settling time.
  const auto fastest = time_optimal();
  s.summary.iterations = fastest.summary.iterations;
  if (fastest.summary.status != solve::status::optimal) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "the minimum settling time could not be found: " + fastest.summary.reason;
    return true;
  }
  s.min_settling_time = fastest.settling_time;
  if (T < fastest.settling_time * (1.0 - 1e-12)) {
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "T = " + format_number(T) + " is below the minimum settling time " +
                       format_number(fastest.settling_time) + " for this x0 (time-optimal mode " + fastest.mode + ")";
    return true;
  }
  if (T <= fastest.settling_time * (1.0 + 1e-9)) {
    // At the minimum time the only admissible control is the time-optimal one.
    const double Tmin = s.min_settling_time;
    s = fastest;
    s.min_settling_time = Tmin;
    fill_figures(s, dyn, x0, true);
    s.settling_time = T;
    s.summary.reason = "T equals the minimum settling time: the fuel-optimal control is the time-optimal one";
    return true;
  }
  if (fastest_arcs) *fastest_arcs = fastest.arcs;
  return false;
}

// The figures of a certified fuel optimum with costate p0 (fill_figures, T, the minimum settling
// time kept, and the duality gap: fuel minus the Lagrange dual at p0).
template <class Model>
void fuel_figures(roll_yaw_solution& s, const Model& dyn, const Eigen::Vector4d& x0, double T,
                  const Eigen::Vector4d& p0) {
  const double Tmin = s.min_settling_time;
  fill_figures(s, dyn, x0, true);
  s.settling_time = T;
  s.min_settling_time = Tmin;
  s.duality_gap = s.fuel - solve::costate_dual(dyn, x0, T, on_off, p0, costate_cells(dyn, T));
}

}  // namespace

roll_yaw_solution roll_yaw_fuel_optimal(const Eigen::Vector4d& x0, double c, double T, roll_yaw_model model) {
  const auto start = std::chrono::steady_clock::now();
  validate(x0, c, T);
  const roll_yaw_jets dyn{c};
  roll_yaw_solution s;
  auto finish = [&]() -> roll_yaw_solution& {
    s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  };
  if (fuel_settled_by_time_optimal(dyn, x0, T, [&] { return roll_yaw_time_optimal(x0, c); }, s)) return finish();

  // Exact: Newton on p0 from the decoupled guess; where that stalls, ascent of the dual from the
  // same guess, then Newton; the singular optimum (first for long manoeuvres); the engine last.
  bool ok = false;
  auto attempt_certified = [&](Eigen::Vector4d& p) { return shoot_fuel(dyn, x0, T, p, s); };
  const Eigen::Vector4d decoupled = decoupled_fuel_costate(x0, c, T, 2);
  Eigen::Vector4d p0;
  const std::string singular_path =
      "singular optimum (p2, p4 constant at +-1, fuel |x2 - c x3| + |x4 + c x1|): the one-signed control with "
      "the fewest burns (one per channel, else two)";
  std::string path = "Newton on p0 from the decoupled c = 0 solution";
  // Long manoeuvres are mostly singular, and the burn construction is cheap (closed form): first.
  const bool long_manoeuvre = c * T > 1.5;
  if (long_manoeuvre && singular_fuel(dyn, x0, T, s)) {
    ok = true;
    p0 = s.costate0;
    path = singular_path;
  }
  if (!ok) {
    p0 = decoupled;
    ok = attempt_certified(p0);
  }
  if (!ok && !long_manoeuvre && singular_fuel(dyn, x0, T, s)) {
    ok = true;
    p0 = s.costate0;
    path = singular_path;
  }
  if (!ok) {
    // Far from the decoupled guess (the coupling turns the costate circle of eq. 1.16 through
    // c T; short burns on long coasts) Newton's model of the dual is poor: BFGS on the dual first.
    p0 = decoupled;
    const auto r = solve::maximise_costate_dual(dyn, x0, T, on_off, p0, 1e-6 * (1.0 + x0.norm()), costate_cells(dyn, T));
    s.summary.iterations += r.iterations;
    ok = attempt_certified(p0);
    path = "ascent of the dual (BFGS) from the decoupled c = 0 solution, then Newton on p0";
  }
  if (!ok) {
    const auto engine = roll_yaw_fuel_optimal_shooting(x0, c, T);
    s.summary.iterations += engine.summary.iterations;
    if (engine.summary.status == solve::status::optimal) {
      p0 = engine.costate0;
      ok = attempt_certified(p0);
    }
    path = "the generic engine, polished by Newton on p0";
    if (!ok) {
      s.summary.status = solve::status::not_converged;
      const double bound = std::abs(x0(1) - c * x0(2)) + std::abs(x0(3) + c * x0(0));
      s.summary.reason = "no certified fuel-optimal control found (Newton on p0 from the decoupled solution, "
                         "one and two burns per channel for a singular optimum, ascent of the dual, and the generic "
                         "engine: " +
                         engine.summary.reason + "); every control needs fuel >= |x2 - c x3| + |x4 + c x1| = " +
                         format_number(bound) + ", the optimum exactly when a one-signed control reaches the origin";
      return finish();
    }
  }
  fuel_figures(s, dyn, x0, T, p0);
  if (s.singular) {
    s.duality_gap = s.fuel + p0.dot(x0);  // no arcs off the dead-zone boundary: g = -p0 . x0
    s.mode = s.mode.empty() ? "singular" : s.mode + " (singular)";
  }
  const int switches = static_cast<int>(s.switch_times[0].size() + s.switch_times[1].size());
  s.summary.status = solve::status::optimal;
  s.summary.reason = "exact: " + path + ", certified by the maximum principle; " + std::to_string(switches) +
                     " switches" + (s.mode.empty() ? " (no Table 1.4 mode)" : "");
  if (model == roll_yaw_model::exact) return finish();

  // Seed: Appendix I.2 in the exact solution's mode, Newton on tau1..tau5 with sum T.
  int quadrant = 0, sub = 0;
  if (s.arcs.size() != 5 || !parse_mode(s.mode, quadrant, sub, 4)) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "Appendix I.2 has relations for the five-interval modes of Table 1.4 only; the exact "
                       "solution here has " + std::to_string(s.arcs.size()) + " intervals" +
                       (s.mode.empty() ? "" : " (mode " + s.mode + ")");
    return finish();
  }
  std::array<double, 5> tau{};
  for (int j = 0; j < 5; ++j) tau[j] = s.arcs[j].duration;
  int it = 0;
  const double res = solve_seed_intervals<5>(
      [&](const auto& t) { return rotate_quadrant(quadrant, seed_fuel_mode_one(sub, t, c)); }, x0, T, tau, it);
  if (res > 1e-12) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "the relations of Appendix I.2 have no non-negative intervals for this x0 in mode " + s.mode;
    return finish();
  }
  for (int j = 0; j < 5; ++j) s.arcs[j].duration = tau[j];
  const std::string exact_mode = s.mode;
  const double Tmin = s.min_settling_time;
  fill_figures(s, dyn, x0, true);
  s.settling_time = T;
  s.min_settling_time = Tmin;
  s.summary = {};
  s.summary.status = solve::status::optimal;
  s.summary.iterations = it;
  s.summary.residual_norm = res;
  s.summary.reason = "seed model: Appendix I.2, eqs. (I.7)-(I.10) with (I.4)-(I.6), first order in c (mode " +
                     exact_mode + " from the exact solution); terminal_miss is the exact-model miss of this control";
  return finish();
}

roll_yaw_solution roll_yaw_fuel_optimal_shooting(const Eigen::Vector4d& x0, double c, double T) {
  validate(x0, c, T);
  return engine_fuel_optimal(roll_yaw_jets{c}, x0, T);
}

roll_yaw_solution roll_yaw_fuel_optimal(const solve::lti_model<4, 2>& model, const Eigen::Vector4d& x0, double T,
                                        const std::vector<jets_arc>& guess, const std::vector<jets_arc>& time_guess) {
  const auto start = std::chrono::steady_clock::now();
  validate(model, x0);
  require_finite("attitude", "T", T);
  if (!(T > 0.0)) throw_input_error("attitude", "T", "> 0", format_number(T));
  roll_yaw_solution s;
  auto finish = [&]() -> roll_yaw_solution& {
    s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  };
  std::vector<jets_arc> fastest;
  if (fuel_settled_by_time_optimal(model, x0, T, [&] { return roll_yaw_time_optimal(model, x0, time_guess); }, s,
                                   &fastest))
    return finish();
  // Exact: from the guess's arcs (the A = B = C fuel optimum, else the time-optimal control of this
  // model): its switch sequence re-timed, Newton on p0, ascent of the dual; the engine last.
  const auto& from = guess.empty() ? fastest : guess;
  const int cells = costate_cells(model, T);
  const double miss_tol = 1e-10 * (1.0 + x0.norm());
  detail::fuel_arcs<4, 2> f;
  bool ok = detail::fuel_from_guess(model, x0, T, on_off, cells, controls_of(from), durations_of(from), f);
  s.summary.iterations += f.iterations;
  std::string path = f.path + (guess.empty() ? " (guess: the time-optimal control)" : "");
  if (!ok) {
    const auto engine = engine_fuel_optimal(model, x0, T);
    s.summary.iterations += engine.summary.iterations;
    if (engine.summary.status == solve::status::optimal) {
      Eigen::Vector4d p = engine.costate0;
      f = {};
      ok = detail::shoot_and_certify(model, x0, T, on_off, p, cells, f) && f.miss <= miss_tol;
      s.summary.iterations += f.iterations;
    }
    path = "the generic engine, polished by Newton on p0";
    if (!ok) {
      s.summary.status = solve::status::not_converged;
      s.summary.reason = "no certified fuel-optimal control of the general linear model found (the guess's switch "
                         "sequence, Newton on p0 and ascent of the dual from its switches, and the generic engine: " +
                         engine.summary.reason + ")";
      return finish();
    }
  }
  take_fuel_arcs(f, s);
  s.summary.residual_norm = f.miss;
  fuel_figures(s, model, x0, T, f.p0);
  const int switches = static_cast<int>(s.switch_times[0].size() + s.switch_times[1].size());
  s.summary.status = solve::status::optimal;
  s.summary.reason = "exact (general linear model): " + path + ", certified by the maximum principle; " +
                     std::to_string(switches) + " switches" + (s.mode.empty() ? " (no Table 1.4 mode)" : "");
  return finish();
}

Eigen::Vector4d seed_fuel_optimal_initial_state(const std::string& mode, const std::array<double, 5>& tau,
                                                double c) {
  int quadrant = 0, sub = 0;
  if (!parse_mode(mode, quadrant, sub, 4))
    throw_input_error("attitude", "mode", "a Table 1.4 label I.1 ... IV.4", "'" + mode + "'");
  return rotate_quadrant(quadrant, seed_fuel_mode_one(sub, tau, c));
}

}  // namespace primer::attitude
