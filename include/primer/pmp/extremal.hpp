#pragma once
// The Hamiltonian system of the maximum principle for a control-affine problem, as a hybrid system
// (ode/hybrid.hpp) whose modes are the pieces of the maximising control law.
//
// A problem is written once, templated on the scalar type S:
//   static constexpr int state_dim;    // n
//   static constexpr int control_dim;  // m
//   template <class S> Eigen::Matrix<S, n, 1> drift(const S& t, const Eigen::Matrix<S, n, 1>& x) const;
//   template <class S> Eigen::Matrix<S, n, m> input(const S& t, const Eigen::Matrix<S, n, 1>& x) const;
// and optionally
//   template <class S> Eigen::Matrix<S, n, 1> norm_input(const S& t, const Eigen::Matrix<S, n, 1>& x) const;
//   template <class S> S state_cost(const S& t, const Eigen::Matrix<S, n, 1>& x) const;
// and, to replace the automatic differentiation of the costate equations by hand-written
// derivatives (the Jacobian of the extremal flow is then first-order AD instead of nested AD),
//   template <class S> Eigen::Matrix<S, n, 1> adjoint_drift(const S& t, const Eigen::Matrix<S, n, 1>& x,
//       const Eigen::Matrix<S, n, 1>& p, const Eigen::Matrix<S, m, 1>& u, const S& magnitude) const;
//       // d/dx [p . f(t, x, u)] with u and |u| = magnitude held fixed
//   template <class S> Eigen::Matrix<S, n, 1> state_cost_gradient(const S& t, const Eigen::Matrix<S, n, 1>& x) const;
//       // dL0/dx (only with state_cost; without it L0 is differentiated by AD)
// Each is checked against the AD of H by the model's tests.
// so that the dynamics are  x' = f0(t, x) + G(t, x) u + g(t, x) |u|  (g only with a ball set) and
// the running cost is  L = w_t + L0(t, x) + cost(u), with w_t the time weight (1 for
// time-optimal problems) and cost(u) from the control set (control_law.hpp).
//
// Conventions: normal extremals (lambda0 = 1), the maximum principle form
//   H(t, x, p) = p . f(t, x, u*) - L(t, x, u*),   x' = dH/dp,   p' = -dH/dx,
// with u* the maximiser of H. The state of the hybrid system is z = [x; p] (dimension 2n). The
// costate equations are formed by forward automatic differentiation of H in x with u held at u*;
// rhs() is itself templated on the scalar, so a second AD layer gives the variational equations.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <array>
#include <cmath>

#include "primer/pmp/control_law.hpp"

namespace primer::pmp {

template <class S, int R, int C = 1>
using mat = Eigen::Matrix<S, R, C>;

// Independent components u_i in [lo_i, hi_i] with cost l1_i |u_i| + (l2_i / 2) u_i^2.
template <int M>
struct box_set {
  std::array<scalar_law, M> laws;
};

// |u| <= rho along the primer vector, with the magnitude law on [0, rho] (cost in |u|).
template <int M>
struct ball_set {
  scalar_law magnitude;
};

namespace detail {
template <class P, class S, int N>
concept has_state_cost = requires(const P& p, const S& t, const mat<S, N>& x) { p.state_cost(t, x); };
template <class P, class S, int N>
concept has_norm_input = requires(const P& p, const S& t, const mat<S, N>& x) { p.norm_input(t, x); };
template <class P, class S, int N, int M>
concept has_adjoint_drift = requires(const P& p, const S& t, const mat<S, N>& x, const mat<S, M>& u) {
  p.adjoint_drift(t, x, x, u, t);
};
template <class P, class S, int N>
concept has_state_cost_gradient =
    requires(const P& p, const S& t, const mat<S, N>& x) { p.state_cost_gradient(t, x); };

inline constexpr int radix = scalar_law::max_pieces;

// Promotes a value of scalar S to the AD type T (zero derivatives).
template <class T, class S>
T lift(const S& v) {
  return T(v);
}

// The plain value of a (possibly nested) AD scalar.
inline double value_of(double v) { return v; }
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& v) {
  return value_of(v.value());
}
}  // namespace detail

template <class Problem, class Set>
class extremal_system {
 public:
  using problem_type = Problem;
  using set_type = Set;
  static constexpr int n = Problem::state_dim;
  static constexpr int m = Problem::control_dim;
  static constexpr int dim = 2 * n;
  static constexpr bool is_ball = std::is_same_v<Set, ball_set<m>>;

  extremal_system(const Problem& problem, Set set, double time_weight)
      : m_problem(problem), m_set(std::move(set)), m_time_weight(time_weight) {}

  [[nodiscard]] const Problem& problem() const { return m_problem; }
  [[nodiscard]] const Set& set() const { return m_set; }
  [[nodiscard]] double time_weight() const { return m_time_weight; }

  // ---- switching functions and the maximising control --------------------------------------

