// The orbit-transfer families through the command line: power_limited (seed 000, chapter 3) and
// limited_thrust (seed 002; Bryson and Ho). Each example solves; the figures are checked against
// the seeds' closed forms and published numbers written out here, independently of the library.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/tolerance.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using primer::test::run_cli;

constexpr double pi = 3.141592653589793;

std::string example(const std::string& family, const std::string& name) {
  return std::string(PRIMER_SOURCE_DIR) + "/examples/" + family + "/" + name;
}

json solve(const std::string& args, int expect_code = 0) {
  const auto r = run_cli("solve " + args + " --json");
  EXPECT_EQ(r.code, expect_code) << args << ": " << r.out;
  EXPECT_TRUE(json::accept(r.out)) << args << ": " << r.out;
  return json::accept(r.out) ? json::parse(r.out) : json::object();
}

TEST(CliOrbits, EveryTransferAndThrustExampleSolves) {
  int count = 0;
  for (const char* family : {"transfer", "thrust"})
    for (const auto& e : fs::directory_iterator(std::string(PRIMER_SOURCE_DIR) + "/examples/" + family)) {
      const json j = solve(e.path().string());
      EXPECT_EQ(j.value("status", ""), "optimal") << e.path();
      ++count;
    }
  EXPECT_GE(count, 5);
}

double model_cost(const json& j, const char* model) { return j["linear_models"][model]["cost"].get<double>(); }
double model_error(const json& j, const char* model) {
  return j["linear_models"][model]["relative_error"].get<double>();
}

// Eq. 3.75 (Gobetz): circles l and l (1 + lambda), arrival angle free.
double gobetz(double lambda, double T) {
  const double s = std::sin(T / 2);
  return lambda * lambda * (5 * T + 3 * std::sin(T)) / (8 * (5 * T * T + 3 * T * std::sin(T) - 32 * s * s));
}

TEST(CliOrbits, CircleToCircleIsGobetzsClosedForm) {
  for (double T : {1.0, 4.71238898038469, 9.0}) {
    const json j = solve(example("transfer", "circle_to_circle.yaml") + " --set T=" + std::to_string(T) +
                         " --set lambda=0.03");
    ASSERT_EQ(j["status"], "optimal");
    const double ref = gobetz(0.03, std::stod(std::to_string(T)));
    EXPECT_NEAR(j["cost"].get<double>() / ref, 1.0, 1e-10) << T;
    EXPECT_LT(j["pmp_checks"]["terminal_residual"].get<double>(), 1e-10);
  }
}

// Eq. 3.56 at eps = 0: J3 = alpha^2 (T - sin T cos(2 (phi1 - tau0) - T)) / (T^2 - sin^2 T), whose
// minimum over tau0 is at 2 (phi1 - tau0) - T = 0 mod 2 pi (sin T > 0 for T < pi).
TEST(CliOrbits, NonCoplanarOptimalDepartureIsThePeriodPiMinimumOfEq356) {
  const json j = solve(example("transfer", "non_coplanar_circles.yaml") + " --set Omega_f=0.4");
  ASSERT_EQ(j["status"], "optimal");
  const double T = pi / 2, alpha = 0.05, phi1 = 0.4;
  const double best = alpha * alpha * (T - std::sin(T)) / (T * T - std::sin(T) * std::sin(T));
  EXPECT_NEAR(j["cost"].get<double>() / best, 1.0, 1e-10);
  const double tau0 = j["tau0"].get<double>();
  const double expect = std::fmod(phi1 - T / 2 + 2 * pi, pi);
  EXPECT_NEAR(std::remainder(tau0 - expect, pi), 0.0, 1e-6) << tau0;
  EXPECT_EQ(j["departure"]["local_minima"], 2);  // period pi: two minima in [0, 2 pi)
}

// The other models of the family against the same closed form where it applies: the seed's
// expansion's J0 and the element theory at eps0 = 0 are eq. 3.75; the nonlinear transfer between
// circles 1 and 1 + lambda tends to it as lambda -> 0 (relative difference O(lambda)).
TEST(CliOrbits, SeedElementAndNonlinearModelsMeetEq375) {
  const double T = 4.71238898038469, lambda = 0.01;
  const std::string base = example("transfer", "circle_to_circle.yaml") + " --set lambda=0.01";
  const json seed = solve(base + " --set expansion=seed");
  ASSERT_EQ(seed["status"], "optimal");
  EXPECT_NEAR(seed["J0"].get<double>() / gobetz(lambda, T), 1.0, 1e-9);
  EXPECT_NEAR(seed["cost"].get<double>(), seed["J0"].get<double>(), 1e-18);  // eps0 = 0: no J1 term
  const json el = solve(base + " --set model=elements");
  ASSERT_EQ(el["status"], "optimal");
  EXPECT_NEAR(el["cost"].get<double>() / gobetz(lambda, T), 1.0, 1e-9);
  std::vector<double> deviation;
  for (double l : {0.02, 0.01}) {
    const json nl = solve(example("transfer", "nonlinear_rendezvous.yaml") +
                          " --set target=orbit --set target_phase=null --set 'target_orbit={a: " + std::to_string(1 + l) +
                          "}' --set T=" + std::to_string(T));
    ASSERT_EQ(nl["status"], "optimal") << nl.dump();
    // J in units of a0 (= l here): the nonlinear cost over eq. 3.75 within a few lambda of 1.
    deviation.push_back(nl["cost"].get<double>() / gobetz(l, std::stod(std::to_string(T))) - 1.0);
    EXPECT_LT(std::abs(deviation.back()), 3 * l) << l;
    EXPECT_LT(nl["pmp_checks"]["transversality_residual"].get<double>(), 1e-9);
  }
  ASSERT_EQ(deviation.size(), 2u);
  EXPECT_NEAR(deviation[0] / deviation[1], 2.0, 0.3);  // first order in lambda (measured -8.9e-3, -4.6e-3)
}

