// The orbital transfer of variables (seed 002, section 8): the relight after a cutoff in closed
// form, against numerical propagation of the polar state and costate (RKF78, integrate_coast) to
// the next zero of the switching signal, located by bracketing and TOMS 748 in this file.
#include <gtest/gtest.h>

#include <boost/math/tools/toms748_solve.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>

#include "primer/orbit/kepler.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"
#include "primer/thrust/relight.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using primer::test::near;
using primer::test::trials;
constexpr double pi = std::numbers::pi;

const rocket engine{};

double signal(const polar_point& p) { return polar_h1_max<double>(p.x, p.lambda, engine.c); }

// A free-angle, free-time cutoff (K = Lambda_t = 0, eqs. 7.25-7.28) on the coast of pericentre
// radius rp and eccentricity e at true anomaly f, with multiplier constants P0, R0 of (7.28) and
// lambda_mu set for Hbar_1 = 0 (eq. 3.5).
polar_point make_cutoff(double rp, double e, double f, double P0, double R0, double theta0 = 0.4) {
  // (7.9)-(7.11), (7.28) written out here, not by free_coast_at of the code under test.
  const double Z = 1 / std::sqrt(rp * (1 + e));
  orbital_linear_point o;
  o.theta = theta0 + f;
  o.t = 0.7;
  o.mu = 1.3;
  o.z = Z;
  o.u_r = Z * e * std::sin(f);
  o.u_theta = Z * (1 + e * std::cos(f));
  o.Lambda_u_r = P0 * std::sin(f);
  o.Lambda_u_theta = P0 * std::cos(f);
  o.Lambda_z = R0 - P0 * std::cos(f);
  polar_point p = to_polar(o);
  const double lam = std::hypot(p.lambda(polar::u_r), p.lambda(polar::u_theta));
  p.lambda(polar::mu) = -engine.c * lam / p.x(polar::mu);
  p.H = polar_h0<double>(p.x, p.lambda);
  return p;
}

double period_of(const polar_point& p) {
  const double energy = 0.5 * p.x.segment<2>(polar::u_r).squaredNorm() - 1 / p.x(polar::r);
  return 2 * pi * std::pow(-2 * energy, -1.5);
}

polar_point integrate(const polar_point& p, double t1) {
  const auto r = integrate_coast(p, t1, 1e-14);
  EXPECT_EQ(r.status, ode::status::completed);
  return r.point;
}

// The independent reference: the coast integrated from the cutoff over sample times (geometrically
// refined near the start, where the signal is ~0), the first sample where the signal is positive
// after being negative brackets the relight, located by TOMS 748 on integrations from the
// bracket's start. `coast` propagates a point to a time (numerical, or section 7's closed form).
template <class Coast>
std::optional<polar_point> next_zero(const polar_point& p, double horizon, const Coast& coast) {
  // Samples uniform in true anomaly (256 a revolution, by Kepler's equation), so that the short
  // arcs near the pericentre of an eccentric coast are not stepped over.
  const coast_elements el = coast_elements_of(p);
  const double f0 = p.x(polar::theta) - el.theta0, n = el.mean_motion();
  const double M0 = orbit::mean_from_true(f0, el.e);
  const int revs = static_cast<int>(std::ceil(horizon * n / (2 * pi)));
  std::vector<double> times;
  for (int k = 12; k >= 1; --k) {
    times.push_back(p.t + (orbit::mean_from_true(f0 + std::ldexp(2 * pi / 256, -k), el.e) - M0) / n);
  }
  for (int k = 1; k <= 256 * revs; ++k) {
    times.push_back(p.t + (orbit::mean_from_true(f0 + 2 * pi * k / 256, el.e) - M0) / n);
  }
  polar_point prev = p;
  bool negative = false;
  for (const double t : times) {
    const polar_point cur = coast(prev, t);
    const double g = signal(cur);
    if (g < 0) negative = true;
    if (g > 0 && negative) {
      auto fn = [&](double tt) { return signal(coast(prev, tt)); };
      std::uintmax_t iters = 100;
      const auto [a, b] = boost::math::tools::toms748_solve(
          fn, prev.t, t, signal(prev), g, boost::math::tools::eps_tolerance<double>(50), iters);
      return coast(prev, 0.5 * (a + b));
    }
    prev = cur;
  }
  return std::nullopt;
}
const auto numerical = [](const polar_point& p, double t) { return integrate(p, t); };

