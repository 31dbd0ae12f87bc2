// Bryson and Ho's maximum-radius transfer by the indirect engine, against the published r(t_f)
// and against an independent computation: feasible perturbations of the optimal steering
// (terminal conditions restored by Newton on two extra steering modes, no costate used) reduce
// r(t_f), and quadratically in the perturbation's size (a first-order decrease would mean the
// steering is not stationary).
#include <gtest/gtest.h>

#include <boost/math/interpolators/cardinal_quintic_b_spline.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "primer/ode/integrator.hpp"
#include "primer/solve/nonlinear.hpp"
#include "primer/thrust/max_radius.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using vec5 = Eigen::Matrix<double, 5, 1>;
constexpr double pi = std::numbers::pi;

const max_radius_solution& bryson_ho() {
  static const max_radius_solution s = solve_max_radius({});
  return s;
}

TEST(MaxRadius, BrysonHoPublishedFinalRadius) {
  const auto& s = bryson_ho();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  // Bryson & Ho (1975) print r(t_f) = 1.525278 (6 decimals): agreement to the printed digits.
  EXPECT_TRUE(near(s.final_radius, 1.525278, 0.0, 5e-7)) << s.final_radius;
  // Mass after 3.32 time units at 0.0749 per unit: 1 - 0.0749 * 3.32 (always on).
  EXPECT_TRUE(near(s.final_mass, 1 - 0.0749 * 3.32, 1e-12));
}

// The homotopy path (taken when the direct bang-bang shot fails) reaches the same extremal.
TEST(MaxRadius, HomotopyPathGivesTheSameExtremal) {
  const auto& direct = bryson_ho();
  const auto s = solve_max_radius({}, {.direct_start = false, .fast_path = false});
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  EXPECT_GT(s.summary.continuation_steps, 0);
  EXPECT_LE(s.summary.residual_norm, 1e-10);
  EXPECT_TRUE(near(s.final_radius, direct.final_radius, 1e-11));
  EXPECT_LE((s.costate0 - direct.costate0).norm(), 1e-9 * direct.costate0.norm());
}

// The automatic start beyond Bryson and Ho's data: short and long transfers, weak and strong
// thrust (t_f = 8 needs the start at eps = 100; with Bryson and Ho's mass rate it ends
// not_converged in the final bang-bang shot, 0.40 of the mass left, so half the rate here). Each
// solution carries its PMP evidence; the final mass is 1 - (a / c) t_f exactly (always on).
TEST(MaxRadius, AutomaticStartOverDurationsAndThrusts) {
  struct one {
    double tf, a, rate;
  };
  for (const one k : {one{0.5, 0.01, 0.0749}, one{2.0, 0.5, 0.0749}, one{5.0, 0.1405, 0.0749},
                      one{8.0, 0.1405, 0.03745}}) {
    max_radius_problem p;
    p.tf = k.tf;
    p.engine.a = k.a;
    p.engine.c = k.a / k.rate;
    const auto s = solve_max_radius(p);
    ASSERT_EQ(s.summary.status, solve::status::optimal)
        << "t_f " << k.tf << " a " << k.a << ": " << s.summary.reason;
    EXPECT_LE(s.summary.residual_norm, 1e-10);
    EXPECT_EQ(s.summary.max_condition_violation, 0.0);
    EXPECT_GT(s.min_switching, 0.0);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-9 * (1 + std::abs(s.hamiltonian)));
    EXPECT_TRUE(near(s.final_mass, 1 - k.rate * k.tf, 1e-12));
    EXPECT_GT(s.final_radius, 1.0);
  }
}

