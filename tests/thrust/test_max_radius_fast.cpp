// The hand-written pieces of the maximum-radius fast path (src/thrust/max_radius.cpp) against the
// engine's automatic differentiation: max_radius_huv_model's costate hooks (adjoint_drift,
// state_cost_gradient) against the AD of H, and full_thrust_flow's z' and dz'/dz against the
// extremal flow of models that have no hand-written derivatives at all (every costate equation by
// AD, the Jacobian by nested AD). Then the fast path's solution against the general path's.
#include <gtest/gtest.h>

#include <random>

#include "primer/pmp/extremal.hpp"
#include "primer/thrust/huv.hpp"
#include "primer/thrust/max_radius.hpp"
#include "random_points.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using vec10 = Eigen::Matrix<double, 10, 1>;
using mat10 = Eigen::Matrix<double, 10, 10>;

// A model's dynamics and running cost without its hand-written derivatives: the engine then forms
// the costate equations by AD of H.
template <class Base>
struct ad_only {
  static constexpr int state_dim = 5;
  static constexpr int control_dim = 2;
  Base base;
  template <class S>
  Eigen::Matrix<S, 5, 1> drift(const S& t, const Eigen::Matrix<S, 5, 1>& x) const {
    return base.drift(t, x);
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> input(const S& t, const Eigen::Matrix<S, 5, 1>& x) const {
    return base.input(t, x);
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> norm_input(const S& t, const Eigen::Matrix<S, 5, 1>& x) const {
    return base.norm_input(t, x);
  }
  template <class S>
  S state_cost(const S& t, const Eigen::Matrix<S, 5, 1>& x) const {
    return base.state_cost(t, x);
  }
};

// A random point of the formulation, with lambda_mu >= 0 (so that Hbar_1 > 0: full thrust).
vec10 random_z(formulation f, std::mt19937_64& rng) {
  polar_point p = primer::test::random_polar_point(rng);
  p.lambda(polar::mu) = std::abs(p.lambda(polar::mu));
  if (f == formulation::polar) return primer::test::stack(p.x, p.lambda);
  const huv_point q = to_huv(p);
  return primer::test::stack(q.x, q.lambda);
}

TEST(MaxRadiusFast, HuvCostateHooksAreTheDerivativesOfTheHamiltonian) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  max_radius_huv_model model;
  model.c = 1.8758;
  model.weight = 0.7;
  const pmp::extremal_system<max_radius_huv_model, pmp::ball_set<2>> sys(
      model, {pmp::scalar_law(0.0, 0.1405, 0.0, 0.0)}, 0.0);
  for (int k = 0; k < primer::test::trials(200, 20); ++k) {
    const vec10 z = random_z(formulation::huv, rng);
    const vec5 x = z.head<5>(), p = z.tail<5>();
    const Eigen::Vector2d u(0.1 * U(rng), 0.1 * U(rng));
    const double mag = u.norm();
    // hamiltonian_gradient_ad differentiates p . f - L0 (the running cost included).
    const vec5 by_ad = sys.hamiltonian_gradient_ad(0.0, x, p, u, mag);
    const vec5 by_hand = model.adjoint_drift(0.0, x, p, u, mag) - model.state_cost_gradient(0.0, x);
    for (int i = 0; i < 5; ++i)
      EXPECT_TRUE(near(by_hand(i), by_ad(i), 1e-13, 1e-14)) << "component " << i;
  }
}

template <class Model>
void check_full_thrust_flow(formulation f, const Model& model, const rocket& eng) {
  const ad_only<Model> plain{model};
  const pmp::extremal_system<ad_only<Model>, pmp::ball_set<2>> sys(
      plain, {pmp::scalar_law(0.0, eng.a, 0.0, 0.0)}, 0.0);
  std::mt19937_64 rng(13);
  using ad = Eigen::AutoDiffScalar<vec10>;
  for (int k = 0; k < primer::test::trials(100, 20); ++k) {
    const vec10 z = random_z(f, rng);
    const int mode = sys.mode_at(0.0, z);
    double mag = 0.0;
    sys.control(mode, 0.0, z, &mag);
    ASSERT_EQ(mag, eng.a);  // the full-thrust piece
    vec10 dz;
    mat10 J;
    full_thrust_flow(f, eng, model.weight, z, dz, &J);
    const vec10 dz_engine = sys.rhs(mode, 0.0, z);
    Eigen::Matrix<ad, 10, 1> za;
    for (int i = 0; i < 10; ++i) za(i) = ad(z(i), 10, i);
    const Eigen::Matrix<ad, 10, 1> fa = sys.rhs(mode, ad(0.0), za);
    for (int i = 0; i < 10; ++i) {
      EXPECT_TRUE(near(dz(i), dz_engine(i), 1e-13, 1e-14)) << "z' component " << i;
      for (int j = 0; j < 10; ++j)
        EXPECT_TRUE(near(J(i, j), fa(i).derivatives()(j), 1e-12, 1e-13))
            << "dz'_" << i << "/dz_" << j;
    }
  }
}

TEST(MaxRadiusFast, FullThrustFlowAndJacobianAgainstTheEnginesAD) {
  const rocket eng{0.1405, 1.8758};
  max_radius_model polar_m;
  polar_m.c = eng.c;
  polar_m.weight = 0.7;
  check_full_thrust_flow(formulation::polar, polar_m, eng);
  max_radius_huv_model huv_m;
  huv_m.c = eng.c;
  huv_m.weight = 0.7;
  check_full_thrust_flow(formulation::huv, huv_m, eng);
}

// The fast path and the general path (homotopy start, engine propagation with guards, Powell's
// method) reach the same extremal, in both formulations.
TEST(MaxRadiusFast, SameExtremalAsTheGeneralPath) {
  for (const formulation f : {formulation::polar, formulation::huv}) {
    max_radius_problem p;
    p.formulation = f;
    const auto fast = solve_max_radius(p);
    const auto general = solve_max_radius(p, {.fast_path = false});
    ASSERT_EQ(fast.summary.status, solve::status::optimal) << fast.summary.reason;
    ASSERT_EQ(general.summary.status, solve::status::optimal) << general.summary.reason;
    ASSERT_FALSE(fast.stages.empty());
    EXPECT_EQ(fast.stages.front().rfind("full-thrust Newton", 0), 0u) << fast.stages.front();
    EXPECT_EQ(general.stages.front().rfind("small-thrust start", 0), 0u) << general.stages.front();
    EXPECT_LE(fast.summary.residual_norm, 1e-10);
    EXPECT_TRUE(near(fast.final_radius, general.final_radius, 1e-11));
    EXPECT_LE((fast.costate0 - general.costate0).norm(), 1e-9 * general.costate0.norm());
    EXPECT_LE(std::abs(fast.hamiltonian - general.hamiltonian), 1e-9);
    // A minimum over each propagation's own sample points (8 per step; the step sequences differ):
    // measured 2e-6 apart.
    EXPECT_TRUE(near(fast.min_switching, general.min_switching, 1e-4));
  }
}

// The fast path's min Hbar_1 (exact at the step points and midpoints, a Hermite model of z between
// with Brent's minimiser at each local minimum, less the model's error measured at the midpoint)
// against a dense sampling of the same extremal: 4001 points of its dense output, Hbar_1 of
// eq. (3.5) evaluated afresh. It is a lower estimate: not above the dense minimum, and below it
// by no more than the Hermite error (measured 1e-6 to 2e-6 at t_f = 3.32 and 1, where the
// minimum is sharp: the primer nearly vanishes; 8 samples per step miss it by 2e-6).
TEST(MaxRadiusFast, MinimumSwitchingFunctionIsALowerEstimateOfADenseSampling) {
  for (const formulation f : {formulation::polar, formulation::huv}) {
    for (const double tf : {3.32, 1.0}) {
      max_radius_problem p;
      p.formulation = f;
      p.tf = tf;
      const auto s = solve_max_radius(p);
      ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
      ASSERT_EQ(s.stages.front().rfind("full-thrust Newton", 0), 0u) << s.stages.front();
      double dense = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 4000; ++k) {
        const Eigen::Matrix<double, 10, 1> z = s.extremal.flow.state(tf * k / 4000.0);
        const vec5 x = z.head<5>(), l = z.tail<5>();
        dense = std::min(dense, f == formulation::polar ? polar_h1_max(x, l, p.engine.c)
                                                        : huv_h1_max(x, l, p.engine.c));
      }
      EXPECT_LE(s.min_switching, dense + 1e-12) << "tf " << tf;
      EXPECT_GE(s.min_switching, dense - 1e-5) << "tf " << tf;
      EXPECT_GT(s.min_switching, 0.0);
    }
  }
}

}  // namespace
