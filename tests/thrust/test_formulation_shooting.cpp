// Shooting in the psi-state (seed 002 section 6) and orbital-linear (section 7) formulations, each
// with its own unknowns, equations and end conditions (thrust/formulation_shooting.hpp), against
// Bryson and Ho's published r(t_f) = 1.525278, against the polar solver (a different formulation,
// solved by a different shooting), and against the polar end conditions written out here and
// applied to F's end point mapped back to polar (for orbital_linear an independent check of the
// conditions derived in F).
#include <gtest/gtest.h>

#include <cmath>

#include "primer/error.hpp"
#include "primer/thrust/formulation_shooting.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;

const formulation_shot& bryson_ho(canonical_formulation f) {
  static const formulation_shot psi = shoot_max_radius({}, canonical_formulation::psi_state);
  static const formulation_shot ol = shoot_max_radius({}, canonical_formulation::orbital_linear);
  return f == canonical_formulation::psi_state ? psi : ol;
}

orbit_transfer_problem circles() {
  orbit_transfer_problem p;
  p.engine = {0.1, 1.0};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(1.5);
  return p;
}

const formulation_shot& fuel(canonical_formulation f) {
  static const formulation_shot psi = shoot_fuel(circles(), canonical_formulation::psi_state);
  static const formulation_shot ol = shoot_fuel(circles(), canonical_formulation::orbital_linear);
  return f == canonical_formulation::psi_state ? psi : ol;
}

// The shot converged from the automatic start (the polar solver's, mapped into F), not from the
// converged polar solution.
bool from_automatic_start(const formulation_shot& s) {
  for (const auto& st : s.stages)
    if (st.find("converged polar solution") != std::string::npos) return false;
  return !s.stages.empty();
}

class Formulation : public ::testing::TestWithParam<canonical_formulation> {};

TEST_P(Formulation, BrysonHoPublishedFinalRadius) {
  const auto& s = bryson_ho(GetParam());
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  EXPECT_LE(s.summary.residual_norm, 1e-10);
  // Bryson & Ho (1975) print r(t_f) = 1.525278: agreement to the printed digits.
  EXPECT_TRUE(near(s.final_radius, 1.525278, 0.0, 5e-7)) << s.final_radius;
  // The polar solver (a different formulation and shooting) on the same problem.
  ASSERT_EQ(s.polar_status, solve::status::optimal);
  EXPECT_LE(std::abs(s.final_radius - s.polar_cost), 1e-9) << s.final_radius - s.polar_cost;
  // Full thrust for 3.32 at mass rate 0.0749; the duration met (a terminal condition in
  // orbital_linear, where theta is the independent variable).
  EXPECT_TRUE(near(s.final_mass, 1 - 0.0749 * 3.32, 1e-9));
  EXPECT_TRUE(near(s.duration, 3.32, 1e-10));
  EXPECT_TRUE(s.switch_times.empty());
  EXPECT_TRUE(from_automatic_start(s));
  // F's own invariants: H (psi_state) or K and Lambda_t (orbital_linear) constant.
  EXPECT_LE(s.hamiltonian_drift, 1e-10);
  EXPECT_LE(s.lambda_t_drift, 1e-10);
  EXPECT_EQ(s.summary.max_condition_violation, 0.0);
}

