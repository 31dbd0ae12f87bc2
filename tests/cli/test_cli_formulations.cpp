// The limited_thrust key `formulation: psi_state | orbital_linear` through the command line (seed
// 002 sections 6 and 7): Bryson and Ho's published r(t_f) = 1.525278 and the polar answer on the
// same problem, the fuel transfer between circles against polar and above Hohmann's impulsive
// bound (vis-viva, written out here), a fixed angle with an elliptic target and a fixed duration
// from a fixed state against polar, and the combinations not covered rejected naming the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "support/cli.hpp"

namespace {

using nlohmann::json;
using primer::test::run_cli;

std::string example(const std::string& name) { return std::string(PRIMER_SOURCE_DIR) + "/examples/thrust/" + name; }

json solve(const std::string& args, int expect_code = 0) {
  const auto r = run_cli("solve " + args + " --json");
  EXPECT_EQ(r.code, expect_code) << args << ": " << r.out;
  EXPECT_TRUE(json::accept(r.out)) << args << ": " << r.out;
  return json::accept(r.out) ? json::parse(r.out) : json::object();
}

TEST(CliFormulations, BrysonHoInEachFormulation) {
  const json polar = solve(example("bryson_ho_max_radius.yaml"));
  ASSERT_EQ(polar["status"], "optimal");
  for (const char* form : {"psi_state", "orbital_linear"}) {
    const json j = solve(example("bryson_ho_psi_state.yaml") + " --set formulation=" + form);
    ASSERT_EQ(j["status"], "optimal") << form << j.dump();
    EXPECT_EQ(j["formulation"], form);
    EXPECT_NEAR(j["final_radius"].get<double>(), 1.525278, 5e-7) << form;  // Bryson and Ho's figure
    EXPECT_NEAR(j["final_radius"].get<double>(), polar["final_radius"].get<double>(), 1e-9) << form;
    EXPECT_NEAR(j["final_mass"].get<double>(), 1 - 0.0749 * 3.32, 1e-9);
    EXPECT_LT(j["pmp_checks"]["boundary_residual"].get<double>(), 1e-10);
    EXPECT_GT(j["pmp_checks"]["min_Hbar_1"].get<double>(), 0.0);
    EXPECT_LT(std::abs(j["polar_comparison"]["difference"].get<double>()), 1e-9);
    const json& k = j["pmp_checks"];
    if (std::string(form) == "psi_state") {
      EXPECT_LT(k["hamiltonian_drift"].get<double>(), 1e-10);
    } else {
      EXPECT_LT(k["K_drift"].get<double>(), 1e-10);
      EXPECT_LT(k["Lambda_t_drift"].get<double>(), 1e-10);
      EXPECT_NEAR(k["K"].get<double>(), 0.0, 1e-10);  // -lambda_theta: the angle is free
    }
  }
}

TEST(CliFormulations, FuelBetweenCirclesInEachFormulation) {
  const json polar = solve(example("circle_to_circle_fuel.yaml"));
  ASSERT_EQ(polar["status"], "optimal");
  const double at = 1.25;
  const double hohmann = (std::sqrt(2 - 1 / at) - 1) + (std::sqrt(1 / 1.5) - std::sqrt(2 / 1.5 - 1 / at));
  for (const char* form : {"psi_state", "orbital_linear"}) {
    const json j = solve(example("circle_to_circle_fuel_orbital_linear.yaml") + " --set formulation=" + form);
    ASSERT_EQ(j["status"], "optimal") << form << j.dump();
    EXPECT_NEAR(j["cost"].get<double>(), polar["cost"].get<double>(), 1e-9) << form;
    EXPECT_GT(j["delta_v"].get<double>(), hohmann);
    EXPECT_EQ(j["burns"].size(), 2u);
    EXPECT_EQ(j["switch_times"].size(), 2u);
    EXPECT_LT(j["pmp_checks"]["boundary_residual"].get<double>(), 1e-10);
  }
}

// The rest of the fuel problems, one example per formulation: the cost against the polar solver's
// on the same file (polar_comparison, and the file solved again with formulation=polar), the
// boundary residual, the fixed duration or angle met.
TEST(CliFormulations, FixedDurationOrAngleAndEllipsesInEachFormulation) {
  struct ex {
    const char* file;
    const char* form;
    const char* fixed;  // "duration" or "polar_angle"
  };
  for (const ex& e : {ex{"ellipse_fuel_psi_state.yaml", "psi_state", "polar_angle"},
                      ex{"fixed_state_fuel_orbital_linear.yaml", "orbital_linear", "duration"}}) {
    const json j = solve(example(e.file));
    ASSERT_EQ(j["status"], "optimal") << e.file << j.dump();
    EXPECT_EQ(j["formulation"], e.form);
    const json polar = solve(example(e.file) + " --set formulation=polar");
    ASSERT_EQ(polar["status"], "optimal") << e.file;
    EXPECT_NEAR(j["cost"].get<double>(), polar["cost"].get<double>(), 1e-9) << e.file;
    EXPECT_LT(std::abs(j["polar_comparison"]["difference"].get<double>()), 1e-9) << e.file;
    EXPECT_LT(j["pmp_checks"]["boundary_residual"].get<double>(), 1e-10) << e.file;
    EXPECT_TRUE(j[std::string(e.fixed) + "_given"].get<bool>()) << e.file;
    EXPECT_NEAR(j[e.fixed].get<double>(), polar[e.fixed].get<double>(), 1e-9) << e.file;
    EXPECT_GE(j["burns"].size(), 2u) << e.file;
  }
}

// Not covered: an input error naming the field (exit code 2), never a silent fallback to polar.
TEST(CliFormulations, UncoveredCombinationsNameTheField) {
  const std::string fu = example("circle_to_circle_fuel_orbital_linear.yaml");
  const std::string en = example("circle_to_circle_energy.yaml");
  const std::pair<std::string, std::string> cases[] = {
      {en + " --set formulation=psi_state", "formulation"},
      {en + " --set formulation=orbital_linear", "formulation"},
      {fu + " --set formulation=huv", "formulation"},
      {fu + " --set formulation=cartesian", "formulation"},
      {fu + " --set formulation=psi_state --set criterion=energy --set duration=6", "formulation"},
  };
  for (const auto& [args, field] : cases) {
    const json j = solve(args, 2);
    EXPECT_EQ(j.value("field", ""), field) << args << ": " << j.dump();
    EXPECT_EQ(j.value("error", ""), "invalid_input") << args;
  }
  // The message names the value given and the values allowed.
  const json e = solve(en + " --set formulation=orbital_linear", 2);
  EXPECT_NE(e.value("message", "").find("'orbital_linear'"), std::string::npos) << e.dump();
  EXPECT_NE(e.value("message", "").find("'polar'"), std::string::npos) << e.dump();
}

}  // namespace
