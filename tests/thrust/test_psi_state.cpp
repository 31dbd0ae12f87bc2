// The psi-state formulation (seed 002 section 6, eqs. 6.1-6.8): the canonical transformation
// (6.2)-(6.4) against the polar formulation pointwise (round trip, H0 and H1 of 6.5 against 3.2
// and 3.5, the thrust angle), the seed's consequences (6.6)-(6.8) against hand-written
// expressions, and the flow of H (6.5) against the polar engine's flow mapped across.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "primer/ode/hybrid.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/psi_state.hpp"
#include "random_points.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
constexpr double a = 0.1405, c = 1.8758;

using polar_system = pmp::extremal_system<polar_model, pmp::ball_set<2>>;
polar_system make_polar() {
  polar_model m;
  m.c = c;
  return {m, {pmp::scalar_law(0.0, a, 0.0, 0.0)}, 0.0};
}
psi_state_system make_psi() { return {rocket{a, c}}; }

polar_point random_polar(std::mt19937_64& rng) { return primer::test::random_polar_point(rng); }
using primer::test::stack;

TEST(PsiState, TransformationRoundTripAndHamiltonianPieces) {
  const polar_system ps = make_polar();
  const psi_state_system qs = make_psi();
  std::mt19937_64 rng(61);
  for (int k = 0; k < primer::test::trials(1000, 100); ++k) {
    polar_point p = random_polar(rng);
    const vec10 zp = stack(p.x, p.lambda);
    const int mode = ps.mode_at(0.0, zp);
    p.H = ps.hamiltonian(mode, 0.0, zp);
    const psi_state_point q = to_psi_state(p);
    const polar_point back = to_polar(q);
    EXPECT_LE((back.x - p.x).norm(), 16 * primer::test::eps * (1 + p.x.norm()));
    EXPECT_LE((back.lambda - p.lambda).norm(), 16 * primer::test::eps * (1 + p.lambda.norm()));
    EXPECT_EQ(back.H, p.H);
    // (6.5) against (3.2) and (3.5); the psi state is the thrust angle of (3.4).
    EXPECT_TRUE(
        near(psi_state_h0<double>(q.x, q.lambda), polar_h0<double>(p.x, p.lambda), 1e-13, 1e-13));
    EXPECT_TRUE(near(psi_state_h1<double>(q.x, q.lambda, c), polar_h1_max<double>(p.x, p.lambda, c),
                     1e-14, 1e-14));
    EXPECT_TRUE(
        near(std::sin(q.x(psi_state::psi)), p.lambda(polar::u_r) / q.lambda(2), 1e-14, 1e-15));
    // The full H: the engine's (mu Hbar_1 times a for full thrust) equals H0 + a xi mu H1.
    const vec10 zq = stack(q.x, q.lambda);
    EXPECT_EQ(qs.mode_at(zq), mode);
    EXPECT_TRUE(near(qs.hamiltonian(qs.mode_at(zq), zq), p.H, 1e-13, 1e-13));
  }
}

// Eqs. (6.6)-(6.8) from the AD right-hand side against the expressions written out: dlambda/dt =
// -dH/du_lambda = -(lambda_r sin psi + (lambda_theta + lambda_psi) cos psi / r) (the left side of
// 6.11, true for any lambda),
// d(mu lambda_mu)/dt = -a xi mu H1 (6.7, sign corrected), dH1/dt of (6.8); and dlambda/dt,
// dpsi/dt against the polar costate rates (lambda = |lambda_u|, psi = atan2).
TEST(PsiState, SeedEquations66To68AndPolarRates) {
  const polar_system ps = make_polar();
  const psi_state_system qs = make_psi();
  std::mt19937_64 rng(67);
  for (int k = 0; k < primer::test::trials(500, 50); ++k) {
    const polar_point p = random_polar(rng);
    const psi_state_point q = to_psi_state(p);
    const vec10 zq = stack(q.x, q.lambda), zp = stack(p.x, p.lambda);
    const int mode = qs.mode_at(zq);
    const vec10 dq = qs.rhs(mode, 0.0, zq), dp = ps.rhs(mode, 0.0, zp);
    const double xi = mode, r = q.x(0), psi = q.x(3), mu = q.x(4);
    const double lr = q.lambda(0), lt = q.lambda(1), lam = q.lambda(2), lp = q.lambda(3),
                 lmu = q.lambda(4);
    const double h1 = lam + mu * lmu / c;
    const double dh_dul = lr * std::sin(psi) + (lt + lp) * std::cos(psi) / r;
    EXPECT_TRUE(near(dq(5 + psi_state::lambda), -dh_dul, 1e-13, 1e-13));  // (6.6)
    const double d_mu_lmu = dq(psi_state::mu) * lmu + mu * dq(5 + psi_state::mu);
    EXPECT_TRUE(near(d_mu_lmu, -a * xi * mu * h1, 1e-13, 1e-14));  // (6.7)
    const double dh1 = dq(5 + psi_state::lambda) + d_mu_lmu / c;
    EXPECT_TRUE(near(dh1, -dh_dul - a * xi * mu * h1 / c, 1e-13, 1e-14));  // (6.8)
    const double lur = p.lambda(2), lut = p.lambda(3);
    EXPECT_TRUE(near(dq(5 + psi_state::lambda), (lur * dp(7) + lut * dp(8)) / lam, 1e-12, 1e-13));
    EXPECT_TRUE(near(dq(psi_state::psi), (lut * dp(7) - lur * dp(8)) / (lam * lam), 1e-12, 1e-13));
    // r, theta, mu and their multipliers move as in polar coordinates.
    for (const int i : {0, 1, 4}) {
      EXPECT_TRUE(near(dq(i), dp(i), 1e-13, 1e-14)) << i;
      EXPECT_TRUE(near(dq(5 + i), dp(5 + i), 1e-12, 1e-13)) << i;
    }
  }
}

