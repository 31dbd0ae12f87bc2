#pragma once
// Reaction-jet attitude control on an elliptic orbit: the time-varying linear problem of seed
// section 1.7, solved exactly, beside the seed's constant-Omega replacement.
//
// Seed 000_1a232b0191bd1e3e.txt (Sannomiya 1968), section 1.7. On an elliptic orbit the rate of
// the orbiting frame varies, eq. (1.36) Omega = Omega_bar [1 + 2 e cos Omega_bar (t - t_p)] (first
// order in e), and eq. (1.7) gains periodic coefficients:
//     psi'' - Omega theta' - Omega' theta = M1 / A,
//     theta'' + Omega psi' + Omega' psi = M2 / A,
//     phi'' + Omega' = M3 / A.
// Normalised as eq. (1.8) with c(tau) = t_m Omega (x1 roll, x3 yaw, x5 pitch, dots d/dtau):
//     x2' = c x4 + c' x3 + u1,   x4' = -c x2 - c' x1 + u2,   x6' = -c' + u3,
// a linear time-varying system; the pitch is forced by -c'. The seed calls its optimal control
// "a rather complicated problem" and replaces Omega by its value at the start,
// Omega_bar (1 + 2 e cos Omega_bar t_p) (tau = 0 at the start of the manoeuvre), which gives back
// the constant-coefficient problems of sections 1.5-1.6.
//
// primer solves the time-varying problem itself: time-optimal (free T, bang-bang) and fuel-optimal
// (fixed T, on-off) for the roll/yaw pair and for the pitch, by the PMP engine's shooting
// (solve/shooting.hpp) with the free-T condition H(T) = 0 (H is not constant: dH/dtau is its
// explicit part, which the Hamiltonian-drift check accounts for). No user guess: the shooting
// starts from the exact constant-rate solution (roll_yaw.hpp, pitch.hpp) and, if that does not
// converge at once, follows the homotopy blend in [0, 1] from the constant-rate sphere
// (blend = 0, where that solution is exact) to the time-varying plant (blend = 1):
//     c_blend = (1 - blend) c(0) + blend c(tau),   c'_blend = blend c'(tau),
//     B/A, C/A = 1 + blend (B/A - 1), 1 + blend (C/A - 1),
//     G_blend = (1 - blend) G(0) + blend G(tau)   (G = t_m^2 mu / r^3, gravity gradient only).
// A general body (inertia or gravity gradient) is first started from the optimum of its own
// linearisation frozen at tau = 0 (matrix-exponential Newton), by shooting directly and then by
// the same homotopy with the inertia held (blend_inertia false: blend 0 is that frozen plant
// exactly); the homotopy from the sphere is the last resort.
// The orbit's rate is the seed's eq. (1.36) or the exact Kepler rate (nonlinear.hpp); the inertia
// may be general and the gravity gradient on: the coefficients are those of linearise() in
// nonlinear.hpp (`kind` seed: eq. (1.7) as printed, with its Omega' terms; jacobian: the Jacobian
// of the nonlinear plant at rest, which has none; see nonlinear.hpp for why the two differ).
//
// Beside each exact solution the result carries the seed's replacement (the constant-rate optimum
// with c = c(0) for a sphere) and that control's miss |x(T)| when it drives the time-varying plant.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/attitude/nonlinear.hpp"
#include "primer/attitude/pitch.hpp"
#include "primer/attitude/roll_yaw.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/pmp/extremal.hpp"

