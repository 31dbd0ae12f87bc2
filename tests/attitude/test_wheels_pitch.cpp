// Reaction-wheel pitch axis, seed 000 sections 2.3(a) and 2.4(a): the exact solutions against the
// seed's relations and printed numbers, against numerical integration of the response, against a
// direct transcription (a box-constrained QP solved here by ADMM), and against the generic engine.
#include "primer/attitude/wheels_pitch.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "primer/error.hpp"
#include "primer/solve/arcs.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace att = primer::attitude;
using primer::solve::status;

// RK4 on x5' = x6, x6' = -k x6 + k b + u(t), written here independently of the library.
template <class U>
Eigen::Vector2d integrate(Eigen::Vector2d x, double k, double b, double t0, double t1, const U& u, int steps) {
  const double h = (t1 - t0) / steps;
  auto f = [&](double t, const Eigen::Vector2d& z) { return Eigen::Vector2d(z(1), -k * z(1) + k * b + u(t)); };
  for (int i = 0; i < steps; ++i) {
    const double t = t0 + i * h;
    const Eigen::Vector2d k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                          k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

// Eq. (2.16)-(2.17) typed from the seed.
std::array<double, 2> seed_intervals(double x5, double k) {
  const double L = std::log(1 + std::sqrt(1 - std::exp(-k * k * std::abs(x5))));
  return {(k * k * std::abs(x5) + L) / k, L / k};
}

// ---- the arc flow and the arcs.hpp contract ----------------------------------------------------

TEST(WheelsPitchFlow, MatchesNumericalIntegrationForBothSignsOfTime) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-1, 1), uk(0.05, 3.0), ut(-2.0, 2.0);
  for (int trial = 0; trial < primer::test::trials(200); ++trial) {
    const double k = uk(rng), tau = ut(rng), v = 2 * ux(rng);
    const Eigen::Vector2d x(ux(rng), ux(rng));
    const att::wheels_pitch_arcs arcs{k};
    const Eigen::Vector2d got = arcs.flow(tau, x, Eigen::Matrix<double, 1, 1>(v));
    // b = 0 and u = v: the arc input v carries u3 + k b3.
    const Eigen::Vector2d ref = integrate(x, k, 0.0, 0.0, tau, [&](double) { return v; }, 20000);
    EXPECT_LE((got - ref).norm(), 1e-12 * (1 + ref.norm())) << k << " " << tau;
  }
  // Small k tau (the series branch) against the limit k -> 0 plus its first correction.
  const att::wheels_pitch_arcs tiny{1e-6};
  const Eigen::Vector2d g = tiny.flow(0.5, Eigen::Vector2d(0.1, 0.2), Eigen::Matrix<double, 1, 1>(1.0));
  const Eigen::Vector2d ref = integrate(Eigen::Vector2d(0.1, 0.2), 1e-6, 0.0, 0.0, 0.5, [](double) { return 1.0; }, 200);
  EXPECT_LE((g - ref).norm(), 1e-15);
}

// arcs.hpp propagates tangent vectors with flow(t, dx, 0) and forms exp(-A t) B as flow(-t, B, 0):
// the flow must be linear in (x, v) with no constant term. A model that put k b3 into the drift
// of `flow` would fail this, and the Newton below would lose its quadratic convergence.
TEST(WheelsPitchFlow, IsLinearInStateAndInputAsArcsNeeds) {
  const att::wheels_pitch_arcs arcs{0.7};
  const Eigen::Vector2d x(0.3, -0.2), z(-0.1, 0.4);
  const Eigen::Matrix<double, 1, 1> v(0.6), w(-0.3);
  const double t = 1.3;
  const Eigen::Vector2d lhs = arcs.flow(t, x + 2 * z, v + 2 * w);
  const Eigen::Vector2d rhs = arcs.flow(t, x, v) + 2 * arcs.flow(t, z, w);
  EXPECT_LE((lhs - rhs).norm(), 1e-15);
  EXPECT_EQ(arcs.flow(t, Eigen::Vector2d::Zero(), Eigen::Matrix<double, 1, 1>::Zero()).norm(), 0.0);
}

