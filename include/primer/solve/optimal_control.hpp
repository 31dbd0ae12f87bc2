#pragma once
// Optimal control without a user guess: shooting initialised from the linear minimum-energy
// solution and carried to the requested cost by homotopy.
//
// Stages (each a shooting solve on pmp/extremal.hpp, the later ones by continuation):
//   1. Linear guess. Linearise the dynamics about the uncontrolled (drift) trajectory from x0 and
//      solve the minimum-energy problem, cost (1/2) int |u|^2 + w_t T, exactly from the
//      state-transition matrix Phi and the controllability Gramian W (W' = A W + W A^T + B B^T):
//      with the terminal conditions linearised as C dx(tf) = r, nu = (C W C^T)^+ r,
//      p(tf) = C^T nu, p(t0) = Phi^T p(tf), E = r . nu / 2. For a free final time, T minimises
//      w_t T + E(T) (a scan, then Brent's method from Boost.Math).
//   2. Energy, no bounds: the same cost on the nonlinear dynamics, from that guess (exact in one
//      step for linear dynamics).
//   3. Bounds: the control set's bounds scaled by beta from just above the largest control of
//      stage 2 down to 1 (skipped when stage 2 already respects them).
//   4. Cost: l1 and l2 blended from (0, 1) at eps = 1 to the requested weights at eps = 0, which
//      turns the smooth energy-optimal control into the bang-bang or on-off one.
// Stages 2-4 run at a fixed final time, where for linear dynamics every member of the homotopy is
// a convex problem with a unique solution, so the paths have no folds. A time-optimal problem
// (free T, bang-bang) first lengthens T until the unbounded energy solution respects the bounds,
// then follows the energy solutions within the bounds down in T towards the minimum time, where
// they tend to the bang-bang control; after each step it rescales the costate to H = 0 and tries
// the bang-bang problem with T free. If that never converges, the last energy solution, rescaled,
// is exactly a solution of the free-T problem with cost w_t + (k/2)|u|^2, and the cost homotopy
// runs from eps = k to 0 with T free. (A free-T homotopy path in the bounds from far away can
// fold: for the harmonic oscillator the local minimum of T + E(T) it follows vanishes.)
// Other free-T problems (a smooth cost) run stages 1, 2 and 4 on the free-T problem itself.
//
// Not covered: singular arcs (the propagation stops with `sliding`, which the shooting counts as a
// failed evaluation, so the solve ends not_converged). Non-autonomous problems are: the free-T
// condition is H(tf) = 0, and the Hamiltonian-drift check allows for dH/dt = dH/dt|explicit
// (shooting.hpp evaluate()).
#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "primer/error.hpp"
#include "primer/solve/continuation.hpp"
#include "primer/solve/shooting.hpp"

