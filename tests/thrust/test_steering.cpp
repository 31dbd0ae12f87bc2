// Steering and switching without multipliers (seed 002 section 5): the rates of (psi, omega, s)
// and of the regular (psi, q, s) against the exact time derivatives of the same functions of the
// multipliers along the costate flow (automatic differentiation); Faulders' (5.8); (5.10) against
// H0 of (4.4); the multiplier-free integration against the costate integration (switch times,
// steering program, state) and Bryson-Ho's solved extremal; the invariant eta + a xi mu s = 0
// of free-duration extremals; and section 5's proof that free time and free angle admit no
// intermediate-thrust arc but the circular coast, checked by solving its conditions numerically.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>
#include <unsupported/Eigen/AutoDiff>

#include "primer/pmp/extremal.hpp"
#include "primer/solve/nonlinear.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/steering.hpp"
#include "random_points.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using primer::test::stack;
using vec10 = Eigen::Matrix<double, 10, 1>;
constexpr double a = 0.1405, c = 1.8758, pi = std::numbers::pi;

using huv_system = pmp::extremal_system<huv_model, pmp::ball_set<2>>;
huv_system make_huv(double a_ = a) {
  huv_model m;
  m.c = c;
  return {m, {pmp::scalar_law(0.0, a_, 0.0, 0.0)}, 0.0};
}

// A random (h, u, v) point with lambda_theta = 0 (free polar angle).
huv_point random_huv(std::mt19937_64& rng) {
  polar_point p = primer::test::random_polar_point(rng);
  p.lambda(polar::theta) = 0.0;
  return to_huv(p);
}

double wrap(double angle) { return std::remainder(angle, 2 * pi); }

// d/dt of (psi, w, s) as functions of (x, lambda), along the engine's costate flow.
Eigen::Vector3d rates_along_costate_flow(const huv_system& hs, const vec10& z, steering_form form) {
  using ad = Eigen::AutoDiffScalar<vec10>;
  Eigen::Matrix<ad, 5, 1> x, l;
  for (int k = 0; k < 5; ++k) {
    x(k) = ad(z(k), 10, k);
    l(k) = ad(z(5 + k), 10, 5 + k);
  }
  const auto w = steering_variables<ad>(x, l, c, form);
  const vec10 dz = hs.rhs(hs.mode_at(0.0, z), 0.0, z);
  return {w(0).derivatives().dot(dz), w(1).derivatives().dot(dz), w(2).derivatives().dot(dz)};
}

TEST(Steering, RatesAreTheTimeDerivativesAlongTheCostateFlow) {
  const huv_system hs = make_huv();
  std::mt19937_64 rng(101);
  int on = 0;
  const int trials = primer::test::trials(1000, 100);
  for (int k = 0; k < trials; ++k) {
    const huv_point q = random_huv(rng);
    const vec10 z = stack(q.x, q.lambda);
    const int mode = hs.mode_at(0.0, z);
    on += mode;
    for (const auto form : {steering_form::faulders, steering_form::regular}) {
      const steering_system sys{rocket{a, c}, form};
      const vec8 y = steering_state(q, c, form);
      ASSERT_EQ(steering_system::mode_at(y), mode);  // s has the sign of Hbar_1
      const vec8 dy = sys.rhs(mode, 0.0, y);
      const Eigen::Vector3d expected = rates_along_costate_flow(hs, z, form);
      const vec10 dz = hs.rhs(mode, 0.0, z);
      for (int i = 0; i < 5; ++i) EXPECT_TRUE(near(dy(i), dz(i), 1e-14, 1e-14));
      // (5.3), (5.6), (5.9) (faulders) and the regular form; the tan psi form loses digits near
      // cos psi = 0 (0 * infinity), hence the tolerance scaled by 1 / |cos psi|.
      const double scale = form == steering_form::faulders ? 1 / std::abs(std::cos(y(5))) : 1.0;
      for (int i = 0; i < 3; ++i)
        EXPECT_TRUE(near(dy(5 + i), expected(i), 1e-11 * scale, 1e-11 * scale))
            << (form == steering_form::faulders ? "faulders " : "regular ") << i;
      if (form == steering_form::faulders) {
        // (5.8): psi'' = v' - omega' from the system equals Faulders' closed form.
        const double psi_dot = dy(steering::psi);
        EXPECT_TRUE(near(dy(huv::v) - dy(steering::w),
                         faulders_psi_ddot(y(0), y(2), y(3), y(4), y(5), psi_dot, mode * a),
                         1e-11 * scale, 1e-11 * scale));
      }
    }
  }
  EXPECT_GT(on, trials / 5);
  EXPECT_LT(on, trials - trials / 5);
}