// The two flows commute with the map, across thrust switches: both hybrid systems propagated 4
// time units from mapped starts (RKF78, 1e-14), the psi-state end point mapped back.
TEST(PsiState, FlowCommutesWithTheCanonicalMapAcrossSwitches) {
  const polar_system ps = make_polar();
  const psi_state_system qs = make_psi();
  std::mt19937_64 rng(71);
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-14;
  o.max_step_fraction = 1.0 / 64;
  int switched = 0;
  // All 12 trials even in a scaled (sanitizer) run: the first four of this seed have no switch,
  // and the test is about the switches.
  for (int k = 0; k < 12; ++k) {
    polar_point p = random_polar(rng);
    const vec10 zp = stack(p.x, p.lambda);
    const int mode = ps.mode_at(0.0, zp);
    p.H = ps.hamiltonian(mode, 0.0, zp);
    const psi_state_point q = to_psi_state(p);
    const auto ep = ode::propagate(ps, mode, 0.0, zp, 4.0, o);
    const auto eq = ode::propagate(qs, mode, 0.0, stack(q.x, q.lambda), 4.0, o);
    ASSERT_EQ(ep.status, ode::status::completed);
    ASSERT_EQ(eq.status, ode::status::completed);
    ASSERT_EQ(ep.switches.size(), eq.switches.size());
    for (std::size_t i = 0; i < ep.switches.size(); ++i)
      EXPECT_TRUE(near(eq.switches[i].t, ep.switches[i].t, 0.0, 1e-10));
    switched += !ep.switches.empty();
    const polar_point m = to_polar(psi_state_point{4.0, eq.x.head<5>(), eq.x.tail<5>(), p.H});
    EXPECT_LE((m.x - ep.x.head<5>()).norm(), 1e-10 * (1 + ep.x.head<5>().norm()));
    EXPECT_LE((m.lambda - ep.x.tail<5>()).norm(), 1e-10 * (1 + ep.x.tail<5>().norm()));
    // H of (6.5) constant (3.9) and equal to the polar H.
    EXPECT_TRUE(near(qs.hamiltonian(eq.final_mode, eq.x), p.H, 1e-10, 1e-10));
  }
  EXPECT_GT(switched, 0);
}

TEST(PsiState, BadInputNamesTheField) {
  polar_point p;
  p.x << 1, 0, 0, 1, 1;
  EXPECT_EQ(
      primer::test::input_error_message([&] { to_psi_state(p); }),
      "thrust psi-state: '|(lambda_u_r, lambda_u_theta)|' must be > 0 (psi undefined), got 0");
  p.x(0) = -2;
  p.lambda(2) = 1;
  EXPECT_EQ(primer::test::input_error_message([&] { to_psi_state(p); }),
            "thrust psi-state: 'r' must be > 0, got -2");
  psi_state_point q;
  q.x << 1, 0, 0, 0, 1;
  q.lambda(2) = -1;
  EXPECT_EQ(primer::test::input_error_message([&] { to_polar(q); }),
            "thrust psi-state: 'lambda' must be > 0, got -1");
}

}  // namespace
