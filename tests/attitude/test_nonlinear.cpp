// The nonlinear attitude plant of seed 000 sections 1.3-1.4 and 1.7: checked against a rotation
// written independently here (quaternion + Euler's equations in body axes), its integrals of
// motion, automatic differentiation, the seed's linear equations (1.9)-(1.10), Kepler's orbit,
// and the seed's free response (1.37).
#include "primer/attitude/nonlinear.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <utility>

#include <Eigen/Geometry>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <unsupported/Eigen/AutoDiff>
#include <unsupported/Eigen/MatrixFunctions>

#include "primer/error.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/solve/lti.hpp"
#include "support/lp.hpp"
#include "support/tolerance.hpp"

namespace {

namespace att = primer::attitude;
using att::vec6;
using primer::test::near;
using mat3 = Eigen::Matrix3d;
using vec3 = Eigen::Vector3d;

// Passive rotations about the first, second and third axes.
mat3 r1(double a) {
  mat3 m;
  m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
  return m;
}
mat3 r2(double a) {
  mat3 m;
  m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
  return m;
}
mat3 r3(double a) {
  mat3 m;
  m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

// Direction cosines reference -> body of section 1.3: pitch phi about K, yaw theta, roll psi.
mat3 body_from_reference(const vec6& x) { return r1(x(0)) * r2(x(2)) * r3(x(4)); }

// Independent orbit description: the angle the reference frame has turned through since tau = 0,
// and the gravity factor t_m^2 mu / r^3, from Kepler's equation directly.
struct test_orbit {
  att::orbit_motion m;
  double anomaly(double tau) const {
    const double M = m.c * (tau - m.perigee_time);
    switch (m.model) {
      case att::orbit_rate_model::circular: return M;
      case att::orbit_rate_model::seed: return M + 2.0 * m.eccentricity * std::sin(M);  // int of eq. 1.36
      case att::orbit_rate_model::kepler: return primer::orbit::true_from_mean(M, m.eccentricity);
    }
    return 0.0;
  }
  double turned(double tau) const { return anomaly(tau) - anomaly(0.0); }
  double gravity(double tau) const {
    const double M = m.c * (tau - m.perigee_time), e = m.eccentricity;
    if (m.model == att::orbit_rate_model::kepler) {
      const double r_over_a = 1.0 - e * std::cos(primer::orbit::solve_kepler(M, e));
      return m.c * m.c / std::pow(r_over_a, 3);
    }
    if (m.model == att::orbit_rate_model::seed) return m.c * m.c * (1.0 + 3.0 * e * std::cos(M));
    return m.c * m.c;
  }
};

// The same rigid body as a quaternion q (body -> inertial, inertial = reference frame at tau = 0)
// and the body rate w, with Euler's equations in vector form J w' = M - w x J w.
struct quaternion_body {
  att::rigid_body body;
  test_orbit orbit{body.orbit};

  mat3 inertia() const { return vec3(1.0, body.inertia_b, body.inertia_c).asDiagonal(); }
  mat3 body_from_inertial(const Eigen::Matrix<double, 7, 1>& y) const {
    return Eigen::Quaterniond(y(0), y(1), y(2), y(3)).normalized().toRotationMatrix().transpose();
  }
  mat3 body_from_ref(double tau, const Eigen::Matrix<double, 7, 1>& y) const {
    return body_from_inertial(y) * r3(orbit.turned(tau)).transpose();
  }

  Eigen::Matrix<double, 7, 1> from_angles(const vec6& x) const {
    const mat3 c = body_from_reference(x);
    // Relative rate: phi' about K, theta' about the intermediate J, psi' about i; plus the
    // reference frame's rate about K (vector form of eqs. 1.1-1.3).
    const double rate = body.orbit.at(0.0).rate;
    const vec3 w = (rate + x(5)) * (c * vec3::UnitZ()) + x(3) * (r1(x(0)) * vec3::UnitY()) + x(1) * vec3::UnitX();
    const Eigen::Quaterniond q(mat3(c.transpose()));
    Eigen::Matrix<double, 7, 1> y;
    y << q.w(), q.x(), q.y(), q.z(), w;
    return y;
  }
  vec3 angles(double tau, const Eigen::Matrix<double, 7, 1>& y) const {
    const mat3 c = body_from_ref(tau, y);
    return {std::atan2(c(1, 2), c(2, 2)), -std::asin(c(0, 2)), std::atan2(c(0, 1), c(0, 0))};
  }
  void rhs(double tau, const Eigen::Matrix<double, 7, 1>& y, Eigen::Matrix<double, 7, 1>& dy, const vec3& u) const {
    const Eigen::Quaterniond q(y(0), y(1), y(2), y(3));
    const vec3 w = y.tail<3>();
    const Eigen::Quaterniond dq = q * Eigen::Quaterniond(0.0, w(0), w(1), w(2));
    const mat3 J = inertia();
    vec3 m = u;
    if (body.gravity_gradient) {
      const vec3 r = body_from_ref(tau, y) * vec3::UnitY();
      m += 3.0 * orbit.gravity(tau) * r.cross(J * r);
    }
    const vec3 dw = J.inverse() * (m - w.cross(J * w));
    dy << 0.5 * dq.w(), 0.5 * dq.x(), 0.5 * dq.y(), 0.5 * dq.z(), dw;
  }
};

primer::ode::options tight() {
  primer::ode::options o;
  o.rtol = o.atol = 1e-13;
  return o;
}

// Propagates the quaternion body under the arcs; returns the final (q, w) and time.
Eigen::Matrix<double, 7, 1> propagate_quaternion(const quaternion_body& qb, const vec6& x0,
                                                 const std::vector<att::jet_arc>& arcs, double& tau_end) {
  Eigen::Matrix<double, 7, 1> y = qb.from_angles(x0);
  double t = 0.0;
  for (const auto& a : arcs) {
    auto f = [&](double tt, const Eigen::Matrix<double, 7, 1>& yy, Eigen::Matrix<double, 7, 1>& dy) {
      qb.rhs(tt, yy, dy, a.u);
    };
    y = primer::ode::integrate<7>(f, t, y, t + a.duration, tight()).x;
    t += a.duration;
  }
  tau_end = t;
  return y;
}

std::vector<att::jet_arc> random_arcs(std::mt19937_64& rng, int n, double max_duration) {
  std::uniform_real_distribution<double> ud(0.05, max_duration), uu(-1.0, 1.0);
  std::vector<att::jet_arc> arcs;
  for (int k = 0; k < n; ++k) arcs.push_back({ud(rng), vec3(uu(rng), uu(rng), uu(rng))});
  return arcs;
}

att::rigid_body random_body(std::mt19937_64& rng, att::orbit_rate_model model) {
  std::uniform_real_distribution<double> ui(0.6, 1.4), ue(0.0, 0.3), uc(0.05, 0.5), up(-3.0, 3.0);
  att::rigid_body b;
  do {
    b.inertia_b = ui(rng);
    b.inertia_c = ui(rng);
  } while (b.inertia_b + b.inertia_c < 1.0);
  b.gravity_gradient = true;
  b.orbit.model = model;
  b.orbit.c = uc(rng);
  b.orbit.eccentricity = model == att::orbit_rate_model::circular ? 0.0 : ue(rng);
  b.orbit.perigee_time = up(rng);
  return b;
}

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// Eqs. (1.4), (1.6) in Euler angles against the quaternion formulation: same angles, same body
// rates, for general inertia with gravity gradient on circular, seed and Kepler orbits.
TEST(NonlinearPlant, AgreesWithAQuaternionRigidBody) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-0.4, 0.4);
  const int n = primer::test::trials(12);
  for (auto model : {att::orbit_rate_model::circular, att::orbit_rate_model::seed, att::orbit_rate_model::kepler}) {
    for (int k = 0; k < n; ++k) {
      const auto body = random_body(rng, model);
      const quaternion_body qb{body};
      const vec6 x0(ux(rng), ux(rng), ux(rng), ux(rng), ux(rng), ux(rng));
      const auto arcs = random_arcs(rng, 3, 0.6);
      att::plant_options po;
      po.integration = tight();
      const auto res = att::apply_open_loop(body, x0, arcs, po);
      ASSERT_EQ(res.status, primer::ode::status::completed);
      double tau = 0.0;
      const auto y = propagate_quaternion(qb, x0, arcs, tau);
      const vec3 ang = qb.angles(tau, y);
      EXPECT_TRUE(near(wrap(res.x_final(0) - ang(0)), 0.0, 0.0, 1e-9));
      EXPECT_TRUE(near(wrap(res.x_final(2) - ang(1)), 0.0, 0.0, 1e-9));
      EXPECT_TRUE(near(wrap(res.x_final(4) - ang(2)), 0.0, 0.0, 1e-9));
      const vec3 w = body.body_rate(tau, res.x_final);
      for (int i = 0; i < 3; ++i) EXPECT_TRUE(near(w(i), y(4 + i), 0.0, 1e-9)) << i;
    }
  }
}

