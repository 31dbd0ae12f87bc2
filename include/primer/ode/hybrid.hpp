#pragma once
// Integration of dynamics that switch mode at events (thrust on/off, control saturation), with the
// state-transition matrix carried across each switch by the saltation matrix.
//
// A hybrid system `Sys` provides, for a discrete mode m (an int):
//   static constexpr int dim;                                   // state dimension N
//   template <class S> Eigen::Matrix<S, N, 1> rhs(int m, const S& t, const Eigen::Matrix<S, N, 1>& x) const;
//   int guard_count(int m) const;                               // guards of mode m
//   template <class S> S guard(int m, int j, const S& t, const Eigen::Matrix<S, N, 1>& x) const;
//   int next_mode(int m, int j) const;                          // mode entered when guard j falls
// Mode m holds while all its guards are >= 0; when guard j falls through zero the system enters
// next_mode(m, j). rhs and guard are templated on the scalar so that automatic differentiation
// gives the variational equations and the guard gradients.
//
// Saltation (e.g. Hiskens & Pai, IEEE TCAS-I 47(2), 2000, eq. 12): at a switch at time t_s where
// guard g falls to zero and the right-hand side jumps from f- to f+,
//   Phi+ = (I + (f+ - f-) (dg/dx)^T / (dg/dx . f- + dg/dt)) Phi-.
// The denominator is the rate at which g crosses zero; its magnitude is reported with each switch
// (a value near zero means a grazing, ill-conditioned switch).
//
// Closed-form segments (optional). A system may also provide
//   std::optional<closed_segment<N>> closed_form(int m, double t, const vec<N>& x, double t1,
//                                                bool stm) const;
// the flow of mode m from (t, x) up to the first guard of m that falls through zero, or to t1:
// the end time and state, the guard (-1 when t1 is reached) and, when stm is set, the flow's
// state-transition matrix at that fixed end time (the saltation at the switch is applied here, as
// after an integrated segment). std::nullopt where it has none: the segment is then integrated.
// Segments with keep_trajectory set are always integrated (they need the dense output).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "primer/ode/variational.hpp"

namespace primer::ode {

// One mode switch.
template <int N>
struct mode_switch {
  double t = 0.0;
  int from = 0;
  int to = 0;
  int guard = 0;
  vec<N> x;
  double crossing_rate = 0.0;  // dg/dt along the arriving flow at the switch
};

// The flow of one mode in closed form (see the header).
template <int N>
struct closed_segment {
  double t = 0.0;
  vec<N> x;
  int fired = -1;  // the guard that fell at t; -1: t1 reached
  Eigen::Matrix<double, N, N> stm = Eigen::Matrix<double, N, N>::Identity();
};

// A stretch of constant mode, with its dense output.
template <int N>
struct hybrid_segment {
  int mode = 0;
  dense_trajectory<N> trajectory;
};

struct hybrid_options {
  ode::options ode;         // tolerances and step limits of every segment
  int max_switches = 1000;  // beyond this the integration stops with too_many_switches
  bool stm = false;         // also integrate the state-transition matrix
  bool keep_trajectory = false;  // keep the dense output of each segment (not with stm)
  // When > 0, steps are limited to this fraction of |t1 - t0|. Events are found from the signs of
  // the guards at step ends, so a guard that crosses zero twice within one step goes unseen;
  // smooth (e.g. linear) dynamics otherwise take steps as long as the whole span.
  double max_step_fraction = 0.0;
};

template <int N>
struct hybrid_outcome {
  ode::status status = status::completed;
  double t = 0.0;
  vec<N> x;
  vec<N> xdot;  // right-hand side at (t, x) in the final mode
  Eigen::Matrix<double, N, N> stm = Eigen::Matrix<double, N, N>::Identity();
  int final_mode = 0;
  std::vector<mode_switch<N>> switches;
  std::vector<hybrid_segment<N>> segments;  // filled when keep_trajectory
  std::int64_t accepted_steps = 0;
  std::int64_t rhs_evaluations = 0;
  int closed_form_segments = 0;  // segments taken from the system's closed_form (not integrated)