TEST(WheelsPitchFlow, SwitchingTimeNewtonWithNonzeroRateConvergesQuadratically) {
  // x6 = b3 != 0: arcs given as v = u3 + k b3. From durations 10% off, Newton must reach the
  // origin to rounding in a few iterations (a wrong Jacobian would stall or crawl).
  const double k = 0.8, x5 = 0.4, x6 = 0.35;
  const auto ref = att::wheels_pitch_time_optimal(x5, x6, k, att::wheels_model::seed);
  ASSERT_EQ(ref.segments.size(), 2u);
  std::vector<primer::solve::dmat<1>> v(2);
  v[0](0) = ref.segments[0].kind + k * x6;
  v[1](0) = ref.segments[1].kind + k * x6;
  const auto r = primer::solve::solve_durations(att::wheels_pitch_arcs{k}, Eigen::Vector2d(x5, x6), v,
                                                {1.1 * ref.segments[0].duration, 0.9 * ref.segments[1].duration});
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 7);
  EXPECT_TRUE(near(r.durations[0], ref.segments[0].duration, 1e-12));
  EXPECT_TRUE(near(r.durations[1], ref.segments[1].duration, 1e-12));
  // The same arcs integrated numerically, with u3 and k b3 apart, end at the origin.
  const double t1 = r.durations[0];
  const Eigen::Vector2d xf = integrate(Eigen::Vector2d(x5, x6), k, x6, 0.0, t1 + r.durations[1],
                                       [&](double t) { return double(ref.segments[t < t1 ? 0 : 1].kind); },
                                       40000);
  EXPECT_LE(xf.norm(), 1e-6);  // RK4 across the switch inside a step: first order there
}

// ---- time-optimal ---------------------------------------------------------------------------

TEST(WheelsPitchTime, ZeroRateMatchesEquations216And217) {
  std::mt19937_64 rng(216);
  std::uniform_real_distribution<double> ux(-2, 2), uk(0.1, 3.0);
  for (int trial = 0; trial < primer::test::trials(2000); ++trial) {
    const double x5 = ux(rng), k = uk(rng);
    const auto s = att::wheels_pitch_time_optimal(x5, 0.0, k);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.report();
    EXPECT_EQ(s.mode, x5 > 0 ? "I" : "II");  // Table 1.1
    ASSERT_EQ(s.segments.size(), 2u);
    EXPECT_EQ(s.segments[0].kind, x5 > 0 ? -1 : 1);
    const auto tau = seed_intervals(x5, k);
    EXPECT_TRUE(near(s.segments[0].duration, tau[0], 1e-11, 1e-13));
    EXPECT_TRUE(near(s.segments[1].duration, tau[1], 1e-11, 1e-13));
    EXPECT_TRUE(near(s.settling_time, tau[0] + tau[1], 1e-11));  // eq. (2.17)
    EXPECT_TRUE(near(att::wheels_pitch_min_settling_time(x5, 0.0, k), tau[0] + tau[1], 1e-11));
    EXPECT_LE(s.terminal_miss, 1e-12);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-11);
    EXPECT_LE(s.summary.max_condition_violation, 1e-12);  // p6 = 0 at the switch, to rounding
    EXPECT_LE(s.summary.switching_residual, 1e-12);
    // The printed eq. (2.15) with these intervals gives back (x5, 0). Its alpha is a difference of
    // exponentials of size e^{kT} that vanishes here, so it carries rounding of 1e-16 e^{kT}.
    const Eigen::Vector2d back = att::seed_time_optimal_initial_state(tau[0], tau[1], k);
    const double sg = x5 > 0 ? 1 : -1, noise = 1e-13 * std::exp(k * (tau[0] + tau[1])) + 1e-12;
    EXPECT_TRUE(near(sg * back(0), x5, noise, 1e-12));
    EXPECT_LE(std::abs(back(1)), noise);
  }
}

TEST(WheelsPitchTime, GeneralRateReachesTheOriginAndIsCertified) {
  std::mt19937_64 rng(215);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uk(0.1, 2.0), uf(-0.95, 0.95);
  for (int trial = 0; trial < primer::test::trials(2000); ++trial) {
    const double k = uk(rng), x5 = ux(rng), x6 = uf(rng) / k;
    for (auto model : {att::wheels_model::exact, att::wheels_model::seed}) {
      const auto s = att::wheels_pitch_time_optimal(x5, x6, k, model);
      ASSERT_EQ(s.summary.status, status::optimal) << x5 << " " << x6 << " " << k;
      double t = 0;
      // Exact response, arc by arc, integrated numerically.
      Eigen::Vector2d x(x5, x6);
      for (const auto& seg : s.segments) {
        x = integrate(x, k, x6, t, t + seg.duration, [&](double) { return double(seg.kind); }, 1000);
        t += seg.duration;
      }
      EXPECT_LE(x.norm(), 1e-10) << x5 << " " << x6 << " " << k;
      EXPECT_LE(s.summary.max_condition_violation, 1e-12);
      EXPECT_LE(s.summary.hamiltonian_drift, 1e-10);
    }
  }
}

