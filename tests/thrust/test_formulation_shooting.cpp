// Shooting in the psi-state (seed 002 section 6) and orbital-linear (section 7) formulations, each
// with its own unknowns, equations and end conditions (thrust/formulation_shooting.hpp), against
// Bryson and Ho's published r(t_f) = 1.525278, against the polar solver (a different formulation,
// solved by a different shooting), and against the polar end conditions written out here and
// applied to F's end point mapped back to polar (for orbital_linear an independent check of the
// conditions derived in F).
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <map>
#include <tuple>
#include <utility>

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
  return !s.start.empty() && s.start.find("converged polar solution") == std::string::npos;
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

// ---- the rest of the fuel problems (fixed duration or angle, ellipses, a fixed departure) ------

// Apocenter and pericenter of the osculating orbit of a polar state, by vis-viva and the angular
// momentum written out here (independent of the code's (3.12)-(3.15)): a = -1 / (2 q),
// e = sqrt(1 - k^2 / a), apsides a (1 +- e).
std::pair<double, double> apsides_of(const vec5& x) {
  const double q = 0.5 * (x(polar::u_r) * x(polar::u_r) + x(polar::u_theta) * x(polar::u_theta)) - 1.0 / x(polar::r);
  const double sma = -0.5 / q, k = x(polar::r) * x(polar::u_theta);
  const double e = std::sqrt(std::max(0.0, 1.0 - k * k / sma));
  return {sma * (1 + e), sma * (1 - e)};
}

// The free optimum between the circles 1 and 1.5 (the polar solver), for the fixed duration and
// angle below: 0.95 of its duration, 0.2 rad less than its angle (short of the free optimum, so
// that H > 0 or lambda_theta != 0 and no coast sits on an end orbit).
const orbit_transfer_solution& free_polar() {
  static const orbit_transfer_solution s = solve_orbit_transfer(circles());
  return s;
}

struct fuel_class {
  const char* name;
  orbit_transfer_problem (*problem)();
};

const fuel_class classes[] = {
    {"fixed_duration", [] {
       orbit_transfer_problem p = circles();
       p.duration = 0.95 * free_polar().duration;
       return p;
     }},
    {"fixed_angle", [] {
       orbit_transfer_problem p = circles();
       p.polar_angle = free_polar().polar_angle - 0.2;
       return p;
     }},
    {"elliptic_target", [] {
       orbit_transfer_problem p = circles();
       p.target_orbit = orbit_spec::apsides(1.8, 1.4);
       return p;
     }},
    {"elliptic_departure", [] {  // the point free on the ellipse (f0 an unknown), given by (q, k)
       orbit_transfer_problem p = circles();
       p.initial_orbit = orbit_spec::from_energy_momentum(-1.0 / 2.2, std::sqrt(2 * 1.2 * 1.0 / 2.2));
       return p;
     }},
    {"fixed_state", [] {
       orbit_transfer_problem p = circles();
       p.initial_state = departure_state{1.0, 0.3, 0.05, 1.02};
       return p;
     }},
};

class FuelClass : public ::testing::TestWithParam<std::tuple<canonical_formulation, int>> {};

const formulation_shot& shot(canonical_formulation f, int k) {
  static std::map<std::pair<int, int>, formulation_shot> cache;
  const auto key = std::make_pair(static_cast<int>(f), k);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, shoot_fuel(classes[k].problem(), f)).first;
  return it->second;
}

