#pragma once
// The (h, u, v) formulation of seed 002, section 4, as a Hamiltonian problem for the PMP engine,
// and the canonical transformation between it and the polar formulation (thrust/polar.hpp).
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), eqs. (4.1)-(4.7) and (5.7):
//   (4.1) h = 1 / r, u = u_r / r, v = u_theta / r; theta and mu unchanged;
//   (4.3) lambda_r = -h^2 lambda_h - u h lambda_u - v h lambda_v (printed -lambda_h / r^2 -
//         (u_r / r^2) lambda_u - (u_theta / r^2) lambda_v: the same), lambda_u_r = h lambda_u,
//         lambda_u_theta = h lambda_v; lambda_theta, lambda_mu and H unchanged (a point
//         transformation independent of t: Mathieu type, F = 0, eq. 1.11);
//   (4.4) H0 = -u h lambda_h + v lambda_theta + (v^2 - u^2 - h^3) lambda_u - 2 u v lambda_v;
//   (4.5) H1 = h (lambda_u sin psi + lambda_v cos psi) + mu lambda_mu / c;
//   (4.6)-(4.7) sin psi = lambda_u / Lambda, cos psi = lambda_v / Lambda, Lambda = r lambda;
//   (5.7) h' = -u h, theta' = v, u' = v^2 - u^2 - h^3 + a xi mu h sin psi,
//         v' = -2 u v + a xi mu h cos psi, mu' = a xi mu^2 / c.
// Engine form as for the polar model: control u = a xi (sin psi, cos psi) in the ball |u| <= a,
// input G(u, 0) = G(v, 1) = mu h, mass flow norm_input g(mu) = mu^2 / c; the engine's switching
// function is then mu (h Lambda + mu lambda_mu / c) = mu Hbar_1, the same value as in polar
// coordinates (Hbar_1 is invariant: h Lambda = lambda).
#include <Eigen/Core>

#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

namespace huv {
inline constexpr int h = 0;
inline constexpr int theta = 1;
inline constexpr int u = 2;
inline constexpr int v = 3;
inline constexpr int mu = 4;
}  // namespace huv

struct huv_model {
  static constexpr int state_dim = 5;
  static constexpr int control_dim = 2;
  double c = 0.1405 / 0.0749;  // exhaust velocity

  template <class S>
  Eigen::Matrix<S, 5, 1> drift(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    const S& h = x(huv::h);
    const S& u = x(huv::u);
    const S& v = x(huv::v);
    Eigen::Matrix<S, 5, 1> f;
    f(huv::h) = -u * h;
    f(huv::theta) = v;
    f(huv::u) = v * v - u * u - h * h * h;
    f(huv::v) = -2.0 * u * v;
    f(huv::mu) = S(0.0);
    return f;
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 5, 2> G = Eigen::Matrix<S, 5, 2>::Zero();
    G(huv::u, 0) = x(huv::mu) * x(huv::h);
    G(huv::v, 1) = x(huv::mu) * x(huv::h);
    return G;
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> norm_input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 5, 1> g = Eigen::Matrix<S, 5, 1>::Zero();
    g(huv::mu) = x(huv::mu) * x(huv::mu) / c;
    return g;
  }
};

// H0 of eq. (4.4) and the maximised H1 of (4.5)-(4.7), h Lambda + mu lambda_mu / c.
template <class S>
S huv_h0(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l) {
  const S& h = x(huv::h);
  const S& u = x(huv::u);
  const S& v = x(huv::v);
  return -u * h * l(huv::h) + v * l(huv::theta) + (v * v - u * u - h * h * h) * l(huv::u) -
         2.0 * u * v * l(huv::v);
}
template <class S>
S huv_h1_max(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l, double c) {
  using std::sqrt;
  return x(huv::h) * sqrt(l(huv::u) * l(huv::u) + l(huv::v) * l(huv::v)) +
         x(huv::mu) * l(huv::mu) / c;
}

// A point of the (h, u, v) formulation: time, state (h, theta, u, v, mu), multipliers
// (lambda_h, lambda_theta, lambda_u, lambda_v, lambda_mu), Hamiltonian H.
struct huv_point {
  double t = 0.0;
  vec5 x = vec5::Zero();
  vec5 lambda = vec5::Zero();
  double H = 0.0;
};

// The canonical transformation (4.1), (4.3) and its inverse, on (state, multipliers, H). Throws
// primer::input_error unless r > 0 (h > 0) and every component is finite.
huv_point to_huv(const polar_point& p);
polar_point to_polar(const huv_point& q);

}  // namespace primer::thrust
