// Minimum-fuel limited-thrust transfers between coplanar orbits (thrust/orbit_transfer.hpp), each
// against an independent computation: the found control integrated again by RKF78 on the
// equations of motion (3.7) written out here, the coasts against the closed form of seed
// section 7 (coast.hpp), the impulsive bound by vis-viva, feasible perturbations of the found
// steering (terminal conditions restored by Newton on the switch times, no costate used) that
// must burn longer, and the seed's transversality conditions evaluated from their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "primer/ode/integrator.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/orbit_transfer.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using vec5 = Eigen::Matrix<double, 5, 1>;
constexpr double pi = std::numbers::pi;

// Hohmann between circles r1 < r2 by vis-viva, written out independently of the library.
double hohmann(double r1, double r2) {
  const double v1 = 1 / std::sqrt(r1), v2 = 1 / std::sqrt(r2);
  const double vp = std::sqrt(2 / r1 - 2 / (r1 + r2)), va = std::sqrt(2 / r2 - 2 / (r1 + r2));
  return (vp - v1) + (v2 - va);
}

orbit_transfer_problem circles(double a) {
  orbit_transfer_problem p;
  p.engine = {a, 1.0};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(1.5);
  return p;
}

const orbit_transfer_solution& circle_solution() {
  static const orbit_transfer_solution s = solve_orbit_transfer(circles(0.1));
  return s;
}

// The state and costate of a solution at t (z = [x; p]).
Eigen::Matrix<double, 10, 1> at(const orbit_transfer_solution& s, double t) {
  return s.extremal.flow.state(std::clamp(t, 0.0, s.duration));
}

// The thrust direction of the solution at t: the primer (p_u_r, p_u_theta) / |.|, eq. (3.4).
Eigen::Vector2d direction(const orbit_transfer_solution& s, double t, double dpsi = 0.0) {
  const auto z = at(s, t);
  const double psi = std::atan2(z(5 + polar::u_r), z(5 + polar::u_theta)) + dpsi;
  return {std::sin(psi), std::cos(psi)};
}

// Equations of motion (3.7) with full thrust along `dir` (or coasting), integrated by RKF78.
template <class Dir>
vec5 fly(vec5 x, double t0, double t1, bool thrust, double a, double c, Dir&& dir) {
  if (t1 <= t0) return x;
  auto rhs = [&](double t, const vec5& y, vec5& dy) {
    const double r = y(0), ur = y(2), ut = y(3), mu = y(4);
    const Eigen::Vector2d d = thrust ? Eigen::Vector2d(dir(t)) : Eigen::Vector2d::Zero();
    dy << ur, ut / r, ut * ut / r - 1 / (r * r) + mu * a * d(0), -ur * ut / r + mu * a * d(1),
        thrust ? mu * mu * a / c : 0.0;
  };
  ode::options o;
  o.rtol = o.atol = 1e-13;
  return ode::integrate<5>(rhs, t0, x, t1, o).x;
}

// Flies the solution's burns with steering dir(t) and burn intervals `times` (start, end pairs).
template <class Dir>
vec5 fly_program(const orbit_transfer_solution& s, const std::vector<double>& times, double a,
                 double c, Dir&& dir) {
  vec5 x = s.x0;
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < times.size(); k += 2) {
    x = fly(x, t, times[k], false, a, c, dir);
    x = fly(x, times[k], times[k + 1], true, a, c, dir);
    t = times[k + 1];
  }
  return x;
}

std::vector<double> burn_times(const orbit_transfer_solution& s) {
  std::vector<double> t;
  for (const auto& b : s.burns) {
    t.push_back(b.start);
    t.push_back(b.end);
  }
  return t;
}

void expect_pmp_checks(const orbit_transfer_solution& s) {
  EXPECT_LE(s.summary.residual_norm, 1e-9);
  EXPECT_LE(s.checks.hamiltonian_drift, 1e-10);
  EXPECT_LE(s.checks.max_condition_violation, 1e-12);
  EXPECT_LE(s.checks.switching_residual, 1e-9);
}

// Circle to circle: the solver finds by itself two burns separated by a coast, with the PMP
// evidence; the seed's switching function Hbar_1 (3.5), evaluated here from the multipliers
// (Mayer lambda_mu = p_mu - 1/mu^2, see the header), has the sign of the throttle (3.6) at every
// sampled point, and vanishes at the switches.
TEST(OrbitTransfer, CircleToCircleFindsThrustCoastThrust) {
  const auto& s = circle_solution();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  ASSERT_EQ(s.burns.size(), 2u);
  EXPECT_EQ(s.burns[0].start, 0.0);
  // The coast between is about half the transfer ellipse's period (pi * 1.25^1.5 = 4.39).
  EXPECT_GT(s.burns[1].start - s.burns[0].end, 3.0);
  EXPECT_EQ(s.switch_times.size(), 2u);
  expect_pmp_checks(s);
  EXPECT_LE(std::abs(s.checks.hamiltonian), 1e-9);  // duration free (3.21)
  EXPECT_EQ(s.checks.lambda_theta, 0.0);            // angle free (3.19)
  // delta-v of the burns adds up to c ln(M0 / Mf).
  EXPECT_TRUE(near(s.burns[0].delta_v + s.burns[1].delta_v, s.delta_v, 1e-12));
  EXPECT_TRUE(near(s.delta_v, -std::log(s.final_mass), 1e-12));  // c = 1
  const double c = 1.0;
  int on = 0, off = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = s.duration * k / 400;
    const auto z = at(s, t);
    vec5 x = z.head<5>(), lam = z.tail<5>();
    lam(polar::mu) -= 1 / (x(polar::mu) * x(polar::mu));
    const double h1 = polar_h1_max(x, lam, c);
    bool burning = false;
    for (const auto& b : s.burns) burning = burning || (t > b.start && t < b.end);
    if (std::abs(h1) < 1e-9) continue;
    EXPECT_EQ(burning, h1 > 0) << "t = " << t << " Hbar_1 = " << h1;
    (burning ? on : off)++;
  }
  EXPECT_GT(on, 20);
  EXPECT_GT(off, 200);
  for (const double ts : s.switch_times) {
    const auto z = at(s, ts);
    vec5 x = z.head<5>(), lam = z.tail<5>();
    lam(polar::mu) -= 1 / (x(polar::mu) * x(polar::mu));
    EXPECT_LE(std::abs(polar_h1_max(x, lam, c)), 1e-9) << ts;
  }
}

