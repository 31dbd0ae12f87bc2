#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "primer/error.hpp"
#include "primer/orbit/elements.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using namespace primer::orbit;
using primer::test::eps;
using primer::test::near;
constexpr double pi = std::numbers::pi;

// Angles compared modulo 2 pi.
double angle_difference(double a, double b) { return std::remainder(a - b, 2 * pi); }

// The directions the angles stand for, all well conditioned even where an angle is not: the
// angular momentum, the eccentricity vector e * (periapsis direction) and the position.
struct orbit_geometry {
  Eigen::Vector3d h_direction, e_vector, r_direction;
};

orbit_geometry geometry_of(const elements3& el) {
  const Eigen::Vector3d p(std::cos(el.raan), std::sin(el.raan), 0);
  const Eigen::Vector3d h(std::sin(el.i) * std::sin(el.raan), -std::sin(el.i) * std::cos(el.raan),
                          std::cos(el.i));
  const Eigen::Vector3d q = h.cross(p);
  const double u = el.argp + el.nu;
  return {h, el.e * (std::cos(el.argp) * p + std::sin(el.argp) * q),
          std::cos(u) * p + std::sin(u) * q};
}

double relative_error(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) {
  return (actual - expected).norm() / expected.norm();
}

// Samples, a quarter each: generic, near-circular (e from 1e-16 to 1e-6, or 0), near-equatorial
// (sin i from 1e-16 to 1e-6 either side of the plane, or exactly equatorial), and both.
elements3 sample_elements(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> unit(0, 1);
  const auto tiny = [&] { return unit(rng) < 0.2 ? 0.0 : std::pow(10.0, -16 + 10 * unit(rng)); };
  elements3 el;
  el.a = std::pow(10.0, -1 + 2 * unit(rng));
  el.e = kind & 1 ? tiny() : 0.99 * unit(rng);
  el.i = kind & 2 ? (unit(rng) < 0.5 ? tiny() : pi - tiny()) : pi * unit(rng);
  el.raan = 2 * pi * unit(rng);
  el.argp = 2 * pi * unit(rng);
  el.nu = 2 * pi * unit(rng);
  return el;
}

TEST(Elements, RoundTrip3dFromElements) {
  // a, e and the directions come back to k eps / (1 - e): the energy v^2/2 - mu/r cancels by
  // 1 / (1 - e) at periapsis, and the eccentricity vector is a difference of vectors of length up
  // to 1 + e. The angles themselves, where defined, come back to k eps / (e sin i (1 - e)).
  // Observed k: 7 for a, 19 for the directions (where a convention was applied).
  std::mt19937_64 rng(20240501);
  double worst_a = 0, worst_direction = 0;
  for (int trial = 0; trial < primer::test::trials(10000); ++trial) {
    const int kind = trial % 4;
    const elements3 el = sample_elements(rng, kind);
    const elements3 back = to_elements(to_state(el, 1.0), 1.0);
    const double amplification = 1 / (1 - el.e);
    // Declaring an orbit circular or equatorial moves e or i by up to singular_tolerance.
    const double snap = back.e == 0 || back.i == 0 || back.i == pi ? singular_tolerance : 0;
    EXPECT_TRUE(near(back.a, el.a, 16 * eps * amplification)) << "trial " << trial;
    EXPECT_TRUE(near(back.e, el.e, 0, 16 * eps * amplification + snap)) << "trial " << trial;
    EXPECT_TRUE(near(back.i, el.i, 0, 16 * eps + snap)) << "trial " << trial;
    const orbit_geometry expected = geometry_of(el), actual = geometry_of(back);
    const double direction_error = std::max({(actual.h_direction - expected.h_direction).norm(),
                                             (actual.e_vector - expected.e_vector).norm(),
                                             (actual.r_direction - expected.r_direction).norm()});
    EXPECT_LE(direction_error, 16 * eps * amplification + snap) << "trial " << trial;
    worst_a = std::max(worst_a, std::abs(back.a - el.a) / el.a / (eps * amplification));
    worst_direction = std::max(worst_direction, direction_error / (eps * amplification));
    if (kind == 0) {
      const double conditioning = 1 / (el.e * std::sin(el.i) * (1 - el.e));
      EXPECT_NEAR(angle_difference(back.raan, el.raan), 0, 16 * eps / std::sin(el.i));
      EXPECT_NEAR(angle_difference(back.argp, el.argp), 0, 16 * eps * conditioning);
      EXPECT_NEAR(angle_difference(back.nu, el.nu), 0, 16 * eps * conditioning);
    }
    // The conventions of the singular cases, applied exactly.
    if (el.e == 0) {
      EXPECT_EQ(back.e, 0);
    }
    if (back.e == 0) {
      EXPECT_EQ(back.argp, 0);
    }
    if (el.i == 0 || el.i == pi) {
      EXPECT_EQ(back.raan, 0);
      EXPECT_EQ(back.i, el.i);
    }
  }
  RecordProperty("worst_a_error_over_eps_amplification", std::to_string(worst_a));
  RecordProperty("worst_direction_error_over_eps_amplification", std::to_string(worst_direction));
}

