#include "primer/run.hpp"

#include "primer/attitude/problem_file.hpp"
#include "primer/error.hpp"
#include "primer/version.hpp"

namespace primer {

const std::vector<std::string>& problem_families() {
  static const std::vector<std::string> families = {"attitude"};
  return families;
}

io::report solve_problem(const io::json& doc) {
  if (!doc.is_object()) throw input_error("problem", "a problem document must be a mapping of keys");
  io::key_reader keys(doc, "problem file");
  const std::string family = keys.choice("problem", problem_families());
  if (family == "attitude") return attitude::solve_file(doc);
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
