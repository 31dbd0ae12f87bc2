#pragma once
// Adaptive integration of x' = f(t, x) by the Runge-Kutta-Fehlberg 7(8) pair of Boost.Odeint, with
// dense output and event location.
//
// Conventions
// - States are fixed-size Eigen column vectors `vec<N>`; the right-hand side is a callable
//   `rhs(double t, const vec<N>& x, vec<N>& dxdt)`.
// - Integration may run forward or backward in time (t1 < t0).
// - Error control is Odeint's default checker: per component
//   |err_i| <= atol + rtol * (|x_i| + |h * dxdt_i|).
// - Dense output: the trajectory keeps each accepted step (t_k, h_k, x_k) and evaluates x(t) inside
//   a step by a partial step of the same 8th-order method from x_k. Odeint's dense-output steppers
//   are the 5th-order Dormand-Prince (4th-order interpolant) and Bulirsch-Stoer; a partial
//   Fehlberg step keeps dense values at the order and accuracy of the steps themselves, which event
//   location to 1e-12 relative in time needs, at the cost of 13 right-hand-side calls per query.
// - Events: scalar functions g(t, x) with a direction (rising: - to +, falling: + to -, or both).
//   A root is bracketed between accepted steps and located by TOMS 748 (Boost.Math) on the dense
//   output to |dt| <= 4 eps max(|t|, 1) + 1e-300. An event whose g is zero at the start time is
//   armed only once g has left zero, so that restarting at a located event does not find it again.
#include <Eigen/Core>
#include <boost/math/tools/toms748_solve.hpp>
// Odeint's core must precede its Eigen adaptor.
#include <boost/numeric/odeint/algebra/vector_space_algebra.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

namespace primer::ode {

template <int N>
using vec = Eigen::Matrix<double, N, 1>;

// Integration settings.
struct options {
  double rtol = 1e-12;  // relative tolerance per step
  double atol = 1e-12;  // absolute tolerance per step
  double initial_step = 0.0;  // first step size; 0 picks one from |x| and |f|
  double max_step = std::numeric_limits<double>::infinity();  // upper bound on |h|
  std::int64_t max_steps = 200000;  // accepted plus rejected steps before giving up
};

enum class direction { rising, falling, both };

// How an integration ended.
enum class status {
  completed,      // reached t1
  event,          // stopped at a located event
  max_steps,      // options::max_steps exhausted
  step_underflow, // the step size fell below the floating-point resolution of t
  non_finite,     // the state or its derivative became NaN or infinite
  too_many_switches,  // a hybrid integration exceeded its switch budget (chattering, Zeno)
  sliding,  // after a switch the new mode's flow leaves it at once: a sliding mode on the switching
            // surface (a singular arc, in terms of the maximum principle)
};

const char* to_string(status s);

// A scalar event function g(t, x) and the crossing direction that triggers it.
template <int N>
struct event {
  std::function<double(double, const vec<N>&)> g;
  direction dir = direction::both;
};

// Result of one integration call.
template <int N>
struct outcome {
  ode::status status = status::completed;
  double t = 0.0;    // time reached (t1, or the event time)
  vec<N> x;          // state at t
  int event_index = -1;  // index into the event list when status == event
  std::int64_t accepted_steps = 0;
  std::int64_t rejected_steps = 0;
  std::int64_t rhs_evaluations = 0;
};

namespace detail {
template <int N>
using fehlberg = boost::numeric::odeint::runge_kutta_fehlberg78<
    vec<N>, double, vec<N>, double, boost::numeric::odeint::vector_space_algebra>;

template <int N>
bool finite(const vec<N>& x) {
  return x.allFinite();
}
}  // namespace detail

// Accepted steps of an integration, evaluable at any time in [t_begin, t_end] (either order).
template <int N>
class dense_trajectory {
 public:
  struct step {
    double t;  // start of the step
    double h;  // signed step size
    vec<N> x;  // state at t
  };

  dense_trajectory() = default;
  explicit dense_trajectory(std::function<void(double, const vec<N>&, vec<N>&)> rhs)
      : m_rhs(std::move(rhs)) {}

  [[nodiscard]] bool empty() const { return m_steps.empty(); }
  [[nodiscard]] double t_begin() const { return m_steps.front().t; }
  [[nodiscard]] double t_end() const { return m_t_end; }
  [[nodiscard]] const vec<N>& x_end() const { return m_x_end; }
  [[nodiscard]] const std::vector<step>& steps() const { return m_steps; }