// The found control flown again: thrust along the primer during the burns, eq. (3.4), on the
// equations of motion integrated here; the target circle is reached.
TEST(OrbitTransfer, FoundControlReachesTheTargetWhenIntegratedIndependently) {
  const auto& s = circle_solution();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  const vec5 x = fly_program(s, burn_times(s), 0.1, 1.0, [&](double t) { return direction(s, t); });
  EXPECT_LE(std::abs(x(polar::r) - 1.5), 1e-8);
  EXPECT_LE(std::abs(x(polar::u_r)), 1e-8);
  EXPECT_LE(std::abs(x(polar::u_theta) - 1 / std::sqrt(1.5)), 1e-8);
  EXPECT_TRUE(near(1 / x(polar::mu), s.final_mass, 1e-10));
  // Mass: 1/mu falls linearly at a / c while burning.
  const double burning = s.burns[0].end - s.burns[0].start + s.burns[1].end - s.burns[1].start;
  EXPECT_TRUE(near(s.final_mass, 1 - 0.1 * burning, 1e-12));
}

// The coast between the burns against the closed-form coast of seed section 7 (coast.hpp),
// state and multipliers.
TEST(OrbitTransfer, CoastArcMatchesTheClosedFormCoast) {
  const auto& s = circle_solution();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  const double t0 = s.burns[0].end, t1 = s.burns[1].start;
  polar_point p;
  p.t = t0;
  const auto z0 = at(s, t0);
  p.x = z0.head<5>();
  p.lambda = z0.tail<5>();
  p.H = s.checks.hamiltonian;
  const polar_point q = coast_at(coast_elements_of(p), t1);
  const auto z1 = at(s, t1);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(q.x(k), z1(k), 1e-9) << k;
    EXPECT_NEAR(q.lambda(k), z1(5 + k), 1e-9) << k;
  }
}

// The primer of the impulsive start, eq. (7.28) with P0 = e/2, R0 = (e^2 - 2)/2: horizontal and of
// unit length at both apses, shorter between, and the closed form agrees with a numerical coast.
TEST(OrbitTransfer, HohmannPrimerClosedForm) {
  const double r1 = 1.0, r2 = 1.5, e = (r2 - r1) / (r2 + r1), k = std::sqrt(2 * r1 * r2 / (r1 + r2));
  for (const double f : {0.0, pi}) {
    const Eigen::Vector3d l = hohmann_primer(e, k, f);
    EXPECT_NEAR(l(1), 0.0, 1e-15);
    EXPECT_NEAR(l(2), 1.0, 1e-15);
  }
  for (int i = 1; i < 20; ++i) EXPECT_LT(hohmann_primer(e, k, pi * i / 20).tail<2>().norm(), 1.0);
  polar_point p;
  p.x << r1, 0, 0, k / r1, 1;
  const Eigen::Vector3d l0 = hohmann_primer(e, k, 0.0);
  p.lambda << l0(0), 0, l0(1), l0(2), 0;
  EXPECT_NEAR(polar_h0(p.x, p.lambda), 0.0, 1e-15);  // H = 0: duration free
  const double half = pi * std::pow(0.5 * (r1 + r2), 1.5);
  const auto n = integrate_coast(p, half);
  const Eigen::Vector3d lpi = hohmann_primer(e, k, pi);
  EXPECT_NEAR(n.point.x(polar::r), r2, 1e-12);
  EXPECT_NEAR(n.point.lambda(polar::r), lpi(0), 1e-11);
  EXPECT_NEAR(n.point.lambda(polar::u_r), lpi(1), 1e-11);
  EXPECT_NEAR(n.point.lambda(polar::u_theta), lpi(2), 1e-11);
  EXPECT_TRUE(near(hohmann_delta_v(r1, r2), hohmann(r1, r2), 1e-14));
}

// The high-thrust limit: delta-v falls with a towards Hohmann's and never below it.
TEST(OrbitTransfer, HighThrustLimitTendsToHohmann) {
  const double dv_h = hohmann(1.0, 1.5);
  const std::vector<double> a_values{0.05, 0.2, 1.0, 2.0, 5.0, 10.0, 20.0};
  const auto rows = high_thrust_table(circles(0.1), a_values);
  ASSERT_EQ(rows.size(), a_values.size());
  double previous = 1e9;
  for (const auto& row : rows) {
    ASSERT_EQ(row.status, solve::status::optimal) << row.a;
    EXPECT_EQ(row.burns, 2) << row.a;
    EXPECT_GT(row.delta_v, dv_h) << row.a;
    EXPECT_LT(row.delta_v, previous) << row.a;
    previous = row.delta_v;
  }
  // The gap shrinks like 1/a^2 (burn arcs ~ 1/a, the loss ~ arc^2): by 25 from a = 0.2 to 1 and
  // from a = 2 to 10, by 4 from a = 10 to 20.
  auto gap = [&](int i) { return rows[i].delta_v - dv_h; };
  EXPECT_GT(gap(1) / gap(2), 20.0);
  EXPECT_LT(gap(1) / gap(2), 30.0);
  EXPECT_GT(gap(3) / gap(5), 24.0);
  EXPECT_LT(gap(3) / gap(5), 26.0);
  EXPECT_GT(gap(5) / gap(6), 3.9);
  EXPECT_LT(gap(5) / gap(6), 4.1);
  EXPECT_LT(gap(2), 1e-5);
  EXPECT_LT(gap(6), 5e-9);
}

