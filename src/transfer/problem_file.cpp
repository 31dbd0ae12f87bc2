#include "primer/transfer/problem_file.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/transfer/bodies.hpp"
#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/departure.hpp"
#include "primer/transfer/element_model.hpp"
#include "primer/transfer/nonlinear.hpp"
#include "primer/transfer/seed_expansion.hpp"

namespace primer::transfer {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double pi = 3.141592653589793;
constexpr const char* context = "power_limited";
const std::vector<std::string> accepted_keys = {
    "problem", "model",  "expansion",    "T",            "tau0",   "lambda", "eps0",   "E",     "omega_f",
    "i_f",     "Omega_f", "target",      "initial_orbit", "target_orbit", "mu", "bodies", "T_days", "target_phase",
    "units",   "T_seconds"};
// Model nonlinear: the seed's parameters, an alternative to initial_orbit and target_orbit.
constexpr const char* seed_parameter_keys[] = {"lambda", "eps0", "E", "omega_f", "i_f", "Omega_f"};
const char* seed_units = "tau = n t of the initial orbit (tau = 0 at its perigee); lengths in its semilatus rectum l; "
                         "u = A / (l n^2); J dimensionless (J_SI = mu^(3/2) a0^(-5/2) J, eq. 3.79)";

// tau0: a finite number, or `optimal`.
std::optional<double> read_tau0(io::key_reader& keys, const io::json& doc) {
  if (doc.contains("tau0") && doc.at("tau0").is_string()) {
    keys.ignore("tau0");
    const std::string v = doc.at("tau0").get<std::string>();
    if (v != "optimal") throw_input_error(context, "tau0", "a number or 'optimal'", "'" + v + "'");
    return std::nullopt;
  }
  return keys.number("tau0", -inf, inf, 0.0);
}

// A key that only some models take: an error naming the key and where it belongs.
void only_with(const io::key_reader& keys, const std::string& key, bool applies, const std::string& where) {
  if (keys.has(key) && !applies) throw_input_error(context, key, "absent (it applies to " + where + ")", "a value");
}

// The sampled linear solution: tau, x1..x6, u1..u3.
io::table linear_trajectory(const std::function<matrix<6>(double)>& x, const std::function<matrix<3>(double)>& u,
                            double tau0, double T) {
  io::table t{"trajectory", {"tau", "x1", "x2", "x3", "x4", "x5", "x6", "u1", "u2", "u3"}, {}};
  constexpr int samples = 200;
  for (int k = 0; k <= samples; ++k) {
    const double tau = tau0 + T * k / samples;
    const matrix<6> s = x(tau);
    const matrix<3> c = u(tau);
    t.rows.push_back({tau, s(0), s(1), s(2), s(3), s(4), s(5), c(0), c(1), c(2)});
  }
  return t;
}

io::plot linear_plot(const std::string& path_title, const std::string& xl, const std::string& yl,
                     const std::string& ul = "u = A / (l n^2)") {
  return {"trajectory",
          "set terminal pngcairo size 900,900 noenhanced font ',11'\nset datafile separator ','\n"
          "set output 'trajectory.png'\nset multiplot layout 2,1\nset grid\n"
          "set title '" + path_title + "'\nset xlabel '" + xl + "'\nset ylabel '" + yl + "'\n"
          "plot 'trajectory.csv' skip 1 using 2:4 with lines lw 2 title 'in plane', "
          "'' skip 1 using 2:6 with lines lw 2 title 'x5 against x1'\n"
          "set title 'the optimal thrust acceleration'\nset xlabel 'tau'\nset ylabel '" + ul + "'\n"
          "plot 'trajectory.csv' skip 1 using 1:8 with lines lw 2 title 'u1', "
          "'' skip 1 using 1:9 with lines lw 2 title 'u2', '' skip 1 using 1:10 with lines lw 2 "
          "title 'u3'\nunset multiplot\n"};
}

// The seed's closed forms that apply to this case, beside primer's J.
io::json seed_closed_forms(const rotating_frame_problem& pb) {
  io::json out = io::json::object();
  if (pb.eps == 0.0) {
    out["eq_3_75_in_plane"] = circle_in_plane_cost(pb.lambda, pb.T);
    out["eq_3_56_out_of_plane"] = circle_out_of_plane_cost(pb.alpha, pb.phi1, pb.tau0, pb.T);
  }
  if (pb.eps > 0.0 && pb.E == 1.0 && (pb.psi == 0.0 || pb.psi == pi)) {
    const auto rule = pb.psi == 0.0 ? departure_rule_aligned(pb.T) : departure_rule_opposite(pb.T);
    const char* name = pb.psi == 0.0 ? "eq_3_50_tau0" : "eq_3_54_tau0";
    if (rule) {
      rotating_frame_problem at = pb;
      at.tau0 = *rule;
      out[name] = *rule;
      out["cost_at_seed_tau0"] = rotating_frame_cost(at);
    } else {
      out[name] = nullptr;  // T = 2 n pi: J independent of tau0 to first order in eps
    }
  }
  return out;
}

// The departure: given, or the global minimum of `cost` over [0, 2 pi) (departure.hpp).
double departure(const std::optional<double>& tau0, const std::function<double(double)>& cost, io::report& r) {
  if (tau0) return *tau0;
  const periodic_minimum m = minimise_periodic(cost, 2.0 * pi);
  r.fields["departure"] = {{"local_minima", m.local_minima}, {"evaluations", m.evaluations}, {"flat", m.flat}};
  return m.argument;
}

bool record(io::report& r, const solve::summary& s, double cost) {
  r.summary = s;
  const bool solved = s.status == solve::status::optimal;
  r.cost = solved ? cost : std::numeric_limits<double>::quiet_NaN();
  return solved;
}

io::report rotating_frame_report(rotating_frame_problem pb, const std::optional<double>& tau0, bool seed) {
  io::report r;
  r.problem = context;
  if (seed) {
    pb.tau0 = departure(tau0, [&](double t) { auto q = pb; q.tau0 = t; return solve_seed_expansion(q).cost; }, r);
    const seed_expansion_solution s = solve_seed_expansion(pb);
    if (!record(r, s.summary, s.cost)) return r;
    const rotating_frame_solution exact = solve_rotating_frame(pb);
    r.fields["J0"] = s.J0;
    r.fields["J1"] = s.J1;
    r.fields["delta_theta"] = s.delta_theta;
    r.fields["exact_cost"] = exact.cost;  // the same equations solved exactly, at this tau0
    r.fields["pmp_checks"] = {{"linear_residual", s.linear_residual},
                              {"condition", s.condition},
                              {"truncation_miss", s.truncation_miss}};
    r.tables.push_back(linear_trajectory([&](double t) { return s.state(t); }, [&](double t) { return s.control(t); },
                                         pb.tau0, pb.T));
  } else {
    rotating_frame_solution s;
    if (tau0) {
      pb.tau0 = *tau0;
      s = solve_rotating_frame(pb);
    } else {
      const departure_result d = optimal_departure(pb);
      pb.tau0 = d.tau0;
      s = d.solution;
      r.fields["departure"] = {{"local_minima", d.local_minima}, {"evaluations", d.evaluations}, {"flat", d.flat}};
    }
    if (!record(r, s.summary, s.cost)) return r;
    r.fields["delta_theta"] = s.delta_theta;
    r.fields["cost_in_plane"] = s.cost_in_plane;
    r.fields["cost_out_of_plane"] = s.cost_out_of_plane;
    r.fields["pmp_checks"] = {
        {"terminal_residual", std::hypot(s.in_plane.terminal_residual, s.out_of_plane.terminal_residual)},
        {"transversality_residual", s.in_plane.transversality_residual},
        {"cost_residual", std::max(s.in_plane.cost_residual, s.out_of_plane.cost_residual)},
        {"gramian_condition", std::max(s.in_plane.gramian_condition, s.out_of_plane.gramian_condition)}};
    r.tables.push_back(linear_trajectory([&](double t) { return s.state(t); }, [&](double t) { return s.control(t); },
                                         pb.tau0, pb.T));
  }
  r.fields["tau0"] = pb.tau0;
  const io::json forms = seed_closed_forms(pb);
  if (!forms.empty()) r.fields["seed_closed_forms"] = forms;
  r.plots.push_back(linear_plot("power-limited transfer: the path relative to O (rotating frame, units of l)",
                                "x1 (along-track)", "x3 (radial)"));
  return r;
}

io::report elements_report(element_problem pb, const std::optional<double>& tau0) {
  io::report r;
  r.problem = context;
  pb.tau0 = departure(tau0, [&](double t) { auto q = pb; q.tau0 = t; return element_cost_closed_form(q); }, r);
  const element_solution s = solve_elements(pb);
  r.fields["tau0"] = pb.tau0;
  if (!record(r, s.summary, s.cost)) return r;
  r.fields["cost_in_plane"] = s.cost_in_plane;
  r.fields["cost_out_of_plane"] = s.cost_out_of_plane;
  r.fields["seed_closed_forms"] = {{"eq_3_74", element_cost_closed_form(pb)}};
  r.fields["pmp_checks"] = {{"terminal_residual", s.lq.terminal_residual},
                            {"cost_residual", s.lq.cost_residual},
                            {"gramian_condition", s.lq.gramian_condition}};
  const osculating_elements f = s.elements(pb.tau0 + pb.T);
  r.fields["final_elements"] = {{"a_ratio", f.a_ratio}, {"e", f.e}, {"varpi", f.varpi}, {"i", f.i}, {"Omega", f.Omega}};
  r.tables.push_back(linear_trajectory([&](double t) { return s.state(t); }, [&](double t) { return s.control(t); },
                                       pb.tau0, pb.T));
  r.plots.push_back(linear_plot("power-limited transfer: the element differences (eq. 3.59)", "x1", "x3"));
  return r;
}

orbit_elements read_elements(const io::json& doc, const std::string& key) {
  if (!doc.contains(key) || !doc.at(key).is_object())
    throw_input_error(context, key, "a mapping {a or p, e, i, Omega, omega}",
                      doc.contains(key) ? doc.at(key).dump() : std::string("nothing"));
  io::key_reader k(doc.at(key), context, key);
  orbit_elements o;
  o.e = k.number("e", 0.0, 0.999999, 0.0);
  if (k.has("p") && k.has("a")) throw_input_error(context, key + ".p", "absent when a is given (a or p)", "both");
  o.a = k.has("p") ? k.number("p", 1e-12, inf) / (1.0 - o.e * o.e) : k.number("a", 1e-12, inf);
  o.i = k.number("i", 0.0, pi - 1e-9, 0.0);
  o.raan = k.number("Omega", -inf, inf, 0.0);
  o.argp = k.number("omega", -inf, inf, 0.0);
  k.finish({"a", "p", "e", "i", "Omega", "omega"});
  return o;
}

// The linear models of the same transfer as a nonlinear problem, in their own parameters
// (conversions derived in docs/ACCURACY.md). Angles are measured in the initial orbit's plane from
// its perigee P0, in the direction of motion; the relative inclination and node are those of the
// target plane seen from the initial one (z = h0).
struct linear_parameters {
  bool representable = true;  // false: a target eccentricity from a circle (E = e_f / e0 undefined)
  double p_ratio = 0.0;       // rotating frame: l_f / l - 1 (semilatus recta)
  double a_ratio = 0.0;       // elements: a_f / a0 - 1
  double eps0 = 0.0, E = 1.0;
  double alpha = 0.0, phi1 = 0.0, psi = 0.0;       // rotating frame (rotating_frame.hpp)
  double i_f = 0.0, Omega_f = 0.0, omega_f = 0.0;  // elements (element_model.hpp)
};

// Columns P (perigee), Q, W (angular momentum) of the perifocal frame (orbit/elements.hpp angles).
Eigen::Matrix3d perifocal(const orbit_elements& o) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(o.raan, Vector3d::UnitZ()) * AngleAxisd(o.i, Vector3d::UnitX()) *
          AngleAxisd(o.argp, Vector3d::UnitZ()))
      .toRotationMatrix();
}

