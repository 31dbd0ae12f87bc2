// The nonlinear power-limited transfer (primer/transfer/nonlinear.hpp) and the Table 3.1 bodies
// (primer/transfer/bodies.hpp), seed 000_1a232b0191bd1e3e.txt section 3.10c.
//
// Independent checks: the limit of the linear theory as the orbits merge; the optimal control
// flown by another integrator (Dormand-Prince 5(4), Boost.Odeint) and the arrival orbit's
// angular-momentum and eccentricity vectors (orbit::to_state, not the solver's target curve); the
// same planar transfer in polar coordinates by the generic engine (pmp/extremal.hpp with AD
// costates, solve/optimal_control.hpp with its own linear start and multipliers); the cost's
// curvature along the target orbit against finite differences of rendezvous solves; the seed's
// printed numbers (eqs. 3.77-3.79, Table 3.1).
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/numeric/odeint.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "primer/orbit/elements.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/solve/optimal_control.hpp"
#include "primer/transfer/bodies.hpp"
#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/nonlinear.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer::transfer;
using primer::solve::status;
constexpr double pi = std::numbers::pi;

// The target orbit's state at mean anomaly m, normalised (a0 = 1, mu = 1).
vec6 target_state(const nonlinear_problem& pb, double m) {
  const auto& t = pb.target_orbit;
  const auto s = primer::orbit::to_state(
      primer::orbit::elements3{t.a / pb.initial_orbit.a, t.e, t.i, t.raan, t.argp,
                               primer::orbit::true_from_mean(m, t.e)},
      1.0);
  vec6 x;
  x << s.r, s.v;
  return x;
}

// Angular momentum and eccentricity vectors of a normalised state: the orbit's five elements
// without the singularities of the classical set.
std::pair<Eigen::Vector3d, Eigen::Vector3d> shape(const vec6& x) {
  const Eigen::Vector3d r = x.head<3>(), v = x.tail<3>();
  const Eigen::Vector3d h = r.cross(v);
  return {h, v.cross(h) - r.normalized()};
}

// The body's phase (mean anomaly at tau = 0) that puts it at mean anomaly m at tauf.
double phase_for_arrival(const nonlinear_problem& pb, double m) {
  const double n_t = std::pow(pb.target_orbit.a / pb.initial_orbit.a, -1.5);
  return m - n_t * (pb.tau0 + pb.T);
}

nonlinear_problem mars_earth(double days, double tau0, bool three_d, bool circular_earth) {
  mars_earth_setup s;
  s.T = days_to_tau(days, mars);
  s.tau0 = tau0;
  s.three_d = three_d;
  s.circular_earth = circular_earth;
  return mars_earth_problem(s);
}

// The solution's control flown from x0 by Boost.Odeint's Dormand-Prince 5(4) at 1e-12 (not the
// solver's integrator): the final state.
vec6 flown(const nonlinear_solution& s, const vec6& x0) {
  namespace odeint = boost::numeric::odeint;
  using state = std::array<double, 6>;
  state x;
  for (int k = 0; k < 6; ++k) x[k] = x0(k);
  auto sys = [&s](const state& y, state& dy, double t) {
    const Eigen::Vector3d a = s.control(t);
    const double r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2], r3 = r2 * std::sqrt(r2);
    for (int k = 0; k < 3; ++k) {
      dy[k] = y[3 + k];
      dy[3 + k] = -y[k] / r3 + a(k);
    }
  };
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_dopri5<state>()), sys, x, s.tau0,
      s.tauf, 1e-3);
  vec6 xf;
  for (int k = 0; k < 6; ++k) xf(k) = x[k];
  return xf;
}

// J = 1/2 int |a|^2 by 64 panels of 20-point Gauss-Legendre on the sampled control.
double quadrature_cost(const nonlinear_solution& s) {
  boost::math::quadrature::gauss<double, 20> gl;
  double j = 0.0;
  constexpr int panels = 64;
  const double h = (s.tauf - s.tau0) / panels;
  for (int k = 0; k < panels; ++k)
    j += gl.integrate([&s](double t) { return 0.5 * s.control(t).squaredNorm(); },
                      s.tau0 + k * h, s.tau0 + (k + 1) * h);
  return j;
}

