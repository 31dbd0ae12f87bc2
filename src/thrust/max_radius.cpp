#include "primer/thrust/max_radius.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/continuation.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::thrust {

void max_radius_problem::validate() const {
  engine.validate();
  require_finite("limited_thrust", "tf", tf);
  if (!(tf > 0.0)) throw_input_error("limited_thrust", "tf", "> 0", tf);
  require_finite("limited_thrust", "r0", r0);
  if (!(r0 > 0.0)) throw_input_error("limited_thrust", "r0", "> 0", r0);
}

// Automatic start by a cost homotopy on the throttle law, l2 = eps: the magnitude is
// sat(sigma / eps, 0, a) (pmp/control_law.hpp). For large eps the thrust is small, the arc stays
// near the departure circle and the shooting equations are nearly linear; the first costate guess
// is the adjoint of the running cost alone (nu = 0, p(t_f) = 0, integrated backwards along the
// uncontrolled circle); eps = 10 (100, 1000 if needed) converges from it in a few iterations. The
// bang-bang law (eps = 0) is shot straight from there; if that fails, eps falls geometrically to
// eps_min by continuation and the bang-bang law is shot from the end of the path. The extremals of
// every member are those of max r(t_f) - (eps/2) int |u|^2.
namespace {

// What differs between the formulations: the model, the terminal function, the departure state.
struct polar_case {
  using model = max_radius_model;
  using terminal = circular_arrival;
  static constexpr thrust::formulation kind = formulation::polar;
  static vec5 departure(double r0) { return {r0, 0.0, 0.0, 1.0 / std::sqrt(r0), 1.0}; }
};
struct huv_case {
  using model = max_radius_huv_model;
  using terminal = circular_arrival_huv;
  static constexpr thrust::formulation kind = formulation::huv;
  static vec5 departure(double r0) {
    return {1.0 / r0, 0.0, 0.0, std::pow(r0, -1.5), 1.0};
  }  // (4.1)
};

template <class Case>
max_radius_solution solve_in(const max_radius_problem& problem, const max_radius_options& options) {
  const auto start = std::chrono::steady_clock::now();
  constexpr int n = 5;
  using system = pmp::extremal_system<typename Case::model, pmp::ball_set<2>>;
  using shooter = solve::shooting<system, typename Case::terminal>;
  typename Case::model model;
  model.c = problem.engine.c;
  // Two propagation settings. The Newton stages shoot at rtol 1e-8 (10 RKF78 steps on Bryson and
  // Ho's data instead of 34 at 1e-13), with the step left free: their root is that of the 1e-8
  // discretisation, within about 1e-8 of the true one, and they only make the guess of the
  // refinement. The refinement and the solution's evidence use 1e-14 with steps limited to 1/32 of
  // the span, so that the evidence propagation sees a coast if there is one (a switch of the
  // saturating eps > 0 start law missed between two steps only changes the guess; a coast missed
  // by the bang-bang Newton stage shows in the final checks, which sample Hbar_1 eight times per
  // step of the 1e-14 propagation).
  ode::hybrid_options tight;
  tight.ode.rtol = tight.ode.atol = 1e-14;
  tight.max_switches = 50;
  tight.max_step_fraction = 1.0 / 32;
  ode::hybrid_options loose = tight;
  loose.ode.rtol = loose.ode.atol = 1e-8;
  ode::hybrid_options loose_free = loose;
  loose_free.max_step_fraction = 0.0;
  solve::boundary_data<n> bc;
  bc.tf = problem.tf;
  bc.x0 = Case::departure(problem.r0);
  auto make = [&](double eps, const ode::hybrid_options& prop) {
    const system sys(model, {pmp::scalar_law(0.0, problem.engine.a, 0.0, eps, "thrust")}, 0.0);
    return shooter(sys, typename Case::terminal{}, bc, prop);
  };
  // Newton stages to 1e-9 on the 1e-8 discretisation; the refinement to 1e-11 at 1e-14 (the issue
  // asks 1e-10). At 1e-13 the residual itself jitters by about 2e-11 from one iterate to the next
  // (the step sequence changes), at 1e-14 by about 1e-12 (measured on Bryson and Ho's data).
  solve::nonlinear_options nl;
  nl.tolerance = 1e-9;
  solve::nonlinear_options nl_tight;
  nl_tight.tolerance = 1e-11;
  max_radius_solution out;
  out.formulation = Case::kind;
  solve::summary& sum = out.summary;
  auto finish = [&](solve::status st, std::string reason) {
    sum.status = st;
    sum.reason = std::move(reason);
    sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  constexpr double eps_min = 1e-6;
  Eigen::Matrix<double, n, 1> p0;
  {
    // The adjoint of the running cost along the uncontrolled circle, from p(t_f) = 0.
    const shooter sh = make(1.0, loose);  // piece 0 (engine off) does not depend on eps
    Eigen::Matrix<double, 2 * n, 1> zf = Eigen::Matrix<double, 2 * n, 1>::Zero();
    zf.template head<n>() = bc.x0;
    zf(polar::theta) = problem.tf / std::pow(problem.r0, 1.5);  // theta is index 1 in both
    ode::options o = loose.ode;  // a guess
    auto rhs = [&](double t, const Eigen::Matrix<double, 2 * n, 1>& z,
                   Eigen::Matrix<double, 2 * n, 1>& dz) {
      dz = sh.system().rhs(0, t, z);  // piece 0: engine off
    };
    const auto back = ode::integrate<2 * n>(rhs, problem.tf, zf, 0.0, o);
    p0 = back.x.template tail<n>();
  }
  // The smaller the thrust, the more nearly linear the start; eps = 10 is enough for most cases,
  // longer transfers (t_f = 8 with a = 0.14, tested) need eps = 100 or 1000.
  double eps0 = 0.0;
  solve::nonlinear_result r0;
  for (const double eps : {10.0, 100.0, 1000.0}) {
    const shooter first = make(eps, loose_free);
    r0 = first.solve(first.complete_guess(p0, {}, problem.tf), nl);
    sum.iterations += r0.iterations;
    sum.evaluations += r0.evaluations;
    eps0 = eps;
    if (r0.status == solve::nonlinear_status::converged) break;
  }
  if (r0.status != solve::nonlinear_status::converged)
    return finish(
        solve::status::not_converged,
        std::string("small-thrust start (eps = 10, 100, 1000): ") + solve::to_string(r0.status));
  out.stages.push_back("small-thrust start eps = " + format_number(eps0) + ": " +
                       std::to_string(r0.iterations) + " iterations");
  const shooter fin = make(0.0, loose_free);
  auto accepted = [](const solve::nonlinear_result& r) {
    return r.status == solve::nonlinear_status::converged;
  };
  // First the bang-bang law straight from the small-thrust solution (its costate already steers
  // close to the optimum); when that fails, the homotopy in eps.
  solve::nonlinear_options direct_budget = nl;
  direct_budget.max_iterations = 15;
  solve::nonlinear_result rf;
  if (options.direct_start) {
    rf = fin.solve(r0.y, direct_budget);
    sum.iterations += rf.iterations;
    sum.evaluations += rf.evaluations;
  }
  if (options.direct_start && accepted(rf)) {
    out.stages.push_back("bang-bang throttle straight from eps = " + format_number(eps0) + ": " +
                         std::to_string(rf.iterations) + " iterations");
  } else {
    auto eps_of = [&](double lambda) { return eps0 * std::pow(eps_min / eps0, lambda); };
    auto at = [&](double lambda, const Eigen::VectorXd& guess) {
      auto r = make(eps_of(lambda), loose).solve(guess, nl);
      sum.iterations += r.iterations;
      sum.evaluations += r.evaluations;
      return r;
    };
    const auto c = solve::continue_path(at, 0.0, 1.0, r0.y);
    sum.continuation_steps = c.steps;
    if (!c.success)
      return finish(solve::status::not_converged,
                    "throttle homotopy stopped at eps = " + format_number(eps_of(c.lambda)));
    out.stages.push_back("throttle homotopy eps " + format_number(eps0) +
                         " -> 1e-6: " + std::to_string(c.steps) + " steps");
    rf = fin.solve(c.y, nl);
    sum.iterations += rf.iterations;
    sum.evaluations += rf.evaluations;
    // The 1e-8 discretisation's residual jitters with its step sequence (longer transfers: about
    // 1e-8); when the dogleg stalls on it, the refinement at 1e-14 starts from its best iterate.
    out.stages.push_back("bang-bang throttle: " + std::to_string(rf.iterations) + " iterations" +
                         (accepted(rf) ? "" : std::string(", ") + solve::to_string(rf.status) +
                                                  " at |F| = " + format_number(rf.residual_norm)));
  }
  // Refinement at 1e-14: chord iterations with the Jacobian of the 1e-8 discretisation at its root
  // (which differs from the 1e-14 one by about 1e-8: on Bryson and Ho's data the first iteration
  // takes |F| from 9e-7 to 2e-12); Powell's hybrid method at 1e-14, from the best iterate, if they
  // stall.
  const shooter exact = make(0.0, tight);
  Eigen::VectorXd y = rf.y;
  Eigen::VectorXd F, F_loose;
  Eigen::MatrixXd J;
  bool refined = false;
  if (fin.residual(y, F_loose, &J)) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
    ++sum.iterations;
    ++sum.evaluations;
    double norm = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best = y;
    for (int k = 0; k < 4 && exact.residual(y, F, nullptr); ++k) {
      ++sum.evaluations;
      const double next = F.norm();
      if (next <= nl_tight.tolerance) {
        refined = true;
        break;
      }
      if (!(next < 0.5 * norm)) break;
      norm = next;
      best = y;
      y -= lu.solve(F);
    }
    if (!refined) y = best;
  }
  if (!refined) {
    const auto rt = exact.solve(y, nl_tight);
    sum.iterations += rt.iterations;
    sum.evaluations += rt.evaluations;
    y = rt.y;
    F = rt.residual;
    out.stages.push_back("refinement at rtol 1e-14 by Powell's hybrid method: " +
                         std::to_string(rt.iterations) + " iterations");
  } else {
    out.stages.push_back("refinement at rtol 1e-14 by chord iterations");
  }
  out.extremal = exact.evaluate(y);
  sum.residual_norm = F.norm();
  sum.hamiltonian_drift = out.extremal.hamiltonian_drift;
  sum.max_condition_violation = out.extremal.max_condition_violation;
  sum.switching_residual = out.extremal.switching_residual;
  out.costate0 = y.head(n);
  const polar_point end = polar_at(out, problem.tf);
  out.final_radius = end.x(polar::r);
  out.final_mass = 1.0 / end.x(polar::mu);
  out.hamiltonian = out.extremal.hamiltonian;
  double smin = std::numeric_limits<double>::infinity();
  // Hbar_1 is the same in both formulations (h Lambda = lambda, eq. 4.7) and has the sign of the
  // engine's switching function mu Hbar_1; the engine costate and the Mayer one share it.
  solve::sample_extremal(out.extremal, [&](int, double, const Eigen::Matrix<double, 10, 1>& z) {
    const vec5 x = z.head<5>(), p = z.tail<5>();
    smin = std::min(smin, Case::kind == formulation::polar ? polar_h1_max(x, p, problem.engine.c)
                                                           : huv_h1_max(x, p, problem.engine.c));
  });
  out.min_switching = smin;
  if (!out.extremal.switches.empty() || !(smin > 0.0))
    return finish(
        solve::status::not_converged,
        "the extremal found has a coast (Hbar_1 <= 0): not the always-on maximum-radius solution");
  if (!(sum.residual_norm <= 1e-10))
    return finish(solve::status::not_converged,
                  "boundary residual " + format_number(sum.residual_norm) + " > 1e-10");
  return finish(solve::status::optimal,
                "indirect shooting after the throttle homotopy from small thrust");
}

}  // namespace

max_radius_solution solve_max_radius(const max_radius_problem& problem,
                                     const max_radius_options& options) {
  problem.validate();
  return problem.formulation == formulation::huv ? solve_in<huv_case>(problem, options)
                                                 : solve_in<polar_case>(problem, options);
}

polar_point polar_at(const max_radius_solution& s, double t) {
  const Eigen::Matrix<double, 10, 1> z = s.extremal.flow.state(t);
  const vec5 x = z.head<5>();
  vec5 lambda = z.tail<5>();
  if (s.formulation == formulation::polar) {
    lambda(polar::r) += 1.0;  // grad r = e_r
    return {t, x, lambda, s.extremal.hamiltonian};
  }
  lambda(huv::h) -= 1.0 / (x(huv::h) * x(huv::h));  // grad r = (-1 / h^2, 0, 0, 0, 0)
  return to_polar(huv_point{t, x, lambda, s.extremal.hamiltonian});
}

}  // namespace primer::thrust
