// Closed-form coast arcs (seed 002, section 7) against numerical integration of the polar state
// and costate (the PMP engine's Hamiltonian system with the costate by automatic
// differentiation, thrust off), over many revolutions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "primer/ode/integrator.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using vec10 = Eigen::Matrix<double, 10, 1>;
constexpr double pi = std::numbers::pi;

// The independent computation: integrate_coast, RKF78 on the engine's Hamiltonian system.
polar_point integrate(const polar_point& p, double t1, double tol = 1e-15) {
  const auto r = integrate_coast(p, t1, tol);
  EXPECT_EQ(r.status, ode::status::completed);
  return r.point;
}

// A point on an orbit of pericentre radius rp and eccentricity e at true anomaly f, with the
// multipliers lambda (lambda_r adjusted so that H0 = H when `set_h` is true).
polar_point make_point(double rp, double e, double f, double theta0, vec5 lambda,
                       bool set_h = false, double H = 0.0) {
  const double p_semi = rp * (1 + e);
  const double Z = 1 / std::sqrt(p_semi);
  polar_point p;
  p.t = 0.3;
  p.x << p_semi / (1 + e * std::cos(f)), theta0 + f, Z * e * std::sin(f), Z * (1 + e * std::cos(f)),
      1.25;
  p.lambda = lambda;
  if (set_h) {
    // H0 is affine in lambda_r with slope u_r (eq. 3.2).
    p.lambda(polar::r) = 0.0;
    const double rest = polar_h0<double>(p.x, p.lambda);
    p.lambda(polar::r) = (H - rest) / p.x(polar::u_r);
  }
  p.H = polar_h0<double>(p.x, p.lambda);
  return p;
}

// Closed form and integration agree in state and multipliers to `tol` (relative to the size of
// each vector, the multipliers growing secularly when Lambda_t != 0).
void expect_same(const polar_point& a, const polar_point& b, double tol) {
  const double sx = 1 + b.x.norm(), sl = 1 + b.lambda.norm();
  EXPECT_LE((a.x - b.x).norm(), tol * sx) << "state\n"
                                          << a.x.transpose() << "\n"
                                          << b.x.transpose();
  EXPECT_LE((a.lambda - b.lambda).norm(), tol * sl) << "multipliers\n"
                                                    << a.lambda.transpose() << "\n"
                                                    << b.lambda.transpose();
  EXPECT_TRUE(near(a.H, b.H, tol, tol * sl));
}

double period(const coast_elements& c) { return 2 * pi / c.mean_motion(); }

// Tolerance: the integration's own error. Measured against the closed form over these cases:
// at most 6e-10 (relative to the multipliers' size) with RKF78 at 1e-13, 3.3e-12 at 1e-15 (the
// e = 0.7 coasts over 20 revolutions are the worst); 2e-11 leaves a margin without hiding a wrong
// term, whose error would be of the order of the multipliers themselves (the slips of the printed
// 7.18-7.24 change them by O(1)).
constexpr double integration_tol = 2e-11;

TEST(Coast, EllipticStateAndMultipliersOverTwentyRevolutions) {
  vec5 l;
  l << 0.3, 0.2, -0.4, 0.7, -0.5;
  for (const double e : {0.05, 0.3, 0.7}) {
    for (const double f : {-2.5, 0.4, 3.0}) {
      const polar_point p = make_point(1.1, e, f, 0.3, l);
      const coast_elements c = coast_elements_of(p);
      EXPECT_TRUE(near(c.e, e, 1e-14, 1e-15));
      // The closed form returns the start point itself.
      expect_same(coast_at(c, p.t), p, 1e-13);
      for (const double revs : {0.37, 3.5, 20.2, -4.6}) {
        const double t1 = p.t + revs * period(c);
        expect_same(coast_at(c, t1), integrate(p, t1), integration_tol);
      }
    }
  }
}

// The integration converges to the closed form: tightening its tolerance from 1e-11 to 1e-15
// shrinks the difference by more than 20 (a wrong closed form would leave a fixed difference).
TEST(Coast, IntegrationConvergesToTheClosedForm) {
  vec5 l;
  l << 0.3, 0.2, -0.4, 0.7, -0.5;
  const polar_point p = make_point(1.1, 0.7, 0.4, 0.3, l);
  const coast_elements c = coast_elements_of(p);
  const double t1 = p.t + 20.2 * period(c);
  const polar_point exact = coast_at(c, t1);
  auto error = [&](double tol) {
    const polar_point q = integrate(p, t1, tol);
    return (q.x - exact.x).norm() + (q.lambda - exact.lambda).norm();
  };
  const double coarse = error(1e-11), fine = error(1e-15);
  EXPECT_GT(coarse, 20 * fine) << coarse << " " << fine;
}