TEST(MaxRadius, QualityEvidence) {
  const auto& s = bryson_ho();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  EXPECT_LE(s.summary.residual_norm, 1e-10);
  EXPECT_LE(s.summary.hamiltonian_drift, 1e-10 * (1 + std::abs(s.hamiltonian)));
  EXPECT_EQ(s.summary.max_condition_violation, 0.0);
  EXPECT_GT(s.min_switching, 0.0);  // Hbar_1 > 0: full thrust is the maximiser throughout (3.6)
  EXPECT_TRUE(s.extremal.switches.empty());
  // Terminal state: on a circular orbit.
  const auto& xf = s.extremal.flow.x;
  EXPECT_TRUE(near(xf(polar::u_r), 0.0, 0, 1e-11));
  EXPECT_TRUE(near(xf(polar::u_theta), 1 / std::sqrt(xf(polar::r)), 1e-11));
  // Transversality in the seed's Mayer form (lambda = p + e_r): lambda_theta = 0 (3.19),
  // lambda_mu(b) = 0, lambda_r(b) = 1 + lambda_u_theta(b) / (2 r^{3/2}).
  const vec5 pf = s.extremal.flow.x.tail<5>();
  EXPECT_TRUE(near(pf(polar::theta), 0.0, 0, 1e-11));
  EXPECT_TRUE(near(pf(polar::mu), 0.0, 0, 1e-11));
  EXPECT_TRUE(
      near(pf(polar::r) + 1, 1 + pf(polar::u_theta) / (2 * std::pow(xf(polar::r), 1.5)), 1e-11));
  // Brute-force maximum condition over the thrust direction: H1(psi) of eq. (3.3) on a grid of 720
  // angles never exceeds its value at the primer direction (3.4), at 200 instants.
  for (int k = 0; k <= 200; ++k) {
    const double t = s.extremal.tf * k / 200;
    const Eigen::Matrix<double, 10, 1> z = s.extremal.flow.state(t);
    const double lur = z(5 + polar::u_r), lut = z(5 + polar::u_theta);
    const double psi = std::atan2(lur, lut);
    const double best = lur * std::sin(psi) + lut * std::cos(psi);
    for (int j = 0; j < 720; ++j) {
      const double a = 2 * pi * j / 720;
      EXPECT_LE(lur * std::sin(a) + lut * std::cos(a), best + 1e-15 * (1 + std::abs(best)));
    }
  }
}

// Forward propagation of the state alone under a steering law psi(t) (no costate): RKF78, 1e-13.
template <class Steering>
vec5 fly(const Steering& psi, const max_radius_problem& p) {
  const double a = p.engine.a, c = p.engine.c;
  auto rhs = [&](double t, const vec5& x, vec5& dx) {
    const double r = x(0), ur = x(2), ut = x(3), mu = x(4), ps = psi(t);
    dx << ur, ut / r, ut * ut / r - 1 / (r * r) + a * mu * std::sin(ps),
        -ur * ut / r + a * mu * std::cos(ps), a * mu * mu / c;
  };
  vec5 x0;
  x0 << p.r0, 0, 0, 1 / std::sqrt(p.r0), 1;
  ode::options o;
  o.rtol = o.atol = 1e-13;
  return ode::integrate<5>(rhs, 0.0, x0, p.tf, o).x;
}

