#pragma once
// Limited-thrust rocket in a central inverse-square field, polar formulation, as a Hamiltonian
// problem for the PMP engine (pmp/extremal.hpp).
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), sections 2-3.
// Units (section 2): distance r*, acceleration g* of the field at r*, velocity sqrt(r* g*), time
// sqrt(r* / g*) (2 pi = one period of the unit circular orbit), mass M* (the departure mass).
// Parameters: a = F / (g* M*) the acceleration factor (maximum thrust over reference weight) and
// c = V_e / sqrt(r* g*) the exhaust velocity; the mass flow at full thrust is a / c (in M* per
// unit time).
//
// State x = (r, theta, u_r, u_theta, mu), mu = M* / M the reciprocal of the mass (index constants
// below). The control is the thrust acceleration factor vector u = a xi (sin psi, cos psi) in the
// ball |u| <= a (xi in [0, 1] the throttle, psi the thrust angle above the local horizon), so that
//     r' = u_r, theta' = u_theta / r, u_r' = u_theta^2 / r - 1 / r^2 + mu u_1,
//     u_theta' = -u_r u_theta / r + mu u_2, mu' = mu^2 |u| / c,
// which is eq. (3.7) of H = H0 + a xi mu H1, eqs. (3.1)-(3.3): the engine's Hamiltonian
// p . f = H0 + sigma |u| with the primer vector s = G^T p = mu (lambda_u_r, lambda_u_theta) and the
// engine switching function sigma = |s| + p . g = mu (lambda + mu lambda_mu / c) = mu Hbar_1,
// eq. (3.5); the ball set's maximiser is the thrust along the primer vector, eq. (3.4), and full
// thrust when Hbar_1 > 0, cutoff when Hbar_1 < 0, eq. (3.6). The costate equations (3.8): -dH/dq by
// hand (adjoint_drift below, tested against the engine's AD); lambda_theta, H constant (3.9).
//
// Planar: the state layout and the terminal functions name their components, so a 3-D model
// (r, two angles, three velocity components) can sit beside this one without changing the engine.
#include <Eigen/Core>
#include <cmath>

namespace primer::thrust {

// Indices of the polar state (and of its costate, offset by polar_model::state_dim in z = [x; p]).
namespace polar {
inline constexpr int r = 0;
inline constexpr int theta = 1;
inline constexpr int u_r = 2;
inline constexpr int u_theta = 3;
inline constexpr int mu = 4;
}  // namespace polar

// The formulations max_radius.hpp and orbit_transfer.hpp shoot in (seed sections 3, 4); the
// psi-as-state (section 6) and orbital-linear (section 7, theta independent) ones are shot by
// thrust/formulation_shooting.hpp (canonical_formulation).
enum class formulation { polar, huv };

// The engine of seed section 2.
struct rocket {
  double a = 0.1405;           // acceleration factor F / (g* M*), > 0
  double c = 0.1405 / 0.0749;  // exhaust velocity V_e / sqrt(r* g*), > 0
  // Throws primer::input_error naming the field, the range and the value.
  void validate() const;
};

// Dynamics of eq. (3.7) for the engine; the control enters through input() (thrust acceleration
// times mu) and norm_input() (the mass flow).
struct polar_model {
  static constexpr int state_dim = 5;
  static constexpr int control_dim = 2;
  double c = 0.1405 / 0.0749;  // exhaust velocity

  template <class S>
  Eigen::Matrix<S, 5, 1> drift(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    const S& r = x(polar::r);
    const S& ur = x(polar::u_r);
    const S& ut = x(polar::u_theta);
    Eigen::Matrix<S, 5, 1> f;
    f(polar::r) = ur;
    f(polar::theta) = ut / r;
    f(polar::u_r) = ut * ut / r - 1.0 / (r * r);
    f(polar::u_theta) = -ur * ut / r;
    f(polar::mu) = S(0.0);
    return f;
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 5, 2> G = Eigen::Matrix<S, 5, 2>::Zero();
    G(polar::u_r, 0) = x(polar::mu);
    G(polar::u_theta, 1) = x(polar::mu);
    return G;
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> norm_input(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 5, 1> g = Eigen::Matrix<S, 5, 1>::Zero();
    g(polar::mu) = x(polar::mu) * x(polar::mu) / c;
    return g;
  }
  // d/dx [p . f(x, u)] for fixed u and |u| (f the right-hand side (3.7) above), so that the adjoint
  // system (3.8), p' = -dH/dq, is the engine's without automatic differentiation:
  //   dH/dr = -lambda_theta u_theta / r^2 + lambda_u_r (2 / r^3 - u_theta^2 / r^2)
  //           + lambda_u_theta u_r u_theta / r^2,   dH/dtheta = 0,
  //   dH/du_r = lambda_r - lambda_u_theta u_theta / r,
  //   dH/du_theta = lambda_theta / r + 2 lambda_u_r u_theta / r - lambda_u_theta u_r / r,
  //   dH/dmu = lambda_u_r u_1 + lambda_u_theta u_2 + 2 lambda_mu mu |u| / c.
  // Tested against the AD of H (tests/thrust/test_polar.cpp).
  template <class S>
  Eigen::Matrix<S, 5, 1> adjoint_drift(const S&, const Eigen::Matrix<S, 5, 1>& x,
                                       const Eigen::Matrix<S, 5, 1>& p,
                                       const Eigen::Matrix<S, 2, 1>& u, const S& magnitude) const {
    const S& r = x(polar::r);
    const S& ur = x(polar::u_r);
    const S& ut = x(polar::u_theta);
    const S ir = 1.0 / r;
    const S ir2 = ir * ir;
    Eigen::Matrix<S, 5, 1> d;
    d(polar::r) = ir2 * (-p(polar::theta) * ut + p(polar::u_r) * (2.0 * ir - ut * ut) +
                         p(polar::u_theta) * ur * ut);
    d(polar::theta) = S(0.0);
    d(polar::u_r) = p(polar::r) - p(polar::u_theta) * ut * ir;
    d(polar::u_theta) = ir * (p(polar::theta) + 2.0 * p(polar::u_r) * ut - p(polar::u_theta) * ur);
    d(polar::mu) = p(polar::u_r) * u(0) + p(polar::u_theta) * u(1) +
                   2.0 * p(polar::mu) * x(polar::mu) * magnitude / c;
    return d;
  }
};

// The seed's Hamiltonian pieces at a point (x, lambda) of the polar formulation, for checks and
// for the coast formulas: H0 of eq. (3.2) and Hbar_1 of eq. (3.5).
template <class S>
S polar_h0(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l) {
  const S& r = x(polar::r);
  const S& ur = x(polar::u_r);
  const S& ut = x(polar::u_theta);
  return l(polar::r) * ur + l(polar::theta) * ut / r +
         l(polar::u_r) * (ut * ut / r - 1.0 / (r * r)) - l(polar::u_theta) * ur * ut / r;
}
template <class S>
S polar_h1_max(const Eigen::Matrix<S, 5, 1>& x, const Eigen::Matrix<S, 5, 1>& l, double c) {
  using std::sqrt;
  return sqrt(l(polar::u_r) * l(polar::u_r) + l(polar::u_theta) * l(polar::u_theta)) +
         x(polar::mu) * l(polar::mu) / c;
}

}  // namespace primer::thrust
