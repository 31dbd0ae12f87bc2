// The nonlinear satellite with reaction wheels (seed 000 section 2.2): its linearisation against
// the seed's eqs. (2.4)-(2.5) (the linear wheel models' drift and input), the wheel-speed relation
// (2.3) and the total angular momentum as invariants along trajectories, and the linear optimal
// wheel controls applied open loop: on the linearised plant they must reach the origin (a check of
// the closed-form solvers by an independent RKF78 integration of the AutoDiff Jacobian), on the
// nonlinear plant the miss is measured (the seed's Fig. 2.4 example).
#include "primer/attitude/wheels_nonlinear.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "primer/attitude/detail/receding_horizon.hpp"
#include "primer/attitude/wheels_pitch.hpp"
#include "primer/attitude/wheels_roll_yaw.hpp"
#include "primer/error.hpp"
#include "support/tolerance.hpp"
#include "wheel_cases.hpp"

namespace {

namespace att = primer::attitude;
using att::vec6;
using att::vec9;
using primer::test::fig_2_4;
using primer::test::near;
using primer::test::spherical;

// The body-rate deviation of eq. (1.4) linearised: (x2 - c x3, x4 + c x1, x6).
Eigen::Vector3d linear_rate(const vec6& x, double c) { return {x(1) - c * x(2), x(3) + c * x(0), x(5)}; }

double max_abs_of(const vec6& x) { return x.lpNorm<Eigen::Infinity>(); }

// On the invariant y = k (b - L x) of eq. (2.3), the Jacobian of the plant at rest is eqs.
// (2.4)-(2.5) with the b of eqs. (2.7)-(2.8): checked against the linear wheel models' own drift
// and input at random states, rates b and controls.
TEST(WheeledBodyLinearisation, IsEquations2_4And2_5OnTheWheelSpeedRelation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uk(0.2, 3.0), uc(0.0, 0.5);
  for (int trial = 0; trial < primer::test::trials(50); ++trial) {
    const double k = uk(rng), c = uc(rng);
    const auto lin = att::linearise(spherical(k, c), 0.0);
    EXPECT_EQ(lin.f0.norm(), 0.0);
    const vec6 x(ux(rng), ux(rng), ux(rng), ux(rng), ux(rng), ux(rng));
    const Eigen::Vector3d b(ux(rng), ux(rng), ux(rng)), u(ux(rng), ux(rng), ux(rng));
    vec9 z;
    z << x, k * (b - linear_rate(x, c));
    const vec9 dz = lin.a * z + lin.b * u;
    const att::roll_yaw_wheels ry{k, c, b.head<2>()};
    const Eigen::Vector4d d4 = ry.drift(0.0, Eigen::Vector4d(x.head<4>())) + ry.input() * u.head<2>();
    const att::wheels_pitch_axis pitch{k, b(2)};
    const Eigen::Vector2d d2 = pitch.drift(0.0, Eigen::Vector2d(x.tail<2>())) + pitch.input(0.0, Eigen::Vector2d()) * u(2);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(near(dz(i), d4(i), 0.0, 16 * primer::test::eps)) << i;
    for (int i = 0; i < 2; ++i) EXPECT_TRUE(near(dz(4 + i), d2(i), 0.0, 16 * primer::test::eps)) << i;
    // The wheel rows keep y + k L x constant (eq. 2.3 differentiated).
    const vec6 dx = dz.head<6>();
    const Eigen::Vector3d drift = dz.tail<3>() + k * linear_rate(dx, c);
    EXPECT_LT(drift.norm(), 32 * primer::test::eps);
  }
}

// With the wheels' gyroscopic coupling, the Jacobian gains exactly the derived terms
// c (b2 - x4 - c x1) in x2' and -c (b1 - x2 + c x3) in x4'.
TEST(WheeledBodyLinearisation, GyroscopicCouplingAddsTheDerivedTerms) {
  const double k = 0.7, c = 0.3;
  auto plain = spherical(k, c), gyro = plain;
  gyro.gyroscopic_coupling = true;
  const auto a0 = att::linearise(plain, 0.0), a1 = att::linearise(gyro, 0.0);
  vec6 x;
  x << 0.3, -0.2, 0.5, 0.1, -0.4, 0.25;
  const Eigen::Vector3d b(0.2, -0.1, 0.05);
  vec9 z;
  z << x, k * (b - linear_rate(x, c));
  const vec9 d = (a1.a - a0.a) * z;
  EXPECT_TRUE(near(d(1), c * (b(1) - x(3) - c * x(0)), 1e-14, 1e-16));
  EXPECT_TRUE(near(d(3), -c * (b(0) - x(1) + c * x(2)), 1e-14, 1e-16));
  for (int i : {0, 2, 4, 5, 6, 7, 8}) EXPECT_EQ(d(i), 0.0) << i;
}

std::vector<att::jet_arc> random_arcs(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ud(0.1, 0.8), uu(-1.0, 1.0);
  std::vector<att::jet_arc> arcs;
  for (int j = 0; j < 4; ++j) arcs.push_back({ud(rng), Eigen::Vector3d(uu(rng), uu(rng), uu(rng))});
  return arcs;
}

// A = B = C, no gyroscopic coupling: y + k w = k w(0) along every nonlinear trajectory (eq. 2.3
// exactly, w the body rate of eq. 1.4 recomputed from the angles).
TEST(WheeledBodyPlant, KeepsEquation2_3AlongNonlinearTrajectories) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.4, 0.4);
  for (int trial = 0; trial < primer::test::trials(10); ++trial) {
    const auto plant = spherical(1.3, 0.2);
    const vec6 x0(ux(rng), ux(rng), ux(rng), ux(rng), ux(rng), ux(rng));
    att::plant_options po;
    po.sample_step = 0.2;
    const auto r = att::apply_open_loop(plant, x0, att::piecewise_constant(random_arcs(rng)), po);
    ASSERT_EQ(r.status, primer::ode::status::completed);
    const Eigen::Vector3d w0 = plant.body.body_rate(0.0, x0);
    for (std::size_t j = 0; j < r.trajectory.tau.size(); ++j) {
      const Eigen::Vector3d w = plant.body.body_rate(r.trajectory.tau[j], r.trajectory.x[j]);
      EXPECT_LT((r.wheel_speeds[j] + plant.k * (w - w0)).norm(), 1e-10) << j;
    }
  }
}