TEST(MaxRadius, FeasiblePerturbationsOfTheSteeringLowerTheFinalRadius) {
  const auto& s = bryson_ho();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  const max_radius_problem prob;
  // psi*(t) = atan2(lambda_u_r, lambda_u_theta) sampled on 801 points, quintic B-spline (its error,
  // ~1e-12, enters r(t_f) only at second order). psi is continuous: unwrap the samples.
  constexpr int samples = 801;
  const double h = prob.tf / (samples - 1);
  std::vector<double> psi(samples);
  for (int k = 0; k < samples; ++k) {
    const auto z = s.extremal.flow.state(k * h);
    psi[k] = std::atan2(z(5 + polar::u_r), z(5 + polar::u_theta));
    if (k > 0) psi[k] += 2 * pi * std::round((psi[k - 1] - psi[k]) / (2 * pi));
  }
  const boost::math::interpolators::cardinal_quintic_b_spline<double> spline(psi.data(), psi.size(),
                                                                             0.0, h);
  // The state-only propagation under the extremal's steering (from its dense output) reproduces the
  // engine's r(t_f); the spline (end conditions estimated) is within 1e-9 of it, and the
  // perturbations below are compared with the spline's own r_star.
  const double r_dense = fly(
      [&](double t) {
        const auto z = s.extremal.flow.state(t);
        return std::atan2(z(5 + polar::u_r), z(5 + polar::u_theta));
      },
      prob)(0);
  // (measured: 5e-10 at 1e-12, 6e-11 at 1e-13, 2e-11 at 1e-14: the propagation's own error)
  EXPECT_TRUE(near(r_dense, s.final_radius, 2e-10));
  const double r_star = fly([&](double t) { return spline(t); }, prob)(0);
  EXPECT_TRUE(near(r_star, s.final_radius, 1e-9));

  // Perturbation modes: psi* + d sum_k c_k sin(k pi t / tf) (k = 1..4), restored by b_1 + b_2 t /
  // tf.
  auto steering = [&](const Eigen::Vector4d& c, double d, const Eigen::Vector2d& b) {
    return [&spline, &prob, c, d, b](double t) {
      double v = spline(t) + b(0) + b(1) * t / prob.tf;
      for (int k = 0; k < 4; ++k) v += d * c(k) * std::sin((k + 1) * pi * t / prob.tf);
      return v;
    };
  };
  auto restored_radius = [&](const Eigen::Vector4d& c, double d) {
    auto F = [&](const Eigen::VectorXd& b, Eigen::VectorXd& res, Eigen::MatrixXd* J) {
      auto g = [&](const Eigen::Vector2d& bb) {
        const vec5 x = fly(steering(c, d, bb), prob);
        return Eigen::Vector2d(x(2), x(3) - 1 / std::sqrt(x(0)));
      };
      const Eigen::Vector2d b2 = b;
      res = g(b2);
      if (J) {
        J->resize(2, 2);
        for (int j = 0; j < 2; ++j) {
          Eigen::Vector2d bp = b2;
          bp(j) += 1e-6;
          J->col(j) = (g(bp) - res) / 1e-6;
        }
      }
      return true;
    };
    solve::nonlinear_options o;
    o.tolerance = 1e-10;  // restored to far below the losses (>= 1e-6) compared
    const auto r = solve::solve_nonlinear(F, Eigen::VectorXd::Zero(2), o);
    EXPECT_EQ(r.status, solve::nonlinear_status::converged);
    return fly(steering(c, d, r.y), prob)(0);
  };
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 1);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::Vector4d c;
    for (int k = 0; k < 4; ++k) c(k) = N(rng);
    c.normalize();
    const double big = r_star - restored_radius(c, 2e-2);
    const double small = r_star - restored_radius(c, 1e-2);
    EXPECT_GT(big, 0.0);
    EXPECT_GT(small, 0.0);
    // Quadratic decrease: halving d divides the loss by 4 (measured 3.998-4.004 for these three
    // directions; 3.8..4.2 allows the cubic term, a first-order loss would give 2).
    EXPECT_GT(big / small, 3.8);
    EXPECT_LT(big / small, 4.2);
  }
}

TEST(MaxRadius, BadInputNamesTheField) {
  max_radius_problem p;
  p.engine.a = -1;
  EXPECT_EQ(primer::test::input_error_message([&] { solve_max_radius(p); }),
            "limited_thrust: 'a' must be > 0, got -1");
  p = {};
  p.engine.c = std::nan("");
  EXPECT_EQ(primer::test::input_error_message([&] { solve_max_radius(p); }),
            "limited_thrust: 'c' must be a finite number, got nan");
  p = {};
  p.tf = 0;
  EXPECT_EQ(primer::test::input_error_message([&] { solve_max_radius(p); }),
            "limited_thrust: 'tf' must be > 0, got 0");
}

}  // namespace
