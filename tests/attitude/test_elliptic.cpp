// Jets attitude control on an elliptic orbit (seed section 1.7, eqs. 1.7 and 1.36): the
// time-varying linear problem solved exactly, against independent computations built here from
// linearise() (nonlinear.hpp) and orbit/kepler.hpp: the state-transition matrix integrated
// backwards for a GLPK direct transcription, the costate integrated forwards for the maximum
// condition, and the pitch's closed form through the true anomaly (int c dtau = nu(T) - nu(0)).
#include "primer/attitude/elliptic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include <unsupported/Eigen/AutoDiff>

#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/orbit/kepler.hpp"
#include "support/lp.hpp"
#include "support/tolerance.hpp"

namespace att = primer::attitude;
using primer::solve::status;
using primer::test::near;
using vec4 = Eigen::Vector4d;

namespace {

att::elliptic_plant plant_of(att::orbit_rate_model model, double e, double tau_p, double c = 0.1,
                             att::linearisation kind = att::linearisation::seed) {
  att::elliptic_plant p;
  p.body.orbit.model = model;
  p.body.orbit.c = c;
  p.body.orbit.eccentricity = e;
  p.body.orbit.perigee_time = tau_p;
  p.kind = kind;
  return p;
}

// The block of linearise() for the axes [first, first + n) and inputs [input, input + m).
template <int n, int m>
struct block_plant {
  att::rigid_body body;
  att::linearisation kind;
  int first, input;
  void at(double tau, Eigen::Matrix<double, n, n>& A, Eigen::Matrix<double, n, m>& B,
          Eigen::Matrix<double, n, 1>& f) const {
    const auto lp = att::linearise(body, tau, kind);
    A = lp.a.block(first, first, n, n);
    B = lp.b.block(first, input, n, m);
    f = lp.f0.segment(first, n);
  }
};

// Direct transcription on `cells` equal cells: Phi(T, s) integrated backwards from s = T with the
// cell integrals of Phi(T, s) B and of Phi(T, s) f0, then GLPK (tests/support/lp.hpp).
template <int n, int m>
std::optional<double> fuel_lp(const block_plant<n, m>& plant, const Eigen::Matrix<double, n, 1>& x0, double T,
                              int cells) {
  constexpr int N = n * n + n * m + n;
  using vec = Eigen::Matrix<double, N, 1>;
  auto rhs = [&](double s, const vec& y, vec& dy) {
    Eigen::Matrix<double, n, n> A;
    Eigen::Matrix<double, n, m> B;
    Eigen::Matrix<double, n, 1> f;
    plant.at(s, A, B, f);
    Eigen::Map<const Eigen::Matrix<double, n, n>> phi(y.data());
    Eigen::Map<Eigen::Matrix<double, n, n>> dphi(dy.data());
    Eigen::Map<Eigen::Matrix<double, n, m>> dI(dy.data() + n * n);
    Eigen::Map<Eigen::Matrix<double, n, 1>> dF(dy.data() + n * n + n * m);
    dphi = -phi * A;  // d/ds Phi(T, s)
    dI = -phi * B;    // d/ds int_s^T Phi(T, r) B dr
    dF = -phi * f;
  };
  primer::ode::options o;
  o.rtol = o.atol = 1e-13;
  vec y = vec::Zero();
  Eigen::Map<Eigen::Matrix<double, n, n>>(y.data()).setIdentity();
  const double h = T / cells;
  std::vector<Eigen::Matrix<double, n, m>> integral(cells + 1);
  integral[cells].setZero();
  for (int k = cells - 1; k >= 0; --k) {
    y = primer::ode::integrate<N>(rhs, (k + 1) * h, y, k * h, o).x;
    integral[k] = Eigen::Map<const Eigen::Matrix<double, n, m>>(y.data() + n * n);
  }
  const Eigen::Matrix<double, n, n> phi0 = Eigen::Map<const Eigen::Matrix<double, n, n>>(y.data());
  const Eigen::Matrix<double, n, 1> forced = Eigen::Map<const Eigen::Matrix<double, n, 1>>(y.data() + n * n + n * m);
  const Eigen::VectorXd free = phi0 * x0 + forced;
  return primer::test::min_fuel_lp(free, cells, h, [&](int k) {
    return Eigen::MatrixXd(integral[k] - integral[k + 1]);
  });
}

block_plant<4, 2> roll_yaw_block(const att::elliptic_plant& p) { return {p.body, p.kind, 0, 0}; }
block_plant<2, 1> pitch_block(const att::elliptic_plant& p) { return {p.body, p.kind, 4, 2}; }

// The maximum principle checked by an independent costate integration: p' = -A(tau)^T p from the
// solution's p0 along its arcs, the sign of B^T p against each control (bang-bang, time weight 1),
// and H(T) = p(T) . B u(T) - 1 at the origin. Returns the worst violation.
double time_optimal_violation(const att::elliptic_plant& plant, const att::roll_yaw_solution& s) {
  const auto blk = roll_yaw_block(plant);
  using vec = Eigen::Matrix<double, 4, 1>;
  auto rhs = [&](double t, const vec& p, vec& dp) {
    Eigen::Matrix4d A;
    Eigen::Matrix<double, 4, 2> B;
    vec f;
    blk.at(t, A, B, f);
    dp = -A.transpose() * p;
  };
  primer::ode::options o;
  o.rtol = o.atol = 1e-13;
  vec p = s.costate0;
  double t = 0.0, worst = 0.0;
  for (const auto& a : s.arcs) {
    const int samples = 16;
    for (int k = 1; k <= samples; ++k) {
      const double t1 = t + a.duration * k / samples;
      p = primer::ode::integrate<4>(rhs, t1 - a.duration / samples, p, t1, o).x;
      Eigen::Matrix4d A;
      Eigen::Matrix<double, 4, 2> B;
      vec f;
      blk.at(t1, A, B, f);
      const Eigen::Vector2d sigma = B.transpose() * p;
      // Inside the arc (not at its closing switch) the control must be sgn(sigma).
      if (k < samples)
        for (int i = 0; i < 2; ++i) worst = std::max(worst, std::max(0.0, -a.u(i) * sigma(i)));
      if (&a == &s.arcs.back() && k == samples) {
        worst = std::max(worst, std::abs(sigma.dot(a.u) - 1.0));
      }
    }
    t += a.duration;
  }
  return worst;
}

}  // namespace