namespace primer::attitude {

// c(tau), c'(tau) and G(tau) (normalised; G = t_m^2 mu / r^3) for any scalar type, so that the
// engine's automatic differentiation in tau sees their derivatives. Equals orbit_motion::at for
// doubles. Kepler: E from Kepler's equation (orbit::solve_kepler), then three Newton steps in the
// scalar type (derivatives in tau correct beyond the second order), and from E
//     1 + e cos nu = (1 - e^2) / (1 - e cos E),   sin nu = sqrt(1 - e^2) sin E / (1 - e cos E).
template <class S>
struct orbit_state {
  S rate, rate_derivative, gravity;
};

template <class S>
orbit_state<S> orbit_state_at(const orbit_motion& o, const S& tau) {
  using std::cos;
  using std::sin;
  const double c = o.c, e = o.eccentricity;
  const S m = c * (tau - o.perigee_time);  // mean anomaly
  orbit_state<S> out;
  switch (o.model) {
    case orbit_rate_model::circular:
      out.rate = S(c);
      out.rate_derivative = S(0.0);
      out.gravity = S(c * c);
      break;
    case orbit_rate_model::seed:  // eq. (1.36) and mu / r^3 to first order in e
      out.rate = c * (1.0 + 2.0 * e * cos(m));
      out.rate_derivative = -2.0 * e * c * c * sin(m);
      out.gravity = c * c * (1.0 + 3.0 * e * cos(m));
      break;
    case orbit_rate_model::kepler: {
      S E = S(orbit::solve_kepler(pmp::detail::value_of(m), e));
      for (int k = 0; k < 3; ++k) E = E - (E - e * sin(E) - m) / (1.0 - e * cos(E));
      const double p = 1.0 - e * e, root_p = std::sqrt(p);
      const S den = 1.0 - e * cos(E);
      const S k = p / den;                     // 1 + e cos nu
      const S sin_nu = root_p * sin(E) / den;  // sin nu
      out.rate = (c / (p * root_p)) * k * k;
      out.rate_derivative = (-2.0 * c * e / (p * root_p)) * k * sin_nu * out.rate;
      out.gravity = (c * c / (p * p * p)) * k * k * k;
      break;
    }
  }
  return out;
}

// The linearised attitude plant on its orbit, with the homotopy blend (1: the plant itself).
struct elliptic_plant {
  rigid_body body;                               // inertia, gravity gradient, orbit (rate model, e, tau_p)
  linearisation kind = linearisation::seed;      // eq. (1.7) as printed, or the Jacobian
  double blend = 1.0;
  bool blend_inertia = true;  // false: the inertia ratios are the body's at every blend

  // Throws primer::input_error naming the field.
  void validate() const;
  [[nodiscard]] double departure_rate() const { return body.orbit.at(0.0).rate; }  // c(0)
  [[nodiscard]] double inertia_b() const {
    return blend_inertia ? 1.0 + blend * (body.inertia_b - 1.0) : body.inertia_b;
  }
  [[nodiscard]] double inertia_c() const {
    return blend_inertia ? 1.0 + blend * (body.inertia_c - 1.0) : body.inertia_c;
  }

  template <class S>
  orbit_state<S> at(const S& tau) const {
    orbit_state<S> o = orbit_state_at(body.orbit, tau);
    if (blend == 1.0) return o;
    const orbit_point o0 = body.orbit.at(0.0);
    const double c0 = o0.rate;
    o.rate = (1.0 - blend) * c0 + blend * o.rate;
    o.rate_derivative = blend * o.rate_derivative;
    // G(0): at blend 0 with the inertia held this is linearise(body, 0) (on the sphere, blend 0
    // with the inertia blended, the gravity-gradient terms vanish whatever G is).
    o.gravity = (1.0 - blend) * o0.gravity + blend * o.gravity;
    return o;
  }
};

// Roll/yaw rows of linearise() (x1..x4), as a problem for the PMP engine.
struct elliptic_roll_yaw {
  static constexpr int state_dim = 4;
  static constexpr int control_dim = 2;
  elliptic_plant plant;

  template <class S>
  Eigen::Matrix<S, 4, 1> drift(const S& tau, const Eigen::Matrix<S, 4, 1>& x) const {
    const auto o = plant.at(tau);
    const double b = plant.inertia_b(), g = plant.inertia_c();
    const S G = plant.body.gravity_gradient ? o.gravity : S(0.0);
    const S& c = o.rate;
    const S dc = plant.kind == linearisation::seed ? o.rate_derivative : S(0.0);
    return {x(1), ((b - g) * c * c + 3.0 * (b - g) * G) * x(0) + dc * x(2) + (1.0 + b - g) * c * x(3), x(3),
            -dc * x(0) + (-c + (g - 1.0) * c / b) * x(1) - ((g - 1.0) / b) * c * c * x(2)};
  }
  template <class S>
  Eigen::Matrix<S, 4, 2> input(const S&, const Eigen::Matrix<S, 4, 1>&) const {
    Eigen::Matrix<S, 4, 2> B = Eigen::Matrix<S, 4, 2>::Zero();
    B(1, 0) = S(1.0);
    B(3, 1) = S(1.0 / plant.inertia_b());
    return B;
  }
};

// Pitch rows of linearise() (x5, x6): x6' = -c' + (3 G (B/A - 1) x5 + u3) / (C/A).
struct elliptic_pitch {
  static constexpr int state_dim = 2;
  static constexpr int control_dim = 1;
  elliptic_plant plant;

  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S& tau, const Eigen::Matrix<S, 2, 1>& x) const {
    const auto o = plant.at(tau);
    const double b = plant.inertia_b(), g = plant.inertia_c();
    const S G = plant.body.gravity_gradient ? o.gravity : S(0.0);
    return {x(1), -o.rate_derivative + (3.0 * (b - 1.0) / g) * G * x(0)};
  }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>&) const {
    return {S(0.0), S(1.0 / plant.inertia_c())};
  }
};