linear_parameters linear_parameters_of(const orbit_elements& from, const orbit_elements& to) {
  linear_parameters q;
  q.eps0 = from.e;
  q.a_ratio = to.a / from.a - 1.0;
  q.p_ratio = to.a * (1.0 - to.e * to.e) / (from.a * (1.0 - from.e * from.e)) - 1.0;
  if (from.e > 0.0)
    q.E = to.e / from.e;
  else
    q.representable = to.e == 0.0;  // eps E = e_f: no E when e0 = 0 < e_f
  const Eigen::Matrix3d f0 = perifocal(from), f1 = perifocal(to);
  const Eigen::Vector3d P0 = f0.col(0), Q0 = f0.col(1), W0 = f0.col(2), Pf = f1.col(0), Wf = f1.col(2);
  const Eigen::Vector3d n = W0.cross(Wf);
  // The target's ascending node on the initial plane (it crosses to the +h0 side there); any
  // direction in the plane when coplanar to rounding (the angles below then depend only on Pf).
  const bool coplanar = n.norm() < 1e-12;
  const Eigen::Vector3d N = coplanar ? P0 : Eigen::Vector3d(n.normalized());
  q.i_f = coplanar ? 0.0 : std::atan2(n.norm(), W0.dot(Wf));
  q.Omega_f = std::atan2(N.dot(Q0), N.dot(P0));
  const double omega_rel = std::atan2(N.cross(Pf).dot(Wf), N.dot(Pf));  // node to target perigee
  // Element model: varpi_f = Omega_f + omega (eq. 3.59's x3, x4 and x5, x6).
  q.omega_f = q.Omega_f + omega_rel;
  // Rotating frame: alpha > 0 when the vehicle, past the line at phi1, is on the +k = -h0 side
  // (rotating_frame.hpp): the line is the target's descending node, phi1 = Omega_f + pi, and
  // phi2 (its true anomaly on the target) = pi - omega_rel, so psi = phi1 - phi2 = varpi_f.
  q.alpha = q.i_f;
  q.phi1 = q.Omega_f + pi;
  q.psi = q.omega_f;
  return q;
}

