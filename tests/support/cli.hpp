#pragma once
// Runs the primer command line (PRIMER_CLI, set by tests/cli/CMakeLists.txt) and captures stdout.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

// Whether `path` is a file that starts with the PNG signature.
inline bool is_png(const std::filesystem::path& path) {
  std::ifstream png(path, std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  return std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace primer::test