  // The state at time t from the kept segments (keep_trajectory must have been set).
  [[nodiscard]] vec<N> state(double t) const {
    for (const auto& s : segments) {
      const double a = s.trajectory.t_begin(), b = s.trajectory.t_end();
      if ((t - a) * (t - b) <= 0.0) return s.trajectory.state(t);
    }
    return segments.back().trajectory.state(t);
  }
  // The mode in force at time t (the later one at a switch instant).
  [[nodiscard]] int mode_at(double t) const {
    int m = segments.empty() ? final_mode : segments.front().mode;
    for (const auto& sw : switches)
      if ((this->t >= sw.t) ? t >= sw.t : t <= sw.t) m = sw.to;
    return m;
  }
};

namespace detail {
// The right-hand side of one mode. It holds its own copy of the system, because the dense output
// of a kept segment calls it after propagate() has returned.
template <class Sys>
auto mode_rhs(const Sys& sys, int mode) {
  return [sys, mode](const auto& t, const auto& x) { return sys.rhs(mode, t, x); };
}
}  // namespace detail

// Integrates the hybrid system from (t0, x0) in mode `mode` to t1.
template <class Sys>
hybrid_outcome<Sys::dim> propagate(const Sys& sys, int mode, double t0,
                                   const vec<Sys::dim>& x0, double t1,
                                   const hybrid_options& opt) {
  constexpr int N = Sys::dim;
  constexpr int M = augmented_dim<N>;
  if (opt.stm && opt.keep_trajectory)
    throw std::logic_error("ode::propagate: keep_trajectory is not available with stm");
  hybrid_outcome<N> res;
  hybrid_options local = opt;
  if (opt.max_step_fraction > 0.0 && t1 != t0)
    local.ode.max_step = std::min(opt.ode.max_step, opt.max_step_fraction * std::abs(t1 - t0));
  double t = t0;
  vec<N> x = x0;
  Eigen::Matrix<double, N, N> phi = Eigen::Matrix<double, N, N>::Identity();
  for (;;) {
    const int ng = sys.guard_count(mode);
    const auto f = detail::mode_rhs(sys, mode);
    int fired = -1;
    ode::status st;
    std::optional<closed_segment<N>> closed;
    if constexpr (requires { sys.closed_form(mode, t, x, t1, opt.stm); }) {
      if (!opt.keep_trajectory) closed = sys.closed_form(mode, t, x, t1, opt.stm);
    }
    if (closed) {
      ++res.closed_form_segments;
      t = closed->t;
      x = closed->x;
      if (opt.stm) phi = closed->stm * phi;
      fired = closed->fired;
      st = fired >= 0 ? status::event : status::completed;
    } else if (opt.stm) {
      std::vector<event<M>> events;
      for (int j = 0; j < ng; ++j)
        events.push_back({[&sys, mode, j](double tt, const vec<M>& y) {
                            return sys.guard(mode, j, tt, vec<N>(y.template head<N>()));
                          },
                          direction::falling});
      auto rhs = [&f](double tt, const vec<M>& y, vec<M>& dy) { augmented_rhs<N>(f, tt, y, dy); };
      const auto out = integrate<M>(rhs, t, pack<N>(x, phi), t1, local.ode, events);
      res.accepted_steps += out.accepted_steps;
      res.rhs_evaluations += out.rhs_evaluations;
      st = out.status;
      t = out.t;
      x = out.x.template head<N>();
      phi = unpack_stm<N>(out.x);
      fired = out.event_index;
    } else {
      std::vector<event<N>> events;
      for (int j = 0; j < ng; ++j)
        events.push_back(
            {[&sys, mode, j](double tt, const vec<N>& y) { return sys.guard(mode, j, tt, y); },
             direction::falling});
      auto rhs = [f](double tt, const vec<N>& y, vec<N>& dy) { dy = f(tt, y); };  // kept by the trajectory
      hybrid_segment<N> seg;
      seg.mode = mode;
      const auto out =
          integrate<N>(rhs, t, x, t1, local.ode, events, opt.keep_trajectory ? &seg.trajectory : nullptr);
      if (opt.keep_trajectory) res.segments.push_back(std::move(seg));
      res.accepted_steps += out.accepted_steps;
      res.rhs_evaluations += out.rhs_evaluations;
      st = out.status;
      t = out.t;
      x = out.x;
      fired = out.event_index;
    }
    if (st != status::event) {
      res.status = st;
      break;
    }
    // A guard fell through zero: switch mode, and carry the STM across with the saltation matrix.
    const int to = sys.next_mode(mode, fired);
    mode_switch<N> sw;
    sw.t = t;
    sw.from = mode;
    sw.to = to;
    sw.guard = fired;
    sw.x = x;
    const vec<N> f_minus = f(t, x);
    const vec<N> f_plus = sys.rhs(to, t, x);
    using adt = Eigen::AutoDiffScalar<vec<N + 1>>;
    Eigen::Matrix<adt, N, 1> xa = seed<N + 1, N>(x, 1);
    const adt ga = sys.guard(mode, fired, adt(t, N + 1, 0), xa);
    const vec<N> grad = ga.derivatives().template tail<N>();
    sw.crossing_rate = grad.dot(f_minus) + ga.derivatives()(0);
    if (opt.stm && sw.crossing_rate != 0.0) {
      const Eigen::Matrix<double, 1, N> row = grad.transpose() * phi;
      phi += (f_plus - f_minus) * row / sw.crossing_rate;
    }
    res.switches.push_back(sw);
    // The new mode must be able to hold: a guard of it that is zero here and already falling means
    // the flow is pushed back onto the switching surface from both sides.
    bool slides = false;
    for (int j = 0; j < sys.guard_count(to) && !slides; ++j) {
      const adt gb = sys.guard(to, j, adt(t, N + 1, 0), xa);
      const vec<N> gradb = gb.derivatives().template tail<N>();
      const double scale = 1.0 + gradb.norm() * (1.0 + x.norm());
      const double rate = gradb.dot(f_plus) + gb.derivatives()(0);
      slides = std::abs(gb.value()) <= 1e-10 * scale && rate < -1e-10 * scale * (1.0 + f_plus.norm());
    }
    mode = to;
    if (slides) {
      res.status = status::sliding;
      break;
    }
    if (static_cast<int>(res.switches.size()) > opt.max_switches) {
      res.status = status::too_many_switches;
      break;
    }
  }
  res.t = t;
  res.x = x;
  res.stm = phi;
  res.final_mode = mode;
  res.xdot = sys.rhs(mode, t, x);
  return res;
}

}  // namespace primer::ode