// Agreement of the closed-form relight with the reference: time relative to the period, state and
// multipliers relative to their size. Tolerance 1e-9 (the figure): RKF78 at 1e-14 over at
// most one revolution and the root located to ~1e-15 contribute ~1e-12; a wrong root or rule is
// off by O(1).
// Returns the largest of the three normalised differences (for the figures in docs/VALIDATION.md).
double expect_matches(const relight_result& r, const polar_point& cutoff, const polar_point& ref,
                      double period, double tol = 1e-9) {
  EXPECT_EQ(r.status, relight_status::found) << r.reason;
  if (r.status != relight_status::found) return 1;
  EXPECT_LE(std::abs(r.point.t - ref.t), tol * period) << to_string(r.rule);
  EXPECT_LE(std::abs(r.duration - (ref.t - cutoff.t)), tol * period);
  EXPECT_LE(std::abs(r.polar_angle - (ref.x(polar::theta) - cutoff.x(polar::theta))), tol);
  EXPECT_LE((r.point.x - ref.x).norm(), tol * ref.x.norm()) << to_string(r.rule) << "\n"
                                                            << r.point.x.transpose() << "\n"
                                                            << ref.x.transpose();
  EXPECT_LE((r.point.lambda - ref.lambda).norm(), tol * ref.lambda.norm())
      << to_string(r.rule) << "\n"
      << r.point.lambda.transpose() << "\n"
      << ref.lambda.transpose();
  return std::max({std::abs(r.point.t - ref.t) / period, (r.point.x - ref.x).norm() / ref.x.norm(),
                   (r.point.lambda - ref.lambda).norm() / ref.lambda.norm()});
}

// The worst difference of a test, printed for docs/VALIDATION.md.
struct worst {
  const char* what;
  double value = 0;
  int count = 0;
  void add(double v) { value = std::max(value, v), ++count; }
  ~worst() { std::printf("%s: %d relights, worst normalised difference %.2g\n", what, count, value); }
};

// A random cutoff: the sign of f is chosen so that the signal falls (by the seed's test), the
// reference then confirms it. P0 > 0 or < 0, R0 / P0 spread over [-3, 3].
struct sample {
  double rp, e, f, P0, R0;
};
sample random_cutoff(std::mt19937_64& rng, double e_lo, double e_hi) {
  std::uniform_real_distribution<double> u(0, 1);
  sample s;
  s.rp = 0.8 + 0.8 * u(rng);
  s.e = e_lo + (e_hi - e_lo) * u(rng);
  s.f = pi * (0.02 + 0.96 * u(rng));
  s.P0 = (u(rng) < 0.5 ? -1 : 1) * (0.2 + u(rng));
  s.R0 = s.P0 * (-3 + 6 * u(rng));
  // (sigma - 1/4) u_r < 0 for a cutoff (docs/SEEDS.md): sigma from (8.17) at this anomaly.
  const double Z = 1 / std::sqrt(s.rp * (1 + s.e)), x = Z * (1 + s.e * std::cos(s.f));
  if (sigma_8_17(Z, x, s.e, s.P0, s.R0) > 0.25) s.f = -s.f;
  return s;
}

