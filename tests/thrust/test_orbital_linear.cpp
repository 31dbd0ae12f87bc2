// The orbital-linear formulation (seed 002 section 7, theta independent, eqs. 7.1-7.8) in the PMP
// engine: its right-hand side against (7.6)-(7.8) written by hand, K = -lambda_theta and
// Lambda_t = -H at mapped points (7.2)-(7.5), its flow in theta against the polar flow in t; and
// Bryson and Ho's extremal, solved in polar coordinates, carried by each of the four formulations'
// own equations (polar, h-u-v, psi-state, orbital-linear) and mapped back, with the isoperimetric
// constants lambda_theta, H, K, Lambda_t.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "primer/ode/hybrid.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/huv.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/orbital_linear.hpp"
#include "primer/thrust/psi_state.hpp"
#include "random_points.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
constexpr double a = 0.1405, c = 1.8758;

using polar_system = pmp::extremal_system<polar_model, pmp::ball_set<2>>;
using ol_system = pmp::extremal_system<orbital_linear_model, pmp::ball_set<2>>;
using huv_system = pmp::extremal_system<huv_model, pmp::ball_set<2>>;

template <class Model>
pmp::extremal_system<Model, pmp::ball_set<2>> make(double a_, double c_) {
  Model m;
  m.c = c_;
  return {m, {pmp::scalar_law(0.0, a_, 0.0, 0.0)}, 0.0};
}

// A prograde polar point with its own H (the value of the polar Hamiltonian there).
polar_point random_polar(std::mt19937_64& rng, const polar_system& ps) {
  polar_point p = primer::test::random_polar_point(rng);
  const vec10 z = primer::test::stack(p.x, p.lambda);
  p.H = ps.hamiltonian(ps.mode_at(0.0, z), 0.0, z);
  return p;
}

TEST(OrbitalLinear, EngineRightHandSideIsEquations76To78AndKIsMinusLambdaTheta) {
  const polar_system ps = make<polar_model>(a, c);
  const ol_system os = make<orbital_linear_model>(a, c);
  std::mt19937_64 rng(83);
  int on = 0;
  const int trials = primer::test::trials(1000, 100);
  for (int k = 0; k < trials; ++k) {
    const polar_point p = random_polar(rng, ps);
    const orbital_linear_point o = to_orbital_linear(p);
    const vec10 z = to_vector(o);
    const int mode = os.mode_at(o.theta, z);
    vec10 zp;
    zp << p.x, p.lambda;
    ASSERT_EQ(mode, ps.mode_at(0.0, zp));  // same throttle as in polar coordinates
    on += mode;
    const vec10 dz = os.rhs(mode, o.theta, z);
    const double xi = mode, zz = o.z, ur = o.u_r, ut = o.u_theta, mu = o.mu;
    const double Lz = o.Lambda_z, Lt = o.Lambda_t, Lr = o.Lambda_u_r, Lu = o.Lambda_u_theta,
                 Lm = o.Lambda_mu;
    const double psi = std::atan2(p.lambda(polar::u_r), p.lambda(polar::u_theta));  // (3.4)
    const double sp = std::sin(psi), cp = std::cos(psi), w = zz * ut * ut;
    const double k1 = orbital_linear_k1<double>(z.head<5>(), z.tail<5>(), psi, c);  // (7.5)
    const double q = Lr * sp + Lu * cp + mu * Lm / c;
    const double dk1_dz = -q / (zz * w),
                 dk1_dut = -2 * q / (w * ut) + 3 * Lz * cp / (ut * ut * ut * ut);
    vec10 expected;
    expected << -a * xi * mu * cp / (ut * ut * ut), 1 / w, ut - zz + a * xi * mu * sp / w,
        -ur + a * xi * mu * cp / w, a * xi * mu * mu / (c * w),  // (7.6)-(7.7)
        Lt / (zz * w) + Lr - a * xi * mu * dk1_dz, 0.0, Lu,
        2 * Lt / (zz * ut * ut * ut) - Lr - a * xi * mu * dk1_dut,
        -a * xi * k1 - a * xi * mu * Lm / (c * w);  // (7.8)
    for (int i = 0; i < 10; ++i)
      EXPECT_TRUE(near(dz(i), expected(i), 1e-12, 1e-12)) << "component " << i;
    // (7.3)-(7.5) and (7.2): K = K0 + a xi mu K1 = -lambda_theta when Lambda_t = -H.
    const double K = os.hamiltonian(mode, o.theta, z);
    EXPECT_TRUE(near(K, orbital_linear_k0<double>(z.head<5>(), z.tail<5>()) + a * xi * mu * k1,
                     1e-13, 1e-13));
    EXPECT_TRUE(near(K, -p.lambda(polar::theta), 1e-12, 1e-12));
    EXPECT_EQ(o.Lambda_t, -p.H);
  }
  EXPECT_GT(on, trials / 5);
  EXPECT_LT(on, trials - trials / 5);
}

