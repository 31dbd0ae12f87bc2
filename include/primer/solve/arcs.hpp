#pragma once
// Exact fast path for linear time-invariant problems with piecewise-constant optimal controls:
// switching-time Newton on the arc durations, and the maximum-principle certificate of the result.
//
// A model x' = A x + B u + d (d a constant drift, 0 for most models) provides
//   static constexpr int n, m;
//   Eigen::Matrix<double, n, 1> flow(double tau, const vec<n>& x, const vec<m>& u) const;
//       // the exact state after tau (of either sign) under constant u
//   Eigen::Matrix<double, n, 1> rate(const vec<n>& x, const vec<m>& u) const;   // A x + B u + d
//   Eigen::Matrix<double, n, m> input() const;                                 // B
// and optionally
//   Eigen::Matrix<double, n, 1> propagate(double tau, const vec<n>& v) const;  // exp(A tau) v
// Variations (of the state, of the costate) are carried by exp(A tau) alone, never by the drift:
// linear_flow() below is propagate() when the model has it, else flow(tau, v, 0) - flow(tau, 0, 0),
// which is exp(A tau) v for any affine model (and flow(tau, v, 0) itself when d = 0).
// The costate p(t) = exp(-A^T t) p0 then gives the switching functions
// sigma(t) = (exp(-A t) B)^T p0, with exp(-A t) b_i = linear_flow(-t, b_i).
//
// Durations: for a sequence of arc controls u_1..u_K, the final state is
//   x(T) = flow(tau_K, ... flow(tau_1, x0, u_1) ..., u_K),
// and d x(T) / d tau_j = exp(A (T - t_j)) (A x(t_j) + B u_j), t_j the end of arc j (lengthening an
// arc adds its rate at its end, carried by the later arcs). Time-optimal problems solve x(T) = 0
// for K = n durations; fixed-T problems add sum tau = T for K = n + 1.
//
// Certificate: at each switch the switching function of every channel whose control changes
// equals the boundary between the two pieces of its control law; with the free-T condition
// H(T) = 0 these are linear equations for p0. The result then states, from p0, the largest
// maximum-condition violation over the arcs (sampled), the switching residual and the drift of H.
#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "primer/pmp/control_law.hpp"