TEST(Relight, MatchesNumericalPropagationOnRandomEllipticCutoffs) {
  std::mt19937_64 rng(51);
  int symmetric = 0, asymmetric = 0;
  double worst_t = 0, worst_x = 0, worst_l = 0;
  const int n = trials(120, 24);
  for (int i = 0; i < n; ++i) {
    const sample s = random_cutoff(rng, 0.02, 0.9);
    const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
    const relight_result r = next_relight(p, engine);
    const double period = period_of(p);
    const auto ref = next_zero(p, period, numerical);
    ASSERT_TRUE(ref.has_value()) << "rp " << s.rp << " e " << s.e << " f " << s.f << " P0 " << s.P0
                                 << " R0 " << s.R0 << " " << to_string(r.rule) << " "
                                 << r.duration / period;
    expect_matches(r, p, *ref, period);
    worst_t = std::max(worst_t, std::abs(r.point.t - ref->t) / period);
    worst_x = std::max(worst_x, (r.point.x - ref->x).norm() / ref->x.norm());
    worst_l = std::max(worst_l, (r.point.lambda - ref->lambda).norm() / ref->lambda.norm());
    EXPECT_EQ(r.selection, -1);
    EXPECT_LE(std::abs(r.signal), 1e-12 * std::abs(p.lambda(polar::mu)));
    (r.rule == relight_rule::symmetric ? symmetric : asymmetric) += 1;
    // The symmetric relight is chosen exactly when the root (8.16) has no true anomaly (8.18).
    EXPECT_EQ(r.rule == relight_rule::asymmetric, r.root_exists);
  }
  EXPECT_GE(symmetric, n / 8);
  EXPECT_GE(asymmetric, n / 8);
  std::printf("%d cutoffs (%d symmetric, %d asymmetric): worst |dt| / period %.2g, state %.2g, "
              "multipliers %.2g\n",
              n, symmetric, asymmetric, worst_t, worst_x, worst_l);
}

TEST(Relight, SeedCaseOneIsARisingSignalNotACutoff) {
  // The seed's case (1), (sigma - 1/4) u_r > 0: just after the point the signal is positive
  // (checked by integration), and next_relight says it is not a cutoff.
  std::mt19937_64 rng(7);
  for (int i = 0; i < trials(20, 5); ++i) {
    sample s = random_cutoff(rng, 0.05, 0.8);
    s.f = -s.f;
    const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
    const relight_result r = next_relight(p, engine);
    EXPECT_EQ(r.status, relight_status::not_applicable);
    EXPECT_NE(r.reason.find("not a cutoff"), std::string::npos) << r.reason;
    EXPECT_EQ(r.selection, 1);
    EXPECT_GT(signal(integrate(p, p.t + 1e-3 * period_of(p))), 0);
  }
}

TEST(Relight, NearCircularCoastsMatchNumericalPropagation) {
  worst w{"near-circular, e = 1e-3 ... 1e-10"};
  std::mt19937_64 rng(3);
  for (const double e : {1e-3, 1e-5, 1e-7, 1e-10}) {
    for (int i = 0; i < trials(8, 3); ++i) {
      const sample s = random_cutoff(rng, e, e);
      const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
      const relight_result r = next_relight(p, engine);
      const double period = period_of(p);
      const auto ref = next_zero(p, period, numerical);
      ASSERT_TRUE(ref.has_value());
      w.add(expect_matches(r, p, *ref, period));
    }
  }
}