TEST(CliOrbits, MarsEarthIsSolvedWithItsCostInKilowattsPerKilogram) {
  const json j = solve(example("transfer", "mars_earth_nonlinear.yaml"));
  ASSERT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["T_days"].get<double>(), 90.0);
  // Eq. 3.79 with the IAU Sun and AU and Mars' a = 1.5237 AU, written out here.
  const double mu = 1.32712440018e20, a0 = 1.5237 * 1.495978707e11;
  EXPECT_NEAR(j["J_SI"].get<double>(), std::pow(mu, 1.5) * std::pow(a0, -2.5) * j["cost"].get<double>() * 1e-3, 1e-12);
  EXPECT_LT(j["pmp_checks"]["terminal_residual"].get<double>(), 1e-9);
}

// `units: SI`: the orbits by elements in metres with the Sun's mu (examples/transfer/mars_earth_si.yaml)
// are the built-in bodies' transfer: the same J, J_SI (eq. 3.79 written out here with a0 in m) and
// T; T_seconds is T_days times 86400; a kilometre-scaled copy (a / 1000, mu / 1e9) is the same J
// in tau (the problem is scale-free) with J_SI scaled by mu^(3/2) a0^(-5/2).
TEST(CliOrbits, SiInputsAreTheBodiesTransfer) {
  const json b = solve(example("transfer", "mars_earth_nonlinear.yaml"));
  const json s = solve(example("transfer", "mars_earth_si.yaml"));
  ASSERT_EQ(b["status"], "optimal");
  ASSERT_EQ(s["status"], "optimal");
  EXPECT_TRUE(primer::test::near(s["cost"].get<double>(), b["cost"].get<double>(), 1e-12));
  EXPECT_TRUE(primer::test::near(s["T"].get<double>(), b["T"].get<double>(), 1e-14));
  const double mu = 1.32712440018e20, a0 = 1.5237 * 1.495978707e11;
  EXPECT_TRUE(primer::test::near(s["J_SI"].get<double>(), std::pow(mu, 1.5) * std::pow(a0, -2.5) * s["cost"].get<double>() * 1e-3, 1e-12));
  EXPECT_TRUE(primer::test::near(s["T_days"].get<double>(), 90.0, 1e-14));
  EXPECT_TRUE(primer::test::near(s["T_seconds"].get<double>(), 90.0 * 86400.0, 1e-14));
  const json t = solve(example("transfer", "mars_earth_si.yaml") + " --set T_days=null --set T_seconds=7776000");
  ASSERT_EQ(t["status"], "optimal") << t.dump();
  EXPECT_TRUE(primer::test::near(t["cost"].get<double>(), s["cost"].get<double>(), 1e-12));
  // In tau = n0 t the period of Mars' orbit is 2 pi: T_days of one Martian year, by Kepler's third law here.
  const double year_days = 2 * pi * std::sqrt(a0 * a0 * a0 / mu) / 86400.0;
  const json y = solve(example("transfer", "mars_earth_si.yaml") + " --set T_days=" + std::to_string(year_days));
  EXPECT_TRUE(primer::test::near(y["T"].get<double>(), 2 * pi, 1e-6)) << y.dump();
  // The departure point: at tau0 = 0 the perihelion (argument of latitude = omega), and at
  // tau0 = 1 the true anomaly whose eccentric anomaly meets Kepler's equation, checked here.
  EXPECT_NEAR(s["departure_true_anomaly"].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(s["departure_argument_of_latitude"].get<double>(), (335.3 - 49.2) * pi / 180, 1e-12);
  const json k = solve(example("transfer", "mars_earth_si.yaml") + " --set tau0=1");
  const double e = 0.0934, f = k["departure_true_anomaly"].get<double>();
  const double E = 2 * std::atan(std::sqrt((1 - e) / (1 + e)) * std::tan(f / 2));
  EXPECT_NEAR(E - e * std::sin(E), 1.0, 1e-12);
}

// The exact optimum is never worse than the seed's departure rule, evaluated by the same model.
TEST(CliOrbits, AlignedApseLinesOptimumBeatsTheRuleOfEq350) {
  for (const char* name : {"aligned_apse_lines.yaml", "opposite_apse_lines.yaml"}) {
    const json j = solve(example("transfer", name));
    ASSERT_EQ(j["status"], "optimal") << name;
    EXPECT_LE(j["cost"].get<double>(), j["seed_closed_forms"]["cost_at_seed_tau0"].get<double>() * (1 + 1e-12));
    EXPECT_FALSE(j["tau0_given"].get<bool>());
  }
}

// ---- model elliptic_linear and tau0: optimal for the transfers between two orbits ----

// From a circle to a coplanar circle (seed keys, lambda the a-ratio): the Tschauner-Hempel linear
// theory is Gobetz's eq. 3.75 (its terminal conditions are first order in the separation, as eq.
// 3.41); the nonlinear model reports the same J as its `elliptic_linear` linear model, and its
// linear start (the exact target circle, `exact_target_cost`) misses eq. 3.75 by O(lambda).
TEST(CliOrbits, EllipticLinearFromACircleIsEq375) {
  for (double T : {1.0, 4.71238898038469}) {
    const std::string args = example("transfer", "circle_to_circle.yaml") + " --set lambda=0.01 --set T=" +
                             std::to_string(T);
    const json j = solve(args + " --set model=elliptic_linear");
    ASSERT_EQ(j["status"], "optimal") << j.dump();
    EXPECT_EQ(j["model"], "elliptic_linear");
    const double ref = gobetz(0.01, std::stod(std::to_string(T)));
    EXPECT_NEAR(j["cost"].get<double>() / ref, 1.0, 1e-9) << T;
    EXPECT_GT(std::abs(j["exact_target_cost"].get<double>() / ref - 1.0), 1e-3) << T;
    EXPECT_LT(j["pmp_checks"]["terminal_residual"].get<double>(), 1e-12);
    EXPECT_LT(j["pmp_checks"]["transversality_residual"].get<double>(), 1e-9);
    const json nl = solve(args + " --set model=nonlinear");
    ASSERT_EQ(nl["status"], "optimal");
    EXPECT_NEAR(model_cost(nl, "elliptic_linear") / j["cost"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(model_cost(nl, "tschauner_hempel") / j["exact_target_cost"].get<double>(), 1.0, 1e-12);
  }
}

// The Mars-Earth example: J_SI by eq. 3.79 written out, and its optimal departure no worse than
// any of 12 departures given by hand (each its own solve).
TEST(CliOrbits, MarsEarthEllipticLinearDepartsAtTheMinimum) {
  const std::string file = example("transfer", "mars_earth_elliptic_linear.yaml");
  const json j = solve(file);
  ASSERT_EQ(j["status"], "optimal") << j.dump();
  EXPECT_FALSE(j["tau0_given"].get<bool>());
  const double mu = 1.32712440018e20, a0 = 1.5237 * 1.495978707e11;
  EXPECT_NEAR(j["J_SI"].get<double>(), std::pow(mu, 1.5) * std::pow(a0, -2.5) * j["cost"].get<double>() * 1e-3, 1e-12);
  for (int k = 0; k < 12; ++k) {
    const json g = solve(file + " --set tau0=" + std::to_string(2 * pi * k / 12));
    ASSERT_EQ(g["status"], "optimal");
    EXPECT_LE(j["cost"].get<double>(), g["cost"].get<double>()) << k;
  }
}

// The nonlinear optimal departure: no worse than the nonlinear J at the linear optimum and at
// Mars' perihelion (the other example), found in a reported number of nonlinear solves.
TEST(CliOrbits, MarsEarthNonlinearOptimalDepartureBeatsTheLinearOptimum) {
  const json j = solve(example("transfer", "mars_earth_optimal_departure.yaml"));
  ASSERT_EQ(j["status"], "optimal") << j.dump();
  const json& d = j["departure"];
  EXPECT_GT(d["nonlinear_solves"].get<int>(), 1);
  const json at_linear = solve(example("transfer", "mars_earth_optimal_departure.yaml") + " --set tau0=" +
                               std::to_string(d["linear_tau0"].get<double>()));
  const json at_perihelion = solve(example("transfer", "mars_earth_nonlinear.yaml"));
  EXPECT_LT(j["cost"].get<double>(), at_linear["cost"].get<double>());
  EXPECT_LT(j["cost"].get<double>(), at_perihelion["cost"].get<double>());
}

TEST(CliOrbits, BrysonHoMaximumRadiusIsThePublishedFigure) {
  for (const char* form : {"polar", "huv"}) {
    const json j = solve(example("thrust", "bryson_ho_max_radius.yaml") + " --set formulation=" + form);
    ASSERT_EQ(j["status"], "optimal") << form;
    EXPECT_NEAR(j["final_radius"].get<double>(), 1.525278, 5e-7) << form;  // Bryson and Ho's figure
    EXPECT_LT(j["pmp_checks"]["residual_norm"].get<double>(), 1e-10);
    EXPECT_GT(j["pmp_checks"]["min_Hbar_1"].get<double>(), 0.0);
    // Full thrust for 3.32 at mass rate 0.0749: M(t_f) = 1 - 0.0749 * 3.32.
    EXPECT_NEAR(j["final_mass"].get<double>(), 1 - 0.0749 * 3.32, 1e-9);
    ASSERT_EQ(j["burns"].size(), 1u);
  }
}

// Hohmann between circles r1 < r2 by vis-viva (unit field): the impulsive lower bound.
double hohmann(double r1, double r2) {
  const double a = (r1 + r2) / 2;
  return (std::sqrt(2 / r1 - 1 / a) - std::sqrt(1 / r1)) + (std::sqrt(1 / r2) - std::sqrt(2 / r2 - 1 / a));
}

// Minimum fuel between circles: two burns and a coast found by the solver, the delta-v above
// Hohmann's impulsive bound and close to it (a = 0.1: the burns span about 50 degrees), the mass
// and delta-v consistent with the rocket equation, the PMP checks reported.
TEST(CliOrbits, CircleToCircleFuelIsThrustCoastThrustAboveHohmann) {
  const json j = solve(example("thrust", "circle_to_circle_fuel.yaml"));
  ASSERT_EQ(j["status"], "optimal");
  ASSERT_EQ(j["burns"].size(), 2u);
  EXPECT_GT(j["burns"][1]["start"].get<double>() - j["burns"][0]["end"].get<double>(), 3.0);  // the coast
  const double dv = j["delta_v"].get<double>(), h = hohmann(1.0, 1.5);
  EXPECT_GT(dv, h);
  EXPECT_LT(dv, h * 1.002);
  EXPECT_NEAR(dv, -std::log(j["final_mass"].get<double>()), 1e-12);  // c = 1
  EXPECT_NEAR(j["cost"].get<double>(), 1 - j["final_mass"].get<double>(), 1e-15);
  EXPECT_NEAR(j["final_radius"].get<double>(), 1.5, 1e-9);
  EXPECT_LT(j["pmp_checks"]["boundary_residual"].get<double>(), 1e-10);
  EXPECT_LT(j["pmp_checks"]["max_condition_violation"].get<double>(), 1e-10);
  // A fixed duration costs more fuel than the free optimum.
  const json fixed = solve(example("thrust", "circle_to_circle_fuel.yaml") + " --set duration=" +
                           std::to_string(0.95 * j["duration"].get<double>()));
  ASSERT_EQ(fixed["status"], "optimal");
  EXPECT_NEAR(fixed["duration"].get<double>(), 0.95 * j["duration"].get<double>(), 1e-6);
  EXPECT_GT(fixed["delta_v"].get<double>(), dv);
}

// The high-thrust limit through the command line, as docs/PROBLEM_FILES.md shows it: a 1-D map
// over the thrust a; delta-v falls towards Hohmann's (vis-viva, written out here), never below.
TEST(CliOrbits, HighThrustLimitIsAMapOverTheThrust) {
  const fs::path dir = fs::temp_directory_path() / "primer_cli_orbits_high_thrust";
  fs::remove_all(dir);
  const auto r = run_cli("map " + example("thrust", "circle_to_circle_fuel.yaml") + " --grid a=0.1:1:3 --json --out " +
                         dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json::parse(r.out)["status_counts"]["optimal"], 3);
  std::ifstream csv(dir / "map.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
    b = line.find(',', a);
    if (b == std::string::npos) b = line.size();
    header.push_back(line.substr(a, b - a));
  }
  const auto column = std::find(header.begin(), header.end(), "delta_v") - header.begin();
  ASSERT_LT(column, static_cast<long>(header.size()));
  std::vector<double> dv;
  while (std::getline(csv, line)) {
    // Cells split at the commas outside quotes (text fields such as the message are quoted).
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) cells.emplace_back();
      else cells.back() += ch;
    }
    dv.push_back(std::stod(cells.at(column)));
  }
  ASSERT_EQ(dv.size(), 3u);
  const double h = hohmann(1.0, 1.5);
  EXPECT_GT(dv[0], dv[1]);
  EXPECT_GT(dv[1], dv[2]);
  EXPECT_GT(dv[2], h);
  EXPECT_LT(dv[2] - h, 1e-5);  // a = 1: measured 1.1e-6
  fs::remove_all(dir);
}

// Every key of a bad input is named, with exit code 2 and a JSON error.
TEST(CliOrbits, BadInputsNameTheField) {
  const std::string pl = example("transfer", "aligned_apse_lines.yaml");
  const std::string bh = example("thrust", "bryson_ho_max_radius.yaml");
  const std::pair<std::string, std::string> cases[] = {
      {pl + " --set tau0=best", "tau0"},
      {pl + " --set eps0=1.5", "eps0"},
      {pl + " --set T=.nan", "T"},
      {pl + " --set T=-1", "T"},
      {pl + " --set colour=red", "colour"},
      {pl + " --set model=elements_of_nowhere", "model"},
      {pl + " --set E=30", "E"},  // eps0 E >= 1
      {bh + " --set a=0", "a"},
      {bh + " --set 'initial_orbit={apocenter: 1, pericenter: 2}'", "initial_orbit.pericenter"},
      {bh + " --set 'initial_orbit={apocenter: 2, pericenter: 1}'", "initial_orbit"},
      {bh + " --set 'initial_orbit={energy: 0.1, angular_momentum: 1}'", "initial_orbit.energy"},
      {bh + " --set 'initial_orbit={energy: -0.5, angular_momentum: 1.5}'", "initial_orbit.angular_momentum"},
      {bh + " --set target_orbit=elliptic", "target_orbit"},
      {bh + " --set duration=free", "duration"},
      {bh + " --set criterion=profit", "criterion"},
  };
  const std::string fu = example("thrust", "circle_to_circle_fuel.yaml");
  const std::pair<std::string, std::string> fuel_cases[] = {
      {fu + " --set formulation=huv", "formulation"},
      {fu + " --set throttle=always_on", "throttle"},
      {fu + " --set target_orbit=circular", "target_orbit"},
      {fu + " --set duration=-1", "duration"},
      {fu + " --set polar_angle=later", "polar_angle"},
      {fu + " --set 'initial_state={r: 1, theta: 0, u_r: 0, u_theta: 1}'", "initial_state"},  // with initial_orbit
      {fu + " --set 'target_orbit={apocenter: 1.5, pericenter: .nan}'", "target_orbit.pericenter"},
  };
  const std::string nl = example("transfer", "mars_earth_nonlinear.yaml");
  const std::string el = example("transfer", "mars_earth_elliptic_linear.yaml");
  const std::pair<std::string, std::string> model_cases[] = {
      {nl + " --set lambda=0.1", "lambda"},
      {nl + " --set bodies=[mars,pluto]", "bodies[1]"},
      {nl + " --set tau0=soon", "tau0"},
      {el + " --set expansion=seed", "expansion"},
      {el + " --set lambda=0.1", "lambda"},
      {el + " --set target_phase=0.3", "target_phase"},
      {el + " --set T=2", "T"},
      {el + " --set tau0=best", "tau0"},
      {el + " --set 'target_orbit={a: 1.2}'", "target_orbit"},
      {el + " --set bodies=[mars]", "bodies"},
      {nl + " --set mu=2", "mu"},
      {nl + " --set units=SI", "units"},
      {example("transfer", "mars_earth_si.yaml") + " --set mu=null", "mu"},
      {example("transfer", "mars_earth_si.yaml") + " --set units=imperial", "units"},
      {example("transfer", "mars_earth_si.yaml") + " --set T_days=1e9", "T_days"},
      {example("transfer", "mars_earth_si.yaml") + " --set T_seconds=100", "T_days"},
      {example("transfer", "mars_earth_si.yaml") + " --set units=normalised --set T_days=null --set T_seconds=9", "T_seconds"},
      {pl + " --set T_days=90", "T_days"},
      {pl + " --set target=rendezvous", "target"},
      {pl + " --set model=elements --set expansion=seed", "expansion"},
      {example("transfer", "nonlinear_rendezvous.yaml") + " --set 'target_orbit={a: 1.2, e: 1.5}'", "target_orbit.e"},
  };
  for (const auto& [args, field] : model_cases) {
    const json j = solve(args, 2);
    EXPECT_EQ(j.value("field", ""), field) << args << ": " << j.dump();
  }
  for (const auto& [args, field] : fuel_cases) {
    const json j = solve(args, 2);
    EXPECT_EQ(j.value("field", ""), field) << args << ": " << j.dump();
  }
  for (const auto& [args, field] : cases) {
    const json j = solve(args, 2);
    EXPECT_EQ(j.value("status", ""), "error") << args;
    EXPECT_EQ(j.value("field", ""), field) << args << ": " << j.dump();
  }
}

// {energy, angular_momentum} of the unit circle (E = -1/2, h = 1) is the same orbit as the apse radii.
TEST(CliOrbits, OrbitByEnergyAndAngularMomentumIsTheSameCircle) {
  const std::string bh = example("thrust", "bryson_ho_max_radius.yaml");
  const json a = solve(bh);
  const json b = solve(bh + " --set 'initial_orbit={energy: -0.5, angular_momentum: 1}'");
  ASSERT_EQ(b["status"], "optimal");
  EXPECT_DOUBLE_EQ(a["final_radius"].get<double>(), b["final_radius"].get<double>());
}

// --out: result.json, trajectory.csv and the figures (PNG when gnuplot is there; without it a
// warning that says how to get them, and everything else still written).
TEST(CliOrbits, OutWritesTablesAndFigures) {
  const fs::path dir = fs::temp_directory_path() / "primer_cli_orbits_out";
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {example("thrust", "bryson_ho_max_radius.yaml"), {"trajectory", "signals"}},
      {example("transfer", "circle_to_circle.yaml"), {"trajectory"}},
      {example("transfer", "mars_earth_elliptic_linear.yaml"), {"trajectory"}}};
  const bool have_gnuplot = std::system("gnuplot --version > /dev/null 2>&1") == 0;
  for (const auto& [file, figures] : cases) {
    fs::remove_all(dir);
    const auto r = run_cli("solve " + file + " --json --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::exists(dir / "result.json"));
    EXPECT_TRUE(fs::exists(dir / "trajectory.csv"));
    for (const auto& f : figures) {
      EXPECT_TRUE(fs::exists(dir / (f + ".gp"))) << f;
      if (have_gnuplot) {
        EXPECT_TRUE(primer::test::is_png(dir / (f + ".png"))) << file << " " << f;
      }
    }
    EXPECT_TRUE(json::parse(r.out)["warnings"].empty()) << r.out;
  }
  fs::remove_all(dir);
  const auto none = run_cli("solve " + cases[0].first + " --json --out " + dir.string(),
                            "PRIMER_GNUPLOT=primer-no-such-gnuplot ");
  EXPECT_EQ(none.code, 0);
  EXPECT_NE(none.out.find("apt-get install gnuplot-nox"), std::string::npos) << none.out;
  EXPECT_TRUE(fs::exists(dir / "trajectory.gp"));
  EXPECT_FALSE(fs::exists(dir / "trajectory.png"));
  fs::remove_all(dir);
}

// ---- Accuracy study (docs/ACCURACY.md): the linear models' J beside the nonlinear J ----

std::string study() { return std::string(PRIMER_SOURCE_DIR) + "/docs/accuracy/study.yaml"; }

// Eq. 3.56 (J3^0): circles inclined by alpha, line of intersection at phi1.
double eq_3_56(double alpha, double phi1, double tau0, double T) {
  return alpha * alpha * (T - std::sin(T) * std::cos(2 * (phi1 - tau0) - T)) / (T * T - std::sin(T) * std::sin(T));
}


// From a circle (e0 = 0, l = a0, the p and a ratios equal): the rotating frame (exact and the
// seed's expansion) and the element model are eq. 3.75 exactly, for the nonlinear problem's
// transfer; their relative error against the nonlinear J and the Tschauner-Hempel start's fall
// like lambda (halve with lambda).
TEST(CliOrbits, LinearModelsOfANonlinearTransferFromACircleAreEq375AndConvergeLikeLambda) {
  const double T = 4.71238898038469;
  std::vector<double> model_dev, th_dev;
  for (double l : {0.002, 0.001}) {
    const json j = solve(study() + " --set eps0=0 --set T=4.71238898038469 --set lambda=" + std::to_string(l));
    ASSERT_EQ(j["status"], "optimal") << j.dump();
    const double ref = gobetz(l, T);
    for (const char* m : {"rotating_frame_exact", "rotating_frame_seed", "elements"}) {
      EXPECT_NEAR(model_cost(j, m) / ref, 1.0, 1e-9) << m << " " << l;
      EXPECT_NEAR(model_error(j, m), ref / j["cost"].get<double>() - 1.0, 1e-9) << m;
    }
    EXPECT_DOUBLE_EQ(model_cost(j, "tschauner_hempel"), j["linear_cost"].get<double>());
    model_dev.push_back(model_error(j, "elements"));
    th_dev.push_back(model_error(j, "tschauner_hempel"));
    EXPECT_LT(std::abs(model_dev.back()), l) << l;  // measured 4.8e-4 at lambda = 0.001
  }
  EXPECT_NEAR(model_dev[0] / model_dev[1], 2.0, 0.1);
  EXPECT_NEAR(th_dev[0] / th_dev[1], 2.0, 0.2);
}

// Non-coplanar from a circle: in-plane eq. 3.75 plus out-of-plane eq. 3.56 with alpha = the
// relative inclination and phi1 its node, for the seed keys and for the same orbits by elements.
TEST(CliOrbits, LinearModelsOfANonCoplanarTransferAreEq375PlusEq356) {
  const double T = 4.71238898038469, l = 0.002, i = 0.002, node = 0.7, tau0 = 0.3;
  const double ref = gobetz(l, T) + eq_3_56(i, node, tau0, T);
  const json by_keys = solve(study() + " --set eps0=0 --set T=4.71238898038469 --set tau0=0.3 --set lambda=0.002"
                                       " --set i_f=0.002 --set Omega_f=0.7");
  const json by_orbits = solve(example("transfer", "nonlinear_rendezvous.yaml") +
                               " --set target=orbit --set target_phase=null --set T=4.71238898038469 --set tau0=0.3"
                               " --set 'target_orbit={a: 1.002, i: 0.002, Omega: 0.7}'");
  for (const json* j : {&by_keys, &by_orbits}) {
    ASSERT_EQ((*j)["status"], "optimal") << j->dump();
    for (const char* m : {"rotating_frame_exact", "rotating_frame_seed", "elements"})
      EXPECT_NEAR(model_cost(*j, m) / ref, 1.0, 1e-9) << m;
    EXPECT_LT(std::abs(model_error(*j, "elements")), 5e-3);  // measured 2.3e-3
  }
  EXPECT_NEAR(by_keys["cost"].get<double>() / by_orbits["cost"].get<double>(), 1.0, 1e-8);
}

// The conversion measures every angle from the initial perigee in the initial plane: the same
// transfer with both orbits turned together in space (a0 = 2, mu = 3, inclined, node and perigee
// moved) gives the seed keys' J for every model, and the nonlinear J (units a0, tau = n0 t).
TEST(CliOrbits, LinearModelsDoNotDependOnWhereTheTransferLiesInSpace) {
  const json keys = solve(study() + " --set T=4.71238898038469 --set tau0=0.3 --set lambda=0.002 --set eps0=0.1"
                                    " --set omega_f=0.3");
  const json orbits = solve(example("transfer", "nonlinear_rendezvous.yaml") +
                            " --set target=orbit --set target_phase=null --set T=4.71238898038469 --set tau0=0.3"
                            " --set mu=3 --set 'initial_orbit={a: 2, e: 0.1, i: 0.4, Omega: 0.5, omega: 0.2}'"
                            " --set 'target_orbit={a: 2.004, e: 0.1, i: 0.4, Omega: 0.5, omega: 0.5}'");
  ASSERT_EQ(keys["status"], "optimal");
  ASSERT_EQ(orbits["status"], "optimal");
  EXPECT_NEAR(keys["cost"].get<double>() / orbits["cost"].get<double>(), 1.0, 1e-8);
  for (const char* m : {"tschauner_hempel", "rotating_frame_exact", "rotating_frame_seed", "elements"})
    EXPECT_NEAR(model_cost(keys, m) / model_cost(orbits, m), 1.0, 1e-8) << m;
}

// The rotating frame's J is in units of l = a0 (1 - e0^2) and its lambda is the semilatus-rectum
// ratio: with aligned apse lines and e_f = e0 the transfer is the rotating-frame file's with
// lambda_p = lambda, and the reported J is that file's J times (1 - e0^2)^2.
TEST(CliOrbits, RotatingFrameJIsConvertedFromUnitsOfTheSemilatusRectum) {
  const double e = 0.2;
  const json nl = solve(study() + " --set T=2 --set tau0=0.5 --set lambda=0.01 --set eps0=0.2");
  ASSERT_EQ(nl["status"], "optimal");
  for (const char* ex : {"exact", "seed"}) {
    const json rf = solve(example("transfer", "circle_to_circle.yaml") + " --set T=2 --set tau0=0.5 --set lambda=0.01"
                          " --set eps0=0.2 --set expansion=" + ex);
    ASSERT_EQ(rf["status"], "optimal");
    EXPECT_NEAR(model_cost(nl, ex == std::string("exact") ? "rotating_frame_exact" : "rotating_frame_seed") /
                    (rf["cost"].get<double>() * (1 - e * e) * (1 - e * e)),
                1.0, 1e-12) << ex;
  }
  // e_f = 0 from e0 = 0.2: lambda_p = (1 + lambda) / (1 - e0^2) - 1 and E = 0.
  const json circ = solve(study() + " --set T=2 --set tau0=0.5 --set lambda=0.01 --set eps0=0.2 --set E=0");
  const json rf = solve(example("transfer", "circle_to_circle.yaml") + " --set T=2 --set tau0=0.5 --set eps0=0.2"
                        " --set E=0 --set lambda=" + std::to_string(1.01 / (1 - e * e) - 1));
  ASSERT_EQ(circ["status"], "optimal");
  EXPECT_NEAR(model_cost(circ, "rotating_frame_exact") / (rf["cost"].get<double>() * (1 - e * e) * (1 - e * e)), 1.0,
              1e-5);  // lambda_p printed with 6 decimals
}

// The angles, for orbits given by elements: initial perigee at 0.2 from +x in the reference plane,
// target inclined by 0.01 with its node at 0.7 and its perigee 0.1 past the node. From the
// initial perigee: the element model's Omega_f = 0.5, omega_f = varpi_f = 0.5 + 0.1; the rotating
// frame's psi = 0.6, alpha = 0.01 and phi1 = 0.5 + pi (the target's descending node, where it
// crosses to the +k = -h side). Each linear model's file with those keys gives the same J.
TEST(CliOrbits, ConvertedAnglesAreTheLinearModelFilesKeys) {
  const std::string common = " --set T=2.5 --set tau0=0.3 --set eps0=0.1 --set lambda=0.004";
  const json nl = solve(example("transfer", "nonlinear_rendezvous.yaml") +
                        " --set target=orbit --set target_phase=null --set T=2.5 --set tau0=0.3"
                        " --set 'initial_orbit={a: 1, e: 0.1, omega: 0.2}'"
                        " --set 'target_orbit={a: 1.004, e: 0.1, i: 0.01, Omega: 0.7, omega: 0.1}'");
  ASSERT_EQ(nl["status"], "optimal") << nl.dump();
  const std::string file = example("transfer", "circle_to_circle.yaml") + common;
  const json el = solve(file + " --set model=elements --set omega_f=0.6 --set i_f=0.01 --set Omega_f=0.5");
  const json rf = solve(file + " --set omega_f=0.6 --set i_f=0.01 --set Omega_f=" + std::to_string(0.5 + pi));
  const json sd = solve(file + " --set expansion=seed --set omega_f=0.6 --set i_f=0.01 --set Omega_f=" +
                        std::to_string(0.5 + pi));
  const double q2 = (1 - 0.01) * (1 - 0.01);  // (1 - e0^2)^2
  EXPECT_NEAR(model_cost(nl, "elements") / el["cost"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(model_cost(nl, "rotating_frame_exact") / (rf["cost"].get<double>() * q2), 1.0, 1e-6);  // phi1 to 6 decimals
  EXPECT_NEAR(model_cost(nl, "rotating_frame_seed") / (sd["cost"].get<double>() * q2), 1.0, 1e-6);
}

TEST(CliOrbits, SeedKeysOfModelNonlinearAreCheckedAndExclusive) {
  const std::pair<std::string, std::string> cases[] = {
      {study() + " --set 'initial_orbit={a: 1}'", "initial_orbit"},
      {study() + " --set mu=2", "mu"},
      {study() + " --set eps0=0.5 --set E=2", "E"},
      {study() + " --set lambda=-1", "lambda"},
      {study() + " --set i_f=-0.1", "i_f"},
      {example("transfer", "mars_earth_nonlinear.yaml") + " --set eps0=0.1", "eps0"},
  };
  for (const auto& [args, field] : cases) {
    const json j = solve(args, 2);
    EXPECT_EQ(j.value("field", ""), field) << args << ": " << j.dump();
  }
  // A circle to an ellipse: no eccentricity ratio, so no rotating-frame or element J.
  const json j = solve(example("transfer", "nonlinear_rendezvous.yaml") + " --set target=orbit --set target_phase=null");
  ASSERT_EQ(j["status"], "optimal");
  EXPECT_TRUE(j["linear_models"]["elements"]["cost"].is_null());
  EXPECT_TRUE(j["linear_models"]["rotating_frame_exact"]["relative_error"].is_null());
  EXPECT_FALSE(j["linear_models"]["tschauner_hempel"]["cost"].is_null());
}

}  // namespace

// With tau0: optimal each linear theory's own optimal departure is reported beside its J at the
// nonlinear optimum's tau0: never above it, never above that theory's J on an independent
// 24-point grid of fixed departures (each a separate CLI solve), and for elliptic_linear the
// optimum of `model: elliptic_linear, tau0: optimal` (its own departure search).
TEST(CliOrbits, EachLinearTheoryReportsItsOwnOptimalDeparture) {
  const std::string file = std::string(PRIMER_SOURCE_DIR) + "/docs/accuracy/study.yaml --set eps0=0.2 --set T=3.14159";
  const json j = solve(file + " --set tau0=optimal");
  ASSERT_EQ(j["status"], "optimal") << j.dump();
  const std::array<const char*, 4> models{"elliptic_linear", "rotating_frame_exact", "rotating_frame_seed", "elements"};
  std::array<double, 4> grid_min;
  grid_min.fill(std::numeric_limits<double>::infinity());
  for (int k = 0; k < 24; ++k) {
    const json g = solve(file + " --set tau0=" + std::to_string(2 * pi * k / 24));
    for (std::size_t m = 0; m < models.size(); ++m) grid_min[m] = std::min(grid_min[m], model_cost(g, models[m]));
  }
  for (std::size_t m = 0; m < models.size(); ++m) {
    const json& o = j["linear_models"][models[m]]["optimum"];
    const double own = o["cost"].get<double>();
    EXPECT_LE(own, model_cost(j, models[m]) * (1 + 1e-12)) << models[m];
    EXPECT_LE(own, grid_min[m] * (1 + 1e-12)) << models[m];
    EXPECT_NEAR(o["relative_error"].get<double>(), own / j["cost"].get<double>() - 1, 1e-12) << models[m];
  }
  const json el = solve(file + " --set model=elliptic_linear --set tau0=optimal");
  ASSERT_EQ(el["status"], "optimal");
  EXPECT_NEAR(j["linear_models"]["elliptic_linear"]["optimum"]["cost"].get<double>(), el["cost"].get<double>(),
              1e-9 * el["cost"].get<double>());
}
