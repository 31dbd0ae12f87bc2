#pragma once
// The family-independent result of solving a problem file, its JSON form and its output folder.
//
// JSON (`primer solve --json`): {"problem", "status", "message", "cost", "summary": {"iterations",
// "residual_norm", "hamiltonian_drift", "max_condition_violation", "switching_residual",
// "continuation_steps", "wall_time"}, "warnings", ...the family's own fields}.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "primer/io/problem_file.hpp"
#include "primer/solve/summary.hpp"

namespace primer::io {

// A table written as CSV (a trajectory, a sweep).
struct table {
  std::string name;  // file stem: <name>.csv
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

// A figure of a result: a gnuplot script that reads the result's CSV tables (by file name, in the
// output folder) and writes <name>.png there.
struct plot {
  std::string name;
  std::string script;
};

struct report {
  std::string problem;  // the family
  solve::summary summary;
  double cost = 0.0;
  json fields = json::object();  // the family's own result fields
  std::vector<std::string> warnings;
  std::vector<table> tables;
  std::vector<plot> plots;

  [[nodiscard]] json to_json() const;
};

// What a gnuplot child process did: its exit code (127: the program was not found) and messages.
struct gnuplot_run {
  int code = 127;
  std::string messages;
};
// Runs `gnuplot script` with `folder` as its working directory.
gnuplot_run run_gnuplot(const std::filesystem::path& folder, const std::string& script,
                        const std::string& gnuplot = "gnuplot");

// Writes <dir>/result.json, <dir>/<table>.csv and, for each plot, <dir>/<plot>.gp and (drawn by
// `gnuplot`) <dir>/<plot>.png, atomically: everything goes to a fresh sibling folder first, which
// replaces `dir` only once complete, so a failure leaves no partial result. A missing or failing
// gnuplot is not an error: the returned warnings say so (and result.json lists them).
std::vector<std::string> write_output_dir(const report& r, const std::filesystem::path& dir,
                                          const std::string& gnuplot = "gnuplot");

// Calls `fill(staging)` on a fresh sibling folder of `dir`, then replaces `dir` with it, so that
// no partial result ever has the final name. An exception from `fill` removes the staging folder
// and is rethrown as std::runtime_error naming `dir`.
void write_folder_atomically(const std::filesystem::path& dir,
                             const std::function<void(const std::filesystem::path& staging)>& fill);

// Writes `text` to `path` (std::runtime_error when that fails).
void write_text_file(const std::filesystem::path& path, const std::string& text);

// CSV text of a table (full double precision).
std::string to_csv(const table& t);

}  // namespace primer::io