TEST(Relight, CircularCoastIsTheLimit8a) {
  // e = 0: the root is (8.5) exactly; as e -> 0 the general root (8.16) tends to it at O(e).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < trials(200, 20); ++i) {
    const double fc = pi * u(rng), P0 = u(rng), R0 = 2 * u(rng);
    const relight_result r0 = relight_anomaly(0, fc, P0, R0, 0);
    EXPECT_TRUE(near(r0.cos_f2, cos_relight_8_5(std::cos(fc), P0, R0), 4 * test::eps, 1e-14));
    if (r0.status == relight_status::found) {
      EXPECT_EQ(r0.rule, relight_rule::circular);
      if (r0.root_exists) {
        EXPECT_TRUE(near(std::cos(r0.f_relight), r0.cos_f2, 0, 1e-14));
      } else {
        EXPECT_TRUE(near(r0.f_relight, fc > 0 ? 2 * pi - fc : -fc, 0, 1e-14));
      }
    }
    const double d1 = relight_anomaly(1e-4, fc, P0, R0, 0).cos_f2 - r0.cos_f2;
    const double d2 = relight_anomaly(5e-5, fc, P0, R0, 0).cos_f2 - r0.cos_f2;
    if (std::abs(d1) > 1e-9) {
      EXPECT_NEAR(d1 / d2, 2.0, 0.01);  // first order in e
    }
  }
  // (8.13) corrected: a circular-coast cutoff at sin f_c = 0 needs 2 R0 / (3 P0) < 1 at
  // cos f_c = 1 and > -1 at cos f_c = -1 (printed "< -1"); the integrated signal just after the
  // point falls exactly then.
  for (const double q : {-1.5, -0.9, 0.9, 1.5}) {  // q = 2 R0 / (3 P0), P0 = 1
    for (const double fc : {0.0, pi}) {
      const bool cutoff = fc == 0 ? q < 1 : q > -1;
      EXPECT_EQ(relight_anomaly(0, fc, 1, 1.5 * q, 0).status != relight_status::not_applicable,
                cutoff);
      const polar_point p = make_cutoff(1.0, 0, fc, 1, 1.5 * q);
      EXPECT_EQ(signal(integrate(p, p.t + 0.01 * period_of(p))) < 0, cutoff) << q << " " << fc;
    }
  }
  // A numerically circular coast (e at rounding level) against propagation, the anomaly read from
  // the primer direction.
  int circular = 0;
  worst w{"circular (e at rounding level)"};
  for (const double f : {-2.0, 1.0}) {
    for (const double rho : {-0.5, 0.9, 1.4, 2.5}) {
      const polar_point p = make_cutoff(1.2, 0, f, 0.7, 0.7 * rho);
      const relight_result r = next_relight(p, engine);
      if (r.status != relight_status::found) continue;
      ++circular;
      const auto ref = next_zero(p, period_of(p), numerical);
      ASSERT_TRUE(ref.has_value());
      w.add(expect_matches(r, p, *ref, period_of(p)));
    }
  }
  EXPECT_GE(circular, 4);
}

TEST(Relight, VanishingP0IsTheLimit8b) {
  // P0 -> 0: sigma -> infinity, cos f'' beyond 1, the relight symmetric, f_r = -f_c.
  worst w{"P0 = 1e-2 ... 0"};
  for (const double e : {0.1, 0.5}) {
    for (const double P0 : {1e-2, 1e-5, 1e-8, 0.0}) {
      const double fc = -1.1, R0 = 0.8;
      const relight_result a = relight_anomaly(e, fc, P0, R0, -1);
      ASSERT_EQ(a.status, relight_status::found) << a.reason;
      EXPECT_FALSE(a.root_exists);
      EXPECT_EQ(a.rule, P0 == 0 ? relight_rule::zero_p0 : relight_rule::symmetric);
      EXPECT_EQ(a.f_relight, -fc);
      const polar_point p = make_cutoff(1.0, e, fc, P0, R0);
      const relight_result r = next_relight(p, engine);
      const auto ref = next_zero(p, period_of(p), numerical);
      ASSERT_TRUE(ref.has_value());
      w.add(expect_matches(r, p, *ref, period_of(p)));
    }
    // With P0 = 0 the signal falls only before the pericentre (f_c < 0, seed 8b).
    EXPECT_EQ(relight_anomaly(e, 1.1, 0.0, 0.8, 1).status, relight_status::not_applicable);
  }
}