TEST(WheelsPitchTime, PrintedEquation215FailsForNonzeroRate) {
  // Documents the OCR/derivation slip: with the exact intervals of a state with x6 != 0, the
  // printed (2.15) does not give that state back (it does for x6 = 0, test above).
  const auto s = att::wheels_pitch_time_optimal(0.2, 0.3, 1.0);
  ASSERT_EQ(s.segments.size(), 2u);
  const Eigen::Vector2d back = att::seed_time_optimal_initial_state(s.segments[0].duration, s.segments[1].duration, 1.0);
  EXPECT_GT((back - Eigen::Vector2d(0.2, 0.3)).norm(), 0.1);
}

TEST(WheelsPitchTime, UnreachableRateIsInfeasible) {
  const auto s = att::wheels_pitch_time_optimal(0.1, 2.0, 0.5);  // |k x6| = 1
  EXPECT_EQ(s.summary.status, status::infeasible);
  EXPECT_NE(s.summary.reason.find("1/k = 2"), std::string::npos) << s.summary.reason;
  EXPECT_TRUE(std::isinf(att::wheels_pitch_min_settling_time(0.1, 2.0, 0.5)));
  // Just inside the limit the origin is reachable.
  EXPECT_EQ(att::wheels_pitch_time_optimal(0.1, 1.99, 0.5).summary.status, status::optimal);
}

TEST(WheelsPitchTime, BadInputNamesTheField) {
  using primer::test::input_error_message;
  EXPECT_NE(input_error_message([] { att::wheels_pitch_time_optimal(0.1, 0.0, 0.0); }).find("'k' must be > 0, got 0"),
            std::string::npos);
  EXPECT_NE(input_error_message([] { att::wheels_pitch_time_optimal(std::nan(""), 0.0, 1.0); }).find("'x0[0]'"),
            std::string::npos);
}

TEST(WheelsPitchShooting, TimeOptimalAgreesWithTheEngine) {
  std::mt19937_64 rng(2012);
  std::uniform_real_distribution<double> ux(-1, 1), uk(0.3, 2.0), uf(-0.6, 0.6);
  for (int trial = 0; trial < primer::test::trials(30); ++trial) {
    const double k = uk(rng), x5 = ux(rng), x6 = uf(rng) / k;
    const auto cf = att::wheels_pitch_time_optimal(x5, x6, k);
    const auto sh = att::wheels_pitch_shooting(false, x5, x6, k);
    ASSERT_EQ(sh.summary.status, status::optimal) << x5 << " " << x6 << " " << k << ": " << sh.summary.report();
    EXPECT_TRUE(near(sh.settling_time, cf.settling_time, 1e-9)) << x5 << " " << x6 << " " << k;
    EXPECT_EQ(sh.mode, cf.mode);
    ASSERT_EQ(sh.switch_times.size(), cf.switch_times.size());
    for (std::size_t j = 0; j < cf.switch_times.size(); ++j)
      EXPECT_TRUE(near(sh.switch_times[j], cf.switch_times[j], 1e-9, 1e-11));
  }
}

// ---- minimum energy: the seed's numbers ------------------------------------------------------