  // The state at time t (clamped to the trajectory's span).
  [[nodiscard]] vec<N> state(double t) const {
    if (m_steps.empty()) throw std::logic_error("dense_trajectory::state on an empty trajectory");
    const bool forward = m_t_end >= t_begin();
    const double t_lo = forward ? t_begin() : m_t_end;
    const double t_hi = forward ? m_t_end : t_begin();
    t = std::clamp(t, t_lo, t_hi);
    if (t == m_t_end) return m_x_end;
    // Last step whose start is not beyond t in the direction of integration.
    auto it = std::upper_bound(m_steps.begin(), m_steps.end(), t, [forward](double tt, const step& s) {
      return forward ? tt < s.t : tt > s.t;
    });
    if (it != m_steps.begin()) --it;
    return partial_step(*it, t - it->t);
  }

  // Internal, used by integrate(): records steps.
  void push(double t, double h, const vec<N>& x) { m_steps.push_back({t, h, x}); }
  void finish(double t, const vec<N>& x) {
    m_t_end = t;
    m_x_end = x;
  }
  void clear() { m_steps.clear(); }
  [[nodiscard]] vec<N> partial_step(const step& s, double dt) const {
    if (dt == 0.0) return s.x;
    vec<N> out;
    detail::fehlberg<N> stepper;
    auto sys = [this](const vec<N>& x, vec<N>& dx, double t) { m_rhs(t, x, dx); };
    stepper.do_step(sys, s.x, s.t, out, dt);
    return out;
  }