TEST(Relight, SymmetricRelightIsTheMirrorImageInTheMajorAxis) {
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int i = 0; i < trials(60, 20) && checked < trials(12, 4); ++i) {
    const sample s = random_cutoff(rng, 0.1, 0.8);
    const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0, 0.9);
    const relight_result r = next_relight(p, engine);
    if (r.rule != relight_rule::symmetric) continue;
    ++checked;
    // Reflection in the apse line (pericentre at theta0 = 0.9): position and velocity reflected,
    // velocity reversed (the coast backwards in time is its mirror image).
    const double th0 = 0.9;
    auto cart = [](const polar_point& q) {
      const double r0 = q.x(polar::r), th = q.x(polar::theta);
      const Eigen::Vector2d er(std::cos(th), std::sin(th)), et(-std::sin(th), std::cos(th));
      return std::pair{Eigen::Vector2d(r0 * er), Eigen::Vector2d(q.x(polar::u_r) * er +
                                                                 q.x(polar::u_theta) * et)};
    };
    const Eigen::Vector2d axis(std::cos(th0), std::sin(th0));
    const Eigen::Matrix2d mirror = 2 * axis * axis.transpose() - Eigen::Matrix2d::Identity();
    const auto [rc, vc] = cart(p);
    const auto [rr, vr] = cart(r.point);
    EXPECT_LE((rr - mirror * rc).norm(), 1e-13 * rc.norm());
    EXPECT_LE((vr + mirror * vc).norm(), 1e-13 * vc.norm());
    // The thrust direction: psi changes sign (eq. 3.4: lambda_u_r flips, lambda_u_theta kept).
    EXPECT_TRUE(near(r.point.lambda(polar::u_r), -p.lambda(polar::u_r), 1e-12, 1e-14));
    EXPECT_TRUE(near(r.point.lambda(polar::u_theta), p.lambda(polar::u_theta), 1e-12, 1e-14));
    // Equal times from the cutoff to the pericentre and from the pericentre to the relight.
    const coast_elements el = coast_elements_of(p);
    const double k = s.f > 0 ? 1 : 0;  // the next pericentre, or the one just passed
    EXPECT_TRUE(near(r.point.t - el.t0, k * 2 * pi / el.mean_motion() - (p.t - el.t0), 1e-12));
    EXPECT_TRUE(near(r.point.x(polar::mu), p.x(polar::mu), 0));
  }
  EXPECT_GE(checked, trials(12, 4));
}

TEST(Relight, SeedFormulas8_15To8_21AgreeWithTheAnomalyForm) {
  std::mt19937_64 rng(9);
  int asym = 0;
  for (int i = 0; i < trials(80, 20); ++i) {
    const sample s = random_cutoff(rng, 0.05, 0.9);
    const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
    const orbital_linear_point o = to_orbital_linear(p);
    // (8.19) corrected equals (8.17).
    EXPECT_TRUE(near(sigma_8_19(o), sigma_8_17(o.z, o.u_theta, s.e, s.P0, s.R0), 1e-13));
    const relight_result r = next_relight(p, engine);
    ASSERT_EQ(r.status, relight_status::found);
    const orbital_linear_point q = to_orbital_linear(r.point);
    const orbital_linear_point seed = r.rule == relight_rule::asymmetric
                                          ? asymmetric_relight_8_19(o)
                                          : symmetric_relight_8_15(o);
    asym += r.rule == relight_rule::asymmetric;
    const double sv = std::abs(o.z), sl = std::abs(s.P0) + std::abs(s.R0);
    EXPECT_TRUE(near(seed.u_theta, q.u_theta, 0, 1e-11 * sv));
    EXPECT_TRUE(near(seed.u_r, q.u_r, 0, 1e-7 * sv));  // (8.20) cancels near the apse
    EXPECT_TRUE(near(seed.Lambda_u_r, q.Lambda_u_r, 0, 1e-7 * sl));
    EXPECT_TRUE(near(seed.Lambda_u_theta, q.Lambda_u_theta, 0, 1e-9 * sl));
    EXPECT_TRUE(near(seed.Lambda_z, q.Lambda_z, 0, 1e-9 * sl));
    EXPECT_TRUE(near(seed.z, q.z, 4 * test::eps));
    if (r.rule == relight_rule::asymmetric) {
      EXPECT_TRUE(near(y_8_16(o.u_theta, r.sigma), q.u_theta, 1e-11));
    }
  }
  EXPECT_GE(asym, trials(80, 20) / 8);
}