// With the gyroscopic coupling (and no external torque), the total angular momentum is constant
// in inertial space, so its magnitude in body axes is: general inertia, random voltages.
TEST(WheeledBodyPlant, ConservesTotalAngularMomentumWithGyroscopicCoupling) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ux(-0.4, 0.4), ui(0.7, 1.3);
  for (int trial = 0; trial < primer::test::trials(10); ++trial) {
    auto plant = spherical(0.8, 0.15);
    plant.gyroscopic_coupling = true;
    plant.body.inertia_b = ui(rng);
    plant.body.inertia_c = ui(rng);
    const vec6 x0(ux(rng), ux(rng), ux(rng), ux(rng), ux(rng), ux(rng));
    att::plant_options po;
    po.sample_step = 0.25;
    const auto r = att::apply_open_loop(plant, x0, att::piecewise_constant(random_arcs(rng)), po);
    ASSERT_EQ(r.status, primer::ode::status::completed);
    vec9 z0 = vec9::Zero();
    z0.head<6>() = x0;
    const double h0 = plant.angular_momentum(0.0, z0).norm();
    double max_dev = 0.0, max_wheel = 0.0;
    for (std::size_t j = 0; j < r.trajectory.tau.size(); ++j) {
      vec9 z;
      z << r.trajectory.x[j], r.wheel_speeds[j];
      max_dev = std::max(max_dev, std::abs(plant.angular_momentum(r.trajectory.tau[j], z).norm() - h0));
      max_wheel = std::max(max_wheel, r.wheel_speeds[j].norm());
    }
    EXPECT_LT(max_dev, 1e-10);
    EXPECT_GT(max_wheel, 0.1);  // the wheels did take up momentum
  }
}

