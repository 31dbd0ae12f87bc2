#pragma once
// The receding-horizon loop of the closed-loop modes (nonlinear.hpp: jets; wheels_nonlinear.hpp:
// reaction wheels), one mechanism for every plant and every kind of control: every sample period
// the linear optimal control from the current plant state, its first h applied to the plant (or
// all of it when it is shorter than h, an "exact finish").
//
// The plant state Z is the six attitude states (jets) or those and the wheel speeds (wheels); its
// first six components are the attitude, which the tolerances measure. The control of a linear
// solve is a Control of any kind (bang-bang arcs, a continuous wheel voltage program): the loop
// only asks the solve for its duration and the plant to apply its first span
// (receding_horizon_plans); receding_horizon is the form for arcs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "primer/attitude/nonlinear.hpp"
#include "primer/error.hpp"

namespace primer::attitude::detail {

inline double fuel_of(const std::vector<jet_arc>& arcs) {
  double f = 0.0;
  for (const auto& a : arcs) f += a.duration * a.u.cwiseAbs().sum();
  return f;
}

inline double total_duration(const std::vector<jet_arc>& arcs) {
  double t = 0.0;
  for (const auto& a : arcs) t += a.duration;
  return t;
}

// The first `span` of the control (the whole control when it is shorter).
inline std::vector<jet_arc> truncate(const std::vector<jet_arc>& arcs, double span) {
  std::vector<jet_arc> out;
  double left = span;
  for (const auto& a : arcs) {
    if (!(left > 0.0)) break;
    out.push_back({std::min(a.duration, left), a.u});
    left -= a.duration;
  }
  return out;
}

inline double max_abs_angle(const vec6& x) { return std::max({std::abs(x(0)), std::abs(x(2)), std::abs(x(4))}); }
inline double max_abs_rate(const vec6& x) { return std::max({std::abs(x(1)), std::abs(x(3)), std::abs(x(5))}); }

// The plant over one applied piece of control, from (tau, z).
template <class Z>
struct plant_piece {
  ode::status status = ode::status::completed;
  std::string reason;
  double final_time = 0.0;
  Z z_final = Z::Zero();
  double energy = 0.0;          // the motors' input energy over the piece (wheels; 0 for jets)
  double fuel = 0.0;            // int sum |u_i| over the piece
  std::vector<jet_arc> applied;  // the piece's control when it is bang-bang (empty otherwise)
  plant_trajectory trajectory;  // attitude samples, from the piece's start
};

// A plant response (plant_response, wheeled_response) as a piece of the loop.
template <class Z, class Response>
plant_piece<Z> piece_of(const Response& r, const Z& z_final, double energy = 0.0) {
  plant_piece<Z> p;
  p.status = r.status;
  p.reason = r.reason;
  p.final_time = r.final_time;
  p.z_final = z_final;
  p.energy = energy;
  p.trajectory = r.trajectory;
  return p;
}

// A linear solve's control for the loop.
template <class Control>
struct loop_plan {
  solve::summary summary;
  double settling_time = 0.0;  // the open-loop figure of the first solve
  double duration = 0.0;       // the end of the control (the loop applies min(h, duration))
  Control control;
};

// linear_solve(target, tau) -> loop_plan<Control>: the linear control from the plant state target
// (sub-systems within the tolerances zeroed); apply(z, control, span, tau) ->
// std::optional<plant_piece<Z>>: the plant under the control's first span (nothing when the
// control is empty). fuel: from the merged applied arcs when the pieces are bang-bang, else the
// pieces' own.
template <class Z, class LinearSolve, class Apply>
closed_loop_result receding_horizon_plans(const Z& z0, const closed_loop_options& options, const char* what,
                                          LinearSolve&& linear_solve, Apply&& apply) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  for (int i = 0; i < z0.size(); ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", z0(i));
  closed_loop_result res;
  double pieces_fuel = 0.0;
  auto finish = [&](solve::status st, std::string reason) -> closed_loop_result& {
    res.summary.status = st;
    res.summary.reason = std::move(reason);
    res.angle_error = max_abs_angle(res.x_final);
    res.rate_error = max_abs_rate(res.x_final);
    res.fuel = res.applied.empty() ? pieces_fuel : fuel_of(res.applied);
    res.summary.residual_norm = res.x_final.norm();
    res.summary.evaluations = res.solves;
    res.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  };

  // A sub-system within the tolerances is left alone: its linear solve would be for noise.
  auto control_from = [&](const Z& z, double tau) {
    Z target = z;
    const vec6 x = z.template head<6>();
    if (std::max(std::abs(x(0)), std::abs(x(2))) <= options.angle_tolerance &&
        std::max(std::abs(x(1)), std::abs(x(3))) <= options.rate_tolerance)
      target.template head<4>().setZero();
    if (std::abs(x(4)) <= options.angle_tolerance && std::abs(x(5)) <= options.rate_tolerance)
      target.template segment<2>(4).setZero();
    return linear_solve(target, tau);
  };

  double t = 0.0;
  Z z = z0;
  res.x_final = z.template head<6>();
  res.trajectory.tau.push_back(t);
  res.trajectory.x.push_back(res.x_final);
  while (true) {
    const vec6 x = z.template head<6>();
    if (max_abs_angle(x) <= options.angle_tolerance && max_abs_rate(x) <= options.rate_tolerance) {
      res.time = t;
      return finish(solve::status::optimal,
                    "reached the tolerances after " + std::to_string(res.solves) + " linear " + what + " solves (" +
                        std::to_string(res.exact_finishes) + " applied to their end)");
    }
    if (t >= options.max_time) {
      res.time = t;
      return finish(solve::status::not_converged, "max_time " + format_number(options.max_time) +
                                                      " reached before the tolerances");
    }
    if (res.solves >= options.max_solves) {
      res.time = t;
      return finish(solve::status::not_converged,
                    "max_solves " + std::to_string(options.max_solves) + " reached before the tolerances");
    }
    const auto lin = control_from(z, t);
    ++res.solves;
    res.summary.iterations += lin.summary.iterations;
    res.summary.max_condition_violation =
        std::max(res.summary.max_condition_violation, lin.summary.max_condition_violation);
    res.summary.switching_residual = std::max(res.summary.switching_residual, lin.summary.switching_residual);
    res.summary.hamiltonian_drift = std::max(res.summary.hamiltonian_drift, lin.summary.hamiltonian_drift);
    if (lin.summary.status != solve::status::optimal) {
      res.time = t;
      return finish(solve::status::not_converged,
                    std::string("linear ") + what + " solve failed at tau = " + format_number(t) + ": " +
                        lin.summary.reason);
    }
    if (res.solves == 1) {
      res.open_loop_settling_time = lin.settling_time;
      if (const auto open = apply(z0, lin.control, lin.duration, 0.0)) {
        res.open_loop_fuel = open->fuel;
        res.open_loop_miss = open->z_final.template head<6>().norm();
        res.open_loop_energy = open->energy;
      }
    }
    const bool whole = lin.duration <= options.sample_period;
    if (whole) ++res.exact_finishes;
    const auto applied = apply(z, lin.control, whole ? lin.duration : options.sample_period, t);
    if (!applied) {
      res.time = t;
      return finish(solve::status::not_converged,
                    "the linear solve returned no control outside the tolerances at tau = " + format_number(t));
    }
    const plant_piece<Z>& step = *applied;
    if (step.status != ode::status::completed) {
      res.time = step.final_time;
      res.x_final = step.z_final.template head<6>();
      return finish(solve::status::error, step.reason);
    }
    for (std::size_t k = 1; k < step.trajectory.tau.size(); ++k) {
      res.trajectory.tau.push_back(step.trajectory.tau[k]);
      res.trajectory.x.push_back(step.trajectory.x[k]);
    }
    for (const auto& a : step.applied) {
      if (!res.applied.empty() && res.applied.back().u == a.u) {
        res.applied.back().duration += a.duration;
      } else {
        res.applied.push_back(a);
      }
    }
    res.energy += step.energy;
    pieces_fuel += step.fuel;
    t = step.final_time;
    z = step.z_final;
    res.x_final = z.template head<6>();
  }
}

// The loop for bang-bang controls: linear_solve(target, tau) -> linear_time_optimal;
// apply(z, arcs, tau) -> plant_piece<Z>.
template <class Z, class LinearSolve, class Apply>
closed_loop_result receding_horizon(const Z& z0, const closed_loop_options& options, const char* what,
                                    LinearSolve&& linear_solve, Apply&& apply) {
  using arcs = std::vector<jet_arc>;
  return receding_horizon_plans(
      z0, options, what,
      [&](const Z& z, double tau) {
        const linear_time_optimal lin = linear_solve(z, tau);
        return loop_plan<arcs>{lin.summary, lin.settling_time, total_duration(lin.arcs), lin.arcs};
      },
      [&](const Z& z, const arcs& control, double span, double tau) -> std::optional<plant_piece<Z>> {
        arcs piece = span >= total_duration(control) ? control : truncate(control, span);
        if (piece.empty()) return std::nullopt;
        plant_piece<Z> p = apply(z, piece, tau);
        p.fuel = fuel_of(piece);
        p.applied = std::move(piece);
        return p;
      });
}

}  // namespace primer::attitude::detail
