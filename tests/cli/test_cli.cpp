// The command line end to end: the examples of the issue, exit codes, JSON, --out, demo.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "primer/attitude/nonlinear.hpp"
#include "support/cli.hpp"
#include "support/tolerance.hpp"

namespace {

namespace fs = std::filesystem;
using primer::test::near;

using primer::test::run_result;

run_result run(const std::string& args, const std::string& env = "") { return primer::test::run_cli(args, env); }

std::string example(const char* name) { return std::string(PRIMER_SOURCE_DIR) + "/examples/attitude/" + name; }

TEST(Cli, TimeOptimalExamplePrintsTheSeedSettlingTime) {
  const auto r = run("solve " + example("pitch_time.yaml") + " --set x0=[0.3,-0.1] --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "optimal");
  // Eq. (1.20), Mode I: sqrt(2 x6^2 + 4 x5) + x6.
  EXPECT_TRUE(near(j["settling_time"].get<double>(), std::sqrt(2 * 0.01 + 1.2) - 0.1, 1e-15));
  EXPECT_EQ(j["mode"], "I");
  for (const char* k : {"iterations", "residual_norm", "hamiltonian_drift", "wall_time"})
    EXPECT_TRUE(j["summary"].contains(k)) << k;
}

TEST(Cli, InfeasibleSettlingTimeExitsThreeWithTheMinimum) {
  const auto r = run("solve " + example("pitch_fuel.yaml") + " --set x0=[0.3,0] --set T=0.5 --json");
  EXPECT_EQ(r.code, 3);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_NE(j["message"].get<std::string>().find("1.0954"), std::string::npos);
}

TEST(Cli, WrongVectorLengthExitsTwoAndNamesTheKey) {
  const auto r = run("solve " + example("pitch_time.yaml") + " --set x0=[1] --json");
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "error");
  EXPECT_EQ(j["field"], "x0");
  EXPECT_NE(j["message"].get<std::string>().find("'x0'"), std::string::npos);
}

TEST(Cli, BadInputsExitTwo) {
  for (const char* set : {"--set T=.nan", "--set T=-1", "--set criterion=energy", "--set colour=red",
                          "--set x0=[a,b]", "--set method=guess"}) {
    const auto r = run("solve " + example("pitch_fuel.yaml") + " " + set + " --json");
    EXPECT_EQ(r.code, 2) << set << ": " << r.out;
    EXPECT_TRUE(nlohmann::json::accept(r.out)) << set;
  }
  EXPECT_EQ(run("solve /nonexistent.yaml").code, 2);
  EXPECT_EQ(run("solve").code, 2);
}

TEST(Cli, ShootingMethodAgreesThroughTheCommandLine) {
  const auto a = run("solve " + example("pitch_fuel.yaml") + " --json");
  const auto b = run("solve " + example("pitch_fuel.yaml") + " --set method=shooting --json");
  ASSERT_EQ(a.code, 0);
  ASSERT_EQ(b.code, 0);
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_TRUE(near(jb["fuel"].get<double>(), ja["fuel"].get<double>(), 1e-10));
}

TEST(Cli, OutWritesResultAndTrajectory) {
  const fs::path dir = fs::temp_directory_path() / "primer_cli_out";
  fs::remove_all(dir);
  const auto r = run("solve " + example("pitch_fuel.yaml") + " --out " + dir.string());
  ASSERT_EQ(r.code, 0);
  EXPECT_TRUE(fs::exists(dir / "result.json"));
  EXPECT_TRUE(fs::exists(dir / "trajectory.csv"));
  fs::remove_all(dir);
  // Invalid input writes nothing.
  EXPECT_EQ(run("solve " + example("pitch_fuel.yaml") + " --set T=-2 --out " + dir.string()).code, 2);
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Cli, DemoWritesTheReport) {
  const fs::path dir = fs::temp_directory_path() / "primer_cli_demo";
  fs::remove_all(dir);
  const auto r = run("demo --out " + dir.string());
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("pitch, time-optimal"), std::string::npos);
  // The limited-thrust section: Bryson and Ho's maximum radius to the published digits.
  EXPECT_NE(r.out.find("1.525277"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Power-limited transfers"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  fs::remove_all(dir);
}

TEST(Cli, RollYawExampleGivesTheTable12Mode) {
  const auto r = run("solve " + example("roll_yaw_time.yaml") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "I.2");
  EXPECT_LE(j["pmp_checks"]["max_condition_violation"].get<double>(), 1e-10);
  EXPECT_LE(j["terminal_miss"].get<double>(), 1e-12);
  EXPECT_EQ(j["switch_times"]["u1"].size() + j["switch_times"]["u2"].size(), 3u);
  // Wrong length for these axes, and keys that do not apply, are named.
  const auto bad = run("solve " + example("roll_yaw_time.yaml") + " --set x0=[0.1,0.2] --json");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(nlohmann::json::parse(bad.out)["field"], "x0");
  EXPECT_EQ(run("solve " + example("pitch_time.yaml") + " --set c=0.1 --json").code, 2);
}

TEST(Cli, RollYawFuelExampleIsCertifiedAndInfeasibleBelowTheMinimum) {
  const auto r = run("solve " + example("roll_yaw_fuel.yaml") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["mode"].get<std::string>().empty());
  EXPECT_LE(std::abs(j["pmp_checks"]["duality_gap"].get<double>()), 1e-10);
  EXPECT_LE(j["terminal_miss"].get<double>(), 1e-10);
  EXPECT_EQ(j["switch_times"]["u1"].size() + j["switch_times"]["u2"].size(), 4u);
  // T below the minimum settling time: exit 3, the minimum stated.
  const auto low = run("solve " + example("roll_yaw_fuel.yaml") + " --set T=0.3 --json");
  EXPECT_EQ(low.code, 3);
  const auto jl = nlohmann::json::parse(low.out);
  EXPECT_EQ(jl["status"], "infeasible");
  EXPECT_NE(jl["message"].get<std::string>().find("minimum settling time"), std::string::npos) << low.out;
}

TEST(Cli, WheelsAndPlantKeysAreCheckedAndNamed) {
  auto field = [&](const std::string& args) {
    const auto r = run("solve " + args + " --json");
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    return nlohmann::json::parse(r.out).value("field", std::string());
  };
  EXPECT_EQ(field(example("pitch_time.yaml") + " --set k=1"), "k");
  EXPECT_EQ(field(example("roll_yaw_time.yaml") + " --set plant=nonlinear"), "plant");
  EXPECT_EQ(field(example("all_time_nonlinear.yaml") + " --set inertia=[1,2]"), "inertia");
  EXPECT_EQ(field(example("all_time_nonlinear.yaml") + " --set gravity_gradient=3"), "gravity_gradient");
  // The seed's minimum-energy relations start from rest in inertial space (eq. 2.18).
  EXPECT_EQ(field(example("wheels_roll_yaw_energy.yaml") + " --set model=seed --set x0=[0.07,0,0.05,0]"), "x0");
  // The nonlinear plant's miss is reported beside the linear solution's certificate.
  const auto r = run("solve " + example("all_time_nonlinear.yaml") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["terminal_miss"].get<double>(), 1e-5);  // the linear optimum misses on the plant
  EXPECT_LT(j["terminal_miss"].get<double>(), 0.05);
}

// Section 1.7: the time-varying plant, its keys, and the seed's constant-rate replacement beside it.
TEST(Cli, EllipticOrbitReportsTheConstantRateReplacement) {
  auto field = [&](const std::string& args) {
    const auto r = run("solve " + args + " --json");
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    return nlohmann::json::parse(r.out).value("field", std::string());
  };
  EXPECT_EQ(field(example("roll_yaw_time.yaml") + " --set orbit_rate=seed"), "orbit_rate");
  EXPECT_EQ(field(example("pitch_time.yaml") + " --set c=0.2"), "c");
  EXPECT_EQ(field(example("roll_yaw_time_elliptic.yaml") + " --set method=shooting"), "method");
  EXPECT_EQ(field(example("roll_yaw_time_elliptic.yaml") + " --set orbit_rate=seed --set eccentricity=0.6"),
            "eccentricity");
  EXPECT_EQ(field(example("wheels_pitch_time.yaml") + " --set eccentricity=0.1"), "eccentricity");
  const auto exact = run("solve " + example("roll_yaw_time_elliptic.yaml") + " --json");
  ASSERT_EQ(exact.code, 0) << exact.out;
  const auto je = nlohmann::json::parse(exact.out);
  EXPECT_LE(je["terminal_miss"].get<double>(), 1e-10);
  const double replacement_miss = je["constant_rate"]["terminal_miss"].get<double>();
  EXPECT_GT(replacement_miss, 1e-6);
  const auto seed = run("solve " + example("roll_yaw_time_elliptic.yaml") + " --set model=seed --json");
  ASSERT_EQ(seed.code, 0) << seed.out;
  const auto js = nlohmann::json::parse(seed.out);
  EXPECT_TRUE(near(js["terminal_miss"].get<double>(), replacement_miss, 1e-12));
  EXPECT_TRUE(near(js["time_varying"]["settling_time"].get<double>(), je["settling_time"].get<double>(), 1e-12));
  // Infeasible below the time-varying plant's minimum settling time, which the message states.
  const auto inf = run("solve " + example("pitch_fuel_elliptic.yaml") + " --set T=0.5 --json");
  EXPECT_EQ(inf.code, 3) << inf.out;
  EXPECT_NE(inf.out.find("minimum settling time"), std::string::npos) << inf.out;
}

// Reaction wheels on all axes (Fig. 2.4's state): the nonlinear plant misses, its Jacobian does
// not; the wheel keys are checked and named.
TEST(Cli, WheelsOnTheNonlinearPlant) {
  const auto r = run("solve " + example("wheels_all_nonlinear.yaml") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["terminal_miss"].get<double>(), 1e-3);
  EXPECT_LT(j["terminal_miss"].get<double>(), 0.05);
  EXPECT_EQ(j["switch_times"]["u3"].size(), 1u);
  const auto lin = run("solve " + example("wheels_all_nonlinear.yaml") + " --set plant=linear --json");
  ASSERT_EQ(lin.code, 0) << lin.out;
  EXPECT_LT(nlohmann::json::parse(lin.out)["terminal_miss"].get<double>(), 1e-9);
  auto field = [&](const std::string& args) {
    const auto e = run("solve " + args + " --json");
    EXPECT_EQ(e.code, 2) << args << ": " << e.out;
    return nlohmann::json::parse(e.out).value("field", std::string());
  };
  // Minimum energy open loop from Fig. 2.4's x0 (body rates b != 0, outside the seed's eq. 2.18):
  // solved by the exact solver; the nonlinear plant misses the origin and says by how much.
  const auto eo = run("solve " + example("wheels_all_nonlinear.yaml") + " --set criterion=energy --set T=3 --json");
  ASSERT_EQ(eo.code, 0) << eo.out;
  EXPECT_GT(nlohmann::json::parse(eo.out)["terminal_miss"].get<double>(), 1e-6);
  // The wheels' minimum-energy closed loop: Fig. 2.4's x0 (b != 0) is taken; cost is the energy;
  // T below the minimum settling time is infeasible with the minimum; a bad sample period is named.
  const auto en = run("solve " + example("wheels_all_energy_closed_loop.yaml") + " --json");
  ASSERT_EQ(en.code, 0) << en.out;
  const auto ej = nlohmann::json::parse(en.out);
  EXPECT_EQ(ej["cost"].get<double>(), ej["energy"].get<double>());
  EXPECT_LE(ej["final_angle_error"].get<double>(), 1e-6);
  EXPECT_LE(ej["final_rate_error"].get<double>(), 1e-6);
  EXPECT_TRUE(ej["open_loop"].contains("fuel"));
  const auto short_T = run("solve " + example("wheels_all_energy_closed_loop.yaml") + " --set T=0.5 --json");
  EXPECT_EQ(short_T.code, 3) << short_T.out;
  EXPECT_NE(short_T.out.find("minimum settling time"), std::string::npos) << short_T.out;
  EXPECT_EQ(field(example("wheels_all_energy_closed_loop.yaml") + " --set sample_period=0"), "sample_period");
  EXPECT_EQ(field(example("wheels_all_nonlinear.yaml") + " --set eccentricity=0.1"), "eccentricity");
  EXPECT_EQ(field(example("all_time_nonlinear.yaml") + " --set gyroscopic_coupling=true"), "gyroscopic_coupling");
  EXPECT_EQ(field(example("wheels_all_nonlinear.yaml") + " --set loop_model=spherical"), "loop_model");
  // Closed loop: within 1e-6 of the origin, later than the open loop by less than its miss costs.
  const auto cl = run("solve " + example("wheels_all_closed_loop.yaml") + " --json");
  ASSERT_EQ(cl.code, 0) << cl.out;
  const auto c = nlohmann::json::parse(cl.out);
  EXPECT_EQ(c["status"], "optimal");
  EXPECT_LE(c["final_angle_error"].get<double>(), 1e-6);
  EXPECT_LE(c["final_rate_error"].get<double>(), 1e-6);
  EXPECT_GT(c["settling_time"].get<double>(), c["open_loop"]["settling_time"].get<double>());
  EXPECT_LT(c["settling_time"].get<double>(), c["open_loop"]["settling_time"].get<double>() + 0.5);
  EXPECT_GT(c["energy"].get<double>(), 0.0);
}

// The fuel closed loop: cost is the fuel, settling near T.
TEST(Cli, FuelClosedLoop) {
  const auto r = run("solve " + example("all_fuel_closed_loop.yaml") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cost"].get<double>(), j["fuel"].get<double>());
  EXPECT_GT(j["settling_time"].get<double>(), 0.95);
  EXPECT_LT(j["settling_time"].get<double>(), 1.2);
  EXPECT_LE(j["final_angle_error"].get<double>(), 1e-6);
  EXPECT_GE(j["time_optimal_fallbacks"].get<int>(), 1);
  // An asymmetric body with the gravity gradient: the loop re-solves the body's own linearisation
  // by default and the A = B = C model with loop_model: spherical, each reported.
  const std::string body = " --set inertia=[1,1.2,0.9] --set gravity_gradient=true --json";
  const auto own = run("solve " + example("all_fuel_closed_loop.yaml") + body);
  const auto sphere = run("solve " + example("all_fuel_closed_loop.yaml") + body + " --set loop_model=spherical");
  ASSERT_EQ(own.code, 0) << own.out;
  ASSERT_EQ(sphere.code, 0) << sphere.out;
  const auto jo = nlohmann::json::parse(own.out), js = nlohmann::json::parse(sphere.out);
  EXPECT_EQ(jo["loop_model"], "linearised");
  EXPECT_EQ(js["loop_model"], "spherical");
  for (const auto* x : {&jo, &js}) EXPECT_LE((*x)["final_angle_error"].get<double>(), 1e-6);
  EXPECT_NE(jo["open_loop"]["terminal_miss"].get<double>(), js["open_loop"]["terminal_miss"].get<double>());
}

TEST(Cli, EveryAttitudeExampleSolves) {
  for (const auto& e : fs::directory_iterator(std::string(PRIMER_SOURCE_DIR) + "/examples/attitude")) {
    const auto r = run("solve " + e.path().string() + " --json");
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.out;
  }
}

// A 5 x 5 map of the roll/yaw time-optimal settling time over x1^0 and x3^0 (the seed's
// Figs. 1.6-1.8): exit 0, one CSV row per point, the summary, the PNG when gnuplot is present.
TEST(Cli, MapWritesCsvSummaryScriptAndPng) {
  const fs::path dir = fs::temp_directory_path() / "primer_cli_map";
  fs::remove_all(dir);
  const auto r = run("map " + example("roll_yaw_time.yaml") + " --grid x0[0]=-0.3:0.3:5 --grid x0[2]=-0.3:0.3:5 --json --out " +
                     dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 25);
  EXPECT_EQ(j["status_counts"]["optimal"], 25);
  EXPECT_EQ(j["grid"][1]["key"], "x0[2]");
  // At the origin the attitude is already at rest: the least settling time is 0 there.
  EXPECT_EQ(j["cost_min"].get<double>(), 0.0);
  EXPECT_EQ(j["cost_min_at"]["x0[0]"].get<double>(), 0.0);
  std::ifstream csv(dir / "map.csv");
  std::string line;
  std::size_t lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 26u);
  // One row against `primer solve` at the same point (shortest round-trip text on both sides).
  const auto single = run("solve " + example("roll_yaw_time.yaml") + " --set x0=[0.15,0,-0.15,0] --json");
  ASSERT_EQ(single.code, 0);
  const std::string cost = nlohmann::json::parse(single.out)["cost"].dump();
  std::ifstream again(dir / "map.csv");
  bool found = false;
  while (std::getline(again, line))
    if (line.rfind("0.15,-0.15,optimal,", 0) == 0) {
      found = true;
      EXPECT_NE(line.find("," + cost + ","), std::string::npos) << cost << " in " << line;
    }
  EXPECT_TRUE(found);
  EXPECT_TRUE(fs::exists(dir / "map.gp"));
  EXPECT_TRUE(fs::exists(dir / "map.json"));
  if (std::system("gnuplot --version > /dev/null 2>&1") == 0) {
    EXPECT_TRUE(j["png"].get<bool>()) << r.out;
    EXPECT_TRUE(primer::test::is_png(dir / "map.png"));
  }
  // Without gnuplot: still exit 0, CSV and script written, and how to get the PNG.
  fs::remove_all(dir);
  const auto none = run("map " + example("pitch_time.yaml") + " --grid x0[0]=0.1:0.3:3 --out " + dir.string(),
                        "PRIMER_GNUPLOT=primer-no-such-gnuplot ");
  EXPECT_EQ(none.code, 0);
  EXPECT_NE(none.out.find("apt-get install gnuplot-nox"), std::string::npos) << none.out;
  EXPECT_TRUE(fs::exists(dir / "map.csv"));
  EXPECT_FALSE(fs::exists(dir / "map.png"));
  fs::remove_all(dir);
}

TEST(Cli, MapBadGridExitsTwoAndNamesTheKey) {
  const auto r = run("map " + example("pitch_time.yaml") + " --grid x0[0]=0.1:0.3 --json");
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["field"], "x0[0]");
  EXPECT_NE(j["message"].get<std::string>().find("KEY=LO:HI:N"), std::string::npos);
  EXPECT_NE(j["message"].get<std::string>().find("got 'x0[0]=0.1:0.3'"), std::string::npos);
  const auto text = run("map " + example("pitch_time.yaml") + " --grid criterion=0:1:3 --json");
  EXPECT_EQ(text.code, 2);
  EXPECT_EQ(nlohmann::json::parse(text.out)["field"], "criterion");
  EXPECT_EQ(run("map " + example("pitch_time.yaml")).code, 2);  // --grid is required
  // Every point invalid (an unknown key) is bad input too, and writes nothing.
  const fs::path dir = fs::temp_directory_path() / "primer_cli_map_bad";
  fs::remove_all(dir);
  EXPECT_EQ(run("map " + example("pitch_time.yaml") + " --grid colour=0:1:3 --out " + dir.string()).code, 2);
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Cli, HelpAndVersion) {
  EXPECT_EQ(run("--help").code, 0);
  const auto v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("primer 0."), std::string::npos);
}

}  // namespace