// (5.10) is H0 = 0 written without multipliers: H0 (4.4) = Lambda eta (regular form) and the
// printed (5.10) is eta cos psi.
TEST(Steering, InitialValueConstraintIsTheHamiltonianH0) {
  std::mt19937_64 rng(103);
  for (int k = 0; k < primer::test::trials(1000, 100); ++k) {
    const huv_point q = random_huv(rng);
    const vec8 yr = steering_state(q, c, steering_form::regular);
    const vec8 yf = steering_state(q, c, steering_form::faulders);
    const double L = std::hypot(q.lambda(huv::u), q.lambda(huv::v));
    const double eta = initial_value_constraint(yr, steering_form::regular);
    EXPECT_TRUE(near(L * eta, huv_h0<double>(q.x, q.lambda), 1e-12, 1e-12));
    EXPECT_TRUE(near(initial_value_constraint(yf, steering_form::faulders),
                     eta * std::cos(yr(steering::psi)), 1e-12, 1e-12));
  }
}

// The multiplier-free system against the costate system over 5 time units with switches.
TEST(Steering, MultiplierFreeIntegrationMatchesTheCostateIntegration) {
  const huv_system hs = make_huv();
  const steering_system sys{rocket{a, c}, steering_form::regular};
  std::mt19937_64 rng(107);
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-13;
  o.max_step_fraction = 1.0 / 64;
  int switches = 0;
  for (int k = 0; k < primer::test::trials(12, 4); ++k) {
    const huv_point q = random_huv(rng);
    const vec10 z = stack(q.x, q.lambda);
    const auto ec = ode::propagate(hs, hs.mode_at(0.0, z), 0.0, z, 5.0, o);
    const auto es = integrate_steering(sys, steering_state(q, c, sys.form), 0.0, 5.0, o);
    ASSERT_EQ(ec.status, ode::status::completed);
    ASSERT_EQ(es.status, ode::status::completed);
    ASSERT_EQ(ec.switches.size(), es.switches.size());
    // Agreement to the integrations' accumulated error: near-zero primer magnitudes (q =
    // -h lambda_h / Lambda reaches -14 in this sample) make the flows sensitive, 1e-7 was seen.
    for (std::size_t i = 0; i < ec.switches.size(); ++i)
      EXPECT_TRUE(near(es.switches[i].t, ec.switches[i].t, 0.0, 1e-6));
    switches += static_cast<int>(ec.switches.size());
    const vec8 expected =
        steering_state(huv_point{5.0, ec.x.head<5>(), ec.x.tail<5>(), 0.0}, c, sys.form);
    EXPECT_LE((es.x.head<5>() - expected.head<5>()).norm(), 1e-6 * (1 + expected.norm()));
    EXPECT_TRUE(near(wrap(es.x(5) - expected(5)), 0.0, 0.0, 1e-6));
    EXPECT_TRUE(near(es.x(6), expected(6), 1e-6, 1e-6));
    EXPECT_TRUE(near(es.x(7), expected(7), 1e-6, 1e-6));
  }
  EXPECT_GT(switches, 0);
}

// Bryson-Ho's steering program without multipliers: from the solved departure (psi, q, s), the
// regular system alone arrives on the circle r(t_f) = 1.525278 (u = 0, v = h^{3/2}) with s > 0
// throughout, and psi(t) follows the solved extremal (through psi = +-pi/2 and pi). The printed
// tan psi form is integrated up to t = 1.3, before the first radial thrust (psi = pi/2 near 1.45).
TEST(Steering, BrysonHoSteeringProgramWithoutMultipliers) {
  const max_radius_problem prob;
  const max_radius_solution sol = solve_max_radius(prob);
  ASSERT_EQ(sol.summary.status, solve::status::optimal) << sol.summary.reason;
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-13;
  o.keep_trajectory = true;
  const huv_point q0 = to_huv(polar_at(sol, 0.0));
  for (const auto form : {steering_form::regular, steering_form::faulders}) {
    const steering_system sys{prob.engine, form};
    const double t1 = form == steering_form::regular ? prob.tf : 1.3;
    const auto e = integrate_steering(sys, steering_state(q0, prob.engine.c, form), 0.0, t1, o);
    ASSERT_EQ(e.status, ode::status::completed);
    EXPECT_TRUE(e.switches.empty());
    for (int k = 0; k <= 40; ++k) {
      const double t = t1 * k / 40;
      const vec8 y = e.state(t);
      const huv_point ref = to_huv(polar_at(sol, t));
      const vec8 yr = steering_state(ref, prob.engine.c, form);
      EXPECT_LE((y.head<5>() - yr.head<5>()).norm(), 1e-9) << "t = " << t;
      EXPECT_TRUE(near(wrap(y(5) - yr(5)), 0.0, 0.0, 1e-9)) << "t = " << t;
      EXPECT_TRUE(near(y(6), yr(6), 1e-8, 1e-9)) << "t = " << t;
      EXPECT_GT(y(7), 0.0);
    }
    if (form == steering_form::regular) {
      EXPECT_TRUE(near(1 / e.x(huv::h), 1.525278, 0.0, 5e-7));  // published r(t_f)
      EXPECT_TRUE(near(e.x(huv::u), 0.0, 0.0, 1e-9));
      EXPECT_TRUE(near(e.x(huv::v), std::pow(e.x(huv::h), 1.5), 1e-9));
    }
  }
}