TEST(Coast, NearCircularAndCircularCoasts) {
  vec5 l;
  l << -0.2, 0.15, 0.5, 0.3, -0.8;
  for (const double e : {0.0, 1e-12, 1e-7, 1e-3}) {
    const polar_point p = make_point(0.9, e, 1.2, -0.7, l);
    const coast_elements c = coast_elements_of(p);
    for (const double revs : {0.5, 7.3, 20.0}) {
      const double t1 = p.t + revs * period(c);
      expect_same(coast_at(c, t1), integrate(p, t1), integration_tol);
    }
  }
}

// Eq. (7.23) from the constants the closed form extracts against K = -lambda_theta, which enters
// only through the canonical change (7.2): 2000 random points (fixed seed).
TEST(Coast, Eq723GivesKOfTheCoast) {
  std::mt19937_64 rng(20265);
  std::uniform_real_distribution<double> U(-1, 1), E(0, 0.9), R(0.5, 3);
  for (int k = 0; k < primer::test::trials(2000); ++k) {
    vec5 l;
    for (int i = 0; i < 5; ++i) l(i) = U(rng);
    const polar_point p = make_point(R(rng), E(rng), pi * U(rng), pi * U(rng), l);
    const coast_elements c = coast_elements_of(p);
    EXPECT_TRUE(near(coast_k(c), -p.lambda(polar::theta), 1e-11, 1e-11 * (1 + l.norm())));
  }
}

// (7.25): polar angle free, K = lambda_theta = 0 gives Q0 = -Lambda_t / (e Z^4 (1 + e)^2).
TEST(Coast, Eq725AngleFreeFixesQ0) {
  vec5 l;
  l << 0.4, 0.0, -0.3, 0.6, -1.0;
  for (const double e : {0.1, 0.5}) {
    const polar_point p = make_point(1.3, e, 0.9, 0.0, l);
    const coast_elements c = coast_elements_of(p);
    EXPECT_TRUE(near(c.Q0, q0_angle_free(c.Z, c.e, -p.H), 1e-12, 1e-13));
    const double t1 = p.t + 6.4 * period(c);
    expect_same(coast_at(c, t1), integrate(p, t1), integration_tol);
  }
}

// (7.26)-(7.27): time free, H = 0: P and Q constant, Lambda_z = R0 - Lambda_u_theta, K = e Z Q0.
TEST(Coast, Eq727TimeFreeMultipliersAreHarmonic) {
  vec5 l;
  l << 0.0, 0.25, -0.3, 0.6, -1.0;
  // The e = 0.8 coast is the integration's hardest (measured difference 1.0e-10 after 11.7
  // revolutions at 1e-15, its pericentre passages are fast): 5e-10 there, integration_tol else.
  for (const double e : {0.02, 0.4, 0.8}) {
    const double tol = e > 0.7 ? 5e-10 : integration_tol;
    const polar_point p = make_point(1.0, e, 2.0, 0.5, l, true, 0.0);
    const coast_elements c = coast_elements_of(p);
    EXPECT_TRUE(near(p.H, 0.0, 0.0, 1e-15));
    EXPECT_TRUE(near(c.e * c.Z * c.Q0, -p.lambda(polar::theta), 1e-12, 1e-13));
    for (const double revs : {0.3, 11.7}) {
      const double t1 = p.t + revs * period(c);
      const polar_point q = integrate(p, t1);
      const orbital_linear_point o = to_orbital_linear(q);
      const double f = o.theta - c.theta0;
      const Eigen::Vector3d m = multipliers_time_free(c.P0, c.Q0, c.R0, f);
      const double s = 1 + p.lambda.norm();
      EXPECT_TRUE(near(m(0), o.Lambda_u_r, 0, tol * s));
      EXPECT_TRUE(near(m(1), o.Lambda_u_theta, 0, tol * s));
      EXPECT_TRUE(near(m(2), o.Lambda_z, 0, tol * s));
    }
  }
}

