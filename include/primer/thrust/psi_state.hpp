#pragma once
// The formulation of seed 002, section 6, in which the optimal thrust angle psi is a state
// variable, and the canonical transformation between it and the polar formulation
// (thrust/polar.hpp).
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), eqs. (6.1)-(6.8):
//   (6.1)-(6.2) lambda_u_r du_r + lambda_u_theta du_theta = lambda du_lambda + lambda_psi dpsi with
//         lambda_u_r = lambda sin psi, lambda_u_theta = lambda cos psi (lambda the primer modulus);
//   (6.3) u_lambda = u_r sin psi + u_theta cos psi (the velocity along the thrust),
//         lambda_psi = lambda (u_theta sin psi - u_r cos psi);
//   (6.4) u_r = u_lambda sin psi - lambda_psi cos psi / lambda,
//         u_theta = u_lambda cos psi + lambda_psi sin psi / lambda;
//   (6.5) H = H0 + a xi mu H1 with
//         H0 = lambda_r u_r + lambda_theta u_theta / r - lambda sin psi / r^2
//              + u_lambda lambda_psi cos psi / r + lambda_psi^2 sin psi / (lambda r),
//         H1 = lambda + mu lambda_mu / c   (u_r, u_theta in H0 written by (6.4));
//   (6.6) dpsi/dt = dH/dlambda_psi, dlambda/dt = -dH/du_lambda;
//   (6.7) d(mu lambda_mu)/dt = -a xi mu H1 (printed with the opposite sign on the right: a slip,
//         see docs/SEEDS.md);
//   (6.8) dH1/dt = -dH/du_lambda - a xi mu H1 / c.
// r, theta, mu, lambda_r, lambda_theta, lambda_mu, t and H are unchanged: the transformation is of
// Mathieu type (F = 0, eq. 1.11) but mixes state and multipliers, so H is no longer linear in the
// multipliers (it stays homogeneous of degree one in them) and the system is not of the engine's
// control-affine form; psi_state_system below integrates Hamilton's equations of H directly
// (gradients by forward automatic differentiation).
// State x = (r, theta, u_lambda, psi, mu), multipliers (lambda_r, lambda_theta, lambda, lambda_psi,
// lambda_mu). Domain: r > 0 and lambda > 0 (the primer vector does not vanish: end of section 3).
#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

namespace psi_state {
inline constexpr int r = 0;
inline constexpr int theta = 1;
inline constexpr int u_lambda = 2;
inline constexpr int psi = 3;
inline constexpr int mu = 4;
// Costate indices (offset by 5 in z = [x; lambda]): lambda_r, lambda_theta, lambda (primer
// modulus), lambda_psi, lambda_mu share the state's positions.
inline constexpr int lambda = 2;
}  // namespace psi_state

using vec10 = Eigen::Matrix<double, 10, 1>;

// H0 and H1 of eq. (6.5).
template <class S>
S psi_state_h0(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l) {
  using std::cos;
  using std::sin;
  const S& r = x(psi_state::r);
  const S& ul = x(psi_state::u_lambda);
  const S sp = sin(x(psi_state::psi)), cp = cos(x(psi_state::psi));
  const S& lam = l(psi_state::lambda);
  const S& lp = l(psi_state::psi);
  const S ur = ul * sp - lp * cp / lam;  // (6.4)
  const S ut = ul * cp + lp * sp / lam;
  return l(psi_state::r) * ur + l(psi_state::theta) * ut / r - lam * sp / (r * r) +
         ul * lp * cp / r + lp * lp * sp / (lam * r);
}
template <class S>
S psi_state_h1(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l, double c) {
  return l(psi_state::lambda) + x(psi_state::mu) * l(psi_state::mu) / c;
}

// A point of the psi-state formulation: time, state, multipliers, Hamiltonian.
struct psi_state_point {
  double t = 0.0;
  vec5 x = vec5::Zero();
  vec5 lambda = vec5::Zero();
  double H = 0.0;
};

// The canonical transformation (6.2)-(6.4) and its inverse on (state, multipliers, H). Throws
// primer::input_error unless r > 0, the primer vector (lambda_u_r, lambda_u_theta) is not zero
// (lambda > 0 on the way back) and every component is finite. psi is returned in (-pi, pi].
psi_state_point to_psi_state(const polar_point& p);
polar_point to_polar(const psi_state_point& q);

// Hamilton's equations of H = H0 + (a xi) mu H1, eq. (6.5), as a hybrid system for
// ode::propagate: mode 0 coast (xi = 0), mode 1 full thrust (xi = 1); the mode holds while H1
// has its sign (eq. 3.6), H1 of (6.5) being Hbar_1 of (3.5).
struct psi_state_system {
  static constexpr int dim = 10;
  rocket engine;

  // z' = [dH/dlambda; -dH/dx] with the thrust acceleration factor a xi = thrust (any value in
  // [0, a]: intermediate thrust on a singular arc, section 6); the gradient of H by forward
  // automatic differentiation over z (templated on the scalar, as the engine's, so that
  // ode::propagate can differentiate it again).
  template <class S>
  Eigen::Matrix<S, 10, 1> rhs_at_thrust(const S& thrust, const Eigen::Matrix<S, 10, 1>& z) const {
    using T = Eigen::AutoDiffScalar<Eigen::Matrix<S, 10, 1>>;
    Eigen::Matrix<T, 5, 1> x, l;
    for (int k = 0; k < 5; ++k) {
      x(k) = T(z(k), Eigen::Matrix<S, 10, 1>::Unit(k));
      l(k) = T(z(5 + k), Eigen::Matrix<S, 10, 1>::Unit(5 + k));
    }
    const T H =
        psi_state_h0<T>(x, l) + T(thrust) * x(psi_state::mu) * psi_state_h1<T>(x, l, engine.c);
    Eigen::Matrix<S, 10, 1> dz;
    dz.template head<5>() = H.derivatives().template tail<5>();
    dz.template tail<5>() = -H.derivatives().template head<5>();
    return dz;
  }
  template <class S>
  Eigen::Matrix<S, 10, 1> rhs(int mode, const S&, const Eigen::Matrix<S, 10, 1>& z) const {
    return rhs_at_thrust(S(mode == 1 ? engine.a : 0.0), z);
  }
  [[nodiscard]] double hamiltonian(int mode, const vec10& z) const;
  [[nodiscard]] int mode_at(const vec10& z) const { return switching(z) > 0 ? 1 : 0; }
  [[nodiscard]] double switching(const vec10& z) const {
    return psi_state_h1<double>(z.head<5>(), z.tail<5>(), engine.c);
  }
  [[nodiscard]] int guard_count(int) const { return 1; }
  template <class S>
  S guard(int mode, int, const S&, const Eigen::Matrix<S, 10, 1>& z) const {
    const Eigen::Matrix<S, 5, 1> x = z.template head<5>(), l = z.template tail<5>();
    const S h1 = psi_state_h1<S>(x, l, engine.c);
    return mode == 1 ? h1 : S(-h1);
  }
  [[nodiscard]] int next_mode(int mode, int) const { return 1 - mode; }
};

}  // namespace primer::thrust
