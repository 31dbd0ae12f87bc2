#pragma once
// Fixed-T minimum-fuel control (F = int sum_i |u_i|, |u_i| <= 1: eq. 1.26 of seed 000) of a
// linear model x' = A x + B u (solve/arcs.hpp), certified by the maximum principle: the core
// shared by the roll/yaw solvers (roll_yaw.cpp: eq. 1.9 and the general-inertia linearisation)
// and the linearised pitch axis (pitch.cpp).
//
// The on-off law of eq. (1.28) with sigma = B^T p: u_i = 0 while |sigma_i| < 1, sgn(sigma_i)
// outside. Certificate (to 1e-10): at every switch |sigma_i| = 1 for the channel that switches,
// sigma_i on every arc inside the interval of its control (sampled), and |x(T)| at the origin.
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "primer/pmp/control_law.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/lti.hpp"

namespace primer::attitude::detail {

template <int M>
const std::array<pmp::scalar_law, M>& on_off_laws() {
  static const std::array<pmp::scalar_law, M> laws = [] {
    std::array<pmp::scalar_law, M> l;
    l.fill(pmp::scalar_law(-1, 1, 1, 0));
    return l;
  }();
  return laws;
}

// Grid cells for the extrema of the switching functions on [0, T] when the costate turns at the
// angular rate omega: extrema lie pi / omega apart, so cells shorter than that hold at most one.
inline int costate_cells(double omega, double T) { return 4 + 2 * static_cast<int>(std::ceil(omega * T / M_PI)); }

// The same for an lti_model: omega the largest |eigenvalue| of A (sigma_i is a combination of
// exp(lambda t)).
template <int N, int M>
int costate_cells(const solve::lti_model<N, M>& model, double T) {
  const Eigen::EigenSolver<Eigen::Matrix<double, N, N>> es(model.a, false);
  double omega = 0.0;
  for (int k = 0; k < N; ++k) omega = std::max(omega, std::abs(es.eigenvalues()(k)));
  return costate_cells(omega, T);
}

// A certified fuel-optimal control and its evidence.
template <int N, int M>
struct fuel_arcs {
  std::vector<solve::dmat<M>> u;
  std::vector<double> tau;
  solve::dmat<N> p0 = solve::dmat<N>::Zero();
  double miss = 0.0;  // |x(T)| of the exact flow
  double max_condition_violation = 0.0;
  double switching_residual = 0.0;
  double hamiltonian_drift = 0.0;
  int iterations = 0;
  std::string path;  // the start that certified
};

// Consecutive arcs with the same control merged, zero-length arcs dropped.
template <int M>
void merge_equal(std::vector<solve::dmat<M>>& u, std::vector<double>& tau) {
  std::vector<solve::dmat<M>> uo;
  std::vector<double> to;
  for (std::size_t j = 0; j < u.size(); ++j) {
    if (!(tau[j] > 0.0)) continue;
    if (!uo.empty() && uo.back() == u[j]) to.back() += tau[j];
    else {
      uo.push_back(u[j]);
      to.push_back(tau[j]);
    }
  }
  u = std::move(uo);
  tau = std::move(to);
}

// Certifies the arcs of p0 (arcs_from_costate) for x0: the switching conditions and the maximum
// condition with this p0. Near a tangency (a short burn whose switching function barely crosses
// its boundary, |sigma'| ~ 1e-5 at its ends) a rounding of sigma moves the switch by
// 1e-16 / |sigma'|, so x(T; p0) cannot get below about 1e-11 however accurate p0 is. The
// durations are then finished by switching-time Newton on the exact flow (solve_durations,
// sum = T): the arcs keep their sequence, the switches move by about the miss, and the
// certificate is taken with p0 on the finished arcs. out.miss: |x(T)| of the finished arcs.
template <class Model>
bool certify_costate(const Model& model, const solve::dmat<Model::n>& x0, const solve::dmat<Model::n>& p0, double T,
                     const std::array<pmp::scalar_law, Model::m>& laws, int cells,
                     fuel_arcs<Model::n, Model::m>& out) {
  const auto a = solve::arcs_from_costate(model, p0, T, laws, cells);
  auto u = a.u;
  auto tau = a.tau;
  merge_equal(u, tau);
  double miss = solve::flow_arcs(model, x0, u, tau).norm();
  if (miss > 1e-14 * (1.0 + x0.norm())) {
    const auto finished = solve::solve_durations(model, x0, u, tau, T);
    if (finished.miss < miss) {
      tau = finished.durations;
      miss = finished.miss;
    }
  }
  const auto cert = solve::certify_arcs(model, x0, u, tau, laws, 0.0, false, 24, p0);
  const double tol = 1e-10 * std::max(1.0, p0.norm());
  if (!cert.determined || cert.max_condition_violation > tol || cert.switching_residual > tol) return false;
  out.u = u;
  out.tau = tau;
  out.p0 = cert.p0;
  out.miss = miss;
  out.max_condition_violation = cert.max_condition_violation;
  out.switching_residual = cert.switching_residual;
  out.hamiltonian_drift = cert.hamiltonian_drift;
  return true;
}

// Newton on p0 (solve/arcs.hpp shoot_costate), accepted when converged or stalled just above the
// target (rounding near a tangency: the switch sequence is found, certify_costate finishes the
// durations), then certified. residual: the shooting's |x(T)|.
template <class Model>
bool shoot_and_certify(const Model& model, const solve::dmat<Model::n>& x0, double T,
                       const std::array<pmp::scalar_law, Model::m>& laws, solve::dmat<Model::n>& p0, int cells,
                       fuel_arcs<Model::n, Model::m>& out, double* residual = nullptr) {
  const auto r = solve::shoot_costate(model, x0, T, laws, p0, cells);
  out.iterations += r.iterations;
  if (residual) *residual = r.miss;
  return (r.converged || r.miss <= 1e-9 * (1.0 + x0.norm())) && certify_costate(model, x0, p0, T, laws, cells, out);
}

// The fuel-optimal control of a general linear model from the arcs (u, tau) of a nearby problem's
// optimum (the A = B = C model, the scaled double integrator, or the time-optimal control):
//   1. the guess's switch sequence with its durations re-solved (switching-time Newton on the
//      exact flow, sum T) and p0 rebuilt from its switches (|sigma_i| = 1 there);
//   2. Newton on p0 from the rebuilt p0 (the arcs built from the costate, so the number of
//      switches comes out of the solve);
//   3. BFGS ascent of the Lagrange dual from the same p0, then Newton.
// Each result is certified (certify_arcs, 1e-10) and must reach the origin to 1e-10 (1 + |x0|).
template <class Model>
bool fuel_from_guess(const Model& model, const solve::dmat<Model::n>& x0, double T,
                     const std::array<pmp::scalar_law, Model::m>& laws, int cells,
                     const std::vector<solve::dmat<Model::m>>& guess_u, const std::vector<double>& guess_tau,
                     fuel_arcs<Model::n, Model::m>& out) {
  constexpr int n = Model::n;
  const double miss_tol = 1e-10 * (1.0 + x0.norm());
  solve::dmat<n> start = solve::dmat<n>::Zero();
  if (guess_u.size() >= 2) {  // a switch to rebuild p0 from
    const auto r = solve::solve_durations(model, x0, guess_u, guess_tau, T);
    out.iterations += r.iterations;
    const auto cert = solve::certify_arcs(model, x0, guess_u, r.durations, laws, 0.0, false);
    const double tol = 1e-10 * std::max(1.0, cert.p0.norm());
    if (r.converged && r.miss <= miss_tol && cert.determined && cert.max_condition_violation <= tol &&
        cert.switching_residual <= tol) {
      out.u = guess_u;
      out.tau = r.durations;
      merge_equal(out.u, out.tau);
      out.p0 = cert.p0;
      out.miss = r.miss;
      out.max_condition_violation = cert.max_condition_violation;
      out.switching_residual = cert.switching_residual;
      out.hamiltonian_drift = cert.hamiltonian_drift;
      out.path = "switching-time Newton on the guess's switch sequence, p0 from its switches";
      return true;
    }
    if (cert.p0.allFinite()) start = cert.p0;
  }
  solve::dmat<n> p0 = start;
  if (shoot_and_certify(model, x0, T, laws, p0, cells, out) && out.miss <= miss_tol) {
    out.path = "Newton on p0 from the guess's switches";
    return true;
  }
  p0 = start;
  const auto dual = solve::maximise_costate_dual(model, x0, T, laws, p0, 1e-6 * (1.0 + x0.norm()), cells);
  out.iterations += dual.iterations;
  if (shoot_and_certify(model, x0, T, laws, p0, cells, out) && out.miss <= miss_tol) {
    out.path = "ascent of the dual (BFGS) from the guess's switches, then Newton on p0";
    return true;
  }
  return false;
}

}  // namespace primer::attitude::detail
