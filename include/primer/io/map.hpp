#pragma once
// Parameter maps: solve a problem document over a 1-D or 2-D grid of one or two numeric keys, in
// parallel, and write the result as CSV, a JSON summary and a gnuplot script (and PNG).
//
// Grid syntax (`primer map --grid`): KEY=LO:HI:N, N >= 2 points from LO to HI inclusive,
// value_i = LO + (HI - LO) i / (N - 1), rounded to 15 significant digits so that -0.3:0.3:5 gives
// 0.15 rather than 0.14999999999999997 (LO and HI are exact). KEY is a key path:
//   name            a top-level key (T, c)
//   a.b             a key of a nested mapping (as in --set)
//   x0[2]           element 2 (0-based) of a list: x0[0] is the seed's x1^0, x0[2] is x3^0
//   a.b[1][0]       any mix of the two
// A list element must exist (the index must be below the list's length); a mapping key may be
// absent (it is added). The value at the path must be a number when present.
//
// Order: the first grid key varies slowest (row-major), so point p of an n0 x n1 grid has
// indices (p / n1, p % n1). The result order never depends on the thread schedule.
//
// CSV columns: the grid keys, status, message, cost, summary.<name> for every numeric summary
// field, then every scalar result field of the family, nested objects flattened with dots
// (pmp_checks.max_condition_violation) and in order of first appearance over the grid. Strings
// are quoted (RFC 4180, "" for a quote); booleans are 1/0; non-finite numbers and fields a point
// lacks are empty. Lists (x0, switch_times.u1, arcs, costate0) are skipped: their length varies
// from point to point. A point that fails is a row with its status (infeasible, not_converged,
// error, or invalid_input for an input_error at that point) and its message.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "primer/io/problem_file.hpp"

namespace primer::io {

// One axis of the grid.
struct grid_axis {
  std::string key;  // key path, as given
  double lo = 0.0;
  double hi = 0.0;
  std::size_t n = 0;  // number of points, >= 2

  [[nodiscard]] double value(std::size_t i) const;
};

// Parses KEY=LO:HI:N (input_error naming --grid, the allowed form and the value given).
grid_axis parse_grid(std::string_view text);

// Sets the number at a key path (syntax above). input_error when the path is malformed, an index
// is out of range, or the value there is not a number.
void set_key_path(json& doc, const std::string& path, double value);

// The result of one grid point.
struct map_point {
  std::vector<double> at;  // the grid values, one per axis
  std::string status;      // optimal, infeasible, not_converged, error, invalid_input
  std::string message;
  std::string field;  // for invalid_input: the key the input_error names
  double cost = 0.0;  // NaN unless solved
  std::string mode;   // the family's `mode` field, empty if none
  // Flattened scalar columns (name, CSV cell text), in the family's order.
  std::vector<std::pair<std::string, std::string>> cells;
};

struct map_result {
  std::vector<grid_axis> axes;
  std::vector<map_point> points;  // row-major, first axis slowest
  std::vector<std::string> columns;  // CSV columns after the grid keys
  double wall_time = 0.0;            // seconds
  unsigned threads = 1;

  [[nodiscard]] std::map<std::string, std::size_t> status_counts() const;
};

struct map_options {
  // Worker threads; 0 means std::thread::hardware_concurrency().
  unsigned threads = 0;
  // Called on the calling thread with (points done, total), about ten times a second and once at
  // the end; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

// Solves `doc` at every grid point (1 or 2 axes). The axes are validated first (input_error for a
// key path that does not address a number); failures at a point are rows, not exceptions, unless
// every point is invalid input (an unknown key, say): that throws the first point's input_error.
map_result run_map(const json& doc, const std::vector<grid_axis>& axes, const map_options& options = {});

// The CSV text (header + one row per point).
std::string map_csv(const map_result& r);

// The JSON summary: grid, points, counts per status, min/max cost (over optimal points, with
// where they occur), wall time, threads.
json map_summary(const map_result& r);

// The gnuplot script that draws map.png from the data embedded in it (self-contained): for two
// axes the mode regions coloured and labelled at their centroids with iso-cost contours over
// them; for one axis cost against the key, the points coloured by mode.
std::string map_gnuplot_script(const map_result& r, const std::string& title);

// What write_map_dir did.
struct map_files {
  std::filesystem::path dir;
  bool png = false;
  std::vector<std::string> warnings;  // e.g. gnuplot missing, with how to get the PNG
};

// Writes map.csv, map.json, map.gp into `dir` atomically (a staging folder renamed at the end)
// and runs `gnuplot` (a child process, in the staging folder) to make map.png. A missing or
// failing gnuplot is a warning, not an error.
map_files write_map_dir(const map_result& r, const std::filesystem::path& dir, const std::string& title,
                        const std::string& gnuplot = "gnuplot");

}  // namespace primer::io
