#include "primer/attitude/wheels_nonlinear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <unsupported/Eigen/AutoDiff>

#include "primer/attitude/detail/receding_horizon.hpp"
#include "primer/attitude/wheels_pitch.hpp"
#include "primer/attitude/wheels_roll_yaw.hpp"
#include "primer/error.hpp"

namespace primer::attitude {

template Eigen::Matrix<double, 9, 1> wheeled_body::rate<double>(double, const vec9&, const Eigen::Vector3d&) const;

namespace {

constexpr const char* context = "attitude";

// Merges sorted switch instants of the channels into the breaks of one program over [0, T].
std::vector<double> merged_breaks(const std::array<std::vector<double>, 3>& switches, double T) {
  std::vector<double> b{0.0, T};
  for (const auto& ch : switches)
    for (double t : ch)
      if (t > 0.0 && t < T) b.push_back(t);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

std::vector<control_arc> pitch_arcs(const wheels_pitch_solution& s) {
  std::vector<control_arc> arcs;
  for (const auto& g : s.segments) arcs.push_back({g.duration, static_cast<double>(g.kind)});
  return arcs;
}

// The body rates b of eqs. (2.4)-(2.5) that the state (x, y) of the plant fixes: the invariant
// y = k (b - L x) of the A = B = C plant (header), b = L x + y / k with L x the linearised body
// rates (x2 - c x3, x4 + c x1, x6) of eq. (1.4). At the start (y = 0) this is eqs. (2.7)-(2.8).
Eigen::Vector3d body_rates_of(const vec9& z, double c, double k) {
  return Eigen::Vector3d(z(1) - c * z(2), z(3) + c * z(0), z(5)) + z.tail<3>() / k;
}

// Both axes' time-optimal arcs merged; after its settling time an axis holds the voltage that
// cancels the wheels' back-EMF (u = -k b: zero motor torque), since with b != 0 the origin of
// eqs. (2.4)-(2.5) is an equilibrium only under that voltage.
std::vector<jet_arc> merge_wheel_axes(const roll_yaw_solution& ry, const wheels_pitch_solution& p,
                                      const Eigen::Vector3d& b, double k) {
  std::vector<jet_arc> arcs = merge_arcs(ry.arcs, pitch_arcs(p));
  double start = 0.0;
  for (auto& a : arcs) {
    const double mid = start + 0.5 * a.duration;
    if (mid > ry.settling_time) a.u.head<2>() = -k * b.head<2>();
    if (mid > p.settling_time) a.u(2) = -k * b(2);
    start += a.duration;
  }
  return arcs;
}

// The value of a bang-bang roll/yaw control at tau (inside an arc; the last arc beyond the end).
Eigen::Vector2d arc_value(const std::vector<jets_arc>& arcs, double tau) {
  for (const auto& a : arcs) {
    if (tau < a.duration) return a.u;
    tau -= a.duration;
  }
  return arcs.empty() ? Eigen::Vector2d::Zero() : arcs.back().u;
}

// Below this remaining time the energy solvers are not asked (their T range starts at 1e-6).
constexpr double min_energy_horizon = 1e-6;

}  // namespace

void wheeled_body::validate() const {
  body.validate();
  if (!(k > 0.0) || !std::isfinite(k)) throw_input_error(context, "k", "a finite motor damping > 0", k);
}

Eigen::Vector3d wheeled_body::angular_momentum(double tau, const vec9& z) const {
  const vec6 x = z.head<6>();
  const Eigen::Vector3d w = body.body_rate(tau, x);
  return Eigen::Vector3d(1.0, body.inertia_b, body.inertia_c).asDiagonal() * w + z.tail<3>() / k;
}

wheeled_linear_plant linearise(const wheeled_body& plant, double tau) {
  plant.validate();
  using ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
  Eigen::Matrix<ad, 9, 1> z;
  Eigen::Matrix<ad, 3, 1> u;
  for (int i = 0; i < 9; ++i) z(i) = ad(0.0, 12, i);
  for (int i = 0; i < 3; ++i) u(i) = ad(0.0, 12, 9 + i);
  const Eigen::Matrix<ad, 9, 1> f = plant.rate<ad>(tau, z, u);
  wheeled_linear_plant lin;
  for (int i = 0; i < 9; ++i) {
    lin.f0(i) = f(i).value();
    lin.a.row(i) = f(i).derivatives().head<9>().transpose();
    lin.b.row(i) = f(i).derivatives().tail<3>().transpose();
  }
  return lin;
}

wheel_voltage_program piecewise_constant(const std::vector<jet_arc>& arcs) {
  wheel_voltage_program p;
  std::vector<Eigen::Vector3d> values;
  double t = 0.0;
  p.breaks.push_back(0.0);
  for (const auto& a : arcs) {
    if (!(a.duration > 0.0)) continue;
    p.breaks.push_back(t += a.duration);
    values.push_back(a.u);
  }
  p.voltage = [values](double, std::size_t j) { return values.at(j); };
  return p;
}

wheeled_response apply_open_loop(const wheeled_body& plant, const vec6& x0, const wheel_voltage_program& program,
                                 const plant_options& options) {
  vec9 z0 = vec9::Zero();
  z0.head<6>() = x0;
  return apply_open_loop(plant, z0, program, options, 0.0);
}

wheeled_response apply_open_loop(const wheeled_body& plant, const vec9& z0, const wheel_voltage_program& program,
                                 const plant_options& options, double tau0) {
  plant.validate();
  options.validate();
  if (options.model == plant_model::seed_linear)
    throw input_error("plant", "attitude: the wheel plant is nonlinear or linearised (its Jacobian); eq. (1.7)'s "
                               "seed_linear form is defined for the jets only");
  for (int i = 0; i < 9; ++i) require_finite(context, "x0[" + std::to_string(i) + "]", z0(i));
  require_finite(context, "tau0", tau0);
  const auto& br = program.breaks;
  if (br.empty() || br.front() != 0.0)
    throw input_error("breaks", "attitude: a wheel voltage program starts at breaks[0] = 0");
  for (std::size_t j = 1; j < br.size(); ++j)
    if (!(br[j] > br[j - 1]) || !std::isfinite(br[j]))
      throw_input_error(context, "breaks[" + std::to_string(j) + "]", "finite and > the previous break", br[j]);
  if (br.size() > 1 && !program.voltage) throw input_error("voltage", "attitude: a wheel voltage program needs a voltage");

  const bool nonlinear = options.model == plant_model::nonlinear;
  const bool circular = plant.body.orbit.model == orbit_rate_model::circular;
  wheeled_linear_plant lin;
  if (!nonlinear && circular) lin = linearise(plant, 0.0);
  using vec11 = Eigen::Matrix<double, 11, 1>;
  wheeled_response res;
  vec11 s = vec11::Zero();  // (z, energy, fuel)
  s.head<9>() = z0;
  auto record = [&](double t, const vec11& v) {
    res.trajectory.tau.push_back(t);
    res.trajectory.x.push_back(v.head<6>());
    res.wheel_speeds.push_back(v.segment<3>(6));
  };
  record(tau0, s);
  double t = tau0;
  for (std::size_t j = 0; j + 1 < br.size(); ++j) {
    auto rhs = [&](double tt, const vec11& v, vec11& dv) {
      const Eigen::Vector3d u = program.voltage(tt - tau0, j);
      const vec9 z = v.head<9>();
      if (nonlinear) {
        dv.head<9>() = plant.rate<double>(tt, z, u);
      } else {
        const wheeled_linear_plant l = circular ? lin : linearise(plant, tt);
        dv.head<9>() = l.f0 + l.a * z + l.b * u;
      }
      // Eq. (2.20) normalised: the motors' input power u (u + y).
      dv(9) = u.dot(u + z.tail<3>());
      dv(10) = u.cwiseAbs().sum();
    };
    ode::dense_trajectory<11> dense;
    const bool sample = options.sample_step > 0.0;
    const auto out = ode::integrate<11>(rhs, t, s, tau0 + br[j + 1], options.integration, {}, sample ? &dense : nullptr);
    res.steps += out.accepted_steps;
    if (out.status != ode::status::completed) {
      res.status = out.status;
      res.reason = "integration stopped at tau = " + format_number(out.t) + ": " + ode::to_string(out.status);
      s = out.x;
      t = out.t;
      break;
    }
    if (sample)
      for (double q = t + options.sample_step; q < out.t; q += options.sample_step) record(q, dense.state(q));
    s = out.x;
    t = out.t;
    record(t, s);
  }
  res.final_time = t;
  res.z_final = s.head<9>();
  res.energy = s(9);
  res.fuel = s(10);
  res.miss = s.head<6>().norm();
  return res;
}

wheels_open_loop_result wheels_open_loop(const wheeled_body& plant, const vec6& x0, wheels_criterion criterion,
                                         double T, const plant_options& options) {
  plant.validate();
  const double k = plant.k, c = plant.body.orbit.at(0.0).rate;
  const Eigen::Vector4d x0ry = x0.head<4>();
  wheels_open_loop_result out;
  if (criterion == wheels_criterion::time) {
    const auto ry = wheels_time_optimal(x0ry, k, c);
    const auto p = wheels_pitch_time_optimal(x0(4), x0(5), k);
    out.summary = combine_axes(ry.summary, p.summary);
    if (out.summary.status != solve::status::optimal) return out;
    out.mode = ry.mode + " / " + p.mode;
    out.settling_time = std::max(ry.settling_time, p.settling_time);
    out.switch_times = {ry.switch_times[0], ry.switch_times[1], p.switch_times};
    vec9 z0 = vec9::Zero();
    z0.head<6>() = x0;
    out.program = piecewise_constant(merge_wheel_axes(ry, p, body_rates_of(z0, c, k), k));
  } else {
    // Any x0: the body rates b of eq. (2.7) with the wheels at rest (the seed's relations need
    // b = 0, eq. 2.18; the exact solver does not).
    const auto ry = wheels_min_energy_from_state(x0ry, T, k, c);
    const auto p = wheels_pitch_energy_optimal(x0(4), x0(5), T, k);
    out.summary = combine_axes(ry.summary, p.summary);
    if (out.summary.status != solve::status::optimal) return out;
    out.mode = ry.mode + " / " + p.mode;
    out.settling_time = T;
    out.linear_energy = ry.energy + p.energy;
    out.switch_times = {ry.switch_times[0], ry.switch_times[1], p.switch_times};
    out.program.breaks = merged_breaks(out.switch_times, T);
    // Both controls are continuous in tau (saturation of a continuous q), so no piece index is needed.
    out.program.voltage = [ry, p, k, c](double tau, std::size_t) {
      const Eigen::Vector2d u = wheels_energy_control(ry, k, c, tau);
      return Eigen::Vector3d(u(0), u(1), p.control(tau));
    };
  }
  out.response = apply_open_loop(plant, x0, out.program, options);
  if (out.response.status != ode::status::completed) {
    out.summary.status = solve::status::error;
    out.summary.reason = out.response.reason;
  }
  return out;
}

linear_time_optimal wheels_linear_time_optimal(const wheeled_body& plant, const vec9& z, double tau) {
  plant.validate();
  const double k = plant.k, c = plant.body.orbit.at(tau).rate;
  const Eigen::Vector3d b = body_rates_of(z, c, k);
  const auto ry = wheels_time_optimal(z.head<4>(), k, c, roll_yaw_model::exact, Eigen::Vector2d(b.head<2>()));
  const auto p = wheels_pitch_time_optimal(z(4), z(5), k, wheels_model::exact, b(2));
  linear_time_optimal out;
  out.summary = combine_axes(ry.summary, p.summary);
  if (out.summary.status != solve::status::optimal) return out;
  out.arcs = merge_wheel_axes(ry, p, b, k);
  out.settling_time = std::max(ry.settling_time, p.settling_time);
  out.fuel = detail::fuel_of(out.arcs);
  return out;
}

wheel_voltage_program truncate(const wheel_voltage_program& program, double span) {
  if (program.breaks.empty() || span >= program.breaks.back()) return program;
  wheel_voltage_program out;
  out.voltage = program.voltage;
  for (double b : program.breaks)
    if (b < span) out.breaks.push_back(b);
  if (span > 0.0) out.breaks.push_back(span);
  return out;
}

wheels_energy_plan wheels_linear_min_energy(const wheeled_body& plant, const vec9& z, double tau, double T) {
  plant.validate();
  for (int i = 0; i < 9; ++i) require_finite(context, "z[" + std::to_string(i) + "]", z(i));
  require_finite(context, "T", T);
  const double k = plant.k, c = plant.body.orbit.at(tau).rate;
  const Eigen::Vector3d b = body_rates_of(z, c, k);
  const Eigen::Vector4d xry = z.head<4>();
  const bool horizon = T > min_energy_horizon;
  wheels_energy_plan out;
  // Why an axis fell back; an infeasible energy solve makes the plan `infeasible`, with the reason
  // of the axis with the larger minimum settling time (the plan's minimum).
  auto fell_back = [&](const char* axis, const solve::summary& e, double t_min) {
    ++out.time_optimal_fallbacks;
    std::string why = horizon ? e.reason : "T - tau = " + format_number(T) + " <= " + format_number(min_energy_horizon);
    if (horizon && e.status == solve::status::infeasible) {
      if (!out.infeasible || t_min > out.infeasible_minimum) {
        out.infeasible_minimum = t_min;
        out.infeasible_reason = std::string(axis) + ": " + e.reason;
      }
      out.infeasible = true;
    }
    out.fallback_reasons.push_back(std::string(axis) + ": " + why);
  };

  // Roll/yaw (eq. 2.4 with b of the wheel speeds): eq. (2.21) over T, or time-optimal.
  std::optional<wheels_energy_solution> ry_e;
  std::optional<roll_yaw_solution> ry_t;
  solve::summary ry_sum;
  ry_sum.status = solve::status::optimal;
  ry_sum.reason = "at rest";
  std::string ry_mode = "rest";
  double ry_end = 0.0;
  if (!xry.isZero(0.0)) {
    if (horizon) {
      auto e = wheels_min_energy_from_state(xry, T, k, c, roll_yaw_model::exact, Eigen::Vector2d(b.head<2>()));
      if (e.summary.status == solve::status::optimal) {
        ry_sum = e.summary;
        ry_mode = e.mode;
        ry_end = T;
        out.linear_energy += e.energy;
        out.switch_times[0] = e.switch_times[0];
        out.switch_times[1] = e.switch_times[1];
        ry_e = std::move(e);
      } else {
        fell_back("roll/yaw", e.summary, e.min_settling_time);
      }
    } else {
      fell_back("roll/yaw", {}, 0.0);
    }
    if (!ry_e) {
      ry_t = wheels_time_optimal(xry, k, c, roll_yaw_model::exact, Eigen::Vector2d(b.head<2>()));
      ry_sum = ry_t->summary;
      ry_mode = "time-optimal " + ry_t->mode;
      ry_end = ry_t->settling_time;
      out.switch_times[0] = ry_t->switch_times[0];
      out.switch_times[1] = ry_t->switch_times[1];
    }
  }
  // Pitch (eq. 2.5 with b3 = x6 + y3 / k).
  std::optional<wheels_pitch_solution> p_e, p_t;
  solve::summary p_sum;
  p_sum.status = solve::status::optimal;
  p_sum.reason = "at rest";
  std::string p_mode = "rest";
  double p_end = 0.0;
  if (z(4) != 0.0 || z(5) != 0.0) {
    if (horizon) {
      auto e = wheels_pitch_energy_optimal(z(4), z(5), T, k, wheels_model::exact, b(2));
      if (e.summary.status == solve::status::optimal) {
        p_sum = e.summary;
        p_mode = e.mode;
        p_end = T;
        out.linear_energy += e.energy;
        out.switch_times[2] = e.switch_times;
        p_e = std::move(e);
      } else {
        fell_back("pitch", e.summary, e.min_settling_time);
      }
    } else {
      fell_back("pitch", {}, 0.0);
    }
    if (!p_e) {
      p_t = wheels_pitch_time_optimal(z(4), z(5), k, wheels_model::exact, b(2));
      p_sum = p_t->summary;
      p_mode = "time-optimal " + p_t->mode;
      p_end = p_t->settling_time;
      out.switch_times[2] = p_t->switch_times;
    }
  }
  out.summary = combine_axes(ry_sum, p_sum);
  if (out.summary.status != solve::status::optimal) return out;
  out.mode = ry_mode + " / " + p_mode;
  out.duration = std::max(ry_end, p_end);
  auto cuts = out.switch_times;
  cuts[0].push_back(ry_end);
  cuts[2].push_back(p_end);
  out.program.breaks = merged_breaks(cuts, out.duration);
  if (out.duration == 0.0) out.program.breaks = {0.0};
  // The energy controls are continuous in tau; a bang-bang fallback is read at the middle of the
  // piece (its switches are breaks); after its end an axis holds u = -k b (zero motor torque).
  const std::vector<double> br = out.program.breaks;
  out.program.voltage = [=](double t, std::size_t j) {
    const double mid = j + 1 < br.size() ? 0.5 * (br[j] + br[j + 1]) : t;
    Eigen::Vector3d u = -k * b;
    if (mid < ry_end) u.head<2>() = ry_e ? wheels_energy_control(*ry_e, k, c, t) : arc_value(ry_t->arcs, mid);
    if (mid < p_end) u(2) = p_e ? p_e->control(t) : p_t->control(mid);
    return u;
  };
  return out;
}

closed_loop_result closed_loop_wheels_min_energy(const wheeled_body& plant, const vec6& x0, double T,
                                                 const closed_loop_options& options) {
  if (!(T > 0.0) || !std::isfinite(T)) throw_input_error(context, "T", "a finite settling time > 0", T);
  plant.validate();
  options.validate();
  if (!(options.max_time > T))
    throw_input_error(context, "max_time", "> T = " + format_number(T) + " (the loop runs on past T to remove the "
                                           "plant's miss)", options.max_time);
  vec9 z0 = vec9::Zero();
  z0.head<6>() = x0;
  int fallbacks = 0;
  bool infeasible = false;
  using program = wheel_voltage_program;
  auto res = detail::receding_horizon_plans(
      z0, options, "wheels minimum-energy",
      [&](const vec9& z, double tau) {
        wheels_energy_plan plan = wheels_linear_min_energy(plant, z, tau, T - tau);
        fallbacks += plan.time_optimal_fallbacks;
        detail::loop_plan<program> out{plan.summary, plan.duration, plan.duration, std::move(plan.program)};
        // T below an axis's minimum settling time at the start: the problem has no solution.
        if (tau == 0.0 && plan.infeasible) {
          infeasible = true;
          out.summary.status = solve::status::infeasible;
          out.summary.reason = plan.infeasible_reason;
        }
        return out;
      },
      [&](const vec9& z, const program& control, double span, double tau) -> std::optional<detail::plant_piece<vec9>> {
        if (!(span > 0.0)) return std::nullopt;
        const wheeled_response r = apply_open_loop(plant, z, truncate(control, span), options.plant, tau);
        auto piece = detail::piece_of(r, r.z_final, r.energy);
        piece.fuel = r.fuel;
        return piece;
      });
  res.time_optimal_fallbacks = fallbacks;
  if (infeasible) res.summary.status = solve::status::infeasible;
  return res;
}

closed_loop_result closed_loop_wheels_time_optimal(const wheeled_body& plant, const vec6& x0,
                                                   const closed_loop_options& options) {
  plant.validate();
  vec9 z0 = vec9::Zero();
  z0.head<6>() = x0;
  return detail::receding_horizon(
      z0, options, "wheels time-optimal",
      [&](const vec9& z, double tau) { return wheels_linear_time_optimal(plant, z, tau); },
      [&](const vec9& z, const std::vector<jet_arc>& arcs, double tau) {
        const wheeled_response r = apply_open_loop(plant, z, piecewise_constant(arcs), options.plant, tau);
        return detail::piece_of(r, r.z_final, r.energy);
      });
}

}  // namespace primer::attitude