// Circular orbit, no jets: the Jacobi integral of the motion relative to the orbiting frame,
//   E = w.Jw / 2 - c k_b.(J w) + (3/2) c^2 r_b.(J r_b)   (gravity gradient on),
// is conserved (the Lagrangian in the rotating frame does not depend on time).
TEST(NonlinearPlant, ConservesTheJacobiIntegralOnACircularOrbit) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> ux(-0.5, 0.5);
  for (int k = 0; k < primer::test::trials(10); ++k) {
    const auto body = random_body(rng, att::orbit_rate_model::circular);
    const vec6 x0(ux(rng), ux(rng), ux(rng), ux(rng), ux(rng), ux(rng));
    att::plant_options po;
    po.integration = tight();
    po.sample_step = 0.5;
    const auto res = att::apply_open_loop(body, x0, {{10.0, vec3::Zero()}}, po);
    const mat3 J = vec3(1.0, body.inertia_b, body.inertia_c).asDiagonal();
    const double c = body.orbit.c;
    auto jacobi = [&](double tau, const vec6& x) {
      const vec3 w = body.body_rate(tau, x);
      const mat3 C = body_from_reference(x);
      const vec3 kb = C * vec3::UnitZ(), rb = C * vec3::UnitY();
      return 0.5 * w.dot(J * w) - c * kb.dot(J * w) + 1.5 * c * c * rb.dot(J * rb);
    };
    const double e0 = jacobi(0.0, x0);
    ASSERT_GT(res.trajectory.tau.size(), 10u);
    for (std::size_t i = 0; i < res.trajectory.tau.size(); ++i)
      EXPECT_TRUE(near(jacobi(res.trajectory.tau[i], res.trajectory.x[i]), e0, 1e-10, 1e-12));
  }
}

// Orbit rate 0, no torque: the reference frame is inertial and the angular momentum
// C_br^T J w is constant; so is the kinetic energy.
TEST(NonlinearPlant, ConservesInertialAngularMomentumWithoutOrbitRate) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-0.6, 0.6);
  att::rigid_body body;
  body.inertia_b = 1.3;
  body.inertia_c = 0.8;
  body.orbit.c = 0.0;
  const mat3 J = vec3(1.0, body.inertia_b, body.inertia_c).asDiagonal();
  for (int k = 0; k < primer::test::trials(10); ++k) {
    const vec6 x0(ux(rng), ux(rng), ux(rng), ux(rng), ux(rng), ux(rng));
    att::plant_options po;
    po.integration = tight();
    po.sample_step = 0.5;
    const auto res = att::apply_open_loop(body, x0, {{8.0, vec3::Zero()}}, po);
    auto h = [&](const vec6& x) {
      const vec3 w = body.body_rate(0.0, x);
      return vec3(body_from_reference(x).transpose() * J * w);
    };
    const vec3 h0 = h(x0);
    for (const auto& x : res.trajectory.x)
      for (int i = 0; i < 3; ++i) EXPECT_TRUE(near(h(x)(i), h0(i), 0.0, 1e-10));
  }
}

using ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;

// The hand-derived linearisation equals the AutoDiff Jacobian of the nonlinear rate at the origin.
TEST(NonlinearLinearisation, EqualsTheAutoDiffJacobianAtTheOrigin) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ut(-5.0, 5.0);
  for (auto model : {att::orbit_rate_model::circular, att::orbit_rate_model::seed, att::orbit_rate_model::kepler}) {
    for (int k = 0; k < primer::test::trials(20); ++k) {
      auto body = random_body(rng, model);
      body.gravity_gradient = k % 2 == 0;
      const double tau = ut(rng);
      Eigen::Matrix<ad, 6, 1> x;
      Eigen::Matrix<ad, 3, 1> u;
      for (int i = 0; i < 6; ++i) x(i) = ad(0.0, 9, i);
      for (int i = 0; i < 3; ++i) u(i) = ad(0.0, 9, 6 + i);
      const auto f = body.rate<ad>(tau, x, u);
      const auto lin = att::linearise(body, tau);
      for (int i = 0; i < 6; ++i) {
        EXPECT_TRUE(near(lin.f0(i), f(i).value(), 4 * primer::test::eps, 1e-300)) << i;
        for (int j = 0; j < 6; ++j)
          EXPECT_TRUE(near(lin.a(i, j), f(i).derivatives()(j), 8 * primer::test::eps, 1e-300)) << i << j;
        for (int j = 0; j < 3; ++j)
          EXPECT_TRUE(near(lin.b(i, j), f(i).derivatives()(6 + j), 4 * primer::test::eps, 1e-300)) << i << j;
      }
    }
  }
}

// A = B = C on a circular orbit: exactly the coefficients of eqs. (1.9)-(1.10).
TEST(NonlinearLinearisation, SphericalBodyIsEquations19And110) {
  for (double c : {0.0, 0.1, 0.116}) {
    att::rigid_body body;
    body.orbit.c = c;
    body.gravity_gradient = true;  // vanishes for a sphere
    const auto lin = att::linearise(body, 1.3);
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    a(0, 1) = a(2, 3) = a(4, 5) = 1.0;  // x1' = x2, x3' = x4, x5' = x6
    a(1, 3) = c;                        // x2' = c x4 + u1
    a(3, 1) = -c;                       // x4' = -c x2 + u2
    Eigen::Matrix<double, 6, 3> b = Eigen::Matrix<double, 6, 3>::Zero();
    b(1, 0) = b(3, 1) = b(5, 2) = 1.0;  // x6' = u3
    EXPECT_EQ(lin.a, a);
    EXPECT_EQ(lin.b, b);
    EXPECT_EQ(lin.f0, vec6::Zero());
  }
}

