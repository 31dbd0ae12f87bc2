// The optimal departure (primer/transfer/departure.hpp) and the seed's section 3.5 cases with the
// exact rotating-frame model: the rules eq. 3.50 and 3.54, the tau0-independence at T = 2 n pi,
// Fig. 3.4 (J_opt falls with T) and the out-of-plane period pi (eq. 3.56). The seed's results are
// first order in eps; each test states the order at which the exact answer should approach them
// and checks that order by halving or quartering eps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "primer/transfer/bodies.hpp"
#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/departure.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

double circular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 2 * pi);
  return std::min(d, 2 * pi - d);
}

TEST(PeriodicMinimum, FindsTheGlobalMinimumAmongSeveral) {
  // Three local minima of different depths; the reference is a brute-force scan of 2e5 points.
  auto f = [](double x) {
    return std::cos(3 * x) + 0.3 * std::cos(x - 1.0) + 0.1 * std::sin(5 * x);
  };
  double best = 1e300, arg = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = 2 * pi * i / 200000;
    if (f(x) < best) best = f(x), arg = x;
  }
  const auto m = minimise_periodic(f, 2 * pi);
  EXPECT_GE(m.local_minima, 3);
  EXPECT_LT(circular_distance(m.argument, arg), 1e-4);
  EXPECT_LE(m.value, best + 1e-12);
  EXPECT_FALSE(m.flat);
  // A constant is flat: every argument is optimal.
  EXPECT_TRUE(minimise_periodic([](double) { return 2.0; }, 1.0).flat);
  using primer::test::input_error_message;
  EXPECT_EQ(input_error_message([&] { minimise_periodic(f, 0.0); }),
            "minimise_periodic: 'period' must be > 0, got 0");
  periodic_search_options few;
  few.scan_points = 4;
  EXPECT_EQ(input_error_message([&] { minimise_periodic(f, 1.0, few); }),
            "minimise_periodic: 'scan_points' must be >= 8, got 4");
}

// Eq. 3.50 (aligned apse lines, E = 1, psi = 0) is the minimiser of the first-order term J^1.
// With J(eps, tau0 + pi) = J(-eps, tau0) (eq. 3.11 and 3.41 are invariant under tau -> tau + pi,
// eps -> -eps when psi = 0, E = 1), [J(tau0) - J(tau0 + pi)] / (2 eps) = J^1 + O(eps^2): its
// minimiser must approach eq. 3.50 at O(eps^2). The exact optimum of J = J^0 + eps J^1 +
// eps^2 J^2 + ... is moved from it by O(eps): quartering eps divides that distance by about 4.
TEST(SeedSection35a, OptimalDepartureRuleEq350) {
  for (double T : {pi, 1.5 * pi, 3 * pi, 5.0}) {
    const double rule = *departure_rule_aligned(T);
    double exact_err[2], first_err[2];
    int k = 0;
    for (double e : {1e-3, 2.5e-4}) {
      rotating_frame_problem p;
      p.eps = e;
      p.lambda = 0.1;
      p.T = T;
      const auto opt = optimal_departure(p);
      ASSERT_EQ(opt.summary.status, primer::solve::status::optimal);
      // J^1 is a difference of two J's 1e-4 apart divided by eps: integrate 10 times tighter
      // than the default, or the rounding of J moves its minimiser by ~1e-5.
      primer::transfer::lq_options tight;
      tight.integration.rtol = 1e-13;
      tight.integration.atol = 1e-14;
      auto j1 = [&](double t) {
        rotating_frame_problem q = p;
        q.tau0 = t;
        const double a = rotating_frame_cost(q, tight);
        q.tau0 = t + pi;
        return (a - rotating_frame_cost(q, tight)) / (2 * e);
      };
      exact_err[k] = circular_distance(opt.tau0, rule);
      first_err[k] = circular_distance(minimise_periodic(j1, 2 * pi).argument, rule);
      ++k;
    }
    std::printf(
        "[ measured ] eq. 3.50, T = %.4f: argmin J^1 - rule = %.2e, %.2e; exact "
        "optimum - rule = %.3e, %.3e (eps = 1e-3, 2.5e-4)\n",
        T, first_err[0], first_err[1], exact_err[0], exact_err[1]);
    EXPECT_LT(first_err[0], 2e-4);
    EXPECT_LT(first_err[1], first_err[0] / 6);    // O(eps^2): 16 up to Brent's 1e-8 resolution
    EXPECT_GT(exact_err[0] / exact_err[1], 3.0);  // O(eps): 4
    EXPECT_LT(exact_err[0] / exact_err[1], 5.5);
  }
}

