// Intermediate-thrust arcs by Lawden's relations (seed 002 section 6, eqs. 6.9-6.14): the arc
// constructed by algebra and quadratures in psi against an independent computation, the
// psi-state Hamiltonian system (thrust/psi_state.hpp, gradients by automatic differentiation)
// integrated in time with the constructed thrust level as a feedback; the seed's closed forms for
// the time-only case (3 sin^3 psi = -r^2 H) and Lawden's angle-only case; the polar H of a mapped
// arc point equals the H the arc was built for; and the detection test on the arc, on
// Bryson-Ho's always-on extremal, on a coast and on near-misses.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "primer/ode/integrator.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/singular.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;

struct integrated_arc {
  singular_arc arc;
  std::vector<polar_point> polar;  // the time integration mapped to polar points, at the samples
  double max_h1 = 0.0;             // max |H1| along the time integration
  double max_lambda_drift = 0.0;   // max |lambda - 1|
};

// The arc by construct_singular_arc, then the psi-state Hamiltonian system from its first point
// with a xi = singular_thrust(...) / mu evaluated on the integrated state, compared sample by
// sample with the construction.
integrated_arc build_and_integrate(const singular_arc_problem& pr, double tol,
                                   double thrust_scale = 1.0) {
  integrated_arc out;
  out.arc = construct_singular_arc(pr);
  EXPECT_EQ(out.arc.status, solve::status::optimal) << out.arc.reason;
  if (out.arc.status != solve::status::optimal) return out;
  const psi_state_system sys{pr.engine};
  const auto& smp = out.arc.samples;
  const psi_state_point q0 = psi_state_of(smp.front(), pr.lambda_theta, pr.H, pr.engine.c);
  vec10 z;
  z << q0.x, q0.lambda;
  auto rhs = [&](double, const vec10& y, vec10& dy) {
    const double L = y(5 + psi_state::lambda);
    const double T =
        singular_thrust(y(5 + psi_state::theta) / L, y(psi_state::r), y(psi_state::psi),
                        y(psi_state::u_lambda), y(5 + psi_state::psi) / L);
    dy = sys.rhs_at_thrust(thrust_scale * T / y(psi_state::mu), y);
  };
  ode::options o;
  o.rtol = o.atol = 1e-13;
  double t = smp.front().t;
  for (const auto& s : smp) {
    if (s.t != t) {
      const auto step = ode::integrate<10>(rhs, t, z, s.t, o);
      EXPECT_EQ(step.status, ode::status::completed);
      z = step.x;
      t = s.t;
    }
    const vec5 x = z.head<5>(), l = z.tail<5>();
    out.max_h1 = std::max(out.max_h1, std::abs(psi_state_h1<double>(x, l, pr.engine.c)));
    out.max_lambda_drift = std::max(out.max_lambda_drift, std::abs(l(psi_state::lambda) - 1));
    out.polar.push_back(to_polar(psi_state_point{t, x, l, pr.H}));
    if (thrust_scale != 1.0) continue;
    EXPECT_TRUE(near(x(psi_state::r), s.point.r, tol, tol)) << "t = " << t;
    EXPECT_TRUE(near(x(psi_state::psi), s.point.psi, tol, tol)) << "t = " << t;
    EXPECT_TRUE(near(x(psi_state::u_lambda), s.point.u_lambda, tol, tol)) << "t = " << t;
    EXPECT_TRUE(near(x(psi_state::theta), s.theta, tol, tol)) << "t = " << t;
    EXPECT_TRUE(near(x(psi_state::mu), s.mu, tol, tol)) << "t = " << t;
    EXPECT_TRUE(near(l(psi_state::psi), s.point.lambda_psi, tol, tol)) << "t = " << t;
  }
  return out;
}

// Time specified, polar angle free (lambda_theta = 0, H < 0): 3 sin^3 psi = -r^2 H along the arc.
TEST(Singular, TimeOnlyArcByQuadraturesIsAnExtremal) {
  singular_arc_problem pr;
  pr.lambda_theta = 0.0;
  pr.H = -0.1;
  pr.psi0 = 0.30;
  pr.psi1 = 0.36;
  pr.sigma_guess = 0.3;
  pr.engine.a = 1.0;  // the arc needs a xi mu from 0.22 to 0.34 (xi 1.5-2.4 of a = 0.1405)
  const integrated_arc a = build_and_integrate(pr, 1e-8);
  ASSERT_EQ(a.arc.status, solve::status::optimal);
  for (const auto& s : a.arc.samples) {
    const double sp = std::sin(s.point.psi);
    EXPECT_TRUE(near(3 * sp * sp * sp, -s.point.r * s.point.r * pr.H, 1e-12));  // seed, sec. 6
  }
  EXPECT_LE(a.arc.max_6_13_residual, 1e-13);
  EXPECT_LE(a.max_h1, 1e-9);            // (6.9) kept by the constructed thrust
  EXPECT_LE(a.max_lambda_drift, 1e-9);  // (6.10): the constancy of the primer
  // psi decreases in time on this arc: the arc runs backwards from psi0.
  EXPECT_GT(std::abs(a.arc.samples.back().t - a.arc.samples.front().t), 0.05);
  // The thrust level matters: 1% more and H1 leaves zero (T enters d^4 H1 / dt^4).
  const integrated_arc wrong = build_and_integrate(pr, 1e-8, 1.01);
  EXPECT_GT(wrong.max_h1, 100 * a.max_h1 + 1e-9);
  EXPECT_TRUE(a.arc.admissible) << a.arc.reason;
  pr.engine.a = 0.1405;  // too weak for this arc: reported, not forced
  const singular_arc weak = construct_singular_arc(pr);
  EXPECT_EQ(weak.status, solve::status::optimal);
  EXPECT_FALSE(weak.admissible);
  for (std::size_t k = 0; k < weak.samples.size(); ++k)
    EXPECT_TRUE(near(weak.samples[k].xi * 0.1405, a.arc.samples[k].xi * 1.0, 1e-12));
}