// At a = 10 the burns span half a degree and about 0.4 degree: the solution (reached with the
// switch times as unknowns) passes the PMP checks, the seed's Hbar_1 (3.5) from the multipliers
// has the sign of the throttle at the burns' midpoints and along the coast, and the control flown
// on the equations of motion integrated here reaches the target circle; likewise with the duration
// or the polar angle fixed.
TEST(OrbitTransfer, HighThrustSolutionCheckedIndependently) {
  const double a = 10.0, c = 1.0;
  const auto s = solve_orbit_transfer(circles(a));
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  ASSERT_EQ(s.burns.size(), 2u);
  expect_pmp_checks(s);
  EXPECT_LE(std::abs(s.checks.hamiltonian), 1e-9);
  EXPECT_LT(s.burns[0].end - s.burns[0].start, 0.01);  // ~ (1 - e^-dv1) c / a
  auto h1_at = [&](double t) {
    const auto z = at(s, t);
    vec5 x = z.head<5>(), lam = z.tail<5>();
    lam(polar::mu) -= 1 / (x(polar::mu) * x(polar::mu));
    return polar_h1_max(x, lam, c);
  };
  for (const auto& b : s.burns) EXPECT_GT(h1_at(0.5 * (b.start + b.end)), 0.0);
  for (int k = 1; k < 100; ++k) {
    const double t = s.burns[0].end + (s.burns[1].start - s.burns[0].end) * k / 100;
    EXPECT_LT(h1_at(t), 0.0) << t;
  }
  for (const double ts : s.switch_times) EXPECT_LE(std::abs(h1_at(ts)), 1e-9) << ts;
  const vec5 x = fly_program(s, burn_times(s), a, c, [&](double t) { return direction(s, t); });
  EXPECT_LE(std::abs(x(polar::r) - 1.5), 1e-10);
  EXPECT_LE(std::abs(x(polar::u_r)), 1e-10);
  EXPECT_LE(std::abs(x(polar::u_theta) - 1 / std::sqrt(1.5)), 1e-10);
  const double burning = s.burns[0].end - s.burns[0].start + s.burns[1].end - s.burns[1].start;
  EXPECT_TRUE(near(s.final_mass, 1 - a / c * burning, 1e-12));
  // The thrust continuation from the one-radian start (forced) ends on the same solution.
  const auto tc = solve_orbit_transfer(circles(a), {.thrust_continuation_only = true});
  ASSERT_EQ(tc.summary.status, solve::status::optimal) << tc.summary.reason;
  bool continued = false;
  for (const auto& st : tc.stages) continued = continued || st.find("thrust continuation") != std::string::npos;
  EXPECT_TRUE(continued);
  EXPECT_TRUE(near(tc.final_mass, s.final_mass, 1e-12));
  EXPECT_NEAR(tc.burns[1].end, s.burns[1].end, 1e-9);
  // The duration fixed at 0.95 of the free optimum's, or the polar angle 0.2 rad below its: more
  // fuel, the constraint met, and the flown control reaches the circle.
  for (const bool fixed_time : {true, false}) {
    orbit_transfer_problem p = circles(a);
    if (fixed_time) p.duration = 0.95 * s.duration;
    else p.polar_angle = s.polar_angle - 0.2;
    const auto f = solve_orbit_transfer(p);
    ASSERT_EQ(f.summary.status, solve::status::optimal) << fixed_time << ": " << f.summary.reason;
    expect_pmp_checks(f);
    EXPECT_GT(f.delta_v, s.delta_v + 1e-3) << fixed_time;
    if (fixed_time) EXPECT_NEAR(f.duration, 0.95 * s.duration, 1e-12);
    else EXPECT_NEAR(f.polar_angle, s.polar_angle - 0.2, 1e-9);
    const vec5 xf = fly_program(f, burn_times(f), a, c, [&](double t) { return direction(f, t); });
    EXPECT_LE(std::abs(xf(polar::r) - 1.5), 1e-9) << fixed_time;
    EXPECT_LE(std::abs(xf(polar::u_r)), 1e-9) << fixed_time;
    EXPECT_LE(std::abs(xf(polar::u_theta) - 1 / std::sqrt(1.5)), 1e-9) << fixed_time;
  }
}

// A feasible neighbour of the found control: the steering angle perturbed by the smooth bump
// delta sin(pi (t - ws) / (we - ws)) on burn `which`, the terminal circle rb restored by
// Gauss-Newton (minimum-norm steps when there are more free switch times than the three terminal
// conditions) on every switch time but the first burn's start (finite-difference Jacobian), flown on the
// equations of motion above. Returns the change of the total burn time (the final mass is
// 1 - (a/c) x burn time), or NaN when the terminal miss stays above 1e-8.
double neighbour_burn_increase(const orbit_transfer_solution& s, double a, double c, double rb, int which,
                               double delta) {
  const std::vector<double> t_opt = burn_times(s);
  auto total = [](const std::vector<double>& t) {
    double b = 0.0;
    for (std::size_t k = 0; k + 1 < t.size(); k += 2) b += t[k + 1] - t[k];
    return b;
  };
  const double ws = t_opt[2 * which], we = t_opt[2 * which + 1];
  auto dir = [&](double t) {
    const double bump = (t > ws && t < we) ? delta * std::sin(pi * (t - ws) / (we - ws)) : 0.0;
    return direction(s, t, bump);
  };
  const int m = static_cast<int>(t_opt.size()) - 1;  // free switch times
  auto times = [&](const Eigen::VectorXd& v) {
    std::vector<double> t{t_opt[0]};
    for (int k = 0; k < m; ++k) t.push_back(v(k));
    return t;
  };
  auto miss = [&](const Eigen::VectorXd& v) {
    const vec5 x = fly_program(s, times(v), a, c, dir);
    return Eigen::Vector3d(x(polar::r) - rb, x(polar::u_r), x(polar::u_theta) - 1 / std::sqrt(rb));
  };
  Eigen::VectorXd v(m);
  for (int k = 0; k < m; ++k) v(k) = t_opt[k + 1];
  // The best iterate is kept: below about 1e-8 the miss jitters with the flight's event location
  // and the finite-difference steps no longer converge monotonically.
  Eigen::VectorXd best = v;
  double best_miss = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 8; ++it) {
    const Eigen::Vector3d e = miss(v);
    if (e.norm() < best_miss) {
      best_miss = e.norm();
      best = v;
    }
    if (e.norm() < 1e-10) break;
    Eigen::MatrixXd J(3, m);
    for (int j = 0; j < m; ++j) {
      Eigen::VectorXd vp = v;
      vp(j) += 1e-6;  // above the integrator's noise (~1e-12 in the miss)
      J.col(j) = (miss(vp) - e) / 1e-6;
    }
    v -= J.transpose() * (J * J.transpose()).partialPivLu().solve(e);
  }
  if (!(best_miss < 1e-8)) return std::numeric_limits<double>::quiet_NaN();
  return total(times(best)) - total(t_opt);
}

