// primer: the command-line client of the library. No solver logic lives here.
//
// Exit codes: 0 solved, 2 invalid input, 3 infeasible or not converged, 1 internal error.
// `primer map` exits 0 when the map is written, even if some points are infeasible (the summary
// line counts them), and 2 for a malformed --grid, a key that is not numeric, or when every
// point is invalid input.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <iostream>

#include "primer/error.hpp"
#include "primer/io/map.hpp"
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

// Runs `body`, mapping input_error to exit 2 and any other exception to exit 1.
template <class F>
int guarded(bool as_json, const F& body) {
  try {
    return body();
  } catch (const primer::input_error& e) {
    print_error(as_json, "invalid_input", e.what(), e.field());
    return invalid;
  } catch (const std::exception& e) {
    print_error(as_json, "internal", e.what());
    return internal;
  }
}

primer::io::json load(const std::string& file, const std::vector<std::string>& sets) {
  auto doc = primer::io::load_problem_file(file);
  for (const auto& s : sets) primer::io::apply_override(doc, s);
  return doc;
}

int run_solve(const std::string& file, const std::vector<std::string>& sets, bool as_json,
              const std::string& out_dir) {
  return guarded(as_json, [&] {
    auto report = primer::solve_problem(load(file, sets));
    if (!out_dir.empty()) {
      const char* gnuplot = std::getenv("PRIMER_GNUPLOT");
      for (auto& w : primer::io::write_output_dir(report, out_dir, gnuplot ? gnuplot : "gnuplot"))
        report.warnings.push_back(std::move(w));
    }
    if (as_json)
      std::cout << report.to_json().dump(2) << "\n";
    else
      print_human(report);
    return exit_for(report.summary.status);
  });
}

// A one-line progress bar on stderr, redrawn in place; only on a terminal.
void draw_progress(std::size_t done, std::size_t total) {
  const int width = 40;
  const auto filled = static_cast<int>(width * done / total);
  std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done << "/" << total
            << (done == total ? "\n" : "") << std::flush;
}

int run_map(const std::string& file, const std::vector<std::string>& grids, const std::vector<std::string>& sets,
            bool as_json, const std::string& out_dir) {
  return guarded(as_json, [&] {
    const auto doc = load(file, sets);
    std::vector<primer::io::grid_axis> axes;
    for (const auto& g : grids) axes.push_back(primer::io::parse_grid(g));
    primer::io::map_options options;
    if (isatty(STDERR_FILENO)) options.progress = draw_progress;
    const auto result = primer::io::run_map(doc, axes, options);
    const auto counts = result.status_counts();
    std::string title = std::filesystem::path(file).filename().string();
    for (const auto& a : axes) title += "  " + a.key;
    const char* gnuplot = std::getenv("PRIMER_GNUPLOT");
    const auto files = primer::io::write_map_dir(result, out_dir, title, gnuplot ? gnuplot : "gnuplot");
    if (as_json) {
      auto j = primer::io::map_summary(result);
      j["status"] = "done";
      j["dir"] = out_dir;
      j["png"] = files.png;
      j["warnings"] = files.warnings;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "map: " << result.points.size() << " points in " << result.wall_time << " s on " << result.threads
                << " threads:";
      for (const auto& [status, n] : counts) std::cout << " " << n << " " << status;
      std::cout << "\n  wrote " << out_dir << "/map.csv, map.json, map.gp" << (files.png ? ", map.png" : "") << "\n";
      for (const auto& w : files.warnings) std::cout << "  warning: " << w << "\n";
    }
    return solved;
  });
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

  auto* map = app.add_subcommand("map", "solve a problem file over a 1-D or 2-D grid of a numeric key");
  std::string map_file, map_dir = "primer-map";
  std::vector<std::string> grids, map_sets;
  bool map_json = false;
  map->add_option("FILE", map_file, "problem file (YAML)")->required();
  map->add_option("--grid", grids, "sweep KEY=LO:HI:N (KEY: name, a.b or x0[2]); once or twice")
      ->required()
      ->take_all();
  map->add_option("--set", map_sets, "override a key: KEY=VALUE (vectors as [a,b,c])")->take_all();
  map->add_flag("--json", map_json, "print the summary as one JSON object on stdout");
  map->add_option("--out", map_dir, "folder of map.csv, map.json, map.gp, map.png");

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
  if (map->parsed()) return run_map(map_file, grids, map_sets, map_json, map_dir);
  return run_demo(demo_dir);
}
