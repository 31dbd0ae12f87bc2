// The polar model in the PMP engine against the seed's equations written out by hand: the state
// equations (3.7) with the steering (3.4), the adjoint equations printed at the end of section 3
// and the mass multiplier's equation derived from (3.1)-(3.3), the switching function (3.5) and the
// Hamiltonian (3.1). The engine's costate comes from the model's hand-written adjoint_drift; that
// and the engine's automatic differentiation of H are also checked against each other.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "primer/pmp/extremal.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/polar.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using vec5 = Eigen::Matrix<double, 5, 1>;
using vec10 = Eigen::Matrix<double, 10, 1>;

struct case_point {
  vec5 x, l;
};

case_point random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1), R(0.5, 3), M(1, 2);
  case_point c;
  c.x << R(rng), U(rng), 0.5 * U(rng), 0.5 + 0.5 * U(rng), M(rng);
  for (int i = 0; i < 5; ++i) c.l(i) = U(rng);
  c.l(4) *= 3;  // both throttle pieces well represented
  return c;
}

TEST(Polar, EngineRightHandSideIsEquations37And38) {
  const double a = 0.1405, c = 1.8758;
  polar_model model;
  model.c = c;
  const pmp::extremal_system<polar_model, pmp::ball_set<2>> sys(
      model, {pmp::scalar_law(0.0, a, 0.0, 0.0)}, 0.0);
  std::mt19937_64 rng(31);
  int on = 0, off = 0;
  const int trials = primer::test::trials(1000, 100);
  for (int k = 0; k < trials; ++k) {
    const case_point p = random_point(rng);
    vec10 z;
    z << p.x, p.l;
    const int mode = sys.mode_at(0.0, z);
    const vec10 dz = sys.rhs(mode, 0.0, z);
    const double r = p.x(0), ur = p.x(2), ut = p.x(3), mu = p.x(4);
    const double lr = p.l(0), lt = p.l(1), lur = p.l(2), lut = p.l(3), lmu = p.l(4);
    const double lam = std::hypot(lur, lut);  // (3.4)
    const double sin_psi = lur / lam, cos_psi = lut / lam;
    const double hbar1 = lam + mu * lmu / c;  // (3.5)
    const double xi = hbar1 > 0 ? 1.0 : 0.0;  // (3.6)
    (xi > 0 ? on : off)++;
    vec10 expected;
    expected << ur, ut / r, ut * ut / r - 1 / (r * r) + a * xi * mu * sin_psi,
        -ur * ut / r + a * xi * mu * cos_psi, a * xi * mu * mu / c,
        // Section 3, after (3.28): the adjoint equations as printed, plus the thrust terms of H.
        lt * ut / (r * r) + lur * (ut * ut / (r * r) - 2 / (r * r * r)) - lut * ur * ut / (r * r),
        0.0, -lr + lut * ut / r, -lt / r - 2 * lur * ut / r + lut * ur / r,
        -a * xi * (lam + 2 * mu * lmu / c);
    for (int i = 0; i < 10; ++i)
      EXPECT_TRUE(near(dz(i), expected(i), 1e-13, 1e-14)) << "component " << i;
    // Switching function mu Hbar_1 (3.5) and H = H0 + a xi mu Hbar_1 (3.1).
    EXPECT_TRUE(near(sys.switching(0.0, z)(0), mu * hbar1, 1e-14, 1e-15));
    EXPECT_TRUE(near(sys.hamiltonian(mode, 0.0, z),
                     polar_h0<double>(p.x, p.l) + a * xi * mu * hbar1, 1e-13, 1e-14));
    EXPECT_TRUE(near(polar_h1_max<double>(p.x, p.l, c), hbar1, 1e-15, 1e-15));
  }
  EXPECT_GT(on, trials / 5);
  EXPECT_GT(off, trials / 5);
}