TEST(WheelsPitchEnergy, SeedNumbersCase1) {
  const double k = 1, T = 1;
  // Curve B: x5 = T^2 / 6 = 0.167, the non-saturation limit of eq. (2.30) for kT <= 2.
  const double lim = att::wheels_pitch_unsaturated_limit(T, k);
  EXPECT_TRUE(near(lim, 0.167, 0, 5e-4));
  EXPECT_EQ(att::wheels_pitch_energy_optimal(lim * (1 - 1e-6), 0, T, k).mode, "unsaturated");
  EXPECT_EQ(att::wheels_pitch_energy_optimal(lim * (1 + 1e-4), 0, T, k).mode, "I.2");  // Table 2.1
  // Curve D: (x5)max of eq. (2.32). The seed prints 0.241; (2 / k^2) log cosh(kT / 2) = 0.24023, and
  // it is the inverse of eq. (2.17): the minimum settling time from it is T.
  const double xmax = att::wheels_pitch_max_initial_angle(T, k);
  EXPECT_TRUE(near(xmax, 0.241, 0, 1e-3));
  EXPECT_TRUE(near(att::wheels_pitch_min_settling_time(xmax, 0, k), T, 1e-12));
  // Curve C: Mode I.2 with tau2 = 0.5; the printed eq. (2.33) gives 0.2200 (the seed says 0.221).
  const Eigen::Vector2d c = att::seed_mode_i2_initial_angle(0.5, T, k);
  EXPECT_TRUE(near(c(0), 0.221, 0, 1.1e-3));
  const auto s = att::wheels_pitch_energy_optimal(c(0), 0, T, k);
  ASSERT_EQ(s.summary.status, status::optimal);
  ASSERT_EQ(s.mode, "I.2");
  ASSERT_EQ(s.segments.size(), 3u);
  EXPECT_TRUE(near(s.segments[1].duration, 0.5, 1e-10));
  EXPECT_TRUE(near(s.segments[2].duration, c(1), 1e-10));
  // Eq. (2.34) against the exact energy.
  EXPECT_TRUE(near(att::seed_mode_i2_energy(0.5, c(1), T, k), s.energy, 1e-10));
  // Since kT < 2, Mode I.1 never appears.
  for (double f : {0.1, 0.5, 0.9, 0.99, 0.999})
    EXPECT_NE(att::wheels_pitch_energy_optimal(f * xmax, 0, T, k).mode, "I.1");
}

TEST(WheelsPitchEnergy, SeedNumbersCase2) {
  const double k = 1, T = 3;
  const double x1 = att::wheels_pitch_unsaturated_limit(T, k), x2 = att::wheels_pitch_mode_boundary(T, k);
  const double xmax = att::wheels_pitch_max_initial_angle(T, k);
  EXPECT_TRUE(near(x1, 1.385, 0, 5e-4));    // curve B, (x5)1
  EXPECT_TRUE(near(x2, 1.456, 0, 5e-4));    // curve C, (x5)2
  EXPECT_TRUE(near(xmax, 1.711, 0, 5e-4));  // curve E
  EXPECT_TRUE(near(att::wheels_pitch_min_settling_time(xmax, 0, k), T, 1e-12));
  // The exact solution changes mode exactly at (x5)1 and (x5)2 (Table 2.2).
  EXPECT_EQ(att::wheels_pitch_energy_optimal(x1 * (1 - 1e-6), 0, T, k).mode, "unsaturated");
  EXPECT_EQ(att::wheels_pitch_energy_optimal(x1 * (1 + 1e-5), 0, T, k).mode, "I.1");
  EXPECT_EQ(att::wheels_pitch_energy_optimal(x2 * (1 - 1e-5), 0, T, k).mode, "I.1");
  EXPECT_EQ(att::wheels_pitch_energy_optimal(x2 * (1 + 1e-5), 0, T, k).mode, "I.2");
  EXPECT_EQ(att::wheels_pitch_energy_optimal(-x2 * (1 - 1e-5), 0, T, k).mode, "II.1");
  EXPECT_EQ(att::wheels_pitch_energy_optimal(-x2 * (1 + 1e-5), 0, T, k).mode, "II.2");
  // Curve D: Mode I.2 with tau2 = 1, x5 = 1.634.
  const Eigen::Vector2d d = att::seed_mode_i2_initial_angle(1.0, T, k);
  EXPECT_TRUE(near(d(0), 1.634, 0, 5e-4));
  const auto s = att::wheels_pitch_energy_optimal(d(0), 0, T, k);
  ASSERT_EQ(s.mode, "I.2");
  EXPECT_TRUE(near(s.segments[1].duration, 1.0, 1e-10));
  // Curve A: x5 = 1 does not saturate.
  EXPECT_EQ(att::wheels_pitch_energy_optimal(1.0, 0, T, k).mode, "unsaturated");
}

