#pragma once
// Coast arcs (engine off, xi = 0) in closed form: the state AND the multipliers of the polar
// formulation, through the orbital-linear variables of seed section 7.
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), section 7, with the OCR slips
// corrected as derived in docs/SEEDS.md ("Fraeijs de Veubeke 1965 (limited thrust)"):
//   canonical change (7.1)-(7.2): z = 1 / (r u_theta), theta the independent variable,
//     lambda_r = -z^2 u_theta Lambda_z, lambda_theta = -K, lambda_u_r = Lambda_u_r,
//     lambda_u_theta = Lambda_u_theta - (z / u_theta) Lambda_z, lambda_mu = Lambda_mu, H =
//     -Lambda_t;
//   coast integrals (7.9)-(7.13): z = Z, u_r = Z e sin f, u_theta = Z (1 + e cos f), mu = M,
//     1 / r = Z^2 (1 + e cos f), f = theta - theta_0 the true anomaly;
//   multipliers (7.15): Lambda_u_r = P sin f + Q cos f, Lambda_u_theta = P cos f - Q sin f, with
//     (7.18) P = P0 + 2 Lambda_t / (Z^4 (1-e^2)^{5/2}) [(1 + e^2) sin E - (3/2) e E - (e/4) sin
//     2E],
//            Q = Q0 - 2 Lambda_t / (Z^4 (1-e^2)^2) [1 - cos E - (e/4) (1 - cos 2E)]
//     (the printed (7.18) has (1-e^2)^{3/2} and "- 3/2 E" in P: both slips, see SEEDS.md);
//   (7.21)-(7.22): Lambda_z + Lambda_u_theta = R0 + Lambda_t / (Z^4 (1-e^2)^{5/2})
//     [3 E + e (e^2 - 5) sin E + (e^2 / 2) sin 2E];
//   (7.23) K = e Z Q0 + Lambda_t / (Z^3 (1 + e)^2);
//   (7.24) Kepler: t = t_0 + (E - e sin E) / (Z^3 (1 - e^2)^{3/2}) (printed Z^2: a slip; the mean
//     motion of a = 1 / (Z^2 (1 - e^2)) is Z^3 (1 - e^2)^{3/2}).
// P0, Q0 are Lambda_u_theta, Lambda_u_r at the pericentre E = 0, R0 - P0 is Lambda_z there; the
// anomalies are not wrapped (E keeps the revolution count), so the secular E terms continue
// over many revolutions. Lambda_mu and mu are constant on a coast.
//
// Domain: elliptic coasts 0 <= e < 1 with u_theta > 0 (prograde; z needs u_theta != 0). e = 0 is
// allowed (theta_0 is then the polar angle of the given point).
//
// Multipliers are the seed's (Mayer form, H = H0 of eq. 3.2 on a coast); the engine's costate of
// a problem without a running cost (thrust/polar.hpp with time weight 0) is the same.
#include <Eigen/Core>
#include <span>

#include "primer/ode/integrator.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

using vec5 = Eigen::Matrix<double, 5, 1>;

// A point of the polar formulation: time, state (r, theta, u_r, u_theta, mu), multipliers
// (lambda_r, lambda_theta, lambda_u_r, lambda_u_theta, lambda_mu) and the Hamiltonian H.
struct polar_point {
  double t = 0.0;
  vec5 x = vec5::Zero();
  vec5 lambda = vec5::Zero();
  double H = 0.0;
};

// The orbital-linear variables of eqs. (7.1)-(7.2) at a point: z, t, u_r, u_theta, mu and
// Lambda_z, Lambda_t, Lambda_u_r, Lambda_u_theta, Lambda_mu, K.
struct orbital_linear_point {
  double theta = 0.0;
  double z = 0.0, t = 0.0, u_r = 0.0, u_theta = 0.0, mu = 0.0;
  double Lambda_z = 0.0, Lambda_t = 0.0, Lambda_u_r = 0.0, Lambda_u_theta = 0.0, Lambda_mu = 0.0;
  double K = 0.0;
};
// Eq. (7.2) forward (polar -> orbital-linear) and back. Throws primer::input_error unless
// r > 0 and u_theta > 0.
orbital_linear_point to_orbital_linear(const polar_point& p);
polar_point to_polar(const orbital_linear_point& o);

// The constants of a coast: eqs. (7.9)-(7.13), (7.18), (7.22), (7.24).
struct coast_elements {
  double Z = 0.0;                       // reciprocal angular momentum (7.9)
  double e = 0.0;                       // eccentricity (7.13)
  double theta0 = 0.0;                  // polar angle of the pericentre (7.13)
  double t0 = 0.0;                      // epoch of the pericentre (7.24)
  double P0 = 0.0, Q0 = 0.0, R0 = 0.0;  // multiplier constants at the pericentre (7.18), (7.22)
  double Lambda_t = 0.0;                // -H, constant
  double K = 0.0;                       // -lambda_theta, constant
  double mu = 0.0;                      // (7.12)
  double Lambda_mu = 0.0;               // constant on a coast
  [[nodiscard]] double mean_motion() const;  // Z^3 (1 - e^2)^{3/2}
};

// The constants of the coast through a point. Throws primer::input_error unless r > 0,
// u_theta > 0 and the osculating orbit is elliptic (e < 1), naming the field and its value.
coast_elements coast_elements_of(const polar_point& p);

// The polar point at time t on the coast (any t, forward or backward, any number of
// revolutions): Kepler's equation (7.24), then (7.10)-(7.12), (7.15), (7.18), (7.22), (7.2).
polar_point coast_at(const coast_elements& c, double t);
// The same in the orbital-linear variables.
orbital_linear_point coast_orbital_linear_at(const coast_elements& c, double t);

// The coast by numerical integration: RKF78 at rtol = atol = tol on z = [x; lambda] with the
// polar model's engine right-hand side in the coast mode (throttle piece 0, u = 0), H set from
// the end point. The fallback where the closed form does not apply, and its independent check.
struct numerical_coast {
  polar_point point;
  ode::status status = ode::status::completed;
  int event_index = -1;  // which of `events` stopped it (status event)
};
// With `events` (functions of z = [x; lambda], see ode/integrator.hpp) the integration stops at the
// first one that triggers (status ode::status::event) and point.t is the time reached; the
// relight search (thrust/relight.hpp) stops on the rising switching signal this way.
numerical_coast integrate_coast(const polar_point& p, double t1, double tol = 1e-15,
                                std::span<const ode::event<10>> events = {});

// Eq. (7.23): K of the coast from its constants.
double coast_k(const coast_elements& c);

// Special cases. Polar angle free (7.25), K = 0: Q0 from (7.23) = -Lambda_t / (e Z^4 (1 + e)^2).
double q0_angle_free(double Z, double e, double Lambda_t);
// Time free (7.26)-(7.27), Lambda_t = 0: P, Q constant; returns (Lambda_u_r, Lambda_u_theta,
// Lambda_z) at true anomaly f; K = e Z Q0.
Eigen::Vector3d multipliers_time_free(double P0, double Q0, double R0, double f);
// Neither angle nor time specified (7.28): Lambda_t = K = 0 (hence Q0 = 0 when e > 0).
Eigen::Vector3d multipliers_free(double P0, double R0, double f);

// Eq. (7.19) (with the slips corrected): (1 - e cos E) Lambda_u_r and (1 - e cos E) Lambda_u_theta
// as functions of the eccentric anomaly.
Eigen::Vector2d eq_7_19(const coast_elements& c, double E);

}  // namespace primer::thrust
