#pragma once
// Steering and switching without multipliers (seed 002, section 5): Faulders' steering equation
// and the cutoff/relight signal, integrated with the equations of motion (5.7) of the (h, u, v)
// formulation (thrust/huv.hpp) as a closed system in which no multiplier appears.
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), section 5, free polar angle
// (lambda_theta = 0, eq. 3.19), any duration (H any constant):
//   (5.3) psi' = v - omega, omega = dchi/dt the absolute angular rate of the thrust direction;
//   (5.4) -omega Lambda = h lambda_h cos psi + lambda_theta sin psi + v Lambda (the initial omega
//         from the multipliers);
//   (5.6) omega' = 2 omega (omega + v) tan psi - 2 omega u - 3 h^3 sin psi cos psi;
//   (5.8) Faulders: psi'' = -2 (psi' - v)(psi' - 2 v) tan psi - 2 u psi' + 3 h^3 sin psi cos psi
//         + a xi mu h cos psi;
//   (5.9) s' = u (h - 2 s) + (omega + v)(s - h) tan psi - a xi mu s / c, s = Hbar_1 / Lambda the
//         cutoff (s falls through 0) / relight (s rises through 0) signal;
//   (5.10) u (omega + v) - 2 u v cos^2 psi + (v^2 - u^2 - h^3) sin psi cos psi = 0 at departure
//         when H = 0 (free duration).
// (5.6) and (5.9) are singular where cos psi = 0 (radial thrust, which Bryson and Ho's extremal
// passes twice): there omega + v vanishes with cos psi (5.4) and the products are 0 * infinity.
// The regular form carries q = (omega + v) / cos psi = -h lambda_h / Lambda instead of omega
// (derived in docs/SEEDS.md from (hlambda_h)' = 3 h^3 Lambda sin psi - a xi mu h Lambda and (5.1)):
//   psi' = 2 v - q cos psi,  q' = (q^2 - 3 h^3) sin psi - 2 u q + a xi mu h,
//   s' = u (h - 2 s) + q (s - h) sin psi - a xi mu s / c,
// and (5.10) becomes eta = u q + (v^2 - u^2 - h^3) sin psi - 2 u v cos psi = H0 / Lambda; along any
// extremal with lambda_theta = 0, (eta + a xi mu s) Lambda = H is constant, so eta + a xi mu s = 0
// is kept when H = 0 (the seed's remark after 5.10).
// State y = (h, theta, u, v, mu, psi, w, s) with w = omega (faulders form) or q (regular form).
// Modes: 0 coast, 1 full thrust; the mode holds while s has its sign (eq. 3.6).
#include <Eigen/Core>
#include <cmath>

#include "primer/ode/hybrid.hpp"
#include "primer/thrust/huv.hpp"

namespace primer::thrust {

namespace steering {
inline constexpr int psi = 5;
inline constexpr int w = 6;  // omega or q
inline constexpr int s = 7;
}  // namespace steering

enum class steering_form {
  faulders,  // (psi, omega, s): eqs. (5.3), (5.6), (5.9) as printed
  regular,   // (psi, q, s), q = (omega + v) / cos psi: no singularity at cos psi = 0
};

using vec8 = Eigen::Matrix<double, 8, 1>;

struct steering_system {
  static constexpr int dim = 8;
  rocket engine;
  steering_form form = steering_form::regular;

