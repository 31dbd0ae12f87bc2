#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "primer/orbit/propagate.hpp"
// GCC 12 warns that odeint's steppers copy their own not-yet-used scratch states; not our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#pragma GCC diagnostic pop
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "primer/error.hpp"
#include "primer/orbit/elements.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer::orbit;
using primer::test::eps;
using primer::test::near;
namespace odeint = boost::numeric::odeint;
constexpr double pi = std::numbers::pi;

std::string scientific(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

double relative_error(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) {
  return (actual - expected).norm() / expected.norm();
}

// Integrates y' = two_body_rhs(y) with Runge-Kutta-Fehlberg 7(8) under step control (absolute and
// relative tolerance 1e-14) and returns the largest relative position error of the analytic
// propagator at the given times.
template <int D, class State>
double worst_against_odeint(const State& start, double mu, const std::vector<double>& times) {
  using vector = Eigen::Matrix<double, 2 * D, 1>;
  using stepper =
      odeint::runge_kutta_fehlberg78<vector, double, vector, double, odeint::vector_space_algebra>;
  vector y;
  y << start.r, start.v;
  double worst = 0;
  odeint::integrate_times(
      odeint::make_controlled(1e-14, 1e-14, stepper()),
      [mu](const vector& x, vector& dxdt, double) { dxdt = two_body_rhs<double, D>(x, mu); }, y,
      times.begin(), times.end(), 1e-3 * times.back() / static_cast<double>(times.size()),
      [&](const vector& x, double t) {
        const State analytic = propagate(start, t, mu);
        worst = std::max(worst, relative_error(analytic.r, x.template head<D>()));
      });
  return worst;
}

std::vector<double> quarter_periods(double period, int revolutions) {
  std::vector<double> times;
  for (int k = 0; k <= 4 * revolutions; ++k) times.push_back(k * period / 4);
  return times;
}

TEST(Propagate, MatchesNumericalIntegrationOverTenRevolutions) {
  // 1e-9 leaves room for the integrator's own error, which accumulates over the ~10^4 steps.
  const double mu = 1.5, a = 2;
  const auto times = quarter_periods(period(a, mu), 10);
  for (const double e : {0.0, 0.1, 0.7, 0.95}) {
    const state2 start = to_state(elements2{a, e, 0.5, 1.0}, mu);
    const double worst = worst_against_odeint<2>(start, mu, times);
    EXPECT_LE(worst, 1e-9) << "e = " << e;
    RecordProperty("worst_planar_e" + scientific(e), scientific(worst));
  }
  const state3 inclined = to_state(elements3{a, 0.3, 1.1, 0.4, 2.0, 3.0}, mu);
  const double worst = worst_against_odeint<3>(inclined, mu, times);
  EXPECT_LE(worst, 1e-9);
  RecordProperty("worst_inclined", scientific(worst));
}

// Random elliptic states, e up to 0.99, a quarter of them near-circular and a quarter equatorial.
state3 sample_state(std::mt19937_64& rng, double mu, int trial) {
  std::uniform_real_distribution<double> unit(0, 1);
  elements3 el{std::pow(10.0, -1 + 2 * unit(rng)),
               0.99 * unit(rng),
               pi * unit(rng),
               2 * pi * unit(rng),
               2 * pi * unit(rng),
               2 * pi * unit(rng)};
  if (trial % 4 == 1) el.e = std::pow(10.0, -16 + 10 * unit(rng));
  if (trial % 4 == 2) el.i = unit(rng) < 0.5 ? 0 : pi;
  return to_state(el, mu);
}

TEST(Propagate, ConservesEnergyAndAngularMomentum) {
  // f g' - f' g = 1 makes r x v invariant and the f and g of any dE keep the energy, so errors
  // in dE do not enter: the invariants hold to the rounding of the new state, magnified for the
  // energy by its cancellation near periapsis (a factor up to 2 / (1 - e)).
  std::mt19937_64 rng(424242);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst_energy = 0, worst_h = 0;
  for (int trial = 0; trial < primer::test::trials(10000); ++trial) {
    const double mu = std::pow(10.0, -1 + 2 * unit(rng));
    const state3 start = sample_state(rng, mu, trial);
    const elements3 el = to_elements(start, mu);
    const double dt = (2 * unit(rng) - 1) * std::pow(10.0, 3 * unit(rng)) * period(el.a, mu);
    const state3 end = propagate(start, dt, mu);
    const double energy_error =
        std::abs(specific_energy(end, mu) / specific_energy(start, mu) - 1) * (1 - el.e);
    const double h_error = relative_error(angular_momentum(end), angular_momentum(start));
    EXPECT_LE(energy_error, 32 * eps) << "trial " << trial;
    EXPECT_LE(h_error, 16 * eps / (1 - el.e)) << "trial " << trial;
    worst_energy = std::max(worst_energy, energy_error / eps);
    worst_h = std::max(worst_h, h_error * (1 - el.e) / eps);
  }
  RecordProperty("worst_energy_error_over_eps", std::to_string(worst_energy));
  RecordProperty("worst_h_error_over_eps", std::to_string(worst_h));
}

TEST(Propagate, ForwardThenBackReturnsTheStart) {
  // dE is rounded to about eps |n dt| each way. Near periapsis a change in dE moves the state by
  // up to 1 / (1 - e) of its size and the f and g terms cancel by another 1 / (1 - e), hence
  // k eps (1 + |n dt|) / (1 - e)^2 (observed k = 14).
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < primer::test::trials(10000); ++trial) {
    const double mu = 1;
    const state3 start = sample_state(rng, mu, trial);
    const elements3 el = to_elements(start, mu);
    const double n_dt = (2 * unit(rng) - 1) * std::pow(10.0, -6 + 9 * unit(rng));
    const double dt = n_dt / mean_motion(el.a, mu);
    const state3 back = propagate(propagate(start, dt, mu), -dt, mu);
    const double tolerance = 64 * eps * (1 + std::abs(n_dt)) / std::pow(1 - el.e, 2);
    EXPECT_LE(relative_error(back.r, start.r), tolerance) << "trial " << trial;
    EXPECT_LE(relative_error(back.v, start.v), tolerance) << "trial " << trial;
  }
}