// Feasible neighbours of the found control (neighbour_burn_increase): each burns longer, by a
// second-order amount.
TEST(OrbitTransfer, FeasibleNeighboursBurnLonger) {
  const auto& s = circle_solution();
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  for (const int which : {0, 1}) {
    double increase[2];
    for (const double delta : {0.05, -0.05}) {
      const double d = neighbour_burn_increase(s, 0.1, 1.0, 1.5, which, delta);
      ASSERT_TRUE(std::isfinite(d)) << which << " " << delta;
      std::printf("bump %g on burn %d: burn time +%.3e\n", delta, which + 1, d);
      EXPECT_GT(d, 1e-6) << "burn " << which << " bump " << delta;
      EXPECT_LT(d, 1e-2) << "burn " << which << " bump " << delta;
      increase[delta > 0 ? 0 : 1] = d;
    }
    // Stationary: the increase is even in the bump's sign (no first-order term).
    EXPECT_LT(std::abs(increase[0] - increase[1]), 0.05 * increase[0]) << which;
  }
}

// An elliptic target given by apocenter and pericenter, and the same orbit by energy and angular
// momentum (3.12)-(3.13): the same solution; the arrival conditions (3.14)-(3.15) met by the
// independently flown control, and the transversality condition (3.24) H0(b) = 0 evaluated as the
// determinant of [lambda; grad c3; grad c4] from its definition.
TEST(OrbitTransfer, EllipticTarget) {
  orbit_transfer_problem p = circles(0.1);
  p.target_orbit = orbit_spec::apsides(1.8, 1.4);
  const auto s = solve_orbit_transfer(p);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  EXPECT_EQ(s.burns.size(), 2u);
  expect_pmp_checks(s);
  const double q = -1 / 3.2, k = std::sqrt(2 * 1.8 * 1.4 / 3.2);
  const vec5 x = fly_program(s, burn_times(s), 0.1, 1.0, [&](double t) { return direction(s, t); });
  EXPECT_NEAR(0.5 * (x(2) * x(2) + x(3) * x(3)) - 1 / x(0), q, 1e-8);
  EXPECT_NEAR(x(0) * x(3), k, 1e-8);
  const auto zb = at(s, s.duration);
  Eigen::Matrix3d M;
  M << zb(5 + polar::r), zb(5 + polar::u_r), zb(5 + polar::u_theta),  // lambda
      1 / (zb(0) * zb(0)), zb(2), zb(3),                                // grad c3 in (r, u_r, u_theta)
      zb(3), 0, zb(0);                                                  // grad c4
  EXPECT_NEAR(M.determinant(), 0.0, 1e-10);
  // Apocenter raised at the second burn: arrival near the target's apocenter.
  EXPECT_NEAR(zb(0), 1.8, 0.05);
  orbit_transfer_problem p2 = p;
  p2.target_orbit = orbit_spec::from_energy_momentum(q, k);
  const auto s2 = solve_orbit_transfer(p2);
  ASSERT_EQ(s2.summary.status, solve::status::optimal) << s2.summary.reason;
  EXPECT_TRUE(near(s2.final_mass, s.final_mass, 1e-10));
}

// Departure point free on an elliptic orbit: (3.23) H0(a) = 0 holds at the departure point found,
// the first burn is around the departure pericentre, and the flown control reaches the circle.
TEST(OrbitTransfer, EllipticDepartureWithFreePoint) {
  orbit_transfer_problem p = circles(0.1);
  p.initial_orbit = orbit_spec::apsides(1.2, 1.0);
  p.target_orbit = orbit_spec::circle(1.6);
  const auto s = solve_orbit_transfer(p);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  EXPECT_EQ(s.burns.size(), 2u);
  expect_pmp_checks(s);
  const auto za = at(s, 0.0);
  EXPECT_NEAR(polar_h0(vec5(za.head<5>()), vec5(za.tail<5>())), 0.0, 1e-10);
  EXPECT_LT(s.departure_true_anomaly, 0.0);
  EXPECT_GT(s.departure_true_anomaly, -pi / 2);
  const vec5 x = fly_program(s, burn_times(s), 0.1, 1.0, [&](double t) { return direction(s, t); });
  EXPECT_NEAR(x(0), 1.6, 1e-8);
  EXPECT_NEAR(x(2), 0.0, 1e-8);
  // Less fuel than from the circle of the departure pericentre (it starts with more energy).
  orbit_transfer_problem pc = p;
  pc.initial_orbit = orbit_spec::circle(1.0);
  EXPECT_GT(s.final_mass, solve_orbit_transfer(pc).final_mass);
}