// (a) As the target approaches the initial orbit along a fixed direction of elements (scale
// lambda), J_nonlinear / J_linear - 1 = O(lambda): halving lambda halves it.
TEST(NonlinearTransfer, TendsToTheLinearTheoryLinearlyInTheSeparation) {
  for (const auto target : {transfer_target::orbit, transfer_target::rendezvous}) {
    std::array<double, 3> err{};
    const std::array<double, 3> lambdas{0.01, 0.005, 0.0025};
    for (int k = 0; k < 3; ++k) {
      const double lam = lambdas[k];
      nonlinear_problem pb;
      pb.initial_orbit = {1.0, 0.2, 0.3, 0.4, 1.0};
      pb.target_orbit = {1.0 + lam, 0.2 + 0.5 * lam, 0.3 + 0.7 * lam, 0.4 + 2 * lam, 1.0 - 3 * lam};
      pb.T = 2.5;
      pb.tau0 = 0.9;
      pb.target = target;
      // Rendezvous: the body 4 lambda behind O's mean longitude at tauf.
      const double w = pb.target_orbit.raan + pb.target_orbit.argp;
      pb.target_phase = phase_for_arrival(pb, pb.tau0 + pb.T + 1.4 - w - 4 * lam);
      const auto s = solve_nonlinear(pb);
      ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
      err[k] = s.cost / s.linear_cost - 1.0;
    }
    for (int k = 0; k < 2; ++k) EXPECT_TRUE(primer::test::near(err[k] / err[k + 1], 2.0, 0.1));
    EXPECT_LT(std::abs(err[2]), 0.01);
  }
}

// (b) The optimal control flown by Dormand-Prince 5(4) reaches the target orbit (its angular
// momentum and eccentricity vectors from orbit::to_state) or the body's state, and J by
// Gauss-Legendre quadrature of the sampled control equals the solver's.
TEST(NonlinearTransfer, ControlFlownByAnotherIntegratorMeetsTheTerminalConditions) {
  nonlinear_problem orbit_pb = mars_earth(150.0, 2.0, true, false);
  nonlinear_problem rdv_pb = orbit_pb;
  rdv_pb.target = transfer_target::rendezvous;
  rdv_pb.target_phase = phase_for_arrival(rdv_pb, 2.9);
  for (const auto* pb : {&orbit_pb, &rdv_pb}) {
    const auto s = solve_nonlinear(*pb);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
    const vec6 x0 = s.state(s.tau0);
    const vec6 xf = flown(s, x0);
    // The start is O on Mars' orbit at tau0 (orbit::to_state), not the solver's own state.
    EXPECT_LT((x0 - target_state(*pb, 0.0)).norm(), 10.0);  // sanity: a state of order 1
    const vec6 o = [&] {
      const auto& i = pb->initial_orbit;
      const auto st = primer::orbit::to_state(
          primer::orbit::elements3{1.0, i.e, i.i, i.raan, i.argp,
                                   primer::orbit::true_from_mean(pb->tau0, i.e)},
          1.0);
      return (vec6() << st.r, st.v).finished();
    }();
    EXPECT_LT((x0 - o).norm(), 1e-14);
    if (pb->target == transfer_target::orbit) {
      const auto [h, e] = shape(xf);
      const auto [ht, et] = shape(target_state(*pb, 0.0));
      EXPECT_LT((h - ht).norm(), 1e-9);
      EXPECT_LT((e - et).norm(), 1e-9);
    } else {
      EXPECT_LT((xf - target_state(*pb, 2.9)).norm(), 1e-9);
    }
    EXPECT_TRUE(primer::test::near(quadrature_cost(s), s.cost, 1e-10));
  }
}

