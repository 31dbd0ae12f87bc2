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
  ode::hybrid_options prop;
  prop.ode.rtol = prop.ode.atol = 1e-13;
  prop.max_switches = 50;
  prop.max_step_fraction = 1.0 / 32;
  solve::boundary_data<n> bc;
  bc.tf = problem.tf;
  bc.x0 = Case::departure(problem.r0);
  auto make = [&](double eps) {
    const system sys(model, {pmp::scalar_law(0.0, problem.engine.a, 0.0, eps, "thrust")}, 0.0);
    return shooter(sys, typename Case::terminal{}, bc, prop);
  };
  // Homotopy steps to 1e-10, the final bang-bang shooting to 1e-12 (the issue asks 1e-10).
  solve::nonlinear_options nl;
  nl.tolerance = 1e-10;
  solve::nonlinear_options nl_final;
  nl_final.tolerance = 1e-12;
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
    const shooter sh = make(1.0);  // piece 0 (engine off) does not depend on eps
    Eigen::Matrix<double, 2 * n, 1> zf = Eigen::Matrix<double, 2 * n, 1>::Zero();
    zf.template head<n>() = bc.x0;
    zf(polar::theta) = problem.tf / std::pow(problem.r0, 1.5);  // theta is index 1 in both
    ode::options o = prop.ode;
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
    const shooter first = make(eps);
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
  const shooter fin = make(0.0);
  auto accepted = [](const solve::nonlinear_result& r) {
    // Below 1e-12 the dogleg may stop on rounding (no_progress); the residual test below decides.
    return r.status == solve::nonlinear_status::converged || r.residual_norm <= 1e-11;
  };
  // First the bang-bang law straight from the small-thrust solution (its costate already steers
  // close to the optimum); when that fails, the homotopy in eps.
  solve::nonlinear_options direct_budget = nl_final;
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
      auto r = make(eps_of(lambda)).solve(guess, nl);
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
    rf = fin.solve(c.y, nl_final);
    sum.iterations += rf.iterations;
    sum.evaluations += rf.evaluations;
    if (!accepted(rf))
      return finish(
          solve::status::not_converged,
          std::string("bang-bang throttle from eps = 1e-6: ") + solve::to_string(rf.status));
    out.stages.push_back("bang-bang throttle: " + std::to_string(rf.iterations) + " iterations");
  }
  const Eigen::VectorXd y = rf.y;
  Eigen::VectorXd F;
  fin.residual(y, F, nullptr);
  out.extremal = fin.evaluate(y);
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