// A prescribed duration (3.28) or polar angle (3.26) other than the free optimum's costs fuel,
// and is met; H or lambda_theta is then a nonzero constant.
TEST(OrbitTransfer, FixedDurationAndAngleCostMore) {
  const auto& free = circle_solution();
  ASSERT_EQ(free.summary.status, solve::status::optimal) << free.summary.reason;
  orbit_transfer_problem p = circles(0.1);
  p.duration = 0.95 * free.duration;
  const auto st = solve_orbit_transfer(p);
  ASSERT_EQ(st.summary.status, solve::status::optimal) << st.summary.reason;
  EXPECT_TRUE(near(st.duration, 0.95 * free.duration, 1e-14));
  EXPECT_LT(st.final_mass, free.final_mass);
  EXPECT_GT(std::abs(st.checks.hamiltonian), 1e-6);
  expect_pmp_checks(st);
  orbit_transfer_problem pa = circles(0.1);
  pa.polar_angle = free.polar_angle - 0.2;
  const auto sa = solve_orbit_transfer(pa);
  ASSERT_EQ(sa.summary.status, solve::status::optimal) << sa.summary.reason;
  EXPECT_NEAR(sa.polar_angle, free.polar_angle - 0.2, 1e-9);
  EXPECT_LT(sa.final_mass, free.final_mass);
  EXPECT_GT(std::abs(sa.checks.lambda_theta), 1e-6);
  EXPECT_LE(std::abs(sa.checks.hamiltonian), 1e-9);
  expect_pmp_checks(sa);
}

// Lowering from the circle 1.5 to 1: the start's retrograde impulses; two braking burns (thrust
// against the motion, cos psi < 0), more delta-v than Hohmann's, the target reached when flown.
// A fixed departure point on the circle r = 1 (theta = 0.3) gives the circle's solution.
TEST(OrbitTransfer, LoweringAndFixedDeparturePoint) {
  orbit_transfer_problem p = circles(0.1);
  p.initial_orbit = orbit_spec::circle(1.5);
  p.target_orbit = orbit_spec::circle(1.0);
  const auto s = solve_orbit_transfer(p);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  ASSERT_EQ(s.burns.size(), 2u);
  expect_pmp_checks(s);
  EXPECT_GT(s.delta_v, hohmann(1.0, 1.5));
  for (const auto& b : s.burns) EXPECT_LT(direction(s, 0.5 * (b.start + b.end))(1), -0.9);
  const vec5 x = fly_program(s, burn_times(s), 0.1, 1.0, [&](double t) { return direction(s, t); });
  EXPECT_NEAR(x(polar::r), 1.0, 1e-8);
  EXPECT_NEAR(x(polar::u_theta), 1.0, 1e-8);
  orbit_transfer_problem f = circles(0.1);
  f.initial_state = departure_state{1.0, 0.3, 0.0, 1.0};
  const auto sf = solve_orbit_transfer(f);
  ASSERT_EQ(sf.summary.status, solve::status::optimal) << sf.summary.reason;
  EXPECT_TRUE(near(sf.final_mass, circle_solution().final_mass, 1e-10));
  EXPECT_EQ(sf.x0(polar::theta), 0.3);
}

TEST(OrbitTransfer, BadInputNamesTheField) {
  using primer::test::input_error_message;
  orbit_transfer_problem p = circles(0.0);
  EXPECT_NE(input_error_message([&] { solve_orbit_transfer(p); }).find("'a' must be > 0, got 0"),
            std::string::npos);
  p = circles(0.1);
  p.target_orbit = orbit_spec::apsides(1.2, 1.5);
  EXPECT_NE(input_error_message([&] { solve_orbit_transfer(p); })
                .find("'target_orbit.pericenter' must be <= the apocenter 1.2, got 1.5"),
            std::string::npos);
  p = circles(0.1);
  p.initial_orbit = orbit_spec::from_energy_momentum(std::nan(""), 1.0);
  EXPECT_NE(input_error_message([&] { solve_orbit_transfer(p); }).find("initial_orbit.energy"),
            std::string::npos);
  p = circles(0.1);
  p.duration = -1.0;
  EXPECT_NE(input_error_message([&] { solve_orbit_transfer(p); }).find("'duration'"), std::string::npos);
  p = circles(0.1);
  p.engine.c = std::nan("");
  EXPECT_NE(input_error_message([&] { solve_orbit_transfer(p); }).find("'c'"), std::string::npos);
}

// ---- criterion energy and the energy-to-fuel homotopy -----------------------------------------

orbit_transfer_problem energy_circles(double a, double c, double r2, double T) {
  orbit_transfer_problem p;
  p.criterion = transfer_criterion::energy;
  p.engine = {a, c};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(r2);
  p.duration = T;
  return p;
}

// The energy-optimal control of a solution at t, from its costate by the maximiser written out
// here: |u| = min(max(sigma, 0), a) with sigma = mu |p_u| + mu^2 p_mu / c (the coefficient of |u|
// in H; l2 = 1), along the primer p_u, eq. (3.4).
Eigen::Vector2d energy_control(const orbit_transfer_solution& s, double t, double a, double c) {
  const auto z = at(s, t);
  const Eigen::Vector2d pu(z(5 + polar::u_r), z(5 + polar::u_theta));
  const double mu = z(polar::mu);
  const double sigma = mu * pu.norm() + mu * mu * z(5 + polar::mu) / c;
  return std::min(std::max(sigma, 0.0), a) * pu.normalized();
}