// Free duration (H = 0): a trajectory started at s = 0 satisfying (5.10) keeps eta + a xi mu s = 0
// (H / Lambda) and so meets (5.10) again at its next zero of s, "automatically" (seed, after 5.10).
// The size of the terms of eta (the scale of its rounding and integration error).
double term_scale(const vec8& y) {
  const double h = y(0), u = y(2), v = y(3);
  return 1 + std::abs(u * y(6)) + std::abs(v * v - u * u - h * h * h) + std::abs(2 * u * v);
}

TEST(Steering, FreeDurationStartKeepsH0ZeroToTheNextSwitch) {
  const steering_system sys{rocket{a, c}, steering_form::regular};
  std::mt19937_64 rng(109);
  std::uniform_real_distribution<double> U(-1, 1);
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-13;
  o.keep_trajectory = true;
  o.max_step_fraction = 1.0 / 64;
  int reached = 0;
  for (int k = 0; k < primer::test::trials(20, 6); ++k) {
    vec8 y;
    const double h = 1 + 0.3 * U(rng);
    const double u0 = std::copysign(0.05 + 0.05 * std::abs(U(rng)), U(rng));
    y << h, 0.0, u0, std::pow(h, 1.5) * (1 + 0.2 * U(rng)), 1.0, pi * U(rng), 0.0, 0.0;
    // (5.10) solved for q (|u| >= 0.05, so q, that is -h lambda_h / Lambda, stays moderate: the
    // invariant's error grows like 1 / Lambda).
    const double sp = std::sin(y(5)), cp = std::cos(y(5)), u = y(2), v = y(3);
    y(6) = (2 * u * v * cp - (v * v - u * u - h * h * h) * sp) / u;
    // Leave s = 0 in the mode its rate points to.
    const double sdot = sys.rhs(0, 0.0, y)(steering::s);
    const int mode = sdot > 0 ? 1 : 0;
    const auto e = ode::propagate(sys, mode, 0.0, y, 8.0, o);
    // Checked while |q| <= 20: the error of the invariant grows like 1 / Lambda, and q =
    // -h lambda_h / Lambda grows without bound where the primer passes near zero.
    bool moderate = true;
    for (int j = 0; j <= 100 && moderate; ++j) {
      const double t = e.t * j / 100;
      const vec8 yt = e.state(t);
      moderate = std::abs(yt(steering::w)) <= 20;
      const double axm = e.mode_at(t) * a * yt(huv::mu);
      EXPECT_TRUE(near(initial_value_constraint(yt, sys.form) + axm * yt(steering::s), 0.0, 0.0,
                       1e-9 * term_scale(yt)));
      if (!e.switches.empty() && moderate && t >= e.switches.front().t) {
        ++reached;
        const vec8& ys = e.switches.front().x;
        EXPECT_TRUE(near(initial_value_constraint(ys, sys.form), 0.0, 0.0, 1e-9 * term_scale(ys)));
        break;
      }
    }
  }
  EXPECT_GT(reached, 0);
}

