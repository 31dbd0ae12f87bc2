// solve/arcs.hpp with a constant drift (x' = A x + B u + d): variations and costates must be
// carried by exp(A t) alone. Regression for the first version, which propagated them with
// flow(t, v, 0) and so added the drift to the Jacobian columns and to the switching functions.
#include "primer/solve/arcs.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/tolerance.hpp"

namespace {

using primer::test::near;
using vec2 = Eigen::Vector2d;
using vec1 = Eigen::Matrix<double, 1, 1>;

// x1' = x2, x2' = u + d, |u| <= 1: a double integrator pushed by a constant disturbance d.
// No propagate(): linear_flow must take the affine difference itself.
struct pushed_double_integrator {
  static constexpr int n = 2;
  static constexpr int m = 1;
  double d = 0.3;
  vec2 flow(double t, const vec2& x, const vec1& u) const {
    const double a = u(0) + d;
    return {x(0) + x(1) * t + 0.5 * a * t * t, x(1) + a * t};
  }
  vec2 rate(const vec2& x, const vec1& u) const { return {x(1), u(0) + d}; }
  Eigen::Matrix<double, 2, 1> input() const { return {0.0, 1.0}; }
};

TEST(Arcs, LinearFlowOfAnAffineModelIsTheHomogeneousPart) {
  const pushed_double_integrator model;
  const vec2 v(0.7, -0.2);
  const vec2 got = primer::solve::linear_flow(model, -1.5, v);
  EXPECT_TRUE(near(got(0), 0.7 + 0.2 * 1.5, 1e-15));
  EXPECT_TRUE(near(got(1), -0.2, 1e-15));
}

// From (X, 0), X > 0: u = -1 for t1 then +1 for t2, with (derived by hand, a+- = d +- 1)
// t1 = sqrt(X (1 + d) / (1 - d)), t2 = t1 (1 - d) / (1 + d); the costate of H = p.f - 1 = 0 with
// sigma = p2 - p1 t vanishing at t1 is p2(0) = -1 / (1 - d), p1 = p2(0) / t1.
TEST(Arcs, DriftDoesNotEnterTheJacobianNorTheCertificate) {
  for (double d : {0.0, 0.3, -0.45}) {
    const pushed_double_integrator model{d};
    const double X = 0.8;
    const double t1 = std::sqrt(X * (1 + d) / (1 - d)), t2 = t1 * (1 - d) / (1 + d);
    const std::vector<vec1> u = {vec1(-1.0), vec1(1.0)};
    const auto r = primer::solve::solve_durations(model, vec2(X, 0.0), u, {0.8 * t1, 1.3 * t2});
    ASSERT_TRUE(r.converged) << d;
    // Newton with the right Jacobian: quadratic convergence from 20-30 % off.
    EXPECT_LE(r.iterations, 7) << d;
    EXPECT_TRUE(near(r.durations[0], t1, 1e-12)) << d;
    EXPECT_TRUE(near(r.durations[1], t2, 1e-12)) << d;
    const std::array<primer::pmp::scalar_law, 1> laws = {primer::pmp::scalar_law(-1, 1, 0, 0)};
    const auto c = primer::solve::certify_arcs(model, vec2(X, 0.0), u, r.durations, laws, 1.0, true);
    ASSERT_TRUE(c.determined);
    const double p2 = -1.0 / (1.0 - d), p1 = p2 / t1;
    EXPECT_TRUE(near(c.p0(0), p1, 1e-12)) << d;
    EXPECT_TRUE(near(c.p0(1), p2, 1e-12)) << d;
    EXPECT_LE(c.hamiltonian_drift, 1e-12) << d;
    EXPECT_LE(c.max_condition_violation, 1e-12) << d;
  }
}

}  // namespace
