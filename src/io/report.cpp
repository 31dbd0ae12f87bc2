#include "primer/io/report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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

gnuplot_run run_gnuplot(const std::filesystem::path& folder, const std::string& script, const std::string& gnuplot) {
  namespace fs = std::filesystem;
  const std::string log_name = script + ".log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  posix_spawn_file_actions_addopen(&actions, 1, log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string program = gnuplot, arg = script;
  char* argv[] = {program.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = -1;
  if (spawned == 0) waitpid(pid, &status, 0);
  gnuplot_run out;
  // posix_spawnp reports a program it cannot run as an error, the shell's way as exit 127.
  out.code = spawned != 0 ? 127 : WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const fs::path log = folder / log_name;
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  in.close();
  std::error_code ec;
  fs::remove(log, ec);
  out.messages = text.str();
  return out;
}

std::vector<std::string> write_output_dir(const report& r, const std::filesystem::path& dir,
                                          const std::string& gnuplot) {
  std::vector<std::string> warnings;
  write_folder_atomically(dir, [&](const std::filesystem::path& staging) {
    for (const auto& t : r.tables) write_text_file(staging / (t.name + ".csv"), to_csv(t));
    bool missing = false;
    for (const auto& p : r.plots) {
      const std::string script = p.name + ".gp";
      write_text_file(staging / script, p.script);
      if (missing) continue;
      const gnuplot_run g = run_gnuplot(staging, script, gnuplot);
      if (g.code == 127) {
        missing = true;
        warnings.push_back("gnuplot ('" + gnuplot + "') was not found, so the .png figures were not drawn; install it "
                           "(Debian: apt-get install gnuplot-nox) and run `gnuplot <name>.gp` in " + dir.string());
      } else if (g.code != 0 || !std::filesystem::exists(staging / (p.name + ".png"))) {
        warnings.push_back("gnuplot failed on " + script + " (exit " + std::to_string(g.code) + "): " + g.messages);
      }
    }
    json j = r.to_json();
    for (const auto& w : warnings) j["warnings"].push_back(w);
    write_text_file(staging / "result.json", j.dump(2) + "\n");
  });
  return warnings;
}

}  // namespace primer::io
