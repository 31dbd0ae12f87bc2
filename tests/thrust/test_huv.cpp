// The (h, u, v) formulation (seed 002 section 4) in the PMP engine against eqs. (4.4)-(4.7),
// (5.7) and the adjoint equations of section 5 written by hand, and the canonical transformation
// (4.1), (4.3) between it and the polar formulation: pointwise (H, primer direction, flows) and
// on a whole extremal, Bryson-Ho solved independently in each formulation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "primer/ode/integrator.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/huv.hpp"
#include "primer/thrust/max_radius.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using vec10 = Eigen::Matrix<double, 10, 1>;
constexpr double a = 0.1405, c = 1.8758;

using polar_system = pmp::extremal_system<polar_model, pmp::ball_set<2>>;
using huv_system = pmp::extremal_system<huv_model, pmp::ball_set<2>>;

polar_system make_polar() {
  polar_model m;
  m.c = c;
  return {m, {pmp::scalar_law(0.0, a, 0.0, 0.0)}, 0.0};
}
huv_system make_huv() {
  huv_model m;
  m.c = c;
  return {m, {pmp::scalar_law(0.0, a, 0.0, 0.0)}, 0.0};
}

polar_point random_polar(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1), R(0.5, 3), M(1, 2);
  polar_point p;
  p.t = 0.0;
  p.x << R(rng), U(rng), 0.5 * U(rng), 0.5 + 0.5 * U(rng), M(rng);
  for (int i = 0; i < 5; ++i) p.lambda(i) = U(rng);
  p.lambda(polar::mu) *= 3;  // both throttle pieces
  p.H = 0.0;
  return p;
}
vec10 stack(const vec5& x, const vec5& l) {
  vec10 z;
  z << x, l;
  return z;
}

TEST(Huv, EngineRightHandSideIsEquations57AndTheAdjointOfSection5) {
  const huv_system sys = make_huv();
  std::mt19937_64 rng(41);
  const int trials = primer::test::trials(1000, 100);
  int on = 0;
  for (int k = 0; k < trials; ++k) {
    const huv_point q = to_huv(random_polar(rng));
    const vec10 z = stack(q.x, q.lambda);
    const int mode = sys.mode_at(0.0, z);
    const vec10 dz = sys.rhs(mode, 0.0, z);
    const double h = q.x(0), u = q.x(2), v = q.x(3), mu = q.x(4);
    const double lh = q.lambda(0), lt = q.lambda(1), lu = q.lambda(2), lv = q.lambda(3),
                 lmu = q.lambda(4);
    const double L = std::hypot(lu, lv);              // (4.7)
    const double sin_psi = lu / L, cos_psi = lv / L;  // (4.6)
    const double hbar1 = h * L + mu * lmu / c;        // (4.5) maximised
    const double xi = hbar1 > 0 ? 1.0 : 0.0;
    on += xi > 0;
    vec10 expected;
    expected << -u * h, v, v * v - u * u - h * h * h + a * xi * mu * h * sin_psi,
        -2 * u * v + a * xi * mu * h * cos_psi, a * xi * mu * mu / c,
        // -dH/dh from (4.4)-(4.5); -dH/du and -dH/dv as written in section 5 (before 5.1).
        u * lh + 3 * h * h * lu - a * xi * mu * L, 0.0, h * lh + 2 * u * lu + 2 * v * lv,
        -lt - 2 * v * lu + 2 * u * lv, -a * xi * (h * L + 2 * mu * lmu / c);
    for (int i = 0; i < 10; ++i)
      EXPECT_TRUE(near(dz(i), expected(i), 1e-13, 1e-14)) << "component " << i;
    EXPECT_TRUE(near(sys.hamiltonian(mode, 0.0, z),
                     huv_h0<double>(q.x, q.lambda) + a * xi * mu * hbar1, 1e-13, 1e-14));
    EXPECT_TRUE(near(huv_h1_max<double>(q.x, q.lambda, c), hbar1, 1e-15, 1e-15));
  }
  EXPECT_GT(on, trials / 5);
  EXPECT_LT(on, trials - trials / 5);
}