// `linear_models`: each linear theory's J for the transfer of pb, in the nonlinear J's units
// (lengths a0: the rotating frame's J, in units of l = a0 (1 - e0^2), times (1 - e0^2)^2), and
// J_linear / J_nonlinear - 1 when the nonlinear J is known. With own_optimum (tau0: optimal),
// each theory's own optimal departure beside it: `optimum` {tau0, cost, relative_error against
// the nonlinear optimum}, by the search that theory's own `tau0: optimal` runs (departure.hpp:
// elliptic_linear_departure; optimal_departure on the rotating frame's transition table;
// minimise_periodic on the seed expansion's J and on eq. 3.74 for the elements), its cost the
// theory's J there.
io::json linear_models_of(const nonlinear_problem& pb, double linear_cost, double cost, bool own_optimum) {
  const linear_parameters q = linear_parameters_of(pb.initial_orbit, pb.target_orbit);
  const double l_over_a0 = 1.0 - q.eps0 * q.eps0;
  auto relative = [&](double J) {
    return std::isfinite(cost) && cost > 0.0 ? io::json(J / cost - 1.0) : io::json(nullptr);
  };
  auto entry = [&](std::optional<double> J) {
    io::json e = {{"cost", nullptr}, {"relative_error", nullptr}};
    if (J && std::isfinite(*J)) {
      e["cost"] = *J;
      e["relative_error"] = relative(*J);
    }
    return e;
  };
  const double inf = std::numeric_limits<double>::infinity();
  // A theory: its J at tau0 (+inf when not solved) and its own optimal departure (tau0, J).
  struct theory {
    const char* name;
    std::function<double(double tau0)> J;
    std::function<std::pair<double, double>()> optimum;
  };
  std::vector<theory> theories;
  theories.push_back({"elliptic_linear",
                      [&](double tau0) {
                        nonlinear_problem p = pb;
                        p.tau0 = tau0;
                        const elliptic_linear_solution th = solve_elliptic_linear(p, false);
                        return th.summary.status == solve::status::optimal ? th.cost : inf;
                      },
                      [&] {
                        const elliptic_linear_departure_result d = elliptic_linear_departure(pb);
                        return std::pair{d.tau0, d.summary.status == solve::status::optimal ? d.cost : inf};
                      }});
  if (q.representable) {
    auto rotating = [&](double tau0) {
      rotating_frame_problem rf;
      rf.eps = q.eps0, rf.lambda = q.p_ratio, rf.E = q.E, rf.psi = q.psi, rf.alpha = q.alpha, rf.phi1 = q.phi1;
      rf.T = pb.T, rf.tau0 = tau0;
      return rf;
    };
    auto seed = [&, rotating](double tau0) {
      const seed_expansion_solution x = solve_seed_expansion(rotating(tau0));
      return x.summary.status == solve::status::optimal ? x.cost * l_over_a0 * l_over_a0 : inf;
    };
    auto elements = [&](double tau0) {
      element_problem ep;
      ep.lambda = q.a_ratio, ep.eps0 = q.eps0, ep.E = q.E, ep.omega_f = q.omega_f, ep.i_f = q.i_f;
      ep.Omega_f = q.Omega_f, ep.T = pb.T, ep.tau0 = tau0;
      return ep;
    };
    theories.push_back({"rotating_frame_exact",
                        [&, rotating](double tau0) {
                          const rotating_frame_solution x = solve_rotating_frame(rotating(tau0));
                          return x.summary.status == solve::status::optimal ? x.cost * l_over_a0 * l_over_a0 : inf;
                        },
                        [&, rotating] {
                          const departure_result d = optimal_departure(rotating(0.0));
                          return std::pair{d.tau0, d.summary.status == solve::status::optimal
                                                       ? d.cost * l_over_a0 * l_over_a0
                                                       : inf};
                        }});
    theories.push_back({"rotating_frame_seed", seed, [seed] {
                          const periodic_minimum m = minimise_periodic(seed, 2.0 * pi);
                          return std::pair{m.argument, m.value};
                        }});
    auto element_J = [&, elements](double tau0) {
      const element_solution y = solve_elements(elements(tau0));
      return y.summary.status == solve::status::optimal ? y.cost : inf;  // u = A / (a0 n^2) already
    };
    theories.push_back({"elements", element_J, [elements, element_J] {
                          const double tau0 =
                              minimise_periodic([&](double t) { return element_cost_closed_form(elements(t)); },
                                                2.0 * pi)
                                  .argument;
                          return std::pair{tau0, element_J(tau0)};
                        }});
  }
  io::json out = io::json::object();
  out["tschauner_hempel"] = entry(linear_cost);
  for (const auto& t : theories) {
    io::json e = entry(t.J(pb.tau0));
    if (own_optimum) {
      const auto [tau0, J] = t.optimum();
      e["optimum"] = {{"tau0", tau0},
                      {"cost", std::isfinite(J) ? io::json(J) : io::json(nullptr)},
                      {"relative_error", std::isfinite(J) ? relative(J) : io::json(nullptr)}};
    }
    out[t.name] = e;
  }
  for (const char* name : {"rotating_frame_exact", "rotating_frame_seed", "elements"})
    if (!out.contains(name)) out[name] = entry(std::nullopt);
  if (!q.representable) out["note"] = "rotating frame and elements: no eccentricity ratio E for a circle to an ellipse";
  return out;
}