TEST(TimeVaryingPlant, TemplatedRateEqualsOrbitMotionAndItsDerivatives) {
  using ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  using ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<ad, 1, 1>>;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ut(-40.0, 40.0);
  for (auto model : {att::orbit_rate_model::seed, att::orbit_rate_model::kepler}) {
    for (double e : {0.0, 0.1, 0.4}) {
      const auto p = plant_of(model, e, 3.0);
      for (int k = 0; k < 20; ++k) {
        const double tau = ut(rng);
        const auto ref = p.body.orbit.at(tau);
        const auto o = att::orbit_state_at(p.body.orbit, tau);
        EXPECT_TRUE(near(o.rate, ref.rate, 1e-14, 1e-16));
        EXPECT_TRUE(near(o.rate_derivative, ref.rate_derivative, 1e-12, 1e-16));
        EXPECT_TRUE(near(o.gravity, ref.gravity, 1e-14, 1e-16));
        // d c / d tau by AD equals the analytic c', and d c' / d tau by nested AD equals a central
        // difference of orbit_motion's c' (step 1e-4: error ~ 1e-8 c''').
        ad2 t2;
        t2.value() = ad(tau, 1, 0);
        t2.derivatives().resize(1);
        t2.derivatives()(0) = ad(1.0, 1, 0);
        t2.derivatives()(0).derivatives()(0) = 0.0;
        const auto oa = att::orbit_state_at(p.body.orbit, t2);
        EXPECT_TRUE(near(oa.rate.derivatives()(0).value(), ref.rate_derivative, 1e-12, 1e-16));
        const double dd = (p.body.orbit.at(tau + 1e-4).rate_derivative - p.body.orbit.at(tau - 1e-4).rate_derivative) / 2e-4;
        EXPECT_TRUE(near(oa.rate.derivatives()(0).derivatives()(0), dd, 1e-6, 1e-10));
        EXPECT_TRUE(near(oa.rate_derivative.value().value(), ref.rate_derivative, 1e-12, 1e-16));
      }
    }
  }
}