  // Switching values: sigma_i = (G^T p)_i for a box set; for a ball set sigma = |s| + q, with the
  // primer vector s = G^T p returned through `primer`.
  template <class S>
  mat<S, is_ball ? 1 : m> switching(const S& t, const mat<S, dim>& z,
                                    mat<S, m>* primer = nullptr) const {
    const mat<S, n> x = z.template head<n>();
    const mat<S, n> p = z.template tail<n>();
    const mat<S, m> s = m_problem.input(t, x).transpose() * p;
    if (primer) *primer = s;
    if constexpr (is_ball) {
      using std::sqrt;
      mat<S, 1> sigma;
      sigma(0) = sqrt(s.squaredNorm());
      if constexpr (detail::has_norm_input<Problem, S, n>) sigma(0) += p.dot(m_problem.norm_input(t, x));
      return sigma;
    } else {
      return s;
    }
  }

  // Law piece of component i in a mode.
  [[nodiscard]] static int piece(int mode, int i) {
    for (int k = 0; k < i; ++k) mode /= detail::radix;
    return mode % detail::radix;
  }
  [[nodiscard]] const scalar_law& law(int i) const {
    if constexpr (is_ball)
      return m_set.magnitude;
    else
      return m_set.laws[i];
  }
  static constexpr int law_count = is_ball ? 1 : m;

  // The control of a mode at (t, z), and |u| through `magnitude`.
  template <class S>
  mat<S, m> control(int mode, const S& t, const mat<S, dim>& z, S* magnitude = nullptr) const {
    mat<S, m> s;
    const auto sigma = switching(t, z, &s);
    if constexpr (is_ball) {
      using std::sqrt;
      const S mag = m_set.magnitude.control(piece(mode, 0), sigma(0));
      if (magnitude) *magnitude = mag;
      const S ns = sqrt(s.squaredNorm());
      if (detail::value_of(ns) == 0.0) return mat<S, m>::Zero();
      return s * (mag / ns);
    } else {
      mat<S, m> u;
      for (int i = 0; i < m; ++i) u(i) = m_set.laws[i].control(piece(mode, i), sigma(i));
      if (magnitude) *magnitude = S(0.0);
      return u;
    }
  }

  // The running cost of the control part: sum of the laws' costs (of |u| for a ball set).
  template <class S>
  S control_cost(const mat<S, m>& u, const S& magnitude) const {
    if constexpr (is_ball) {
      return m_set.magnitude.cost(magnitude);
    } else {
      S c(0.0);
      for (int i = 0; i < m; ++i) c += m_set.laws[i].cost(u(i));
      return c;
    }
  }

  // The mode whose pieces contain the switching values at (t, z). On a piece boundary the
  // neighbour the switching value is moving into is chosen.
  [[nodiscard]] int mode_at(double t, const mat<double, dim>& z) const {
    const auto sigma = switching(t, z);
    int mode = 0;
    for (int i = law_count - 1; i >= 0; --i) mode = mode * detail::radix + law(i).piece_of(sigma(i));
    // Tie-break on the rate of sigma along the flow of the provisional mode.
    using ad = Eigen::AutoDiffScalar<mat<double, dim + 1>>;
    mat<ad, dim> za;
    for (int k = 0; k < dim; ++k) za(k) = ad(z(k), dim + 1, k + 1);
    const auto sa = switching(ad(t, dim + 1, 0), za);
    const mat<double, dim> f = rhs(mode, t, z);
    int adjusted = 0, scale = 1;
    for (int i = 0; i < law_count; ++i, scale *= detail::radix) {
      int k = piece(mode, i);
      const auto& pc = law(i).at(k);
      const double rate = sa(i).derivatives().template tail<dim>().dot(f) + sa(i).derivatives()(0);
      const double tol = 1e-13 * (1.0 + std::abs(sigma(i)));
      if (std::abs(sigma(i) - pc.sigma_lo) <= tol && rate < 0.0 && k > 0) --k;
      if (std::abs(sigma(i) - pc.sigma_hi) <= tol && rate > 0.0 && k + 1 < law(i).piece_count()) ++k;
      adjusted += k * scale;
    }
    return adjusted;
  }

  // ---- the hybrid-system interface of ode/hybrid.hpp ----------------------------------------

  [[nodiscard]] int guard_count(int) const { return 2 * law_count; }

  // Guard j = 2i + side of law i: side 0 keeps sigma_i above its piece's lower end, side 1 below
  // its upper end. An infinite end gives a constant guard that never falls.
  template <class S>
  S guard(int mode, int j, const S& t, const mat<S, dim>& z) const {
    const int i = j / 2;
    const auto& pc = law(i).at(piece(mode, i));
    const double end = (j % 2 == 0) ? pc.sigma_lo : pc.sigma_hi;
    if (std::isinf(end)) return S(1.0);
    const S sigma = switching(t, z)(i);
    return (j % 2 == 0) ? S(sigma - end) : S(end - sigma);
  }