  template <class S>
  Eigen::Matrix<S, 8, 1> rhs(int mode, const S&, const Eigen::Matrix<S, 8, 1>& y) const {
    using std::cos;
    using std::sin;
    using std::tan;
    const S &h = y(huv::h), &u = y(huv::u), &v = y(huv::v), &mu = y(huv::mu);
    const S &psi = y(steering::psi), &w = y(steering::w), &s = y(steering::s);
    const S sp = sin(psi), cp = cos(psi);
    const S thrust = (mode == 1 ? engine.a : 0.0) * mu;  // a xi mu
    Eigen::Matrix<S, 8, 1> dy;
    dy(huv::h) = -u * h;  // (5.7)
    dy(huv::theta) = v;
    dy(huv::u) = v * v - u * u - h * h * h + thrust * h * sp;
    dy(huv::v) = -2.0 * u * v + thrust * h * cp;
    dy(huv::mu) = thrust * mu / engine.c;
    if (form == steering_form::faulders) {
      const S tp = tan(psi);
      dy(steering::psi) = v - w;                                                           // (5.3)
      dy(steering::w) = 2.0 * w * (w + v) * tp - 2.0 * w * u - 3.0 * h * h * h * sp * cp;  // (5.6)
      dy(steering::s) =
          u * (h - 2.0 * s) + (w + v) * (s - h) * tp - thrust * s / engine.c;  // (5.9)
    } else {
      dy(steering::psi) = 2.0 * v - w * cp;
      dy(steering::w) = (w * w - 3.0 * h * h * h) * sp - 2.0 * u * w + thrust * h;
      dy(steering::s) = u * (h - 2.0 * s) + w * (s - h) * sp - thrust * s / engine.c;
    }
    return dy;
  }
  [[nodiscard]] int guard_count(int) const { return 1; }
  template <class S>
  S guard(int mode, int, const S&, const Eigen::Matrix<S, 8, 1>& y) const {
    return mode == 1 ? y(steering::s) : S(-y(steering::s));
  }
  [[nodiscard]] int next_mode(int mode, int) const { return 1 - mode; }
  [[nodiscard]] static int mode_at(const vec8& y) { return y(steering::s) > 0 ? 1 : 0; }
};

// The steering variables (psi, omega or q, s) of an (h, u, v) point: (4.6), (5.4), s = Hbar_1 /
// Lambda. Templated so that tests can differentiate them along the costate flow. (5.4) is used
// with the point's lambda_theta; the steering system itself assumes lambda_theta = 0.
template <class S>
Eigen::Matrix<S, 3, 1> steering_variables(const Eigen::Matrix<S, 5, 1>& x,
                                          const Eigen::Matrix<S, 5, 1>& l, double c,
                                          steering_form form) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S L = sqrt(l(huv::u) * l(huv::u) + l(huv::v) * l(huv::v));
  const S psi = atan2(l(huv::u), l(huv::v));
  const S sp = l(huv::u) / L, cp = l(huv::v) / L;
  const S& h = x(huv::h);
  Eigen::Matrix<S, 3, 1> out;
  out(0) = psi;
  if (form == steering_form::faulders)
    out(1) = -(h * l(huv::h) * cp + l(huv::theta) * sp) / L - x(huv::v);  // (5.4)
  else
    out(1) = -h * l(huv::h) / L;
  out(2) = h + x(huv::mu) * l(huv::mu) / (c * L);  // s Lambda = Hbar_1
  return out;
}

// The multiplier-free state of an (h, u, v) point. Throws primer::input_error unless
// lambda_theta = 0 (|lambda_theta| <= 1e-12 |lambda|: the steering equations need a free polar
// angle) and the primer vector is not zero.
vec8 steering_state(const huv_point& q, double c, steering_form form);

// Eq. (5.10) at a multiplier-free state (either form: for the regular form, eta above).
double initial_value_constraint(const vec8& y, steering_form form);

// Faulders' psi'' of eq. (5.8) from (h, u, v, mu, psi, psi') and a xi.
double faulders_psi_ddot(double h, double u, double v, double mu, double psi, double psi_dot,
                         double a_xi);

// The multiplier-free integration from (t0, y0) to t1, the throttle from the sign of s, the
// switches located as the zeros of s (ode::propagate).
ode::hybrid_outcome<8> integrate_steering(const steering_system& sys, const vec8& y0, double t0,
                                          double t1, const ode::hybrid_options& options);

}  // namespace primer::thrust