TEST(Elements, RoundTrip3dFromState) {
  // States drawn directly: random position, velocity below escape speed; a third of them nearly
  // circular (velocity perpendicular, speed within 1e-16..1e-6 of circular) and a third nearly
  // equatorial (z components 1e-16..1e-6 of the in-plane ones, either sense of rotation). The
  // state is rebuilt from p = a (1 - e^2), whose relative error is that of 1 - e, so to
  // k eps / (1 - e).
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> normal;
  double worst = 0;
  for (int trial = 0; trial < primer::test::trials(10000); ++trial) {
    const double mu = std::pow(10.0, -2 + 4 * unit(rng));
    const Eigen::Vector3d direction =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double r = std::pow(10.0, -1 + 2 * unit(rng));
    state3 s{r * direction, Eigen::Vector3d(normal(rng), normal(rng), normal(rng))};
    const double tiny = std::pow(10.0, -16 + 10 * unit(rng));
    const double circular_speed = std::sqrt(mu / r);
    if (trial % 3 == 1) {
      const Eigen::Vector3d across = s.v.cross(direction).normalized();
      s.v = circular_speed * (1 + tiny * (2 * unit(rng) - 1)) * across;
    } else {
      s.v *= circular_speed * std::sqrt(1.9 * unit(rng)) / s.v.norm();
    }
    if (trial % 3 == 2) {
      s.r.z() *= tiny;
      s.v.z() = tiny * (2 * unit(rng) - 1) * s.v.norm();
    }
    const elements3 el = to_elements(s, mu);
    const state3 back = to_state(el, mu);
    const double tolerance = 48 * eps / (1 - el.e);
    EXPECT_LE(relative_error(back.r, s.r), tolerance) << "trial " << trial;
    EXPECT_LE(relative_error(back.v, s.v), tolerance) << "trial " << trial;
    worst = std::max({worst, relative_error(back.r, s.r) / tolerance * 48,
                      relative_error(back.v, s.v) / tolerance * 48});
  }
  RecordProperty("worst_state_error_over_eps_amplification", std::to_string(worst));
}