TEST(WheelsPitchEnergy, PrintedEquation235IsExactForModeI1) {
  for (const auto& [k, T] : {std::pair{1.0, 3.0}, std::pair{0.7, 5.0}, std::pair{1.8, 1.5}}) {
    for (double f : {0.05, 0.3, 0.6, 0.95}) {
      const double tau2 = f * (T - 2 / k);  // Mode I.1 spans tau2 in (0, T - 2/k)
      const Eigen::Vector2d a = att::seed_mode_i1_initial_angle(tau2, T, k);
      const auto s = att::wheels_pitch_energy_optimal(a(0), 0, T, k);
      ASSERT_EQ(s.mode, "I.1") << tau2;
      EXPECT_TRUE(near(s.segments[1].duration, tau2, 1e-9));
      EXPECT_TRUE(near(s.segments[2].duration, a(1), 1e-9));
      // The energy derived in place of the garbled (2.36) against the exact solver.
      EXPECT_TRUE(near(att::derived_mode_i1_energy(tau2, a(1), k), s.energy, 1e-10)) << k << " " << T << " " << tau2;
    }
  }
  // Eq. (2.36) as printed (k = 1, T = 3, tau2 = 0.1) is far from it: the OCR is garbled.
  const Eigen::Vector2d a = att::seed_mode_i1_initial_angle(0.1, 3.0, 1.0);
  EXPECT_GT(std::abs(att::seed_mode_i1_energy(0.1, a(1), 3.0, 1.0) - att::derived_mode_i1_energy(0.1, a(1), 1.0)), 1.0);
}

TEST(WheelsPitchEnergy, UnsaturatedEnergyIs12X2OverT3ForEveryK) {
  // Eq. (2.31): exact in k (E = int (x6')^2 on the cubic of eq. 2.29), not a first-order result.
  std::mt19937_64 rng(231);
  std::uniform_real_distribution<double> uk(0.05, 5.0), uT(0.2, 4.0), uf(-1.0, 1.0);
  for (int trial = 0; trial < primer::test::trials(500); ++trial) {
    const double k = uk(rng), T = uT(rng);
    const double x5 = uf(rng) * att::wheels_pitch_unsaturated_limit(T, k);
    const auto s = att::wheels_pitch_energy_optimal(x5, 0, T, k);
    ASSERT_EQ(s.mode, "unsaturated");
    EXPECT_TRUE(near(s.energy, 12 * x5 * x5 / (T * T * T), 1e-12, 1e-15));
    // Eq. (2.29): the trajectory is the cubic.
    for (double r : {0.2, 0.5, 0.8}) {
      const Eigen::Vector2d x = s.state(r * T);
      EXPECT_TRUE(near(x(0), x5 * (2 * r * r * r - 3 * r * r + 1), 1e-12, 1e-14));
      EXPECT_TRUE(near(x(1), 6 * x5 / T * (r * r - r), 1e-12, 1e-14));
    }
  }
}

TEST(WheelsPitchEnergy, SeedModelAgreesWithExactOverTheWholeRange) {
  std::mt19937_64 rng(233);
  std::uniform_real_distribution<double> uk(0.3, 2.0), uT(0.5, 4.0), uf(-0.999, 0.999);
  for (int trial = 0; trial < primer::test::trials(400); ++trial) {
    const double k = uk(rng), T = uT(rng);
    const double x5 = uf(rng) * att::wheels_pitch_max_initial_angle(T, k);
    const auto ex = att::wheels_pitch_energy_optimal(x5, 0, T, k);
    const auto sd = att::wheels_pitch_energy_optimal(x5, 0, T, k, att::wheels_model::seed);
    ASSERT_EQ(ex.summary.status, status::optimal) << x5 << " " << T << " " << k << ex.summary.report();
    ASSERT_EQ(sd.summary.status, status::optimal) << x5 << " " << T << " " << k << sd.summary.report();
    EXPECT_EQ(sd.mode, ex.mode) << x5 << " " << T << " " << k;
    EXPECT_TRUE(near(sd.energy, ex.energy, 1e-8)) << x5 << " " << T << " " << k;
    ASSERT_EQ(sd.switch_times.size(), ex.switch_times.size());
    for (std::size_t j = 0; j < ex.switch_times.size(); ++j)
      EXPECT_TRUE(near(sd.switch_times[j], ex.switch_times[j], 1e-8, 1e-10));
  }
}

// ---- minimum energy: the exact solver's evidence and independent checks ---------------------