// The theta-flow of K against the t-flow of H: the orbital-linear system propagated through 1
// radian of polar angle, its end point mapped back (which gives t), the polar system propagated
// to that t from the same start. A weak engine (a = 0.03) so that no start escapes before the
// polar angle has advanced by 1 (u_theta -> 0 leaves the map's domain).
TEST(OrbitalLinear, ThetaFlowMapsOntoTheTimeFlow) {
  const polar_system ps = make<polar_model>(0.03, c);
  const ol_system os = make<orbital_linear_model>(0.03, c);
  std::mt19937_64 rng(89);
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-14;
  opt.max_step_fraction = 1.0 / 64;
  int switched = 0;
  for (int k = 0; k < primer::test::trials(12, 4); ++k) {
    polar_point p = random_polar(rng, ps);
    // A near-circular prograde start, so that u_theta stays well away from 0 over 1 radian.
    p.x(polar::u_r) *= 0.2;
    p.x(polar::u_theta) = (1 + 0.1 * (p.x(polar::u_theta) - 0.75)) / std::sqrt(p.x(polar::r));
    vec10 zs;
    zs << p.x, p.lambda;
    p.H = ps.hamiltonian(ps.mode_at(0.0, zs), 0.0, zs);
    const orbital_linear_point o = to_orbital_linear(p);
    const vec10 z0 = to_vector(o);
    const int mode = os.mode_at(o.theta, z0);
    const auto eo = ode::propagate(os, mode, o.theta, z0, o.theta + 1.0, opt);
    ASSERT_EQ(eo.status, ode::status::completed);
    const polar_point m = to_polar(orbital_linear_point_of(o.theta + 1.0, eo.x, o.K));
    vec10 zp;
    zp << p.x, p.lambda;
    const auto ep = ode::propagate(ps, mode, 0.0, zp, m.t, opt);
    ASSERT_EQ(ep.status, ode::status::completed);
    EXPECT_EQ(ep.switches.size(), eo.switches.size());
    switched += !ep.switches.empty();
    EXPECT_LE((m.x - ep.x.head<5>()).norm(), 1e-10 * (1 + m.x.norm()));
    EXPECT_LE((m.lambda - ep.x.tail<5>()).norm(), 1e-10 * (1 + m.lambda.norm()));
    EXPECT_TRUE(near(os.hamiltonian(eo.final_mode, o.theta + 1.0, eo.x), o.K, 1e-10, 1e-10));
    EXPECT_EQ(eo.x(5 + orbital_linear::t), o.Lambda_t);  // Lambda_t constant (no explicit t)
  }
  EXPECT_GT(switched, 0);
}