// The planar problem in polar coordinates (r, theta, v_r, v_t), radial and transverse control.
struct polar_problem {
  static constexpr int state_dim = 4;
  static constexpr int control_dim = 2;
  template <class S>
  Eigen::Matrix<S, 4, 1> drift(const S&, const Eigen::Matrix<S, 4, 1>& x) const {
    const S r = x(0), vr = x(2), vt = x(3);
    Eigen::Matrix<S, 4, 1> f;
    f << vr, vt / r, vt * vt / r - S(1.0) / (r * r), -vr * vt / r;
    return f;
  }
  template <class S>
  Eigen::Matrix<S, 4, 2> input(const S&, const Eigen::Matrix<S, 4, 1>&) const {
    Eigen::Matrix<S, 4, 2> b = Eigen::Matrix<S, 4, 2>::Zero();
    b(2, 0) = S(1.0);
    b(3, 1) = S(1.0);
    return b;
  }
};
// On the planar ellipse of semilatus rectum p, eccentricity e, perigee at longitude w: three
// conditions, the arrival longitude theta left free.
struct polar_orbit {
  static constexpr int count = 3;
  static constexpr int parameters = 0;
  double p = 1.0, e = 0.0, w = 0.0;
  template <class S>
  Eigen::Matrix<S, 3, 1> operator()(const S&, const Eigen::Matrix<S, 4, 1>& x,
                                    const Eigen::Matrix<S, 0, 1>&) const {
    using std::cos;
    using std::sin;
    const S c = cos(x(1) - w), s = sin(x(1) - w);
    const double k = 1.0 / std::sqrt(p);
    Eigen::Matrix<S, 3, 1> psi;
    psi << x(0) - p / (1.0 + e * c), x(2) - k * e * s, x(3) - k * (1.0 + e * c);
    return psi;
  }
};

// (b) The same planar Mars-Earth orbit transfer solved in polar coordinates by the generic
// engine: same J, same arrival point.
TEST(NonlinearTransfer, PolarCoordinatesByTheGenericEngineGiveTheSameTransfer) {
  const nonlinear_problem pb = mars_earth(150.0, 1.0, false, false);
  const auto s = solve_nonlinear(pb);
  ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
  const vec6 x0 = s.state(s.tau0);
  primer::solve::boundary_data<4> bc;
  bc.t0 = pb.tau0;
  bc.tf = pb.tau0 + pb.T;
  const double r0 = x0.head<2>().norm(), th0 = std::atan2(x0(1), x0(0));
  bc.x0 << r0, th0, x0.head<2>().dot(x0.segment<2>(3)) / r0,
      (x0(0) * x0(4) - x0(1) * x0(3)) / r0;
  const auto& t = pb.target_orbit;
  const double at = t.a / pb.initial_orbit.a;
  const polar_orbit target{at * (1 - t.e * t.e), t.e, t.raan + t.argp};
  const double inf = std::numeric_limits<double>::infinity();
  primer::pmp::box_set<2> set{{primer::pmp::scalar_law(-inf, inf, 0.0, 1.0),
                               primer::pmp::scalar_law(-inf, inf, 0.0, 1.0)}};
  const auto g = primer::solve::solve_optimal_control(polar_problem{}, set, 0.0, target, bc);
  ASSERT_EQ(g.summary.status, status::optimal) << g.summary.reason;
  EXPECT_TRUE(primer::test::near(g.solution.cost, s.cost, 1e-9));
  const auto xg = g.solution.flow.x;
  const vec6 xf = s.state(s.tauf);
  EXPECT_NEAR(std::remainder(xg(1) - std::atan2(xf(1), xf(0)), 2 * pi), 0.0, 1e-8);
}