TEST(WheelsPitchEnergy, ExactSolutionsCarryTheirEvidence) {
  std::mt19937_64 rng(2021);
  std::uniform_real_distribution<double> uk(0.2, 2.0), ux(-1.0, 1.0), uf(-0.9, 0.9), ug(1.0, 3.0);
  int saturated = 0;
  for (int trial = 0; trial < primer::test::trials(400); ++trial) {
    const double k = uk(rng), x5 = ux(rng), x6 = uf(rng) / k;
    const double T = att::wheels_pitch_min_settling_time(x5, x6, k) * ug(rng);
    const auto s = att::wheels_pitch_energy_optimal(x5, x6, T, k);
    ASSERT_EQ(s.summary.status, status::optimal) << x5 << " " << x6 << " " << T << " " << k << ": " << s.summary.report();
    EXPECT_LE(s.terminal_miss, 1e-10);
    EXPECT_LE(s.summary.max_condition_violation, 1e-9);
    EXPECT_LE(s.summary.switching_residual, 1e-9);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-9 * (1 + std::abs(s.p5) + std::abs(s.p6_0)));
    if (s.mode != "unsaturated") ++saturated;
    // The control evaluator: continuous, within bounds, and its numerical response ends at rest.
    double last = s.control(0.0);
    for (int i = 1; i <= 400; ++i) {
      const double u = s.control(T * i / 400);
      EXPECT_LE(std::abs(u), 1.0 + 1e-12);
      EXPECT_LE(std::abs(u - last), 0.05 + 40 * std::abs(s.p5) * T / 400) << i;  // no jumps
      last = u;
    }
    const Eigen::Vector2d xf = integrate(Eigen::Vector2d(x5, x6), k, x6, 0.0, T, [&](double t) { return s.control(t); }, 4000);
    EXPECT_LE(xf.norm(), 1e-6);  // RK4 across the kinks of u: second order there
    // E = int u (u - k (x6 - b3)) = int (x6')^2 + k b3^2 / 2 (the identity behind the engine gauge).
    double e1 = 0, e2 = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * T / n, u = s.control(t), y = s.state(t)(1) - x6;
      e1 += u * (u - k * y) * T / n;
      e2 += (u - k * y) * (u - k * y) * T / n;
    }
    EXPECT_TRUE(near(e1, s.energy, 1e-5, 1e-7));
    EXPECT_TRUE(near(e2 + 0.5 * k * x6 * x6, s.energy, 1e-5, 1e-7));
  }
  EXPECT_GE(saturated, std::max(1, primer::test::trials(400) / 10));  // the sample reaches saturation
}

// Regression: long saturated arcs at large kT with |k x6| > 0.7 (cases from a random scan where
// shooting on (p5, p6(0)) and multiple shooting stopped with |x(T)| > 0: p6 grows like
// e^{k tau} on a saturated arc, e^{100} and more here). Solved now by shooting on the pattern with
// the saturated arcs' costate equation in decaying form; checked by the PMP evidence (sufficient:
// the problem is convex) and by quadrature of the control applied to eq. (2.5).
TEST(WheelsPitchEnergy, LongSaturatedArcsAtLargeKT) {
  struct scan_case {
    double x5, x6, T, k;
  };
  for (const auto& c : {scan_case{-0.37357050349320686, -0.25915226388464763, 55.378222492842916, 3.2671473073253958},
                        scan_case{5.6835051229359781, 0.4281677736380966, 82.472587967205399, 1.5517571759213482},
                        scan_case{3.3369682831331766, 0.7094072239899758, 107.19786004977568, 1.0873820552169118},
                        scan_case{-0.31339694259016548, -0.1169800169793125, 85.817515833438875, 7.4667742974575875}}) {
    const auto s = att::wheels_pitch_energy_optimal(c.x5, c.x6, c.T, c.k);
    ASSERT_EQ(s.summary.status, status::optimal) << c.x5 << " " << c.x6 << ": " << s.summary.report();
    EXPECT_NE(s.mode, "unsaturated");
    EXPECT_LE(s.terminal_miss, 1e-10);
    EXPECT_LE(s.summary.max_condition_violation, 1e-9);
    EXPECT_LE(s.summary.switching_residual, 1e-9);
    // E = int u (u - k y) = int (x6')^2 + k b3^2 / 2 by the midpoint rule on the evaluators; the
    // control applied to eq. (2.5) by RK4 comes to rest.
    double e1 = 0, e2 = 0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * c.T / n, u = s.control(t), y = s.state(t)(1) - c.x6;
      e1 += u * (u - c.k * y) * c.T / n;
      e2 += (u - c.k * y) * (u - c.k * y) * c.T / n;
    }
    EXPECT_TRUE(near(e1, s.energy, 1e-4, 1e-7)) << c.x5;
    EXPECT_TRUE(near(e2 + 0.5 * c.k * c.x6 * c.x6, s.energy, 1e-4, 1e-7)) << c.x5;
    const Eigen::Vector2d xf =
        integrate(Eigen::Vector2d(c.x5, c.x6), c.k, c.x6, 0.0, c.T, [&](double t) { return s.control(t); }, 100000);
    EXPECT_LE(xf.norm(), 1e-5) << c.x5;
  }
}

