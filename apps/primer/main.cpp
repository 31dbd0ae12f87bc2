// primer: the command-line client of the library. No solver logic lives here.
//
// Exit codes: 0 solved, 2 invalid input, 3 infeasible or not converged, 1 internal error.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "primer/error.hpp"
#include "primer/run.hpp"
#include "primer/version.hpp"

namespace {

enum exit_code { solved = 0, internal = 1, invalid = 2, unsolved = 3 };

int exit_for(primer::solve::status s) {
  switch (s) {
    case primer::solve::status::optimal: return solved;
    case primer::solve::status::infeasible:
    case primer::solve::status::not_converged: return unsolved;
    case primer::solve::status::error: return internal;
  }
  return internal;
}

void print_error(bool as_json, const std::string& kind, const std::string& message,
                 const std::string& field = "") {
  if (as_json) {
    primer::io::json j = {{"status", "error"}, {"error", kind}, {"message", message}};
    if (!field.empty()) j["field"] = field;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cerr << "primer: " << message << "\n";
  }
}

void print_human(const primer::io::report& r) {
  std::cout << r.problem << ": " << primer::solve::to_string(r.summary.status);
  if (r.summary.status == primer::solve::status::optimal)
    std::cout << ", cost " << r.cost << "\n  " << r.summary.report() << "\n";
  else
    std::cout << "\n  " << r.summary.reason << "\n";
  for (const auto& [k, v] : r.fields.items())
    if (k != "arcs") std::cout << "  " << k << ": " << v.dump() << "\n";
  for (const auto& w : r.warnings) std::cout << "  warning: " << w << "\n";
}

int run_solve(const std::string& file, const std::vector<std::string>& sets, bool as_json,
              const std::string& out_dir) {
  try {
    auto doc = primer::io::load_problem_file(file);
    for (const auto& s : sets) primer::io::apply_override(doc, s);
    const auto report = primer::solve_problem(doc);
    if (as_json)
      std::cout << report.to_json().dump(2) << "\n";
    else
      print_human(report);
    if (!out_dir.empty()) primer::io::write_output_dir(report, out_dir);
    return exit_for(report.summary.status);
  } catch (const primer::input_error& e) {
    print_error(as_json, "invalid_input", e.what(), e.field());
    return invalid;
  } catch (const std::exception& e) {
    print_error(as_json, "internal", e.what());
    return internal;
  }
}

int run_demo(const std::string& out_dir) {
  try {
    const auto sections = primer::run_demo();
    for (const auto& s : sections) {
      std::cout << "\n" << s.title << "\n";
      std::vector<std::size_t> width(s.table.front().size(), 0);
      for (const auto& row : s.table)
        for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
      for (const auto& row : s.table) {
        for (std::size_t c = 0; c < row.size(); ++c) {
          std::cout << (c ? "  " : "  ") << row[c];
          if (c + 1 < row.size()) std::cout << std::string(width[c] - row[c].size(), ' ');
        }
        std::cout << "\n";
      }
    }
    namespace fs = std::filesystem;
    fs::create_directories(out_dir);
    const fs::path report = fs::path(out_dir) / "report.md";
    const fs::path partial = fs::path(out_dir) / "report.md.partial";
    {
      std::ofstream md(partial);
      md << primer::demo_markdown(sections);
      if (!md) throw std::runtime_error("cannot write " + partial.string());
    }
    fs::rename(partial, report);
    std::cout << "\nreport written to " << report.string() << "\n";
    return solved;
  } catch (const std::exception& e) {
    std::cerr << "primer demo: " << e.what() << "\n";
    return internal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"primer: optimal spacecraft controls by Pontryagin's maximum principle"};
  app.set_version_flag("--version", std::string("primer ") + primer::version_string);
  app.require_subcommand(1);

  auto* solve = app.add_subcommand("solve", "solve a YAML problem file");
  std::string file, out_dir;
  std::vector<std::string> sets;
  bool as_json = false;
  solve->add_option("FILE", file, "problem file (YAML)")->required();
  solve->add_option("--set", sets, "override a key: KEY=VALUE (vectors as [a,b,c])")->take_all();
  solve->add_flag("--json", as_json, "print one JSON object on stdout");
  solve->add_option("--out", out_dir, "write result.json and trajectory CSV files into DIR");

  auto* demo = app.add_subcommand("demo", "solve the built-in showcase problems and write a report");
  std::string demo_dir = "primer-demo";
  demo->add_option("--out", demo_dir, "folder of report.md");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : invalid;
  }
  if (solve->parsed()) return run_solve(file, sets, as_json, out_dir);
  return run_demo(demo_dir);
}