TEST(Elements, RoundTrips2d) {
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < primer::test::trials(10000); ++trial) {
    elements2 el{std::pow(10.0, -1 + 2 * unit(rng)),
                 trial % 2 ? std::pow(10.0, -16 + 10 * unit(rng)) : 0.99 * unit(rng),
                 2 * pi * unit(rng), 2 * pi * unit(rng)};
    if (trial % 10 == 1) el.e = 0;
    const double amplification = 1 / (1 - el.e);
    const state2 s = to_state(el, 3.0);
    const elements2 back = to_elements(s, 3.0);
    EXPECT_TRUE(near(back.a, el.a, 16 * eps * amplification)) << "trial " << trial;
    EXPECT_TRUE(near(back.e, el.e, 0, 16 * eps * amplification + singular_tolerance))
        << "trial " << trial;
    // The longitude argp + nu is always defined; argp alone to eps / e.
    EXPECT_NEAR(angle_difference(back.argp + back.nu, el.argp + el.nu), 0, 16 * eps);
    if (el.e > 0.01) {
      EXPECT_NEAR(angle_difference(back.argp, el.argp), 0, 16 * eps * amplification / el.e);
    }
    if (el.e == 0) {
      EXPECT_EQ(back.e, 0);
    }
    if (back.e == 0) {
      EXPECT_EQ(back.argp, 0);
    }
    const state2 again = to_state(back, 3.0);
    EXPECT_LE(relative_error(again.r, s.r), 64 * eps * amplification) << "trial " << trial;
    EXPECT_LE(relative_error(again.v, s.v), 64 * eps * amplification) << "trial " << trial;
  }
}

TEST(Elements, RoundTrip2dFromState) {
  // As round_trip_3d_from_state, in the plane, counter-clockwise.
  std::mt19937_64 rng(314159);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < primer::test::trials(10000); ++trial) {
    const double mu = std::pow(10.0, -2 + 4 * unit(rng));
    const double r = std::pow(10.0, -1 + 2 * unit(rng));
    const double angle = 2 * pi * unit(rng), circular_speed = std::sqrt(mu / r);
    const Eigen::Vector2d radial(std::cos(angle), std::sin(angle)), across(-radial.y(), radial.x());
    state2 s{r * radial, Eigen::Vector2d::Zero()};
    if (trial % 2) {
      s.v = circular_speed * (1 + std::pow(10.0, -16 + 10 * unit(rng)) * (2 * unit(rng) - 1)) *
            across;
    } else {
      const double heading = pi * unit(rng);  // counter-clockwise: a positive across component
      s.v = circular_speed * std::sqrt(1.9 * unit(rng)) *
            (std::cos(heading) * radial + std::sin(heading) * across);
    }
    const elements2 el = to_elements(s, mu);
    const state2 back = to_state(el, mu);
    const double tolerance = 48 * eps / (1 - el.e);
    EXPECT_LE(relative_error(back.r, s.r), tolerance) << "trial " << trial;
    EXPECT_LE(relative_error(back.v, s.v), tolerance) << "trial " << trial;
  }
}

TEST(Elements, TextbookExample) {
  // Vallado (2013), Fundamentals of Astrodynamics and Applications, 4th ed., example 2-5, with
  // the printed results (p = 11067.790 km, a = 36127.343 km, e = 0.83285, i = 87.87 deg,
  // raan = 227.89 deg, argp = 53.38 deg, nu = 92.335 deg) to the digits printed.
  const double mu = 398600.4418, deg = pi / 180;
  const state3 s{{6524.834, 6862.875, 6448.296}, {4.901327, 5.533756, -1.976341}};
  const elements3 el = to_elements(s, mu);
  EXPECT_NEAR(el.a * (1 - el.e * el.e), 11067.790, 0.01);
  EXPECT_NEAR(el.a, 36127.343, 0.01);
  EXPECT_NEAR(el.e, 0.83285, 1e-5);
  EXPECT_NEAR(el.i / deg, 87.87, 0.01);
  EXPECT_NEAR(el.raan / deg, 227.89, 0.01);
  EXPECT_NEAR(el.argp / deg, 53.38, 0.01);
  EXPECT_NEAR(el.nu / deg, 92.335, 0.001);
}

