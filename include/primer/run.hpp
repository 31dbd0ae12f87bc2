#pragma once
// The library's entry points for problem files and the demo, shared by the CLI and (later) the
// Python module: dispatch on the `problem:` key to the family that solves it.
#include <string>
#include <string_view>
#include <vector>

#include "primer/io/report.hpp"

namespace primer {

// The families a problem file can name.
const std::vector<std::string>& problem_families();

// Solves a problem document. Throws primer::input_error for invalid input.
io::report solve_problem(const io::json& doc);

// An example problem file compiled into the library (the orbit-transfer examples, which the demo
// solves): its path in the source tree and its text.
struct built_in_example {
  std::string_view path;
  std::string_view text;
};
const std::vector<built_in_example>& built_in_examples();

// One section of the demo report: a title, a sentence, and a table (first row = header).
struct demo_section {
  std::string title;
  std::string description;
  std::vector<std::vector<std::string>> table;
};

// Solves the built-in showcase problems of every family.
std::vector<demo_section> run_demo();

// The markdown report of the demo sections.
std::string demo_markdown(const std::vector<demo_section>& sections);

}  // namespace primer