// Flies (3.7) with that control from the solution's departure and integrates (1/2) |u|^2 beside
// it (RKF78 at 1e-12), piece by piece between the ends of the saturated arcs (where |u| has a
// kink, which the embedded error estimate does not see): the state at the end and the energy.
std::pair<vec5, double> fly_energy(const orbit_transfer_solution& s, double a, double c) {
  using vec6 = Eigen::Matrix<double, 6, 1>;
  auto rhs = [&](double t, const vec6& y, vec6& dy) {
    const double r = y(0), ur = y(2), ut = y(3), mu = y(4);
    const Eigen::Vector2d u = energy_control(s, t, a, c);
    dy << ur, ut / r, ut * ut / r - 1 / (r * r) + mu * u(0), -ur * ut / r + mu * u(1), mu * mu * u.norm() / c,
        0.5 * u.squaredNorm();
  };
  vec6 y0;
  y0 << s.x0, 0.0;
  ode::options o;
  o.rtol = o.atol = 1e-12;
  std::vector<double> cuts{0.0};
  for (const auto& b : s.saturated_arcs)
    for (const double t : {b.start, b.end})
      if (t > cuts.back()) cuts.push_back(t);
  if (s.duration > cuts.back()) cuts.push_back(s.duration);
  vec6 y = y0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) y = ode::integrate<6>(rhs, cuts[k], y, cuts[k + 1], o).x;
  return {y.head<5>(), y(5)};
}

// Energy between the circles 1 and 1.5 in T = 4.5 with |u| <= 0.1: the control found, flown again
// on (3.7) by the test's own integration, reaches the target circle, and its (1/2) int |u|^2
// integrated beside the flight is the reported cost; the thrust saturates on the reported arcs
// and nowhere else, and never cuts off.
TEST(OrbitTransfer, EnergyCostIsTheIntegralOfTheFlownControl) {
  const double a = 0.1, c = 1.0;
  const auto s = solve_orbit_transfer(energy_circles(a, c, 1.5, 4.5));
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  // The primer turns fast where it is short (|p_u| ~ 8e-3 near t = 2): the engine's propagation at
  // rtol 1e-12 drifts H by 1.9e-9 here (2e-10 at 1e-13, measured), and the flown state below
  // differs from it by up to 6e-7 (1.3e-7 with the engine at 1e-13).
  EXPECT_LE(s.summary.residual_norm, 1e-9);
  EXPECT_LE(s.checks.hamiltonian_drift, 1e-8);
  EXPECT_LE(s.checks.max_condition_violation, 1e-12);
  EXPECT_LE(s.checks.switching_residual, 1e-9);
  EXPECT_TRUE(near(s.duration, 4.5, 1e-15));
  ASSERT_EQ(s.burns.size(), 1u);  // thrust on throughout (sigma >= 0)
  EXPECT_EQ(s.burns[0].start, 0.0);
  EXPECT_TRUE(near(s.burns[0].end, 4.5, 1e-12));
  ASSERT_GE(s.saturated_arcs.size(), 1u);
  const auto [x, J] = fly_energy(s, a, c);
  EXPECT_NEAR(x(polar::r), 1.5, 2e-6);
  EXPECT_NEAR(x(polar::u_r), 0.0, 2e-6);
  EXPECT_NEAR(x(polar::u_theta), 1 / std::sqrt(1.5), 2e-6);
  EXPECT_TRUE(near(1 / x(polar::mu), s.final_mass, 1e-8));
  EXPECT_TRUE(near(J, s.cost, 1e-8)) << J << " " << s.cost;
  std::printf("energy 1 -> 1.5, T = 4.5, a = 0.1: cost %.12g (flown %.12g), %zu saturated arcs, dv %.8f\n", s.cost,
              J, s.saturated_arcs.size(), s.delta_v);
  for (int k = 1; k < 400; ++k) {
    const double t = s.duration * k / 400, m = energy_control(s, t, a, c).norm();
    bool sat = false;
    for (const auto& b : s.saturated_arcs) sat = sat || (t > b.start + 1e-9 && t < b.end - 1e-9);
    if (sat) {
      EXPECT_NEAR(m, a, 1e-12) << t;
    }
    EXPECT_GT(m, 0.0) << t;
  }
  // More delta-v than Hohmann's: the impulsive bound.
  EXPECT_GT(s.delta_v, hohmann(1.0, 1.5));
}

// With a thrust bound that is never reached (a = 10) and a nearly constant mass (c = 1e4), the
// energy problem is the unbounded power-limited one; for the circles 1 -> 1 + lambda its cost
// tends to Gobetz's linear-theory cost, seed 000 eq. 3.75 (written out here), to first order in
// lambda: the relative difference halves with lambda.
TEST(OrbitTransfer, EnergyWithAnUnreachedBoundIsGobetzsLinearCost) {
  const double T = 3 * pi / 2;
  auto gobetz = [&](double lambda) {
    const double sh = std::sin(T / 2);
    return lambda * lambda * (5 * T + 3 * std::sin(T)) / (8 * (5 * T * T + 3 * T * std::sin(T) - 32 * sh * sh));
  };
  double rel[2];
  int k = 0;
  for (const double lambda : {0.02, 0.01}) {
    const auto s = solve_orbit_transfer(energy_circles(10.0, 1e4, 1 + lambda, T));
    ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
    EXPECT_TRUE(s.saturated_arcs.empty());
    rel[k] = s.cost / gobetz(lambda) - 1;
    std::printf("lambda %g: cost %.10e, eq. 3.75 %.10e, relative difference %.3e\n", lambda, s.cost, gobetz(lambda),
                rel[k]);
    ++k;
  }
  EXPECT_LT(std::abs(rel[0]), 0.1);
  EXPECT_GT(std::abs(rel[0] / rel[1]), 1.8);
  EXPECT_LT(std::abs(rel[0] / rel[1]), 2.2);
}

TEST(OrbitTransfer, EnergyNeedsTheDuration) {
  using primer::test::input_error_message;
  orbit_transfer_problem p = energy_circles(0.1, 1.0, 1.5, 4.5);
  p.duration.reset();
  const std::string m = input_error_message([&] { solve_orbit_transfer(p); });
  EXPECT_NE(m.find("'duration' must be a number > 0 for criterion energy"), std::string::npos) << m;
  EXPECT_NE(m.find("got free"), std::string::npos) << m;
}