// (7.28): neither angle nor time specified: Q0 = 0, Lambda_u_r = P0 sin f, Lambda_u_theta =
// P0 cos f.
TEST(Coast, Eq728FreeAngleAndTime) {
  vec5 l;
  l << 0.0, 0.0, 0.45, -0.2, -1.0;
  for (const double e : {0.1, 0.6}) {
    const polar_point p = make_point(1.2, e, -1.1, 0.2, l, true, 0.0);
    const coast_elements c = coast_elements_of(p);
    EXPECT_TRUE(near(c.Q0, 0.0, 0.0, 1e-13));
    const double t1 = p.t + 9.1 * period(c);
    const orbital_linear_point o = to_orbital_linear(integrate(p, t1));
    const Eigen::Vector3d m = multipliers_free(c.P0, c.R0, o.theta - c.theta0);
    EXPECT_TRUE(near(m(0), o.Lambda_u_r, 0, integration_tol));
    EXPECT_TRUE(near(m(1), o.Lambda_u_theta, 0, integration_tol));
    EXPECT_TRUE(near(m(2), o.Lambda_z, 0, integration_tol));
  }
}

// (7.19) as functions of E against the integrated multipliers (E of the integrated state from
// its true anomaly, revolution kept from the elapsed mean anomaly).
TEST(Coast, Eq719AgainstIntegration) {
  vec5 l;
  l << 0.3, -0.2, -0.4, 0.7, -0.5;
  const polar_point p = make_point(1.1, 0.45, 0.7, 0.1, l);
  const coast_elements c = coast_elements_of(p);
  for (const double revs : {0.2, 2.6, 13.4}) {
    const double t1 = p.t + revs * period(c);
    const orbital_linear_point o = to_orbital_linear(integrate(p, t1));
    const double f = o.theta - c.theta0;
    const double E = f - 2 * std::atan2(c.e / (1 + std::sqrt(1 - c.e * c.e)) * std::sin(f),
                                        1 + c.e / (1 + std::sqrt(1 - c.e * c.e)) * std::cos(f));
    const Eigen::Vector2d v = eq_7_19(c, E);
    const double w = 1 - c.e * std::cos(E), s = 1 + l.norm() * (1 + revs);
    EXPECT_TRUE(near(v(0), w * o.Lambda_u_r, 0, integration_tol * s));
    EXPECT_TRUE(near(v(1), w * o.Lambda_u_theta, 0, integration_tol * s));
  }
}

TEST(Coast, CanonicalChangeRoundTrip) {
  vec5 l;
  l << 0.3, -0.2, -0.4, 0.7, -0.5;
  const polar_point p = make_point(1.7, 0.2, 0.3, 0.0, l);
  const polar_point q = to_polar(to_orbital_linear(p));
  EXPECT_LE((q.x - p.x).norm(), 8 * primer::test::eps * p.x.norm());
  EXPECT_LE((q.lambda - p.lambda).norm(), 8 * primer::test::eps * p.lambda.norm());
  // (7.2): lambda . dq - H dt = Lambda . dQ - K dtheta along the flow, i.e. the orbital-linear
  // Hamiltonian K of eqs. (7.3)-(7.4) with xi = 0 equals -lambda_theta.
  const orbital_linear_point o = to_orbital_linear(p);
  const double K0 = o.Lambda_t / (o.z * o.u_theta * o.u_theta) + (o.u_theta - o.z) * o.Lambda_u_r -
                    o.u_r * o.Lambda_u_theta;
  EXPECT_TRUE(near(K0, -p.lambda(polar::theta), 1e-14, 1e-15));
}

TEST(Coast, BadInputNamesTheField) {
  vec5 l = vec5::Ones();
  polar_point p = make_point(1.0, 0.2, 0.0, 0.0, l);
  p.x(polar::u_theta) = 2.0;  // hyperbolic: e = r u_theta^2 - 1 = 3
  EXPECT_EQ(primer::test::input_error_message([&] { coast_elements_of(p); }),
            "thrust coast: 'eccentricity' must be < 1 (an elliptic coast), got 3");
  p.x(polar::u_theta) = -0.5;
  EXPECT_EQ(primer::test::input_error_message([&] { coast_elements_of(p); }),
            "thrust coast: 'u_theta' must be > 0 (prograde), got -0.5");
  p.x(polar::u_theta) = 1.0;
  p.x(polar::r) = std::nan("");
  EXPECT_EQ(primer::test::input_error_message([&] { coast_elements_of(p); }),
            "thrust coast: 'x' must be a finite number, got nan");
}

}  // namespace