// (c) The maximum principle: H constant, the transversality condition p_f . dX/dl = 0 and its
// equivalent H = |a(tauf)|^2 / 2, d2J/dl2 > 0 against finite differences of rendezvous solves
// at neighbouring arrival points, and (e) the rendezvous at the orbit transfer's own arrival
// point reproduces its cost.
TEST(NonlinearTransfer, MaximumPrincipleAndTransversality) {
  const nonlinear_problem pb = mars_earth(210.0, 4.0, true, false);
  const auto s = solve_nonlinear(pb);
  ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
  EXPECT_LT(s.summary.hamiltonian_drift, 1e-10 * std::abs(s.hamiltonian) + 1e-12);
  EXPECT_LT(s.transversality_residual, 1e-9);
  EXPECT_LT(s.terminal_residual, 1e-9);
  EXPECT_TRUE(primer::test::near(s.hamiltonian, 0.5 * s.control(s.tauf).squaredNorm(), 1e-8));
  for (double tau : {s.tau0, 0.5 * (s.tau0 + s.tauf), s.tauf})
    EXPECT_TRUE(primer::test::near(s.hamiltonian_at(tau), s.hamiltonian, 1e-10));
  ASSERT_GT(s.arrival_curvature, 0.0);
  const double delta = 0.01;
  std::array<double, 3> j{};
  for (int k = 0; k < 3; ++k) {
    nonlinear_problem r = pb;
    r.target = transfer_target::rendezvous;
    r.target_phase = phase_for_arrival(pb, s.arrival_mean_anomaly + (k - 1) * delta);
    const auto sr = solve_nonlinear(r);
    ASSERT_EQ(sr.summary.status, status::optimal) << sr.summary.reason;
    j[k] = sr.cost;
  }
  EXPECT_TRUE(primer::test::near(j[1], s.cost, 1e-9));
  EXPECT_GT(j[0], s.cost);
  EXPECT_GT(j[2], s.cost);
  // Central second difference: O(delta^2) relative error.
  EXPECT_TRUE(primer::test::near((j[0] - 2 * j[1] + j[2]) / (delta * delta), s.arrival_curvature,
                                 1e-3));
}

// (e) J_orbit <= J_rendezvous for every departure and arrival phase.
TEST(NonlinearTransfer, OrbitTransferNeverCostsMoreThanARendezvous) {
  const int departures = primer::test::trials(6, 2);
  for (int k = 0; k < departures; ++k) {
    const nonlinear_problem pb = mars_earth(180.0, 2 * pi * k / departures, true, false);
    const auto s = solve_nonlinear(pb);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
    for (double offset : {-0.5, 0.4}) {
      nonlinear_problem r = pb;
      r.target = transfer_target::rendezvous;
      r.target_phase = phase_for_arrival(pb, s.arrival_mean_anomaly + offset);
      const auto sr = solve_nonlinear(r);
      ASSERT_EQ(sr.summary.status, status::optimal) << sr.summary.reason;
      EXPECT_GT(sr.cost, s.cost) << "tau0 " << pb.tau0 << " offset " << offset;
    }
  }
}

// The homotopy in the boundary conditions: from the initial orbit (a = 0 solves it) it reaches the
// same Mars-Earth solution as Newton from the linear start; far from the linear regime (target
// a = 2.5 a0, T = 6) the linear start leads to a stationary point that is a maximum along the
// target orbit (d2J/dl2 < 0), which is rejected, and the homotopy gives the minimum (at a = 3,
// T = 4, tau0 = 0.5, the case before the linear start's arrival point became the minimum of the
// linear J along the target orbit, the start now leads to the minimum directly); with
// compare_homotopy the cheaper of two local minima is kept (a = 1.5 a0, T = 8).
TEST(NonlinearTransfer, HomotopyInTheBoundaryConditions) {
  const nonlinear_problem me = mars_earth(150.0, 3.0, true, false);
  nonlinear_options only_homotopy;
  only_homotopy.use_linear_start = false;
  const auto a = solve_nonlinear(me), b = solve_nonlinear(me, only_homotopy);
  ASSERT_EQ(a.summary.status, status::optimal) << a.summary.reason;
  ASSERT_EQ(b.summary.status, status::optimal) << b.summary.reason;
  EXPECT_FALSE(a.continued);
  EXPECT_TRUE(b.continued);
  EXPECT_TRUE(primer::test::near(b.cost, a.cost, 1e-10));
  EXPECT_LT((b.p0 - a.p0).norm(), 1e-8 * a.p0.norm());

  nonlinear_problem far;
  far.initial_orbit = {1.0, 0.05, 0.0, 0.0, 0.0};
  // The linear start's Newton ends at a stationary point that is not a minimum along the target
  // orbit (measured d2J/dl2 = -0.084); the homotopy finds the minimum.
  far.target_orbit = {2.5, 0.2, 0.3, 1.0, 2.0};
  far.T = 6.0;
  far.tau0 = 2.0;
  nonlinear_options direct;
  direct.allow_continuation = false;
  const auto d = solve_nonlinear(far, direct);
  EXPECT_EQ(d.summary.status, status::not_converged);
  EXPECT_LT(d.arrival_curvature, 0.0);
  const auto h = solve_nonlinear(far);
  ASSERT_EQ(h.summary.status, status::optimal) << h.summary.reason;
  EXPECT_TRUE(h.continued);
  EXPECT_GT(h.arrival_curvature, 0.0);
  EXPECT_LT(h.cost, d.cost);
  const auto [hf, ef] = shape(h.state(h.tauf));
  const auto [ht, et] = shape(target_state(far, 0.0));
  EXPECT_LT((hf - ht).norm() + (ef - et).norm(), 1e-9);
  EXPECT_LT(h.summary.hamiltonian_drift, 1e-10 * std::abs(h.hamiltonian) + 1e-12);

  far.target_orbit.a = 1.5;
  far.T = 8.0;
  far.tau0 = 0.5;
  nonlinear_options both;
  both.compare_homotopy = true;
  const auto first = solve_nonlinear(far), best = solve_nonlinear(far, both);
  ASSERT_EQ(first.summary.status, status::optimal) << first.summary.reason;
  ASSERT_EQ(best.summary.status, status::optimal) << best.summary.reason;
  EXPECT_LE(best.cost, first.cost);
  // The linear start's extremal here (J = 0.020782, J / J_lin - 1 = 0.34, 1.18 revolutions) is
  // beyond linear_trust (0.25), so the default runs the homotopy too and keeps its 0.012366.
  EXPECT_NEAR(first.cost, best.cost, 1e-9 * best.cost);
  EXPECT_LT(first.cost, 0.8 * 0.020782);
  EXPECT_GT(best.arrival_curvature, 0.0);
  std::printf("a = 1.5, T = 8: linear start J = %.10f, best of both J = %.10f\n", first.cost,
              best.cost);
}

