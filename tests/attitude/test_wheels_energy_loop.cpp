// The minimum-energy closed loop of the reaction wheels (seed 000 section 2.2, eq. 2.21; issue 3,
// "Nonlinear plant"): every sample period the linear minimum-energy problem over the remaining
// time T - tau from the current plant state (x, y), with the body rates b = L x + y / k that the
// spinning wheels fix.
//
// References, none of them the loop itself:
//  - on the linearised plant of an A = B = C body (where eqs. 2.4-2.5 are the plant's Jacobian on
//    the wheel-speed invariant, test_wheels_nonlinear.cpp) Bellman's principle: re-solving along
//    the optimal path reproduces it, so the loop's energy integrated on the plant equals the
//    linear solvers' E from x0 (wheels at rest), and the plant reaches the origin at T;
//  - on the nonlinear plant, the open-loop figure is the same solvers' E (for A = B = C without
//    the gyroscopic term the voltages draw the same energy on either plant), and the loop must
//    meet 1e-6 where the open loop misses by far more;
//  - T below the minimum settling time of eq. (2.4) / (2.5) by wheels_time_optimal and
//    wheels_pitch_min_settling_time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "primer/attitude/wheels_nonlinear.hpp"
#include "primer/attitude/wheels_pitch.hpp"
#include "primer/attitude/wheels_roll_yaw.hpp"
#include "primer/error.hpp"
#include "support/tolerance.hpp"
#include "wheel_cases.hpp"