// F's end point mapped to polar satisfies Bryson and Ho's polar conditions, written out here:
// u_r = 0, u_theta = r^{-1/2}, lambda_theta = 0, lambda_mu = 0, lambda_r = 1 + lambda_u_theta /
// (2 r^{3/2}) (the seed's Mayer multipliers of J = -r(t_f)); and the state along the way is the
// polar solver's at the same time.
TEST_P(Formulation, BrysonHoEndPointMeetsThePolarConditions) {
  const auto& s = bryson_ho(GetParam());
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  const polar_point b = polar_at(s, 3.32);
  const double r = b.x(polar::r);
  EXPECT_NEAR(b.x(polar::u_r), 0.0, 1e-10);
  EXPECT_NEAR(b.x(polar::u_theta), 1 / std::sqrt(r), 1e-10);
  EXPECT_NEAR(b.lambda(polar::theta), 0.0, 1e-10);
  EXPECT_NEAR(b.lambda(polar::mu), 0.0, 1e-10);
  EXPECT_NEAR(b.lambda(polar::r), 1 + b.lambda(polar::u_theta) / (2 * r * std::sqrt(r)), 1e-9);
  const max_radius_solution polar = solve_max_radius({});
  for (const double t : {0.0, 0.7, 1.9, 3.32}) {
    const polar_point p = polar_at(s, t), q = polar_at(polar, t);
    EXPECT_LE((p.x - q.x).norm(), 1e-8) << t;
    EXPECT_LE((p.lambda - q.lambda).norm(), 1e-7 * q.lambda.norm()) << t;
  }
}

// Minimum fuel between the circles 1 and 1.5 (a = 0.1, c = 1): the propellant agrees with the
// polar solver's, the switches (two burns and a coast) are found by F's own switching function,
// the cost is above the impulsive (Hohmann) bound, computed here by vis-viva, and the shot started
// from the impulsive start, not from the polar solution.
TEST_P(Formulation, FuelBetweenCirclesAgreesWithPolar) {
  const auto& s = fuel(GetParam());
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  EXPECT_LE(s.summary.residual_norm, 1e-10);
  ASSERT_EQ(s.polar_status, solve::status::optimal);
  EXPECT_LE(std::abs(s.cost - s.polar_cost), 1e-9) << s.cost - s.polar_cost;
  EXPECT_TRUE(from_automatic_start(s));
  ASSERT_EQ(s.switch_times.size(), 2u);  // cutoff and relight
  EXPECT_LE(s.summary.switching_residual, 1e-9);
  const double r1 = 1.0, r2 = 1.5, at = (r1 + r2) / 2;
  const double hohmann = (std::sqrt(2 / r1 - 1 / at) - 1) + (std::sqrt(1 / r2) - std::sqrt(2 / r2 - 1 / at));
  EXPECT_GT(s.cost, 1 - std::exp(-hohmann / 1.0));
  // Duration and angle free: H = 0 (psi_state's H, orbital_linear's -Lambda_t), lambda_theta =
  // -K = 0; each constant along the extremal.
  EXPECT_LE(std::abs(s.hamiltonian), 1e-9);
  EXPECT_LE(std::abs(s.lambda_t), 1e-9);
  EXPECT_LE(std::abs(s.lambda_theta), 1e-9);
  EXPECT_LE(s.hamiltonian_drift, 1e-9);
  EXPECT_LE(s.lambda_t_drift, 1e-9);
  // The end on the target circle, seen in polar.
  const polar_point b = polar_at(s, s.duration);
  EXPECT_NEAR(b.x(polar::r), 1.5, 1e-10);
  EXPECT_NEAR(b.x(polar::u_r), 0.0, 1e-10);
  EXPECT_NEAR(b.x(polar::u_theta), 1 / std::sqrt(1.5), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Thrust, Formulation,
                         ::testing::Values(canonical_formulation::psi_state, canonical_formulation::orbital_linear),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(FormulationShooting, UncoveredFuelCasesNameTheField) {
  orbit_transfer_problem p = circles();
  p.duration = 5.0;
  try {
    shoot_fuel(p, canonical_formulation::psi_state);
    FAIL() << "fixed duration accepted";
  } catch (const input_error& e) {
    EXPECT_EQ(e.field(), "duration");
  }
  p = circles();
  p.target_orbit = orbit_spec::apsides(2.0, 1.5);
  try {
    shoot_fuel(p, canonical_formulation::orbital_linear);
    FAIL() << "elliptic target accepted";
  } catch (const input_error& e) {
    EXPECT_EQ(e.field(), "target_orbit");
  }
}

}  // namespace