// On the linearised plant (the AutoDiff Jacobian, integrated by RKF78) the linear time-optimal
// wheel controls of the Fig. 2.4 state reach the origin: an independent check of the closed-form
// wheel solvers and of the held voltage -k b after an axis settles.
TEST(WheelsOpenLoop, LinearisedPlantReachesTheOriginUnderTheLinearTimeOptimalControl) {
  const auto plant = spherical(1.0, 0.1);
  att::plant_options po;
  po.model = att::plant_model::linearised;
  // Pitch settling first with b3 = x6 = 0.05 != 0: it must then hold u3 = -k b3 (the hold
  // voltage), or the linearised plant drifts off the origin.
  vec6 quick_pitch = fig_2_4();
  quick_pitch(4) = 0.02;
  quick_pitch(5) = 0.05;
  const auto held = att::wheels_open_loop(plant, quick_pitch, att::wheels_criterion::time, 0.0, po);
  ASSERT_EQ(held.summary.status, primer::solve::status::optimal) << held.summary.reason;
  EXPECT_LT(att::wheels_pitch_time_optimal(0.02, 0.05, 1.0).settling_time, 0.5 * held.settling_time);
  EXPECT_LT(held.response.miss, 1e-9);
  const auto r = att::wheels_open_loop(plant, fig_2_4(), att::wheels_criterion::time, 0.0, po);
  ASSERT_EQ(r.summary.status, primer::solve::status::optimal) << r.summary.reason;
  EXPECT_LT(r.response.miss, 1e-9);
  EXPECT_TRUE(near(r.response.final_time, r.settling_time, 1e-14));
  // The nonlinear plant misses by more than the integration error, by far less than the angles.
  const auto nl = att::wheels_open_loop(plant, fig_2_4(), att::wheels_criterion::time);
  ASSERT_EQ(nl.summary.status, primer::solve::status::optimal);
  EXPECT_GT(nl.response.miss, 1e-6);
  EXPECT_LT(nl.response.miss, 0.02);
  // Largest distance between the nonlinear (the seed's solid) and linearised (dotted) curves.
  att::plant_options sampled = po;
  sampled.sample_step = 0.01;
  const auto lin_path = att::apply_open_loop(plant, fig_2_4(), r.program, sampled);
  sampled.model = att::plant_model::nonlinear;
  const auto nl_path = att::apply_open_loop(plant, fig_2_4(), r.program, sampled);
  ASSERT_EQ(lin_path.trajectory.tau.size(), nl_path.trajectory.tau.size());
  double gap = 0.0;
  for (std::size_t j = 0; j < nl_path.trajectory.tau.size(); ++j)
    gap = std::max(gap, (nl_path.trajectory.x[j] - lin_path.trajectory.x[j]).lpNorm<Eigen::Infinity>());
  EXPECT_GT(gap, nl.response.miss / 10);
  std::printf("Fig. 2.4: mode %s, settling %.6f (switches u1 %zu, u2 %zu, u3 %zu), linearised miss %.2e, nonlinear miss "
              "%.3e, x_final (%.2e %.2e %.2e %.2e %.2e %.2e), max |nonlinear - linearised| %.3e, %lld steps\n",
              r.mode.c_str(), r.settling_time, r.switch_times[0].size(), r.switch_times[1].size(),
              r.switch_times[2].size(), r.response.miss, nl.response.miss, nl.response.z_final(0),
              nl.response.z_final(1), nl.response.z_final(2), nl.response.z_final(3), nl.response.z_final(4),
              nl.response.z_final(5), gap, static_cast<long long>(nl.response.steps));
}