  [[nodiscard]] int next_mode(int mode, int j) const {
    int scale = 1;
    for (int k = 0; k < j / 2; ++k) scale *= detail::radix;
    return (j % 2 == 0) ? mode - scale : mode + scale;
  }

  // z' = [dH/dp; -dH/dx] in a mode.
  template <class S>
  mat<S, dim> rhs(int mode, const S& t, const mat<S, dim>& z) const {
    const mat<S, n> x = z.template head<n>();
    const mat<S, n> p = z.template tail<n>();
    S mag(0.0);
    const mat<S, m> u = control(mode, t, z, &mag);
    mat<S, dim> dz;
    mat<S, n> f = m_problem.drift(t, x) + m_problem.input(t, x) * u;
    if constexpr (is_ball && detail::has_norm_input<Problem, S, n>) f += m_problem.norm_input(t, x) * mag;
    dz.template head<n>() = f;
    if constexpr (detail::has_adjoint_drift<Problem, S, n, m>) {
      // -dH/dx with u fixed, from the problem's own derivatives.
      dz.template tail<n>() = -m_problem.adjoint_drift(t, x, p, u, mag);
      if constexpr (detail::has_state_cost<Problem, S, n>) dz.template tail<n>() += state_cost_gradient(t, x);
      return dz;
    } else {
      dz.template tail<n>() = -hamiltonian_gradient_ad(t, x, p, u, mag);
      return dz;
    }
  }

  // dH/dx with u fixed by forward AD over x in the scalar type T = AD<S> (the costate equations
  // of a problem without adjoint_drift; kept public so that a model's hand-written derivatives
  // can be tested against it).
  template <class S>
  mat<S, n> hamiltonian_gradient_ad(const S& t, const mat<S, n>& x, const mat<S, n>& p, const mat<S, m>& u,
                                    const S& mag) const {
    using T = Eigen::AutoDiffScalar<mat<S, n>>;
    mat<T, n> xt;
    for (int k = 0; k < n; ++k) {
      xt(k).value() = x(k);
      xt(k).derivatives() = mat<S, n>::Unit(k);
    }
    const T tt = detail::lift<T>(t);
    mat<T, m> ut;
    for (int k = 0; k < m; ++k) ut(k) = detail::lift<T>(u(k));
    mat<T, n> ft = m_problem.drift(tt, xt) + m_problem.input(tt, xt) * ut;
    if constexpr (is_ball && detail::has_norm_input<Problem, T, n>)
      ft += m_problem.norm_input(tt, xt) * detail::lift<T>(mag);
    T hx = detail::lift<T>(S(0.0));
    for (int k = 0; k < n; ++k) hx += detail::lift<T>(p(k)) * ft(k);
    if constexpr (detail::has_state_cost<Problem, T, n>) hx -= m_problem.state_cost(tt, xt);
    return hx.derivatives();
  }

  // dL0/dx: the problem's state_cost_gradient, else forward AD of state_cost.
  template <class S>
  mat<S, n> state_cost_gradient(const S& t, const mat<S, n>& x) const {
    if constexpr (detail::has_state_cost_gradient<Problem, S, n>) {
      return m_problem.state_cost_gradient(t, x);
    } else {
      using T = Eigen::AutoDiffScalar<mat<S, n>>;
      mat<T, n> xt;
      for (int k = 0; k < n; ++k) {
        xt(k).value() = x(k);
        xt(k).derivatives() = mat<S, n>::Unit(k);
      }
      return m_problem.state_cost(detail::lift<T>(t), xt).derivatives();
    }
  }

  // The Hamiltonian in a mode.
  template <class S>
  S hamiltonian(int mode, const S& t, const mat<S, dim>& z) const {
    const mat<S, n> x = z.template head<n>();
    const mat<S, n> p = z.template tail<n>();
    S mag(0.0);
    const mat<S, m> u = control(mode, t, z, &mag);
    mat<S, n> f = m_problem.drift(t, x) + m_problem.input(t, x) * u;
    if constexpr (is_ball && detail::has_norm_input<Problem, S, n>) f += m_problem.norm_input(t, x) * mag;
    S h = p.dot(f) - control_cost(u, mag) - m_time_weight;
    if constexpr (detail::has_state_cost<Problem, S, n>) h -= m_problem.state_cost(t, x);
    return h;
  }

  // How far the switching values lie outside the mode's pieces (0 when the control applied is
  // the maximiser): the maximum-condition check.
  [[nodiscard]] double max_condition_violation(int mode, double t, const mat<double, dim>& z) const {
    const auto sigma = switching(t, z);
    double v = 0.0;
    for (int i = 0; i < law_count; ++i) v = std::max(v, law(i).violation(piece(mode, i), sigma(i)));
    return v;
  }

 private:
  Problem m_problem;
  Set m_set;
  double m_time_weight;
};

}  // namespace primer::pmp