// Eq. (1.36) is the first-order expansion of the Kepler true-anomaly rate: the difference falls
// like e^2; and cbar is the mean rate: the Kepler rate turns the frame by 2 pi per period.
TEST(EllipticOrbit, Equation136IsFirstOrderInEccentricity) {
  const double cbar = 0.1;
  auto max_diff = [&](double e) {
    double d = 0.0;
    for (int i = 0; i <= 400; ++i) {
      const double tau = i * (2.0 * std::numbers::pi / cbar) / 400;
      d = std::max(d, std::abs(att::seed_orbit_rate(cbar, e, tau) - att::kepler_orbit_rate(cbar, e, tau)));
    }
    return d / cbar;
  };
  EXPECT_LE(max_diff(0.0), 1e-15);
  const double r = max_diff(0.02) / max_diff(0.01);
  EXPECT_GT(r, 3.8);
  EXPECT_LT(r, 4.2);
  // One period of the Kepler rate is one revolution (Gauss-Kronrod quadrature: RKF78's error
  // estimate vanishes identically when f does not depend on x, so it cannot do quadrature).
  for (double e : {0.0, 0.1, 0.6}) {
    auto f = [&](double tau) { return att::kepler_orbit_rate(cbar, e, tau); };
    const double turn =
        boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, 0.0, 2.0 * std::numbers::pi / cbar, 20, 1e-14);
    EXPECT_TRUE(near(turn, 2.0 * std::numbers::pi, 1e-12)) << e;
  }
}

// The orbit point's derivative and gravity factor against finite differences and r from Kepler.
TEST(EllipticOrbit, RateDerivativeAndGravityAreConsistent) {
  const test_orbit ref{{att::orbit_rate_model::kepler, 0.2, 0.3, 1.1}};
  for (double tau : {-4.0, 0.0, 1.1, 3.0, 17.0}) {
    const auto o = ref.m.at(tau);
    const double h = 1e-5;
    const double fd = (ref.m.at(tau + h).rate - ref.m.at(tau - h).rate) / (2 * h);
    EXPECT_TRUE(near(o.rate_derivative, fd, 1e-8, 1e-12)) << tau;
    EXPECT_TRUE(near(o.gravity, ref.gravity(tau), 1e-13)) << tau;
    const double fa = (ref.anomaly(tau + h) - ref.anomaly(tau - h)) / (2 * h);
    EXPECT_TRUE(near(o.rate, fa, 1e-8)) << tau;
  }
}

// Eq. (1.37) against numerical integration of eq. (1.7) (as printed: plant_model::seed_linear)
// with Omega of eq. (1.36) (c = 1, so tau = Omega_bar (t - t_p)), from the formula's own state
// at tau = 0. Roll and yaw: error O(eps^2). Pitch as printed has an O(eps) error; the
// re-derived -2 eps sin tau is exact.
TEST(EllipticOrbit, Equation137AgainstTheLinearTimeVaryingModel) {
  const att::elliptic_free_constants k{0.05, 0.7, 0.02, -0.03, 0.01, 0.004};
  att::rigid_body body;
  body.orbit = {att::orbit_rate_model::seed, 1.0, 0.0, 0.0};
  att::plant_options po;
  po.model = att::plant_model::seed_linear;
  po.integration = tight();
  po.sample_step = 0.25;
  struct errors {
    double roll_yaw = 0, seed_pitch = 0, corrected_pitch = 0;
  };
  auto run = [&](double eps) {
    body.orbit.eccentricity = eps;
    const auto res = att::apply_open_loop(body, att::seed_elliptic_free_response(0.0, eps, k),
                                          {{4.0 * std::numbers::pi, vec3::Zero()}}, po);
    const vec6 xc0 = att::corrected_elliptic_free_response(0.0, eps, k);
    const auto resc = att::apply_open_loop(body, xc0, {{4.0 * std::numbers::pi, vec3::Zero()}}, po);
    errors e;
    for (std::size_t i = 0; i < res.trajectory.tau.size(); ++i) {
      const double t = res.trajectory.tau[i];
      const vec6 s = att::seed_elliptic_free_response(t, eps, k);
      const vec6 c = att::corrected_elliptic_free_response(t, eps, k);
      for (int j : {0, 1, 2, 3}) e.roll_yaw = std::max(e.roll_yaw, std::abs(s(j) - res.trajectory.x[i](j)));
      e.seed_pitch = std::max(e.seed_pitch, std::abs(s(4) - res.trajectory.x[i](4)));
      e.corrected_pitch = std::max(e.corrected_pitch, std::abs(c(4) - resc.trajectory.x[i](4)));
    }
    return e;
  };
  const auto e1 = run(0.02), e2 = run(0.01);
  EXPECT_GT(e1.roll_yaw / e2.roll_yaw, 3.5) << e1.roll_yaw << " " << e2.roll_yaw;
  EXPECT_LT(e1.roll_yaw / e2.roll_yaw, 4.5) << e1.roll_yaw << " " << e2.roll_yaw;
  EXPECT_GT(e1.seed_pitch / e2.seed_pitch, 1.8);
  EXPECT_LT(e1.seed_pitch / e2.seed_pitch, 2.2);
  EXPECT_LE(e1.corrected_pitch, 1e-10);
  EXPECT_LE(e2.corrected_pitch, 1e-10);
}

// Eq. (1.37)'s growing roll/yaw terms need the pitch held on the frame. With M3 = 0 (as the
// seed's derivation states) a sphere spinning about the orbit normal keeps its roll and yaw
// exactly: only phi absorbs the frame's uneven rate (C_br = R1(psi) R2(theta) R3(phi), and the
// frame turns about K). The nonlinear plant and the Jacobian linearisation show this; eq. (1.7)
// as printed drifts by O(eps) per orbit.
TEST(EllipticOrbit, TorqueFreeSphereKeepsRollAndYawWhereEquation137Grows) {
  att::rigid_body body;
  body.orbit = {att::orbit_rate_model::kepler, 0.1, 0.1, 0.0};
  const vec6 x0(0.05, 0.0, -0.04, 0.0, 0.0, 0.0);  // relative rates 0: w = c(0) K
  const double four_orbits = 4 * 2.0 * std::numbers::pi / body.orbit.c;
  att::plant_options po;
  po.integration = tight();
  po.sample_step = 5.0;
  double nonlinear_drift = 0.0, jacobian_drift = 0.0, seed_drift = 0.0;
  for (auto model : {att::plant_model::nonlinear, att::plant_model::linearised, att::plant_model::seed_linear}) {
    po.model = model;
    const auto res = att::apply_open_loop(body, x0, {{four_orbits, vec3::Zero()}}, po);
    double d = 0.0;
    for (const auto& x : res.trajectory.x) d = std::max({d, std::abs(x(0) - x0(0)), std::abs(x(2) - x0(2))});
    if (model == att::plant_model::nonlinear) {
      nonlinear_drift = d;
    } else if (model == att::plant_model::linearised) {
      jacobian_drift = d;
    } else {
      seed_drift = d;
    }
    // The pitch rate takes up the frame's rate change: x6 = c(0) - c(tau).
    if (model != att::plant_model::seed_linear) {
      for (std::size_t i = 0; i < res.trajectory.tau.size(); ++i) {
        const double expected = body.orbit.at(0.0).rate - body.orbit.at(res.trajectory.tau[i]).rate;
        EXPECT_TRUE(near(res.trajectory.x[i](5), expected, 0.0, 1e-10));
      }
    }
  }
  EXPECT_LE(nonlinear_drift, 1e-10);
  EXPECT_LE(jacobian_drift, 1e-10);
  EXPECT_GT(seed_drift, 0.2 * 0.05);  // grows like eps tau |x0|: more than 20 % of the tilt here
  std::printf("roll/yaw drift over four orbits: nonlinear %.1e, Jacobian %.1e, eq. (1.7) %.3e\n", nonlinear_drift,
              jacobian_drift, seed_drift);
}