namespace {

namespace att = primer::attitude;
using att::vec6;
using primer::test::fig_2_4;
using primer::test::near;
using primer::test::spherical;

// E of eq. (2.21) (b of eq. 2.7) for both axes from x0 with the wheels at rest, by the linear solvers.
double linear_energy(const vec6& x0, double T, double k, double c) {
  const auto ry = att::wheels_min_energy_from_state(x0.head<4>(), T, k, c);
  const auto p = att::wheels_pitch_energy_optimal(x0(4), x0(5), T, k);
  EXPECT_EQ(ry.summary.status, primer::solve::status::optimal) << ry.summary.reason;
  EXPECT_EQ(p.summary.status, primer::solve::status::optimal) << p.summary.reason;
  return ry.energy + p.energy;
}

att::closed_loop_options linearised_loop(double h) {
  att::closed_loop_options opt;
  opt.sample_period = h;
  opt.plant.model = att::plant_model::linearised;
  opt.plant.integration.rtol = opt.plant.integration.atol = 1e-13;
  return opt;
}

// Principle of optimality on the exact linear model: (a) the seed's case b = 0 (eq. 2.18), non-
// saturating; (b) initial body rates b != 0 (Fig. 2.4's roll/yaw) with a saturating pitch
// manoeuvre (x5 = 0.5 > T^2 / 6 of eq. 2.30 for T = 1.5, below (x5)max of eq. 2.32); (c) Fig.
// 2.4's x0 in T = 0.8, just above its minimum settling time 0.7305: roll/yaw saturating.
TEST(WheelsEnergyLoop, LinearisedPlantReproducesTheOpenLoopOptimum) {
  const double k = 1.0, c = 0.1;
  const auto plant = spherical(k, c);
  struct instance {
    vec6 x0;
    double T, h;
  };
  vec6 a, b = fig_2_4();
  a << 0.1, c * 0.08, 0.08, -c * 0.1, 0.12, 0.0;
  b(4) = 0.5;
  ASSERT_GT(b(4), att::wheels_pitch_unsaturated_limit(1.5, k));
  ASSERT_LT(b(4), att::wheels_pitch_max_initial_angle(1.5, k));
  ASSERT_EQ(att::wheels_min_energy_from_state(fig_2_4().head<4>(), 0.8, k, c).mode, "saturating");
  for (const auto& [x0, T, h] : {instance{a, 2.0, 0.1}, instance{b, 1.5, 0.1}, instance{fig_2_4(), 0.8, 0.1}}) {
    const double E = linear_energy(x0, T, k, c);
    const auto res = att::closed_loop_wheels_min_energy(plant, x0, T, linearised_loop(h));
    ASSERT_EQ(res.summary.status, primer::solve::status::optimal) << res.summary.reason;
    EXPECT_TRUE(near(res.energy, E, 1e-8)) << res.energy << " vs " << E;
    EXPECT_TRUE(near(res.open_loop_energy, E, 1e-9));
    EXPECT_TRUE(near(res.time, T, 1e-9)) << res.time;
    EXPECT_LT(res.open_loop_miss, 1e-9);
    EXPECT_EQ(res.time_optimal_fallbacks, 0);
    EXPECT_LE(res.angle_error, 1e-6);
    EXPECT_LE(res.rate_error, 1e-6);
    EXPECT_GE(res.solves, static_cast<int>(T / h));
    std::printf("linearised plant, T = %.2f, h = %.2f: E loop %.12f, E linear %.12f, time %.12f, %d solves\n", T, h,
                res.energy, E, res.time, res.solves);
  }
}

// The solvers from a state with the wheels spinning (y != 0, b != eq. 2.7's): along the linearised
// plant's response to the optimum from x0, the state z(t1) has the remaining energy as its own
// optimum over T - t1 (the solvers' E at z(t1) against the plant-integrated energy of the head).
TEST(WheelsEnergyLoop, SpinningWheelsKeepTheRemainderOptimal) {
  const double k = 1.0, c = 0.1, T = 1.5;
  const auto plant = spherical(k, c);
  vec6 x0 = fig_2_4();
  x0(4) = 0.5;  // pitch saturating (as above)
  att::plant_options po = linearised_loop(0.1).plant;
  att::vec9 z0 = att::vec9::Zero();
  z0.head<6>() = x0;
  const auto first = att::wheels_linear_min_energy(plant, z0, 0.0, T);
  ASSERT_EQ(first.summary.status, primer::solve::status::optimal) << first.summary.reason;
  EXPECT_TRUE(near(first.linear_energy, linear_energy(x0, T, k, c), 1e-12));
  for (double t1 : {0.3, 0.8, 1.2}) {
    const auto head = att::apply_open_loop(plant, z0, att::truncate(first.program, t1), po, 0.0);
    ASSERT_EQ(head.status, primer::ode::status::completed);
    ASSERT_GT(head.z_final.tail<3>().norm(), 1e-2) << "the wheels spin at t1";
    const auto rest = att::wheels_linear_min_energy(plant, head.z_final, t1, T - t1);
    ASSERT_EQ(rest.summary.status, primer::solve::status::optimal) << rest.summary.reason;
    EXPECT_EQ(rest.time_optimal_fallbacks, 0);
    EXPECT_TRUE(near(rest.linear_energy, first.linear_energy - head.energy, 1e-7, 1e-10))
        << t1 << ": " << rest.linear_energy << " vs " << first.linear_energy - head.energy;
    for (double f : {0.1, 0.5, 0.9}) {
      const double t = f * (T - t1);
      EXPECT_LT((rest.program.voltage(t, 0) - first.program.voltage(t1 + t, 0)).norm(), 1e-6) << t1 << " " << f;
    }
  }
}

// The nonlinear plant from the seed's Fig. 2.4 state: within 1e-6 of the origin; energy within a
// few percent of the open-loop optimum, whose miss is far above 1e-6.
TEST(WheelsEnergyLoop, NonlinearPlantMeetsTheToleranceFromFigure24) {
  const double k = 1.0, c = 0.1, T = 3.0;
  const auto plant = spherical(k, c);
  att::closed_loop_options opt;
  opt.sample_period = 0.05;
  const auto res = att::closed_loop_wheels_min_energy(plant, fig_2_4(), T, opt);
  ASSERT_EQ(res.summary.status, primer::solve::status::optimal) << res.summary.reason;
  EXPECT_LE(res.angle_error, 1e-6);
  EXPECT_LE(res.rate_error, 1e-6);
  const double E = linear_energy(fig_2_4(), T, k, c);
  EXPECT_TRUE(near(res.open_loop_energy, E, 1e-9));
  EXPECT_GT(res.open_loop_miss, 1e-3);
  EXPECT_TRUE(near(res.energy, E, 0.05)) << res.energy << " vs " << E;
  EXPECT_GE(res.time, T - opt.sample_period);
  EXPECT_LT(res.time, T + 1.0);
  EXPECT_GT(res.fuel, 0.0);
  EXPECT_TRUE(near(res.fuel, res.open_loop_fuel, 0.1));
  EXPECT_TRUE(res.applied.empty());
  std::printf("nonlinear plant, Fig. 2.4, T = %.1f, h = %.2f: time %.6f, energy %.6f (open loop %.6f, miss %.3e), "
              "fuel %.6f (open loop %.6f), %d solves, %d fallbacks, %d finishes, error %.2e / %.2e\n",
              T, opt.sample_period, res.time, res.energy, res.open_loop_energy, res.open_loop_miss, res.fuel,
              res.open_loop_fuel, res.solves, res.time_optimal_fallbacks, res.exact_finishes, res.angle_error,
              res.rate_error);
}

// T below the minimum settling time (the larger axis's: roll/yaw by wheels_time_optimal with b of
// eq. 2.7, pitch by eq. 2.17) is infeasible with the minimum in the reason; bad input is named.
TEST(WheelsEnergyLoop, InfeasibleTAndBadInput) {
  const double k = 1.0, c = 0.1;
  const auto plant = spherical(k, c);
  vec6 pitch_first;  // the pitch minimum the larger
  pitch_first << 0.01, 0.001, 0.01, -0.001, 0.4, 0.0;
  for (const vec6& x : {fig_2_4(), pitch_first}) {
    const auto ry = att::wheels_time_optimal(x.head<4>(), k, c);
    ASSERT_EQ(ry.summary.status, primer::solve::status::optimal);
    const double t_pitch = att::wheels_pitch_min_settling_time(x(4), x(5), k);
    const double t_min = std::max(ry.settling_time, t_pitch);
    const auto res = att::closed_loop_wheels_min_energy(plant, x, 0.9 * t_min);
    EXPECT_EQ(res.summary.status, primer::solve::status::infeasible) << res.summary.reason;
    EXPECT_NE(res.summary.reason.find("minimum settling time"), std::string::npos) << res.summary.reason;
    const std::string stated = primer::format_number(t_min);
    EXPECT_NE(res.summary.reason.find(stated), std::string::npos) << res.summary.reason << " (expected " << stated << ")";
    EXPECT_EQ(res.solves, 1);
  }
  const vec6 x0 = fig_2_4();

  auto names = [&](const char* field, auto&& call) {
    try {
      call();
      ADD_FAILURE() << field << " accepted";
    } catch (const primer::input_error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  att::closed_loop_options opt;
  opt.sample_period = 0.0;
  names("sample_period", [&] { att::closed_loop_wheels_min_energy(plant, x0, 2.0, opt); });
  opt.sample_period = -0.1;
  names("sample_period", [&] { att::closed_loop_wheels_min_energy(plant, x0, 2.0, opt); });
  names("'T'", [&] { att::closed_loop_wheels_min_energy(plant, x0, 0.0); });
  names("'T'", [&] { att::closed_loop_wheels_min_energy(plant, x0, std::nan("")); });
  opt.sample_period = 0.05;
  opt.max_time = 2.0;
  names("max_time", [&] { att::closed_loop_wheels_min_energy(plant, x0, 3.0, opt); });
  vec6 bad = x0;
  bad(3) = std::nan("");
  names("x0[3]", [&] { att::closed_loop_wheels_min_energy(plant, bad, 2.0); });
}

}  // namespace