// The transfer of models nonlinear and elliptic_linear: the orbits by elements, by bodies or by
// the seed's parameters; T or T_days; tau0 a number or `optimal` (nullopt).
struct transfer_input {
  nonlinear_problem pb;
  const body_elements* from = nullptr;  // with bodies: the initial body
  bool si = false;                      // bodies, or `units: SI` with the orbits by elements
  double a0_si = 0.0;                   // SI: the initial orbit's semimajor axis, m
  double mu_si = 0.0;                   // SI: the gravitational parameter, m^3/s^2
  std::optional<double> tau0;
  // SI: seconds per unit of tau = n0 t.
  [[nodiscard]] double seconds_per_tau() const { return std::sqrt(a0_si * a0_si * a0_si / mu_si); }
};

transfer_input read_transfer(const io::json& doc, io::key_reader& keys, transfer_target target,
                             const std::string& model) {
  transfer_input in;
  nonlinear_problem& pb = in.pb;
  pb.target = target;
  const bool bodies = keys.has("bodies");
  bool seed_keys = false;
  for (const char* k : seed_parameter_keys) {
    if (keys.has(k)) seed_keys = true;
    only_with(keys, k, !bodies, "model " + model + " without bodies (the bodies give the orbits)");
  }
  if (bodies) {
    keys.ignore("bodies");
    const io::json& b = doc.at("bodies");
    if (!b.is_array() || b.size() != 2 || !b[0].is_string() || !b[1].is_string())
      throw_input_error(context, "bodies", "a list of two body names ([mars, earth])", b.dump());
    in.from = &body_by_name(b[0].get<std::string>(), "bodies[0]");
    const body_elements& to = body_by_name(b[1].get<std::string>(), "bodies[1]");
    const orbit_elements e0 = in.from->elements(), e1 = to.elements();
    in.si = true;
    in.a0_si = e0.a;
    in.mu_si = mu_sun;
    pb.initial_orbit = e0;
    pb.target_orbit = e1;
    // Lengths in a0, time tau = n0 t: the field's mu is then 1.
    pb.initial_orbit.a = 1.0;
    pb.target_orbit.a = e1.a / e0.a;
    pb.mu = 1.0;
    if (keys.has("initial_orbit") || keys.has("target_orbit") || keys.has("mu"))
      throw_input_error(context, keys.has("mu") ? "mu" : keys.has("initial_orbit") ? "initial_orbit" : "target_orbit",
                        "absent with bodies (the bodies give the orbits)", "a value");
  } else if (seed_keys) {
    // The seed's parameters (element model's meaning, element_model.hpp): a0 = 1, mu = 1, the
    // initial perigee on +x; target a = 1 + lambda, e = eps0 E, varpi = omega_f, i_f, Omega_f.
    for (const char* k : {"initial_orbit", "target_orbit", "mu"})
      only_with(keys, k, false, "orbits given by elements (not with lambda, eps0, E, omega_f, i_f, Omega_f)");
    const double lambda = keys.number("lambda", -0.999, 10.0, 0.0);
    const double eps0 = keys.number("eps0", 0.0, 0.999, 0.0);
    const double E = keys.number("E", 0.0, inf, 1.0);
    if (eps0 * E >= 1.0)
      throw_input_error(context, "E", ">= 0 with eps0 * E < 1 (eps0 = " + format_number(eps0) + ")", E);
    const double omega_f = keys.number("omega_f", -inf, inf, 0.0);
    const double i_f = keys.number("i_f", 0.0, pi - 1e-9, 0.0);
    const double Omega_f = keys.number("Omega_f", -inf, inf, 0.0);
    pb.initial_orbit = orbit_elements{1.0, eps0, 0.0, 0.0, 0.0};
    pb.target_orbit = orbit_elements{1.0 + lambda, eps0 * E, i_f, Omega_f, omega_f - Omega_f};
    pb.mu = 1.0;
  } else {
    keys.ignore("initial_orbit");
    keys.ignore("target_orbit");
    pb.initial_orbit = read_elements(doc, "initial_orbit");
    pb.target_orbit = read_elements(doc, "target_orbit");
    // `units: SI`: lengths in m, mu in m^3/s^2 (required), durations also in days or seconds, and
    // J_SI reported; the problem is then solved in a0 and tau = n0 t as with bodies (mu = 1).
    in.si = keys.choice("units", {"normalised", "SI"}, "normalised") == "SI";
    if (in.si && !keys.has("mu"))
      throw_input_error(context, "mu", "given with units: SI (the gravitational parameter in m^3/s^2, e.g. "
                        "1.32712440018e20 for the Sun)", "nothing");
    pb.mu = keys.number("mu", 1e-300, inf, 1.0);
    if (in.si) {
      in.a0_si = pb.initial_orbit.a;
      in.mu_si = pb.mu;
      pb.target_orbit.a /= in.a0_si;
      pb.initial_orbit.a = 1.0;
      pb.mu = 1.0;
    }
  }
  only_with(keys, "units", !bodies && !seed_keys, "orbits given by elements (bodies are in SI already)");
  const int durations = keys.has("T") + keys.has("T_days") + keys.has("T_seconds");
  if (durations > 1)
    throw_input_error(context, keys.has("T") ? "T" : "T_days", "the only duration given (one of T, T_days, T_seconds)",
                      "more than one");
  if (keys.has("T_days") || keys.has("T_seconds")) {
    const std::string key = keys.has("T_days") ? "T_days" : "T_seconds";
    if (!in.si)
      throw_input_error(context, key, "used with bodies or units: SI only (T is in tau = n0 t otherwise)", "a value");
    const double seconds = key == "T_days" ? 86400.0 * keys.number("T_days", 1e-6, 1e6)
                                           : keys.number("T_seconds", 1e-6, 1e11);
    pb.T = seconds / in.seconds_per_tau();
    if (!(pb.T >= 1e-6 && pb.T <= 1e4))
      throw_input_error(context, key, "a duration of 1e-6 to 1e4 in tau = n0 t (n0 the initial mean motion, " +
                        format_number(in.seconds_per_tau()) + " s per unit)", format_number(pb.T) + " in tau");
  } else {
    pb.T = keys.number("T", 1e-6, 1e4);
  }
  keys.ignore("T_days");  // set to null by --set (has() is false then): not an unknown key
  keys.ignore("T_seconds");
  in.tau0 = read_tau0(keys, doc);
  pb.tau0 = in.tau0.value_or(0.0);
  only_with(keys, "target_phase", target == transfer_target::rendezvous, "target: rendezvous");
  pb.target_phase = keys.number("target_phase", -inf, inf, 0.0);
  keys.finish(accepted_keys);
  pb.validate();
  return in;
}