TEST(Relight, CutoffAtAnApseWithTheOtherRootBeyondCoastsForever) {
  // Cutoff at the pericentre, signal tangent: search R0 / P0 for a case the formulas call
  // no-relight, then check by integration over three revolutions that the signal stays <= 0.
  int found = 0;
  for (double rho = -3; rho <= 3 && found < 2; rho += 0.05) {
    const relight_result a = relight_anomaly(0.3, 0.0, 1.0, rho, 0);
    if (a.status != relight_status::no_relight) continue;
    ++found;
    const polar_point p = make_cutoff(1.0, 0.3, 0.0, 1.0, rho);
    const relight_result r = next_relight(p, engine);
    EXPECT_EQ(r.status, relight_status::no_relight) << r.reason;
    const double scale = std::abs(p.lambda(polar::mu));
    polar_point q = p;
    double max_signal = -1e300;
    for (int k = 1; k <= 3 * 64; ++k) {
      q = integrate(q, p.t + k * period_of(p) / 64);
      max_signal = std::max(max_signal, signal(q));
    }
    EXPECT_LE(max_signal, 1e-10 * scale);
  }
  EXPECT_GE(found, 1);
}

TEST(Relight, NumericalFallbackAgreesWithTheClosedForm) {
  std::mt19937_64 rng(13);
  relight_options o;
  o.closed_form = false;
  worst w{"fallback (RKF78 1e-13) against the closed form"};
  for (int i = 0; i < trials(20, 5); ++i) {
    const sample s = random_cutoff(rng, 0.05, 0.8);
    const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
    const relight_result closed = next_relight(p, engine);
    const relight_result num = next_relight(p, engine, o);
    ASSERT_EQ(num.status, relight_status::found) << num.reason;
    EXPECT_EQ(num.rule, relight_rule::numerical);
    w.add(expect_matches(num, p, closed.point, period_of(p)));
  }
}

TEST(Relight, NumericalFallbackFindsAShortPositiveArcInsideOneStep) {
  // Regression: a symmetric relight 0.024 rad before the pericentre, the signal positive only
  // until the cutoff anomaly again; at 1e-10 one RKF78 step spans that arc and the rising event
  // alone found the relight two revolutions late. The fallback now brackets it between the
  // signal's minimum and its positive maximum.
  const polar_point p = make_cutoff(1.41272, 0.149324, 0.0756996, -0.865948, 0.588443);
  const relight_result closed = next_relight(p, engine);
  ASSERT_EQ(closed.rule, relight_rule::symmetric);
  for (const double tol : {1e-10, 1e-8}) {
    relight_options o;
    o.closed_form = false;
    o.integration_tol = tol;
    const relight_result num = next_relight(p, engine, o);
    // At the loose tolerances the integration error sets the agreement (1e3 tol).
    expect_matches(num, p, closed.point, period_of(p), 1e3 * tol);
  }
}

TEST(Relight, RetrogradeCoastIsTheMirrorImageOfAPrograde) {
  // theta -> -theta, u_theta -> -u_theta with lambda_theta, lambda_u_theta negated maps the polar
  // system onto itself: the retrograde cutoff (fallback, u_theta < 0 has no z of eq. 7.1) relights
  // after the same time as the prograde one (closed form), at the mirrored point.
  std::mt19937_64 rng(19);
  for (int i = 0; i < trials(6, 3); ++i) {
    const sample s = random_cutoff(rng, 0.1, 0.7);
    const polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
    polar_point m = p;
    for (const int k : {polar::theta, polar::u_theta}) {
      m.x(k) = -p.x(k);
      m.lambda(k) = -p.lambda(k);
    }
    const relight_result a = next_relight(p, engine), b = next_relight(m, engine);
    ASSERT_EQ(b.status, relight_status::found) << b.reason;
    EXPECT_EQ(b.rule, relight_rule::numerical);
    EXPECT_LE(std::abs(b.duration - a.duration), 1e-9 * period_of(p));
    EXPECT_TRUE(near(b.polar_angle, -a.polar_angle, 1e-9));
    EXPECT_TRUE(near(b.point.x(polar::u_theta), -a.point.x(polar::u_theta), 1e-9));
    EXPECT_TRUE(near(b.point.x(polar::u_r), a.point.x(polar::u_r), 1e-9, 1e-12));
  }
}

