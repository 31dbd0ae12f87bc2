#include "primer/run.hpp"

#include <cstdio>

#include "primer/attitude/problem_file.hpp"
#include "primer/error.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/problem_file.hpp"
#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/departure.hpp"
#include "primer/transfer/problem_file.hpp"
#include "primer/version.hpp"

namespace primer {

const std::vector<std::string>& problem_families() {
  static const std::vector<std::string> families = {"attitude", "power_limited", "limited_thrust"};
  return families;
}

io::report solve_problem(const io::json& doc) {
  if (!doc.is_object()) throw input_error("problem", "a problem document must be a mapping of keys");
  io::key_reader keys(doc, "problem file");
  const std::string family = keys.choice("problem", problem_families());
  if (family == "attitude") return attitude::solve_file(doc);
  if (family == "power_limited") return transfer::solve_file(doc);
  if (family == "limited_thrust") return thrust::solve_file(doc);
  throw input_error("problem", "problem family '" + family + "' has no solver");
}

std::vector<demo_section> run_demo() {
  std::vector<demo_section> out;
  demo_section att{"Attitude: reaction jets (seed 000, sections 1.5 and 1.6)",
                   "Pitch x5'' = u3 (eq. 1.10) and roll/yaw coupled through c (eq. 1.9), |u| <= 1, "
                   "normalised time. Closed forms and the exact switching-time solver beside the "
                   "generic indirect-shooting engine (linear guess, homotopy, switching events) and "
                   "the seed's first-order theory; one row asks for a settling time below the minimum.",
                   {{"problem", "method", "x0", "T", "status", "cost", "structure"}}};
  for (auto& row : attitude::demo_rows()) att.table.push_back(std::move(row));
  out.push_back(std::move(att));

  demo_section lt{"Limited thrust (seed 002, Fraeijs de Veubeke 1965; Bryson and Ho)",
                  "Bounded thrust a, exhaust velocity c, inverse-square field, the PMP engine's indirect "
                  "shooting with an automatic start. Bryson and Ho's maximum-radius transfer from the unit "
                  "circle in t_f = 3.32 (a = 0.1405, mass rate 0.0749), published r(t_f) = 1.525278, solved "
                  "in the polar coordinates of section 3 and in section 4's (h, u, v).",
                  {{"problem", "formulation", "status", "r(t_f)", "boundary residual", "H drift", "min Hbar_1"}}};
  for (auto f : {thrust::formulation::polar, thrust::formulation::huv}) {
    thrust::max_radius_problem pb;
    pb.formulation = f;
    const auto s = thrust::solve_max_radius(pb);
    char r[32], res[32], drift[32], sw[32];
    std::snprintf(r, sizeof r, "%.10f", s.final_radius);
    std::snprintf(res, sizeof res, "%.1e", s.summary.residual_norm);
    std::snprintf(drift, sizeof drift, "%.1e", s.summary.hamiltonian_drift);
    std::snprintf(sw, sizeof sw, "%.3f", s.min_switching);
    lt.table.push_back({"maximum radius, t_f = 3.32", f == thrust::formulation::polar ? "polar (3.1-3.9)" : "(h, u, v) (4.1-4.7)",
                        solve::to_string(s.summary.status), r, res, drift, sw});
  }
  out.push_back(std::move(lt));

  demo_section pl{"Power-limited transfers (seed 000, chapter 3): exact linear theory",
                  "Minimum J = 1/2 int |u|^2 between neighbouring coplanar ellipses with aligned apse lines "
                  "(section 3.5a: lambda = 0.1, eccentricity eps, E = 1, psi = 0), eqs. 3.11-3.12 with the "
                  "terminal conditions 3.40-3.42 solved exactly by the LQ engine (transition matrix and "
                  "Gramian), the departure tau0 the global minimum over [0, 2 pi), beside the seed's rule "
                  "eq. 3.50 and the circle-to-circle closed form eq. 3.75.",
                  {{"eps", "T", "status", "J_opt (exact)", "tau0_opt (exact)", "tau0 (eq. 3.50)", "J at eq. 3.50",
                    "J0 (eq. 3.75)", "local minima"}}};
  const double pi = 3.141592653589793;
  for (double eps : {0.01, 0.2}) {
    for (double T : {pi, 3 * pi}) {
      transfer::rotating_frame_problem pb;
      pb.eps = eps;
      pb.lambda = 0.1;
      pb.T = T;
      const auto best = transfer::optimal_departure(pb);
      const auto rule = transfer::departure_rule_aligned(T);
      char b[8][40];
      std::snprintf(b[0], sizeof b[0], "%.2f", eps);
      std::snprintf(b[1], sizeof b[1], "%.4f", T);
      std::snprintf(b[2], sizeof b[2], "%.8e", best.cost);
      std::snprintf(b[3], sizeof b[3], "%.4f", best.tau0);
      std::snprintf(b[4], sizeof b[4], "%s", rule ? std::to_string(*rule).c_str() : "-");
      double j_rule = 0.0;
      if (rule) {
        pb.tau0 = *rule;
        j_rule = transfer::rotating_frame_cost(pb);
      }
      std::snprintf(b[5], sizeof b[5], "%.8e", j_rule);
      std::snprintf(b[6], sizeof b[6], "%.8e", transfer::circle_in_plane_cost(0.1, T));
      std::snprintf(b[7], sizeof b[7], "%d", best.local_minima);
      pl.table.push_back({b[0], b[1], solve::to_string(best.summary.status), b[2], b[3], b[4], rule ? b[5] : "-",
                          b[6], b[7]});
    }
  }
  out.push_back(std::move(pl));

  demo_section ex{"Orbit-transfer example files (examples/transfer, examples/thrust)",
                  "Each example problem file of the power_limited and limited_thrust families, solved as "
                  "`primer solve FILE` would solve it.",
                  {{"file", "status", "cost", "detail", "residual"}}};
  for (const auto& e : built_in_examples()) {
    const io::report r = solve_problem(io::parse_yaml(e.text, e.path));
    const auto& f = r.fields;
    char cost[32], res[32], detail[96] = "";
    std::snprintf(cost, sizeof cost, "%.10g", r.cost);
    std::snprintf(res, sizeof res, "%.1e", r.summary.residual_norm);
    if (f.contains("delta_theta"))
      std::snprintf(detail, sizeof detail, "tau0 = %.6f, delta_theta = %.6f", f["tau0"].get<double>(),
                    f["delta_theta"].get<double>());
    else if (f.contains("final_radius"))
      std::snprintf(detail, sizeof detail, "r(t_f) = %.10f, M(t_f) = %.6f", f["final_radius"].get<double>(),
                    f["final_mass"].get<double>());
    ex.table.push_back({std::string(e.path), solve::to_string(r.summary.status), cost, detail, res});
  }
  out.push_back(std::move(ex));
  return out;
}

std::string demo_markdown(const std::vector<demo_section>& sections) {
  std::string md = "# primer demo\n\nprimer " + std::string(version_string) +
                   ": optimal spacecraft controls by Pontryagin's maximum principle.\n";
  for (const auto& s : sections) {
    md += "\n## " + s.title + "\n\n" + s.description + "\n\n";
    for (std::size_t r = 0; r < s.table.size(); ++r) {
      md += "|";
      for (const auto& cell : s.table[r]) md += " " + cell + " |";
      md += "\n";
      if (r == 0) {
        md += "|";
        for (std::size_t c = 0; c < s.table[r].size(); ++c) md += "---|";
        md += "\n";
      }
    }
  }
  return md;
}

}  // namespace primer