// Energy with the other boundary conditions (T = 6): a prescribed polar angle 0.3 rad beyond the
// free one costs more and is met; an elliptic target (1.8, 1.4) is reached by the flown control,
// (3.14)-(3.15) with q, k from (3.12)-(3.13) written here; a fixed departure point on the unit
// circle gives the circle's cost.
TEST(OrbitTransfer, EnergyAngleEllipseAndFixedPoint) {
  const auto f = solve_orbit_transfer(energy_circles(0.1, 1.0, 1.5, 6.0));
  ASSERT_EQ(f.summary.status, solve::status::optimal) << f.summary.reason;
  EXPECT_EQ(f.checks.lambda_theta, 0.0);
  orbit_transfer_problem p = energy_circles(0.1, 1.0, 1.5, 6.0);
  p.polar_angle = f.polar_angle + 0.3;
  const auto fa = solve_orbit_transfer(p);
  ASSERT_EQ(fa.summary.status, solve::status::optimal) << fa.summary.reason;
  EXPECT_NEAR(fa.polar_angle, f.polar_angle + 0.3, 1e-9);
  EXPECT_GT(fa.cost, f.cost);
  EXPECT_GT(std::abs(fa.checks.lambda_theta), 1e-6);
  p = energy_circles(0.1, 1.0, 1.5, 6.0);
  p.target_orbit = orbit_spec::apsides(1.8, 1.4);
  const auto fe = solve_orbit_transfer(p);
  ASSERT_EQ(fe.summary.status, solve::status::optimal) << fe.summary.reason;
  const auto [x, J] = fly_energy(fe, 0.1, 1.0);
  EXPECT_NEAR(0.5 * (x(2) * x(2) + x(3) * x(3)) - 1 / x(0), -1 / 3.2, 2e-6);
  EXPECT_NEAR(x(0) * x(3), std::sqrt(2 * 1.8 * 1.4 / 3.2), 2e-6);
  EXPECT_TRUE(near(J, fe.cost, 1e-8));
  p = energy_circles(0.1, 1.0, 1.5, 6.0);
  p.initial_state = departure_state{1.0, 0.3, 0.0, 1.0};
  const auto fp = solve_orbit_transfer(p);
  ASSERT_EQ(fp.summary.status, solve::status::optimal) << fp.summary.reason;
  EXPECT_TRUE(near(fp.cost, f.cost, 1e-9));
}

// The energy-to-fuel homotopy alone (the impulsive start skipped) ends on the solution the direct
// start finds: same final mass, same burns.
TEST(OrbitTransfer, EnergyToFuelHomotopyEndsOnTheDirectSolution) {
  const auto& d = circle_solution();
  ASSERT_EQ(d.summary.status, solve::status::optimal) << d.summary.reason;
  orbit_transfer_options o;
  o.energy_homotopy_only = true;
  const auto s = solve_orbit_transfer(circles(0.1), o);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  bool homotopy = false;
  for (const auto& st : s.stages) homotopy = homotopy || st.find("energy-to-fuel homotopy") != std::string::npos;
  EXPECT_TRUE(homotopy);
  expect_pmp_checks(s);
  EXPECT_TRUE(near(s.final_mass, d.final_mass, 1e-10));
  ASSERT_EQ(s.burns.size(), d.burns.size());
  for (std::size_t k = 0; k < s.burns.size(); ++k) {
    EXPECT_NEAR(s.burns[k].start, d.burns[k].start, 1e-6) << k;
    EXPECT_NEAR(s.burns[k].end, d.burns[k].end, 1e-6) << k;
  }
}

// Checks a fuel solution between the circles 1 and rb independently: more delta-v than Hohmann's
// (vis-viva), the control flown again on (3.7) reaches the circle, the mass is 1 - (a/c) x burn
// time, and bumped steering on each burn, the circle restored, burns longer.
void expect_independently_optimal(const orbit_transfer_solution& s, double a, double c, double rb,
                                  double bump = 0.05) {
  EXPECT_GT(s.delta_v, hohmann(1.0, rb));
  const vec5 x = fly_program(s, burn_times(s), a, c, [&](double t) { return direction(s, t); });
  EXPECT_NEAR(x(polar::r), rb, 1e-7);
  EXPECT_NEAR(x(polar::u_r), 0.0, 1e-7);
  EXPECT_NEAR(x(polar::u_theta), 1 / std::sqrt(rb), 1e-7);
  double burning = 0.0;
  for (const auto& b : s.burns) burning += b.end - b.start;
  EXPECT_TRUE(near(s.final_mass, 1 - a / c * burning, 1e-11));
  for (int which = 0; which < static_cast<int>(s.burns.size()); ++which) {
    const double d = neighbour_burn_increase(s, a, c, rb, which, bump);
    EXPECT_TRUE(std::isfinite(d)) << which;
    EXPECT_GT(d, 0.0) << "burn " << which;
    std::printf("  bump %g on burn %d: burn time %+.3e\n", bump, which + 1, d);
  }
}

