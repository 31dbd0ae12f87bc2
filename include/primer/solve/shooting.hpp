#pragma once
// Single shooting on the extremal system of pmp/extremal.hpp.
//
// Boundary conditions: x(t0) = x0 fixed; at the final time tf (fixed or free) the terminal
// conditions psi(tf, x(tf), theta) = 0 (q equations, r free parameters theta). With multipliers
// nu (q), the necessary conditions at tf are (maximum-principle form, normal case)
//   psi = 0,   p(tf) = psi_x^T nu,   psi_theta^T nu = 0,   H(tf) + nu . psi_t = 0 (tf free).
// The unknowns are y = [p(t0) (n); nu (q); theta (r); tf (1 if free)] and the residual stacks the
// four groups in that order, so the system is square. Its Jacobian is exact: the state-transition
// matrix of the extremal flow (with saltation at the switches) and second derivatives of nu . psi
// by nested forward automatic differentiation.
//
// A terminal-condition type provides
//   static constexpr int count;       // q
//   static constexpr int parameters;  // r
//   template <class S> Eigen::Matrix<S, q, 1> operator()(const S& t, const Eigen::Matrix<S, n, 1>& x,
//                                                        const Eigen::Matrix<S, r, 1>& theta) const;
#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <boost/math/quadrature/gauss.hpp>

#include <chrono>
#include <cmath>
#include <vector>

#include "primer/ode/hybrid.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/solve/nonlinear.hpp"
#include "primer/solve/summary.hpp"

namespace primer::solve {

template <class S, int R, int C = 1>
using mat = Eigen::Matrix<S, R, C>;

// psi = x(tf) - target: the whole final state fixed.
template <int N>
struct fixed_final_state {
  static constexpr int count = N;
  static constexpr int parameters = 0;
  mat<double, N> target = mat<double, N>::Zero();
  template <class S>
  mat<S, N> operator()(const S&, const mat<S, N>& x, const mat<S, 0>&) const {
    return x - target.template cast<S>();
  }
};

// Initial state, time span and whether the final time is free.
template <int N>
struct boundary_data {
  double t0 = 0.0;
  mat<double, N> x0 = mat<double, N>::Zero();
  bool free_final_time = false;
  double tf = 1.0;  // the fixed final time, or the starting value when free
};

// One switch of one control law along an extremal.
struct switch_record {
  double t = 0.0;
  int law = 0;        // control component (0 for a ball set's magnitude)
  int from_piece = 0;
  int to_piece = 0;
};

// An extremal evaluated with its optimality evidence.
template <int N2>
struct extremal {
  ode::hybrid_outcome<N2> flow;  // with dense segments
  double t0 = 0.0, tf = 0.0;
  double cost = 0.0;
  double hamiltonian_drift = 0.0;  // max |H(t) - H(t0) - int_t0^t dH/ds|explicit ds|
  double hamiltonian = 0.0;  // H(t0)
  double max_condition_violation = 0.0;
  double switching_residual = 0.0;
  std::vector<switch_record> switches;
};

template <class System, class Terminal>
class shooting {
 public:
  static constexpr int n = System::n;
  static constexpr int dim = System::dim;
  static constexpr int q = Terminal::count;
  static constexpr int r = Terminal::parameters;
  static constexpr int D = 1 + n + r;  // variables (t, x, theta) of psi

  shooting(const System& sys, Terminal terminal, boundary_data<n> bc, ode::hybrid_options opt)
      : m_sys(sys), m_terminal(std::move(terminal)), m_bc(bc), m_opt(opt) {
    m_opt.keep_trajectory = false;
  }

  [[nodiscard]] const System& system() const { return m_sys; }
  [[nodiscard]] const boundary_data<n>& boundary() const { return m_bc; }
  [[nodiscard]] int unknowns() const { return n + q + r + (m_bc.free_final_time ? 1 : 0); }