// The angle r sweeps about the initial orbit's angular momentum over the transfer, in revolutions,
// from 4000 samples of the solution's dense state (not the solver's own sum over its steps).
double swept_revolutions(const nonlinear_solution& s) {
  const Eigen::Vector3d h = s.state(s.tau0).head<3>().cross(s.state(s.tau0).tail<3>()).normalized();
  Eigen::Vector3d prev = s.state(s.tau0).head<3>();
  double swept = 0.0;
  constexpr int n = 4000;
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d r = s.state(s.tau0 + (s.tauf - s.tau0) * k / n).head<3>();
    swept += std::atan2(h.dot(prev.cross(r)), prev.dot(r));
    prev = r;
  }
  return swept / (2 * pi);
}

// Far from the linear regime (e0 = 0.1 to a = 2, e = 0.3, argp = 2, T = 9, tau0 = 2.45; the
// linear J 6 times the nonlinear one) Newton from the linear start ends on an extremal that goes
// round once more (2.08 revolutions, dipping to r = 0.47) at ten times the cost of the 1.11-
// revolution one; that start is not trusted (linear_trust), the other starts are tried and the
// cheapest kept. Independent check: the minimum over 12 arrival points of rendezvous solves by
// the homotopy alone (a different shooting problem, fixed end point, no linear start) is not
// below the orbit solution, the rendezvous at its own arrival point costs the same, and
// rendezvous 0.05 rad either side cost more.
TEST(NonlinearTransfer, CheapestOfTheExtremalsFromSeveralStarts) {
  nonlinear_problem pb;
  pb.initial_orbit.e = 0.1;
  pb.target_orbit = {2.0, 0.3, 0.0, 0.0, 2.0};
  pb.T = 9.0;
  pb.tau0 = 2.45;
  const auto s = solve_nonlinear(pb);
  ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
  nonlinear_problem r = pb;
  r.target = transfer_target::rendezvous;
  nonlinear_options homotopy_only;
  homotopy_only.use_linear_start = false;
  auto rendezvous = [&](double m) {
    r.target_phase = phase_for_arrival(pb, m);
    const auto sr = solve_nonlinear(r, homotopy_only);
    EXPECT_EQ(sr.summary.status, status::optimal) << "arrival " << m << ": " << sr.summary.reason;
    return sr.summary.status == status::optimal ? sr.cost : std::numeric_limits<double>::infinity();
  };
  double grid = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 12; ++k) grid = std::min(grid, rendezvous(2 * pi * k / 12));
  std::printf("[ measured ] J = %.10f (%zu starts, %.4f revolutions), rendezvous grid min %.10f\n",
              s.cost, s.extremals.size(), s.revolutions, grid);
  EXPECT_LE(s.cost, grid);
  EXPECT_TRUE(primer::test::near(rendezvous(s.arrival_mean_anomaly), s.cost, 1e-9));
  EXPECT_GT(rendezvous(s.arrival_mean_anomaly - 0.05), s.cost);
  EXPECT_GT(rendezvous(s.arrival_mean_anomaly + 0.05), s.cost);
  // The cause: trusting the linear start, the extremal with one revolution more.
  nonlinear_options trusting;
  trusting.linear_trust = std::numeric_limits<double>::infinity();
  const auto t = solve_nonlinear(pb, trusting);
  ASSERT_EQ(t.summary.status, status::optimal) << t.summary.reason;
  EXPECT_FALSE(t.continued);
  EXPECT_GT(t.cost, 5 * s.cost);
  EXPECT_NEAR(swept_revolutions(t), swept_revolutions(s) + 1, 0.1);
  EXPECT_NEAR(swept_revolutions(s), s.revolutions, 1e-6);
  EXPECT_NEAR(swept_revolutions(t), t.revolutions, 1e-6);
  // Every start is reported; the solution is the cheapest certified one among them, and the
  // costly extremal is one of them.
  ASSERT_GE(s.extremals.size(), 2u);
  EXPECT_EQ(s.extremals.front().origin, "linear start");
  EXPECT_NEAR(s.extremals.front().cost, t.cost, 1e-9 * t.cost);
  for (const auto& e : s.extremals)
    if (e.status == status::optimal) EXPECT_GE(e.cost, s.cost * (1 - 1e-12)) << e.origin;
  // The common case is one start: Mars to Earth, the linear start within linear_trust.
  const auto me = solve_nonlinear(mars_earth(90.0, 2.0, true, false));
  ASSERT_EQ(me.summary.status, status::optimal) << me.summary.reason;
  EXPECT_EQ(me.extremals.size(), 1u);
}