// One extremal in four formulations. Bryson and Ho's maximum-radius transfer (always-on thrust,
// fixed duration: lambda_theta = 0, H != 0) solved in polar coordinates; its departure point mapped
// into each other formulation and propagated by that formulation's own Hamiltonian equations; at
// 34 instants each is mapped back and compared with the solved polar extremal. The orbital-linear
// run goes in theta to the final polar angle and must arrive at t_f; its K stays 0 (=
// -lambda_theta) and its Lambda_t stays -H.
TEST(OrbitalLinear, BrysonHoExtremalMapsAcrossAllFourFormulations) {
  const max_radius_problem prob;
  const max_radius_solution s = solve_max_radius(prob);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  const double A = prob.engine.a, C = prob.engine.c, tf = prob.tf;
  const polar_point p0 = polar_at(s, 0.0);
  const double H = s.hamiltonian;
  EXPECT_TRUE(near(p0.lambda(polar::theta), 0.0, 0.0, 1e-12));  // (3.19): free polar angle
  EXPECT_GT(std::abs(H), 1e-3);                                 // fixed duration: H != 0
  ode::hybrid_options opt;
  opt.ode.rtol = opt.ode.atol = 1e-13;
  opt.keep_trajectory = true;
  auto check = [&](const polar_point& m, const char* name) {
    const polar_point ref = polar_at(s, m.t);
    EXPECT_LE((m.x - ref.x).norm(), 1e-9 * (1 + ref.x.norm())) << name << " t = " << m.t;
    EXPECT_LE((m.lambda - ref.lambda).norm(), 1e-8 * (1 + ref.lambda.norm()))
        << name << " t = " << m.t;
  };
  // (h, u, v), section 4.
  const auto hs = make<huv_model>(A, C);
  const huv_point h0 = to_huv(p0);
  vec10 zh;
  zh << h0.x, h0.lambda;
  const auto eh = ode::propagate(hs, 1, 0.0, zh, tf, opt);
  ASSERT_EQ(eh.status, ode::status::completed);
  EXPECT_TRUE(eh.switches.empty());
  // psi-state, section 6.
  const psi_state_system qs{prob.engine};
  const psi_state_point q0 = to_psi_state(p0);
  vec10 zq;
  zq << q0.x, q0.lambda;
  const auto eq = ode::propagate(qs, 1, 0.0, zq, tf, opt);
  ASSERT_EQ(eq.status, ode::status::completed);
  EXPECT_TRUE(eq.switches.empty());
  for (int k = 0; k <= 33; ++k) {
    const double t = tf * k / 33;
    const vec10 a1 = eh.state(t), b1 = eq.state(t);
    check(to_polar(huv_point{t, a1.head<5>(), a1.tail<5>(), H}), "huv");
    check(to_polar(psi_state_point{t, b1.head<5>(), b1.tail<5>(), H}), "psi-state");
    EXPECT_TRUE(near(qs.hamiltonian(1, b1), H, 1e-10));  // (3.9) in the psi-state variables
    EXPECT_TRUE(near(hs.hamiltonian(1, t, a1), H, 1e-10));
    EXPECT_TRUE(near(b1(5 + psi_state::theta), 0.0, 0.0, 1e-12));
  }
  // Orbital-linear, section 7, theta from 0 to theta(t_f).
  const auto os = make<orbital_linear_model>(A, C);
  const orbital_linear_point o0 = to_orbital_linear(p0);
  EXPECT_EQ(o0.Lambda_t, -H);
  const double theta_f = polar_at(s, tf).x(polar::theta);
  const auto eo = ode::propagate(os, 1, 0.0, to_vector(o0), theta_f, opt);
  ASSERT_EQ(eo.status, ode::status::completed);
  EXPECT_TRUE(eo.switches.empty());
  EXPECT_TRUE(near(eo.x(orbital_linear::t), tf, 1e-10));  // (7.6) integrated: the duration
  for (int k = 0; k <= 33; ++k) {
    const double th = theta_f * k / 33;
    const vec10 zo = eo.state(th);
    check(to_polar(orbital_linear_point_of(th, zo, o0.K)), "orbital-linear");
    EXPECT_TRUE(near(os.hamiltonian(1, th, zo), 0.0, 0.0, 1e-10));  // K = -lambda_theta = 0
    EXPECT_TRUE(near(zo(5 + orbital_linear::t), -H, 1e-12));        // Lambda_t = -H
  }
}

}  // namespace
