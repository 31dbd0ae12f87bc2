#include "primer/thrust/problem_file.hpp"

#include <cmath>
#include <limits>

#include "primer/error.hpp"
#include "primer/thrust/max_radius.hpp"

namespace primer::thrust {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr const char* context = "limited_thrust";
const std::vector<std::string> accepted_keys = {"problem",      "criterion", "formulation", "a",          "c",
                                                "initial_orbit", "target_orbit", "duration", "polar_angle",
                                                "throttle"};

// The trajectory of a solved maximum-radius transfer, in the seed's polar variables and multipliers.
io::table trajectory(const max_radius_solution& s, double tf, double c) {
  io::table t{"trajectory", {"t", "r", "theta", "u_r", "u_theta", "mass", "psi", "Hbar_1", "throttle"}, {}};
  constexpr int samples = 200;
  constexpr double two_pi = 6.283185307179586;
  double psi_prev = 0.0;
  for (int k = 0; k <= samples; ++k) {
    const polar_point p = polar_at(s, tf * k / samples);
    const double h1 = polar_h1_max(p.x, p.lambda, c);
    // The thrust along the primer vector (eq. 3.4), psi above the local horizon, unwrapped so that
    // a fast turn through 180 degrees shows as one.
    double psi = std::atan2(p.lambda(polar::u_r), p.lambda(polar::u_theta));
    if (k > 0) psi -= two_pi * std::round((psi - psi_prev) / two_pi);
    psi_prev = psi;
    t.rows.push_back({p.t, p.x(polar::r), p.x(polar::theta), p.x(polar::u_r), p.x(polar::u_theta),
                      1.0 / p.x(polar::mu), psi, h1, h1 > 0.0 ? 1.0 : 0.0});
  }
  return t;
}

// gnuplot's conic r(theta) = p / (1 + e cos(theta - w)) of an orbit with its perigee at w.
std::string conic(const apse_radii& o, double w) {
  const double p = 2.0 * o.apocenter * o.pericenter / (o.apocenter + o.pericenter);
  const double e = (o.apocenter - o.pericenter) / (o.apocenter + o.pericenter);
  return "(" + format_number(p) + " / (1 + " + format_number(e) + " * cos(t - " + format_number(w) + ")))";
}

// The figures of a transfer: the path in the plane with the thrust arcs marked over the two
// orbits, and the switching function Hbar_1, the thrust angle psi and the mass against time
// (from trajectory.csv: t, r, theta, u_r, u_theta, mass, psi, Hbar_1, throttle).
std::vector<io::plot> transfer_plots(const apse_radii& from, const apse_radii& to, double to_perigee) {
  const std::string head = "set terminal pngcairo size 900,900 noenhanced font ',11'\nset datafile separator ','\n";
  io::plot path{"trajectory", head + "set output 'trajectory.png'\nset size ratio -1\nset grid\n"
                "set title 'limited thrust: the transfer (thrust arcs red, coasts blue)'\n"
                "set xlabel 'x = r cos theta'\nset ylabel 'y = r sin theta'\nset key outside bottom\n"
                "plot sample [t=0:2*pi] '+' using (" + conic(from, 0.0) + " * cos(t)):(" + conic(from, 0.0) +
                " * sin(t)) with lines dt 2 lc rgb 'gray50' title 'initial orbit', \\\n"
                "     [t=0:2*pi] '+' using (" + conic(to, to_perigee) + " * cos(t)):(" + conic(to, to_perigee) +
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

}  // namespace

apse_radii read_orbit(const io::json& doc, const std::string& key) {
  if (!doc.contains(key) || !doc.at(key).is_object())
    throw_input_error(context, key, "a mapping {apocenter, pericenter} or {energy, angular_momentum}",
                      doc.contains(key) ? doc.at(key).dump() : std::string("nothing"));
  const io::json& o = doc.at(key);
  io::key_reader keys(o, context, key);
  apse_radii out;
  if (o.contains("apocenter") || o.contains("pericenter")) {
    out.pericenter = keys.number("pericenter", 1e-6, 1e6);
    out.apocenter = keys.number("apocenter", out.pericenter, 1e6);
    keys.finish({"apocenter", "pericenter"});
    return out;
  }
  const double energy = keys.number("energy", -1e6, -1e-9);
  const double h_max = std::sqrt(-1.0 / (2.0 * energy));  // the circle of that energy
  const double h = keys.number("angular_momentum", 1e-6, h_max);
  keys.finish({"energy", "angular_momentum"});
  // a = -1 / (2 energy), p = h^2, e = sqrt(1 - p / a); apse radii a (1 +- e).
  const double a = -0.5 / energy;
  const double e = std::sqrt(std::max(0.0, 1.0 - h * h / a));
  out.apocenter = a * (1.0 + e);
  out.pericenter = a * (1.0 - e);
  return out;
}

io::report solve_file(const io::json& doc) {
  io::key_reader keys(doc, context);
  keys.ignore("problem");
  const std::string criterion = keys.choice("criterion", {"final_radius"});
  const std::string form = keys.choice("formulation", {"polar", "huv"}, "polar");
  const std::string throttle = keys.choice("throttle", {"bang_bang", "always_on"}, "bang_bang");
  max_radius_problem pb;
  pb.engine.a = keys.number("a", 1e-9, 1e3, pb.engine.a);
  pb.engine.c = keys.number("c", 1e-9, 1e6, pb.engine.c);
  keys.ignore("initial_orbit");
  const apse_radii initial = read_orbit(doc, "initial_orbit");
  if (std::abs(initial.apocenter - initial.pericenter) > 1e-12 * initial.apocenter)
    throw_input_error(context, "initial_orbit",
                      "a circle (apocenter = pericenter) for criterion final_radius",
                      "apocenter " + format_number(initial.apocenter) + ", pericenter " +
                          format_number(initial.pericenter));
  pb.r0 = initial.pericenter;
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
  keys.finish(accepted_keys);
  pb.formulation = form == "huv" ? formulation::huv : formulation::polar;
  pb.validate();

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
  r.fields = {{"criterion", criterion},
              {"objective", "maximise final_radius (the seed's Mayer cost J = -r(b))"},
              {"formulation", form},
              {"throttle", throttle},
              {"a", pb.engine.a},
              {"c", pb.engine.c},
              {"mass_rate", pb.engine.a / pb.engine.c},
              {"initial_orbit", {{"apocenter", initial.apocenter}, {"pericenter", initial.pericenter}}},
              {"target_orbit", "circular"},
              {"duration", pb.tf},
              {"polar_angle", angle},
              {"units", "r* the initial radius, g* the field there: time sqrt(r*/g*) (2 pi = one period of the "
                        "unit circle), velocity sqrt(r* g*), mass the departure mass (seed 002, section 2)"},
              {"stages", s.stages}};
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
  r.tables.push_back(trajectory(s, pb.tf, pb.engine.c));
  r.plots = transfer_plots(initial, {s.final_radius, s.final_radius}, 0.0);
  return r;
}

}  // namespace primer::thrust