// The transformation is canonical: at mapped points H, Hbar_1 and the thrust angle agree, and
// the two flows commute with the map (integrated 3 time units from mapped starts, thrust on and
// off, RKF78 at 1e-15: at 1e-13 the difference was 1.9e-10, the integrations' own error).
TEST(Huv, CanonicalTransformationPreservesHamiltonianSteeringAndFlow) {
  const polar_system ps = make_polar();
  const huv_system hs = make_huv();
  std::mt19937_64 rng(43);
  for (int k = 0; k < primer::test::trials(1000, 100); ++k) {
    const polar_point p = random_polar(rng);
    const huv_point q = to_huv(p);
    const polar_point back = to_polar(q);
    EXPECT_LE((back.x - p.x).norm(), 16 * primer::test::eps * (1 + p.x.norm()));
    EXPECT_LE((back.lambda - p.lambda).norm(), 64 * primer::test::eps * (1 + p.lambda.norm()));
    const vec10 zp = stack(p.x, p.lambda), zq = stack(q.x, q.lambda);
    const int mp = ps.mode_at(0.0, zp), mq = hs.mode_at(0.0, zq);
    EXPECT_EQ(mp, mq);
    EXPECT_TRUE(near(hs.hamiltonian(mq, 0.0, zq), ps.hamiltonian(mp, 0.0, zp), 1e-13, 1e-13));
    EXPECT_TRUE(near(huv_h1_max<double>(q.x, q.lambda, c), polar_h1_max<double>(p.x, p.lambda, c),
                     1e-13, 1e-14));
    EXPECT_TRUE(near(std::atan2(q.lambda(huv::u), q.lambda(huv::v)),
                     std::atan2(p.lambda(polar::u_r), p.lambda(polar::u_theta)), 1e-13, 1e-14));
  }
  ode::options o;
  o.rtol = o.atol = 1e-15;
  for (const int mode : {0, 1}) {
    std::mt19937_64 r2(47 + mode);
    const polar_point p = random_polar(r2);
    const huv_point q = to_huv(p);
    auto rp = [&](double t, const vec10& z, vec10& dz) { dz = ps.rhs(mode, t, z); };
    auto rq = [&](double t, const vec10& z, vec10& dz) { dz = hs.rhs(mode, t, z); };
    const auto ep = ode::integrate<10>(rp, 0.0, stack(p.x, p.lambda), 3.0, o);
    const auto eq = ode::integrate<10>(rq, 0.0, stack(q.x, q.lambda), 3.0, o);
    const polar_point mapped = to_polar(huv_point{3.0, eq.x.head<5>(), eq.x.tail<5>(), 0.0});
    EXPECT_LE((mapped.x - ep.x.head<5>()).norm(), 1e-11 * (1 + ep.x.head<5>().norm()))
        << "mode " << mode;
    EXPECT_LE((mapped.lambda - ep.x.tail<5>()).norm(), 1e-11 * (1 + ep.x.tail<5>().norm()))
        << "mode " << mode;
  }
}

// Bryson-Ho shot in each formulation from its own automatic start; the (h, u, v) extremal mapped
// by (4.3) onto the polar one at 67 instants.
TEST(Huv, BrysonHoExtremalsOfBothFormulationsMapOntoEachOther) {
  max_radius_problem prob;
  const auto sp = solve_max_radius(prob);
  prob.formulation = formulation::huv;
  const auto sh = solve_max_radius(prob);
  ASSERT_EQ(sp.summary.status, solve::status::optimal) << sp.summary.reason;
  ASSERT_EQ(sh.summary.status, solve::status::optimal) << sh.summary.reason;
  EXPECT_LE(sh.summary.residual_norm, 1e-10);
  EXPECT_EQ(sh.summary.max_condition_violation, 0.0);
  EXPECT_TRUE(near(sh.final_radius, 1.525278, 0.0, 5e-7));
  // Agreement limited by the two shootings' residuals and integrations (|F| ~ 1e-13, RKF78 1e-13).
  EXPECT_TRUE(near(sh.final_radius, sp.final_radius, 1e-11));
  EXPECT_TRUE(near(sh.hamiltonian, sp.hamiltonian, 1e-10));
  for (int k = 0; k <= 66; ++k) {
    const double t = prob.tf * k / 66;
    const polar_point a1 = polar_at(sp, t), b1 = polar_at(sh, t);
    EXPECT_LE((a1.x - b1.x).norm(), 1e-10 * (1 + a1.x.norm())) << "t = " << t;
    EXPECT_LE((a1.lambda - b1.lambda).norm(), 1e-9 * (1 + a1.lambda.norm())) << "t = " << t;
  }
}

TEST(Huv, BadInputNamesTheField) {
  polar_point p;
  p.x << -1, 0, 0, 1, 1;
  EXPECT_EQ(primer::test::input_error_message([&] { to_huv(p); }),
            "thrust (h, u, v): 'r' must be > 0, got -1");
  huv_point q;
  q.x << 0, 0, 0, 1, 1;
  EXPECT_EQ(primer::test::input_error_message([&] { to_polar(q); }),
            "thrust (h, u, v): 'h' must be > 0, got 0");
}

}  // namespace