// The hand-written d(p . f)/dx (polar_model::adjoint_drift) and dL0/dx (max_radius_model) against
// forward AD of H with u held fixed.
// max_radius_model's running cost without its hand-written gradient.
struct no_gradient : polar_model {
  double weight = 0.7;
  template <class S>
  S state_cost(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    return -weight * x(polar::u_r);
  }
};

template <class Model>
void check_against_ad(const Model& model, std::mt19937_64& rng) {
  const pmp::extremal_system<Model, pmp::ball_set<2>> sys(model, {pmp::scalar_law(0.0, 0.1405, 0.0, 0.0)},
                                                          0.0);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < primer::test::trials(200, 20); ++k) {
    const case_point p = random_point(rng);
    const Eigen::Vector2d u(0.1 * U(rng), 0.1 * U(rng));
    const double mag = u.norm();
    const vec5 by_hand = model.adjoint_drift(0.0, p.x, p.l, u, mag);
    vec5 by_ad = sys.hamiltonian_gradient_ad(0.0, p.x, p.l, u, mag);
    if constexpr (requires { model.state_cost_gradient(0.0, p.x); })
      by_ad += sys.state_cost_gradient(0.0, p.x);  // hamiltonian_gradient_ad subtracts dL0/dx
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(near(by_hand(i), by_ad(i), 1e-13, 1e-14)) << "component " << i;
  }
}

TEST(Polar, AdjointDriftIsTheDerivativeOfTheHamiltonian) {
  std::mt19937_64 rng(7);
  polar_model polar;
  polar.c = 1.8758;
  check_against_ad(polar, rng);
  max_radius_model mr;
  mr.weight = 0.7;
  check_against_ad(mr, rng);
  // dL0/dx by hand against the engine's AD of state_cost.
  const pmp::extremal_system<no_gradient, pmp::ball_set<2>> plain({}, {pmp::scalar_law(0.0, 0.1, 0.0, 0.0)}, 0.0);
  const vec5 x = random_point(rng).x;
  const vec5 g = plain.state_cost_gradient(0.0, x), h = mr.state_cost_gradient(0.0, x);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g(i), h(i));
}

// Section 3, last paragraph: with the primer vector zero, (lambda_r, lambda_theta, lambda_u_r,
// lambda_u_theta) = 0 is invariant and mu^2 lambda_mu is constant (checked on the engine's flow).
TEST(Polar, ZeroPrimerStaysZeroAndMuSquaredLambdaMuIsConstant) {
  polar_model model;
  model.c = 2.0;
  const pmp::extremal_system<polar_model, pmp::ball_set<2>> sys(
      model, {pmp::scalar_law(0.0, 0.1, 0.0, 0.0)}, 0.0);
  vec10 z;
  z << 1.2, 0.0, 0.1, 0.9, 1.3, 0, 0, 0, 0, -0.7;
  const vec10 dz = sys.rhs(0, 0.0, z);
  EXPECT_EQ(dz.segment<4>(5).norm(), 0.0);
  // d(mu^2 lambda_mu)/dt = 2 mu mu' lambda_mu + mu^2 lambda_mu' = 0 for either throttle piece.
  for (const int mode : {0, 1}) {
    const vec10 d = sys.rhs(mode, 0.0, z);
    EXPECT_TRUE(near(2 * z(4) * d(4) * z(9) + z(4) * z(4) * d(9), 0.0, 0, 1e-15));
  }
}

TEST(Polar, RocketValidation) {
  rocket r;
  r.a = 0;
  EXPECT_EQ(primer::test::input_error_message([&] { r.validate(); }),
            "limited_thrust: 'a' must be > 0, got 0");
  r = {};
  r.c = -2;
  EXPECT_EQ(primer::test::input_error_message([&] { r.validate(); }),
            "limited_thrust: 'c' must be > 0, got -2");
  r = {};
  r.a = std::nan("");
  EXPECT_EQ(primer::test::input_error_message([&] { r.validate(); }),
            "limited_thrust: 'a' must be a finite number, got nan");
}

}  // namespace