// A rendezvous the first stages meet on the wrong revolution: from the circle r = 1 to a body on
// a = 1.2, e = 0.05, argp = 0.4 in T = 2 pi, the body 1.83 rad behind at departure. The linear
// start and the homotopy from O both end on the 0.54-revolution extremal; the continuation of the
// arrival point from the position-free optimum (0.84 revolutions) to the body one revolution on
// reaches a 1.54-revolution one a third cheaper. Independent checks: its control flown by another
// integrator meets the body (state from the elements here), its J by quadrature, and its
// revolutions by sampling; the solve without continuation returns the costlier extremal.
TEST(NonlinearTransfer, RendezvousOnTheCheaperRevolution) {
  nonlinear_problem pb;
  pb.target = transfer_target::rendezvous;
  pb.target_orbit = {1.2, 0.05, 0.0, 0.0, 0.4};
  pb.T = 2 * pi;
  pb.target_phase = -pi + 2 * pi * 5 / 24;
  const auto s = solve_nonlinear(pb);
  ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
  nonlinear_options stages_1_only;
  stages_1_only.allow_continuation = false;
  const auto natural = solve_nonlinear(pb, stages_1_only);
  ASSERT_EQ(natural.summary.status, status::optimal) << natural.summary.reason;
  const double n_t = std::pow(1.2, -1.5);
  const vec6 body = target_state(pb, pb.target_phase + n_t * pb.T);
  vec6 x0;  // the circle r = 1 in the reference plane at tau0 = 0 (perifocal axes = x, y)
  x0 << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  std::printf("[ measured ] J = %.10f (%.4f revolutions) against %.10f (%.4f) without continuation\n",
              s.cost, swept_revolutions(s), natural.cost, swept_revolutions(natural));
  EXPECT_LT((flown(s, x0) - body).norm(), 1e-8);
  EXPECT_LT((flown(natural, x0) - body).norm(), 1e-8);
  EXPECT_TRUE(primer::test::near(quadrature_cost(s), s.cost, 1e-10));
  EXPECT_LT(s.cost, 0.75 * natural.cost);
  EXPECT_NEAR(swept_revolutions(s), swept_revolutions(natural) + 1.0, 0.05);
  EXPECT_NEAR(swept_revolutions(s), s.revolutions, 1e-6);
  bool continued = false;
  for (const auto& e : s.extremals) {
    if (e.status == status::optimal) EXPECT_GE(e.cost, s.cost * (1 - 1e-12)) << e.origin;
    continued = continued || (e.origin == "arrival continuation" && e.status == status::optimal &&
                              std::abs(e.cost - s.cost) <= 1e-12 * s.cost);
  }
  EXPECT_TRUE(continued);
}

