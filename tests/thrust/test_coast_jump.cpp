// Coasts jumped in closed form (thrust/coast_jump.hpp) against the same coasts integrated: the
// engine's polar extremal system propagated by ode::propagate (RKF78 with its own event location
// and variational equations) without the closed form; and whole transfers solved both ways.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "primer/ode/hybrid.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/coast_jump.hpp"
#include "primer/thrust/orbit_transfer.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using system = pmp::extremal_system<polar_model, pmp::ball_set<2>>;

system fuel_system(double a, double c) {
  polar_model m;
  m.c = c;
  return system(m, {pmp::scalar_law(0.0, a, 1 / c, 0.0, "thrust")}, 0.0);
}

orbit_transfer_problem circles(double r2) {
  orbit_transfer_problem p;
  p.engine = {0.1, 1.0};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(r2);
  return p;
}

// From the first cutoff of a solved transfer (free and fixed duration) to its relight: event time,
// state, costate and the state-transition matrix with the saltation, closed form against
// integration at 1e-13; and the integrated propagation over the whole transfer with and without
// the jump.
TEST(CoastJump, CoastToTheRelightIsTheIntegratedOne) {
  for (const bool fixed : {false, true}) {
    orbit_transfer_problem p = circles(1.5);
    p.closed_form_coasts = false;
    const orbit_transfer_solution free = solve_orbit_transfer(p);
    ASSERT_EQ(free.summary.status, solve::status::optimal) << free.summary.reason;
    if (fixed) p.duration = 0.95 * free.duration;  // H != 0 (Lambda_t != 0): outside section 8's relight
    const orbit_transfer_solution s = fixed ? solve_orbit_transfer(p) : free;
    ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
    ASSERT_GE(s.switch_times.size(), 2u);
    const system sys = fuel_system(p.engine.a, p.engine.c);
    const double tc = s.switch_times[0] + 1e-3;  // just after the cutoff, in the coast
    const vec10 zc = s.extremal.flow.state(tc);
    ASSERT_EQ(sys.mode_at(tc, zc), 0);
    ode::hybrid_options o;
    o.ode.rtol = o.ode.atol = 1e-13;
    o.stm = true;
    o.max_switches = 1;
    o.max_step_fraction = 1.0 / 64;
    const double t1 = s.duration;
    const auto num = ode::propagate(sys, 0, tc, zc, t1, o);
    const auto jump = ode::propagate(coast_jumping<system>(sys, true), 0, tc, zc, t1, o);
    EXPECT_EQ(num.closed_form_segments, 0);
    EXPECT_GE(jump.closed_form_segments, 1);
    ASSERT_GE(num.switches.size(), 1u);
    ASSERT_GE(jump.switches.size(), 1u);
    const double tr = num.switches[0].t;
    std::printf("[ measured ] %s duration: relight at %.12f (integrated) and %.12f (closed form); end |dz| %.2e, "
                "|dPhi| %.2e\n",
                fixed ? "fixed" : "free", tr, jump.switches[0].t, (jump.x - num.x).norm(),
                (jump.stm - num.stm).norm() / num.stm.norm());
    EXPECT_NEAR(jump.switches[0].t, tr, 1e-9);
    EXPECT_NEAR(jump.switches[0].t, s.switch_times[1], 1e-8);
    EXPECT_LT((jump.switches[0].x - num.switches[0].x).norm(), 1e-9 * (1 + num.switches[0].x.norm()));
    // After the relight both integrate the burn: the end points and the STMs agree.
    EXPECT_LT((jump.x - num.x).norm(), 1e-8 * (1 + num.x.norm()));
    EXPECT_LT((jump.stm - num.stm).norm(), 1e-6 * num.stm.norm());
  }
}

// Outside the closed form's domain the coast is integrated: a hyperbolic state, a retrograde one,
// backward time.
TEST(CoastJump, OutsideTheDomainTheCoastIsIntegrated) {
  auto guard = [](int, double, const vec10&) { return 1.0; };
  vec10 z = vec10::Zero();
  z << 1.0, 0.0, 0.0, 1.0, 1.0, 0.1, 0.0, 0.2, 0.3, 0.0;
  EXPECT_TRUE(closed_form_coast(0.0, z, 1.0, true, guard, 1).has_value());
  vec10 h = z;
  h(polar::u_theta) = 1.5;  // v^2 / 2 - 1 / r > 0
  EXPECT_FALSE(closed_form_coast(0.0, h, 1.0, true, guard, 1).has_value());
  vec10 retro = z;
  retro(polar::u_theta) = -1.0;
  EXPECT_FALSE(closed_form_coast(0.0, retro, 1.0, false, guard, 1).has_value());
  EXPECT_FALSE(closed_form_coast(1.0, z, 0.0, false, guard, 1).has_value());
  // With no guard falling, the coast runs to t1 and is the integrated Kepler coast there.
  const auto c = closed_form_coast(0.0, z, 3.0, true, guard, 1);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->fired, -1);
  EXPECT_EQ(c->t, 3.0);
  const system sys = fuel_system(0.1, 1.0);
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-13;
  o.stm = true;
  const auto num = ode::propagate(sys, 0, 0.0, z, 3.0, o);
  EXPECT_LT((c->x - num.x).norm(), 1e-10);
  EXPECT_LT((c->stm - num.stm).norm(), 1e-7 * num.stm.norm());
}

// Whole transfers solved with the coasts jumped and integrated: the same extremal (final mass,
// switch times), between circles with the duration free and fixed and to an ellipse.
TEST(CoastJump, TransfersSolvedWithJumpsAreTheIntegratedSolutions) {
  for (int k = 0; k < 3; ++k) {
    orbit_transfer_problem p = circles(k == 2 ? 2.0 : 1.5);
    if (k == 2) p.target_orbit = orbit_spec::apsides(1.8, 1.4);
    if (k == 1) p.duration = 5.0;
    orbit_transfer_problem q = p;
    q.closed_form_coasts = false;
    const auto a = solve_orbit_transfer(p), b = solve_orbit_transfer(q);
    ASSERT_EQ(a.summary.status, solve::status::optimal) << k << ": " << a.summary.reason;
    ASSERT_EQ(b.summary.status, solve::status::optimal) << k << ": " << b.summary.reason;
    std::printf("[ measured ] case %d: final mass %.15f (jumped) %.15f (integrated); %d / %d evaluations\n", k,
                a.final_mass, b.final_mass, a.summary.evaluations, b.summary.evaluations);
    EXPECT_TRUE(near(a.final_mass, b.final_mass, 1e-10)) << k;
    ASSERT_EQ(a.switch_times.size(), b.switch_times.size()) << k;
    for (std::size_t i = 0; i < a.switch_times.size(); ++i) EXPECT_NEAR(a.switch_times[i], b.switch_times[i], 1e-7) << k;
    EXPECT_LT(a.checks.boundary_residuals.norm(), 1e-9) << k;
  }
}

}  // namespace