// Minimum energy (b = 0): on the linearised plant the control reaches the origin and the motors'
// input energy integrated on the plant, int u (u + y), equals the solvers' E of eq. (2.21).
TEST(WheelsOpenLoop, LinearisedPlantReproducesTheMinimumEnergy) {
  const auto plant = spherical(1.0, 0.1);
  vec6 x0;
  x0 << 0.1, 0.1 * 0.08, 0.08, -0.1 * 0.1, 0.12, 0.0;  // x2 = c x3, x4 = -c x1 (eq. 2.18)
  att::plant_options po;
  po.model = att::plant_model::linearised;
  const auto r = att::wheels_open_loop(plant, x0, att::wheels_criterion::energy, 2.0, po);
  ASSERT_EQ(r.summary.status, primer::solve::status::optimal) << r.summary.reason;
  EXPECT_LT(r.response.miss, 1e-9);
  EXPECT_TRUE(near(r.response.energy, r.linear_energy, 1e-9));
  const auto nl = att::wheels_open_loop(plant, x0, att::wheels_criterion::energy, 2.0);
  ASSERT_EQ(nl.summary.status, primer::solve::status::optimal);
  EXPECT_GT(nl.response.miss, 1e-6);
  EXPECT_LT(nl.response.miss, 0.02);
  // For A = B = C without the coupling the body rates and wheel speeds obey w' = u + y,
  // y' = -k (u + y) in body axes, linear whatever the attitude: the same voltages draw the same
  // energy on the nonlinear plant (only the kinematics of eq. 1.4 is nonlinear).
  EXPECT_TRUE(near(nl.response.energy, r.linear_energy, 1e-9));
  std::printf("energy T = 2: mode %s, linear E %.9f, linearised-plant E %.9f (miss %.2e), nonlinear-plant E %.9f "
              "(miss %.3e)\n",
              r.mode.c_str(), r.linear_energy, r.response.energy, r.response.miss, nl.response.energy, nl.response.miss);
  // Fig. 2.4's x0 (body rates b != 0, outside eq. 2.18): the exact solver's control, integrated
  // on the linearised plant, reaches the origin with the solver's E.
  const auto f = att::wheels_open_loop(plant, fig_2_4(), att::wheels_criterion::energy, 3.0, po);
  ASSERT_EQ(f.summary.status, primer::solve::status::optimal) << f.summary.reason;
  EXPECT_LT(f.response.miss, 1e-9);
  EXPECT_TRUE(near(f.response.energy, f.linear_energy, 1e-9));
  std::printf("energy T = 3 from Fig. 2.4's x0: mode %s, linear E %.9f, linearised-plant E %.9f (miss %.2e)\n",
              f.mode.c_str(), f.linear_energy, f.response.energy, f.response.miss);
}

TEST(WheelsOpenLoop, RejectsBadInput) {
  auto plant = spherical(1.0, 0.1);
  plant.k = -1.0;
  EXPECT_THROW(att::linearise(plant, 0.0), primer::input_error);
  att::plant_options po;
  po.model = att::plant_model::seed_linear;
  EXPECT_THROW(att::apply_open_loop(spherical(1.0, 0.1), fig_2_4(), att::piecewise_constant({}), po),
               primer::input_error);
}