namespace primer::solve {

template <int R, int C = 1>
using dmat = Eigen::Matrix<double, R, C>;

template <int M>
struct control_arc_m {
  double duration = 0.0;
  dmat<M> u = dmat<M>::Zero();
};

struct durations_result {
  bool converged = false;
  std::vector<double> durations;
  double miss = 0.0;  // |x(T)| (and |sum tau - T|) at the end
  int iterations = 0;
};

// exp(A tau) v: the homogeneous part of the flow, which carries variations and costates.
template <class Model>
dmat<Model::n> linear_flow(const Model& model, double tau, const dmat<Model::n>& v) {
  if constexpr (requires { model.propagate(tau, v); }) {
    return model.propagate(tau, v);
  } else {
    const dmat<Model::m> zero = dmat<Model::m>::Zero();
    return model.flow(tau, v, zero) - model.flow(tau, dmat<Model::n>::Zero(), zero);
  }
}

// Final state after the arcs.
template <class Model>
dmat<Model::n> flow_arcs(const Model& model, dmat<Model::n> x,
                         const std::vector<dmat<Model::m>>& u, const std::vector<double>& tau) {
  for (std::size_t j = 0; j < u.size(); ++j) x = model.flow(tau[j], x, u[j]);
  return x;
}

// Newton on the durations so that the arcs end at the origin (and, with `total`, last T).
// Durations must stay >= 0; an iterate that needs a negative duration is clamped to 0, and a
// converged answer with a zero-length arc is still reported (the mode degenerates there).
template <class Model>
durations_result solve_durations(const Model& model, const dmat<Model::n>& x0,
                                 const std::vector<dmat<Model::m>>& u, std::vector<double> tau,
                                 std::optional<double> total = std::nullopt, int max_iterations = 40,
                                 double tolerance = 1e-14) {
  constexpr int n = Model::n;
  const int K = static_cast<int>(u.size());
  const int rows = n + (total ? 1 : 0);
  durations_result res;
  auto residual = [&](const std::vector<double>& t, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
    F.resize(rows);
    std::vector<dmat<n>> ends(K);
    dmat<n> x = x0;
    for (int j = 0; j < K; ++j) {
      x = model.flow(t[j], x, u[j]);
      ends[j] = x;
    }
    F.head(n) = x;
    double sum = 0;
    for (double v : t) sum += v;
    if (total) F(n) = sum - *total;
    if (!J) return;
    J->setZero(rows, K);
    for (int j = 0; j < K; ++j) {
      dmat<n> col = model.rate(ends[j], u[j]);
      for (int k = j + 1; k < K; ++k) col = linear_flow(model, t[k], col);
      J->col(j).head(n) = col;
      if (total) (*J)(n, j) = 1.0;
    }
  };
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  residual(tau, F, &J);
  double scale = 1.0 + x0.norm() + (total ? *total : 0.0);
  for (res.iterations = 0; res.iterations < max_iterations; ++res.iterations) {
    if (F.norm() <= tolerance * scale) break;
    const Eigen::VectorXd step = J.colPivHouseholderQr().solve(-F);
    if (!step.allFinite()) break;
    // Backtracking on |F|, keeping durations non-negative.
    double lambda = 1.0;
    std::vector<double> trial(K);
    Eigen::VectorXd Ft;
    bool accepted = false;
    for (int b = 0; b < 30; ++b, lambda *= 0.5) {
      for (int j = 0; j < K; ++j) trial[j] = std::max(0.0, tau[j] + lambda * step(j));
      residual(trial, Ft, nullptr);
      if (Ft.norm() < F.norm()) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    tau = trial;
    residual(tau, F, &J);
  }
  res.durations = tau;
  res.miss = F.norm();
  res.converged = F.norm() <= tolerance * scale;
  return res;
}

// The maximum-principle certificate of a piecewise-constant control.
template <int N>
struct arc_certificate {
  bool determined = false;       // the switching conditions fix p0 (full column rank)
  dmat<N> p0 = dmat<N>::Zero();  // costate at t = 0 (normal case, lambda0 = 1)
  double switching_residual = 0.0;     // max |sigma - boundary| at the switches
  double max_condition_violation = 0.0;  // max distance of sigma outside the arc's piece
  double hamiltonian_drift = 0.0;      // max |H(t) - H(0)| at the arc ends
  double hamiltonian = 0.0;            // H(0)
};

// Builds p0 from the switches (and H(T) = 0 when `free_time`) and checks the maximum condition
// on `samples` points per arc. laws[i] is the control law of channel i; time_weight enters H.
template <class Model>
arc_certificate<Model::n> certify_arcs(const Model& model, const dmat<Model::n>& x0,
                                       const std::vector<dmat<Model::m>>& u,
                                       const std::vector<double>& tau,
                                       const std::array<pmp::scalar_law, Model::m>& laws,
                                       double time_weight, bool free_time, int samples = 24) {
  constexpr int n = Model::n, m = Model::m;
  const int K = static_cast<int>(u.size());
  const auto B = model.input();
  // sigma_i(t) = g_i(t) . p0 with g_i(t) = exp(-A t) b_i.
  auto g = [&](double t, int i) { return linear_flow(model, -t, dmat<n>(B.col(i))); };
  auto piece_of_value = [](const pmp::scalar_law& law, double v) {
    int k = 0;
    while (k + 1 < law.piece_count() && !(law.at(k).b == 0.0 && law.at(k).a == v)) ++k;
    return k;
  };
  std::vector<dmat<n>> rows;
  std::vector<double> rhs;
  double t = 0.0;
  for (int j = 0; j + 1 < K; ++j) {
    t += tau[j];
    for (int i = 0; i < m; ++i) {
      if (u[j](i) == u[j + 1](i)) continue;
      const int a = piece_of_value(laws[i], u[j](i)), b = piece_of_value(laws[i], u[j + 1](i));
      const double boundary = a < b ? laws[i].at(a).sigma_hi : laws[i].at(a).sigma_lo;
      rows.push_back(g(t, i));
      rhs.push_back(boundary);
    }
  }
  const double T = t + (K ? tau[K - 1] : 0.0);
  if (free_time) {
    // H(T) = p(T) . f(0, u_K) - cost(u_K) - w_t = 0 at x(T) = 0, f(0, u_K) = B u_K + d: the
    // drift d enters too (p(T) . v = (exp(-A T) v) . p0).
    const dmat<n> row = linear_flow(model, -T, model.rate(dmat<n>::Zero(), u[K - 1]));
    double cost = 0.0;
    for (int i = 0; i < m; ++i) cost += laws[i].cost(u[K - 1](i));
    rows.push_back(row);
    rhs.push_back(cost + time_weight);
  }
  arc_certificate<n> c;
  Eigen::MatrixXd M(rows.size(), n);
  Eigen::VectorXd r(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    M.row(k) = rows[k].transpose();
    r(k) = rhs[k];
  }
  const auto qr = M.colPivHouseholderQr();
  c.determined = qr.rank() == n;
  c.p0 = qr.solve(r);
  for (std::size_t k = 0; k < rows.size(); ++k)
    c.switching_residual = std::max(c.switching_residual, std::abs(rows[k].dot(c.p0) - rhs[k]));
  // Maximum condition and H along the arcs.
  auto hamiltonian = [&](double tt, const dmat<n>& x, const dmat<m>& uu) {
    const dmat<n> p = [&] {  // p(t) = exp(-A^T t) p0: its dot with any v is (exp(-A t) v) . p0
      dmat<n> out;
      for (int k = 0; k < n; ++k) out(k) = linear_flow(model, -tt, dmat<n>(dmat<n>::Unit(k))).dot(c.p0);
      return out;
    }();
    double cost = time_weight;
    for (int i = 0; i < m; ++i) cost += laws[i].cost(uu(i));
    return p.dot(model.rate(x, uu)) - cost;
  };
  dmat<n> x = x0;
  t = 0.0;
  c.hamiltonian = K ? hamiltonian(0.0, x0, u[0]) : 0.0;
  for (int j = 0; j < K; ++j) {
    for (int s = 0; s <= samples; ++s) {
      const double tt = t + tau[j] * s / samples;
      for (int i = 0; i < m; ++i) {
        const double sigma = g(tt, i).dot(c.p0);
        c.max_condition_violation =
            std::max(c.max_condition_violation, laws[i].violation(piece_of_value(laws[i], u[j](i)), sigma));
      }
    }
    x = model.flow(tau[j], x, u[j]);
    t += tau[j];
    c.hamiltonian_drift = std::max(c.hamiltonian_drift, std::abs(hamiltonian(t, x, u[j]) - c.hamiltonian));
  }
  return c;
}

}  // namespace primer::solve