// The fields both transfer models report: tau0, T, units, the departure search, T_days.
void transfer_fields(const transfer_input& in, double tau0, const transfer_departure_result* d, io::report& r) {
  r.fields["tau0"] = tau0;
  r.fields["tau0_given"] = in.tau0.has_value();
  // Where on the initial orbit the transfer departs: its true anomaly, and its angle from the
  // ascending node (argument of latitude; on an equatorial orbit from the x axis, raan = 0).
  const orbit_elements& o = in.pb.initial_orbit;
  const double f0 = orbit::true_from_mean(tau0, o.e);
  r.fields["departure_true_anomaly"] = f0;
  r.fields["departure_argument_of_latitude"] = std::fmod(std::fmod(o.argp + f0, 2 * pi) + 2 * pi, 2 * pi);
  r.fields["T"] = in.pb.T;
  r.fields["units"] = in.from ? "lengths in the initial orbit's a0, tau = n0 t from its perihelion; J dimensionless, "
                                "J_SI in kW/kg (eq. 3.79 with the IAU Sun and AU)"
                      : in.si ? "SI input: lengths in the initial orbit's a0, tau = n0 t from its perigee; J "
                                "dimensionless, J_SI in kW/kg (eq. 3.79 with the given mu and a0)"
                              : "lengths in the initial orbit's a, tau = n0 t from its perigee; J dimensionless";
  if (in.si) {
    r.fields["T_days"] = in.pb.T * in.seconds_per_tau() / 86400.0;
    r.fields["T_seconds"] = in.pb.T * in.seconds_per_tau();
    r.fields["a0_m"] = in.a0_si;
    r.fields["mu_si"] = in.mu_si;
  }
  if (d)
    r.fields["departure"] = {{"local_minima", d->local_minima},
                             {"evaluations", d->linear_evaluations},
                             {"flat", d->flat},
                             {"linear_tau0", d->linear_tau0},
                             {"linear_cost", d->linear_cost},
                             {"nonlinear_solves", d->nonlinear_solves},
                             {"candidates", d->candidates},
                             {"candidate_costs", d->candidate_costs}};
}

