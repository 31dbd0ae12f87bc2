#pragma once
// State-transition matrices by the variational equations, with the Jacobian of the right-hand side
// from forward-mode automatic differentiation (Eigen's AutoDiff module).
//
// For x' = f(t, x) the matrix Phi(t) = d x(t) / d x(t0) obeys Phi' = (df/dx)(t, x(t)) Phi,
// Phi(t0) = I. The system is integrated as one augmented vector y = [x; vec(Phi)] (column-major),
// so the step-size control covers the sensitivities as well as the state.
//
// `f` is any callable templated on the scalar: `f(const S& t, const Eigen::Matrix<S, N, 1>& x)`
// returning `Eigen::Matrix<S, N, 1>` (a generic lambda or a struct with a template operator()).
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "primer/ode/integrator.hpp"

namespace primer::ode {

// Dimension of the augmented vector [x; vec(Phi)].
template <int N>
inline constexpr int augmented_dim = N * (N + 1);

template <int N>
using ad_scalar = Eigen::AutoDiffScalar<vec<N>>;

// Seeds x as independent AD variables 0..N-1 (plus `offset`) of a derivative vector of size M.
template <int M, int N>
Eigen::Matrix<Eigen::AutoDiffScalar<vec<M>>, N, 1> seed(const vec<N>& x, int offset = 0) {
  Eigen::Matrix<Eigen::AutoDiffScalar<vec<M>>, N, 1> out;
  for (int i = 0; i < N; ++i) out(i) = Eigen::AutoDiffScalar<vec<M>>(x(i), M, offset + i);
  return out;
}

// f(t, x) and its Jacobian df/dx in one forward-mode pass.
template <int N, class F>
void value_and_jacobian(const F& f, double t, const vec<N>& x, vec<N>& fx,
                        Eigen::Matrix<double, N, N>& jac) {
  using ad = ad_scalar<N>;
  const Eigen::Matrix<ad, N, 1> fa = f(ad(t), seed<N, N>(x));
  for (int i = 0; i < N; ++i) {
    fx(i) = fa(i).value();
    jac.row(i) = fa(i).derivatives().transpose();
  }
}

// Right-hand side of the augmented system [x; vec(Phi)].
template <int N, class F>
void augmented_rhs(const F& f, double t, const vec<augmented_dim<N>>& y,
                   vec<augmented_dim<N>>& dy) {
  vec<N> fx;
  Eigen::Matrix<double, N, N> jac;
  value_and_jacobian<N>(f, t, vec<N>(y.template head<N>()), fx, jac);
  dy.template head<N>() = fx;
  Eigen::Map<const Eigen::Matrix<double, N, N>> phi(y.data() + N);
  Eigen::Map<Eigen::Matrix<double, N, N>> dphi(dy.data() + N);
  dphi.noalias() = jac * phi;
}

// Packs x and Phi into the augmented vector and back.
template <int N>
vec<augmented_dim<N>> pack(const vec<N>& x, const Eigen::Matrix<double, N, N>& phi) {
  vec<augmented_dim<N>> y;
  y.template head<N>() = x;
  Eigen::Map<Eigen::Matrix<double, N, N>>(y.data() + N) = phi;
  return y;
}
template <int N>
Eigen::Matrix<double, N, N> unpack_stm(const vec<augmented_dim<N>>& y) {
  return Eigen::Map<const Eigen::Matrix<double, N, N>>(y.data() + N);
}

// Result of integrating state and state-transition matrix.
template <int N>
struct stm_outcome {
  ode::status status = status::completed;
  double t = 0.0;
  vec<N> x;
  Eigen::Matrix<double, N, N> stm;
  std::int64_t accepted_steps = 0;
  std::int64_t rhs_evaluations = 0;
};

// Integrates x and Phi from t0 (Phi = I) to t1.
template <int N, class F>
stm_outcome<N> integrate_with_stm(const F& f, double t0, const vec<N>& x0, double t1,
                                  const options& opt) {
  constexpr int M = augmented_dim<N>;
  auto rhs = [&f](double t, const vec<M>& y, vec<M>& dy) { augmented_rhs<N>(f, t, y, dy); };
  const auto out = integrate<M>(rhs, t0, pack<N>(x0, Eigen::Matrix<double, N, N>::Identity()), t1, opt);
  stm_outcome<N> res;
  res.status = out.status;
  res.t = out.t;
  res.x = out.x.template head<N>();
  res.stm = unpack_stm<N>(out.x);
  res.accepted_steps = out.accepted_steps;
  res.rhs_evaluations = out.rhs_evaluations;
  return res;
}

}  // namespace primer::ode