  [[nodiscard]] mat<double, n> p0(const Eigen::VectorXd& y) const { return y.head(n); }
  [[nodiscard]] mat<double, q> nu(const Eigen::VectorXd& y) const { return y.segment(n, q); }
  [[nodiscard]] mat<double, r> theta(const Eigen::VectorXd& y) const { return y.segment(n + q, r); }
  [[nodiscard]] double tf(const Eigen::VectorXd& y) const {
    return m_bc.free_final_time ? y(n + q + r) : m_bc.tf;
  }

  // The full unknown vector from a costate guess: the multipliers by least squares from p(tf) of
  // a propagation of the guess, the parameters and the final time as given.
  [[nodiscard]] Eigen::VectorXd complete_guess(const mat<double, n>& p0, const mat<double, r>& theta,
                                               double tf) const {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(unknowns());
    y.head(n) = p0;
    y.segment(n + q, r) = theta;
    if (m_bc.free_final_time) y(n + q + r) = tf;
    mat<double, dim> z0;
    z0 << m_bc.x0, p0;
    const auto out = ode::propagate(m_sys, m_sys.mode_at(m_bc.t0, z0), m_bc.t0, z0, tf, m_opt);
    if (out.status == ode::status::completed || out.status == ode::status::sliding) {
      const terminal_derivatives d = derivatives(tf, out.x.template head<n>(), theta, mat<double, q>::Zero());
      const mat<double, n> pf = out.x.template tail<n>();
      y.segment(n, q) = d.psi_x.transpose().colPivHouseholderQr().solve(pf);
    }
    return y;
  }

  // The residual and (when jac is not null) its Jacobian. Returns false when the propagation fails.
  bool residual(const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* jac) const {
    const double t_f = tf(y);
    if (!std::isfinite(t_f) || (m_bc.free_final_time && t_f <= m_bc.t0)) return false;
    mat<double, dim> z0;
    z0 << m_bc.x0, p0(y);
    if (!z0.allFinite()) return false;
    ode::hybrid_options opt = m_opt;
    opt.stm = jac != nullptr;
    const auto out = ode::propagate(m_sys, m_sys.mode_at(m_bc.t0, z0), m_bc.t0, z0, t_f, opt);
    ++m_evaluations;
    if (out.status != ode::status::completed) return false;
    const mat<double, n> xf = out.x.template head<n>();
    const mat<double, n> pf = out.x.template tail<n>();
    const mat<double, q> v = nu(y);
    const mat<double, r> th = theta(y);
    const terminal_derivatives d = derivatives(t_f, xf, th, v);

    F.resize(unknowns());
    F.segment(0, q) = d.psi;
    F.segment(q, n) = pf - d.psi_x.transpose() * v;
    F.segment(q + n, r) = d.psi_theta.transpose() * v;
    // H and its gradient in (t, z) at the end, in the final mode.
    using adh = Eigen::AutoDiffScalar<mat<double, dim + 1>>;
    mat<adh, dim> za;
    for (int k = 0; k < dim; ++k) za(k) = adh(out.x(k), dim + 1, k + 1);
    const adh h = m_sys.hamiltonian(out.final_mode, adh(t_f, dim + 1, 0), za);
    if (m_bc.free_final_time) F(q + n + r) = h.value() + v.dot(d.psi_t);
    if (!jac) return F.allFinite();

    const int cols = unknowns();
    Eigen::MatrixXd& J = *jac;
    J.setZero(cols, cols);
    const Eigen::Matrix<double, dim, n> Zp = out.stm.template rightCols<n>();
    const Eigen::Matrix<double, n, n> Xp = Zp.template topRows<n>();
    const Eigen::Matrix<double, n, n> Pp = Zp.template bottomRows<n>();
    const mat<double, n> xdot = out.xdot.template head<n>();
    const mat<double, n> pdot = out.xdot.template tail<n>();
    const int c_nu = n, c_th = n + q, c_tf = n + q + r;
    const int r1 = 0, r2 = q, r3 = q + n, r4 = q + n + r;
    // psi = 0
    J.block(r1, 0, q, n) = d.psi_x * Xp;
    J.block(r1, c_th, q, r) = d.psi_theta;
    // p(tf) - psi_x^T nu = 0
    J.block(r2, 0, n, n) = Pp - d.w_xx * Xp;
    J.block(r2, c_nu, n, q) = -d.psi_x.transpose();
    J.block(r2, c_th, n, r) = -d.w_xth;
    // psi_theta^T nu = 0
    J.block(r3, 0, r, n) = d.w_xth.transpose() * Xp;
    J.block(r3, c_nu, r, q) = d.psi_theta.transpose();
    J.block(r3, c_th, r, r) = d.w_thth;
    if (m_bc.free_final_time) {
      J.block(r1, c_tf, q, 1) = d.psi_x * xdot + d.psi_t;
      J.block(r2, c_tf, n, 1) = pdot - d.w_xx * xdot - d.w_xt;
      J.block(r3, c_tf, r, 1) = d.w_xth.transpose() * xdot + d.w_tth;
      const mat<double, dim> grad_z = h.derivatives().template tail<dim>();
      J.block(r4, 0, 1, n) = grad_z.transpose() * Zp + d.w_xt.transpose() * Xp;
      J.block(r4, c_nu, 1, q) = d.psi_t.transpose();
      J.block(r4, c_th, 1, r) = d.w_tth.transpose();
      J(r4, c_tf) = grad_z.dot(out.xdot) + h.derivatives()(0) + d.w_xt.dot(xdot) + d.w_tt;
    }
    return F.allFinite() && J.allFinite();
  }