// The cost against the polar solver's on the same problem (a different state, costate, equations
// and shooting), the boundary residual, F's invariants, and the end state mapped to polar on the
// target orbit by the apsides computed here; the duration or angle met where fixed, the
// departure on the departure orbit or at the fixed state.
TEST_P(FuelClass, AgreesWithPolarAndReachesTheTarget) {
  const auto [f, k] = GetParam();
  const orbit_transfer_problem pb = classes[k].problem();
  const formulation_shot& s = shot(f, k);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  ASSERT_EQ(s.polar_status, solve::status::optimal);
  EXPECT_LE(std::abs(s.cost - s.polar_cost), 1e-9) << s.cost - s.polar_cost;
  EXPECT_LE(s.summary.residual_norm, 1e-10);
  EXPECT_LE(s.hamiltonian_drift, 1e-9);
  EXPECT_LE(s.lambda_t_drift, 1e-9);
  EXPECT_LE(s.summary.max_condition_violation, 1e-9);
  EXPECT_LE(s.summary.switching_residual, 1e-9);
  EXPECT_GE(s.burns.size(), 2u);
  const polar_point a = polar_at(s, 0.0), b = polar_at(s, s.duration);
  if (pb.target_orbit.is_circle()) {  // (the apsides are ill-conditioned there: e ~ sqrt(error))
    const double rb = pb.target_orbit.alpha();
    EXPECT_NEAR(b.x(polar::r), rb, 1e-10);
    EXPECT_NEAR(b.x(polar::u_r), 0.0, 1e-10);
    EXPECT_NEAR(b.x(polar::u_theta), 1 / std::sqrt(rb), 1e-10);
  } else {
    const auto [alpha, beta] = apsides_of(b.x);
    EXPECT_NEAR(alpha, pb.target_orbit.alpha(), 1e-9);
    EXPECT_NEAR(beta, pb.target_orbit.beta(), 1e-9);
  }
  EXPECT_NEAR(a.x(polar::mu), 1.0, 1e-15);
  if (pb.initial_state) {
    const departure_state& d = *pb.initial_state;
    EXPECT_NEAR(a.x(polar::r), d.r, 1e-12);
    EXPECT_NEAR(a.x(polar::theta), d.theta, 1e-12);
    EXPECT_NEAR(a.x(polar::u_r), d.u_r, 1e-12);
    EXPECT_NEAR(a.x(polar::u_theta), d.u_theta, 1e-12);
  } else {
    const auto [a0, b0] = apsides_of(a.x);
    EXPECT_NEAR(a0, pb.initial_orbit.alpha(), 1e-12);
    EXPECT_NEAR(b0, pb.initial_orbit.beta(), 1e-12);
  }
  // On an ellipse, the polar transversality (3.27) written out here on F's end points mapped to
  // polar, H0 - lambda_theta u_theta / r = 0 at b, and at a when the point is free on it; for
  // orbital_linear a check of the conditions derived in F ((u_theta - z) Lambda_u_r - u_r
  // Lambda_u_theta = 0).
  auto h0 = [](const polar_point& p) {
    const vec5& x = p.x;
    const vec5& l = p.lambda;
    const double r = x(polar::r), ur = x(polar::u_r), ut = x(polar::u_theta);
    const double scale = std::abs(l(polar::r)) + std::abs(l(polar::u_r)) + std::abs(l(polar::u_theta));
    return (l(polar::r) * ur + l(polar::u_r) * (ut * ut / r - 1 / (r * r)) -
            l(polar::u_theta) * ur * ut / r) /
           scale;
  };
  if (!pb.target_orbit.is_circle()) EXPECT_NEAR(h0(b), 0.0, 1e-9);
  if (!pb.initial_state && !pb.initial_orbit.is_circle()) EXPECT_NEAR(h0(a), 0.0, 1e-9);
  if (pb.duration) EXPECT_NEAR(s.duration, *pb.duration, 1e-10);
  if (pb.polar_angle) EXPECT_NEAR(s.polar_angle, *pb.polar_angle, 1e-10);
  // A free duration: H = 0 (psi_state's H, orbital_linear's -Lambda_t); a free angle:
  // lambda_theta = -K = 0. Fixed: the constant is not 0 (the free optimum is elsewhere).
  const bool psi = f == canonical_formulation::psi_state;
  const double H = psi ? s.hamiltonian : -s.lambda_t;
  if (pb.duration) EXPECT_GT(std::abs(H), 1e-6);
  else EXPECT_LE(std::abs(H), 1e-9);
  const double lambda_theta = psi ? s.lambda_theta : -s.hamiltonian;
  if (pb.polar_angle) EXPECT_GT(std::abs(lambda_theta), 1e-6);
  else EXPECT_LE(std::abs(lambda_theta), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Thrust, FuelClass,
                         ::testing::Combine(::testing::Values(canonical_formulation::psi_state,
                                                              canonical_formulation::orbital_linear),
                                            ::testing::Range(0, static_cast<int>(std::size(classes)))),
                         [](const auto& info) {
                           return std::string(to_string(std::get<0>(info.param))) + "_" +
                                  classes[std::get<1>(info.param)].name;
                         });

// High thrust between the circles 1 and 1.5 (c = 1): the event-located refinement stalls on its
// rounding floor (a = 1) or its difference Jacobian loses a burn (a = 5); the scheduled shooting
// (switch values as unknowns) reaches 1e-10. The two formulations (different states, multipliers,
// equations, independent variables) agree with each other to 1e-12, and with the polar solver to
// its own acceptance (its event-located residual <= 1e-9 at a = 1).
TEST(FormulationShooting, HighThrustByTheScheduledShooting) {
  for (const double a : {1.0, 5.0}) {
    orbit_transfer_problem p = circles();
    p.engine.a = a;
    const formulation_shot psi = shoot_fuel(p, canonical_formulation::psi_state);
    const formulation_shot ol = shoot_fuel(p, canonical_formulation::orbital_linear);
    for (const formulation_shot* s : {&psi, &ol}) {
      ASSERT_EQ(s->summary.status, solve::status::optimal) << a << " " << s->summary.reason;
      EXPECT_LE(s->summary.residual_norm, 1e-10) << a;
      EXPECT_LE(s->summary.max_condition_violation, 1e-9) << a;
      EXPECT_LE(s->hamiltonian_drift, 1e-9) << a;
      ASSERT_EQ(s->polar_status, solve::status::optimal);
      EXPECT_LE(std::abs(s->cost - s->polar_cost), 1e-9) << a << " " << s->cost - s->polar_cost;
      EXPECT_EQ(s->burns.size(), 2u) << a;
      bool scheduled = false;
      for (const auto& st : s->stages) scheduled = scheduled || st.find("scheduled shooting") != std::string::npos;
      EXPECT_TRUE(scheduled) << a;
      const polar_point b = polar_at(*s, s->duration);
      EXPECT_NEAR(b.x(polar::r), 1.5, 1e-10);
      EXPECT_NEAR(b.x(polar::u_r), 0.0, 1e-10);
      EXPECT_NEAR(b.x(polar::u_theta), 1 / std::sqrt(1.5), 1e-10);
    }
    EXPECT_LE(std::abs(psi.cost - ol.cost), 1e-12) << a << " " << psi.cost - ol.cost;
    // Above the impulsive (Hohmann) bound, written out here by vis-viva.
    const double at = 1.25;
    const double hohmann = (std::sqrt(2 - 1 / at) - 1) + (std::sqrt(1 / 1.5) - std::sqrt(2 / 1.5 - 1 / at));
    EXPECT_GT(psi.cost, 1 - std::exp(-hohmann));
  }
}

TEST(FormulationShooting, EnergyCriterionNamesTheField) {
  orbit_transfer_problem p = circles();
  p.criterion = transfer_criterion::energy;
  p.duration = 5.0;
  for (const canonical_formulation f : {canonical_formulation::psi_state, canonical_formulation::orbital_linear}) {
    try {
      shoot_fuel(p, f);
      FAIL() << "energy accepted";
    } catch (const input_error& e) {
      EXPECT_EQ(e.field(), "criterion");
    }
  }
}

}  // namespace