struct elliptic_roll_yaw_solution {
  roll_yaw_solution exact;          // the time-varying optimum (mode: Table 1.2 / 1.4 label or "")
  roll_yaw_solution constant_rate;  // the seed's replacement: c = c(0), A = B = C, exact
  double constant_rate_miss = 0.0;  // |x(T)| of the replacement's control on the time-varying plant
  double departure_rate = 0.0;      // c(0)
};

struct elliptic_pitch_solution {
  pitch_solution exact;
  pitch_solution constant_rate;     // eqs. (1.20)-(1.34): no forcing, C = A
  double constant_rate_miss = 0.0;
  double departure_rate = 0.0;
};

// Time-optimal roll/yaw control of the time-varying plant (free T, |u_i| <= 1, x(T) = 0).
elliptic_roll_yaw_solution elliptic_roll_yaw_time_optimal(const elliptic_plant& plant, const Eigen::Vector4d& x0);
// Fuel-optimal roll/yaw control for a prescribed T (eq. 1.26); T below the time-varying plant's
// minimum settling time is infeasible, with the minimum stated.
elliptic_roll_yaw_solution elliptic_roll_yaw_fuel_optimal(const elliptic_plant& plant, const Eigen::Vector4d& x0,
                                                          double T);
// Pitch. Without the gravity gradient (or with B = A) the forced double integrator
// x6' = -c' + u3 / g (g = C/A) has the same costate as eq. (1.10), and its final state is
//     x6(T) = x6 - (c(T) - c(0)) + (1/g) int u,   x5(T) = x5 + x6 T - (theta(T) - c(0) T) + (1/g) int (T - s) u,
// theta(T) = int_0^T c dtau (nu(T) - nu(0) for the Kepler rate). So reaching the origin at T is the
// constant-rate problem from the equivalent state g (x5 + c(T) T - theta(T), x6 - c(T) + c(0)):
// method closed_form solves the fuel problem by eqs. (1.30)-(1.34) from it, and the time problem at
// the first T where the equivalent state's minimum settling time (eq. 1.20) is T (a scan, then
// TOMS 748). method shooting (and any plant with the gravity gradient) uses the engine as for roll/yaw.
elliptic_pitch_solution elliptic_pitch_time_optimal(const elliptic_plant& plant, const Eigen::Vector2d& x0,
                                                    method m = method::closed_form);
elliptic_pitch_solution elliptic_pitch_fuel_optimal(const elliptic_plant& plant, const Eigen::Vector2d& x0,
                                                    double T, method m = method::closed_form);

// The body's own linearisation (linearise(), the Jacobian) on its orbit with the time origin moved
// to tau (perigee_time - tau): the time-varying plant a problem starting at tau sees.
elliptic_plant plant_from(const rigid_body& body, double tau);

// int_0^T c dtau of the orbit's rate (blend 1): cbar T for a circular orbit, eq. (1.36) integrated,
// or nu(T) - nu(0) (Kepler).
double orbit_rate_integral(const orbit_motion& orbit, double T);

// The time-varying plant's state after piecewise-constant controls from tau = 0 (RKF78, 1e-13).
Eigen::Vector4d elliptic_roll_yaw_apply(const elliptic_plant& plant, const Eigen::Vector4d& x0,
                                        const std::vector<jets_arc>& arcs);
Eigen::Vector2d elliptic_pitch_apply(const elliptic_plant& plant, const Eigen::Vector2d& x0,
                                     const std::vector<control_arc>& arcs);

}  // namespace primer::attitude
