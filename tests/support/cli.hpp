#pragma once
// Runs the primer command line (PRIMER_CLI, set by tests/cli/CMakeLists.txt) and captures stdout.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace primer::test {

struct run_result {
  int code;
  std::string out;
};

// `env` is prefixed to the command ("NAME=value "); stderr is discarded.
inline run_result run_cli(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + std::string(PRIMER_CLI) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace primer::test
