#pragma once
// Kepler's equation and the anomaly conversions of an elliptic orbit (0 <= e < 1).
//
// Conventions: angles in radians, measured from periapsis in the direction of motion. Anomalies are
// not wrapped: every function is continuous in its angle argument and keeps the revolution count,
// so E(M + 2 pi k) = E(M) + 2 pi k and nu - E lies in (-pi, pi). The functions are
// dimensionless; the caller's time unit enters only through the mean motion n = sqrt(mu / a^3).
//
// Precision: the forms used keep full relative precision as e -> 1 near periapsis, where
// E - e sin E and 1 - e cos E cancel (they are evaluated as (1 - e) E + e (E - sin E) and
// (1 - e) + e (1 - cos E), with series for E - sin E and 1 - cos E).
//
// Bad input (e outside [0, 1), non-finite angles) throws primer::input_error naming the argument.

namespace primer::orbit {

// Solves Kepler's equation M = E - e sin E for the eccentric anomaly E, for any finite M: Markley's
// (1995) cubic starter, then Halley's method (Boost.Math), to within about an ulp.
// M is reduced modulo 2 pi (with a two-part 2 pi, so the reduction is exact to rounding for
// |M| < 2^53) and the revolution count is added back. For |M| >= 2^53 the spacing of doubles
// exceeds |E - M| <= e, and M itself is returned.
double solve_kepler(double mean_anomaly, double e);

// Solves Kepler's equation in eccentric-anomaly-difference form for dE = E - E0:
//   mean_motion_dt = dE - (1 - r0_over_a) sin dE + e_sin_e0 (1 - cos dE),
// where r0_over_a = r0 / a = 1 - e cos E0 and e_sin_e0 = e sin E0 = (r0 . v0) / sqrt(mu a)
// describe the start point (Battin 1999, An Introduction to the Mathematics and Methods of
// Astrodynamics, rev. ed., ch. 4). Unlike going through E0 and M0, this form needs no angle of
// the start point, so it stays accurate for circular orbits, and its coefficients are exact to
// rounding near periapsis of a nearly parabolic orbit. Requires r0_over_a > 0 and an implied
// eccentricity sqrt((1 - r0_over_a)^2 + e_sin_e0^2) < 1. Continuous in mean_motion_dt like
// solve_kepler.
double solve_kepler_difference(double mean_motion_dt, double r0_over_a, double e_sin_e0);

// Mean anomaly M = E - e sin E from the eccentric anomaly.
double mean_from_eccentric(double eccentric_anomaly, double e);

// True anomaly from the eccentric anomaly: nu = E + 2 atan2(beta sin E, 1 - beta cos E) with
// beta = e / (1 + sqrt(1 - e^2)) (Broucke & Cefola 1973, Celest. Mech. 7, 388-389), which keeps the
// revolution count and, unlike the tan(nu/2) form, has no branch cut at E = pi.
double true_from_eccentric(double eccentric_anomaly, double e);

// Eccentric anomaly from the true anomaly: E = nu - 2 atan2(beta sin nu, 1 + beta cos nu).
double eccentric_from_true(double true_anomaly, double e);

// Mean anomaly from the true anomaly (eccentric_from_true, then mean_from_eccentric).
double mean_from_true(double true_anomaly, double e);

// True anomaly from the mean anomaly (solve_kepler, then true_from_eccentric).
double true_from_mean(double mean_anomaly, double e);

}  // namespace primer::orbit