TEST(Relight, PrescribedAngleOrTimeUsesTheFallbackAgainstSection7) {
  // lambda_theta != 0 or H != 0: no closed relight; the fallback against section 7's closed-form
  // coast (coast_at) with this file's bracketing.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  int found = 0;
  worst w{"prescribed angle / time: fallback against section 7 + bracketing"};
  for (int i = 0; i < trials(40, 10); ++i) {
    const sample s = random_cutoff(rng, 0.05, 0.7);
    polar_point p = make_cutoff(s.rp, s.e, s.f, s.P0, s.R0);
    p.lambda(polar::theta) = 0.3 * u(rng);
    p.lambda(polar::r) += 0.3 * u(rng);  // H0 != 0
    const double lam = std::hypot(p.lambda(polar::u_r), p.lambda(polar::u_theta));
    p.lambda(polar::mu) = -engine.c * lam / p.x(polar::mu);
    p.H = polar_h0<double>(p.x, p.lambda);
    relight_options o;
    o.max_revolutions = 3;
    const relight_result r = next_relight(p, engine, o);
    if (r.status == relight_status::not_applicable) {
      EXPECT_NE(r.reason.find("rises"), std::string::npos) << r.reason;
      EXPECT_GT(signal(integrate(p, p.t + 1e-4 * period_of(p))), 0);
      continue;
    }
    const coast_elements el = coast_elements_of(p);
    const auto closed = [&el](const polar_point&, double t) { return coast_at(el, t); };
    const auto ref = next_zero(p, 3 * period_of(p), closed);
    if (r.status == relight_status::no_relight) {
      EXPECT_FALSE(ref.has_value());
      continue;
    }
    ASSERT_TRUE(ref.has_value());
    EXPECT_EQ(r.rule, relight_rule::numerical);
    w.add(expect_matches(r, p, *ref, period_of(p)));
    ++found;
  }
  EXPECT_GE(found, trials(40, 10) / 4);
}

TEST(Relight, BadInputThrowsNamingTheField) {
  const polar_point good = make_cutoff(1.0, 0.3, -1.0, 0.5, 0.2);
  auto msg = [](const polar_point& p, const rocket& e = engine, const relight_options& o = {}) {
    return test::input_error_message([&] { (void)next_relight(p, e, o); });
  };
  polar_point p = good;
  p.x(polar::r) = -1;
  EXPECT_NE(msg(p).find("'r' must be > 0"), std::string::npos) << msg(p);
  p = good;
  p.x(polar::mu) = 0;
  EXPECT_NE(msg(p).find("'mu' must be > 0"), std::string::npos) << msg(p);
  p = good;
  p.lambda(polar::mu) *= 1.1;
  EXPECT_NE(msg(p).find("'lambda_mu'"), std::string::npos) << msg(p);
  p = good;
  p.x(polar::u_r) = std::nan("");
  EXPECT_NE(msg(p).find("'x'"), std::string::npos) << msg(p);
  rocket bad;
  bad.a = -1;
  EXPECT_NE(msg(good, bad).find("'a' must be > 0"), std::string::npos);
  relight_options o;
  o.max_revolutions = 0;
  EXPECT_NE(msg(good, engine, o).find("'max_revolutions' must be > 0"), std::string::npos);
}

}  // namespace