  // Solves the shooting equations from the guess y0.
  nonlinear_result solve(const Eigen::VectorXd& y0, const nonlinear_options& opt) const {
    return solve_nonlinear(
        [this](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
          return residual(y, F, J);
        },
        y0, opt);
  }

  // The extremal of the unknowns y with its diagnostics: cost by Gauss-Legendre quadrature of the
  // running cost over every step, and H, the maximum condition and the switching functions
  // checked at every step point and switch.
  [[nodiscard]] extremal<dim> evaluate(const Eigen::VectorXd& y) const {
    extremal<dim> e;
    e.t0 = m_bc.t0;
    e.tf = tf(y);
    mat<double, dim> z0;
    z0 << m_bc.x0, p0(y);
    ode::hybrid_options opt = m_opt;
    opt.keep_trajectory = true;
    opt.stm = false;
    e.flow = ode::propagate(m_sys, m_sys.mode_at(m_bc.t0, z0), m_bc.t0, z0, e.tf, opt);
    if (e.flow.segments.empty()) return e;
    const int mode0 = e.flow.segments.front().mode;
    e.hamiltonian = m_sys.hamiltonian(mode0, m_bc.t0, z0);
    boost::math::quadrature::gauss<double, 10> gl;
    // dH/dt = dH/dt|explicit along an extremal (zero for an autonomous problem, where H is
    // constant): the drift checked is that of H(t) - int_t0^t dH/ds|explicit ds, the integral by the
    // same Gauss-Legendre rule as the cost and the partial derivative by forward AD in t.
    double explicit_change = 0.0;
    for (const auto& seg : e.flow.segments) {
      const auto& tr = seg.trajectory;
      auto check = [&](double t, const mat<double, dim>& z) {
        e.hamiltonian_drift = std::max(
            e.hamiltonian_drift, std::abs(m_sys.hamiltonian(seg.mode, t, z) - explicit_change - e.hamiltonian));
        e.max_condition_violation =
            std::max(e.max_condition_violation, m_sys.max_condition_violation(seg.mode, t, z));
      };
      for (const auto& st : tr.steps()) {
        check(st.t, st.x);
        if (st.h == 0.0) continue;
        auto running_cost = [&](double t) {
          const mat<double, dim> z = tr.partial_step(st, t - st.t);
          return running_cost_at(seg.mode, t, z);
        };
        e.cost += gl.integrate(running_cost, st.t, st.t + st.h);
        auto partial_t = [&](double t) {
          using adt = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
          const mat<adt, dim> z = tr.partial_step(st, t - st.t).template cast<adt>();
          return m_sys.hamiltonian(seg.mode, adt(t, 1, 0), z).derivatives()(0);
        };
        explicit_change += gl.integrate(partial_t, st.t, st.t + st.h);
      }
      check(tr.t_end(), tr.x_end());
    }
    for (const auto& sw : e.flow.switches) {
      const int i = sw.guard / 2;
      e.switches.push_back({sw.t, i, System::piece(sw.from, i), System::piece(sw.to, i)});
      e.switching_residual =
          std::max(e.switching_residual, std::abs(m_sys.guard(sw.from, sw.guard, sw.t, sw.x)));
    }
    return e;
  }

