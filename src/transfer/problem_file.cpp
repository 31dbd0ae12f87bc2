#include "primer/transfer/problem_file.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "primer/error.hpp"
#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/departure.hpp"

namespace primer::transfer {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double pi = 3.141592653589793;
constexpr const char* context = "power_limited";
const std::vector<std::string> accepted_keys = {"problem", "model",   "expansion", "T",   "tau0",   "lambda",
                                                "eps0",    "E",       "omega_f",   "i_f", "Omega_f", "target"};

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

io::table trajectory(const rotating_frame_solution& s, double tau0, double T) {
  io::table t{"trajectory", {"tau", "x1", "x2", "x3", "x4", "x5", "x6", "u1", "u2", "u3"}, {}};
  constexpr int samples = 200;
  for (int k = 0; k <= samples; ++k) {
    const double tau = tau0 + T * k / samples;
    const matrix<6> x = s.state(tau);
    const matrix<3> u = s.control(tau);
    t.rows.push_back({tau, x(0), x(1), x(2), x(3), x(4), x(5), u(0), u(1), u(2)});
  }
  return t;
}

// The seed's closed forms that apply to this case, beside the exact J.
io::json seed_closed_forms(const rotating_frame_problem& pb) {
  io::json out = io::json::object();
  if (pb.eps == 0.0) {
    out["eq_3_75_in_plane"] = circle_in_plane_cost(pb.lambda, pb.T);
    out["eq_3_56_out_of_plane"] = circle_out_of_plane_cost(pb.alpha, pb.phi1, pb.tau0, pb.T);
  }
  if (pb.E == 1.0 && (pb.psi == 0.0 || pb.psi == pi)) {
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

}  // namespace

io::report solve_file(const io::json& doc) {
  io::key_reader keys(doc, context);
  keys.ignore("problem");
  const std::string model = keys.choice("model", {"rotating_frame"}, "rotating_frame");
  const std::string expansion = keys.choice("expansion", {"exact"}, "exact");
  const std::string target = keys.choice("target", {"orbit"}, "orbit");
  rotating_frame_problem pb;
  pb.T = keys.number("T", 1e-6, 1e4);
  const std::optional<double> tau0 = read_tau0(keys, doc);
  pb.lambda = keys.number("lambda", -0.999, 10.0, 0.0);
  pb.eps = keys.number("eps0", 0.0, 0.999, 0.0);
  pb.E = keys.number("E", 0.0, inf, 1.0);
  pb.psi = keys.number("omega_f", -inf, inf, 0.0);
  pb.alpha = keys.number("i_f", -pi, pi, 0.0);
  pb.phi1 = keys.number("Omega_f", -inf, inf, 0.0);
  keys.finish(accepted_keys);
  if (tau0) pb.tau0 = *tau0;
  pb.validate();  // eps0 E < 1 and the rest, named as the model names them

  io::report r;
  r.problem = context;
  rotating_frame_solution s;
  io::json departure = nullptr;
  if (tau0) {
    s = solve_rotating_frame(pb);
  } else {
    const departure_result d = optimal_departure(pb);
    pb.tau0 = d.tau0;
    s = d.solution;
    departure = {{"local_minima", d.local_minima}, {"evaluations", d.evaluations}, {"flat", d.flat}};
  }
  r.summary = s.summary;
  const bool solved = s.summary.status == solve::status::optimal;
  r.cost = solved ? s.cost : std::numeric_limits<double>::quiet_NaN();
  if (pb.eps > 0.1)
    r.warnings.push_back("eps0 = " + format_number(pb.eps) +
                         ": eqs. 3.11-3.12 are first order in the initial eccentricity; their exact solution "
                         "is not the exact transfer there");
  if (std::abs(pb.lambda) > 0.2 || std::abs(pb.alpha) > 0.2)
    r.warnings.push_back("lambda or i_f above 0.2: the linear theory of neighbouring orbits is a rough guide there");
  r.fields = {{"model", model},
              {"expansion", expansion},
              {"target", target},
              {"T", pb.T},
              {"tau0", pb.tau0},
              {"tau0_given", tau0.has_value()},
              {"lambda", pb.lambda},
              {"eps0", pb.eps},
              {"E", pb.E},
              {"omega_f", pb.psi},
              {"i_f", pb.alpha},
              {"Omega_f", pb.phi1},
              {"units", "tau = n t of the initial orbit (tau = 0 at its perigee); lengths in its semilatus rectum l; "
                        "u = A / (l n^2); J dimensionless (J_SI = mu^(3/2) a0^(-5/2) J, eq. 3.79)"}};
  if (!departure.is_null()) r.fields["departure"] = departure;
  if (!solved) return r;
  r.fields["delta_theta"] = s.delta_theta;
  r.fields["cost_in_plane"] = s.cost_in_plane;
  r.fields["cost_out_of_plane"] = s.cost_out_of_plane;
  r.fields["pmp_checks"] = {
      {"terminal_residual", std::hypot(s.in_plane.terminal_residual, s.out_of_plane.terminal_residual)},
      {"transversality_residual", s.in_plane.transversality_residual},
      {"cost_residual", std::max(s.in_plane.cost_residual, s.out_of_plane.cost_residual)},
      {"gramian_condition", std::max(s.in_plane.gramian_condition, s.out_of_plane.gramian_condition)}};
  const io::json forms = seed_closed_forms(pb);
  if (!forms.empty()) r.fields["seed_closed_forms"] = forms;
  r.tables.push_back(trajectory(s, pb.tau0, pb.T));
  r.plots.push_back(
      {"trajectory",
       "set terminal pngcairo size 900,900 noenhanced font ',11'\nset datafile separator ','\n"
       "set output 'trajectory.png'\nset multiplot layout 2,1\nset grid\n"
       "set title 'power-limited transfer: the path relative to O (rotating frame, units of l)'\n"
       "set xlabel 'x1 (along-track)'\nset ylabel 'x3 (radial)'\n"
       "plot 'trajectory.csv' skip 1 using 2:4 with lines lw 2 title 'in plane', "
       "'' skip 1 using 2:6 with lines lw 2 title 'x5 (out of plane) against x1'\n"
       "set title 'the optimal thrust acceleration'\nset xlabel 'tau'\nset ylabel 'u = A / (l n^2)'\n"
       "plot 'trajectory.csv' skip 1 using 1:8 with lines lw 2 title 'u1 (circumferential)', "
       "'' skip 1 using 1:9 with lines lw 2 title 'u2 (radial)', '' skip 1 using 1:10 with lines lw 2 "
       "title 'u3 (out of plane)'\nunset multiplot\n"});
  return r;
}

}  // namespace primer::transfer