TEST(Elements, ClosedFormsAtPeriapsisAndApoapsis) {
  // Polar orbit, node along +y: periapsis on +y, velocity there along +z.
  const double mu = 2, a = 3, e = 0.6;
  state3 s = to_state(elements3{a, e, pi / 2, pi / 2, 0, 0}, mu);
  EXPECT_LE(relative_error(s.r, Eigen::Vector3d(0, a * (1 - e), 0)), 4 * eps);
  EXPECT_LE((s.v - Eigen::Vector3d(0, 0, std::sqrt(mu * (1 + e) / (a * (1 - e))))).norm(),
            4 * eps * s.v.norm());
  s = to_state(elements3{a, e, pi / 2, pi / 2, 0, pi}, mu);
  EXPECT_LE(relative_error(s.r, Eigen::Vector3d(0, -a * (1 + e), 0)), 4 * eps);
  EXPECT_TRUE(near(specific_energy(s, mu), -mu / (2 * a), 4 * eps));
  EXPECT_TRUE(near(angular_momentum(s).norm(), std::sqrt(mu * a * (1 - e * e)), 4 * eps));
  // Planar: periapsis along argp; angular momentum positive.
  const state2 p = to_state(elements2{a, e, 0.3, 0}, mu);
  EXPECT_LE(relative_error(p.r, a * (1 - e) * Eigen::Vector2d(std::cos(0.3), std::sin(0.3))),
            4 * eps);
  EXPECT_TRUE(near(angular_momentum(p), std::sqrt(mu * a * (1 - e * e)), 4 * eps));
  // At periapsis v^2 / 2 - mu / r cancels by a factor 2 / (1 - e).
  EXPECT_TRUE(near(specific_energy(p, mu), -mu / (2 * a), 8 * eps / (1 - e)));
}

TEST(Elements, MeanMotionAndPeriod) {
  EXPECT_EQ(mean_motion(1, 1), 1);
  EXPECT_TRUE(near(mean_motion(4, 2), std::sqrt(2.0 / 64), 2 * eps));
  // Low Earth orbit, a = 6778.137 km: period 5553.6 s.
  EXPECT_NEAR(period(6778.137, 398600.4418), 5553.6, 0.1);
}


TEST(Elements, ErrorsNameTheFieldRangeAndValue) {
  EXPECT_EQ(primer::test::input_error_message([] {
              to_state(elements3{1, 1.0, 0, 0, 0, 0}, 1);
            }),
            "orbit::to_state: 'e' must be in [0, 1), got 1");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_state(elements2{-2, 0.1, 0, 0}, 1);
            }),
            "orbit::to_state: 'a' must be > 0 and finite, got -2");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_state(elements3{1, 0.1, 4, 0, 0, 0}, 1);
            }),
            "orbit::to_state: 'i' must be in [0, 3.141592653589793], got 4");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_state(elements3{1, 0.1, 1, 0, NAN, 0}, 1);
            }),
            "orbit::to_state: 'argp' must be a finite number, got nan");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_state(elements2{1, 0.1, 0, 0}, 0);
            }),
            "orbit::to_state: 'mu' must be > 0 and finite, got 0");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_elements(state3{{1, 0, 0}, {0, 2, 0}}, 1);
            }),
            "orbit::to_elements: 'state' must be on an ellipse, specific energy v^2/2 - mu/r < 0, "
            "got 1");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_elements(state3{{1, 0, 0}, {-0.5, 0, 0}}, 1);
            }),
            "orbit::to_elements: 'state' must be on an ellipse, eccentricity < 1, got 1");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_elements(state3{{NAN, 0, 0}, {0, 1, 0}}, 1);
            }),
            "orbit::to_elements: 'state.r' must be finite, got [nan, 0, 0]");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_elements(state2{{0, 0}, {0, 1}}, 1);
            }),
            "orbit::to_elements: 'state.r' must be nonzero, got [0, 0]");
  EXPECT_EQ(primer::test::input_error_message([] {
              to_elements(state2{{1, 0}, {0, -1}}, 1);
            }),
            "orbit::to_elements: 'state' must be moving counter-clockwise, r_x v_y - r_y v_x > 0, "
            "got -1");
  EXPECT_EQ(primer::test::input_error_message([] { mean_motion(0, 1); }),
            "orbit::mean_motion: 'a' must be > 0 and finite, got 0");
}

}  // namespace