  // Running cost L = w_t + L0 + cost(u) at a point of the extremal.
  [[nodiscard]] double running_cost_at(int mode, double t, const mat<double, dim>& z) const {
    double mag = 0.0;
    const auto u = m_sys.control(mode, t, z, &mag);
    double L = m_sys.time_weight() + m_sys.control_cost(u, mag);
    if constexpr (pmp::detail::has_state_cost<typename System::problem_type, double, n>)
      L += m_sys.problem().state_cost(t, mat<double, n>(z.template head<n>()));
    return L;
  }

  [[nodiscard]] int evaluations() const { return m_evaluations; }

 private:
  struct terminal_derivatives {
    mat<double, q> psi;
    mat<double, q> psi_t;
    Eigen::Matrix<double, q, n> psi_x;
    Eigen::Matrix<double, q, r> psi_theta;
    // Second derivatives of w = nu . psi.
    Eigen::Matrix<double, n, n> w_xx;
    Eigen::Matrix<double, n, r> w_xth;
    mat<double, n> w_xt;
    Eigen::Matrix<double, r, r> w_thth;
    mat<double, r> w_tth;
    double w_tt = 0.0;
  };

  // psi, its first derivatives, and the Hessian of nu . psi in (t, x, theta).
  terminal_derivatives derivatives(double t, const mat<double, n>& x, const mat<double, r>& th,
                                   const mat<double, q>& v) const {
    using a1 = Eigen::AutoDiffScalar<mat<double, D>>;
    using a2 = Eigen::AutoDiffScalar<mat<a1, D>>;
    auto seed2 = [](double value, int k) {
      a2 out;
      out.value() = a1(value, D, k);
      for (int j = 0; j < D; ++j) out.derivatives()(j) = a1(j == k ? 1.0 : 0.0);
      return out;
    };
    const a2 t2 = seed2(t, 0);
    mat<a2, n> x2;
    for (int k = 0; k < n; ++k) x2(k) = seed2(x(k), 1 + k);
    mat<a2, r> th2;
    for (int k = 0; k < r; ++k) th2(k) = seed2(th(k), 1 + n + k);
    const mat<a2, q> psi2 = m_terminal(t2, x2, th2);
    terminal_derivatives d;
    Eigen::Matrix<double, D, D> hw = Eigen::Matrix<double, D, D>::Zero();
    for (int k = 0; k < q; ++k) {
      d.psi(k) = psi2(k).value().value();
      mat<double, D> g;
      for (int j = 0; j < D; ++j) g(j) = psi2(k).derivatives()(j).value();
      d.psi_t(k) = g(0);
      d.psi_x.row(k) = g.template segment<n>(1).transpose();
      d.psi_theta.row(k) = g.template segment<r>(1 + n).transpose();
      for (int i = 0; i < D; ++i)
        for (int j = 0; j < D; ++j) hw(i, j) += v(k) * psi2(k).derivatives()(i).derivatives()(j);
    }
    d.w_tt = hw(0, 0);
    d.w_xt = hw.template block<n, 1>(1, 0);
    d.w_xx = hw.template block<n, n>(1, 1);
    d.w_xth = hw.template block<n, r>(1, 1 + n);
    d.w_thth = hw.template block<r, r>(1 + n, 1 + n);
    d.w_tth = hw.template block<r, 1>(1 + n, 0);
    return d;
  }

  System m_sys;
  Terminal m_terminal;
  boundary_data<n> m_bc;
  ode::hybrid_options m_opt;
  mutable int m_evaluations = 0;
};

}  // namespace primer::solve
