#pragma once
// Analytic two-body propagation of elliptic states, and the inverse-square right-hand side.
//
// Units: any consistent set; mu in length^3 / time^2, dt in time. Inertial frame centred on the
// attracting body. A first-order state vector is laid out [r; v].
//
// Method: Lagrange's f and g functions of the eccentric-anomaly difference dE (Battin 1999, An
// Introduction to the Mathematics and Methods of Astrodynamics, rev. ed., ch. 4), with dE from
// solve_kepler_difference. No elements are formed, so circular and equatorial orbits need no
// special case; dt may have any sign and span many revolutions, and g is written in its periodic
// form (no dt - (dE - sin dE) / n cancellation), so the error grows only with that of n dt.
#include <Eigen/Core>
#include <cmath>

#include "primer/orbit/elements.hpp"

namespace primer::orbit {

// The state after time dt on the Kepler orbit through state; throws primer::input_error unless
// mu > 0, dt is finite and the orbit is an ellipse.
state2 propagate(const state2& state, double dt, double mu);
state3 propagate(const state3& state, double dt, double mu);

// Inverse-square gravity y' = [v; -mu r / |r|^3] for y = [r; v] in D dimensions. Templated on the
// scalar so automatic-differentiation types flow through (sqrt is found by argument-dependent
// lookup). D cannot be deduced from 2 * D: call two_body_rhs<double, 3>(y, mu).
template <class S, int D>
Eigen::Matrix<S, 2 * D, 1> two_body_rhs(const Eigen::Matrix<S, 2 * D, 1>& y, double mu) {
  using std::sqrt;
  const Eigen::Matrix<S, D, 1> r = y.template head<D>();
  const S r2 = r.squaredNorm();
  const S scale = -mu / (r2 * sqrt(r2));
  Eigen::Matrix<S, 2 * D, 1> dy;
  dy << y.template tail<D>(), scale * r;
  return dy;
}

extern template Eigen::Matrix<double, 4, 1> two_body_rhs<double, 2>(
    const Eigen::Matrix<double, 4, 1>& y, double mu);
extern template Eigen::Matrix<double, 6, 1> two_body_rhs<double, 3>(
    const Eigen::Matrix<double, 6, 1>& y, double mu);

}  // namespace primer::orbit