namespace primer::solve {

struct optimal_control_options {
  ode::hybrid_options propagation = [] {
    ode::hybrid_options o;
    o.ode.rtol = 1e-13;
    o.ode.atol = 1e-13;
    o.max_switches = 200;
    o.max_step_fraction = 1.0 / 32;  // switching functions may cross zero twice in a long step
    return o;
  }();
  nonlinear_options nonlinear;
  continuation_options continuation;
  // Free final time: the scan for the linear guess starts at this scale of T.
  double time_scale = 1.0;
};

template <int N2>
struct optimal_control_result {
  solve::summary summary;
  Eigen::VectorXd unknowns;  // [p0; nu; theta; tf] of the final stage
  extremal<N2> solution;
  std::vector<std::string> stages;  // one line per stage: what was solved and how
};

// Bounds scaled by beta, costs blended: eps = 1 gives (l1, l2) = (0, 1), eps = 0 the law's own.
inline pmp::scalar_law blended_law(const pmp::scalar_law& law, double beta, double eps) {
  auto scale = [beta](double b) { return b == 0.0 ? 0.0 : b * beta; };
  return pmp::scalar_law(scale(law.lo()), scale(law.hi()), (1.0 - eps) * law.l1(),
                         eps + (1.0 - eps) * law.l2());
}
template <int M>
pmp::box_set<M> blended_set(const pmp::box_set<M>& s, double beta, double eps) {
  pmp::box_set<M> out;
  for (int i = 0; i < M; ++i) out.laws[i] = blended_law(s.laws[i], beta, eps);
  return out;
}
template <int M>
pmp::ball_set<M> blended_set(const pmp::ball_set<M>& s, double beta, double eps) {
  return {blended_law(s.magnitude, beta, eps)};
}

// Stage 1: the linear minimum-energy guess.
template <int N>
struct linear_guess {
  bool ok = false;
  mat<double, N> p0 = mat<double, N>::Zero();
  double tf = 0.0;
  double energy = 0.0;
};

template <class Problem, class Terminal>
linear_guess<Problem::state_dim> linear_energy_guess(
    const Problem& problem, const Terminal& terminal, const boundary_data<Problem::state_dim>& bc,
    const mat<double, Terminal::parameters>& theta, double time_weight,
    const optimal_control_options& opt) {
  constexpr int n = Problem::state_dim;
  constexpr int q = Terminal::count;
  constexpr int r = Terminal::parameters;
  constexpr int M = n + 2 * n * n;  // [x; vec(Phi); vec(W)]
  using ad = Eigen::AutoDiffScalar<mat<double, n>>;
  auto rhs = [&problem](double t, const mat<double, M>& y, mat<double, M>& dy) {
    const mat<double, n> x = y.template head<n>();
    const auto fa = problem.drift(ad(t), ode::seed<n, n>(x));
    Eigen::Matrix<double, n, n> A;
    for (int i = 0; i < n; ++i) {
      dy(i) = fa(i).value();
      A.row(i) = fa(i).derivatives().transpose();
    }
    const auto B = problem.input(t, x);
    Eigen::Map<const Eigen::Matrix<double, n, n>> phi(y.data() + n), W(y.data() + n + n * n);
    Eigen::Map<Eigen::Matrix<double, n, n>> dphi(dy.data() + n), dW(dy.data() + n + n * n);
    dphi.noalias() = A * phi;
    dW.noalias() = A * W + W * A.transpose() + B * B.transpose();
  };
  mat<double, M> y0 = mat<double, M>::Zero();
  y0.template head<n>() = bc.x0;
  Eigen::Map<Eigen::Matrix<double, n, n>>(y0.data() + n).setIdentity();

  // Energy and costate of the linear problem at final time T, from the integrated [x; Phi; W].
  auto at = [&](double T, const mat<double, M>& y, linear_guess<n>& g) {
    const mat<double, n> x = y.template head<n>();
    Eigen::Map<const Eigen::Matrix<double, n, n>> phi(y.data() + n), W(y.data() + n + n * n);
    using a1 = Eigen::AutoDiffScalar<mat<double, n>>;
    mat<a1, r> th;
    for (int k = 0; k < r; ++k) th(k) = a1(theta(k));
    const mat<a1, q> psi = terminal(a1(T), ode::seed<n, n>(x), th);
    Eigen::Matrix<double, q, n> C;
    mat<double, q> res;
    for (int k = 0; k < q; ++k) {
      res(k) = -psi(k).value();
      C.row(k) = psi(k).derivatives().transpose();
    }
    const Eigen::Matrix<double, q, q> G = C * W * C.transpose();
    const mat<double, q> v = G.completeOrthogonalDecomposition().solve(res);
    g.p0 = phi.transpose() * (C.transpose() * v);
    g.energy = 0.5 * res.dot(v);
    g.tf = T;
    g.ok = g.p0.allFinite() && std::isfinite(g.energy);
  };

  linear_guess<n> g;
  ode::options o = opt.propagation.ode;
  if (!bc.free_final_time) {
    const auto out = ode::integrate<M>(rhs, bc.t0, y0, bc.tf, o);
    if (out.status == ode::status::completed) at(bc.tf, out.x, g);
    return g;
  }
  // Free final time: minimise J(T) = w_t T + E(T) over T, scanning a widening range first.
  double t_max = 8.0 * opt.time_scale;
  for (int widen = 0; widen < 12; ++widen, t_max *= 4.0) {
    ode::dense_trajectory<M> traj;
    const auto out = ode::integrate<M>(rhs, bc.t0, y0, bc.t0 + t_max, o, {}, &traj);
    if (out.status != ode::status::completed) return g;
    auto J = [&](double T) {
      linear_guess<n> gt;
      at(bc.t0 + T, traj.state(bc.t0 + T), gt);
      return gt.ok ? time_weight * T + gt.energy : std::numeric_limits<double>::infinity();
    };
    constexpr int scan = 64;
    int best = -1;
    double best_j = std::numeric_limits<double>::infinity();
    std::vector<double> grid(scan);
    for (int k = 0; k < scan; ++k) {
      grid[k] = t_max * std::pow(1e-4, 1.0 - (k + 1.0) / scan);
      const double j = J(grid[k]);
      if (j < best_j) {
        best_j = j;
        best = k;
      }
    }
    if (best < 0) return g;
    if (best == scan - 1) continue;  // still falling at the end of the range: widen
    const double lo = best > 0 ? grid[best - 1] : 0.5 * grid[0];
    const double hi = grid[best + 1];
    const auto m = boost::math::tools::brent_find_minima(J, lo, hi, 40);
    at(bc.t0 + m.first, traj.state(bc.t0 + m.first), g);
    return g;
  }
  return g;
}

// Calls f(mode, t, z) at 8 points inside every step of an extremal and at its end: a sampling
// fine enough for the extremes of smooth controls between switches.
template <int N2, class F>
void sample_extremal(const extremal<N2>& e, F&& f) {
  constexpr int per_step = 8;
  for (const auto& seg : e.flow.segments) {
    const auto& tr = seg.trajectory;
    for (const auto& st : tr.steps())
      for (int k = 0; k < per_step; ++k) {
        const double dt = st.h * k / per_step;
        f(seg.mode, st.t + dt, tr.partial_step(st, dt));
      }
    f(seg.mode, tr.t_end(), tr.x_end());
  }
}

// The largest control of an extremal relative to the set's bounds (0 when unbounded).
template <class System, int N2>
double bound_ratio(const System& sys, const pmp::box_set<System::m>& bounds, const extremal<N2>& e) {
  double ratio = 0.0;
  sample_extremal(e, [&](int mode, double t, const mat<double, N2>& z) {
    const auto u = sys.control(mode, t, z);
    for (int i = 0; i < System::m; ++i) {
      const auto& law = bounds.laws[i];
      if (u(i) > 0 && std::isfinite(law.hi())) ratio = std::max(ratio, u(i) / law.hi());
      if (u(i) < 0 && std::isfinite(law.lo())) ratio = std::max(ratio, u(i) / law.lo());
    }
  });
  return ratio;
}
template <class System, int N2>
double bound_ratio(const System& sys, const pmp::ball_set<System::m>& bounds, const extremal<N2>& e) {
  double ratio = 0.0;
  if (!std::isfinite(bounds.magnitude.hi())) return 0.0;
  sample_extremal(e, [&](int mode, double t, const mat<double, N2>& z) {
    ratio = std::max(ratio, sys.control(mode, t, z).norm() / bounds.magnitude.hi());
  });
  return ratio;
}

// Solves the optimal-control problem: dynamics `problem`, control set and weights `target`, time
// weight w_t, terminal conditions, boundary data. `theta0` starts the free terminal parameters.
template <class Problem, class Set, class Terminal>
optimal_control_result<2 * Problem::state_dim> solve_optimal_control(
    const Problem& problem, const Set& target, double time_weight, const Terminal& terminal,
    const boundary_data<Problem::state_dim>& bc, const optimal_control_options& opt = {},
    const mat<double, Terminal::parameters>& theta0 = mat<double, Terminal::parameters>::Zero()) {
  constexpr int n = Problem::state_dim;
  using system = pmp::extremal_system<Problem, Set>;
  using shooter = shooting<system, Terminal>;
  const auto start = std::chrono::steady_clock::now();
  optimal_control_result<2 * n> res;
  summary& sum = res.summary;
  auto finish = [&](solve::status st, std::string reason) {
    sum.status = st;
    sum.reason = std::move(reason);
    sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  };
  auto make = [&](double beta, double eps, double tf_guess) {
    boundary_data<n> b = bc;
    if (b.free_final_time) b.tf = tf_guess;
    return shooter(system(problem, blended_set(target, beta, eps), time_weight), terminal, b,
                   opt.propagation);
  };
  auto solve_stage = [&](const shooter& sh, const Eigen::VectorXd& y) {
    auto r = sh.solve(y, opt.nonlinear);
    sum.iterations += r.iterations;
    sum.evaluations += r.evaluations;
    return r;
  };
  const double inf = std::numeric_limits<double>::infinity();
  auto tf_of = [&](const Eigen::VectorXd& y) { return bc.free_final_time ? y(y.size() - 1) : bc.tf; };
  auto make_fixed = [&](double beta, double eps, double T) {
    boundary_data<n> b = bc;
    b.free_final_time = false;
    b.tf = T;
    return shooter(system(problem, blended_set(target, beta, eps), time_weight), terminal, b,
                   opt.propagation);
  };
  std::string failure;

  // Stages 1-2 at a fixed final time T: the energy-optimal solution without bounds and the
  // ratio beta0 of its largest control to the bounds (slightly enlarged), or nothing (with
  // `failure` saying why).
  struct unbounded_energy {
    Eigen::VectorXd y;
    double beta0;
  };
  auto energy_without_bounds = [&](double T) -> std::optional<unbounded_energy> {
    boundary_data<n> b = bc;
    b.free_final_time = false;
    b.tf = T;
    const auto lg = linear_energy_guess(problem, terminal, b, theta0, time_weight, opt);
    if (!lg.ok) {
      failure = "the linear minimum-energy guess failed at T = " + format_number(T);
      return std::nullopt;
    }
    const shooter sh0 = make_fixed(inf, 1.0, T);
    const auto r0 = solve_stage(sh0, sh0.complete_guess(lg.p0, theta0, T));
    if (r0.status != nonlinear_status::converged) {
      failure = std::string("energy stage without bounds at T = ") + format_number(T) + ": " +
                to_string(r0.status);
      return std::nullopt;
    }
    res.stages.push_back("T = " + format_number(T) + ": linear energy guess E = " +
                         format_number(lg.energy) + ", energy without bounds in " +
                         std::to_string(r0.iterations) + " iterations");
    return unbounded_energy{r0.y, 1.05 * bound_ratio(sh0.system(), target, sh0.evaluate(r0.y))};
  };
  // Stage 3: from the unbounded solution to the bounds at the same T.
  auto within_bounds = [&](double T, const unbounded_energy& e) -> std::optional<Eigen::VectorXd> {
    if (e.beta0 <= 1.0) return e.y;
    auto at_beta = [&](double lambda, const Eigen::VectorXd& guess) {
      return solve_stage(make_fixed(std::pow(e.beta0, 1.0 - lambda), 1.0, T), guess);
    };
    // The first point (beta0) is stage 2's solution, the bounds being inactive there.
    const auto c = continue_path(at_beta, 0.0, 1.0, e.y, opt.continuation);
    sum.continuation_steps += c.steps;
    if (!c.success) {
      failure = "bound continuation at T = " + format_number(T) + " stopped at beta = " +
                format_number(std::pow(e.beta0, 1.0 - c.lambda)) +
                " times the bounds: the target may be out of reach within T with these bounds";
      return std::nullopt;
    }
    res.stages.push_back("bounds from " + format_number(e.beta0) + "x to 1x: " +
                         std::to_string(c.steps) + " steps");
    return c.y;
  };

  // Stage 4, the cost homotopy from eps0 down to 0, on a family of shooters make(eps).
  auto cost_homotopy = [&](auto make, const Eigen::VectorXd& y0,
                           double eps0 = 1.0) -> std::optional<Eigen::VectorXd> {
    auto at_eps = [&](double lambda, const Eigen::VectorXd& guess) {
      return solve_stage(make(eps0 * (1.0 - lambda), guess), guess);
    };
    const auto c = continue_path(at_eps, 0.0, 1.0, y0, opt.continuation);
    sum.continuation_steps += c.steps;
    if (!c.success) {
      failure = "cost homotopy stopped at eps = " + format_number(eps0 * (1.0 - c.lambda)) + " (" +
                to_string(c.last.status) + ")";
      return std::nullopt;
    }
    res.stages.push_back("cost homotopy eps " + format_number(eps0) + " -> 0: " +
                         std::to_string(c.steps) + " steps");
    return c.y;
  };

  Eigen::VectorXd y;
  bool time_optimal = time_weight > 0.0;
  const system target_system(problem, target, time_weight);
  for (int i = 0; i < system::law_count; ++i)
    time_optimal = time_optimal && target_system.law(i).l1() == 0.0 && target_system.law(i).l2() == 0.0;
  if (!bc.free_final_time) {
    const auto e = energy_without_bounds(bc.tf);
    if (!e) return finish(status::not_converged, failure);
    const auto ye = within_bounds(bc.tf, *e);
    if (!ye) return finish(status::not_converged, failure);
    const auto yc = cost_homotopy(
        [&](double eps, const Eigen::VectorXd&) { return make_fixed(1.0, eps, bc.tf); }, *ye);
    if (!yc) return finish(status::not_converged, failure);
    y = *yc;
  } else if (time_optimal) {
    // Time-optimal: the fixed-time energy problems within the bounds form one continuous family
    // down to the minimum time T* (convex for linear dynamics), below which they have no
    // solution; follow it down, then rescale the costate so that H = 0 and shoot on the
    // bang-bang problem with T free.
    const auto lg = linear_energy_guess(problem, terminal, bc, theta0, time_weight, opt);
    if (!lg.ok) return finish(status::not_converged, "the linear minimum-energy guess failed");
    // Lengthen T until the unbounded energy solution respects the bounds (its controls fall
    // roughly like 1/T^2 for a double integrator, hence the square root), so that the family
    // starts inside the feasible region without a bound continuation.
    double T0 = lg.tf;
    std::optional<unbounded_energy> e;
    for (int widen = 0; widen < 40; ++widen) {
      e = energy_without_bounds(T0);
      if (!e) return finish(status::not_converged, failure);
      if (e->beta0 <= 1.0) break;
      T0 *= std::max(1.1, std::sqrt(e->beta0));
    }
    const auto ye = within_bounds(T0, *e);
    if (!ye) return finish(status::not_converged, failure);
    continuation_options down = opt.continuation;
    down.min_step = 1e-6;
    nonlinear_options short_budget = opt.nonlinear;
    short_budget.max_iterations = 12;
    auto at_T = [&](double lambda, const Eigen::VectorXd& guess) {
      auto r = make_fixed(1.0, 1.0, T0 * (1.0 - lambda)).solve(guess, short_budget);
      sum.iterations += r.iterations;
      sum.evaluations += r.evaluations;
      return r;
    };
    // After each step down, try the bang-bang problem from the rescaled energy costate. H is
    // positively homogeneous of degree 1 in p for a bang-bang law: H(k p) = k (H(p) + w_t) - w_t.
    nonlinear_result shot;
    double T_shot = T0;
    Eigen::VectorXd y_last = *ye;  // the last energy solution of the family
    auto try_bang_bang = [&](double lambda, const Eigen::VectorXd& ye_l) {
      T_shot = T0 * (1.0 - lambda);
      y_last = ye_l;
      const shooter fin = make(1.0, 0.0, T_shot);
      mat<double, 2 * n> z0;
      z0 << bc.x0, ye_l.head(n);
      const double h1 = fin.system().hamiltonian(fin.system().mode_at(bc.t0, z0), bc.t0, z0);
      const double k = time_weight / (h1 + time_weight);
      if (!(k > 0.0) || !std::isfinite(k)) return false;
      const mat<double, Terminal::parameters> th =
          ye_l.segment(n + Terminal::count, Terminal::parameters);
      shot = fin.solve(fin.complete_guess(k * ye_l.head(n), th, T_shot), short_budget);
      sum.iterations += shot.iterations;
      sum.evaluations += shot.evaluations;
      return shot.status == nonlinear_status::converged;
    };
    const bool first_try = try_bang_bang(0.0, *ye);
    continuation_result c;
    if (!first_try) c = continue_path(at_T, 0.0, 1.0, *ye, down, try_bang_bang);
    sum.continuation_steps += c.steps;
    // At the end of the family (nearest T*), one more attempt with the full iteration budget.
    if (shot.status != nonlinear_status::converged) {
      short_budget = opt.nonlinear;
      try_bang_bang(c.lambda, y_last);
    }
    res.stages.push_back("energy within bounds, T from " + format_number(T0) + " down to " +
                         format_number(T_shot) + " in " + std::to_string(c.steps) + " steps");
    if (shot.status == nonlinear_status::converged) {
      res.stages.push_back("bang-bang shooting with T free: " + std::to_string(shot.iterations) +
                           " iterations");
      y = shot.y;
    } else {
      // The fixed-T energy solution (cost |u|^2 / 2) with its costate scaled by k is exactly the
      // solution of the free-T problem with cost w_t + (k / 2) |u|^2 when k makes H = 0; from
      // there the cost homotopy in eps = l2 runs with T free down to the bang-bang problem.
      const shooter energy = make_fixed(1.0, 1.0, T_shot);
      mat<double, 2 * n> z0;
      z0 << bc.x0, y_last.head(n);
      const double h_e = energy.system().hamiltonian(energy.system().mode_at(bc.t0, z0), bc.t0, z0);
      const double k = time_weight / (h_e + time_weight);
      if (!(k > 0.0) || !std::isfinite(k))
        return finish(status::not_converged, "the energy solution near the minimum time gives no costate scale");
      Eigen::VectorXd y0(y_last.size() + 1);
      y0 << k * y_last.head(n), k * y_last.segment(n, Terminal::count),
          y_last.segment(n + Terminal::count, Terminal::parameters), T_shot;
      const auto yc = cost_homotopy(
          [&](double eps, const Eigen::VectorXd& guess) { return make(1.0, eps, tf_of(guess)); }, y0, k);
      if (!yc) return finish(status::not_converged, failure);
      y = *yc;
    }
  } else {
    // Free final time with a smooth cost: the homotopy on the free-time problem itself.
    const auto lg = linear_energy_guess(problem, terminal, bc, theta0, time_weight, opt);
    if (!lg.ok) return finish(status::not_converged, "the linear minimum-energy guess failed");
    const shooter sh0 = make(inf, 1.0, lg.tf);
    const auto r0 = solve_stage(sh0, sh0.complete_guess(lg.p0, theta0, lg.tf));
    if (r0.status != nonlinear_status::converged)
      return finish(status::not_converged, std::string("energy stage without bounds: ") + to_string(r0.status));
    const auto yc = cost_homotopy(
        [&](double eps, const Eigen::VectorXd& guess) { return make(1.0, eps, tf_of(guess)); }, r0.y);
    if (!yc) return finish(status::not_converged, failure);
    y = *yc;
  }

  // Final evaluation with the evidence of optimality.
  const shooter fin = make(1.0, 0.0, tf_of(y));
  Eigen::VectorXd F;
  fin.residual(y, F, nullptr);
  res.unknowns = y;
  res.solution = fin.evaluate(y);
  sum.residual_norm = F.norm();
  sum.hamiltonian_drift = res.solution.hamiltonian_drift;
  sum.max_condition_violation = res.solution.max_condition_violation;
  sum.switching_residual = res.solution.switching_residual;
  return finish(status::optimal, "indirect shooting after linear guess and homotopy");
}

}  // namespace primer::solve