TEST(TimeVaryingPlant, ModelsAreTheBlocksOfLinearise) {
  using ad = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  for (auto kind : {att::linearisation::seed, att::linearisation::jacobian}) {
    auto p = plant_of(att::orbit_rate_model::kepler, 0.3, 1.0, 0.2, kind);
    p.body.inertia_b = 1.3;
    p.body.inertia_c = 0.8;
    p.body.gravity_gradient = true;
    for (double tau : {0.0, 2.5, 17.0}) {
      const auto lp = att::linearise(p.body, tau, kind);
      const att::elliptic_roll_yaw ry{p};
      Eigen::Matrix<ad, 4, 1> x;
      for (int i = 0; i < 4; ++i) x(i) = ad(0.0, 4, i);
      const auto f = ry.drift(ad(tau), x);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_TRUE(near(f(i).derivatives()(j), lp.a(i, j), 1e-14, 1e-15)) << i << j;
      const Eigen::Matrix<double, 4, 2> B = ry.input(0.0, vec4::Zero().eval());
      EXPECT_TRUE(B.isApprox(lp.b.block<4, 2>(0, 0)));
      const att::elliptic_pitch pt{p};
      const Eigen::Vector2d f0 = pt.drift(tau, Eigen::Vector2d::Zero().eval());
      EXPECT_TRUE(near(f0(1), lp.f0(5), 1e-13, 1e-16));
      const Eigen::Vector2d f1 = pt.drift(tau, Eigen::Vector2d(1.0, 0.0));
      EXPECT_TRUE(near(f1(1) - f0(1), lp.a(5, 4), 1e-13, 1e-16));
      EXPECT_TRUE(near(pt.input(0.0, Eigen::Vector2d::Zero().eval())(1), lp.b(5, 2), 1e-15));
    }
  }
}

TEST(EllipticRollYaw, CircularOrbitGivesTheConstantRateSolution) {
  const auto p = plant_of(att::orbit_rate_model::kepler, 0.0, 0.0);
  const vec4 x0(0.087, 0.0, 0.099, 0.0);  // Fig. 1.9
  const auto s = att::elliptic_roll_yaw_time_optimal(p, x0);
  ASSERT_EQ(s.exact.summary.status, status::optimal) << s.exact.summary.reason;
  EXPECT_TRUE(near(s.exact.settling_time, s.constant_rate.settling_time, 1e-10));
  EXPECT_EQ(s.exact.mode, s.constant_rate.mode);
  EXPECT_LE(s.constant_rate_miss, 1e-10);
  const auto f = att::elliptic_roll_yaw_fuel_optimal(p, x0, 1.5 * s.exact.settling_time);
  ASSERT_EQ(f.exact.summary.status, status::optimal) << f.exact.summary.reason;
  EXPECT_TRUE(near(f.exact.fuel, f.constant_rate.fuel, 1e-9));
}

