#pragma once
// The maximum-radius orbit transfer (Bryson & Ho, Applied Optimal Control, 1975, section 2.7) as a
// case of the polar formulation of seed 002 (thrust/polar.hpp): fixed duration t_f, departure
// from the circular orbit r0 (theta = 0, u_r = 0, u_theta = 1 / sqrt(r0), mu = 1), arrival on a
// circular orbit of radius r(t_f) as large as possible:
//     psi = (u_r(t_f), u_theta(t_f) - 1 / sqrt(r(t_f))) = 0,   maximise r(t_f).
// Bryson and Ho's data: thrust 0.1405 and mass rate 0.0749 (so a = 0.1405, c = a / 0.0749),
// t_f = 3.32; published r(t_f) = 1.525278 (their own figure, 1.5253 in the text).
//
// Transversality (derived in docs/SEEDS.md, "Fraeijs de Veubeke 1965 (limited thrust)"): with the
// seed's Mayer form J = -r(b) + nu_1 psi_1 + nu_2 psi_2 and lambda(b) = -dJ/dq(b), eq. (1.7),
//     lambda_theta = 0 (eqs. 3.18-3.19), lambda_mu(b) = 0 (the final mass is free: eq. 3.25's
//     analogue for a cost without mu(b)), lambda_r(b) = 1 + lambda_u_theta(b) / (2 r(b)^{3/2}),
// and H is an unknown constant (fixed duration, eq. 3.28). The engine works in Lagrange form:
// r(t_f) = r0 + int u_r dt, so the running cost is L0 = -u_r and the engine's costate is
// p = lambda - e_r (a constant shift: H_L = p . f + u_r = lambda . f), with p(t_f) = psi_x^T nu.
// The thrust is not forced on: with lambda_mu(b) = 0, lambda_mu' = -a (lambda + 2 mu lambda_mu / c)
// makes lambda_mu > 0 before t_f, so Hbar_1 > 0 and the maximum principle itself keeps full thrust
// (eq. 3.6); the solution's maximum-condition check confirms it.
//
// Fast path, tried first (max_radius_options::fast_path): damped Newton straight on the always-on
// law from the circle's adjoint (below), with the hand-written full-thrust flow and Jacobian
// (full_thrust_flow) and only the 5 transition-matrix columns the shooting uses, then chord
// iterations at rtol 1e-14 whose last propagation is the solution's evidence; if it meets a coast
// (Hbar_1 = 0) or does not converge, the general path below runs.
//
// Automatic start (no user guess), a homotopy on the throttle law with l2 = eps (magnitude
// sat(sigma / eps, 0, a), the extremals of max r(t_f) - (eps/2) int |u|^2): at eps = 10 the thrust
// is small and the shooting nearly linear, started from the adjoint of the running cost along the
// uncontrolled circle (nu = 0); the bang-bang law (eps = 0) is shot from there, or, if that fails
// (or max_radius_options::direct_start is false), after eps has fallen geometrically to 1e-6 by
// solve/continuation.hpp. (The generic solve_optimal_control's p0 = 0 guess puts the
// ball set's switching function exactly at zero and its first propagation fails.)
#include <Eigen/Core>
#include <string>
#include <vector>

#include "primer/solve/shooting.hpp"
#include "primer/solve/summary.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/huv.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

struct max_radius_problem {
  rocket engine;     // a, c of seed section 2 (defaults: Bryson and Ho's)
  double tf = 3.32;  // duration, > 0
  double r0 = 1.0;   // radius of the departure circle, > 0
  // The formulation the engine shoots in: polar (r, theta, u_r, u_theta, mu) or section 4's
  // (h, u, v); the two give the same extremal, mapped by the canonical transformation (huv.hpp).
  thrust::formulation formulation = formulation::polar;
  // Throws primer::input_error naming the field, the allowed range and the value.
  void validate() const;
};