TEST(WheelsPitchEnergy, NearTheTimeOptimalLimit) {
  for (double T : {1.0, 3.0})
    for (double f : {0.999, 0.99999, 1.0}) {
      const double x5 = f * att::wheels_pitch_max_initial_angle(T, 1.0);
      const auto s = att::wheels_pitch_energy_optimal(x5, 0, T, 1.0);
      ASSERT_EQ(s.summary.status, status::optimal) << T << " " << f << s.summary.report();
      EXPECT_LE(s.terminal_miss, 1e-10);
      // The energy tends to that of the time-optimal control.
      const auto t = att::wheels_pitch_time_optimal(x5, 0, 1.0);
      EXPECT_LE(s.energy, t.energy + 1e-9);
    }
}

TEST(WheelsPitchEnergy, BelowTheMinimumSettlingTimeIsInfeasible) {
  const double t_min = att::wheels_pitch_min_settling_time(0.3, 0.0, 1.0);
  const auto s = att::wheels_pitch_energy_optimal(0.3, 0.0, 0.9 * t_min, 1.0);
  EXPECT_EQ(s.summary.status, status::infeasible);
  EXPECT_NE(s.summary.reason.find(primer::format_number(t_min)), std::string::npos) << s.summary.reason;
  EXPECT_TRUE(near(s.min_settling_time, t_min, 1e-15));
  using primer::test::input_error_message;
  EXPECT_NE(input_error_message([] { att::wheels_pitch_energy_optimal(0.3, 0.1, 2.0, 1.0, att::wheels_model::seed); })
                .find("'x0[1]' must be 0"),
            std::string::npos);
  EXPECT_NE(input_error_message([] { att::wheels_pitch_energy_optimal(0.3, 0.0, -1.0, 1.0); }).find("'T' must be > 0"),
            std::string::npos);
}

// Direct transcription: u piecewise constant on N cells, E and x(T) exact in the cell values,
// min E subject to x(T) = 0 and |u| <= 1, solved by ADMM (OSQP's iteration) in dense form.
struct transcription {
  Eigen::MatrixXd P;  // E = u' P u (symmetrised)
  Eigen::MatrixXd A;  // x(T) = A u + r0
  Eigen::Vector2d r0;
};

transcription transcribe(double x5, double b, double T, double k, int N) {
  const double h = T / N;
  const double e = std::exp(-k * h), p1 = -std::expm1(-k * h) / k, p2 = (k * h + std::expm1(-k * h)) / (k * k);
  transcription tr;
  // y at the start of cell i: sum_j<i u_j p1 e^{(i-1-j)}; int over cell i of u_i y = u_i (y_i p1 + u_i p2).
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(N, N);
  for (int i = 1; i < N; ++i)
    for (int j = 0; j < i; ++j) Y(i, j) = p1 * std::pow(e, i - 1 - j);
  Eigen::MatrixXd Q = (h - k * p2) * Eigen::MatrixXd::Identity(N, N) - k * p1 * Y;
  tr.P = 0.5 * (Q + Q.transpose());
  tr.A.resize(2, N);
  // y(T) = sum_j u_j p1 e^{N-1-j}; x5(T) = x5 + b T + int y, int y = sum_i (y_i p1 + u_i p2).
  Eigen::RowVectorXd iy = Eigen::RowVectorXd::Zero(N);
  for (int i = 0; i < N; ++i) {
    iy += p1 * Y.row(i);
    iy(i) += p2;
  }
  for (int j = 0; j < N; ++j) tr.A(1, j) = p1 * std::pow(e, N - 1 - j);
  tr.A.row(0) = iy;
  tr.r0 = Eigen::Vector2d(x5 + b * T, b);  // x6(T) = b + y(T)
  return tr;
}

