#pragma once
// A direct transcription of the LQ problems of primer/transfer/lq.hpp, independent of the engine:
// piecewise-constant u on `cells` equal cells, each cell's exact flow [Phi_k, Gamma_k] from
// integrating Z' = [[A, B], [0, 0]] Z, Z = I over the cell (no Gramian, no costate), then
// min h |U|^2 / 2 subject to C x(tauf) = d + D q as an equality-constrained least-squares problem
// (its KKT system by full-pivot LU). The grid restricts the controls, so the cost lies above the
// continuous optimum and approaches it like h^2 (the L2 error of the best piecewise-constant
// approximation of a smooth u is O(h)).
#include <Eigen/Dense>

#include "primer/ode/integrator.hpp"
#include "primer/transfer/lq.hpp"

namespace primer::test {

struct transcription_result {
  double cost = 0.0;
  Eigen::VectorXd q;
  Eigen::VectorXd controls;  // m per cell
};

template <class Model>
transcription_result transcribe_lq(const Model& model,
                                   const transfer::lq_problem<Model::state_dim>& pb, int cells) {
  constexpr int n = Model::state_dim, m = Model::control_dim, s = n + m, dim = s * s;
  const double h = pb.T / cells;
  auto rhs = [&model](double t, const ode::vec<dim>& z, ode::vec<dim>& dz) {
    Eigen::Matrix<double, s, s> g = Eigen::Matrix<double, s, s>::Zero();
    g.template topLeftCorner<n, n>() = model.a(t);
    g.template topRightCorner<n, m>() = model.b(t);
    Eigen::Map<Eigen::Matrix<double, s, s>>(dz.data()) =
        g * Eigen::Map<const Eigen::Matrix<double, s, s>>(z.data());
  };
  ode::options o;
  o.rtol = o.atol = 1e-13;
  Eigen::Matrix<double, n, n> f = Eigen::Matrix<double, n, n>::Identity();
  Eigen::MatrixXd mu = Eigen::MatrixXd::Zero(n, m * cells);
  for (int k = 0; k < cells; ++k) {
    ode::vec<dim> z0 = ode::vec<dim>::Zero();
    Eigen::Map<Eigen::Matrix<double, s, s>>(z0.data()).setIdentity();
    const double t0 = pb.tau0 + k * h;
    const auto out = ode::integrate<dim>(rhs, t0, z0, t0 + h, o);
    const Eigen::Matrix<double, s, s> z =
        Eigen::Map<const Eigen::Matrix<double, s, s>>(out.x.data());
    const Eigen::Matrix<double, n, n> phi = z.template topLeftCorner<n, n>();
    mu = (phi * mu).eval();
    mu.middleCols(m * k, m) = z.template topRightCorner<n, m>();
    f = phi * f;
  }
  const Eigen::Index k = pb.c.rows(), r = pb.dq.cols(), nu = m * cells;
  const Eigen::Index size = nu + r + k;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(size, size);
  kkt.topLeftCorner(nu, nu) = h * Eigen::MatrixXd::Identity(nu, nu);
  Eigen::MatrixXd aeq(k, nu + r);
  aeq.leftCols(nu) = pb.c * mu;
  if (r > 0) aeq.rightCols(r) = -pb.dq;
  kkt.bottomLeftCorner(k, nu + r) = aeq;
  kkt.topRightCorner(nu + r, k) = aeq.transpose();
  Eigen::VectorXd rhs_v = Eigen::VectorXd::Zero(size);
  rhs_v.tail(k) = pb.d - pb.c * (f * pb.x0);
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs_v);
  transcription_result res;
  res.controls = sol.head(nu);
  res.q = sol.segment(nu, r);
  res.cost = 0.5 * h * res.controls.squaredNorm();
  return res;
}

}  // namespace primer::test