TEST(EllipticRollYaw, TimeOptimalSatisfiesThePrincipleAndBeatsNoTranscription) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ua(-0.3, 0.3), ur(-0.1, 0.1), up(0.0, 60.0);
  const int n = primer::test::trials(4);
  for (int k = 0; k < n; ++k) {
    const auto model = k % 2 ? att::orbit_rate_model::seed : att::orbit_rate_model::kepler;
    const auto p = plant_of(model, 0.2, up(rng), 0.3);
    const vec4 x0(ua(rng), ur(rng), ua(rng), ur(rng));
    const auto s = att::elliptic_roll_yaw_time_optimal(p, x0);
    ASSERT_EQ(s.exact.summary.status, status::optimal) << s.exact.summary.reason << " x0 " << x0.transpose();
    const auto& e = s.exact;
    EXPECT_LE(e.terminal_miss, 1e-10);
    EXPECT_LE(e.summary.residual_norm, 1e-10);
    EXPECT_LE(e.summary.hamiltonian_drift, 1e-10);
    EXPECT_LE(e.summary.max_condition_violation, 1e-10);
    EXPECT_LE(e.summary.switching_residual, 1e-10);
    EXPECT_LE(time_optimal_violation(p, e), 1e-9) << x0.transpose();
    int switches = static_cast<int>(e.switch_times[0].size() + e.switch_times[1].size());
    EXPECT_LE(switches, 3);
    // The transcription cannot reach the origin sooner (it is a restriction of the controls), and
    // reaches it with a little more time (1000 cells).
    EXPECT_FALSE(fuel_lp(roll_yaw_block(p), x0, e.settling_time * (1 - 2e-3), 1000).has_value());
    EXPECT_TRUE(fuel_lp(roll_yaw_block(p), x0, e.settling_time * (1 + 1e-2), 1000).has_value());
    // The seed's replacement misses the origin when its control drives the time-varying plant.
    EXPECT_GT(s.constant_rate_miss, 1e-8);
  }
}

TEST(EllipticRollYaw, FuelOptimalAgreesWithTheTranscription) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ua(-0.3, 0.3), ur(-0.1, 0.1), up(0.0, 60.0), uT(1.1, 1.8);
  const int n = primer::test::trials(3);
  for (int k = 0; k < n; ++k) {
    const auto model = k % 2 ? att::orbit_rate_model::kepler : att::orbit_rate_model::seed;
    const auto p = plant_of(model, 0.2, up(rng), 0.3);
    const vec4 x0(ua(rng), ur(rng), ua(rng), ur(rng));
    const double Tmin = att::elliptic_roll_yaw_time_optimal(p, x0).exact.settling_time;
    const double T = uT(rng) * Tmin;
    const auto s = att::elliptic_roll_yaw_fuel_optimal(p, x0, T);
    ASSERT_EQ(s.exact.summary.status, status::optimal) << s.exact.summary.reason << " x0 " << x0.transpose();
    EXPECT_LE(s.exact.terminal_miss, 1e-10);
    EXPECT_LE(s.exact.summary.max_condition_violation, 1e-10);
    EXPECT_LE(s.exact.summary.hamiltonian_drift, 1e-10);
    EXPECT_TRUE(near(s.exact.min_settling_time, Tmin, 1e-12));
    const auto lp = fuel_lp(roll_yaw_block(p), x0, T, 1000);
    ASSERT_TRUE(lp.has_value());
    EXPECT_LE(s.exact.fuel, *lp + 1e-9);
    EXPECT_GE(s.exact.fuel, *lp - 2e-3 * *lp) << "LP " << *lp;
  }
}