double transcription_energy(double x5, double b, double T, double k, int N) {
  const auto tr = transcribe(x5, b, T, k, N);
  // ADMM on min u'Pu s.t. C u in [l, h], C = [A; I]: equality rows with a large rho.
  Eigen::MatrixXd C(N + 2, N);
  C << tr.A, Eigen::MatrixXd::Identity(N, N);
  Eigen::VectorXd l(N + 2), hi(N + 2), rho(N + 2);
  l << -tr.r0, Eigen::VectorXd::Constant(N, -1.0);
  hi << -tr.r0, Eigen::VectorXd::Constant(N, 1.0);
  rho << Eigen::VectorXd::Constant(2, 1e4), Eigen::VectorXd::Constant(N, 1.0);
  const double sigma = 1e-8, alpha = 1.6;
  const Eigen::MatrixXd K = 2 * tr.P + sigma * Eigen::MatrixXd::Identity(N, N) + C.transpose() * rho.asDiagonal() * C;
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(N), z = Eigen::VectorXd::Zero(N + 2), y = Eigen::VectorXd::Zero(N + 2);
  for (int it = 0; it < 40000; ++it) {
    const Eigen::VectorXd xt = llt.solve(sigma * x + C.transpose() * (rho.cwiseProduct(z) - y));
    const Eigen::VectorXd zt = C * xt;
    x = alpha * xt + (1 - alpha) * x;
    const Eigen::VectorXd zr = alpha * zt + (1 - alpha) * z;
    const Eigen::VectorXd zn = (zr + y.cwiseQuotient(rho)).cwiseMax(l).cwiseMin(hi);
    y += rho.cwiseProduct(zr - zn);
    const double primal = (C * x - zn).lpNorm<Eigen::Infinity>();
    const double dual = (2 * tr.P * x + C.transpose() * y).lpNorm<Eigen::Infinity>();
    z = zn;
    if (primal < 1e-11 && dual < 1e-9) break;
  }
  return x.dot(tr.P * x);
}

TEST(WheelsPitchEnergy, AgreesWithADirectTranscription) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> uk(0.3, 2.0), ux(-1.0, 1.0), uf(-0.6, 0.6), ug(1.05, 2.5);
  for (int trial = 0; trial < primer::test::trials(8); ++trial) {
    const double k = uk(rng), x5 = ux(rng), x6 = uf(rng) / k;
    const double T = att::wheels_pitch_min_settling_time(x5, x6, k) * ug(rng);
    const auto s = att::wheels_pitch_energy_optimal(x5, x6, T, k);
    ASSERT_EQ(s.summary.status, status::optimal);
    const double e = transcription_energy(x5, x6, T, k, 240);
    // The grid restricts the control: the QP's energy lies above the optimum, by O(h^2).
    EXPECT_GE(e, s.energy - 1e-7) << x5 << " " << x6 << " " << T << " " << k;
    EXPECT_LE(e - s.energy, 1e-3 * s.energy) << x5 << " " << x6 << " " << T << " " << k << " " << s.mode;
  }
}

TEST(WheelsPitchShooting, EnergyAgreesWithTheEngine) {
  std::mt19937_64 rng(4321);
  std::uniform_real_distribution<double> uk(0.3, 2.0), ux(-1.0, 1.0), uf(-0.6, 0.6), ug(1.05, 2.5);
  for (int trial = 0; trial < primer::test::trials(20); ++trial) {
    const double k = uk(rng), x5 = ux(rng), x6 = uf(rng) / k;
    const double T = att::wheels_pitch_min_settling_time(x5, x6, k) * ug(rng);
    const auto ex = att::wheels_pitch_energy_optimal(x5, x6, T, k);
    const auto sh = att::wheels_pitch_shooting(true, x5, x6, k, T);
    ASSERT_EQ(sh.summary.status, status::optimal) << x5 << " " << x6 << " " << T << " " << k << ": " << sh.summary.report();
    EXPECT_TRUE(near(sh.energy, ex.energy, 1e-8)) << x5 << " " << x6 << " " << T << " " << k;
    EXPECT_TRUE(near(sh.p5, ex.p5, 1e-7, 1e-9));
    EXPECT_TRUE(near(sh.p6_0, ex.p6_0, 1e-7, 1e-9));
    ASSERT_EQ(sh.switch_times.size(), ex.switch_times.size()) << x5 << " " << x6 << " " << T << " " << k;
    for (std::size_t j = 0; j < ex.switch_times.size(); ++j)
      EXPECT_TRUE(near(sh.switch_times[j], ex.switch_times[j], 1e-8, 1e-10));
  }
}

}  // namespace