// The polar model with the running cost -u_r (maximise r(t_f) in Lagrange form).
struct max_radius_model : polar_model {
  double weight = 1.0;  // scale of the cost (w > 0): the extremals do not depend on it
  template <class S>
  S state_cost(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    return -weight * x(polar::u_r);
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> state_cost_gradient(const S&, const Eigen::Matrix<S, 5, 1>&) const {
    Eigen::Matrix<S, 5, 1> g = Eigen::Matrix<S, 5, 1>::Zero();
    g(polar::u_r) = S(-weight);
    return g;
  }
};

struct max_radius_options {
  // Shoot the bang-bang throttle straight from the small-thrust solution; false (or when that
  // fails) goes through the homotopy in eps first.
  bool direct_start = true;
  // Try the full-thrust fast path first (max_radius.cpp: hand-written flow and Jacobian, Newton at
  // rtol 1e-8, chord iterations at 1e-14); false goes straight to the general path.
  bool fast_path = true;
};

// The (h, u, v) model with the running cost -u / h = dr/dt (r = 1 / h). The costate equations by
// hand, as for the polar model (the engine's Jacobian of the extremal flow is then first-order AD
// instead of nested AD), from p . f with f of eq. (5.7) and u, |u| held fixed:
//   d/dh = -lambda_h u + lambda_u (mu u_1 - 3 h^2) + lambda_v mu u_2,   d/dtheta = 0,
//   d/du = -lambda_h h - 2 lambda_u u - 2 lambda_v v,   d/dv = lambda_theta + 2 lambda_u v - 2 lambda_v u,
//   d/dmu = h (lambda_u u_1 + lambda_v u_2) + 2 lambda_mu mu |u| / c;
// dL0/dx = w (u / h^2, 0, -1 / h, 0, 0). Tested against the engine's AD (test_max_radius_fast.cpp).
struct max_radius_huv_model : huv_model {
  double weight = 1.0;
  template <class S>
  S state_cost(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    return -weight * x(huv::u) / x(huv::h);
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> state_cost_gradient(const S&, const Eigen::Matrix<S, 5, 1>& x) const {
    const S ih = 1.0 / x(huv::h);
    Eigen::Matrix<S, 5, 1> g = Eigen::Matrix<S, 5, 1>::Zero();
    g(huv::h) = weight * x(huv::u) * ih * ih;
    g(huv::u) = -weight * ih;
    return g;
  }
  template <class S>
  Eigen::Matrix<S, 5, 1> adjoint_drift(const S&, const Eigen::Matrix<S, 5, 1>& x,
                                       const Eigen::Matrix<S, 5, 1>& p,
                                       const Eigen::Matrix<S, 2, 1>& u, const S& magnitude) const {
    const S& h = x(huv::h);
    const S& uu = x(huv::u);
    const S& v = x(huv::v);
    const S& mu = x(huv::mu);
    Eigen::Matrix<S, 5, 1> d;
    d(huv::h) = -p(huv::h) * uu + p(huv::u) * (mu * u(0) - 3.0 * h * h) + p(huv::v) * mu * u(1);
    d(huv::theta) = S(0.0);
    d(huv::u) = -p(huv::h) * h - 2.0 * p(huv::u) * uu - 2.0 * p(huv::v) * v;
    d(huv::v) = p(huv::theta) + 2.0 * p(huv::u) * v - 2.0 * p(huv::v) * uu;
    d(huv::mu) = h * (p(huv::u) * u(0) + p(huv::v) * u(1)) + 2.0 * p(huv::mu) * mu * magnitude / c;
    return d;
  }
};

// The extremal flow z' = [dH/dp; -dH/dx] (z = [x; p], engine costate) of the maximum-radius
// problem on a full-thrust arc (u = a s / |s|, |u| = a, s the primer vector), written out with its
// Jacobian dz'/dz (when jac is not null) for the fast path of solve_max_radius: the same flow as the
// engine's extremal_system in its full-thrust mode, tested against it and against its AD
// (tests/thrust/test_max_radius_fast.cpp). weight is the model's cost weight.
using vec10 = Eigen::Matrix<double, 10, 1>;
void full_thrust_flow(formulation f, const rocket& engine, double weight, const vec10& z, vec10& dz,
                      Eigen::Matrix<double, 10, 10>* jac);

// psi = (u_r, u_theta - r^{-1/2}) at t_f: arrival on a circular orbit of free radius.
struct circular_arrival {
  static constexpr int count = 2;
  static constexpr int parameters = 0;
  template <class S>
  Eigen::Matrix<S, 2, 1> operator()(const S&, const Eigen::Matrix<S, 5, 1>& x,
                                    const Eigen::Matrix<S, 0, 1>&) const {
    using std::sqrt;
    return {x(polar::u_r), x(polar::u_theta) - 1.0 / sqrt(x(polar::r))};
  }
};

// The same in (h, u, v): u_r = u / h = 0 and u_theta = v / h = h^{1/2}, i.e. psi = (u, v -
// h^{3/2}).
struct circular_arrival_huv {
  static constexpr int count = 2;
  static constexpr int parameters = 0;
  template <class S>
  Eigen::Matrix<S, 2, 1> operator()(const S&, const Eigen::Matrix<S, 5, 1>& x,
                                    const Eigen::Matrix<S, 0, 1>&) const {
    using std::sqrt;  // h sqrt(h): pow of nested AD scalars does not compile
    return {x(huv::u), x(huv::v) - x(huv::h) * sqrt(x(huv::h))};
  }
};

struct max_radius_solution {
  solve::summary summary;
  double final_radius = 0.0;   // r(t_f)
  double final_mass = 0.0;     // M(t_f) / M* = 1 / mu(t_f)
  double hamiltonian = 0.0;    // the constant H (engine form; equals the seed's H, see above)
  double min_switching = 0.0;  // min over the samples of Hbar_1 (> 0: full thrust throughout)
  thrust::formulation formulation = formulation::polar;  // of `extremal` and `costate0`
  Eigen::Matrix<double, 5, 1> costate0;                  // engine costate p(0) in that formulation
  solve::extremal<10> extremal;  // the trajectory with its dense output, in that formulation
  std::vector<std::string> stages;
};

// Solves the problem by the indirect engine. Numerical failure is a status with a reason.
max_radius_solution solve_max_radius(const max_radius_problem& problem,
                                     const max_radius_options& options = {});

// The extremal at time t as a polar point with the seed's (Mayer) multipliers, whatever the
// formulation solved: lambda = p + grad r(x) (p the engine's Lagrange costate; H_L = p . f + dr/dt
// = (p + grad r) . f, and p + grad r obeys the Mayer adjoint equations), then (4.3) for (h, u, v).
polar_point polar_at(const max_radius_solution& s, double t);

}  // namespace primer::thrust