// Small amplitude: the nonlinear plant on a Kepler orbit approaches the linearised
// time-varying one with an error quadratic in the size of state, control and eccentricity.
TEST(EllipticOrbit, NonlinearApproachesTheLinearisedModelQuadratically) {
  const vec6 x0(0.1, 0.05, -0.08, 0.02, 0.1, -0.03);
  auto err = [&](double s) {
    att::rigid_body body;
    body.inertia_b = 1.2;
    body.inertia_c = 0.9;
    body.gravity_gradient = true;
    body.orbit = {att::orbit_rate_model::kepler, 0.3, 0.1 * s, 0.4};
    const std::vector<att::jet_arc> arcs{{0.7, s * vec3(1, -1, 1)}, {1.2, s * vec3(-1, 0.5, 0)}};
    att::plant_options po;
    po.integration = tight();
    const vec6 xn = att::apply_open_loop(body, s * x0, arcs, po).x_final;
    po.model = att::plant_model::linearised;
    const vec6 xl = att::apply_open_loop(body, s * x0, arcs, po).x_final;
    return (xn - xl).norm();
  };
  const double r = err(0.02) / err(0.01);
  EXPECT_GT(r, 3.8);
  EXPECT_LT(r, 4.2);
}

TEST(OpenLoop, MergeArcsKeepsEachChannelsSwitchTimes) {
  const std::vector<att::jets_arc> ry{{0.3, {1, -1}}, {0.5, {-1, -1}}};
  const std::vector<att::control_arc> p{{0.4, -1}, {0.2, 1}};
  const auto m = att::merge_arcs(ry, p);
  ASSERT_EQ(m.size(), 4u);
  const double d[] = {0.3, 0.1, 0.2, 0.2};
  const vec3 u[] = {{1, -1, -1}, {-1, -1, -1}, {-1, -1, 1}, {-1, -1, 0}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(near(m[k].duration, d[k], 4 * primer::test::eps)) << k;
    EXPECT_EQ(m[k].u, u[k]) << k;
  }
}

struct seed_example {
  vec6 x0;
  std::vector<att::jet_arc> arcs;
};

seed_example figure_1_9() {
  seed_example ex;
  ex.x0 << 0.087, 0, 0.099, 0, 0.090, 0;
  const auto ry = att::roll_yaw_time_optimal(ex.x0.head<4>(), 0.1);
  const auto pt = att::pitch_time_optimal(ex.x0(4), ex.x0(5));
  EXPECT_EQ(ry.summary.status, primer::solve::status::optimal);
  ex.arcs = att::merge_arcs(ry.arcs, pt.arcs);
  return ex;
}

// Fig. 1.14 is the fuel-optimal case (c = 0.1, T = 1); the roll/yaw fuel solver is not in this
// branch, so roll/yaw uses its time-optimal control and pitch the fuel-optimal one with T = 1.
seed_example figure_1_14() {
  seed_example ex;
  ex.x0 << 0.103, 0, 0.100, 0, 0.100, 0;
  const auto ry = att::roll_yaw_time_optimal(ex.x0.head<4>(), 0.1);
  const auto pf = att::pitch_fuel_optimal(ex.x0(4), ex.x0(5), 1.0);
  EXPECT_EQ(pf.summary.status, primer::solve::status::optimal);
  ex.arcs = att::merge_arcs(ry.arcs, pf.arcs);
  return ex;
}

// Figs. 1.9 and 1.14: the linear optimal control brings the linearised plant to the origin, and
// the nonlinear plant only near it ("can not lead to the origin but can reach the neighborhood").
TEST(OpenLoop, SeedExamplesOfFigures19And114) {
  att::rigid_body body;
  body.orbit.c = 0.1;
  for (const auto& ex : {figure_1_9(), figure_1_14()}) {
    att::plant_options po;
    po.integration = tight();
    po.model = att::plant_model::linearised;
    const auto lin = att::apply_open_loop(body, ex.x0, ex.arcs, po);
    EXPECT_LE(lin.miss, 1e-10);
    po.model = att::plant_model::nonlinear;
    const auto nl = att::apply_open_loop(body, ex.x0, ex.arcs, po);
    EXPECT_GT(nl.miss, 1e-5);
    EXPECT_LT(nl.miss, 0.1 * ex.x0.norm());
    // The nonlinear end state by the independent quaternion formulation.
    double tau = 0.0;
    const quaternion_body qb{body};
    const auto y = propagate_quaternion(qb, ex.x0, ex.arcs, tau);
    const vec3 ang = qb.angles(tau, y);
    EXPECT_TRUE(near(nl.x_final(0), ang(0), 0.0, 1e-10));
    EXPECT_TRUE(near(nl.x_final(2), ang(1), 0.0, 1e-10));
    EXPECT_TRUE(near(nl.x_final(4), ang(2), 0.0, 1e-10));
    EXPECT_TRUE(near(nl.fuel, lin.fuel, 0.0));
    std::printf("x0 = (%.3f, %.3f, %.3f): T = %.6f, fuel = %.6f, linear miss %.2e, nonlinear miss %.3e\n",
                ex.x0(0), ex.x0(2), ex.x0(4), nl.final_time, nl.fuel, lin.miss, nl.miss);
  }
}

// Scaling the initial state and the jet commands by s: the linear final state scales by s (here
// 0), the nonlinear miss by s^2.
TEST(OpenLoop, NonlinearMissIsQuadraticInTheAmplitude) {
  att::rigid_body body;
  body.orbit.c = 0.1;
  const auto ex = figure_1_9();
  auto miss = [&](double s) {
    auto arcs = ex.arcs;
    for (auto& a : arcs) a.u *= s;
    att::plant_options po;
    po.integration = tight();
    return att::apply_open_loop(body, s * ex.x0, arcs, po).miss;
  };
  const double r = miss(0.02) / miss(0.01);
  EXPECT_GT(r, 3.9);
  EXPECT_LT(r, 4.1);
}

TEST(OpenLoop, TrajectoryHoldsTheStartTheArcEndsAndTheSamples) {
  att::rigid_body body;
  att::plant_options po;
  po.sample_step = 0.1;
  const auto res = att::apply_open_loop(body, vec6::Zero(), {{0.25, vec3(1, 0, 0)}, {0.3, vec3(0, 0, -1)}}, po, 2.0);
  const std::vector<double> expected{2.0, 2.1, 2.2, 2.25, 2.35, 2.45, 2.55};
  ASSERT_EQ(res.trajectory.tau.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_TRUE(near(res.trajectory.tau[i], expected[i], 1e-14));
  EXPECT_TRUE(near(res.fuel, 0.55, 1e-15));
}

TEST(Validation, BadInputNamesTheField) {
  att::rigid_body body;
  body.inertia_b = 0.2;
  body.inertia_c = 0.3;
  try {
    body.validate();
    FAIL() << "no throw";
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "inertia_b");
    EXPECT_NE(std::string(e.what()).find("B + C >= A"), std::string::npos) << e.what();
  }
  body = {};
  body.orbit.model = att::orbit_rate_model::kepler;
  body.orbit.eccentricity = 1.0;
  EXPECT_THROW(body.validate(), primer::input_error);
  body = {};
  att::closed_loop_options o;
  o.sample_period = 0.0;
  try {
    (void)att::closed_loop_time_optimal(body, vec6::Zero(), o);
    FAIL() << "no throw";
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "sample_period");
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)att::apply_open_loop(body, vec6::Zero(), {{-1.0, vec3::Zero()}}), primer::input_error);
}

