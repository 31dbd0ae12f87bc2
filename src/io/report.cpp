#include "primer/io/report.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include "primer/error.hpp"

namespace primer::io {

namespace {
// JSON has no NaN or infinity; they are written as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

json report::to_json() const {
  json j;
  j["problem"] = problem;
  j["status"] = solve::to_string(summary.status);
  j["message"] = summary.reason;
  j["cost"] = number(cost);
  j["summary"] = {{"iterations", summary.iterations},
                  {"evaluations", summary.evaluations},
                  {"continuation_steps", summary.continuation_steps},
                  {"residual_norm", number(summary.residual_norm)},
                  {"hamiltonian_drift", number(summary.hamiltonian_drift)},
                  {"max_condition_violation", number(summary.max_condition_violation)},
                  {"switching_residual", number(summary.switching_residual)},
                  {"wall_time", number(summary.wall_time)},
                  {"report", summary.report()}};
  j["warnings"] = warnings;
  for (const auto& [k, v] : fields.items()) j[k] = v;
  return j;
}

std::string to_csv(const table& t) {
  std::ostringstream os;
  for (std::size_t c = 0; c < t.columns.size(); ++c) os << (c ? "," : "") << t.columns[c];
  os << "\n";
  os.precision(17);
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) os << (c ? "," : "") << row[c];
    os << "\n";
  }
  return os.str();
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.filename().string());
}

void write_folder_atomically(const std::filesystem::path& dir,
                             const std::function<void(const std::filesystem::path& staging)>& fill) {
  namespace fs = std::filesystem;
  const fs::path target = fs::absolute(dir);
  const fs::path parent = target.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  std::random_device rd;
  const fs::path staging = parent / (target.filename().string() + ".partial-" + std::to_string(rd()));
  auto fail = [&](const std::string& what) {
    fs::remove_all(staging, ec);
    throw std::runtime_error("cannot write output folder '" + dir.string() + "': " + what);
  };
  if (!fs::create_directory(staging, ec)) fail("cannot create " + staging.string());
  try {
    fill(staging);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  // Replace the previous folder only now that the new one is complete.
  if (fs::exists(target)) {
    const fs::path old = parent / (target.filename().string() + ".old-" + std::to_string(rd()));
    fs::rename(target, old, ec);
    if (ec) fail("cannot move the previous " + target.string() + " aside");
    fs::rename(staging, target, ec);
    if (ec) {
      fs::rename(old, target, ec);
      fail("cannot replace " + target.string());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging, target, ec);
    if (ec) fail("cannot rename " + staging.string());
  }
}

void write_output_dir(const report& r, const std::filesystem::path& dir) {
  write_folder_atomically(dir, [&](const std::filesystem::path& staging) {
    write_text_file(staging / "result.json", r.to_json().dump(2) + "\n");
    for (const auto& t : r.tables) write_text_file(staging / (t.name + ".csv"), to_csv(t));
  });
}

}  // namespace primer::io
