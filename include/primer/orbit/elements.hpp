#pragma once
// Classical orbital elements <-> Cartesian state of an elliptic two-body orbit, in 2-D and 3-D.
//
// Units: any consistent set; mu is the gravitational parameter in length^3 / time^2 (mu = 1 in
// nondimensional units). Angles in radians.
//
// Frames and signs: the state is inertial and centred on the attracting body. In 3-D, i in [0, pi]
// is the angle from +z to the angular momentum h = r x v; raan in [0, 2 pi) is the angle from +x
// to the ascending node z x h, about +z; argp and nu in [0, 2 pi) are measured in the orbit plane
// in the direction of motion, argp from the node to periapsis and nu from periapsis to r. In 2-D,
// motion is counter-clockwise (h = r_x v_y - r_y v_x > 0) and argp is measured from +x.
//
// Singular cases (an angle is undefined, so a convention fixes it; to_elements applies it when the
// orbit is singular to within singular_tolerance, and to_state accepts any values):
//   equatorial (sin i < singular_tolerance): i = 0 or pi exactly and raan = 0, so the node is +x
//     and argp (or, if also circular, nu) is measured from +x in the direction of motion;
//   circular (e < singular_tolerance): e = 0 and argp = 0, so nu is the argument of latitude
//     (from the node) or, if also equatorial, the true longitude (from +x).
// Either way the state round-trips; only the split between the coupled angles is conventional.
// Near, not at, a singular case the elements are ill conditioned (raan to eps / sin i, argp and
// nu to eps / e) while the state they describe is not.
//
// Elliptic orbits only: e in [0, 1), a > 0, specific energy < 0; anything else throws
// primer::input_error naming the field.
#include <Eigen/Core>
#include <string_view>

namespace primer::orbit {

// Below this, e and sin i count as zero. It is four times the rounding noise with which a state
// built from e = 0 determines e (about 1e-15), so applying a convention moves a state by no more
// than a few times that noise.
inline constexpr double singular_tolerance = 4e-15;

// Elements of a planar orbit.
struct elements2 {
  double a = 1;     // semi-major axis, > 0
  double e = 0;     // eccentricity, in [0, 1)
  double argp = 0;  // argument of periapsis, from +x, counter-clockwise
  double nu = 0;    // true anomaly, from periapsis
};

// Elements of an orbit in space.
struct elements3 {
  double a = 1;     // semi-major axis, > 0
  double e = 0;     // eccentricity, in [0, 1)
  double i = 0;     // inclination, in [0, pi]
  double raan = 0;  // right ascension of the ascending node, from +x about +z
  double argp = 0;  // argument of periapsis, from the node in the direction of motion
  double nu = 0;    // true anomaly, from periapsis
};

// Cartesian state in the plane.
struct state2 {
  Eigen::Vector2d r = Eigen::Vector2d::Zero();  // position
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // velocity
};

// Cartesian state in space.
struct state3 {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  // position
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // velocity
};

// Throws primer::input_error, its message prefixed with context, unless mu is positive and finite
// and the state is finite with r != 0: what every function of a state here requires.
void validate(const state2& state, double mu, std::string_view context);
void validate(const state3& state, double mu, std::string_view context);

// Position and velocity on the orbit described by the elements.
state2 to_state(const elements2& elements, double mu);
state3 to_state(const elements3& elements, double mu);

// Elements of the orbit through the state; throws unless the orbit is an ellipse (and, in 2-D,
// counter-clockwise).
elements2 to_elements(const state2& state, double mu);
elements3 to_elements(const state3& state, double mu);

// Mean motion n = sqrt(mu / a^3).
double mean_motion(double a, double mu);

// Orbital period 2 pi / n.
double period(double a, double mu);

// Specific orbital energy v^2 / 2 - mu / r, = -mu / (2 a) on an ellipse.
double specific_energy(const state2& state, double mu);
double specific_energy(const state3& state, double mu);

// Specific angular momentum r x v: its z component in 2-D, the vector in 3-D.
double angular_momentum(const state2& state);
Eigen::Vector3d angular_momentum(const state3& state);

}  // namespace primer::orbit
