#include "primer/attitude/problem_file.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "primer/attitude/detail/linear_blocks.hpp"
#include "primer/attitude/elliptic.hpp"
#include "primer/attitude/nonlinear.hpp"
#include "primer/attitude/pitch.hpp"
#include "primer/attitude/roll_yaw.hpp"
#include "primer/attitude/wheels_nonlinear.hpp"
#include "primer/attitude/wheels_pitch.hpp"
#include "primer/attitude/wheels_roll_yaw.hpp"
#include "primer/error.hpp"

namespace primer::attitude {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
const std::vector<std::string> accepted_keys = {
    "problem", "actuator", "axes", "criterion", "x0",          "T",       "c",           "k",
    "method",  "model",    "plant", "loop",     "sample_period", "inertia", "eccentricity", "gravity_gradient",
    "gyroscopic_coupling", "loop_model", "orbit_rate", "perigee_time"};

// Pitch response sampled along the arcs (both sides of every switch), exact.
io::table trajectory(double x5, double x6, const std::vector<control_arc>& arcs) {
  io::table t{"trajectory", {"tau", "x5", "x6", "u3"}, {}};
  double tau = 0.0, x = x5, v = x6;
  constexpr int per_arc = 40;
  for (const auto& a : arcs) {
    for (int k = 0; k <= per_arc; ++k) {
      const double s = a.duration * k / per_arc;
      t.rows.push_back({tau + s, x + v * s + 0.5 * a.u * s * s, v + a.u * s, a.u});
    }
    x += v * a.duration + 0.5 * a.u * a.duration * a.duration;
    v += a.u * a.duration;
    tau += a.duration;
  }
  if (arcs.empty()) t.rows.push_back({0.0, x5, x6, 0.0});
  return t;
}

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

namespace {

const char* units = "normalised: tau = t / t_m, t_m = sqrt(A / M0); u = M / M0; c = t_m Omega (eq. 1.8)";

// Records a solve's outcome in r: its summary, and its cost when optimal (NaN otherwise).
// Returns whether it is optimal.
bool record_outcome(io::report& r, const solve::summary& sm, double cost) {
  r.summary = sm;
  const bool solved = sm.status == solve::status::optimal;
  r.cost = solved ? cost : std::numeric_limits<double>::quiet_NaN();
  return solved;
}

void pmp_checks(io::report& r, double terminal_miss) {
  r.fields["pmp_checks"] = {{"terminal_miss", terminal_miss},
                            {"switching_residual", r.summary.switching_residual},
                            {"max_condition_violation", r.summary.max_condition_violation},
                            {"hamiltonian_drift", r.summary.hamiltonian_drift}};
}

void warn_large_angles(io::report& r, const std::vector<double>& x0, std::initializer_list<int> angles,
                       std::initializer_list<const char*> names) {
  auto name = names.begin();
  for (int k : angles) {
    if (std::abs(x0[k]) > 0.5)
      r.warnings.push_back(std::string("|") + *name + "| = " + format_number(std::abs(x0[k])) +
                           " rad exceeds 0.5: the linearised model of eq. (1.7) is a rough guide there");
    ++name;
  }
}

// The figures of a solved pitch manoeuvre.
void pitch_fields(io::report& r, const pitch_solution& s, double terminal_miss) {
  io::json arcs = io::json::array();
  for (const auto& a : s.arcs) arcs.push_back({{"duration", a.duration}, {"u3", a.u}});
  r.fields["mode"] = s.mode;
  r.fields["settling_time"] = s.settling_time;
  r.fields["fuel"] = s.fuel;
  r.fields["switch_times"] = s.switch_times;
  r.fields["arcs"] = arcs;
  r.fields["terminal_miss"] = terminal_miss;
  pmp_checks(r, terminal_miss);
}

io::report pitch_report(const std::string& crit, const std::string& meth, const std::vector<double>& x0,
                        double T) {
  const criterion c = crit == "time" ? criterion::time : criterion::fuel;
  const pitch_solution s = meth == "shooting" ? pitch_shooting(c, x0[0], x0[1], T)
                           : c == criterion::time ? pitch_time_optimal(x0[0], x0[1])
                                                  : pitch_fuel_optimal(x0[0], x0[1], T);
  io::report r;
  r.problem = "attitude";
  const bool solved = record_outcome(r, s.summary, s.cost);
  warn_large_angles(r, x0, {0}, {"x5"});
  r.fields = {{"actuator", "jets"}, {"axes", "pitch"}, {"criterion", crit}, {"method", meth}, {"x0", x0}};
  if (c == criterion::fuel) r.fields["T"] = T;
  r.fields["min_settling_time"] = s.min_settling_time;
  r.fields["units"] = units;
  if (!solved) return r;
  pitch_fields(r, s, pitch_apply(x0[0], x0[1], s.arcs).norm());
  r.tables.push_back(trajectory(x0[0], x0[1], s.arcs));
  return r;
}

// Roll/yaw response sampled along the arcs, by the exact flow.
io::table roll_yaw_trajectory(double c, const Eigen::Vector4d& x0, const std::vector<jets_arc>& arcs) {
  io::table t{"trajectory", {"tau", "x1", "x2", "x3", "x4", "u1", "u2"}, {}};
  const roll_yaw_jets model{c};
  double tau = 0.0;
  Eigen::Vector4d x = x0;
  constexpr int per_arc = 40;
  for (const auto& a : arcs) {
    for (int k = 0; k <= per_arc; ++k) {
      const double s = a.duration * k / per_arc;
      const Eigen::Vector4d y = model.flow(s, x, a.u);
      t.rows.push_back({tau + s, y(0), y(1), y(2), y(3), a.u(0), a.u(1)});
    }
    x = model.flow(a.duration, x, a.u);
    tau += a.duration;
  }
  return t;
}

// The figures of a solved roll/yaw manoeuvre.
void roll_yaw_fields(io::report& r, const roll_yaw_solution& s) {
  io::json arcs = io::json::array();
  for (const auto& a : s.arcs) arcs.push_back({{"duration", a.duration}, {"u1", a.u(0)}, {"u2", a.u(1)}});
  r.fields["mode"] = s.mode;
  r.fields["settling_time"] = s.settling_time;
  r.fields["fuel"] = s.fuel;
  r.fields["switch_times"] = {{"u1", s.switch_times[0]}, {"u2", s.switch_times[1]}};
  r.fields["arcs"] = arcs;
  r.fields["terminal_miss"] = s.terminal_miss;
  pmp_checks(r, s.terminal_miss);
  r.fields["costate0"] = std::vector<double>(s.costate0.data(), s.costate0.data() + 4);
}

io::report roll_yaw_report(const std::string& crit, const std::string& meth, const std::string& model,
                           const std::vector<double>& x0v, double c, double T) {
  const Eigen::Vector4d x0(x0v[0], x0v[1], x0v[2], x0v[3]);
  const roll_yaw_model m = model == "seed" ? roll_yaw_model::seed : roll_yaw_model::exact;
  const bool fuel = crit == "fuel";
  const roll_yaw_solution s = fuel ? (meth == "shooting" ? roll_yaw_fuel_optimal_shooting(x0, c, T)
                                                         : roll_yaw_fuel_optimal(x0, c, T, m))
                                   : (meth == "shooting" ? roll_yaw_time_optimal_shooting(x0, c)
                                                         : roll_yaw_time_optimal(x0, c, m));
  io::report r;
  r.problem = "attitude";
  const bool solved = record_outcome(r, s.summary, s.cost);
  warn_large_angles(r, x0v, {0, 2}, {"x1", "x3"});
  r.fields = {{"actuator", "jets"}, {"axes", "roll_yaw"}, {"criterion", crit}, {"method", meth},
              {"model", model},     {"c", c},             {"x0", x0v},       {"units", units}};
  if (fuel) {
    r.fields["T"] = T;
    if (s.min_settling_time > 0.0) r.fields["min_settling_time"] = s.min_settling_time;
  }
  if (!solved) return r;
  roll_yaw_fields(r, s);
  if (fuel && meth != "shooting" && model == "exact") {
    r.fields["pmp_checks"]["duality_gap"] = s.duality_gap;
    r.fields["singular"] = s.singular;
  }
  r.tables.push_back(roll_yaw_trajectory(c, x0, s.arcs));
  return r;
}


// Reaction-wheel pitch axis (section 2.2-2.4a): time-optimal or minimum energy (eq. 2.21).
io::report wheels_pitch_report(const std::string& crit, const std::string& meth, const std::string& model,
                               const std::vector<double>& x0, double T, double k) {
  const bool energy = crit == "energy";
  const wheels_model m = model == "seed" ? wheels_model::seed : wheels_model::exact;
  const wheels_pitch_solution s = meth == "shooting" ? wheels_pitch_shooting(energy, x0[0], x0[1], k, T)
                                  : energy ? wheels_pitch_energy_optimal(x0[0], x0[1], T, k, m)
                                           : wheels_pitch_time_optimal(x0[0], x0[1], k, m);
  io::report r;
  r.problem = "attitude";
  const bool solved = record_outcome(r, s.summary, s.cost);
  warn_large_angles(r, x0, {0}, {"x5"});
  r.fields = {{"actuator", "wheels"}, {"axes", "pitch"}, {"criterion", crit}, {"method", meth},
              {"model", model},       {"k", k},         {"x0", x0},
              {"units", "normalised (eq. 2.6): tau = t / t_m, t_m = sqrt(A R_a / (K_t V0)); u = V / V0; "
                        "k = t_m K_t / (K_s I_w R_a)"}};
  if (energy) r.fields["T"] = T;
  if (s.min_settling_time > 0.0) r.fields["min_settling_time"] = s.min_settling_time;
  if (!solved) return r;
  io::json segs = io::json::array();
  for (const auto& g : s.segments)
    segs.push_back({{"start", g.start}, {"duration", g.duration},
                    {"u3", g.kind == 0 ? io::json("unsaturated") : io::json(g.kind)}});
  r.fields["mode"] = s.mode;
  r.fields["settling_time"] = s.settling_time;
  r.fields["energy"] = s.energy;
  r.fields["switch_times"] = s.switch_times;
  r.fields["segments"] = segs;
  r.fields["terminal_miss"] = s.terminal_miss;
  pmp_checks(r, s.terminal_miss);
  io::table t{"trajectory", {"tau", "x5", "x6", "u3"}, {}};
  constexpr int samples = 400;
  for (int j = 0; j <= samples; ++j) {
    const double tau = s.settling_time * j / samples;
    const Eigen::Vector2d x = s.state(tau);
    t.rows.push_back({tau, x(0), x(1), s.control(tau)});
  }
  r.tables.push_back(t);
  return r;
}

// Reaction-wheel roll/yaw (sections 2.3b, 2.4b, Appendix II): time-optimal, or minimum energy
// from any initial state (initial body rates b of eq. 2.7; the seed model needs b = 0, eq. 2.18).
io::report wheels_roll_yaw_report(const std::string& crit, const std::string& meth, const std::string& model,
                                  const std::vector<double>& x0v, double c, double T, double k) {
  const Eigen::Vector4d x0(x0v[0], x0v[1], x0v[2], x0v[3]);
  const roll_yaw_model m = model == "seed" ? roll_yaw_model::seed : roll_yaw_model::exact;
  io::report r;
  r.problem = "attitude";
  warn_large_angles(r, x0v, {0, 2}, {"x1", "x3"});
  r.fields = {{"actuator", "wheels"}, {"axes", "roll_yaw"}, {"criterion", crit}, {"method", meth},
              {"model", model},       {"c", c},            {"k", k},           {"x0", x0v}};
  const Eigen::Vector2d b = wheels_initial_rates(x0, c);
  r.fields["initial_body_rates"] = {b(0), b(1)};
  if (crit == "energy") {
    if (meth == "shooting")
      throw_input_error("attitude", "method", "closed_form for actuator: wheels, axes: roll_yaw, criterion: energy "
                        "(the engine cannot pose the cross term of eq. 2.21)", "'shooting'");
    const auto s = wheels_min_energy_from_state(x0, T, k, c, m);
    const bool ok = record_outcome(r, s.summary, s.energy);
    r.fields["T"] = T;
    if (s.min_settling_time > 0.0) r.fields["min_settling_time"] = s.min_settling_time;
    if (!ok) return r;
    r.fields["mode"] = s.mode;
    r.fields["energy"] = s.energy;
    r.fields["max_control"] = s.max_control;
    r.fields["switch_times"] = {{"u1", s.switch_times[0]}, {"u2", s.switch_times[1]}};
    r.fields["terminal_miss"] = s.terminal_miss;
    r.fields["costate0"] = std::vector<double>(s.costate0.data(), s.costate0.data() + 4);
    pmp_checks(r, s.terminal_miss);
    io::table t{"control", {"tau", "u1", "u2"}, {}};
    for (int j = 0; j <= 400; ++j) {
      const double tau = T * j / 400;
      const Eigen::Vector2d u = wheels_energy_control(s, k, c, tau);
      t.rows.push_back({tau, u(0), u(1)});
    }
    r.tables.push_back(t);
    return r;
  }
  const auto s = meth == "shooting" ? wheels_time_optimal_shooting(x0, k, c) : wheels_time_optimal(x0, k, c, m);
  const bool ok = record_outcome(r, s.summary, s.cost);
  if (!ok) return r;
  io::json arcs = io::json::array();
  for (const auto& a : s.arcs) arcs.push_back({{"duration", a.duration}, {"u1", a.u(0)}, {"u2", a.u(1)}});
  r.fields["mode"] = s.mode;
  r.fields["settling_time"] = s.settling_time;
  r.fields["switch_times"] = {{"u1", s.switch_times[0]}, {"u2", s.switch_times[1]}};
  r.fields["arcs"] = arcs;
  r.fields["admissible_modes"] = wheels_admissible_modes(b(0), b(1));
  r.fields["terminal_miss"] = s.terminal_miss;
  r.fields["costate0"] = std::vector<double>(s.costate0.data(), s.costate0.data() + 4);
  pmp_checks(r, s.terminal_miss);
  return r;
}

// Jets pitch or roll/yaw on the time-varying linear plant of section 1.7 (elliptic.hpp): an
// elliptic orbit (eq. 1.36 or the Kepler rate), a general inertia or the gravity gradient. model
// exact: the time-varying optimum; model seed: the seed's replacement (constant c = c(0), A = B = C),
// whose terminal_miss is its miss on the time-varying plant. Both carry the other in `constant_rate`
// or `time_varying`.
io::report elliptic_report(const std::string& axes, const std::string& crit, const std::string& model,
                           const elliptic_plant& plant, const std::vector<double>& x0v, double T) {
  const bool fuel = crit == "fuel", seed = model == "seed";
  io::report r;
  r.problem = "attitude";
  const auto& o = plant.body.orbit;
  auto comparison = [](const solve::summary& sm, double settling, double fuel_used, const std::string& mode,
                       double miss) {
    io::json j = {{"status", solve::to_string(sm.status)}};
    if (sm.status != solve::status::optimal) {
      j["reason"] = sm.reason;
      return j;
    }
    j.update({{"settling_time", settling}, {"fuel", fuel_used}, {"mode", mode}, {"terminal_miss", miss}});
    return j;
  };
  if (axes == "pitch") {
    const Eigen::Vector2d x0(x0v[0], x0v[1]);
    const auto e = fuel ? elliptic_pitch_fuel_optimal(plant, x0, T) : elliptic_pitch_time_optimal(plant, x0);
    const pitch_solution& s = seed ? e.constant_rate : e.exact;
    const pitch_solution& other = seed ? e.exact : e.constant_rate;
    const double miss = elliptic_pitch_apply(plant, x0, s.arcs).norm();
    const double other_miss = seed ? elliptic_pitch_apply(plant, x0, other.arcs).norm() : e.constant_rate_miss;
    const bool solved = record_outcome(r, s.summary, s.cost);
    if (solved) pitch_fields(r, s, miss);
    r.fields[seed ? "time_varying" : "constant_rate"] =
        comparison(other.summary, other.settling_time, other.fuel, other.mode, other_miss);
    if (s.min_settling_time > 0.0 && fuel) r.fields["min_settling_time"] = s.min_settling_time;
    r.fields["departure_rate"] = e.departure_rate;
  } else {
    const Eigen::Vector4d x0(x0v[0], x0v[1], x0v[2], x0v[3]);
    const auto e = fuel ? elliptic_roll_yaw_fuel_optimal(plant, x0, T) : elliptic_roll_yaw_time_optimal(plant, x0);
    const roll_yaw_solution& s = seed ? e.constant_rate : e.exact;
    const roll_yaw_solution& other = seed ? e.exact : e.constant_rate;
    const double other_miss = seed ? other.terminal_miss : e.constant_rate_miss;
    const bool solved = record_outcome(r, s.summary, s.cost);
    if (solved) {
      roll_yaw_fields(r, s);
      if (seed) {
        r.fields["terminal_miss"] = e.constant_rate_miss;
        pmp_checks(r, e.constant_rate_miss);
      }
    }
    r.fields[seed ? "time_varying" : "constant_rate"] =
        comparison(other.summary, other.settling_time, other.fuel, other.mode, other_miss);
    if (s.min_settling_time > 0.0) r.fields["min_settling_time"] = s.min_settling_time;
    r.fields["departure_rate"] = e.departure_rate;
  }
  warn_large_angles(r, x0v, axes == "pitch" ? std::initializer_list<int>{0} : std::initializer_list<int>{0, 2},
                    axes == "pitch" ? std::initializer_list<const char*>{"x5"}
                                    : std::initializer_list<const char*>{"x1", "x3"});
  const char* rate = o.model == orbit_rate_model::seed ? "seed" : "kepler";
  r.fields.update({{"actuator", "jets"}, {"axes", axes}, {"criterion", crit}, {"model", model},
                   {"plant", "linear, time-varying"}, {"c", o.c}, {"x0", x0v}, {"units", units},
                   {"eccentricity", o.eccentricity}, {"orbit_rate", rate}, {"perigee_time", o.perigee_time},
                   {"inertia_ratios", {plant.body.inertia_b, plant.body.inertia_c}},
                   {"gravity_gradient", plant.body.gravity_gradient}});
  if (fuel) r.fields["T"] = T;
  return r;
}

// The figures of a closed loop (jets or wheels) against its open-loop ones, and its trajectory.
void closed_loop_fields(io::report& r, const closed_loop_result& res, double sample_period, bool wheels) {
  r.fields["sample_period"] = sample_period;
  r.fields["settling_time"] = res.time;
  r.fields["fuel"] = res.fuel;
  if (wheels) r.fields["energy"] = res.energy;
  r.fields["solves"] = res.solves;
  r.fields["final_angle_error"] = res.angle_error;
  r.fields["final_rate_error"] = res.rate_error;
  r.fields["open_loop"] = {{"settling_time", res.open_loop_settling_time},
                           {"fuel", res.open_loop_fuel},
                           {"terminal_miss", res.open_loop_miss}};
  if (wheels) r.fields["open_loop"]["energy"] = res.open_loop_energy;
  io::table t{"trajectory", {"tau", "x1", "x2", "x3", "x4", "x5", "x6"}, {}};
  for (std::size_t j = 0; j < res.trajectory.tau.size(); ++j) {
    const vec6& x = res.trajectory.x[j];
    t.rows.push_back({res.trajectory.tau[j], x(0), x(1), x(2), x(3), x(4), x(5)});
  }
  r.tables.push_back(t);
}

struct six_axis_options {
  std::string crit, plant, loop, loop_model = "linearised";
  double c = 0.1, T = 0.0, sample_period = 0.05;
  rigid_body body;
};

// All six states (jets): the linear optimum of roll/yaw (eq. 1.9) and pitch (eq. 1.10), and, on
// the nonlinear plant (eqs. 1.4, 1.6), its open-loop miss at T or the closed loop that re-solves
// every sample period.
io::report six_axis_report(const six_axis_options& o, const std::vector<double>& x0v) {
  vec6 x0;
  for (int i = 0; i < 6; ++i) x0(i) = x0v[i];
  io::report r;
  r.problem = "attitude";
  warn_large_angles(r, x0v, {0, 2, 4}, {"x1", "x3", "x5"});
  r.fields = {{"actuator", "jets"}, {"axes", "all"},   {"criterion", o.crit}, {"plant", o.plant},
              {"loop", o.loop},     {"c", o.c},        {"x0", x0v},           {"units", units},
              {"inertia_ratios", {o.body.inertia_b, o.body.inertia_c}},
              {"eccentricity", o.body.orbit.eccentricity}, {"gravity_gradient", o.body.gravity_gradient}};
  if (o.loop == "closed") {
    closed_loop_options cl;
    cl.sample_period = o.sample_period;
    cl.model = o.loop_model == "spherical" ? loop_model::spherical : loop_model::linearised;
    r.fields["loop_model"] = o.loop_model;
    cl.plant.model = o.plant == "nonlinear" ? plant_model::nonlinear : plant_model::linearised;
    const auto res = o.crit == "fuel" ? closed_loop_fuel_optimal(o.body, x0, o.T, cl)
                                      : closed_loop_time_optimal(o.body, x0, cl);
    if (o.crit == "fuel") {
      r.fields["T"] = o.T;
      r.fields["time_optimal_fallbacks"] = res.time_optimal_fallbacks;
    }
    record_outcome(r, res.summary, o.crit == "fuel" ? res.fuel : res.time);
    closed_loop_fields(r, res, o.sample_period, false);
    return r;
  }
  // The linear optimum, both subsystems. loop_model linearised (the default): of the body's own
  // linearisation (the Jacobian of eq. 1.6 at rest on its orbit: general inertia, gravity gradient,
  // and on an elliptic orbit the time-varying rate and the pitch forcing -c'), solved exactly by
  // the time-varying solvers of section 1.7 (elliptic.hpp). spherical, or a body whose
  // linearisation is eqs. (1.9)-(1.10) (A = B = C, no gravity gradient, circular orbit): the seed's
  // eqs. (1.9)-(1.10) at the rate c, by the closed-form solvers.
  const bool seed_model =
      o.loop_model == "spherical" || (detail::spherical(o.body) && o.body.orbit.eccentricity == 0.0);
  r.fields["loop_model"] = o.loop_model;
  const bool fuel_problem = o.crit == "fuel";
  const Eigen::Vector4d x_ry = x0.head<4>();
  const Eigen::Vector2d x_p = x0.tail<2>();
  roll_yaw_solution ry;
  pitch_solution p;
  if (seed_model) {
    ry = fuel_problem ? roll_yaw_fuel_optimal(x_ry, o.c, o.T) : roll_yaw_time_optimal(x_ry, o.c);
    p = fuel_problem ? pitch_fuel_optimal(x0(4), x0(5), o.T) : pitch_time_optimal(x0(4), x0(5));
  } else {
    // (An axis at rest is settled at tau = 0: the solvers return that themselves.)
    const elliptic_plant plant = plant_from(o.body, 0.0);
    ry = fuel_problem ? elliptic_roll_yaw_fuel_optimal(plant, x_ry, o.T).exact
                      : elliptic_roll_yaw_time_optimal(plant, x_ry).exact;
    p = fuel_problem ? elliptic_pitch_fuel_optimal(plant, x_p, o.T).exact
                     : elliptic_pitch_time_optimal(plant, x_p).exact;
  }
  r.summary = combine_axes(ry.summary, p.summary);
  if (fuel_problem) {
    r.fields["T"] = o.T;
    const double minimum = std::max(ry.min_settling_time, p.min_settling_time);
    if (r.summary.status == solve::status::infeasible && minimum > 0.0) r.fields["min_settling_time"] = minimum;
  }
  const std::vector<jet_arc> arcs = merge_arcs(ry.arcs, p.arcs);
  const std::string mode = ry.mode.empty() && p.mode.empty() ? "" : ry.mode + " / " + p.mode;
  const double settling = fuel_problem ? o.T : std::max(ry.settling_time, p.settling_time);
  if (r.summary.status != solve::status::optimal) {
    r.cost = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  plant_options po;
  po.model = o.plant == "nonlinear" ? plant_model::nonlinear : plant_model::linearised;
  const auto resp = apply_open_loop(o.body, x0, arcs, po);
  double fuel = 0.0;
  for (const auto& a : arcs) fuel += a.duration * a.u.cwiseAbs().sum();
  r.cost = o.crit == "time" ? settling : fuel;
  io::json ja = io::json::array();
  for (const auto& a : arcs) ja.push_back({{"duration", a.duration}, {"u1", a.u(0)}, {"u2", a.u(1)}, {"u3", a.u(2)}});
  if (!mode.empty()) r.fields["mode"] = mode;
  r.fields["settling_time"] = settling;
  r.fields["fuel"] = fuel;
  r.fields["arcs"] = ja;
  r.fields["terminal_miss"] = resp.miss;
  r.fields["x_final"] = std::vector<double>(resp.x_final.data(), resp.x_final.data() + 6);
  if (resp.status != ode::status::completed) r.warnings.push_back("plant integration: " + resp.reason);
  pmp_checks(r, resp.miss);
  return r;
}
// The body of the six-state plant: inertia [A, B, C] (ratios to A), gravity gradient, orbit.
rigid_body read_body(io::key_reader& keys, double c, bool elliptic) {
  rigid_body body;
  const auto inertia = keys.has("inertia") ? keys.vector("inertia", 3, 1e-12, inf) : std::vector<double>{1, 1, 1};
  // Principal moments of a rigid body obey the triangle inequalities.
  for (int i = 0; i < 3; ++i)
    if (inertia[i] > inertia[(i + 1) % 3] + inertia[(i + 2) % 3])
      throw input_error("inertia", "attitude: 'inertia' [A, B, C] must satisfy the triangle inequalities of "
                                   "principal moments (each <= the sum of the other two), got [" +
                                       format_number(inertia[0]) + ", " + format_number(inertia[1]) + ", " +
                                       format_number(inertia[2]) + "]");
  body.inertia_b = inertia[1] / inertia[0];
  body.inertia_c = inertia[2] / inertia[0];
  body.gravity_gradient = keys.flag("gravity_gradient", false);
  body.orbit.c = c;
  const bool seed_rate = elliptic && keys.choice("orbit_rate", {"kepler", "seed"}, "kepler") == "seed";
  body.orbit.eccentricity = elliptic ? keys.number("eccentricity", 0.0, seed_rate ? 0.49 : 0.99, 0.0) : 0.0;
  body.orbit.perigee_time = elliptic ? keys.number("perigee_time", -inf, inf, 0.0) : 0.0;
  body.orbit.model = body.orbit.eccentricity == 0.0 ? orbit_rate_model::circular
                     : seed_rate                    ? orbit_rate_model::seed
                                                    : orbit_rate_model::kepler;
  body.validate();
  return body;
}

// All six states with reaction wheels (section 2.2): the linear wheel optima of eqs. (2.4)-(2.5)
// applied open loop to the wheel plant (nonlinear eqs. 1.4, 1.6 with the motors of eq. 2.1, or
// its Jacobian).
io::report wheels_all_report(const six_axis_options& o, const std::vector<double>& x0v, double k, bool gyroscopic) {
  vec6 x0;
  for (int i = 0; i < 6; ++i) x0(i) = x0v[i];
  wheeled_body plant;
  plant.body = o.body;
  plant.k = k;
  plant.gyroscopic_coupling = gyroscopic;
  io::report r;
  r.problem = "attitude";
  warn_large_angles(r, x0v, {0, 2, 4}, {"x1", "x3", "x5"});
  const Eigen::Vector2d b = wheels_initial_rates(x0.head<4>(), o.c);
  r.fields = {{"actuator", "wheels"}, {"axes", "all"}, {"criterion", o.crit}, {"plant", o.plant},
              {"loop", o.loop},       {"c", o.c},      {"k", k},              {"x0", x0v},
              {"inertia_ratios", {o.body.inertia_b, o.body.inertia_c}},
              {"gravity_gradient", o.body.gravity_gradient}, {"gyroscopic_coupling", gyroscopic},
              {"initial_body_rates", {b(0), b(1), x0(5)}},
              {"units", "normalised (eq. 2.6): tau = t / t_m, t_m = sqrt(A R_a / (K_t V0)); u = V / V0; "
                        "k = t_m K_t / (K_s I_w R_a); wheel speeds y = J / (K_s V0)"}};
  const bool energy = o.crit == "energy";
  if (energy) r.fields["T"] = o.T;
  plant_options po;
  po.model = o.plant == "nonlinear" ? plant_model::nonlinear : plant_model::linearised;
  if (o.loop == "closed") {
    closed_loop_options cl;
    cl.sample_period = o.sample_period;
    cl.plant = po;
    // The energy loop runs on past T to remove the plant's miss.
    if (energy) cl.max_time = std::max(cl.max_time, 2.0 * o.T);
    const auto res = energy ? closed_loop_wheels_min_energy(plant, x0, o.T, cl)
                            : closed_loop_wheels_time_optimal(plant, x0, cl);
    if (energy) r.fields["time_optimal_fallbacks"] = res.time_optimal_fallbacks;
    record_outcome(r, res.summary, energy ? res.energy : res.time);
    closed_loop_fields(r, res, o.sample_period, true);
    return r;
  }
  po.sample_step = 0.05;
  const auto s = wheels_open_loop(plant, x0, energy ? wheels_criterion::energy : wheels_criterion::time, o.T, po);
  if (!record_outcome(r, s.summary, energy ? s.linear_energy : s.settling_time)) return r;
  const auto& resp = s.response;
  r.fields["mode"] = s.mode;
  r.fields["settling_time"] = s.settling_time;
  r.fields["energy"] = resp.energy;
  if (energy) r.fields["linear_energy"] = s.linear_energy;
  r.fields["switch_times"] = {{"u1", s.switch_times[0]}, {"u2", s.switch_times[1]}, {"u3", s.switch_times[2]}};
  r.fields["terminal_miss"] = resp.miss;
  r.fields["x_final"] = std::vector<double>(resp.z_final.data(), resp.z_final.data() + 6);
  r.fields["wheel_speeds_final"] = std::vector<double>(resp.z_final.data() + 6, resp.z_final.data() + 9);
  pmp_checks(r, resp.miss);
  io::table t{"trajectory", {"tau", "x1", "x2", "x3", "x4", "x5", "x6", "y1", "y2", "y3"}, {}};
  for (std::size_t j = 0; j < resp.trajectory.tau.size(); ++j) {
    const vec6& x = resp.trajectory.x[j];
    const Eigen::Vector3d& y = resp.wheel_speeds[j];
    t.rows.push_back({resp.trajectory.tau[j], x(0), x(1), x(2), x(3), x(4), x(5), y(0), y(1), y(2)});
  }
  r.tables.push_back(t);
  return r;
}
}  // namespace

io::report solve_file(const io::json& doc) {
  io::key_reader keys(doc, "attitude");
  keys.ignore("problem");
  const std::string actuator = keys.choice("actuator", {"jets", "wheels"}, "jets");
  const bool wheels = actuator == "wheels";
  const std::string axes = keys.choice("axes", {"pitch", "roll_yaw", "all"}, "pitch");
  const std::string crit = wheels ? keys.choice("criterion", {"time", "energy"})
                                  : keys.choice("criterion", {"time", "fuel"});
  const std::string meth = keys.choice("method", {"closed_form", "shooting"}, "closed_form");
  const std::string model = keys.choice("model", {"exact", "seed"}, "exact");
  const std::size_t n = axes == "pitch" ? 2 : axes == "roll_yaw" ? 4 : 6;
  const auto x0 = keys.vector("x0", n, -inf, inf);
  const bool fixed_T = crit != "time";
  double T = 0.0;
  if (fixed_T) {
    T = keys.number("T", 0.0, inf);
    if (T == 0.0) throw_input_error("attitude", "T", "> 0", T);
  } else if (keys.has("T")) {
    throw input_error("T", "attitude: 'T' applies only to criterion: fuel or energy (the time-optimal "
                           "settling time is the result), got T with criterion: time");
  }
  auto only = [&](const std::string& key, bool applies, const std::string& where) {
    if (keys.has(key) && !applies)
      throw input_error(key, "attitude: '" + key + "' applies only to " + where);
  };
  // Jets on an elliptic orbit, with a general inertia or the gravity gradient: the time-varying
  // linear plant (section 1.7, elliptic.hpp) for pitch and roll/yaw.
  const bool time_varying = !wheels && axes != "all" &&
                            (keys.has("eccentricity") || keys.has("inertia") || keys.has("gravity_gradient"));
  only("c", axes != "pitch" || time_varying,
       "axes: roll_yaw or all (the pitch axis, eq. 1.10, does not depend on it on a circular orbit)");
  only("k", wheels, "actuator: wheels (the motor damping of eq. 2.6)");
  for (const char* key : {"plant", "loop", "sample_period"})
    only(key, axes == "all", "axes: all (the six-state nonlinear plant of eq. 1.6)");
  only("gyroscopic_coupling", wheels && axes == "all", "actuator: wheels, axes: all (the wheel plant of section 2.2)");
  for (const char* key : {"eccentricity", "orbit_rate", "perigee_time"})
    only(key, !wheels, "actuator: jets (the wheel models of eqs. 2.4-2.5 assume a circular orbit)");
  for (const char* key : {"inertia", "gravity_gradient"})
    only(key, !wheels || axes == "all", "actuator: jets, or wheels with axes: all (the rigid body of eq. 1.6)");
  for (const char* key : {"orbit_rate", "perigee_time"})
    only(key, keys.has("eccentricity"), "an elliptic orbit (with 'eccentricity')");
  only("loop_model", !wheels && axes == "all", "actuator: jets, axes: all, loop: closed");
  if (meth == "shooting" && model == "seed") throw_input_error("attitude", "model", "exact with method: shooting", "'seed'");
  if (wheels) {
    const double k = keys.number("k", 1e-6, 1e3, 1.0);
    const double c = axes != "pitch" ? keys.number("c", 0.0, 10.0, 0.1) : 0.0;
    if (axes == "all") {
      six_axis_options o;
      o.crit = crit;
      o.T = T;
      o.c = c;
      o.plant = keys.choice("plant", {"linear", "nonlinear"}, "linear");
      o.loop = keys.choice("loop", {"open", "closed"}, "open");
      o.sample_period = keys.number("sample_period", 1e-4, 100.0, 0.05);
      if (meth != "closed_form" || model != "exact")
        throw input_error("method", "attitude: actuator: wheels, axes: all uses the exact linear solvers (method: "
                                    "closed_form, model: exact)");
      o.body = read_body(keys, c, false);
      const bool gyroscopic = keys.flag("gyroscopic_coupling", false);
      keys.finish(accepted_keys);
      return wheels_all_report(o, x0, k, gyroscopic);
    }
    keys.finish(accepted_keys);
    return axes == "pitch" ? wheels_pitch_report(crit, meth, model, x0, T, k)
                           : wheels_roll_yaw_report(crit, meth, model, x0, c, T, k);
  }
  if (axes == "all") {
    six_axis_options o;
    o.crit = crit;
    o.T = T;
    o.c = keys.number("c", 0.0, 10.0, 0.1);
    o.plant = keys.choice("plant", {"linear", "nonlinear"}, "linear");
    o.loop = keys.choice("loop", {"open", "closed"}, "open");
    o.sample_period = keys.number("sample_period", 1e-4, 100.0, 0.05);
    if (keys.has("loop_model")) o.loop_model = keys.choice("loop_model", {"linearised", "spherical"}, "linearised");
    if (meth != "closed_form" || model != "exact")
      throw input_error("method", "attitude: axes: all uses the exact linear solvers (method: closed_form, "
                                  "model: exact)");
    o.body = read_body(keys, o.c, true);
    keys.finish(accepted_keys);
    return six_axis_report(o, x0);
  }
  if (time_varying) {
    if (meth != "closed_form")
      throw input_error("method", "attitude: the time-varying plant (eccentricity, inertia or gravity_gradient "
                                  "given) is solved by shooting from the constant-rate solution; leave 'method' out");
    elliptic_plant plant;
    plant.body = read_body(keys, keys.number("c", 0.0, 10.0, 0.1), true);
    keys.finish(accepted_keys);
    return elliptic_report(axes, crit, model, plant, x0, T);
  }
  const double c = axes == "roll_yaw" ? keys.number("c", 0.0, 10.0, 0.1) : 0.0;
  keys.finish(accepted_keys);
  // The pitch closed forms of the seed are exact: model seed and exact coincide there.
  return axes == "pitch" ? pitch_report(crit, meth, x0, T) : roll_yaw_report(crit, meth, model, x0, c, T);
}

std::vector<std::vector<std::string>> demo_rows() {
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const char* label, const char* method, double x5, double x6, double T,
                 const pitch_solution& s) {
    std::string detail;
    if (s.summary.status == solve::status::optimal) {
      detail.append("mode ").append(s.mode).append(", switches at");
      for (double t : s.switch_times) detail.append(" ").append(fmt(t, "%.10f"));
    } else {
      detail.append("minimum settling time ").append(fmt(s.min_settling_time, "%.4f"));
    }
    std::string x0;
    x0.append("(").append(fmt(x5)).append(", ").append(fmt(x6)).append(")");
    rows.push_back({label, method, x0, T > 0 ? fmt(T) : "-", solve::to_string(s.summary.status),
                    s.summary.status == solve::status::optimal ? fmt(s.cost, "%.12f") : "-", detail});
  };
  add("pitch, time-optimal", "closed form (1.20)", 0.3, -0.1, 0, pitch_time_optimal(0.3, -0.1));
  add("pitch, time-optimal", "shooting", 0.3, -0.1, 0, pitch_shooting(criterion::time, 0.3, -0.1));
  add("pitch, fuel-optimal", "closed form (1.30)", 0.3, -0.1, 2.0, pitch_fuel_optimal(0.3, -0.1, 2.0));
  add("pitch, fuel-optimal", "shooting", 0.3, -0.1, 2.0, pitch_shooting(criterion::fuel, 0.3, -0.1, 2.0));
  add("pitch, fuel-optimal", "closed form (1.30)", 0.3, 0.0, 0.5, pitch_fuel_optimal(0.3, 0.0, 0.5));
  // Roll/yaw, the initial angles of Fig. 1.9, c = 0.1.
  const Eigen::Vector4d x0(0.087, 0.0, 0.099, 0.0);
  auto add_ry = [&](const char* method, const roll_yaw_solution& s) {
    std::string detail;
    detail.append("mode ").append(s.mode).append(", u1 switches at");
    for (double t : s.switch_times[0]) detail.append(" ").append(fmt(t, "%.10f"));
    detail.append(", u2 at");
    for (double t : s.switch_times[1]) detail.append(" ").append(fmt(t, "%.10f"));
    detail.append(", exact-model miss ").append(fmt(s.terminal_miss, "%.1e"));
    rows.push_back({"roll/yaw, time-optimal, c = 0.1", method, "(0.087, 0, 0.099, 0)", "-",
                    solve::to_string(s.summary.status),
                    s.summary.status == solve::status::optimal ? fmt(s.cost, "%.12f") : "-", detail});
  };
  add_ry("exact (switching-time Newton)", roll_yaw_time_optimal(x0, 0.1));
  add_ry("seed, Appendix I.1 (first order in c)", roll_yaw_time_optimal(x0, 0.1, roll_yaw_model::seed));
  add_ry("shooting", roll_yaw_time_optimal_shooting(x0, 0.1));
  // Fuel, the initial angles of Fig. 1.14, T = 1.
  const Eigen::Vector4d x14(0.103, 0.0, 0.100, 0.0);
  auto add_fuel = [&](const char* method, const roll_yaw_solution& s) {
    add_ry(method, s);
    rows.back()[0] = "roll/yaw, fuel-optimal, c = 0.1";
    rows.back()[2] = "(0.103, 0, 0.100, 0)";
    rows.back()[3] = "1";
  };
  add_fuel("exact (costate Newton, dual-certified)", roll_yaw_fuel_optimal(x14, 0.1, 1.0));
  add_fuel("seed, Appendix I.2 (first order in c)", roll_yaw_fuel_optimal(x14, 0.1, 1.0, roll_yaw_model::seed));
  // Reaction wheels, k = 1.
  auto status_cost = [](const solve::summary& sm, double cost) {
    return std::vector<std::string>{solve::to_string(sm.status), sm.status == solve::status::optimal ? fmt(cost, "%.12f") : "-"};
  };
  auto push = [&](const std::string& label, const std::string& method, const std::string& x0s, const std::string& T,
                  const solve::summary& sm, double cost, const std::string& detail) {
    auto sc = status_cost(sm, cost);
    rows.push_back({label, method, x0s, T, sc[0], sc[1], detail});
  };
  for (auto m : {wheels_model::exact, wheels_model::seed}) {
    const auto w = wheels_pitch_energy_optimal(1.6, 0.0, 3.0, 1.0, m);
    push("wheels pitch, minimum energy, k = 1", m == wheels_model::exact ? "exact" : "seed, eqs. (2.33)-(2.36)",
         "(1.6, 0)", "3", w.summary, w.energy, "mode " + w.mode);
  }
  const Eigen::Vector4d x24(0.074, 0.013, 0.134, -0.007);
  for (auto m : {roll_yaw_model::exact, roll_yaw_model::seed}) {
    const auto w = wheels_time_optimal(x24, 1.0, 0.1, m);
    push("wheels roll/yaw, time-optimal, k = 1, c = 0.1",
         m == roll_yaw_model::exact ? "exact" : "seed, Appendix II.1", "(0.074, 0.013, 0.134, -0.007)", "-",
         w.summary, w.cost, "mode " + w.mode + ", exact-model miss " + fmt(w.terminal_miss, "%.1e"));
  }
  // Section 1.7: an elliptic orbit (e = 0.2, Kepler rate, mean c = 0.3), the time-varying optimum
  // beside the seed's constant-rate replacement.
  elliptic_plant ell;
  ell.body.orbit = {orbit_rate_model::kepler, 0.3, 0.2, 4.0};
  const auto et = elliptic_roll_yaw_time_optimal(ell, Eigen::Vector4d(0.087, 0.0, 0.099, 0.0));
  push("roll/yaw on an elliptic orbit, time-optimal (e = 0.2, c = 0.3)", "exact, time-varying (shooting)",
       "(0.087, 0, 0.099, 0)", "-", et.exact.summary, et.exact.cost,
       "mode " + et.exact.mode + "; constant-rate replacement " + fmt(et.constant_rate.settling_time, "%.6f") +
           ", its miss on the time-varying plant " + fmt(et.constant_rate_miss, "%.2e"));
  const auto ef = elliptic_pitch_fuel_optimal(ell, Eigen::Vector2d(0.2, -0.05), 1.5);
  push("pitch on an elliptic orbit, fuel-optimal (e = 0.2, c = 0.3)", "exact, time-varying (closed form)",
       "(0.2, -0.05)", "1.5", ef.exact.summary, ef.exact.cost,
       "constant-rate replacement fuel " + fmt(ef.constant_rate.fuel, "%.6f") + ", its miss " +
           fmt(ef.constant_rate_miss, "%.2e"));
  // The nonlinear plant (eqs. 1.4, 1.6): Fig. 1.9's x0 with the linear time-optimal control, open
  // and closed loop.
  vec6 x9;
  x9 << 0.087, 0.0, 0.099, 0.0, 0.090, 0.0;
  rigid_body body;
  body.orbit.c = 0.1;
  const auto lin = linear_time_optimal_control(x9, 0.1);
  const auto open = apply_open_loop(body, x9, lin.arcs);
  push("nonlinear plant, open loop (Fig. 1.9)", "linear time-optimal control", "(0.087, 0, 0.099, 0, 0.090, 0)", "-",
       lin.summary, lin.settling_time, "nonlinear miss |x(T)| " + fmt(open.miss, "%.2e"));
  const auto closed = closed_loop_time_optimal(body, x9);
  push("nonlinear plant, closed loop (Fig. 1.9)", "re-solve every 0.05", "(0.087, 0, 0.099, 0, 0.090, 0)", "-",
       closed.summary, closed.time,
       std::to_string(closed.solves) + " solves, fuel " + fmt(closed.fuel, "%.4f") + " (open loop " +
           fmt(closed.open_loop_fuel, "%.4f") + "), final error " + fmt(std::max(closed.angle_error, closed.rate_error), "%.1e"));
  // Fuel, closed loop, from Fig. 1.14's x0 with T = 1.
  vec6 x14n;
  x14n << 0.103, 0.0, 0.100, 0.0, 0.100, 0.0;
  const auto fuel_loop = closed_loop_fuel_optimal(body, x14n, 1.0);
  push("nonlinear plant, fuel closed loop (Fig. 1.14)", "re-solve T - tau every 0.05", "(0.103, 0, 0.100, 0, 0.100, 0)",
       "1", fuel_loop.summary, fuel_loop.fuel,
       "settled at " + fmt(fuel_loop.time, "%.4f") + ", " + std::to_string(fuel_loop.solves) + " solves (" +
           std::to_string(fuel_loop.time_optimal_fallbacks) + " time-optimal), open-loop fuel " +
           fmt(fuel_loop.open_loop_fuel, "%.4f"));
  // Reaction wheels on the nonlinear plant: Fig. 2.4's x0, k = 1.
  vec6 x24n;
  x24n << 0.074, 0.013, 0.134, -0.007, 0.100, 0.000;
  wheeled_body wheels;
  wheels.body = body;
  const auto wl = wheels_open_loop(wheels, x24n, wheels_criterion::time);
  push("wheels, nonlinear plant, open loop (Fig. 2.4)", "linear time-optimal wheel controls",
       "(0.074, 0.013, 0.134, -0.007, 0.100, 0)", "-", wl.summary, wl.settling_time,
       "mode " + wl.mode + ", nonlinear miss |x(T)| " + fmt(wl.response.miss, "%.2e"));
  const auto wc = closed_loop_wheels_time_optimal(wheels, x24n);
  push("wheels, nonlinear plant, closed loop (Fig. 2.4)", "re-solve every 0.05 with b = L x + y / k",
       "(0.074, 0.013, 0.134, -0.007, 0.100, 0)", "-", wc.summary, wc.time,
       std::to_string(wc.solves) + " solves, energy " + fmt(wc.energy, "%.4f") + " (open loop " +
           fmt(wc.open_loop_energy, "%.4f") + "), final error " + fmt(std::max(wc.angle_error, wc.rate_error), "%.1e"));
  const auto we = closed_loop_wheels_min_energy(wheels, x24n, 3.0);
  push("wheels, nonlinear plant, minimum-energy closed loop (Fig. 2.4)", "re-solve T - tau every 0.05 with b = L x + y / k",
       "(0.074, 0.013, 0.134, -0.007, 0.100, 0)", "3", we.summary, we.energy,
       "settled at " + fmt(we.time, "%.4f") + ", " + std::to_string(we.solves) + " solves (" +
           std::to_string(we.time_optimal_fallbacks) + " time-optimal), open-loop energy " +
           fmt(we.open_loop_energy, "%.4f") + " (miss " + fmt(we.open_loop_miss, "%.2e") + "), final error " +
           fmt(std::max(we.angle_error, we.rate_error), "%.1e"));
  return rows;
}

}  // namespace primer::attitude