// All three axes open loop with a general inertia: the control applied is the optimum of the
// body's own linearisation (loop_model linearised, the default), so on the linearised plant it
// reaches the origin; the seed's A = B = C optimum (loop_model: spherical) does not. The settling
// time and the fuel are those of the independent matrix-exponential solvers of the same
// linearisation (linear_time_optimal_control / linear_fuel_optimal_control, switching-time Newton
// on exp(A t)), the CLI's from the time-varying shooting of section 1.7 (elliptic.hpp).
TEST(Cli, OpenLoopAppliesTheOptimumOfTheBodysOwnLinearisation) {
  using namespace primer::attitude;
  rigid_body body;
  body.inertia_b = 1.2;
  body.inertia_c = 0.9;
  body.orbit.c = 0.1;
  const std::string inertia = " --set inertia=[1,1.2,0.9] --set plant=linear --json";
  auto solve = [&](const std::string& file, const std::string& extra) {
    const auto r = run("solve " + example(file.c_str()) + inertia + extra);
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(r.out);
  };
  const auto t = solve("all_time_nonlinear.yaml", "");
  EXPECT_EQ(t["status"], "optimal");
  EXPECT_LT(t["terminal_miss"].get<double>(), 1e-9);
  const vec6 x0t = (vec6() << 0.087, 0.0, 0.099, 0.0, 0.090, 0.0).finished();
  const auto lt = linear_time_optimal_control(body, x0t, 0.0);
  ASSERT_EQ(lt.summary.status, primer::solve::status::optimal);
  EXPECT_NEAR(t["settling_time"].get<double>(), lt.settling_time, 1e-9);
  const auto ts = solve("all_time_nonlinear.yaml", " --set loop_model=spherical");
  EXPECT_GT(ts["terminal_miss"].get<double>(), 1e-3);  // the A = B = C optimum misses this body

  const auto f = solve("all_fuel_nonlinear.yaml", "");
  EXPECT_EQ(f["status"], "optimal");
  EXPECT_LT(f["terminal_miss"].get<double>(), 1e-9);
  const vec6 x0f = (vec6() << 0.103, 0.0, 0.100, 0.0, 0.100, 0.0).finished();
  const auto lf = linear_fuel_optimal_control(body, x0f, 0.0, 1.0);
  ASSERT_EQ(lf.summary.status, primer::solve::status::optimal);
  EXPECT_NEAR(f["fuel"].get<double>(), lf.fuel, 1e-8);
  EXPECT_GT(solve("all_fuel_nonlinear.yaml", " --set loop_model=spherical")["terminal_miss"].get<double>(), 1e-3);

  // On an elliptic orbit the linearisation is time-varying (the pitch forced by -c'): the fuel
  // optimum over T still ends at the origin of the linearised plant.
  const auto fe = solve("all_fuel_nonlinear.yaml", " --set eccentricity=0.05");
  EXPECT_EQ(fe["status"], "optimal");
  EXPECT_LT(fe["terminal_miss"].get<double>(), 1e-9);

  // T below the body's minimum settling time: infeasible with the minimum stated.
  const auto short_T = run("solve " + example("all_fuel_nonlinear.yaml") + inertia + " --set T=0.3");
  EXPECT_EQ(short_T.code, 3) << short_T.out;
  const auto js = nlohmann::json::parse(short_T.out);
  EXPECT_EQ(js["status"], "infeasible");
  EXPECT_GT(js["min_settling_time"].get<double>(), 0.3);
}