// Section 3.5a: "When the transfer time T is 2 n pi, J does not change with tau0": J^1 vanishes,
// so the spread of J over tau0 is O(eps^2) there (ratio 4 on halving eps) but O(eps) elsewhere.
TEST(SeedSection35a, CostIndependentOfTau0AtWholeRevolutionsToFirstOrder) {
  auto spread = [](double T, double e) {
    rotating_frame_problem p;
    p.eps = e;
    p.lambda = 0.1;
    p.T = T;
    double lo = 1e300, hi = 0;
    for (int i = 0; i < 48; ++i) {
      p.tau0 = i * 2 * pi / 48;
      const double j = rotating_frame_cost(p);
      lo = std::min(lo, j);
      hi = std::max(hi, j);
    }
    return (hi - lo) / hi;
  };
  for (double T : {2 * pi, 4 * pi}) {
    const double a = spread(T, 0.02), b = spread(T, 0.01);
    std::printf(
        "[ measured ] T = %.4f: relative spread of J over tau0 %.3e, %.3e (eps 0.02, 0.01)\n", T, a,
        b);
    EXPECT_GT(a / b, 3.5);
    EXPECT_LT(a / b, 4.5);
  }
  const double a = spread(pi, 0.02), b = spread(pi, 0.01);
  std::printf("[ measured ] T = pi: relative spread %.3e, %.3e\n", a, b);
  EXPECT_GT(a / b, 1.7);
  EXPECT_LT(a / b, 2.4);
}

// Fig. 3.4 (eps = 0.2, aligned): "the cost function J_opt decreases as T increases", on a grid of
// 25 durations in [0.5, 4 pi], each J_opt the global minimum over tau0.
TEST(SeedSection35a, Figure34OptimalCostFallsWithTransferTime) {
  double prev = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 24; ++i) {
    rotating_frame_problem p;
    p.eps = 0.2;
    p.lambda = 1.0;  // J scales as lambda^2 here: J_opt / lambda^2
    p.T = 0.5 + i * (4 * pi - 0.5) / 24;
    const auto r = optimal_departure(p);
    ASSERT_EQ(r.summary.status, primer::solve::status::optimal);
    EXPECT_LT(r.cost, prev) << "T = " << p.T;
    prev = r.cost;
  }
}

// Eq. 3.54 (opposite apse lines, E = 1, psi = pi): the optimum of J^0 + eps J^1 with J^0 ~
// lambda^2 and J^1 ~ lambda; the exact J also holds eps lambda^2 terms (relative size lambda) and
// eps^2 terms (relative eps / lambda), so with eps = lambda^2 / 10 the distance to the rule is
// O(lambda): halving lambda halves it.
TEST(SeedSection35b, OptimalDepartureRuleEq354) {
  for (double T : {0.5 * pi, pi, 3 * pi}) {
    double err[2];
    int k = 0;
    for (double l : {0.01, 0.005}) {
      rotating_frame_problem p;
      p.lambda = l;
      p.eps = l * l / 10;
      p.psi = pi;
      p.T = T;
      err[k++] = circular_distance(optimal_departure(p).tau0, *departure_rule_opposite(T));
    }
    std::printf(
        "[ measured ] eq. 3.54, T = %.4f: exact optimum - rule = %.3e, %.3e (lambda = 0.01, "
        "0.005)\n",
        T, err[0], err[1]);
    EXPECT_LT(err[1], 0.07);
    EXPECT_GT(err[0] / err[1], 1.5);
    EXPECT_LT(err[0] / err[1], 2.5);
  }
}

// Section 3.5c: J3 has period pi in tau0 between circles (eq. 3.56, exact at eps = 0: see
// test_closed_forms); between ellipses the period-pi symmetry breaks at O(eps).
TEST(SeedSection35c, OutOfPlanePeriodPiBreaksAtFirstOrderInEps) {
  auto asym = [](double e) {
    double worst = 0.0;
    for (int i = 0; i < 12; ++i) {
      rotating_frame_problem p;
      p.eps = e;
      p.alpha = 0.1;
      p.phi1 = 0.5 * pi;  // phi1 = phi2 = pi/2 (psi = 0), E = 1, as Fig. 3.10
      p.T = 2.0;
      p.tau0 = i * pi / 6;
      const double a = solve_rotating_frame(p).cost_out_of_plane;
      p.tau0 += pi;
      worst = std::max(worst, std::abs(solve_rotating_frame(p).cost_out_of_plane - a) / a);
    }
    return worst;
  };
  const double a = asym(0.02), b = asym(0.01);
  std::printf("[ measured ] J3(tau0 + pi) vs J3(tau0): max rel. diff %.3e, %.3e (eps 0.02, 0.01)\n",
              a, b);
  EXPECT_GT(a / b, 1.7);
  EXPECT_LT(a / b, 2.4);
}

