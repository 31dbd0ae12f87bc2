#pragma once
// A linear time-invariant control system x' = A x + B u given by its matrices, with the exact
// flow over an arc of constant u by the matrix exponential (Eigen's unsupported MatrixFunctions,
// scaling and squaring with a Pade approximant):
//     exp([[A, B u], [0, 0]] tau) = [[exp(A tau), int_0^tau exp(A s) ds B u], [0, 1]],
// so x(tau) = exp(A tau) x + int_0^tau exp(A s) ds B u in one (n+1) x (n+1) exponential.
//
// It serves both exact paths: solve/arcs.hpp (n, m, flow, rate, input, propagate) and the generic
// PMP engine solve/optimal_control.hpp (state_dim, control_dim, drift and input templated on the
// scalar).
#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

namespace primer::solve {

template <int N, int M>
struct lti_model {
  static constexpr int n = N;
  static constexpr int m = M;
  static constexpr int state_dim = N;
  static constexpr int control_dim = M;
  Eigen::Matrix<double, N, N> a = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, M> b = Eigen::Matrix<double, N, M>::Zero();

  template <class S>
  Eigen::Matrix<S, N, 1> drift(const S&, const Eigen::Matrix<S, N, 1>& x) const {
    return a.template cast<S>() * x;
  }
  template <class S>
  Eigen::Matrix<S, N, M> input(const S&, const Eigen::Matrix<S, N, 1>&) const {
    return b.template cast<S>();
  }
  [[nodiscard]] Eigen::Matrix<double, N, M> input() const { return b; }
  [[nodiscard]] Eigen::Matrix<double, N, 1> rate(const Eigen::Matrix<double, N, 1>& x,
                                                 const Eigen::Matrix<double, M, 1>& u) const {
    return a * x + b * u;
  }
  // The exact state after tau (either sign) under constant u.
  [[nodiscard]] Eigen::Matrix<double, N, 1> flow(double tau, const Eigen::Matrix<double, N, 1>& x,
                                                 const Eigen::Matrix<double, M, 1>& u) const {
    Eigen::Matrix<double, N + 1, N + 1> g = Eigen::Matrix<double, N + 1, N + 1>::Zero();
    g.template topLeftCorner<N, N>() = a * tau;
    g.template topRightCorner<N, 1>() = b * u * tau;
    const Eigen::Matrix<double, N + 1, N + 1> e = g.exp();
    return e.template topLeftCorner<N, N>() * x + e.template topRightCorner<N, 1>();
  }
  // exp(A tau) v.
  [[nodiscard]] Eigen::Matrix<double, N, 1> propagate(double tau, const Eigen::Matrix<double, N, 1>& v) const {
    const Eigen::Matrix<double, N, N> e = (a * tau).exp();
    return e * v;
  }
};

}  // namespace primer::solve