// Bellman's principle as an independent check of the solvers with spinning wheels: along the
// linearised plant's response to the time-optimal control of a state with the wheels at rest,
// every later state (x, y), with its body rates b = L x + y / k, has the remaining time as its
// minimum time and the remaining switches as its switches. A different problem instance for
// wheels_time_optimal / wheels_pitch_time_optimal with b != eq. (2.7)'s.
TEST(WheelsClosedLoop, SpinningWheelsKeepTheRemainderOptimal) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ux(-0.15, 0.15), uf(0.1, 0.8), uk(0.5, 2.0);
  att::plant_options po;
  po.model = att::plant_model::linearised;
  po.integration.rtol = po.integration.atol = 1e-13;
  int checked = 0;
  for (int trial = 0; trial < primer::test::trials(12, 4); ++trial) {
    const auto plant = spherical(uk(rng), 0.1);
    vec6 x0;
    x0 << ux(rng), 0.3 * ux(rng), ux(rng), 0.3 * ux(rng), ux(rng), 0.3 * ux(rng);
    vec9 z0 = vec9::Zero();
    z0.head<6>() = x0;
    const auto first = att::wheels_linear_time_optimal(plant, z0, 0.0);
    ASSERT_EQ(first.summary.status, primer::solve::status::optimal) << first.summary.reason;
    const double t1 = uf(rng) * first.settling_time;
    const auto head = att::apply_open_loop(plant, z0, att::piecewise_constant(first.arcs), po, 0.0);
    ASSERT_EQ(head.status, primer::ode::status::completed);
    EXPECT_LT(head.miss, 1e-9);
    // The state at t1: the program cut at t1.
    const auto cut = att::detail::truncate(first.arcs, t1);
    const auto mid = att::apply_open_loop(plant, z0, att::piecewise_constant(cut), po, 0.0);
    ASSERT_GT(mid.z_final.tail<3>().norm(), 1e-3) << "the wheels spin at t1";
    const auto rest = att::wheels_linear_time_optimal(plant, mid.z_final, t1);
    ASSERT_EQ(rest.summary.status, primer::solve::status::optimal) << rest.summary.reason;
    EXPECT_TRUE(near(rest.settling_time, first.settling_time - t1, 1e-8)) << trial;
    // The same control from t1: compare the programs at sample instants.
    auto u_at = [](const std::vector<att::jet_arc>& arcs, double t) {
      for (const auto& a : arcs) {
        if (t < a.duration) return Eigen::Vector3d(a.u);
        t -= a.duration;
      }
      return Eigen::Vector3d(arcs.back().u);
    };
    for (double f : {0.13, 0.41, 0.77}) {
      const double t = f * rest.settling_time;
      // Away from the switches (within 1e-6 of one the two may differ).
      EXPECT_LT((u_at(rest.arcs, t) - u_at(first.arcs, t1 + t)).norm(), 1e-12) << trial << " " << f;
    }
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// The closed loop on the nonlinear wheel plant from the seed's Fig. 2.4 state brings it within
// 1e-6 of the origin; its time is the open-loop time plus at most the time to remove the
// open-loop miss (a wheel axis, |u| <= 1 against a back-EMF, settles an error a at rest in about
// 2 sqrt(a) for small k a) and one sample period.
TEST(WheelsClosedLoop, ReachesTheToleranceFromFigure24) {
  const auto plant = spherical(1.0, 0.1);
  att::closed_loop_options opt;
  opt.sample_period = 0.05;
  const auto res = att::closed_loop_wheels_time_optimal(plant, fig_2_4(), opt);
  ASSERT_EQ(res.summary.status, primer::solve::status::optimal) << res.summary.reason;
  EXPECT_LE(res.angle_error, 1e-6);
  EXPECT_LE(res.rate_error, 1e-6);
  // Independent: the applied voltages integrated again on the plant from x0 end at x_final.
  const auto again = att::apply_open_loop(plant, fig_2_4(), att::piecewise_constant(res.applied));
  ASSERT_EQ(again.status, primer::ode::status::completed);
  EXPECT_LT((again.z_final.head<6>() - res.x_final).norm(), 1e-8);
  EXPECT_TRUE(near(again.energy, res.energy, 1e-8));
  EXPECT_LE(max_abs_of(again.z_final.head<6>()), 2e-6);
  const auto open = att::wheels_open_loop(plant, fig_2_4(), att::wheels_criterion::time);
  EXPECT_TRUE(near(res.open_loop_settling_time, open.settling_time, 1e-12));
  EXPECT_TRUE(near(res.open_loop_miss, open.response.miss, 1e-9));
  EXPECT_GT(res.time, 0.9 * res.open_loop_settling_time);
  EXPECT_LT(res.time, res.open_loop_settling_time + 2.0 * std::sqrt(res.open_loop_miss) + opt.sample_period);
  EXPECT_GE(res.exact_finishes, 1);
  for (const auto& a : res.applied)
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(a.u(i)), 1.0) << a.u.transpose();
  std::printf("wheels closed loop (Fig. 2.4): time %.6f (open loop %.6f, miss %.3e), energy %.6f (open loop %.6f), "
              "%d solves, %d finishes, error %.2e / %.2e\n",
              res.time, res.open_loop_settling_time, res.open_loop_miss, res.energy, res.open_loop_energy, res.solves,
              res.exact_finishes, res.angle_error, res.rate_error);
}

TEST(WheelsClosedLoop, NamesTheFieldOfBadInput) {
  att::closed_loop_options opt;
  opt.sample_period = 0.0;
  EXPECT_THROW(att::closed_loop_wheels_time_optimal(spherical(1.0, 0.1), fig_2_4(), opt), primer::input_error);
  vec6 bad = fig_2_4();
  bad(2) = std::nan("");
  try {
    att::closed_loop_wheels_time_optimal(spherical(1.0, 0.1), bad);
    FAIL() << "NaN accepted";
  } catch (const primer::input_error& e) {
    EXPECT_NE(std::string(e.what()).find("x0[2]"), std::string::npos) << e.what();
  }
  // A pitch rate beyond the back-EMF limit |k b3| < 1 is infeasible, with the reason.
  vec6 fast = fig_2_4();
  fast(5) = 1.5;
  const auto r = att::closed_loop_wheels_time_optimal(spherical(1.0, 0.1), fast);
  EXPECT_EQ(r.summary.status, primer::solve::status::not_converged);
  EXPECT_NE(r.summary.reason.find("unreachable"), std::string::npos) << r.summary.reason;
}

}  // namespace