// A general body (B/A = 1.2, C/A = 0.9) from Fig. 1.14's roll/yaw state: the blend homotopy from
// the sphere stops at blend 0.15 here (the failure before the frozen-linearisation start), so the
// shooting starts from the optimum of the body's frozen linearisation. On the circular orbit and on
// an elliptic one (Kepler, e = 0.05) the time and fuel optima are certified, reach the origin of
// the time-varying plant, and the fuel is bracketed by the GLPK transcription of linearise().
TEST(EllipticRollYaw, GeneralBodyIsSolvedFromItsFrozenLinearisation) {
  const vec4 x0(0.103, 0.0, 0.100, 0.0);
  for (double e : {0.0, 0.05}) {
    auto p = plant_of(e == 0.0 ? att::orbit_rate_model::circular : att::orbit_rate_model::kepler, e, 0.7, 0.1,
                      att::linearisation::jacobian);
    p.body.inertia_b = 1.2;
    p.body.inertia_c = 0.9;
    const auto t = att::elliptic_roll_yaw_time_optimal(p, x0);
    ASSERT_EQ(t.exact.summary.status, status::optimal) << "e = " << e << ": " << t.exact.summary.reason;
    EXPECT_LE(att::elliptic_roll_yaw_apply(p, x0, t.exact.arcs).norm(), 1e-10);
    EXPECT_LE(t.exact.summary.max_condition_violation, 1e-10);
    const double T = 1.0;
    ASSERT_GT(T, t.exact.settling_time);
    const auto f = att::elliptic_roll_yaw_fuel_optimal(p, x0, T);
    ASSERT_EQ(f.exact.summary.status, status::optimal) << "e = " << e << ": " << f.exact.summary.reason;
    EXPECT_LE(att::elliptic_roll_yaw_apply(p, x0, f.exact.arcs).norm(), 1e-10);
    EXPECT_LE(f.exact.summary.max_condition_violation, 1e-10);
    // 2000 cells: at 1000 GLPK's optimum for e = 0.05 is 0.532 against 0.512099 at 2000 and 4000.
    const auto lp = fuel_lp(roll_yaw_block(p), x0, T, 2000);
    ASSERT_TRUE(lp.has_value());
    EXPECT_LE(f.exact.fuel, *lp + 1e-9);
    EXPECT_GE(f.exact.fuel, *lp - 1e-4 * *lp) << "LP " << *lp;
  }
}

TEST(EllipticRollYaw, BelowTheMinimumSettlingTimeIsInfeasible) {
  const auto p = plant_of(att::orbit_rate_model::seed, 0.1, 5.0);
  const vec4 x0(0.1, 0.0, -0.05, 0.02);
  const double Tmin = att::elliptic_roll_yaw_time_optimal(p, x0).exact.settling_time;
  const auto s = att::elliptic_roll_yaw_fuel_optimal(p, x0, 0.9 * Tmin);
  EXPECT_EQ(s.exact.summary.status, status::infeasible);
  EXPECT_NE(s.exact.summary.reason.find(primer::format_number(Tmin)), std::string::npos) << s.exact.summary.reason;
  EXPECT_THROW(att::elliptic_roll_yaw_fuel_optimal(p, x0, std::nan("")), primer::input_error);
}

// The constant-rate replacement's error is first order in e: its miss halves with e.
TEST(EllipticRollYaw, ReplacementMissIsFirstOrderInTheEccentricity) {
  const vec4 x0(0.103, 0.0, 0.100, 0.0);  // Fig. 1.14
  double previous = 0.0;
  for (double e : {0.2, 0.1, 0.05}) {
    const auto s = att::elliptic_roll_yaw_time_optimal(plant_of(att::orbit_rate_model::seed, e, 7.0, 0.3), x0);
    ASSERT_EQ(s.exact.summary.status, status::optimal);
    if (previous > 0.0) {
      EXPECT_GT(previous / s.constant_rate_miss, 1.8);
      EXPECT_LT(previous / s.constant_rate_miss, 2.2);
    }
    previous = s.constant_rate_miss;
  }
}