// Both constants nonzero, and Lawden's case H = 0 (polar angle only), whose quartic has the root
// sigma = -lambda_theta (1 - 3 sin^2 psi) / (3 sin^2 psi). The mapped polar points carry the H
// the arc was built for (H0 of 3.2 with H1 = 0), and their lambda_theta.
TEST(Singular, GeneralAndAngleOnlyArcsAreExtremals) {
  for (const double H : {-0.05, 0.0}) {
    singular_arc_problem pr;
    pr.lambda_theta = -0.5;
    pr.H = H;
    pr.psi0 = 0.5;
    pr.psi1 = 0.45;
    pr.sigma_guess = 0.4;
    const integrated_arc a = build_and_integrate(pr, 1e-8);
    ASSERT_EQ(a.arc.status, solve::status::optimal) << a.arc.reason;
    EXPECT_LE(a.max_h1, 1e-9);
    EXPECT_LE(a.max_lambda_drift, 1e-9);
    for (std::size_t k = 0; k < a.polar.size(); ++k) {
      const polar_point& p = a.polar[k];
      EXPECT_TRUE(near(polar_h0<double>(p.x, p.lambda), H, 1e-9, 1e-9));  // (6.13) <-> H
      EXPECT_TRUE(near(polar_h1_max<double>(p.x, p.lambda, pr.engine.c), 0.0, 0.0, 1e-9));
      EXPECT_TRUE(near(p.lambda(polar::theta), pr.lambda_theta, 1e-13));
      if (H == 0.0) {
        const double s = std::sin(a.arc.samples[k].point.psi);
        EXPECT_TRUE(near(a.arc.samples[k].point.sigma,
                         -pr.lambda_theta * (1 - 3 * s * s) / (3 * s * s), 1e-12));
      }
    }
  }
}

TEST(Singular, DetectionFindsTheArcAndNothingElse) {
  singular_arc_problem pr;
  pr.lambda_theta = -0.5;
  pr.H = -0.05;
  pr.psi0 = 0.5;
  pr.psi1 = 0.45;
  pr.sigma_guess = 0.4;
  const integrated_arc a = build_and_integrate(pr, 1e-8);
  ASSERT_EQ(a.arc.status, solve::status::optimal);
  const auto found = find_singular_arcs(a.polar, pr.engine.c, 1e-7);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].samples, static_cast<int>(a.polar.size()));
  EXPECT_EQ(found[0].t_begin, a.polar.front().t);
  EXPECT_EQ(found[0].t_end, a.polar.back().t);
  // Near misses: H1 = 0 kept but the relations broken (lambda_theta changed), or the relations kept
  // and H1 != 0 (lambda_mu changed).
  std::vector<polar_point> broken = a.polar, lit = a.polar;
  for (auto& p : broken) p.lambda(polar::theta) += 1e-3;
  for (auto& p : lit) p.lambda(polar::mu) *= 0.999;
  EXPECT_TRUE(find_singular_arcs(broken, pr.engine.c, 1e-7).empty());
  EXPECT_TRUE(find_singular_arcs(lit, pr.engine.c, 1e-7).empty());
  // Bryson-Ho's extremal: always on (Hbar_1 > 0), no singular arc.
  const max_radius_solution s = solve_max_radius({});
  ASSERT_EQ(s.summary.status, solve::status::optimal);
  std::vector<polar_point> bh;
  for (int k = 0; k <= 100; ++k) bh.push_back(polar_at(s, 3.32 * k / 100));
  EXPECT_TRUE(find_singular_arcs(bh, max_radius_problem{}.engine.c).empty());
  // A coast from an arc point with lambda_mu lowered (engine off): no singular arc.
  polar_point p0 = lit.front();
  p0.lambda(polar::mu) *= 1.5;
  std::vector<polar_point> coast;
  for (int k = 0; k <= 30; ++k) coast.push_back(integrate_coast(p0, p0.t + 0.1 * k).point);
  EXPECT_TRUE(find_singular_arcs(coast, pr.engine.c, 1e-7).empty());
}

TEST(Singular, BadInputNamesTheField) {
  singular_arc_problem pr;
  pr.psi0 = 1.2;
  EXPECT_EQ(primer::test::input_error_message([&] { construct_singular_arc(pr); }),
            "thrust singular arc: 'psi0' must be 0 < |sin psi0| < 1/sqrt(3) (eq. 6.12), got 1.2");
  pr.psi0 = 0.3;
  pr.samples = 1;
  EXPECT_EQ(primer::test::input_error_message([&] { construct_singular_arc(pr); }),
            "thrust singular arc: 'samples' must be >= 2, got 1");
  pr.samples = 8;
  pr.sigma_guess = 0.0;
  pr.H = 0.0;
  pr.lambda_theta = 0.0;  // P = 3 s^2 sigma^4: only sigma = 0, which is no arc (r infinite)
  EXPECT_NE(construct_singular_arc(pr).status, solve::status::optimal);
}

}  // namespace