// Section 5: with lambda_theta = 0 and H = 0 an intermediate-thrust arc (s = 0 on an interval)
// needs (5.12) u cos psi = (omega + v) sin psi, (5.14) omega^2 = h^3 (1 - 3 sin^2 psi) and (5.10).
// Solved for (u, psi, omega) from random starts at random (h, v): every root found has sin psi = 0,
// u = 0, omega^2 = h^3. (5.14) itself is checked: with s = 0 and (5.12), d/dt of (5.12)'s residual
// along the multiplier-free flow vanishes exactly when (5.14) holds, whatever the throttle. On the
// circular coast (v^2 = h^3, xi = 0) s stays 0 for a revolution: the only candidate.
TEST(Steering, NoIntermediateThrustArcWhenNeitherTimeNorAngleIsPrescribed) {
  std::mt19937_64 rng(113);
  std::uniform_real_distribution<double> U(-1, 1);
  int roots = 0;
  for (int k = 0; k < primer::test::trials(200, 40); ++k) {
    const double h = 1 + 0.5 * U(rng), v = std::pow(h, 1.5) * (1 + 0.5 * U(rng));
    auto F = [&](const Eigen::VectorXd& w, Eigen::VectorXd& f, Eigen::MatrixXd* J) {
      using ad = Eigen::AutoDiffScalar<Eigen::Vector3d>;
      const ad u(w(0), 3, 0), psi(w(1), 3, 1), om(w(2), 3, 2);
      const ad sp = sin(psi), cp = cos(psi);
      const ad g[3] = {u * cp - (om + v) * sp, om * om - h * h * h * (1 - 3 * sp * sp),
                       u * (om + v) - 2 * u * v * cp * cp + (v * v - u * u - h * h * h) * sp * cp};
      f.resize(3);
      if (J) J->resize(3, 3);
      for (int i = 0; i < 3; ++i) {
        f(i) = g[i].value();
        if (J) J->row(i) = g[i].derivatives().transpose();
      }
      return true;
    };
    const Eigen::Vector3d w0(0.5 * U(rng), pi * U(rng), 1.5 * U(rng));
    const auto r = solve::solve_nonlinear(F, w0);
    if (r.status != solve::nonlinear_status::converged) continue;
    ++roots;
    // The root is degenerate (singular Jacobian), so |F| <= 1e-11 leaves psi within ~1e-4.
    EXPECT_TRUE(near(std::sin(r.y(1)), 0.0, 0.0, 1e-3)) << r.y.transpose();
    EXPECT_TRUE(near(r.y(0), 0.0, 0.0, 1e-3));
    EXPECT_TRUE(near(r.y(2) * r.y(2), h * h * h, 1e-3));
  }
  EXPECT_GT(roots, primer::test::trials(200, 40) / 4);
  // (5.14) from (5.12) and (5.13).
  const steering_system sys{rocket{a, c}, steering_form::faulders};
  for (int k = 0; k < primer::test::trials(200, 40); ++k) {
    const double h = 1 + 0.5 * U(rng), v = std::pow(h, 1.5) * (1 + 0.5 * U(rng));
    const double psi = 1.2 * U(rng), sp = std::sin(psi), cp = std::cos(psi);
    if (!(1 - 3 * sp * sp > 0.05)) continue;
    for (const double off : {0.0, 0.1}) {
      const double om = std::sqrt(h * h * h * (1 - 3 * sp * sp)) + off;  // (5.14) when off = 0
      vec8 y;
      y << h, 0.0, (om + v) * sp / cp, v, 1.0, psi, om, 0.0;  // s = 0, (5.12)
      for (const int mode : {0, 1}) {
        const vec8 dy = sys.rhs(mode, 0.0, y);
        const double g_dot =
            dy(huv::u) * cp - y(2) * sp * dy(5) - (dy(6) + dy(huv::v)) * sp - (om + v) * cp * dy(5);
        if (off == 0.0)
          EXPECT_TRUE(near(g_dot, 0.0, 0.0, 1e-12));
        else
          EXPECT_GT(std::abs(g_dot), 1e-3);
      }
    }
  }
  // The circular coast: h, u = 0, v = h^{3/2}, psi = 0, omega = v (q = 2 v), s = 0, xi = 0.
  const steering_system reg{rocket{a, c}, steering_form::regular};
  const double h = 0.8, v = std::pow(h, 1.5);
  vec8 y;
  y << h, 0.0, 0.0, v, 1.0, 0.0, 2 * v, 0.0;
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-13;
  const auto e = ode::propagate(reg, 0, 0.0, y, 2 * pi / v, o);
  ASSERT_EQ(e.status, ode::status::completed);
  EXPECT_TRUE(near(e.x(steering::s), 0.0, 0.0, 1e-14));
  EXPECT_TRUE(near(initial_value_constraint(e.x, reg.form), 0.0, 0.0, 1e-14));
}

TEST(Steering, BadInputNamesTheField) {
  huv_point q;
  q.x << 1, 0, 0, 1, 1;
  q.lambda << 0, 0.5, 1, 0, -1;
  EXPECT_EQ(
      primer::test::input_error_message([&] { steering_state(q, c, steering_form::regular); }),
      "thrust steering: 'lambda_theta' must be 0 (free polar angle, eq. 3.19), got 0.5");
  q.lambda << 0, 0, 0, 0, -1;
  EXPECT_EQ(
      primer::test::input_error_message([&] { steering_state(q, c, steering_form::regular); }),
      "thrust steering: 'Lambda' must be > 0 (psi undefined), got 0");
}

}  // namespace