// Fig. 3.12 (alpha = lambda, phi1 = phi2 = pi/2, E = 1, eps = 0.2): in-plane J^1 (period 2 pi) plus
// out-of-plane J3 (period pi) give several local minima over tau0; the search must return the
// global one, checked against a brute-force scan of 1200 points.
TEST(SeedSection35c, Figure312GlobalMinimumAmongSeveralLocalOnes) {
  for (double T : {1.0, pi, 5.0}) {
    rotating_frame_problem p;
    p.eps = 0.2;
    p.lambda = 0.1;
    p.alpha = 0.1;
    p.phi1 = 0.5 * pi;
    p.T = T;
    const auto r = optimal_departure(p);
    double best = 1e300, arg = 0;
    for (int i = 0; i < 1200; ++i) {
      p.tau0 = i * 2 * pi / 1200;
      const double j = rotating_frame_cost(p);
      if (j < best) best = j, arg = p.tau0;
    }
    EXPECT_GE(r.local_minima, 2) << "T = " << T;
    departure_options direct;
    direct.sweep = false;  // each trial solved by its own integration instead of the table
    const auto d = optimal_departure(p, direct);
    EXPECT_LT(circular_distance(r.tau0, d.tau0), 1e-4);
    EXPECT_TRUE(near(r.cost, d.cost, 1e-10));
    EXPECT_LT(circular_distance(r.tau0, arg), 2 * pi / 1200);
    EXPECT_LE(r.cost, best * (1 + 1e-12));
    EXPECT_LT(r.solution.summary.residual_norm, 1e-9);
  }
}

// ---- The departure of the Tschauner-Hempel and nonlinear transfers (elliptic_linear_departure,
// nonlinear_departure) against brute-force scans of the same J over tau0 ----

nonlinear_problem mars_earth_days(double days) {
  mars_earth_setup s;
  s.T = days_to_tau(days, mars);
  s.three_d = true;
  return mars_earth_problem(s);
}

// The minimum of J(tau0) over a uniform grid of n points of [0, 2 pi): (argument, value).
template <class F>
std::pair<double, double> grid_minimum(F&& f, int n) {
  double best = 1e300, arg = 0.0;
  for (int k = 0; k < n; ++k)
    if (const double j = f(2 * pi * k / n); j < best) best = j, arg = 2 * pi * k / n;
  return {arg, best};
}

// The nonlinear J at departure tau0 (+inf when the solve is not optimal).
double nonlinear_cost_at(const nonlinear_problem& pb, double tau0) {
  nonlinear_problem q = pb;
  q.tau0 = tau0;
  const auto s = solve_nonlinear(q);
  return s.summary.status == primer::solve::status::optimal ? s.cost : std::numeric_limits<double>::infinity();
}

TEST(TransferDeparture, TschaunerHempelOptimumIsTheBruteForceMinimum) {
  for (double days : {90.0, 180.0}) {
    const nonlinear_problem pb = mars_earth_days(days);
    const auto d = elliptic_linear_departure(pb);
    ASSERT_EQ(d.summary.status, primer::solve::status::optimal) << d.summary.reason;
    const auto [arg, best] = grid_minimum(
        [&](double t) {
          nonlinear_problem q = pb;
          q.tau0 = t;
          return solve_elliptic_linear(q).cost;
        },
        360);
    EXPECT_LE(d.cost, best * (1 + 1e-12)) << days;
    EXPECT_LT(circular_distance(d.tau0, arg), 2 * pi / 360) << days;
    EXPECT_DOUBLE_EQ(d.cost, d.solution.cost);
    EXPECT_NEAR(d.cost, d.linear_cost, 1e-15 * d.cost);
  }
}

// The nonlinear optimum: no grid point below it, the grid's best within a spacing of it, and a
// local minimum (J higher at tau0 +- 1e-3); it is not the linear optimum (measured 0.003 rad
// away at 90 days, 0.008 rad at 180).
TEST(TransferDeparture, NonlinearOptimumIsTheBruteForceMinimum) {
  for (double days : {90.0, 180.0}) {
    const nonlinear_problem pb = mars_earth_days(days);
    const auto d = nonlinear_departure(pb);
    ASSERT_EQ(d.summary.status, primer::solve::status::optimal) << d.summary.reason;
    auto cost = [&](double t) {
      const double j = nonlinear_cost_at(pb, t);
      EXPECT_TRUE(std::isfinite(j)) << "not optimal at tau0 " << t;
      return j;
    };
    constexpr int n = 48;
    const auto [arg, best] = grid_minimum(cost, n);
    std::printf("[ measured ] %.0f days: nonlinear tau0 = %.6f, J = %.10f in %d solves (linear "
                "tau0 = %.6f, J = %.10f); grid of %d: tau0 = %.4f, J = %.10f\n",
                days, d.tau0, d.cost, d.nonlinear_solves, d.linear_tau0, d.linear_cost, n, arg, best);
    EXPECT_LE(d.cost, best * (1 + 1e-12)) << days;
    EXPECT_LT(circular_distance(d.tau0, arg), 2 * pi / n) << days;
    EXPECT_GT(cost(d.tau0 + 1e-3), d.cost);
    EXPECT_GT(cost(d.tau0 - 1e-3), d.cost);
    EXPECT_DOUBLE_EQ(d.solution.cost, d.cost);
    EXPECT_GT(circular_distance(d.tau0, d.linear_tau0), 1e-3);  // the two optima differ
  }
}