// Receding-horizon time-optimal control of the nonlinear plant from Fig. 1.9's initial state:
// reaches the 1e-6 tolerances; the applied control, replayed on the independent quaternion body,
// ends within the tolerances too.
// The closed loop met its tolerances, and its applied control replayed on the independent
// quaternion body ends (at the reported time) within them too. Returns the final (q, w).
Eigen::Matrix<double, 7, 1> expect_settled_on_the_quaternion_body(const att::rigid_body& body, const vec6& x0,
                                                                  const att::closed_loop_result& res) {
  EXPECT_LE(res.angle_error, 1e-6);
  EXPECT_LE(res.rate_error, 1e-6);
  double tau = 0.0;
  const quaternion_body qb{body};
  const auto y = propagate_quaternion(qb, x0, res.applied, tau);
  EXPECT_TRUE(near(tau, res.time, 1e-12));
  const vec3 ang = qb.angles(tau, y);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(ang(i)), 1e-6 + 1e-9) << i;
  return y;
}

TEST(ClosedLoop, ReachesTheToleranceFromFigure19) {
  att::rigid_body body;
  body.orbit.c = 0.1;
  const auto ex = figure_1_9();
  att::closed_loop_options opt;
  opt.sample_period = 0.05;
  const auto res = att::closed_loop_time_optimal(body, ex.x0, opt);
  ASSERT_EQ(res.summary.status, primer::solve::status::optimal) << res.summary.reason;
  const auto y = expect_settled_on_the_quaternion_body(body, ex.x0, res);
  const vec3 w = y.tail<3>() - body.orbit.c * (body_from_reference(vec6::Zero()) * vec3::UnitZ());
  EXPECT_LE(w.lpNorm<Eigen::Infinity>(), 1e-5);
  // The feedback needs at least about the open-loop time, and at most that plus the time to
  // remove the open-loop miss (a double integrator settles an error a at rest in 2 sqrt(a)) plus
  // one sample period.
  EXPECT_GT(res.time, 0.9 * res.open_loop_settling_time);
  EXPECT_LT(res.time, res.open_loop_settling_time + 2.0 * std::sqrt(res.open_loop_miss) + opt.sample_period);
  EXPECT_GT(res.open_loop_miss, 1e-5);
  EXPECT_GE(res.exact_finishes, 1);
  // Every applied command is a time-optimal jet level: each channel full on either way or off.
  for (const auto& a : res.applied)
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::abs(a.u(i)) == 1.0 || a.u(i) == 0.0) << a.u.transpose();
  EXPECT_TRUE(near(res.fuel, [&] {
    double f = 0.0;
    for (const auto& a : res.applied) f += a.duration * a.u.cwiseAbs().sum();
    return f;
  }(), 1e-14));
  std::printf("closed loop: time %.6f (open loop %.6f), fuel %.6f (open loop %.6f), %d solves, %d finishes, "
              "error %.2e / %.2e, open-loop miss %.3e\n",
              res.time, res.open_loop_settling_time, res.fuel, res.open_loop_fuel, res.solves, res.exact_finishes,
              res.angle_error, res.rate_error, res.open_loop_miss);
}

// General inertia, gravity gradient and an elliptic orbit: the linear model of eqs. (1.9)-(1.10)
// is then only approximate, and the feedback still reaches the tolerances.
TEST(ClosedLoop, ReachesTheToleranceForAnAsymmetricBodyOnAnEllipticOrbit) {
  att::rigid_body body;
  body.inertia_b = 1.2;
  body.inertia_c = 0.9;
  body.gravity_gradient = true;
  body.orbit = {att::orbit_rate_model::kepler, 0.1, 0.1, 0.0};
  const vec6 x0(0.05, -0.02, -0.07, 0.03, 0.06, 0.01);
  const auto res = att::closed_loop_time_optimal(body, x0);
  ASSERT_EQ(res.summary.status, primer::solve::status::optimal) << res.summary.reason;
  EXPECT_LE(res.angle_error, 1e-6);
  EXPECT_LE(res.rate_error, 1e-6);
  std::printf("asymmetric/elliptic closed loop: time %.6f (open loop %.6f), %d solves, %d finishes\n", res.time,
              res.open_loop_settling_time, res.solves, res.exact_finishes);
}

TEST(ClosedLoop, StopsAtMaxTimeWithAReason) {
  att::rigid_body body;
  att::closed_loop_options opt;
  opt.max_time = 0.1;
  const auto res = att::closed_loop_time_optimal(body, figure_1_9().x0, opt);
  EXPECT_EQ(res.summary.status, primer::solve::status::not_converged);
  EXPECT_NE(res.summary.reason.find("max_time"), std::string::npos) << res.summary.reason;
}

// Receding-horizon fuel-optimal control from Fig. 1.14's state (c = 0.1, T = 1): reaches the
// tolerances (checked on the independent quaternion body), applies on-off jet levels only, ends
// near T, and spends about the open-loop fuel: the nonlinear miss of the open-loop control is
// removed at a cost bounded by that of a double integrator (fuel 2 sqrt(a) per unit error a).
TEST(ClosedLoop, FuelCriterionFromFigure114) {
  att::rigid_body body;
  body.orbit.c = 0.1;
  const double T = 1.0;
  const auto ex = figure_1_14();
  att::closed_loop_options opt;
  opt.sample_period = 0.05;
  const auto res = att::closed_loop_fuel_optimal(body, ex.x0, T, opt);
  ASSERT_EQ(res.summary.status, primer::solve::status::optimal) << res.summary.reason;
  expect_settled_on_the_quaternion_body(body, ex.x0, res);
  for (const auto& a : res.applied)
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::abs(a.u(i)) == 1.0 || a.u(i) == 0.0) << a.u.transpose();
  // The open-loop figures are the linear fuel optimum's: fixed T and the solvers' fuel.
  const auto ry = att::roll_yaw_fuel_optimal(ex.x0.head<4>(), 0.1, T);
  const auto pf = att::pitch_fuel_optimal(ex.x0(4), ex.x0(5), T);
  EXPECT_TRUE(near(res.open_loop_settling_time, T, 1e-12));
  EXPECT_TRUE(near(res.open_loop_fuel, ry.fuel + pf.fuel, 1e-12));
  const double bound = 3.0 * 2.0 * std::sqrt(res.open_loop_miss);
  EXPECT_GT(res.time, T - opt.sample_period);
  EXPECT_LT(res.time, T + bound + opt.sample_period);
  EXPECT_LT(std::abs(res.fuel - res.open_loop_fuel), bound);
  EXPECT_GE(res.time_optimal_fallbacks, 1);
  // Against the time-optimal loop from the same state: slower, cheaper.
  const auto fast = att::closed_loop_time_optimal(body, ex.x0, opt);
  ASSERT_EQ(fast.summary.status, primer::solve::status::optimal);
  EXPECT_LT(res.fuel, fast.fuel);
  EXPECT_GT(res.time, fast.time);
  std::printf("fuel closed loop: time %.6f (T %.1f), fuel %.6f (open loop %.6f, miss %.3e), %d solves, %d fallbacks;"
              " time-optimal loop: time %.6f, fuel %.6f\n",
              res.time, T, res.fuel, res.open_loop_fuel, res.open_loop_miss, res.solves, res.time_optimal_fallbacks,
              fast.time, fast.fuel);
}

