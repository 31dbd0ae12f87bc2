#pragma once
// The orbital-linear formulation of seed 002, section 7 (theta the independent variable), as a
// Hamiltonian problem for the PMP engine (pmp/extremal.hpp, whose "time" argument is theta here).
// The canonical map (7.1)-(7.2) to and from the polar formulation is to_orbital_linear /
// to_polar in thrust/coast.hpp; this header gives the model and the vector form of its points.
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), eqs. (7.1)-(7.8):
//   (7.1) z = 1 / (r u_theta); extended state X = (z, t, u_r, u_theta, mu), multipliers
//         Lambda = (Lambda_z, Lambda_t, Lambda_u_r, Lambda_u_theta, Lambda_mu), Hamiltonian K;
//   (7.2) lambda_theta = -K, H = -Lambda_t (and the others, see coast.hpp);
//   (7.3)-(7.5) K = K0 + a xi mu K1,
//         K0 = Lambda_t / (z u_theta^2) + (u_theta - z) Lambda_u_r - u_r Lambda_u_theta,
//         K1 = (Lambda_u_r sin psi + Lambda_u_theta cos psi) / (z u_theta^2)
//              - Lambda_z cos psi / u_theta^3 + mu Lambda_mu / (c z u_theta^2)
//         (printed - Lambda_z cos psi / u_theta^2: an OCR slip, the power is 3 as in dz/dtheta of
//         7.7 and in lambda_u_theta / (z u_theta^2) of 7.2; see docs/SEEDS.md);
//   (7.6) dt/dtheta = 1 / (z u_theta^2);
//   (7.7) dz/dtheta = -a xi mu cos psi / u_theta^3, du_r/dtheta = u_theta - z + a xi mu sin psi /
//         (z u_theta^2), du_theta/dtheta = -u_r + a xi mu cos psi / (z u_theta^2),
//         dmu/dtheta = a xi mu^2 / (c z u_theta^2);
//   (7.8) the adjoint equations (checked term by term in the tests).
// Engine form: control u = a xi (sin psi, cos psi) in the ball |u| <= a, input G(u_r, 0) =
// G(u_theta, 1) = mu / (z u_theta^2), G(z, 1) = -mu / u_theta^3, mass flow g(mu) = mu^2 /
// (c z u_theta^2). The primer vector G^T Lambda = (lambda_u_r, lambda_u_theta) mu / (z u_theta^2)
// (by 7.2) points as in polar coordinates, and the engine's switching function is
// mu K1max = mu Hbar_1 dt/dtheta: the same sign as Hbar_1 (3.5) for a prograde motion
// (z u_theta^2 = u_theta / r > 0, the domain of the map). K and Lambda_t are the isoperimetric
// constants of the polar angle and of the duration (K is constant since theta does not appear,
// Lambda_t since t does not).
#include <Eigen/Core>

#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

namespace orbital_linear {
inline constexpr int z = 0;
inline constexpr int t = 1;
inline constexpr int u_r = 2;
inline constexpr int u_theta = 3;
inline constexpr int mu = 4;
}  // namespace orbital_linear

struct orbital_linear_model {
  static constexpr int state_dim = 5;
  static constexpr int control_dim = 2;
  double c = 0.1405 / 0.0749;  // exhaust velocity

  template <class S>
  Eigen::Matrix<S, 5, 1> drift(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    const S& z = x(orbital_linear::z);
    const S& ur = x(orbital_linear::u_r);
    const S& ut = x(orbital_linear::u_theta);
    Eigen::Matrix<S, 5, 1> f;
    f(orbital_linear::z) = S(0.0);
    f(orbital_linear::t) = 1.0 / (z * ut * ut);  // (7.6)
    f(orbital_linear::u_r) = ut - z;             // (7.7)
    f(orbital_linear::u_theta) = -ur;
    f(orbital_linear::mu) = S(0.0);
    return f;
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    const S& z = x(orbital_linear::z);
    const S& ut = x(orbital_linear::u_theta);
    const S& mu = x(orbital_linear::mu);
    Eigen::Matrix<S, 5, 2> G = Eigen::Matrix<S, 5, 2>::Zero();
    G(orbital_linear::u_r, 0) = mu / (z * ut * ut);
    G(orbital_linear::u_theta, 1) = mu / (z * ut * ut);
    G(orbital_linear::z, 1) = -mu / (ut * ut * ut);
    return G;
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> norm_input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    const S& z = x(orbital_linear::z);
    const S& ut = x(orbital_linear::u_theta);
    const S& mu = x(orbital_linear::mu);
    Eigen::Matrix<S, 5, 1> g = Eigen::Matrix<S, 5, 1>::Zero();
    g(orbital_linear::mu) = mu * mu / (c * z * ut * ut);
    return g;
  }
};

// K0 of eq. (7.4) and K1 of (7.5) at the thrust angle psi.
template <class S>
S orbital_linear_k0(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l) {
  const S& z = x(orbital_linear::z);
  const S& ur = x(orbital_linear::u_r);
  const S& ut = x(orbital_linear::u_theta);
  return l(orbital_linear::t) / (z * ut * ut) + (ut - z) * l(orbital_linear::u_r) -
         ur * l(orbital_linear::u_theta);
}
template <class S>
S orbital_linear_k1(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l, double psi,
                    double c) {
  using std::cos;
  using std::sin;
  const S& z = x(orbital_linear::z);
  const S& ut = x(orbital_linear::u_theta);
  const S& mu = x(orbital_linear::mu);
  return (l(orbital_linear::u_r) * sin(psi) + l(orbital_linear::u_theta) * cos(psi)) /
             (z * ut * ut) -
         l(orbital_linear::z) * cos(psi) / (ut * ut * ut) +
         mu * l(orbital_linear::mu) / (c * z * ut * ut);
}

// An orbital_linear_point (coast.hpp) as the engine's z = [X; Lambda] and back (K, not part of z,
// given separately; theta is the independent variable).
Eigen::Matrix<double, 10, 1> to_vector(const orbital_linear_point& o);
orbital_linear_point orbital_linear_point_of(double theta, const Eigen::Matrix<double, 10, 1>& z,
                                             double K);

}  // namespace primer::thrust