// Circle to coplanar circle: J does not depend on tau0 (rotational symmetry); the scan is flat
// and the nonlinear model solves once.
TEST(TransferDeparture, CoplanarCirclesAreFlat) {
  nonlinear_problem pb;
  pb.target_orbit.a = 1.05;
  pb.T = 2.0;
  const auto d = nonlinear_departure(pb);
  ASSERT_EQ(d.summary.status, primer::solve::status::optimal) << d.summary.reason;
  EXPECT_TRUE(d.flat);
  EXPECT_EQ(d.nonlinear_solves, 1);
  EXPECT_TRUE(near(d.cost, solve_nonlinear(pb).cost, 1e-9));
}

// A nonlinear minimum far from every linear one: e0 = 0.1 to the circle a = 1.6 in T = 9. The
// Tschauner-Hempel J has its minima elsewhere (measured: the search from them alone, with
// nonlinear_scan = 0, ends at tau0 = 2.44 with J 17 % above the optimum, in 61 solves); the
// nonlinear scan finds the optimum (tau0 = 4.16). Checked against a brute-force grid of 24
// nonlinear solves.
TEST(TransferDeparture, NonlinearScanFindsAMinimumFarFromEveryLinearMinimum) {
  nonlinear_problem pb;
  pb.initial_orbit.e = 0.1;
  pb.target_orbit.a = 1.6;
  pb.T = 9.0;
  const auto d = nonlinear_departure(pb);
  ASSERT_EQ(d.summary.status, primer::solve::status::optimal) << d.summary.reason;
  auto cost = [&](double t) { return nonlinear_cost_at(pb, t); };
  constexpr int n = 24;
  const auto [arg, best] = grid_minimum(cost, n);
  EXPECT_LE(d.cost, best * (1 + 1e-12));
  EXPECT_LT(circular_distance(d.tau0, arg), 2 * pi / n);
  EXPECT_GT(cost(d.tau0 + 1e-3), d.cost);
  EXPECT_GT(cost(d.tau0 - 1e-3), d.cost);
  // Far from every linear minimum (the first candidates are the linear minima).
  const int linear_minima = std::min(d.local_minima, transfer_departure_options{}.candidates);
  ASSERT_GE(linear_minima, 1);
  for (int k = 0; k < linear_minima; ++k)
    EXPECT_GT(circular_distance(d.tau0, d.candidates[k]), 0.5) << d.candidates[k];
}

// Over a whole revolution the Tschauner-Hempel J of this transfer does not depend on tau0 (the
// linear search is flat), but the nonlinear one does: e0 = 0.4 to a = 1.4501, e = 0.4 (apse lines
// aligned; the accuracy study's lambda = 0.4501, eps0 = 0.4) in T = 2 pi. The search must not take
// the flat linear J for a flat nonlinear one (it did: J 0.0530 at tau0 = 3.67 in one solve, while
// J(0) = 0.0097; measured now 0.00212 at 3.05). Both of those were extremals from an untrusted
// linear start (1.39 and 1.08 revolutions); since solve_nonlinear keeps the cheapest of its
// starts (nonlinear.hpp, linear_trust) it gives J(3.67) = 0.00215 and J(0) = 0.00414 (measured).
TEST(TransferDeparture, FlatLinearJDoesNotStopTheNonlinearSearch) {
  nonlinear_problem pb;
  pb.initial_orbit.e = 0.4;
  pb.target_orbit.a = 1.4501;
  pb.target_orbit.e = 0.4;
  pb.T = 2 * pi;
  const auto d = nonlinear_departure(pb);
  ASSERT_EQ(d.summary.status, primer::solve::status::optimal) << d.summary.reason;
  EXPECT_TRUE(d.flat);
  constexpr int n = 24;
  const auto [arg, best] = grid_minimum([&](double t) { return nonlinear_cost_at(pb, t); }, n);
  EXPECT_LE(d.cost, best * (1 + 1e-12));
  EXPECT_LT(circular_distance(d.tau0, arg), 2 * pi / n);
  EXPECT_LT(d.cost, nonlinear_cost_at(pb, 0.0));
  EXPECT_GT(d.nonlinear_solves, 1);
}

}  // namespace