TEST(ClosedLoop, FuelCriterionRejectsANonPositiveT) {
  att::rigid_body body;
  try {
    att::closed_loop_fuel_optimal(body, figure_1_14().x0, 0.0);
    FAIL();
  } catch (const primer::input_error& e) {
    EXPECT_NE(std::string(e.what()).find("'T'"), std::string::npos) << e.what();
  }
}

// The generic linear model (solve/lti.hpp): its matrix-exponential flow of the sphere's roll/yaw
// linearisation is the jets model's closed-form flow (eq. 1.9).
TEST(GeneralLinearModel, FlowIsTheClosedFormOfEquation19ForASphere) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), ut(-2.0, 2.0);
  att::rigid_body body;
  body.orbit.c = 0.3;
  const auto lin = att::linearise(body, 0.0);
  primer::solve::lti_model<4, 2> m;
  m.a = lin.a.topLeftCorner<4, 4>();
  m.b = lin.b.topLeftCorner<4, 2>();
  const att::roll_yaw_jets jets{0.3};
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector4d x(ux(rng), ux(rng), ux(rng), ux(rng));
    const Eigen::Vector2d u(ux(rng), ux(rng));
    const double t = ut(rng);
    EXPECT_LT((m.flow(t, x, u) - jets.flow(t, x, u)).norm(), 1e-13);
    EXPECT_LT((m.propagate(t, x) - jets.flow(t, x, Eigen::Vector2d::Zero())).norm(), 1e-13);
  }
}

att::rigid_body asymmetric_body() {
  att::rigid_body body;
  body.inertia_b = 1.2;
  body.inertia_c = 0.9;
  body.gravity_gradient = true;
  body.orbit.c = 0.1;
  return body;
}

// Minimum fuel of the LP transcription (GLPK, tests/support/lp.hpp) of x' = A x + B u from x0 to
// the origin in T on `cells` equal cells, the cell integrals by Eigen's matrix exponential of
// [[A, B], [0, 0]] h; nothing when the LP is infeasible.
template <int N, int M>
std::optional<double> block_lp_fuel(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, M>& B,
                                    const Eigen::Matrix<double, N, 1>& x0, double T, int cells) {
  const double h = T / cells;
  Eigen::Matrix<double, N + M, N + M> g = Eigen::Matrix<double, N + M, N + M>::Zero();
  g.template topLeftCorner<N, N>() = A * h;
  g.template topRightCorner<N, M>() = B * h;
  const Eigen::Matrix<double, N + M, N + M> e = g.exp();  // [[e^{Ah}, int_0^h e^{As} ds B], [0, I]]
  const Eigen::Matrix<double, N, 1> free = (A * T).exp() * x0;
  return primer::test::min_fuel_lp(free, cells, h, [&](int k) -> Eigen::MatrixXd {
    const Eigen::Matrix<double, N, N> carry = (A * (T - (k + 1) * h)).exp();
    return carry * e.template topRightCorner<N, M>();
  });
}

// The time-optimal control of the general-inertia linearisation: it brings the linearised plant
// (integrated by RKF78) to the origin, and the LP transcription of the roll/yaw block (GLPK, 240
// cells; cell integrals by Eigen's matrix exponential of the 6 x 6 Jacobian) is infeasible 1 %
// below its settling time and feasible 2 % above it.
TEST(GeneralLinearModel, TimeOptimalReachesTheOriginAndIsBracketedByTheLP) {
  const auto body = asymmetric_body();
  const auto x0 = figure_1_9().x0;
  const auto sol = att::linear_time_optimal_control(body, x0, 0.0);
  ASSERT_EQ(sol.summary.status, primer::solve::status::optimal) << sol.summary.reason;
  EXPECT_LE(sol.summary.max_condition_violation, 1e-10);
  att::plant_options po;
  po.model = att::plant_model::linearised;
  po.integration = tight();
  EXPECT_LT(att::apply_open_loop(body, x0, sol.arcs, po).miss, 1e-9);
  const auto lin = att::linearise(body, 0.0);
  const Eigen::Matrix4d A = lin.a.topLeftCorner<4, 4>();
  const Eigen::Matrix<double, 4, 2> B = lin.b.topLeftCorner<4, 2>();
  // The roll/yaw settling time: the end of the last arc with a non-zero roll or yaw command.
  double t_ry = 0.0, t = 0.0;
  for (const auto& a : sol.arcs) {
    t += a.duration;
    if (a.u.head<2>().cwiseAbs().sum() > 0.0) t_ry = t;
  }
  auto feasible = [&](double T) { return block_lp_fuel<4, 2>(A, B, x0.head<4>(), T, 240).has_value(); };
  EXPECT_FALSE(feasible(0.99 * t_ry));
  EXPECT_TRUE(feasible(1.02 * t_ry));
  const auto sphere = att::linear_time_optimal_control(x0, 0.1);
  std::printf("general-inertia linear time-optimal: settling %.6f (roll/yaw %.6f; A = B = C model %.6f)\n",
              sol.settling_time, t_ry, sphere.settling_time);
}

// Closed loop on an asymmetric body (B/A = 1.2, C/A = 0.9, gravity gradient): re-solving the
// body's own linearisation settles faster than re-solving the A = B = C model.
TEST(ClosedLoop, GeneralInertiaLinearisationSettlesFasterThanTheSphericalModel) {
  const auto body = asymmetric_body();
  const auto x0 = figure_1_9().x0;
  att::closed_loop_options opt;
  const auto own = att::closed_loop_time_optimal(body, x0, opt);
  opt.model = att::loop_model::spherical;
  const auto sphere = att::closed_loop_time_optimal(body, x0, opt);
  ASSERT_EQ(own.summary.status, primer::solve::status::optimal) << own.summary.reason;
  ASSERT_EQ(sphere.summary.status, primer::solve::status::optimal) << sphere.summary.reason;
  for (const auto* r : {&own, &sphere}) {
    EXPECT_LE(r->angle_error, 1e-6);
    EXPECT_LE(r->rate_error, 1e-6);
  }
  EXPECT_LT(own.time, sphere.time);
  EXPECT_LT(own.time, own.open_loop_settling_time + 2.0 * std::sqrt(own.open_loop_miss) + opt.sample_period);
  std::printf("asymmetric closed loop: own linearisation time %.6f fuel %.6f (%d solves, open loop %.6f, miss %.2e); "
              "A = B = C model time %.6f fuel %.6f (%d solves)\n",
              own.time, own.fuel, own.solves, own.open_loop_settling_time, own.open_loop_miss, sphere.time, sphere.fuel,
              sphere.solves);
}

// Fuel per channel group of merged arcs: roll/yaw (u1, u2) and pitch (u3).
Eigen::Vector2d axis_fuels(const std::vector<att::jet_arc>& arcs) {
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  for (const auto& a : arcs) {
    f(0) += a.duration * (std::abs(a.u(0)) + std::abs(a.u(1)));
    f(1) += a.duration * std::abs(a.u(2));
  }
  return f;
}

// The roll/yaw and pitch blocks of a body's linearisation at tau = 0 as lti models.
std::pair<primer::solve::lti_model<4, 2>, primer::solve::lti_model<2, 1>> blocks(const att::rigid_body& body) {
  const auto lin = att::linearise(body, 0.0);
  primer::solve::lti_model<4, 2> ry;
  ry.a = lin.a.topLeftCorner<4, 4>();
  ry.b = lin.b.topLeftCorner<4, 2>();
  primer::solve::lti_model<2, 1> p;
  p.a = lin.a.bottomRightCorner<2, 2>();
  p.b = lin.b.block<2, 1>(4, 2);
  return {ry, p};
}