// Pitch: x6' = u3 - c', so with int c dtau = nu(T) - nu(0) (Kepler) the final state is
//   x6(T) = x6 + sigma (t1 - t2) - (c(T) - c(0)),
//   x5(T) = x5 + x6 T + sigma (t1^2 / 2 + t1 t2 - t2^2 / 2) - (nu(T) - nu(0) - c(0) T),
// solved here by Newton for the bang-bang intervals (t1, t2).
TEST(EllipticPitch, TimeOptimalMatchesTheTrueAnomalyClosedForm) {
  for (double e : {0.1, 0.5}) {
    const auto p = plant_of(att::orbit_rate_model::kepler, e, 2.0, 0.5);
    const Eigen::Vector2d x0(0.1, 0.0);
    const auto s = att::elliptic_pitch_time_optimal(p, x0);
    ASSERT_EQ(s.exact.summary.status, status::optimal) << s.exact.summary.reason;
    ASSERT_EQ(s.exact.arcs.size(), 2u);
    EXPECT_LE(s.exact.summary.hamiltonian_drift, 1e-10);
    const double sigma = s.exact.arcs[0].u, cbar = p.body.orbit.c, tp = p.body.orbit.perigee_time;
    auto nu = [&](double t) { return primer::orbit::true_from_mean(cbar * (t - tp), e); };
    const double c0 = p.body.orbit.at(0.0).rate;
    auto F = [&](double t1, double t2) {
      const double T = t1 + t2;
      return Eigen::Vector2d(x0(1) + sigma * (t1 - t2) - (p.body.orbit.at(T).rate - c0),
                             x0(0) + x0(1) * T + sigma * (t1 * t1 / 2 + t1 * t2 - t2 * t2 / 2) - (nu(T) - nu(0) - c0 * T));
    };
    double t1 = s.constant_rate.arcs[0].duration, t2 = s.constant_rate.arcs[1].duration;
    for (int it = 0; it < 30; ++it) {
      const double h = 1e-7;
      const Eigen::Vector2d f = F(t1, t2);
      Eigen::Matrix2d J;
      J.col(0) = (F(t1 + h, t2) - F(t1 - h, t2)) / (2 * h);
      J.col(1) = (F(t1, t2 + h) - F(t1, t2 - h)) / (2 * h);
      const Eigen::Vector2d d = J.lu().solve(-f);
      t1 += d(0);
      t2 += d(1);
      if (d.norm() < 1e-15) break;
    }
    EXPECT_LE(F(t1, t2).norm(), 1e-13);
    EXPECT_TRUE(near(s.exact.arcs[0].duration, t1, 1e-9)) << e;
    EXPECT_TRUE(near(s.exact.arcs[1].duration, t2, 1e-9)) << e;
    EXPECT_GT(s.constant_rate_miss, 1e-6);
    EXPECT_LE(primer::attitude::elliptic_pitch_apply(p, x0, s.exact.arcs).norm(), 1e-10);
    // The engine's shooting on the time-varying plant finds the same control.
    const auto sh = att::elliptic_pitch_time_optimal(p, x0, att::method::shooting);
    ASSERT_EQ(sh.exact.summary.status, status::optimal) << sh.exact.summary.reason;
    EXPECT_LE(sh.exact.summary.hamiltonian_drift, 1e-10);
    EXPECT_TRUE(near(sh.exact.settling_time, s.exact.settling_time, 1e-10));
  }
}

TEST(EllipticPitch, FuelOptimalAgreesWithTheTranscription) {
  for (double e : {0.1, 0.4}) {
    const auto p = plant_of(att::orbit_rate_model::kepler, e, 4.0, 0.5);
    const Eigen::Vector2d x0(0.2, -0.05);
    const double Tmin = att::elliptic_pitch_time_optimal(p, x0).exact.settling_time;
    const double T = 1.6 * Tmin;
    const auto s = att::elliptic_pitch_fuel_optimal(p, x0, T);
    ASSERT_EQ(s.exact.summary.status, status::optimal) << s.exact.summary.reason;
    EXPECT_LE(s.exact.summary.max_condition_violation, 1e-10);
    EXPECT_LE(s.exact.summary.hamiltonian_drift, 1e-10);
    EXPECT_LE(primer::attitude::elliptic_pitch_apply(p, x0, s.exact.arcs).norm(), 1e-10);
    const auto lp = fuel_lp(pitch_block(p), x0, T, 2000);
    ASSERT_TRUE(lp.has_value());
    EXPECT_LE(s.exact.fuel, *lp + 1e-9);
    EXPECT_GE(s.exact.fuel, *lp - 1e-3 * *lp) << "LP " << *lp;
    const auto sh = att::elliptic_pitch_fuel_optimal(p, x0, T, att::method::shooting);
    ASSERT_EQ(sh.exact.summary.status, status::optimal) << sh.exact.summary.reason;
    EXPECT_LE(sh.exact.summary.hamiltonian_drift, 1e-10);
    EXPECT_TRUE(near(sh.exact.fuel, s.exact.fuel, 1e-9));
  }
}