// Cases of the coverage sweep that the event-located shot from the impulsive start misses (its
// switching function only grazes the threshold at the arrival apse, so the second burn is not
// found): solved with the impulsive start's two burns as arcs and the switch times as unknowns,
// and optimal by the independent checks above. Circle 1 -> 2, a = 0.3, c = 0.3 (formerly solved
// only by the energy-to-fuel homotopy: that route, forced, ends on the same final mass); circle
// 1 -> 6 with c = 0.3 at a = 0.1 and 0.3 (formerly not_converged after 50 s and 120 s: the
// members of the energy start spent the whole mass).
TEST(OrbitTransfer, FormerlyFailingCasesSolvedWithTheImpulsiveBurnsAsArcs) {
  orbit_transfer_problem p = circles(0.3);
  p.engine.c = 0.3;
  p.target_orbit = orbit_spec::circle(2.0);
  const auto s = solve_orbit_transfer(p);
  ASSERT_EQ(s.summary.status, solve::status::optimal) << s.summary.reason;
  expect_pmp_checks(s);
  EXPECT_EQ(s.burns.size(), 2u);
  expect_independently_optimal(s, 0.3, 0.3, 2.0);
  const auto h = solve_orbit_transfer(p, {.energy_homotopy_only = true});
  ASSERT_EQ(h.summary.status, solve::status::optimal) << h.summary.reason;
  EXPECT_TRUE(near(h.final_mass, s.final_mass, 1e-9));  // the event-located route's floor
  for (const double a : {0.1, 0.3}) {
    orbit_transfer_problem q = circles(a);
    q.engine.c = 0.3;
    q.target_orbit = orbit_spec::circle(6.0);
    const auto t = solve_orbit_transfer(q);
    ASSERT_EQ(t.summary.status, solve::status::optimal) << a << ": " << t.summary.reason;
    expect_pmp_checks(t);
    EXPECT_EQ(t.burns.size(), 2u) << a;
    EXPECT_GT(t.delta_v, hohmann(1.0, 6.0)) << a;
    // The 8 Gauss-Newton steps of the restoration do not bring a 0.05 rad bump on the second burn
    // back to 1e-8 here, nor 0.02 at a = 0.1: bumps of 0.02 and 0.005 rad (the increase is second
    // order: burn 1 at a = 0.1, 5.0e-5 at 0.02 and 3.1e-6 at 0.005, measured).
    expect_independently_optimal(t, a, 0.3, 6.0, a < 0.2 ? 0.005 : 0.02);
  }
}

// Three- and four-burn extremals found by the solver (a = 0.03: circle 1 -> 3 with c = 0.3 and
// c = 1, the latter solved since the closed-form coast jumps; circle 1 -> 6 with c = 3, four burns,
// through the direct start's retry with integrated coasts): the independent checks above.
TEST(OrbitTransfer, ThreeBurnTransferCheckedIndependently) {
  struct case_t {
    double c, r2;
    std::size_t burns;
  };
  for (const case_t k : {case_t{0.3, 3.0, 3}, case_t{1.0, 3.0, 3}, case_t{3.0, 6.0, 4}}) {
    orbit_transfer_problem p = circles(0.03);
    p.engine.c = k.c;
    p.target_orbit = orbit_spec::circle(k.r2);
    const auto s = solve_orbit_transfer(p);
    ASSERT_EQ(s.summary.status, solve::status::optimal) << k.c << ", " << k.r2 << ": " << s.summary.reason;
    ASSERT_EQ(s.burns.size(), k.burns) << k.c << ", " << k.r2;
    expect_pmp_checks(s);
    expect_independently_optimal(s, 0.03, k.c, k.r2);
  }
}

}  // namespace

namespace {

// ---- the maximum condition between the step points (checks.dense_max_condition_violation) ----

// The distance by which sigma = mu |p_u| + mu^2 p_mu / c (the coefficient of |u| in H, written
// out here) lies outside the interval of the throttle applied at t (the mode of the propagation):
// fuel, coast sigma <= 1/c, full thrust sigma >= 1/c; energy (l1 = 0, l2 = 1), coast sigma <= 0,
// linear 0 <= sigma <= a, saturated sigma >= a.
double sampled_violation(const orbit_transfer_solution& s, double a, double c, bool energy, int samples) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<double, double>> pieces =
      energy ? std::vector<std::pair<double, double>>{{-inf, 0.0}, {0.0, a}, {a, inf}}
             : std::vector<std::pair<double, double>>{{-inf, 1 / c}, {1 / c, inf}};
  double v = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double t = s.duration * k / (samples - 1);
    const auto z = at(s, t);
    const Eigen::Vector2d pu(z(5 + polar::u_r), z(5 + polar::u_theta));
    const double mu = z(polar::mu);
    const double sigma = mu * pu.norm() + mu * mu * z(5 + polar::mu) / c;
    const auto [lo, hi] = pieces.at(static_cast<std::size_t>(s.extremal.flow.mode_at(t)));
    v = std::max({v, lo - sigma, sigma - hi});
  }
  return v;
}

// Circle-to-circle solutions (fuel: free, fixed duration, the scheduled impulsive start at a = 10
// and for the circle 1 -> 6 with c = 0.3; energy in T = 4.5): the dense check agrees with a
// 4001-point sampling of sigma on the dense output to 1e-10 (both ~0 on an extremal: the check's
// bound is not loose where sigma touches its threshold at the switches), and the solution is
// optimal.
TEST(OrbitTransfer, DenseMaximumConditionAgreesWithDenseSampling) {
  struct case_t {
    orbit_transfer_problem p;
    bool energy;
  };
  std::vector<case_t> cases;
  orbit_transfer_problem fixed = circles(0.1);
  fixed.duration = 5.0;
  orbit_transfer_problem far = circles(0.3);
  far.engine.c = 0.3;
  far.target_orbit = orbit_spec::circle(6.0);
  cases.push_back({fixed, false});
  cases.push_back({circles(10.0), false});
  cases.push_back({far, false});
  cases.push_back({energy_circles(0.1, 1.0, 1.5, 4.5), true});
  std::vector<orbit_transfer_solution> sols{circle_solution()};
  for (const auto& k : cases) sols.push_back(solve_orbit_transfer(k.p));
  cases.insert(cases.begin(), {circles(0.1), false});
  for (std::size_t i = 0; i < sols.size(); ++i) {
    const auto& s = sols[i];
    const double a = cases[i].p.engine.a, c = cases[i].p.engine.c;
    ASSERT_EQ(s.summary.status, solve::status::optimal) << i << ": " << s.summary.reason;
    const double sampled = sampled_violation(s, a, c, cases[i].energy, 4001);
    EXPECT_NEAR(s.checks.dense_max_condition_violation, sampled, 1e-10) << i;
    EXPECT_GE(s.checks.dense_max_condition_violation, s.checks.max_condition_violation) << i;
  }
}

}  // namespace