io::report elliptic_linear_report(const io::json& doc, io::key_reader& keys, transfer_target target) {
  const transfer_input in = read_transfer(doc, keys, target, "elliptic_linear");
  io::report r;
  r.problem = context;
  elliptic_linear_solution s;
  solve::summary sum;
  if (in.tau0) {
    s = solve_elliptic_linear(in.pb);
    sum = s.summary;
    transfer_fields(in, s.tau0, nullptr, r);
  } else {
    elliptic_linear_departure_result d = elliptic_linear_departure(in.pb);
    transfer_fields(in, d.tau0, &d, r);
    sum = d.summary;
    s = std::move(d.solution);
  }
  if (!record(r, sum, s.cost)) return r;
  // The same linear dynamics to the exact target (the nonlinear model's start, nonlinear.hpp).
  const nonlinear_problem at = [&] {
    nonlinear_problem p = in.pb;
    p.tau0 = s.tau0;
    return p;
  }();
  const linear_start exact = solve_linear_start(at);
  r.fields["exact_target_cost"] = exact.status == solve::status::optimal ? io::json(exact.cost) : io::json(nullptr);
  r.fields["arrival_angle"] = s.arrival_angle;
  if (in.si) r.fields["J_SI"] = cost_kw_per_kg(s.cost, in.mu_si, in.a0_si);
  r.fields["delta_theta"] = s.delta_theta;
  r.fields["arrival_mean_anomaly"] = s.arrival_mean_anomaly;
  r.fields["arrival_true_anomaly"] = s.arrival_true_anomaly;
  r.fields["pmp_checks"] = {{"terminal_residual", s.terminal_residual},
                            {"transversality_residual", s.transversality_residual},
                            {"cost_residual", s.cost_residual},
                            {"gramian_condition", s.gramian_condition}};
  r.tables.push_back(linear_trajectory([&](double t) { return s.state(t); }, [&](double t) { return s.control(t); },
                                       s.tau0, in.pb.T));
  r.plots.push_back(linear_plot("power-limited transfer, Tschauner-Hempel: the path relative to O (rotating frame, "
                                "units of a0)",
                                "x1 (along-track)", "x3 (radial)", "u = A / (a0 n0^2)"));
  return r;
}

