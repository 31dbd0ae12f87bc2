#pragma once
// The exact linearisation of two-body relative motion about an elliptic orbit of any eccentricity
// e in [0, 1) (the Tschauner-Hempel equations, here in time form), in the frame and units of
// transfer/rotating_frame.hpp: i along-track, j radially outward, k = i x j = -h; lengths in the
// reference orbit's semilatus rectum l, tau = n t (n its mean motion), tau = 0 at perigee:
//     x'' = -2 w y' - w' y + (w^2 - k) x + u1
//     y'' =  2 w x' + w' x + (w^2 + 2 k) y + u2
//     z'' = -k z + u3
// with theta = true anomaly at tau (Kepler's equation), w = dtheta/dtau = (1 + e cos theta)^2 /
// (1 - e^2)^(3/2), w' = dw/dtau = -2 e sin theta (1 + e cos theta)^3 / (1 - e^2)^3 and
// k = mu / (r^3 n^2) = (1 + e cos theta)^3 / (1 - e^2)^3 (derivation: docs/SEEDS.md, chapter 3,
// "Eqs. 3.11-3.12"). Seed 000's eqs. 3.11-3.12 are its first order in e.
//
// State-transition matrix in closed form, Phi(t, s) = Psi(t) Psi(s)^{-1}, from a fundamental
// matrix Psi whose columns are the variations of the Kepler motion (the same construction as
// Yamanaka and Ankersen's, 2002, derived here in this frame; docs/SEEDS.md, "Tschauner-Hempel
// fundamental matrix"). With theta the true anomaly, rho = 1 + e cos theta, q = 1 - e^2 and the
// scaled in-plane coordinates X = rho y (radial), Y = rho x (along-track), which obey
// X'' = 3 X / rho + 2 Y', Y'' = -2 X' in theta, four solutions are
//   S1 (time shift, less a rotation):  X = rho sin theta,  Y = (1 + rho) cos theta
//   S2 (rotation of the apse line):    X = 0,              Y = 1
//   S3 (eccentricity at fixed a):      X = (e sin^2 theta (1 + rho) - q cos theta) / (q rho) - 2 e / q,
//                                      Y = (1 + rho) sin theta / q
//   S4 (semilatus rectum, with the drift of the mean motion):
//                                      X = 1 - 3 e rho sin theta tau / (2 q^{3/2}),
//                                      Y = -3 rho^2 tau / (2 q^{3/2})
// (tau the mean anomaly, not reduced), and out of plane Z = rho z obeys Z'' = -Z: Z = cos theta,
// sin theta. They stay independent at e = 0 (the Clohessy-Wiltshire solutions). The LQ engine uses
// the closed form (closed_form_transition) with its Gramian by Gauss-Legendre quadrature.
#include <cmath>

#include "primer/orbit/kepler.hpp"
#include "primer/transfer/lq.hpp"

namespace primer::transfer {

struct elliptic_linear {
  static constexpr int state_dim = 6;
  static constexpr int control_dim = 3;
  double e = 0.0;  // eccentricity of the reference orbit, in [0, 1)

  [[nodiscard]] matrix<6, 6> a(double tau) const {
    const double theta = orbit::true_from_mean(tau, e);
    const double q = 1.0 - e * e;
    const double rho = 1.0 + e * std::cos(theta);
    const double w = rho * rho / (q * std::sqrt(q));
    const double wd = -2.0 * e * std::sin(theta) * rho * rho * rho / (q * q * q);
    const double k = rho * rho * rho / (q * q * q);
    matrix<6, 6> m = matrix<6, 6>::Zero();
    m(0, 1) = 1.0;
    m(1, 0) = w * w - k;
    m(1, 2) = -wd;
    m(1, 3) = -2.0 * w;
    m(2, 3) = 1.0;
    m(3, 0) = wd;
    m(3, 1) = 2.0 * w;
    m(3, 2) = w * w + 2.0 * k;
    m(4, 5) = 1.0;
    m(5, 4) = -k;
    return m;
  }
  [[nodiscard]] matrix<6, 3> b(double) const {
    matrix<6, 3> m = matrix<6, 3>::Zero();
    m(1, 0) = 1.0;
    m(3, 1) = 1.0;
    m(5, 2) = 1.0;
    return m;
  }
  // The fundamental matrix Psi(tau) of the columns S1 ... S4 (in-plane, rows x, x', y, y') and the
  // two out-of-plane solutions (rows z, z'); block-diagonal.
  [[nodiscard]] matrix<6, 6> fundamental(double tau) const;
  // Phi(t, s) = Psi(t) Psi(s)^{-1}.
  [[nodiscard]] matrix<6, 6> transition(double t, double s) const;
};

}  // namespace primer::transfer