// From the origin the forcing -c' still moves the pitch: holding it costs fuel, and the closed
// form agrees with the transcription; with the gravity gradient on an asymmetric body the pitch
// is a forced oscillator and the shooting path solves it.
TEST(EllipticPitch, HoldingAgainstTheForcingAndTheGravityGradientCase) {
  auto p = plant_of(att::orbit_rate_model::kepler, 0.3, 1.0, 0.5);
  const auto hold = att::elliptic_pitch_fuel_optimal(p, Eigen::Vector2d::Zero(), 2.0);
  ASSERT_EQ(hold.exact.summary.status, status::optimal) << hold.exact.summary.reason;
  EXPECT_GT(hold.exact.fuel, 1e-3);
  EXPECT_LE(primer::attitude::elliptic_pitch_apply(p, Eigen::Vector2d::Zero(), hold.exact.arcs).norm(), 1e-10);
  const auto lp = fuel_lp(pitch_block(p), Eigen::Vector2d::Zero().eval(), 2.0, 2000);
  ASSERT_TRUE(lp.has_value());
  EXPECT_LE(hold.exact.fuel, *lp + 1e-9);
  EXPECT_GE(hold.exact.fuel, *lp - 1e-3 * *lp);
  p.body.inertia_b = 1.4;
  p.body.gravity_gradient = true;
  const Eigen::Vector2d x0(0.15, 0.0);
  const auto t = att::elliptic_pitch_time_optimal(p, x0);
  ASSERT_EQ(t.exact.summary.status, status::optimal) << t.exact.summary.reason;
  EXPECT_LE(primer::attitude::elliptic_pitch_apply(p, x0, t.exact.arcs).norm(), 1e-10);
  EXPECT_FALSE(fuel_lp(pitch_block(p), x0, t.exact.settling_time * (1 - 2e-3), 2000).has_value());
  EXPECT_TRUE(fuel_lp(pitch_block(p), x0, t.exact.settling_time * (1 + 1e-2), 2000).has_value());
}

// The closed form on random orbits, fast ones included (c up to 1, where c' is comparable to the
// jets' bound): every control reaches the origin at T on the forced plant (an early-ending
// constant-rate control must rest until T), and a few are checked against the transcription.
TEST(EllipticPitch, ClosedFormReachesTheOriginOnRandomOrbits) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ua(-0.3, 0.3), ur(-0.1, 0.1), u01(0.0, 1.0);
  const double rates[] = {0.1, 0.3, 1.0};
  const int n = primer::test::trials(150);
  for (int k = 0; k < n; ++k) {
    const auto model = k % 2 ? att::orbit_rate_model::seed : att::orbit_rate_model::kepler;
    const double c = rates[k % 3];
    const auto p = plant_of(model, 0.49 * u01(rng), u01(rng) * 2 * M_PI / c, c);
    const Eigen::Vector2d x0(ua(rng), ur(rng));
    const auto t = att::elliptic_pitch_time_optimal(p, x0);
    ASSERT_EQ(t.exact.summary.status, status::optimal) << t.exact.summary.reason;
    EXPECT_LE(primer::attitude::elliptic_pitch_apply(p, x0, t.exact.arcs).norm(), 1e-10) << k;
    const double T = (1.05 + u01(rng)) * t.exact.settling_time;
    const auto f = att::elliptic_pitch_fuel_optimal(p, x0, T);
    ASSERT_EQ(f.exact.summary.status, status::optimal) << f.exact.summary.reason;
    double end = 0.0;
    for (const auto& a : f.exact.arcs) end += a.duration;
    EXPECT_TRUE(near(end, T, 1e-14)) << k;
    EXPECT_LE(primer::attitude::elliptic_pitch_apply(p, x0, f.exact.arcs).norm(), 1e-10) << k;
    if (k % 50 == 8) {
      const auto lp = fuel_lp(pitch_block(p), x0, T, 2000);
      ASSERT_TRUE(lp.has_value());
      EXPECT_LE(f.exact.fuel, *lp + 1e-9) << k;
      EXPECT_GE(f.exact.fuel, *lp - 2e-3 * *lp) << k;
    }
  }
}