// For A = B = C the general fuel solve is the seed model's: linear_fuel_optimal_control(body, ...)
// returns the spherical function's control exactly, and the general solvers on the sphere's
// blocks (matrix-exponential flow; roll/yaw started from the time-optimal control, not from the
// eq.-1.9 fuel optimum) find the optimum of the eq.-1.9 solver and of the closed form of
// eqs. (1.30)-(1.34).
TEST(GeneralLinearModel, FuelOptimalForASphereIsTheSeedModelsOptimum) {
  att::rigid_body body;
  body.orbit.c = 0.1;
  const auto x0 = figure_1_9().x0;
  const double T = 1.0;
  int fb_general = 0, fb_sphere = 0;
  const auto general = att::linear_fuel_optimal_control(body, x0, 0.0, T, &fb_general);
  const auto sphere = att::linear_fuel_optimal_control(x0, 0.1, T, &fb_sphere);
  ASSERT_EQ(general.summary.status, primer::solve::status::optimal) << general.summary.reason;
  ASSERT_EQ(general.arcs.size(), sphere.arcs.size());
  for (std::size_t j = 0; j < sphere.arcs.size(); ++j) {
    EXPECT_EQ(general.arcs[j].duration, sphere.arcs[j].duration);
    EXPECT_EQ(general.arcs[j].u, sphere.arcs[j].u);
  }
  EXPECT_EQ(general.fuel, sphere.fuel);
  EXPECT_EQ(fb_general, fb_sphere);
  const auto [ry_model, p_model] = blocks(body);
  const Eigen::Vector4d x_ry = x0.head<4>();
  const auto ry = att::roll_yaw_fuel_optimal(ry_model, x_ry, T);
  const auto ry_ref = att::roll_yaw_fuel_optimal(x_ry, 0.1, T);
  ASSERT_EQ(ry.summary.status, primer::solve::status::optimal) << ry.summary.reason;
  EXPECT_LE(ry.summary.max_condition_violation, 1e-10);
  EXPECT_LE(ry.summary.switching_residual, 1e-10);
  EXPECT_LE(ry.terminal_miss, 1e-10);
  EXPECT_TRUE(near(ry.fuel, ry_ref.fuel, 1e-10)) << ry.fuel << " " << ry_ref.fuel;
  EXPECT_EQ(ry.mode, ry_ref.mode);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(ry.switch_times[i].size(), ry_ref.switch_times[i].size()) << i;
    for (std::size_t k = 0; k < ry.switch_times[i].size(); ++k)
      EXPECT_NEAR(ry.switch_times[i][k], ry_ref.switch_times[i][k], 1e-9) << i << " " << k;
  }
  const auto p = att::pitch_fuel_optimal(p_model, x0.tail<2>(), T);
  const auto p_ref = att::pitch_fuel_optimal(x0(4), x0(5), T);
  ASSERT_EQ(p.summary.status, primer::solve::status::optimal) << p.summary.reason;
  EXPECT_LE(p.summary.max_condition_violation, 1e-10);
  EXPECT_TRUE(near(p.fuel, p_ref.fuel, 1e-12));
  ASSERT_EQ(p.switch_times.size(), p_ref.switch_times.size());
  for (std::size_t k = 0; k < p.switch_times.size(); ++k) EXPECT_NEAR(p.switch_times[k], p_ref.switch_times[k], 1e-12);
}

// The fuel-optimal control of the general-inertia linearisation (B/A = 1.2, C/A = 0.9, gravity
// gradient, c = 0.1, Fig. 1.9's x0, T = 1.25 times the minimum settling time): certified to
// 1e-10, it brings the linearised plant (RKF78) to the origin, and each axis's fuel is the limit
// of the LP transcription of the same linear problem (GLPK; 200 and 400 cells: upper bounds
// converging at O(h^2), the control's switches falling inside cells). The A = B = C optimum is
// not a control of this plant: it misses the origin.
TEST(GeneralLinearModel, FuelOptimalReachesTheOriginAndIsTheLimitOfTheLP) {
  const auto body = asymmetric_body();
  const auto x0 = figure_1_9().x0;
  const double T = 1.25 * att::linear_time_optimal_control(body, x0, 0.0).settling_time;
  int fallbacks = 0;
  const auto sol = att::linear_fuel_optimal_control(body, x0, 0.0, T, &fallbacks);
  ASSERT_EQ(sol.summary.status, primer::solve::status::optimal) << sol.summary.reason;
  EXPECT_EQ(fallbacks, 0);
  EXPECT_LE(sol.summary.max_condition_violation, 1e-10);
  EXPECT_LE(sol.summary.switching_residual, 1e-10);
  att::plant_options po;
  po.model = att::plant_model::linearised;
  po.integration = tight();
  const double miss = att::apply_open_loop(body, x0, sol.arcs, po).miss;
  EXPECT_LT(miss, 1e-9);
  const auto [ry_model, p_model] = blocks(body);
  const Eigen::Vector4d x_ry = x0.head<4>();
  const Eigen::Vector2d x_p = x0.tail<2>();
  const Eigen::Vector2d fuel = axis_fuels(sol.arcs);
  const auto ry = att::roll_yaw_fuel_optimal(ry_model, x_ry, T);  // from the time-optimal control
  ASSERT_EQ(ry.summary.status, primer::solve::status::optimal) << ry.summary.reason;
  EXPECT_TRUE(near(ry.fuel, fuel(0), 1e-10)) << ry.fuel << " " << fuel(0);
  EXPECT_LE(std::abs(ry.duality_gap), 1e-9);
  std::array<Eigen::Vector2d, 2> lp;
  for (int k = 0; k < 2; ++k) {
    const int cells = 200 << k;
    const auto a = block_lp_fuel<4, 2>(ry_model.a, ry_model.b, x_ry, T, cells);
    const auto b = block_lp_fuel<2, 1>(p_model.a, p_model.b, x_p, T, cells);
    ASSERT_TRUE(a && b) << cells;
    lp[k] << *a, *b;
  }
  for (int i = 0; i < 2; ++i) {
    const double e200 = lp[0](i) - fuel(i), e400 = lp[1](i) - fuel(i);
    EXPECT_GT(e400, -1e-9 * fuel(i)) << i;  // the LP's controls are admissible: never below the optimum
    EXPECT_LT(e400, 2e-4 * fuel(i)) << i;
    EXPECT_LT(e400, 0.5 * e200 + 1e-9) << i;  // and converge to it
  }
  const auto sphere = att::linear_fuel_optimal_control(x0, 0.1, T);
  const double sphere_miss = att::apply_open_loop(body, x0, sphere.arcs, po).miss;
  EXPECT_GT(sphere_miss, 1e-3);
  std::printf("general-inertia linear fuel-optimal, T = %.6f: fuel %.9f (roll/yaw %.9f, %s; pitch %.9f), LP 200/400 "
              "cells roll/yaw %.9f / %.9f, pitch %.9f / %.9f; linearised miss %.2e; A = B = C control: fuel %.9f, "
              "linearised miss %.3e\n  (%s)\n",
              T, sol.fuel, fuel(0), ry.mode.c_str(), fuel(1), lp[0](0), lp[1](0), lp[0](1), lp[1](1), miss,
              sphere.fuel, sphere_miss, sol.summary.reason.c_str());
}

