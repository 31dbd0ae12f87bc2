#pragma once
// Orbital transfer of variables: from the state and multipliers at an engine cutoff, the next
// relight (the next zero of the switching signal Hbar_1, going positive) along the coast, in
// closed form where the seed gives one, by numerical propagation otherwise.
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), section 8, with the OCR slips corrected
// as derived in docs/SEEDS.md ("Relight: orbital transfer of variables (section 8)"):
//   The closed form holds for free polar angle and free time, lambda_theta = 0 and H = 0, i.e.
//   K = Lambda_t = 0 (7.25)-(7.26), so the coast multipliers are (7.28):
//     Lambda_u_r = P0 sin f, Lambda_u_theta = P0 cos f, Lambda_z = R0 - P0 cos f,
//   f the true anomaly. mu and Lambda_mu are constant on a coast and Hbar_1 = 0 at cutoff, so the
//   signal is negative exactly where the primer magnitude lambda = |(lambda_u_r, lambda_u_theta)|
//   (eqs. 3.4, 7.2) is below its cutoff value, i.e. where F(f) < F(f_c) with (8.2)
//     F(f) = (P0 cos f - R0)(3 P0 cos f + 2 e P0 cos^2 f - R0) / (1 + e cos f)^2.
//   In the state (e > 0, P0 != 0) this is G(u_theta) < G(x), G(y) = 2 y + z^3 k^2 / y^2,
//   k = 1 + e R0 / P0, x = u_theta at cutoff; G(y) = G(x) has the roots (8.15) y' = x and
//   (8.16) y'' = x (sigma + sqrt(sigma^2 + 2 sigma)), (8.17) sigma = (z / x)^3 k^2 / 4, and the
//   signal is negative strictly between them. Hence:
//   - a cutoff needs (sigma - 1/4) u_r < 0 (the signal then falls; the seed's case (1),
//     (sigma - 1/4) u_r > 0, is a point where the signal rises: a relight, not a cutoff);
//   - the relight is asymmetric, at u_theta = y'' on the way to the next apse, when the true
//     anomaly of y'' exists, test (8.18) (y'' - z)^2 <= z^2 e^2; otherwise symmetric, at f = -f_c
//     (mirror image of the cutoff in the major axis: u_r, psi, Lambda_u_r change sign);
//   - the relight state and multipliers are then the coast's at f_r: u_r = z e sin f_r,
//     u_theta = z (1 + e cos f_r), (8.20), and (8.21) Lambda_u_r = P0 sin f_r etc.; the time by
//     Kepler (7.24), the polar angle by theta_r - theta_c = f_r - f_c.
//   The root y'' is evaluated as cos f'' - cos f_c = -D / ((1 + e cos f_c)^2 g(sigma)), with
//   D = (w_c^3 - k^2) / e = 3 c + 3 e c^2 + e^2 c^3 - 2 rho - e rho^2 (c = cos f_c, rho = R0 / P0,
//   w_c = 1 + e c) and g(sigma) = 1 + 2 / (sqrt(1 + 2 / sigma) + 1), which is (8.16) without its
//   cancellation as e -> 0 or sigma -> 1/4: at e = 0 it is the circular-coast root (8.5)
//   cos f_r' = -cos f_c + 4 R0 / (3 P0) (limit 8a), and as P0 -> 0 it goes to infinity, the
//   symmetric relight f_r = -f_c (limit 8b).
//   The anomaly f_c is read from the state (atan2(u_r, u_theta - z)) or, when that is the worse
//   conditioned (e small against P0 / (|P0| + |R0|)), from the primer direction
//   atan2(Lambda_u_r, Lambda_u_theta), which (7.28) makes equal to f (mod pi); at e = 0 only the
//   primer direction defines f.
// No relight: a cutoff exactly at an apse (u_r = 0) whose other root lies beyond the opposite apse
// has a signal that is negative all round and touches zero once a revolution: it coasts forever.
//
// Numerical fallback (angle or time prescribed, lambda_theta or H != 0, a retrograde coast
// u_theta <= 0, or options.closed_form false): the coast is integrated by integrate_coast (RKF78) with events on Hbar_1 rising and on
// its extrema, up to max_revolutions osculating periods; the zero is located by TOMS 748
// (Boost.Math), on the dense output, or between a minimum and a positive maximum when a short
// positive arc fell inside one step. Hyperbolic coasts (energy >= 0) are not_applicable.
//
// Units and variables of thrust/polar.hpp; multipliers in the seed's Mayer form (coast.hpp). The
// point's H field must be finite but is not used: on a coast H = H0 of eq. (3.2), computed from
// (x, lambda); the returned point carries that H0.
//
// Use (a shooting solver jumping a coast):
//   const relight_result r = next_relight(cutoff_point, engine);
//   if (r.status == relight_status::found) resume_thrust(r.point);  // t, x, lambda at relight
//   else if (r.status == relight_status::no_relight) coast_to_the_end();  // r.reason says why
//   else report(r.reason);  // not a cutoff, or outside the domain
#include <string>

#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

