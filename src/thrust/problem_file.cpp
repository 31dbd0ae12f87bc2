#include "primer/thrust/problem_file.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "primer/error.hpp"
#include "primer/thrust/formulation_shooting.hpp"
#include "primer/thrust/max_radius.hpp"

namespace primer::thrust {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double two_pi = 6.283185307179586;
constexpr const char* context = "limited_thrust";
const std::vector<std::string> accepted_keys = {"problem",       "criterion",    "formulation",   "a",
                                                "c",             "initial_orbit", "target_orbit", "initial_state",
                                                "duration",      "polar_angle",  "throttle"};
const char* units = "r* the initial radius, g* the field there: time sqrt(r*/g*) (2 pi = one period of the unit "
                    "circle), velocity sqrt(r* g*), mass the departure mass (seed 002, section 2)";

// A polar point with the seed's multipliers (up to a positive factor), at time t.
using point_at = std::function<polar_point(double)>;

// The trajectory in the seed's polar variables: t, r, theta, u_r, u_theta, mass, the thrust angle
// psi along the primer vector (eq. 3.4) above the local horizon, unwrapped so that a fast turn
// through 180 degrees shows as one, Hbar_1 (eq. 3.5) and the throttle (eq. 3.6).
io::table trajectory(const point_at& at, double tf, double c) {
  io::table t{"trajectory", {"t", "r", "theta", "u_r", "u_theta", "mass", "psi", "Hbar_1", "throttle"}, {}};
  constexpr int samples = 400;
  double psi_prev = 0.0;
  for (int k = 0; k <= samples; ++k) {
    const polar_point p = at(tf * k / samples);
    const double h1 = polar_h1_max(p.x, p.lambda, c);
    double psi = std::atan2(p.lambda(polar::u_r), p.lambda(polar::u_theta));
    if (k > 0) psi -= two_pi * std::round((psi - psi_prev) / two_pi);
    psi_prev = psi;
    t.rows.push_back({p.t, p.x(polar::r), p.x(polar::theta), p.x(polar::u_r), p.x(polar::u_theta),
                      1.0 / p.x(polar::mu), psi, h1, h1 > 0.0 ? 1.0 : 0.0});
  }
  return t;
}

// gnuplot's conic r(t) = p / (1 + e cos(t - w)) of an orbit with its pericentre at polar angle w.
std::string conic(const orbit_spec& o, double w) {
  const double p = o.k() * o.k();
  return "(" + format_number(p) + " / (1 + " + format_number(o.eccentricity()) + " * cos(t - " + format_number(w) +
         ")))";
}

// Polar angle of the pericentre of the orbit through a state: e cos f = k^2 / r - 1, e sin f = k u_r.
double pericentre_angle(const vec5& x) {
  const double k = x(polar::r) * x(polar::u_theta);
  return x(polar::theta) - std::atan2(k * x(polar::u_r), k * k / x(polar::r) - 1.0);
}

// The figures of a transfer: the path in the plane with the thrust arcs marked over the two
// orbits, and Hbar_1, the thrust angle psi and the mass against time (from trajectory.csv).
std::vector<io::plot> transfer_plots(const orbit_spec& from, double from_w, const orbit_spec& to, double to_w) {
  const std::string head = "set terminal pngcairo size 900,900 noenhanced font ',11'\nset datafile separator ','\n";
  io::plot path{"trajectory", head + "set output 'trajectory.png'\nset size ratio -1\nset grid\n"
                "set title 'limited thrust: the transfer (thrust arcs red, coasts blue)'\n"
                "set xlabel 'x = r cos theta'\nset ylabel 'y = r sin theta'\nset key outside bottom\n"
                "plot sample [t=0:2*pi] '+' using (" + conic(from, from_w) + " * cos(t)):(" + conic(from, from_w) +
                " * sin(t)) with lines dt 2 lc rgb 'gray50' title 'initial orbit', \\\n"
                "     [t=0:2*pi] '+' using (" + conic(to, to_w) + " * cos(t)):(" + conic(to, to_w) +
                " * sin(t)) with lines dt 2 lc rgb 'black' title 'target orbit', \\\n"
                "     'trajectory.csv' skip 1 using ($2 * cos($3)):($2 * sin($3)) with lines lw 1 lc rgb 'blue' "
                "title 'coast', \\\n"
                "     '' skip 1 using ($9 > 0.5 ? $2 * cos($3) : 1/0):($2 * sin($3)) with lines lw 3 lc rgb 'red' "
                "title 'thrust'\n"};
  io::plot signals{"signals", head + "set output 'signals.png'\nset multiplot layout 3,1\nset grid\nset xlabel 't'\n"
                   "set ylabel 'Hbar_1 (eq. 3.5)'\nplot 'trajectory.csv' skip 1 using 1:8 with lines lw 2 notitle, "
                   "0 with lines lc rgb 'black' notitle\n"
                   "set ylabel 'thrust angle psi (deg)'\nplot 'trajectory.csv' skip 1 using 1:($9 > 0.5 ? $7 * 180 / pi : "
                   "1/0) with lines lw 2 notitle\n"
                   "set ylabel 'mass M / M(0)'\nplot 'trajectory.csv' skip 1 using 1:6 with lines lw 2 notitle\n"
                   "unset multiplot\n"};
  return {path, signals};
}

// `duration` / `polar_angle`: `free` or a number in (0, hi].
std::optional<double> free_or_number(io::key_reader& keys, const io::json& doc, const std::string& key, double hi) {
  if (!doc.contains(key) || (doc.at(key).is_string() && doc.at(key).get<std::string>() == "free")) {
    keys.ignore(key);
    return std::nullopt;
  }
  if (!doc.at(key).is_number()) {
    keys.ignore(key);
    throw_input_error(context, key, "'free' or a number in (0, " + format_number(hi) + "]", doc.at(key).dump());
  }
  const double v = keys.number(key, 0.0, hi);
  if (!(v > 0.0)) throw_input_error(context, key, "'free' or a number in (0, " + format_number(hi) + "]", v);
  return v;
}

// The formulations of sections 6 and 7 (thrust/formulation_shooting.hpp).
bool canonical(const std::string& form) { return form == "psi_state" || form == "orbital_linear"; }
canonical_formulation canonical_of(const std::string& form) {
  return form == "psi_state" ? canonical_formulation::psi_state : canonical_formulation::orbital_linear;
}

// The quality of a shot in F (its own shooting residual and invariants) and the polar comparison;
// the trajectory table from F's points mapped to polar. Returns min Hbar_1 over the samples.
double add_shot(io::report& r, const formulation_shot& s, double c) {
  r.fields["stages"] = s.stages;
  r.fields["start"] = s.start;  // the start whose extremal is reported
  r.fields["switch_times"] = s.switch_times;
  const bool psi = s.formulation == canonical_formulation::psi_state;
  io::json checks = {{"boundary_residual", s.summary.residual_norm},
                     {"boundary_residuals", std::vector<double>(s.boundary_residuals.data(),
                                                                s.boundary_residuals.data() + s.boundary_residuals.size())},
                     {"max_condition_violation", s.summary.max_condition_violation},
                     {"switching_residual", s.summary.switching_residual}};
  if (psi) {
    checks["hamiltonian"] = s.hamiltonian;  // H of (6.5)
    checks["hamiltonian_drift"] = s.hamiltonian_drift;
    checks["lambda_theta"] = s.lambda_theta;
  } else {
    checks["K"] = s.hamiltonian;  // (7.3): -lambda_theta
    checks["K_drift"] = s.hamiltonian_drift;
    checks["Lambda_t"] = s.lambda_t;  // (7.2): -H
    checks["Lambda_t_drift"] = s.lambda_t_drift;
  }
  r.fields["pmp_checks"] = checks;
  r.fields["polar_comparison"] = {{"status", solve::to_string(s.polar_status)},
                                  {"cost", s.polar_cost},
                                  {"difference", s.cost_difference}};
  r.tables.push_back(trajectory([&](double t) { return polar_at(s, t); }, s.duration, c));
  double smin = inf;
  for (const auto& row : r.tables.back().rows) smin = std::min(smin, row[7]);
  return smin;
}

// The input fields of a maximum-radius report, whatever the formulation.
io::json max_radius_fields(const max_radius_problem& pb, const std::string& form, const std::string& throttle,
                           const orbit_spec& initial, const std::string& angle,
                           const std::vector<std::string>& stages) {
  return {{"criterion", "final_radius"},
          {"objective", "maximise final_radius (the seed's Mayer cost J = -r(b))"},
          {"formulation", form},
          {"throttle", throttle},
          {"a", pb.engine.a},
          {"c", pb.engine.c},
          {"mass_rate", pb.engine.a / pb.engine.c},
          {"initial_orbit", {{"apocenter", initial.alpha()}, {"pericenter", initial.beta()}}},
          {"target_orbit", "circular"},
          {"duration", pb.tf},
          {"polar_angle", angle},
          {"units", units},
          {"stages", stages}};
}

// Bryson and Ho's maximum radius shot in psi_state or orbital_linear.
io::report canonical_max_radius_report(const max_radius_problem& pb, const std::string& form,
                                       const std::string& throttle, const orbit_spec& initial,
                                       const std::string& angle) {
  const formulation_shot s = shoot_max_radius(pb, canonical_of(form));
  io::report r;
  r.problem = context;
  r.summary = s.summary;
  r.fields = max_radius_fields(pb, form, throttle, initial, angle, s.stages);
  const bool solved = s.summary.status == solve::status::optimal;
  r.cost = solved ? s.final_radius : std::numeric_limits<double>::quiet_NaN();
  if (!solved) return r;
  const double smin = add_shot(r, s, pb.engine.c);
  r.fields["pmp_checks"]["min_Hbar_1"] = smin;
  if (!(smin > 0.0) || !s.switch_times.empty()) {
    r.summary.status = solve::status::not_converged;
    r.summary.reason = "the extremal found cuts the engine off (min Hbar_1 = " + format_number(smin) +
                       "): not the always-on maximum-radius solution";
    r.cost = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.fields["final_radius"] = s.final_radius;
  r.fields["final_mass"] = s.final_mass;
  r.fields["burns"] = io::json::array({{{"start", 0.0}, {"end", pb.tf}, {"delta_v", pb.engine.c * std::log(1.0 / s.final_mass)}}});
  r.fields["polar_angle_travelled"] = s.polar_angle;
  r.plots = transfer_plots(initial, 0.0, orbit_spec::circle(s.final_radius), 0.0);
  return r;
}

// Bryson and Ho's maximum radius (thrust/max_radius.hpp).
io::report max_radius_report(const io::json& doc, io::key_reader& keys, const std::string& form,
                             const std::string& throttle) {
  max_radius_problem pb;
  pb.engine.a = keys.number("a", 1e-9, 1e3, pb.engine.a);
  pb.engine.c = keys.number("c", 1e-9, 1e6, pb.engine.c);
  keys.ignore("initial_orbit");
  const orbit_spec initial = read_orbit(doc, "initial_orbit");
  if (!initial.is_circle())
    throw_input_error(context, "initial_orbit", "a circle (apocenter = pericenter) for criterion final_radius",
                      "apocenter " + format_number(initial.alpha()) + ", pericenter " + format_number(initial.beta()));
  pb.r0 = initial.beta();
  keys.ignore("target_orbit");
  if (!doc.contains("target_orbit") || !doc.at("target_orbit").is_string() ||
      doc.at("target_orbit").get<std::string>() != "circular")
    throw_input_error(context, "target_orbit", "'circular' (radius free) for criterion final_radius",
                      doc.contains("target_orbit") ? doc.at("target_orbit").dump() : std::string("nothing"));
  keys.ignore("duration");
  if (!doc.contains("duration") || !doc.at("duration").is_number())
    throw_input_error(context, "duration", "a number > 0 for criterion final_radius",
                      doc.contains("duration") ? doc.at("duration").dump() : std::string("nothing"));
  pb.tf = keys.number("duration", 1e-6, 1e4);
  const std::string angle = keys.choice("polar_angle", {"free"}, "free");
  if (keys.has("initial_state"))
    throw_input_error(context, "initial_state", "absent for criterion final_radius (it departs from the circle)",
                      "a state");
  keys.finish(accepted_keys);
  pb.formulation = form == "huv" ? formulation::huv : formulation::polar;
  pb.validate();
  if (canonical(form)) return canonical_max_radius_report(pb, form, throttle, initial, angle);

  const max_radius_solution s = solve_max_radius(pb);
  io::report r;
  r.problem = context;
  r.summary = s.summary;
  bool solved = s.summary.status == solve::status::optimal;
  // always_on asks for full thrust throughout: the maximum principle gives it here only when
  // Hbar_1 > 0 along the whole extremal, which is checked rather than imposed.
  if (solved && throttle == "always_on" && !(s.min_switching > 0.0)) {
    r.summary.status = solve::status::not_converged;
    r.summary.reason = "the extremal found cuts the engine off (min Hbar_1 = " + format_number(s.min_switching) +
                       "); full thrust throughout is not optimal";
    solved = false;
  }
  r.cost = solved ? s.final_radius : std::numeric_limits<double>::quiet_NaN();
  r.fields = max_radius_fields(pb, form, throttle, initial, angle, s.stages);
  if (!solved) return r;
  const bool full = s.min_switching > 0.0;
  if (!full)
    r.warnings.push_back("the extremal cuts the engine off somewhere (min Hbar_1 < 0): its burns are not resolved "
                         "by this solver; see trajectory.csv's throttle column");
  r.fields["final_radius"] = s.final_radius;
  r.fields["final_mass"] = s.final_mass;
  r.fields["burns"] = io::json::array();
  if (full)
    r.fields["burns"].push_back({{"start", 0.0}, {"end", pb.tf}, {"delta_v", pb.engine.c * std::log(1.0 / s.final_mass)}});
  r.fields["switch_times"] = io::json::array();
  r.fields["polar_angle_travelled"] = polar_at(s, pb.tf).x(polar::theta);
  r.fields["pmp_checks"] = {{"residual_norm", s.summary.residual_norm},
                            {"hamiltonian_drift", s.summary.hamiltonian_drift},
                            {"max_condition_violation", s.summary.max_condition_violation},
                            {"min_Hbar_1", s.min_switching},
                            {"hamiltonian", s.hamiltonian}};
  r.tables.push_back(trajectory([&](double t) { return polar_at(s, t); }, pb.tf, pb.engine.c));
  r.plots = transfer_plots(initial, 0.0, orbit_spec::circle(s.final_radius), 0.0);
  return r;
}

// The input fields of an orbit-transfer report, whatever the formulation.
io::json transfer_fields(const orbit_transfer_problem& pb, const std::string& criterion, const std::string& form,
                         const std::string& throttle, const std::vector<std::string>& stages) {
  auto orbit_json = [](const orbit_spec& o) {
    return io::json{{"apocenter", o.alpha()}, {"pericenter", o.beta()}, {"energy", o.q()}, {"angular_momentum", o.k()}};
  };
  io::json f = {{"criterion", criterion},
                {"objective", criterion == "energy" ? "minimise (1/2) int |u|^2 dt with |u| <= a (u the thrust over "
                                                      "the reference weight)"
                                                    : "minimise the propellant 1 - M(b)/M(a) (eqs. 3.16-3.17)"},
                {"formulation", form},
                {"throttle", throttle},
                {"a", pb.engine.a},
                {"c", pb.engine.c},
                {"target_orbit", orbit_json(pb.target_orbit)},
                {"duration_given", pb.duration.has_value()},
                {"polar_angle_given", pb.polar_angle.has_value()},
                {"units", units},
                {"stages", stages}};
  if (pb.initial_state)
    f["initial_state"] = {{"r", pb.initial_state->r}, {"theta", pb.initial_state->theta},
                          {"u_r", pb.initial_state->u_r}, {"u_theta", pb.initial_state->u_theta}};
  else
    f["initial_orbit"] = orbit_json(pb.initial_orbit);
  return f;
}

// A fixed departure state is drawn with its osculating orbit (bound: energy < 0).
orbit_spec drawn_departure(const orbit_transfer_problem& pb) {
  if (!pb.initial_state) return pb.initial_orbit;
  const auto& d = *pb.initial_state;
  const double q = 0.5 * (d.u_r * d.u_r + d.u_theta * d.u_theta) - 1.0 / d.r;
  return q < 0.0 ? orbit_spec::from_energy_momentum(q, d.r * d.u_theta) : orbit_spec::circle(d.r);
}

// Minimum fuel shot in psi_state or orbital_linear (shoot_fuel names the field of an uncovered
// case).
io::report canonical_fuel_report(const orbit_transfer_problem& pb, const std::string& form) {
  const formulation_shot s = shoot_fuel(pb, canonical_of(form));
  io::report r;
  r.problem = context;
  r.summary = s.summary;
  const bool solved = s.summary.status == solve::status::optimal;
  r.cost = solved ? s.cost : std::numeric_limits<double>::quiet_NaN();
  r.fields = transfer_fields(pb, "fuel", form, "bang_bang", s.stages);
  if (!solved) return r;
  add_shot(r, s, pb.engine.c);
  r.fields["final_mass"] = s.final_mass;
  r.fields["delta_v"] = pb.engine.c * std::log(1.0 / s.final_mass);
  r.fields["final_radius"] = s.final_radius;
  r.fields["duration"] = s.duration;
  r.fields["polar_angle"] = s.polar_angle;
  r.fields["departure_true_anomaly"] = s.departure_true_anomaly;
  io::json burns = io::json::array();
  for (const auto& b : s.burns) burns.push_back({{"start", b.start}, {"end", b.end}, {"delta_v", b.delta_v}});
  r.fields["burns"] = burns;
  r.plots = transfer_plots(drawn_departure(pb), pericentre_angle(polar_at(s, 0.0).x), pb.target_orbit,
                           pericentre_angle(polar_at(s, s.duration).x));
  return r;
}

// Minimum fuel or minimum energy between two coplanar orbits (thrust/orbit_transfer.hpp).
io::report transfer_report(const io::json& doc, io::key_reader& keys, const std::string& criterion,
                           const std::string& form, const std::string& throttle) {
  const bool energy = criterion == "energy";
  if (energy && form != "polar")
    throw_input_error(context, "formulation", "'polar' for criterion energy (the orbit-transfer solver shoots in "
                      "the polar coordinates of section 3; psi_state and orbital_linear cover fuel and final_radius)",
                      "'" + form + "'");
  if (!energy && form != "polar" && !canonical(form))
    throw_input_error(context, "formulation", "'polar', 'psi_state' or 'orbital_linear' for criterion fuel", "'" + form + "'");
  if (throttle != "bang_bang")
    throw_input_error(context, "throttle",
                      energy ? "'bang_bang' (the default) for criterion energy (the throttle is the maximiser "
                               "sat(sigma), with coasts where it is 0 and full thrust where it saturates)"
                             : "'bang_bang' for criterion fuel (the coasts are the point)",
                      "'" + throttle + "'");
  orbit_transfer_problem pb;
  if (energy) pb.criterion = transfer_criterion::energy;
  pb.engine.a = keys.number("a", 1e-9, 1e3, pb.engine.a);
  pb.engine.c = keys.number("c", 1e-9, 1e6, pb.engine.c);
  keys.ignore("initial_orbit");
  keys.ignore("initial_state");
  if (keys.has("initial_state")) {
    if (keys.has("initial_orbit"))
      throw_input_error(context, "initial_state", "given without initial_orbit (a fixed departure state replaces it)",
                        "both");
    if (!doc.at("initial_state").is_object())
      throw_input_error(context, "initial_state", "a mapping {r, theta, u_r, u_theta}", doc.at("initial_state").dump());
    io::key_reader s(doc.at("initial_state"), context, "initial_state");
    departure_state d;
    d.r = s.number("r", 1e-6, 1e6);
    d.theta = s.number("theta", -inf, inf);
    d.u_r = s.number("u_r", -1e3, 1e3);
    d.u_theta = s.number("u_theta", 1e-9, 1e3);
    s.finish({"r", "theta", "u_r", "u_theta"});
    pb.initial_state = d;
  } else {
    pb.initial_orbit = read_orbit(doc, "initial_orbit");
  }
  keys.ignore("target_orbit");
  pb.target_orbit = read_orbit(doc, "target_orbit");
  pb.duration = free_or_number(keys, doc, "duration", 1e4);
  pb.polar_angle = free_or_number(keys, doc, "polar_angle", 1e4);
  keys.finish(accepted_keys);
  pb.validate();
  if (canonical(form)) return canonical_fuel_report(pb, form);

  const orbit_transfer_solution s = solve_orbit_transfer(pb);
  io::report r;
  r.problem = context;
  r.summary = s.summary;
  const bool solved = s.summary.status == solve::status::optimal;
  r.cost = solved ? s.cost : std::numeric_limits<double>::quiet_NaN();
  r.fields = transfer_fields(pb, criterion, form, throttle, s.stages);
  r.fields["impulsive_delta_v"] = s.impulsive_delta_v;
  if (!solved) return r;
  io::json burns = io::json::array();
  for (const auto& b : s.burns) burns.push_back({{"start", b.start}, {"end", b.end}, {"delta_v", b.delta_v}});
  const vec5 xf = s.extremal.flow.state(s.duration).head<5>();
  r.fields["final_mass"] = s.final_mass;
  r.fields["delta_v"] = s.delta_v;
  r.fields["final_radius"] = xf(polar::r);
  r.fields["duration"] = s.duration;
  r.fields["polar_angle"] = s.polar_angle;
  r.fields["departure_true_anomaly"] = s.departure_true_anomaly;
  r.fields["burns"] = burns;
  io::json saturated = io::json::array();
  for (const auto& b : s.saturated_arcs)
    saturated.push_back({{"start", b.start}, {"end", b.end}, {"delta_v", b.delta_v}});
  r.fields["saturated_arcs"] = saturated;
  if (energy) r.fields["propellant"] = 1 - s.final_mass;
  r.fields["switch_times"] = s.switch_times;
  const auto& k = s.checks;
  r.fields["pmp_checks"] = {{"boundary_residual", k.boundary_residuals.norm()},
                            {"hamiltonian", k.hamiltonian},
                            {"hamiltonian_drift", k.hamiltonian_drift},
                            {"lambda_theta", k.lambda_theta},
                            {"max_condition_violation", k.max_condition_violation},
                            {"dense_max_condition_violation", k.dense_max_condition_violation},
                            {"switching_residual", k.switching_residual},
                            {"departure_switching", k.departure_switching}};
  // The seed's multipliers from the engine's Lagrange costate (orbit_transfer.hpp): lambda_mu =
  // p_mu - 1 / mu^2, the rest as they are (a positive factor apart).
  auto at = [&](double t) {
    const auto z = s.extremal.flow.state(std::clamp(t, 0.0, s.duration));
    polar_point p;
    p.t = t;
    p.x = z.head<5>();
    p.lambda = z.tail<5>();
    p.lambda(polar::mu) -= 1.0 / (p.x(polar::mu) * p.x(polar::mu));
    return p;
  };
  r.tables.push_back(trajectory(at, s.duration, pb.engine.c));
  r.plots = transfer_plots(drawn_departure(pb), pericentre_angle(s.x0), pb.target_orbit, pericentre_angle(xf));
  return r;
}

}  // namespace

orbit_spec read_orbit(const io::json& doc, const std::string& key) {
  if (!doc.contains(key) || !doc.at(key).is_object())
    throw_input_error(context, key, "a mapping {apocenter, pericenter} or {energy, angular_momentum}",
                      doc.contains(key) ? doc.at(key).dump() : std::string("nothing"));
  const io::json& o = doc.at(key);
  io::key_reader keys(o, context, key);
  orbit_spec out;
  if (o.contains("apocenter") || o.contains("pericenter")) {
    const double alpha = keys.number("apocenter", -inf, inf);
    const double beta = keys.number("pericenter", -inf, inf);
    keys.finish({"apocenter", "pericenter"});
    out = orbit_spec::apsides(alpha, beta);
  } else {
    const double q = keys.number("energy", -inf, inf);
    const double k = keys.number("angular_momentum", -inf, inf);
    keys.finish({"energy", "angular_momentum"});
    out = orbit_spec::from_energy_momentum(q, k);
  }
  out.validate(key);
  return out;
}

io::report solve_file(const io::json& doc) {
  io::key_reader keys(doc, context);
  keys.ignore("problem");
  const std::string criterion = keys.choice("criterion", {"fuel", "energy", "final_radius"});
  const std::string form = keys.choice("formulation", {"polar", "huv", "psi_state", "orbital_linear"}, "polar");
  const std::string throttle = keys.choice("throttle", {"bang_bang", "always_on"}, "bang_bang");
  return criterion == "final_radius" ? max_radius_report(doc, keys, form, throttle)
                                     : transfer_report(doc, keys, criterion, form, throttle);
}

}  // namespace primer::thrust