// (d) Bad input throws input_error naming the field.
TEST(NonlinearTransfer, BadInputNamesTheField) {
  using primer::test::input_error_message;
  auto field_of = [](nonlinear_problem pb) {
    try {
      solve_nonlinear(pb);
    } catch (const primer::input_error& e) {
      return e.field();
    }
    return std::string("none");
  };
  nonlinear_problem pb;
  pb.T = std::nan("");
  EXPECT_EQ(field_of(pb), "T");
  pb.T = -1.0;
  EXPECT_EQ(field_of(pb), "T");
  EXPECT_NE(input_error_message([&] { pb.validate(); }).find("'T' must be > 0, got -1"),
            std::string::npos);
  pb.T = 1.0;
  pb.tau0 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(field_of(pb), "tau0");
  pb.tau0 = 0.0;
  pb.target = static_cast<transfer_target>(7);
  EXPECT_EQ(field_of(pb), "target");
  pb.target = transfer_target::orbit;
  pb.target_orbit.e = 1.0;
  EXPECT_EQ(field_of(pb), "target_orbit.e");
  pb.target_orbit.e = 0.0;
  pb.initial_orbit.a = 0.0;
  EXPECT_EQ(field_of(pb), "initial_orbit.a");
  pb.initial_orbit.a = 1.0;
  pb.mu = -1.0;
  EXPECT_EQ(field_of(pb), "mu");
  EXPECT_NE(input_error_message([] { transfer_target_from_string("flyby"); }).find("'target'"),
            std::string::npos);
  EXPECT_EQ(transfer_target_from_string("rendezvous"), transfer_target::rendezvous);
  nonlinear_options negative_trust;
  negative_trust.linear_trust = -0.1;
  EXPECT_NE(input_error_message([&] { solve_nonlinear(nonlinear_problem{}, negative_trust); })
                .find("'linear_trust' must be >= 0"),
            std::string::npos);
  EXPECT_NE(input_error_message([] { body_by_name("venus"); }).find("'earth' or 'mars'"),
            std::string::npos);
}