 private:
  std::function<void(double, const vec<N>&, vec<N>&)> m_rhs;
  std::vector<step> m_steps;
  double m_t_end = 0.0;
  vec<N> m_x_end;
};

// Integrates x' = rhs(t, x) from (t0, x0) towards t1, stopping at t1 or at the first event of
// `events` that triggers. When `trajectory` is given it receives every accepted step (and is
// cleared first).
template <int N, class Rhs>
outcome<N> integrate(Rhs&& rhs, double t0, const vec<N>& x0, double t1, const options& opt,
                     std::span<const event<N>> events = {},
                     dense_trajectory<N>* trajectory = nullptr) {
  namespace odeint = boost::numeric::odeint;
  outcome<N> res;
  res.t = t0;
  res.x = x0;
  std::int64_t evals = 0;
  auto counted = [&rhs, &evals](double t, const vec<N>& x, vec<N>& dx) {
    ++evals;
    rhs(t, x, dx);
  };
  auto sys = [&counted](const vec<N>& x, vec<N>& dx, double t) { counted(t, x, dx); };
  if (trajectory) {
    *trajectory = dense_trajectory<N>(std::function<void(double, const vec<N>&, vec<N>&)>(rhs));
  }
  if (!detail::finite<N>(x0)) {
    res.status = status::non_finite;
    if (trajectory) trajectory->finish(t0, x0);
    return res;
  }
  const double span = t1 - t0;
  if (span == 0.0) {
    if (trajectory) {
      trajectory->push(t0, 0.0, x0);
      trajectory->finish(t0, x0);
    }
    return res;
  }
  const double sgn = span > 0 ? 1.0 : -1.0;

  auto controlled = odeint::make_controlled(opt.atol, opt.rtol, detail::fehlberg<N>());
  detail::fehlberg<N> plain;

  // First step: Hairer-Norsett-Wanner's rough rule h = 0.01 |x| / |f|, bounded by the span.
  double h = opt.initial_step;
  if (h <= 0.0) {
    vec<N> f0;
    counted(t0, x0, f0);
    const double d0 = x0.norm(), d1 = f0.norm();
    h = (d0 > 1e-5 && d1 > 1e-5) ? 0.01 * d0 / d1 : 1e-6;
    h = std::min(h, 0.1 * std::abs(span));
  }
  h = std::min({h, opt.max_step, std::abs(span)}) * sgn;

  // Event bookkeeping: previous value and whether the event is armed.
  const std::size_t ne = events.size();
  std::vector<double> g_prev(ne);
  std::vector<char> armed(ne);
  for (std::size_t k = 0; k < ne; ++k) {
    g_prev[k] = events[k].g(t0, x0);
    armed[k] = g_prev[k] != 0.0;
  }
  auto triggers = [&](std::size_t k, double ga, double gb) {
    if (!armed[k]) return false;
    const bool rising = ga < 0.0 && gb >= 0.0;
    const bool falling = ga > 0.0 && gb <= 0.0;
    switch (events[k].dir) {
      case direction::rising: return rising;
      case direction::falling: return falling;
      case direction::both: return rising || falling;
    }
    return false;
  };

  double t = t0;
  vec<N> x = x0;
  std::int64_t attempts = 0;
  while (sgn * (t1 - t) > 0.0) {
    if (attempts++ >= opt.max_steps) {
      res.status = status::max_steps;
      break;
    }
    // Do not step past t1; a step that would leave a sliver below resolution goes all the way.
    double remaining = t1 - t;
    if (std::abs(h) >= std::abs(remaining) ||
        std::abs(remaining - h) <= 8 * std::numeric_limits<double>::epsilon() * std::abs(t1))
      h = remaining;
    const double t_start = t;
    const vec<N> x_start = x;
    double t_new = t;
    vec<N> x_new = x;
    double h_try = h;
    const auto r = controlled.try_step(sys, x_new, t_new, h_try);
    if (r == odeint::fail) {
      ++res.rejected_steps;
      if (std::abs(h_try) <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
        res.status = status::step_underflow;
        break;
      }
      h = h_try;
      continue;
    }
    if (!detail::finite<N>(x_new)) {
      res.status = status::non_finite;
      break;
    }
    ++res.accepted_steps;
    const double h_taken = t_new - t_start;
    if (t_new != t1 && std::abs(t1 - t_new) < 1e-14 * std::max(1.0, std::abs(t1))) t_new = t1;
    h = std::min(std::abs(h_try), opt.max_step) * sgn;

    // Events: find the earliest trigger in this step.
    int first = -1;
    double dt_first = h_taken;
    vec<N> x_first = x_new;
    std::vector<double> g_new(ne);
    for (std::size_t k = 0; k < ne; ++k) {
      g_new[k] = events[k].g(t_new, x_new);
      if (!triggers(k, g_prev[k], g_new[k])) continue;
      auto gk = [&](double dt) {
        vec<N> xx;
        plain.do_step(sys, x_start, t_start, xx, dt);
        return events[k].g(t_start + dt, xx);
      };
      // Bracket in elapsed time dt in [0, h_taken] (or [h_taken, 0] backward).
      double a = 0.0, b = h_taken, ga = g_prev[k], gb = g_new[k];
      if (a > b) {
        std::swap(a, b);
        std::swap(ga, gb);
      }
      double dt_root;
      if (gb == 0.0 && sgn > 0) {
        dt_root = b;
      } else if (ga == 0.0 && sgn < 0) {
        dt_root = a;
      } else {
        const double scale = std::max(std::abs(t_start) + std::abs(h_taken), 1.0);
        auto tol = [scale](double lo, double hi) {
          return std::abs(hi - lo) <= 4 * std::numeric_limits<double>::epsilon() * scale;
        };
        std::uintmax_t iters = 100;
        const auto br = boost::math::tools::toms748_solve(gk, a, b, ga, gb, tol, iters);
        // Take the end of the bracket that lies after the crossing in the direction of motion.
        dt_root = sgn > 0 ? br.second : br.first;
      }
      if (first < 0 || sgn * (dt_root - dt_first) < 0.0) {
        first = static_cast<int>(k);
        dt_first = dt_root;
      }
    }
    if (first >= 0) {
      // The state is the one the root finder saw at the chosen end of its bracket.
      plain.do_step(sys, x_start, t_start, x_first, dt_first);
      if (trajectory) trajectory->push(t_start, dt_first, x_start);
      t = t_start + dt_first;
      x = x_first;
      res.status = status::event;
      res.event_index = first;
      break;
    }
    if (trajectory) trajectory->push(t_start, t_new - t_start, x_start);
    for (std::size_t k = 0; k < ne; ++k) {
      if (!armed[k] && g_new[k] != 0.0) armed[k] = 1;
      g_prev[k] = g_new[k];
    }
    t = t_new;
    x = x_new;
  }
  res.t = t;
  res.x = x;
  res.rhs_evaluations = evals;
  if (trajectory) {
    if (trajectory->empty()) trajectory->push(t0, 0.0, x0);
    trajectory->finish(t, x);
  }
  return res;
}

}  // namespace primer::ode
