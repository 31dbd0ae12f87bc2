#include "primer/transfer/elliptic_linear.hpp"

#include <Eigen/LU>

namespace primer::transfer {

matrix<6, 6> elliptic_linear::fundamental(double tau) const {
  // The solutions in theta (elliptic_linear.hpp, derivation in docs/SEEDS.md) and their theta
  // derivatives, then x = Y / rho, y = X / rho, z = Z / rho with d/dtau = w d/dtheta and
  // d(F / rho)/dtheta = F' / rho + F e sin theta / rho^2.
  const double th = orbit::true_from_mean(tau, e);
  const double c = std::cos(th), s = std::sin(th);
  const double q = 1.0 - e * e, q32 = q * std::sqrt(q);
  const double rho = 1.0 + e * c, drho = -e * s;
  const double w = rho * rho / q32;  // dtheta/dtau
  // Columns: X, X', Y, Y' for S1 .. S4.
  double X[4], dX[4], Y[4], dY[4];
  X[0] = rho * s;
  dX[0] = c + e * (c * c - s * s);
  Y[0] = (1.0 + rho) * c;
  dY[0] = drho * c - (1.0 + rho) * s;
  X[1] = dX[1] = dY[1] = 0.0;
  Y[1] = 1.0;
  const double num = e * s * s * (1.0 + rho) - q * c;
  const double dnum = e * (2.0 * s * c * (1.0 + rho) + s * s * drho) + q * s;
  // At fixed a (so no drift of the mean motion): the fixed-p variation less 2 e / q of S4's p part.
  X[2] = num / (q * rho) - 2.0 * e / q;
  dX[2] = (dnum * rho - num * drho) / (q * rho * rho);
  Y[2] = (1.0 + rho) * s / q;
  dY[2] = (drho * s + (1.0 + rho) * c) / q;
  // S4: d(rho sin theta)/dtheta = dX[0], dtau/dtheta = 1 / w.
  X[3] = 1.0 - 1.5 * e * rho * s * tau / q32;
  dX[3] = -1.5 * e * (dX[0] * tau / q32 + rho * s / (w * q32));
  Y[3] = -1.5 * rho * rho * tau / q32;
  dY[3] = -1.5 * (2.0 * rho * drho * tau / q32 + rho * rho / (w * q32));
  const double g = e * s / (rho * rho);  // d(1/rho)/dtheta
  matrix<6, 6> psi = matrix<6, 6>::Zero();
  for (int k = 0; k < 4; ++k) {
    psi(0, k) = Y[k] / rho;
    psi(1, k) = w * (dY[k] / rho + Y[k] * g);
    psi(2, k) = X[k] / rho;
    psi(3, k) = w * (dX[k] / rho + X[k] * g);
  }
  const double Z[2] = {c, s}, dZ[2] = {-s, c};
  for (int k = 0; k < 2; ++k) {
    psi(4, 4 + k) = Z[k] / rho;
    psi(5, 4 + k) = w * (dZ[k] / rho + Z[k] * g);
  }
  return psi;
}

matrix<6, 6> elliptic_linear::transition(double t, double s) const {
  const matrix<6, 6> a = fundamental(t), b = fundamental(s);
  matrix<6, 6> phi = matrix<6, 6>::Zero();
  const Eigen::Matrix4d in = b.topLeftCorner<4, 4>().partialPivLu().solve(Eigen::Matrix4d::Identity());
  phi.topLeftCorner<4, 4>() = a.topLeftCorner<4, 4>() * in;
  phi.bottomRightCorner<2, 2>() = a.bottomRightCorner<2, 2>() * b.bottomRightCorner<2, 2>().inverse();
  return phi;
}

}  // namespace primer::transfer