// The seed's numbers: eq. 3.77 from Table 3.1, eq. 3.78's coefficients from eq. 3.74 with them,
// eq. 3.79's factor from the seed's constants.
TEST(NonlinearTransfer, SeedNumbersOfSection310c) {
  // Eq. 3.77: lambda = (a_E - a_M) / a_M, eps0 = e_M, E = e_E / e_M ~ 0 (taken as 0).
  EXPECT_NEAR((earth.a_au - mars.a_au) / mars.a_au, -0.344, 5e-4);
  EXPECT_NEAR(mars.e, 0.093, 5e-4);
  // Eq. 3.78: eq. 3.74 with eq. 3.77; printed to three decimals.
  for (double T : {0.8, 1.5, 3.0})
    for (double tau0 : {0.0, 1.0, 2.5, 4.0}) {
      elements_cost_parameters p;
      p.lambda = -0.344;
      p.eps0 = 0.093;
      p.E = 0.0;
      p.T = T;
      p.tau0 = tau0;
      const double s = std::sin(T), s2 = std::sin(T / 2);
      const double d = (5 * T - 3 * s) * (5 * T * T + 3 * T * s - 32 * s2 * s2);
      const double j378 = (0.413 * T * T - 0.133 * s * s - 0.138 * s2 * s2 -
                           0.128 * (5 * T - 3 * s) * s2 * std::cos(tau0 + T / 2) -
                           0.009 * (3 * T * s - 16 * s2 * s2) * std::cos(2 * tau0 + T)) /
                          d;
      // The printed coefficients carry 3 decimals: 0.0005 / 0.413 relative on the leading one.
      EXPECT_TRUE(primer::test::near(j378, elements_cost(p), 3e-3)) << T << " " << tau0;
    }
  // Eq. 3.79: mu^(3/2) a0^(-5/2) with mu = 1.328e20 and a0 = 1.524 AU = 2.278e11 m.
  EXPECT_NEAR(1.524 * seed_astronomical_unit, 2.278e11, 5e8);
  EXPECT_NEAR(6.670e-11 * 1.991e30, seed_mu_sun, 5e16);
  EXPECT_NEAR(cost_kw_per_kg(1.0, seed_mu_sun, 2.278e11), 0.06175, 1e-4);
  // Table 3.1 as elements: argp = w~ - raan, a in metres.
  const orbit_elements m = mars.elements(seed_astronomical_unit);
  EXPECT_NEAR(m.a, 1.5237 * 1.495e11, 1.0);
  EXPECT_NEAR((m.argp + m.raan) * 180 / pi, 335.3, 1e-12);
  // One Mars year is 2 pi in tau: 686.98 days (sidereal period) to 0.1 %.
  EXPECT_NEAR(tau_to_days(2 * pi, mars), 686.98, 0.7);
}

// Mars to Earth, the seed's section 3.10c and Figs. 3.19-3.20, against the linear theories:
// eq. 3.74 (orbital elements, printed as eq. 3.78) and the exact Tschauner-Hempel LQ solution.
// The seed claims the linear theory is within a few percent of the numerical solutions; the
// table is printed (docs/VALIDATION.md) and the claim checked for the 90-day transfer of
// Fig. 3.19 at 10 %: the element theory holds it, the Cartesian linearisation does not.
TEST(NonlinearTransfer, MarsEarthAgainstTheLinearTheory) {
  const int points = primer::test::trials(8, 2);
  for (bool three_d : {false, true})
    for (double days : {90.0, 180.0}) {
      double worst_elements = 0.0, worst_th = 0.0;
      for (int k = 0; k < points; ++k) {
        const nonlinear_problem pb = mars_earth(days, 2 * pi * k / points, three_d, true);
        const auto s = solve_nonlinear(pb);
        ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
        elements_cost_parameters p;
        p.lambda = (earth.a_au - mars.a_au) / mars.a_au;
        p.eps0 = mars.e;
        p.E = 0.0;  // the Earth circular, as in Figs. 3.19-3.20 and eq. 3.77
        p.omega_f = (earth.longitude_of_perihelion_deg - mars.longitude_of_perihelion_deg) * pi / 180;
        p.T = pb.T;
        p.tau0 = pb.tau0;
        if (three_d) {
          // The Earth's orbit seen from Mars' plane: inclination 1.850 deg, ascending node at
          // Mars' descending node, measured from Mars' perihelion.
          p.i_f = mars.i_deg * pi / 180;
          p.Omega_f = pi - pb.initial_orbit.argp;
        }
        const double je = elements_cost(p);
        worst_elements = std::max(worst_elements, std::abs(je / s.cost - 1));
        worst_th = std::max(worst_th, std::abs(s.linear_cost / s.cost - 1));
        std::printf("%s %3.0f d tau0 %.3f: J %.6f (%.5f kW/kg)  eq. 3.74 %.6f (%+.1f %%)  TH %.6f "
                    "(%+.1f %%)\n",
                    three_d ? "3-D" : "planar", days, pb.tau0, s.cost,
                    cost_kw_per_kg(s.cost, mu_sun, pb.initial_orbit.a), je,
                    100 * (je / s.cost - 1), s.linear_cost, 100 * (s.linear_cost / s.cost - 1));
      }
      if (days == 90.0) {
        EXPECT_LT(worst_elements, 0.10);
        EXPECT_GT(worst_th, 0.10);
      }
    }
}

}  // namespace