// The fuel closed loop on the nonlinear plant of the asymmetric body (as above, T = 1.25 times the
// linear minimum settling time), re-solving the body's own linearisation and, beside it, the
// A = B = C model: both reach the 1e-6 tolerances with on-off jets only, and the body's own
// linear optimum misses less on the nonlinear plant open loop than the A = B = C one.
TEST(ClosedLoop, FuelCriterionOnTheBodysOwnLinearisation) {
  const auto body = asymmetric_body();
  const auto x0 = figure_1_9().x0;
  const double T = 1.25 * att::linear_time_optimal_control(body, x0, 0.0).settling_time;
  att::closed_loop_options opt;
  const auto own = att::closed_loop_fuel_optimal(body, x0, T, opt);
  opt.model = att::loop_model::spherical;
  const auto sphere = att::closed_loop_fuel_optimal(body, x0, T, opt);
  ASSERT_EQ(own.summary.status, primer::solve::status::optimal) << own.summary.reason;
  ASSERT_EQ(sphere.summary.status, primer::solve::status::optimal) << sphere.summary.reason;
  expect_settled_on_the_quaternion_body(body, x0, own);
  EXPECT_LE(sphere.angle_error, 1e-6);
  EXPECT_LE(sphere.rate_error, 1e-6);
  for (const auto& a : own.applied)
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::abs(a.u(i)) == 1.0 || a.u(i) == 0.0) << a.u.transpose();
  EXPECT_TRUE(near(own.open_loop_fuel, att::linear_fuel_optimal_control(body, x0, 0.0, T).fuel, 1e-12));
  EXPECT_LT(own.open_loop_miss, sphere.open_loop_miss);
  std::printf("asymmetric fuel closed loop, T = %.6f: own linearisation time %.6f fuel %.6f (%d solves, %d fallbacks; "
              "open loop fuel %.6f, miss %.2e); A = B = C model time %.6f fuel %.6f (%d solves, %d fallbacks; open "
              "loop fuel %.6f, miss %.2e)\n",
              T, own.time, own.fuel, own.solves, own.time_optimal_fallbacks, own.open_loop_fuel, own.open_loop_miss,
              sphere.time, sphere.fuel, sphere.solves, sphere.time_optimal_fallbacks, sphere.open_loop_fuel,
              sphere.open_loop_miss);
}

// Random states and bodies: the general fuel solve certifies (1e-10) and reaches the origin of
// the linearised plant (RKF78) for T from just above to three times the minimum settling time,
// with at most a tenth of the solves falling back to time-optimal control.
TEST(GeneralLinearModel, FuelOptimalCertifiesOnRandomStatesAndBodies) {
  std::mt19937_64 rng(1926);
  std::uniform_real_distribution<double> ua(-0.2, 0.2), ur(-0.1, 0.1), ub(0.7, 1.4);
  int solved = 0, total = 0;
  for (int k = 0; k < primer::test::trials(40); ++k) {
    att::rigid_body body;
    do {
      body.inertia_b = ub(rng);
      body.inertia_c = ub(rng);
    } while (body.inertia_c > 1.0 + body.inertia_b || body.inertia_b > 1.0 + body.inertia_c ||
             1.0 > body.inertia_b + body.inertia_c);
    body.gravity_gradient = k % 2 == 0;
    body.orbit.c = 0.1;
    vec6 x0;
    x0 << ua(rng), ur(rng), ua(rng), ur(rng), ua(rng), ur(rng);
    const double Tmin = att::linear_time_optimal_control(body, x0, 0.0).settling_time;
    for (double f : {1.02, 1.5, 3.0}) {
      const double T = f * Tmin;
      int fallbacks = 0;
      const auto sol = att::linear_fuel_optimal_control(body, x0, 0.0, T, &fallbacks);
      ++total;
      EXPECT_EQ(sol.summary.status, primer::solve::status::optimal) << sol.summary.reason;
      if (sol.summary.status != primer::solve::status::optimal) continue;
      EXPECT_LE(sol.summary.max_condition_violation, 1e-10);
      EXPECT_LE(sol.summary.switching_residual, 1e-10);
      att::plant_options po;
      po.model = att::plant_model::linearised;
      po.integration = tight();
      EXPECT_LT(att::apply_open_loop(body, x0, sol.arcs, po).miss, 1e-9) << k << " " << f;
      if (fallbacks == 0) ++solved;
    }
  }
  std::printf("general fuel solve on random states/bodies: %d of %d without a time-optimal fallback\n", solved, total);
  EXPECT_GE(solved, total * 9 / 10);
}

}  // namespace

namespace {

// Bodies with two equal principal moments (B = C, C = A or A = B, the third different), with and
// without the gravity gradient, from random states: the general fuel solve certifies (1e-10),
// reaches the origin of the linearised plant, and is never above the GLPK transcription of the
// same block (400 cells) nor more than 0.1 % below it. For B = C the roll/yaw matrix of the
// linearisation has det A = 0 as the sphere's has, so a singular optimum is possible there.
TEST(GeneralLinearModel, FuelOptimalForBodiesWithTwoEqualMoments) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> ua(-0.15, 0.15), ur(-0.05, 0.05);
  const std::array<std::pair<double, double>, 3> ratios{{{1.3, 1.3}, {0.8, 1.0}, {1.0, 0.7}}};
  int cases = 0;
  for (const auto& [b, c] : ratios)
    for (bool gg : {false, true}) {
      att::rigid_body body;
      body.inertia_b = b;
      body.inertia_c = c;
      body.gravity_gradient = gg;
      body.orbit.c = 0.1;
      vec6 x0;
      x0 << ua(rng), ur(rng), ua(rng), ur(rng), ua(rng), ur(rng);
      const double T = 1.4 * att::linear_time_optimal_control(body, x0, 0.0).settling_time;
      int fallbacks = 0;
      const auto sol = att::linear_fuel_optimal_control(body, x0, 0.0, T, &fallbacks);
      const std::string label = "B/A " + std::to_string(b) + " C/A " + std::to_string(c) + (gg ? " gg" : "");
      ASSERT_EQ(sol.summary.status, primer::solve::status::optimal) << label << ": " << sol.summary.reason;
      EXPECT_EQ(fallbacks, 0) << label;
      EXPECT_LE(sol.summary.max_condition_violation, 1e-10) << label;
      EXPECT_LE(sol.summary.switching_residual, 1e-10) << label;
      att::plant_options po;
      po.model = att::plant_model::linearised;
      po.integration = tight();
      EXPECT_LT(att::apply_open_loop(body, x0, sol.arcs, po).miss, 1e-9) << label;
      const auto [ry_model, p_model] = blocks(body);
      const Eigen::Vector2d fuel = axis_fuels(sol.arcs);
      const Eigen::Vector4d x_ry = x0.head<4>();
      const Eigen::Vector2d x_p = x0.tail<2>();
      const auto lp_ry = block_lp_fuel<4, 2>(ry_model.a, ry_model.b, x_ry, T, 400);
      const auto lp_p = block_lp_fuel<2, 1>(p_model.a, p_model.b, x_p, T, 400);
      ASSERT_TRUE(lp_ry && lp_p) << label;
      EXPECT_GT(*lp_ry, fuel(0) - 1e-9) << label;
      EXPECT_LT(*lp_ry, fuel(0) * (1.0 + 1e-3)) << label;
      EXPECT_GT(*lp_p, fuel(1) - 1e-9) << label;
      EXPECT_LT(*lp_p, fuel(1) * (1.0 + 1e-3)) << label;
      ++cases;
    }
  EXPECT_EQ(cases, 6);
}

}  // namespace