TEST(Propagate, CircularOrbitIsARotation) {
  // In the plane and retrograde-equatorial in space, where element-based propagation is singular.
  const double mu = 4, radius = 3, n = std::sqrt(mu / (radius * radius * radius));
  const state2 planar{{radius, 0}, {0, radius * n}};
  const state3 retrograde{{radius, 0, 0}, {0, -radius * n, 0}};
  for (const double dt : {1e-9, 0.7, -5.0, 1e4}) {
    const double angle = n * dt;
    const state2 p = propagate(planar, dt, mu);
    const double tolerance = 16 * eps * (1 + std::abs(angle));
    EXPECT_LE(relative_error(p.r, radius * Eigen::Vector2d(std::cos(angle), std::sin(angle))),
              tolerance);
    const state3 s = propagate(retrograde, dt, mu);
    EXPECT_LE(relative_error(s.r, radius * Eigen::Vector3d(std::cos(angle), -std::sin(angle), 0)),
              tolerance);
    EXPECT_EQ(s.r.z(), 0);
  }
}

TEST(Propagate, WholeRevolutionsAndDimensionsAgree) {
  const double mu = 1;
  const state3 start = to_state(elements3{1.3, 0.6, 0.8, 1.0, 2.0, 0.5}, mu);
  const double t = period(1.3, mu);
  for (const double revolutions : {1.0, 100.0, 1e5}) {
    const state3 far = propagate(start, revolutions * t + 0.3, mu);
    const state3 near_start = propagate(start, 0.3, mu);
    // The rounding of revolutions * t, magnified by the along-track shear d(r)/d(dt) ~ n a.
    EXPECT_LE(relative_error(far.r, near_start.r), 64 * eps * revolutions * 2 * pi);
  }
  const state2 planar{{0.7, -0.2}, {0.3, 1.1}};
  const state3 embedded{{0.7, -0.2, 0}, {0.3, 1.1, 0}};
  const state2 p = propagate(planar, 12.5, mu);
  const state3 s = propagate(embedded, 12.5, mu);
  EXPECT_LE(relative_error(s.r.head<2>(), p.r), 4 * eps);
  EXPECT_LE(relative_error(s.v.head<2>(), p.v), 4 * eps);
}

TEST(Propagate, TwoBodyRhsValueAndAutomaticDerivative) {
  const double mu = 2;
  Eigen::Matrix<double, 4, 1> y;
  y << 3, 4, -1, 0.5;
  Eigen::Matrix<double, 4, 1> expected;
  expected << -1, 0.5, -mu * 3 / 125, -mu * 4 / 125;
  EXPECT_LE((two_body_rhs<double, 2>(y, mu) - expected).norm(), 4 * eps);
  // Through an automatic-differentiation scalar: d(acceleration)/dr = -mu / r^3 (I - 3 u u^T).
  using dual = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  const Eigen::Vector3d r(0.3, -1.2, 0.5);
  Eigen::Matrix<dual, 6, 1> y3;
  for (int k = 0; k < 3; ++k) {
    y3[k] = dual(r[k], 3, k);
    y3[k + 3] = dual(0.1 * k, Eigen::Vector3d::Zero());
  }
  const Eigen::Matrix<dual, 6, 1> dy = two_body_rhs<dual, 3>(y3, mu);
  const Eigen::Vector3d u = r.normalized();
  const Eigen::Matrix3d jacobian =
      -mu / std::pow(r.norm(), 3) * (Eigen::Matrix3d::Identity() - 3 * u * u.transpose());
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE((dy[k + 3].derivatives() - jacobian.row(k).transpose()).norm(),
              16 * eps * jacobian.norm());
  }
}


TEST(Propagate, ErrorsNameTheFieldRangeAndValue) {
  const state2 escaping{{1, 0}, {0, 2}};
  EXPECT_EQ(primer::test::input_error_message([&] { propagate(escaping, 1.0, 1.0); }),
            "orbit::propagate: 'state' must be on an ellipse, specific energy v^2/2 - mu/r < 0, "
            "got 1");
  const state3 bound{{1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(primer::test::input_error_message([&] { propagate(bound, NAN, 1.0); }),
            "orbit::propagate: 'dt' must be a finite number, got nan");
  EXPECT_EQ(primer::test::input_error_message([&] { propagate(bound, 1.0, -3.0); }),
            "orbit::propagate: 'mu' must be > 0 and finite, got -3");
  const state3 bad{{1, 0, 0}, {0, INFINITY, 0}};
  EXPECT_EQ(primer::test::input_error_message([&] { propagate(bad, 1.0, 1.0); }),
            "orbit::propagate: 'state.v' must be finite, got [0, inf, 0]");
}

}  // namespace
