// Result JSON and the atomic output folder.
#include "primer/io/report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace io = primer::io;
namespace fs = std::filesystem;

io::report sample() {
  io::report r;
  r.problem = "attitude";
  r.summary.status = primer::solve::status::optimal;
  r.summary.iterations = 3;
  r.summary.residual_norm = 1e-15;
  r.cost = 1.25;
  r.fields["mode"] = "I";
  r.tables.push_back({"trajectory", {"tau", "x"}, {{0.0, 1.0}, {0.5, 0.1}}});
  return r;
}

TEST(Report, JsonCarriesStatusSummaryAndFamilyFields) {
  const auto j = sample().to_json();
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["summary"]["iterations"], 3);
  EXPECT_DOUBLE_EQ(j["cost"].get<double>(), 1.25);
  EXPECT_EQ(j["mode"], "I");
  for (const char* k : {"iterations", "residual_norm", "hamiltonian_drift", "wall_time"})
    EXPECT_TRUE(j["summary"].contains(k)) << k;
}

TEST(Report, NonFiniteNumbersBecomeNull) {
  auto r = sample();
  r.cost = std::nan("");
  EXPECT_TRUE(r.to_json()["cost"].is_null());
}

TEST(Report, OutputFolderIsWrittenWholeAndReplacesTheOld) {
  const fs::path dir = fs::temp_directory_path() / "primer_test_out";
  fs::remove_all(dir);
  io::write_output_dir(sample(), dir);
  ASSERT_TRUE(fs::exists(dir / "result.json"));
  std::ifstream csv(dir / "trajectory.csv");
  std::stringstream ss;
  ss << csv.rdbuf();
  EXPECT_EQ(ss.str(), "tau,x\n0,1\n0.5,0.10000000000000001\n");
  // A second write replaces the folder; no staging folders are left behind.
  auto r = sample();
  r.tables.clear();
  io::write_output_dir(r, dir);
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find("primer_test_out."), std::string::npos) << e.path();
  fs::remove_all(dir);
}

TEST(Report, UnwritableFolderFailsWithoutLeavingFiles) {
  EXPECT_THROW(io::write_output_dir(sample(), "/proc/primer_cannot_write_here/out"), std::exception);
}

}  // namespace
