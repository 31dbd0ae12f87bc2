#pragma once
// Checks of a smooth function of the state and costate between the step points of a dense
// trajectory (ode/integrator.hpp), for the maximum condition of an extremal: a switching function
// that crosses its threshold and comes back within one step (a short burn or coast missed) is
// invisible to a check at the step points.
//
// min_between_steps: over each step the state and costate z are modelled by the cubic Hermite
// interpolant of z and dz/dt at the step's ends, whose error is z^(4)(xi) s^2 (1 - s)^2 h^4 / 24
// (s in [0, 1]): largest at the midpoint, where one partial RKF78 step gives the exact z and so the
// error e = |z_model - z| of that step. f is evaluated exactly at the step points and midpoints,
// and on the model at s = k/8 and, around each local minimum of those samples, at the model's
// minimum (Brent): a minimum can be sharp (Bryson-Ho's Hbar_1 is about 40 in its second derivative
// where the primer nearly vanishes, t_f = 1, and 8 samples per step then miss it by 2e-6). The
// model's values enter less 2 |grad f| e (f Lipschitz in z: a primer-magnitude term has unit
// gradient even where the primer nearly vanishes, which is why z, not f, is interpolated). Cost:
// one partial step per step (7 per step for eight exact samples). Moved here from
// thrust/max_radius.cpp (Bryson-Ho's fast path) to serve the orbit transfer's dense check too.
//
// dense_max_condition_violation: the maximum condition of an extremal_system (pmp/extremal.hpp)
// along every segment of a hybrid propagation: on each segment, for each law, f = the signed
// distance of sigma_i inside its piece [sigma_lo, sigma_hi], min(sigma_i - sigma_lo, sigma_hi -
// sigma_i) over the finite ends (a fuel coast: l1 - sigma; a full-thrust arc: sigma - l1; an
// energy arc on the linear piece: both ends); the violation is max(0, -min f). The minimum of a
// min of two smooth functions lies where one of them is a minimum (its kinks are maxima), so the
// Brent search of min_between_steps applies; grad f = +-grad sigma_i, the branch in force.
#include <Eigen/Core>
#include <boost/math/tools/minima.hpp>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "primer/ode/hybrid.hpp"
#include "primer/ode/integrator.hpp"

namespace primer::solve {

// Refinement of min_between_steps where its bound is ambiguous: a piece of a step whose bound
// lies below min(floor, the least exact value found) - tolerance is halved (the halves' models
// from the exact z and dz/dt at the piece's midpoint; their error falls like h^4, 16 times per
// halving), at most `depth` times. Without it (depth 0) the bound is the one-pass bound above.
// The orbit transfer needs it: its switching function touches the threshold at both ends of
// every arc, and where sigma grazes l1 (short burns at high thrust) or the mass rate explodes
// (a nearly spent rocket: z^(4) ~ 1e4, measured) the one-pass margin 2 |grad f| e exceeds f
// itself near the switches (up to 2.5e-3 against exact values >= 0 on the circle 1 -> 6, c = 0.3).
struct dense_refinement {
  int depth = 0;
  double floor = 0.0;
  double tolerance = 1e-11;
};

namespace detail {

// The bound over the piece [sa, sb] (in units of the step st) of a step, z and dz/dt given at
// its ends; updates `exact` (the least exact value found).
template <int N, class F, class Grad, class Rate>
double min_over_piece(const ode::dense_trajectory<N>& tr, const typename ode::dense_trajectory<N>::step& st,
                      double sa, double sb, const Eigen::Matrix<double, N, 1>& z0,
                      const Eigen::Matrix<double, N, 1>& z1, const Eigen::Matrix<double, N, 1>& d0,
                      const Eigen::Matrix<double, N, 1>& d1, double slope0, double slope1, const F& f,
                      const Grad& grad, const Rate& rate, const dense_refinement& refine, int level,
                      double& exact) {
  using vec = Eigen::Matrix<double, N, 1>;
  const double h = (sb - sa) * st.h;
  auto model = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return vec((2 * s3 - 3 * s2 + 1) * z0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * z1 +
               (s3 - s2) * h * d1);
  };
  const double ta = st.t + sa * st.h;
  auto f_model = [&](double s) { return f(ta + s * h, model(s)); };
  const double s_mid = 0.5 * (sa + sb);
  const double t_mid = st.t + s_mid * st.h;
  const vec mid = tr.partial_step(st, s_mid * st.h);
  const double margin = 2.0 * grad(t_mid, mid).norm() * (model(0.5) - mid).norm();
  const double f_mid = f(t_mid, mid);
  double smin = std::min(f(ta, z0), f_mid);
  exact = std::min(exact, smin);
  std::array<double, 9> g{};
  for (int i = 0; i <= 8; ++i) g[i] = f_model(i / 8.0);
  for (int i = 1; i < 8; ++i)
    if (i != 4) smin = std::min(smin, g[i] - margin);
  // A minimum strictly inside [s_(i-1), s_(i+1)]: an interior local minimum of the samples, or
  // an end sample below its neighbour with f still falling into the piece (rising out of it).
  const double th = st.h > 0 ? 1.0 : -1.0;  // slopes are per unit t; s runs with t
  for (int i = 0; i <= 8; ++i) {
    const bool interior = i > 0 && i < 8 && g[i] <= g[i - 1] && g[i] <= g[i + 1];
    const bool at_start = i == 0 && g[0] <= g[1] && th * slope0 < 0.0;
    const bool at_end = i == 8 && g[8] <= g[7] && th * slope1 > 0.0;
    if (!interior && !at_start && !at_end) continue;
    const auto found =
        boost::math::tools::brent_find_minima(f_model, std::max(i - 1, 0) / 8.0, std::min(i + 1, 8) / 8.0, 24);
    smin = std::min(smin, found.second - margin);
  }
  if (level >= refine.depth || !(smin < std::min(refine.floor, exact) - refine.tolerance)) return smin;
  const vec d_mid = rate(t_mid, mid);
  const double slope_mid = grad(t_mid, mid).dot(d_mid);
  const double left = min_over_piece<N>(tr, st, sa, s_mid, z0, mid, d0, d_mid, slope0, slope_mid, f, grad, rate,
                                        refine, level + 1, exact);
  const double right = min_over_piece<N>(tr, st, s_mid, sb, mid, z1, d_mid, d1, slope_mid, slope1, f, grad, rate,
                                         refine, level + 1, exact);
  return std::min({left, right, f_mid});
}

}  // namespace detail