enum class relight_status {
  found,           // the relight was found; point, duration and polar_angle are set
  no_relight,      // the signal stays negative: the coast goes on forever (closed form), or no
                   // zero within the search horizon (numerical fallback); see reason
  not_applicable,  // the point is not a cutoff, or the coast is outside the domain; see reason
};
const char* to_string(relight_status s);

// Which relight rule produced the result.
enum class relight_rule {
  none,        // no result
  symmetric,   // (8.15): mirror image of the cutoff in the major axis
  asymmetric,  // (8.16)-(8.21)
  circular,    // e = 0, limit 8a: (8.5) (either root)
  zero_p0,     // P0 = 0, limit 8b: symmetric, cos f_r = cos f_c
  numerical,   // the fallback
};
const char* to_string(relight_rule r);

struct relight_options {
  // The closed form is used when |lambda_theta| and |H0| are at most zero_tol * |lambda| (lambda the
  // first four multipliers): free polar angle and free time. The neglected lambda_theta, H move
  // the relight by about as much, relative.
  double zero_tol = 1e-9;
  // The point must be a cutoff: |Hbar_1| <= cutoff_tol * (lambda + |mu lambda_mu / c|).
  double cutoff_tol = 1e-8;
  bool closed_form = true;       // false forces the numerical fallback (for comparison)
  double max_revolutions = 20;   // fallback: search horizon in osculating periods, > 0
  double integration_tol = 1e-13;  // fallback: RKF78 rtol = atol, in (0, 1e-3]
  // Throws primer::input_error naming the field, the range and the value.
  void validate() const;
};

struct relight_result {
  relight_status status = relight_status::not_applicable;
  relight_rule rule = relight_rule::none;
  std::string reason;       // why not found / not applicable; empty when found
  double duration = 0.0;    // t_relight - t_cutoff (> 0 when found)
  double polar_angle = 0.0; // theta_relight - theta_cutoff (> 0 when found)
  polar_point point;        // state, multipliers and H (= H0) at the relight
  double signal = 0.0;      // Hbar_1 at the returned point (a residual, ~0 when found)
  // Closed-form diagnostics (NaN / 0 when not used):
  double sigma = 0.0;       // (8.17)
  double cos_f2 = 0.0;      // cos f'' of the root (8.16) (may lie outside [-1, 1]; inf for P0 = 0)
  bool root_exists = false; // test (8.18): |cos f''| <= 1
  int selection = 0;        // sgn((sigma - 1/4) u_r) at cutoff: -1 for every cutoff (see above)
  double f_cutoff = 0.0, f_relight = 0.0;  // true anomalies (f_relight in (f_cutoff, f_cutoff + 2 pi])
};

// The next relight after the cutoff `cutoff` (Hbar_1 = 0 there, to cutoff_tol; the thrust just
// switched off). Throws primer::input_error for non-finite input, r <= 0, mu <= 0, an invalid
// engine or options, or |Hbar_1| above cutoff_tol (field "lambda_mu"). A point where the signal
// rises, a hyperbolic coast, or a vanishing primer vector give not_applicable.
relight_result next_relight(const polar_point& cutoff, const rocket& engine,
                            const relight_options& options = {});

// The closed form on the anomaly (the core of next_relight): free angle and time, coast of
// eccentricity e in [0, 1), cutoff at true anomaly f_c in (-pi, pi], multiplier constants P0, R0
// of (7.28). status found / no_relight / not_applicable with rule, f_relight, sigma, cos_f2,
// root_exists, selection and reason filled; the point is not.
relight_result relight_anomaly(double e, double f_c, double P0, double R0, double u_r_sign);

// The free-angle, free-time coast (7.9)-(7.11), (7.28) at true anomaly f: z = Z, u_r = Z e sin f,
// u_theta = Z (1 + e cos f), Lambda_u_r = P0 sin f, Lambda_u_theta = P0 cos f,
// Lambda_z = R0 - P0 cos f; the other fields (theta, t, mu, Lambda_mu, Lambda_t = K = 0) are left
// at their defaults for the caller.
orbital_linear_point free_coast_at(double Z, double e, double f, double P0, double R0);

// The seed's formulas at a cutoff given in the orbital-linear variables (free angle and time):
// (8.17) sigma from (e, P0, R0), and (8.19) (corrected) from the cutoff values alone.
double sigma_8_17(double z, double x, double e, double P0, double R0);
double sigma_8_19(const orbital_linear_point& cutoff);
// (8.16): y'' = x (sigma + sqrt(sigma^2 + 2 sigma)).
double y_8_16(double x, double sigma);
// (8.5), limit 8a: cos f_r' = -cos f_c + 4 R0 / (3 P0).
double cos_relight_8_5(double cos_f_c, double P0, double R0);
// The asymmetric relight by (8.19)-(8.21) from the cutoff values: u_theta, u_r and the
// multipliers at relight (theta, t not set: the caller knows them from the anomaly). z, mu,
// Lambda_mu, Lambda_t, K are kept.
orbital_linear_point asymmetric_relight_8_19(const orbital_linear_point& cutoff);
// The symmetric relight (8.15): u_r and Lambda_u_r change sign, the rest is kept.
orbital_linear_point symmetric_relight_8_15(const orbital_linear_point& cutoff);

}  // namespace primer::thrust