io::report nonlinear_report(const io::json& doc, io::key_reader& keys, transfer_target target) {
  const transfer_input in = read_transfer(doc, keys, target, "nonlinear");
  nonlinear_problem pb = in.pb;
  io::report r;
  r.problem = context;
  nonlinear_solution s;
  solve::summary sum;
  if (in.tau0) {
    s = solve_nonlinear(pb);
    sum = s.summary;
    transfer_fields(in, pb.tau0, nullptr, r);
  } else {
    nonlinear_departure_result d = nonlinear_departure(pb);
    pb.tau0 = d.tau0;
    transfer_fields(in, d.tau0, &d, r);
    sum = d.summary;
    s = std::move(d.solution);
  }
  r.fields["linear_cost"] = s.linear_cost;
  r.fields["linear_models"] = linear_models_of(
      pb, s.linear_cost, s.summary.status == solve::status::optimal ? s.cost : std::numeric_limits<double>::quiet_NaN(),
      !in.tau0);
  r.fields["stages"] = s.stages;
  io::json extremals = io::json::array();
  for (const auto& e : s.extremals)
    extremals.push_back({{"origin", e.origin},
                         {"status", solve::to_string(e.status)},
                         {"start_cost", e.start_cost},
                         {"cost", e.cost},
                         {"arrival_mean_anomaly", e.arrival_mean_anomaly},
                         {"revolutions", e.revolutions},
                         {"iterations", e.iterations}});
  r.fields["extremals"] = std::move(extremals);
  if (!record(r, sum, s.cost)) return r;
  if (in.si) r.fields["J_SI"] = cost_kw_per_kg(s.cost, in.mu_si, in.a0_si);
  r.fields["delta_theta"] = s.delta_theta;
  r.fields["arrival_mean_anomaly"] = s.arrival_mean_anomaly;
  r.fields["arrival_true_anomaly"] = s.arrival_true_anomaly;
  if (target == transfer_target::orbit) r.fields["arrival_curvature"] = s.arrival_curvature;
  r.fields["continued"] = s.continued;
  r.fields["revolutions"] = s.revolutions;
  r.fields["linear_relative_error"] = s.linear_cost / s.cost - 1.0;
  r.fields["pmp_checks"] = {{"terminal_residual", s.terminal_residual},
                            {"transversality_residual", s.transversality_residual},
                            {"hamiltonian", s.hamiltonian},
                            {"hamiltonian_drift", s.summary.hamiltonian_drift}};
  io::table t{"trajectory", {"tau", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"}, {}};
  constexpr int samples = 400;
  for (int k = 0; k <= samples; ++k) {
    const double tau = pb.tau0 + pb.T * k / samples;
    const vec6 x = s.state(tau);
    const Eigen::Vector3d a = s.control(tau);
    t.rows.push_back({tau, x(0), x(1), x(2), x(3), x(4), x(5), a(0), a(1), a(2)});
  }
  r.tables.push_back(std::move(t));
  r.plots.push_back({"trajectory",
                     "set terminal pngcairo size 900,900 noenhanced font ',11'\nset datafile separator ','\n"
                     "set output 'trajectory.png'\nset multiplot layout 2,1\nset grid\n"
                     "set title 'power-limited transfer, inverse-square field (inertial, units of a0)'\n"
                     "set size ratio -1\nset xlabel 'x'\nset ylabel 'y'\n"
                     "plot 'trajectory.csv' skip 1 using 2:3 with lines lw 2 title 'path'\nset size noratio\n"
                     "set title 'thrust acceleration'\nset xlabel 'tau'\nset ylabel '|a|'\n"
                     "plot 'trajectory.csv' skip 1 using 1:(sqrt($8**2 + $9**2 + $10**2)) with lines lw 2 notitle\n"
                     "unset multiplot\n"});
  return r;
}

}  // namespace

io::report solve_file(const io::json& doc) {
  io::key_reader keys(doc, context);
  keys.ignore("problem");
  const std::string model =
      keys.choice("model", {"rotating_frame", "elements", "elliptic_linear", "nonlinear"}, "rotating_frame");
  const bool rotating = model == "rotating_frame";
  only_with(keys, "expansion", rotating, "model: rotating_frame");
  const std::string expansion = keys.choice("expansion", {"exact", "seed"}, "exact");
  const std::string target_name = keys.choice("target", {"orbit", "rendezvous"}, "orbit");
  const transfer_target target = transfer_target_from_string(target_name);
  const bool two_orbits = model == "nonlinear" || model == "elliptic_linear";
  if (target == transfer_target::rendezvous && !two_orbits)
    throw_input_error(context, "target", "'orbit' for models rotating_frame and elements (rendezvous: models "
                      "nonlinear and elliptic_linear)", "'rendezvous'");

  if (two_orbits) {
    io::report r = model == "nonlinear" ? nonlinear_report(doc, keys, target) : elliptic_linear_report(doc, keys, target);
    r.fields.update({{"model", model}, {"target", target_name}});
    return r;
  }
  for (const char* k : {"initial_orbit", "target_orbit", "mu", "bodies", "T_days", "T_seconds", "units", "target_phase"})
    only_with(keys, k, false, "models nonlinear and elliptic_linear");
  const double T = keys.number("T", 1e-6, 1e4);
  const std::optional<double> tau0 = read_tau0(keys, doc);
  const double lambda = keys.number("lambda", -0.999, 10.0, 0.0);
  const double eps0 = keys.number("eps0", 0.0, 0.999, 0.0);
  const double E = keys.number("E", 0.0, inf, 1.0);
  const double omega_f = keys.number("omega_f", -inf, inf, 0.0);
  const double i_f = keys.number("i_f", -pi, pi, 0.0);
  const double Omega_f = keys.number("Omega_f", -inf, inf, 0.0);
  keys.finish(accepted_keys);

  io::report r;
  if (rotating) {
    rotating_frame_problem pb;
    pb.T = T, pb.lambda = lambda, pb.eps = eps0, pb.E = E, pb.psi = omega_f, pb.alpha = i_f, pb.phi1 = Omega_f;
    pb.tau0 = tau0.value_or(0.0);
    pb.validate();
    r = rotating_frame_report(pb, tau0, expansion == "seed");
  } else {
    element_problem pb;
    pb.T = T, pb.lambda = lambda, pb.eps0 = eps0, pb.E = E, pb.omega_f = omega_f, pb.i_f = i_f, pb.Omega_f = Omega_f;
    pb.tau0 = tau0.value_or(0.0);
    pb.validate();
    r = elements_report(pb, tau0);
  }
  if (eps0 > 0.1 && rotating)
    r.warnings.push_back("eps0 = " + format_number(eps0) +
                         ": eqs. 3.11-3.12 are first order in the initial eccentricity; their exact solution "
                         "is not the exact transfer there (model: nonlinear is)");
  if (std::abs(lambda) > 0.2 || std::abs(i_f) > 0.2)
    r.warnings.push_back("lambda or i_f above 0.2: the linear theory of neighbouring orbits is a rough guide there");
  r.fields.update({{"model", model},
                   {"expansion", rotating ? expansion : "exact"},
                   {"target", target_name},
                   {"T", T},
                   {"tau0_given", tau0.has_value()},
                   {"lambda", lambda},
                   {"eps0", eps0},
                   {"E", E},
                   {"omega_f", omega_f},
                   {"i_f", i_f},
                   {"Omega_f", Omega_f},
                   {"units", seed_units}});
  return r;
}

}  // namespace primer::transfer