// A lower bound of min f(t, z(t)) over the trajectory, sharp to the model error (above). f(t, z)
// -> double, grad(t, z) -> dz-shaped gradient of f in z, rate(t, z) -> dz/dt; z_end is the
// state at the trajectory's end (its last step point).
template <int N, class F, class Grad, class Rate>
double min_between_steps(const ode::dense_trajectory<N>& tr, const Eigen::Matrix<double, N, 1>& z_end,
                         const F& f, const Grad& grad, const Rate& rate, const dense_refinement& refine = {}) {
  using vec = Eigen::Matrix<double, N, 1>;
  const auto& steps = tr.steps();
  const double t_end = tr.t_end();
  if (steps.empty()) return f(t_end, z_end);
  double smin = f(t_end, z_end);
  double exact = smin;
  vec d0 = rate(steps.front().t, steps.front().x);
  double slope0 = grad(steps.front().t, steps.front().x).dot(d0);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto& st = steps[k];
    const bool last = k + 1 >= steps.size();
    const vec& z1 = last ? z_end : steps[k + 1].x;
    const double t1 = last ? t_end : steps[k + 1].t;
    const vec d1 = rate(t1, z1);
    const double slope1 = grad(t1, z1).dot(d1);
    smin = std::min(smin, detail::min_over_piece<N>(tr, st, 0.0, 1.0, st.x, z1, d0, d1, slope0, slope1, f, grad,
                                                    rate, refine, 0, exact));
    d0 = d1;
    slope0 = slope1;
  }
  return smin;
}

// max over the segments of `flow` and the laws of System of the distance by which sigma_i lies
// outside the piece of the segment's mode, between the step points as well as at them (above),
// refined where the bound falls below 0 (by default 8 halvings at most, to 1e-11). Segments
// without steps are skipped.
template <class System>
double dense_max_condition_violation(const System& sys, const ode::hybrid_outcome<System::dim>& flow,
                                     const dense_refinement& refine = {8, 0.0, 1e-11}) {
  constexpr int dim = System::dim;
  using vec = Eigen::Matrix<double, dim, 1>;
  using ad = Eigen::AutoDiffScalar<vec>;
  constexpr double inf = std::numeric_limits<double>::infinity();
  double violation = 0.0;
  for (const auto& seg : flow.segments) {
    if (seg.trajectory.empty()) continue;
    for (int i = 0; i < System::law_count; ++i) {
      const auto& pc = sys.law(i).at(System::piece(seg.mode, i));
      const bool lo = std::isfinite(pc.sigma_lo), hi = std::isfinite(pc.sigma_hi);
      if (!lo && !hi) continue;
      auto inside = [&](double t, const vec& z) {
        const double s = sys.switching(t, z)(i);
        return std::min(lo ? s - pc.sigma_lo : inf, hi ? pc.sigma_hi - s : inf);
      };
      // The gradient of the branch of f in force (its sign sets the slopes at the step ends).
      auto grad = [&](double t, const vec& z) {
        Eigen::Matrix<ad, dim, 1> za;
        for (int k = 0; k < dim; ++k) za(k) = ad(z(k), dim, k);
        const ad s = sys.switching(ad(t), za)(i);
        const bool lower = lo && (!hi || s.value() - pc.sigma_lo <= pc.sigma_hi - s.value());
        return vec(lower ? s.derivatives() : vec(-s.derivatives()));
      };
      auto rate = [&](double t, const vec& z) { return vec(sys.rhs(seg.mode, t, z)); };
      violation = std::max(violation, -min_between_steps<dim>(seg.trajectory, seg.trajectory.x_end(), inside,
                                                              grad, rate, refine));
    }
  }
  return violation;
}

}  // namespace primer::solve
