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
//
// Costate shooting (fixed T): when the number of switches is not known in advance (fuel-optimal
// on-off control, where the costate may cross a dead-zone boundary and come back), the unknowns
// are p0 instead. From p0 the arcs follow exactly: each switching function is split at its
// extrema (roots of sigma_i' = -(A g_i) . p0, bracketed on a grid) into monotone pieces, and on
// each piece it crosses the boundaries between the law's pieces at most once (TOMS 748). The
// final state is then x(T; p0), and
//   d x(T) / d p0 = sum over switches s of exp(A (T - t_s)) b_i (u_i^- - u_i^+) (d t_s / d p0),
//   d t_s / d p0 = -g_i(t_s)^T / sigma_i'(t_s),
// so Newton on x(T; p0) = 0 needs no integration. x(T; p0) is continuous where an arc is born or
// dies (its length tends to 0), so the iteration finds the switch count by itself. The grid
// (`samples` cells) can miss two extrema of sigma_i inside one cell; the certificate afterwards
// checks the maximum condition on the arcs found.
#include <Eigen/Dense>
#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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

// Builds p0 from the switches (and H(T) = 0 when `free_time`), or takes `given_p0` (a costate
// found otherwise, e.g. by shoot_costate: near a tangency two switches of one channel make the
// rebuilt p0 ill-conditioned), and checks the switching conditions and the maximum condition
// on `samples` points per arc. laws[i] is the control law of channel i; time_weight enters H.
template <class Model>
arc_certificate<Model::n> certify_arcs(const Model& model, const dmat<Model::n>& x0,
                                       const std::vector<dmat<Model::m>>& u,
                                       const std::vector<double>& tau,
                                       const std::array<pmp::scalar_law, Model::m>& laws,
                                       double time_weight, bool free_time, int samples = 24,
                                       const std::optional<dmat<Model::n>>& given_p0 = std::nullopt) {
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
  if (given_p0) {
    c.determined = true;
    c.p0 = *given_p0;
  } else {
    const auto qr = M.colPivHouseholderQr();
    c.determined = qr.rank() == n;
    c.p0 = qr.solve(r);
  }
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

// The arcs of the control that maximises H along p(t) = exp(-A^T t) p0 on [0, T], for laws whose
// pieces are all constant (bang-bang, on-off). `switches` receives, per switch between arc j and
// j + 1, its channel, and d t_s / d p0.
template <int N, int M>
struct costate_arcs {
  std::vector<dmat<M>> u;
  std::vector<double> tau;
  struct switch_point {
    double t = 0.0;
    int channel = 0;
    dmat<M> jump = dmat<M>::Zero();  // u before minus u after (channel component only)
    dmat<N> dt_dp0 = dmat<N>::Zero();
  };
  std::vector<switch_point> switches;
};

template <class Model>
costate_arcs<Model::n, Model::m> arcs_from_costate(const Model& model, const dmat<Model::n>& p0, double T,
                                                   const std::array<pmp::scalar_law, Model::m>& laws,
                                                   int samples = 32) {
  constexpr int n = Model::n, m = Model::m;
  using point = typename costate_arcs<n, m>::switch_point;
  const auto B = model.input();
  auto g = [&](double t, int i) { return linear_flow(model, -t, dmat<n>(B.col(i))); };
  auto sigma = [&](double t, int i) { return g(t, i).dot(p0); };
  const dmat<n> drift = model.rate(dmat<n>::Zero(), dmat<m>::Zero());  // A v = rate(v, 0) - d
  auto slope = [&](double t, int i) { return -(model.rate(g(t, i), dmat<m>::Zero()) - drift).dot(p0); };
  boost::math::tools::eps_tolerance<double> tol(52);
  auto root = [&](auto f, double a, double b) {
    std::uintmax_t it = 80;
    const auto r = boost::math::tools::toms748_solve(f, a, b, tol, it);
    return 0.5 * (r.first + r.second);
  };
  costate_arcs<n, m> out;
  std::vector<point> sw;
  for (int i = 0; i < m; ++i) {
    // Monotone pieces of sigma_i: the grid, refined at the roots of sigma_i'.
    std::vector<double> knots{0.0};
    double ta = 0.0, da = slope(0.0, i);
    for (int k = 1; k <= samples; ++k) {
      const double tb = T * k / samples, db = slope(tb, i);
      if (db == 0.0 && k < samples) {
        knots.push_back(tb);  // an extremum on the grid (symmetric problems put one at T / 2)
      } else if ((da < 0) != (db < 0) && da != 0.0 && db != 0.0) {
        knots.push_back(root([&](double t) { return slope(t, i); }, ta, tb));
      }
      ta = tb;
      if (db != 0.0) da = db;
    }
    knots.push_back(T);
    const auto& law = laws[i];
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
      const double a = knots[k], b = knots[k + 1];
      const double sa = sigma(a, i), sb = sigma(b, i);
      int pa = law.piece_of(sa), pb = law.piece_of(sb);
      // Each boundary between the end pieces is crossed once (monotone piece).
      const int step = pb > pa ? 1 : -1;
      for (int q = pa; q != pb; q += step) {
        const double level = step > 0 ? law.at(q).sigma_hi : law.at(q).sigma_lo;
        double t = a;
        if (sa != level && sb != level) t = root([&](double tt) { return sigma(tt, i) - level; }, a, b);
        else if (sb == level) t = b;
        point s;
        s.t = t;
        s.channel = i;
        s.jump(i) = law.control(q, level) - law.control(q + step, level);
        const double d = slope(t, i);
        s.dt_dp0 = d != 0.0 ? dmat<n>(-g(t, i) / d) : dmat<n>::Zero();
        sw.push_back(s);
      }
    }
  }
  std::sort(sw.begin(), sw.end(), [](const point& a, const point& b) { return a.t < b.t; });
  // Arcs between consecutive switch instants, each control from sigma at the arc's midpoint.
  auto control_at = [&](double t) {
    dmat<m> u;
    for (int i = 0; i < m; ++i) u(i) = laws[i].control(laws[i].piece_of(sigma(t, i)), sigma(t, i));
    return u;
  };
  double t0 = 0.0;
  for (std::size_t k = 0; k <= sw.size(); ++k) {
    const double t1 = k < sw.size() ? sw[k].t : T;
    if (t1 > t0 || (k == sw.size() && out.u.empty())) {
      out.u.push_back(control_at(0.5 * (t0 + t1)));
      out.tau.push_back(t1 - t0);
      t0 = t1;
    }
    if (k < sw.size()) out.switches.push_back(sw[k]);
  }
  return out;
}

// The control built from p0 by arcs_from_costate, its final state F = x(T; p0), the Lagrange dual
// g(p0) of the fixed-T problem (see shoot_costate) and the dual's gradient -Phi(T)^{-1} F.
template <int N, int M>
struct dual_point {
  costate_arcs<N, M> arcs;
  dmat<N> F = dmat<N>::Zero();
  dmat<N> grad = dmat<N>::Zero();
  double g = 0.0;
};

template <class Model>
dual_point<Model::n, Model::m> evaluate_dual(const Model& model, const dmat<Model::n>& x0, double T,
                                             const std::array<pmp::scalar_law, Model::m>& laws,
                                             const dmat<Model::n>& p0, int samples) {
  dual_point<Model::n, Model::m> pt;
  pt.arcs = arcs_from_costate(model, p0, T, laws, samples);
  pt.F = flow_arcs(model, x0, pt.arcs.u, pt.arcs.tau);
  pt.grad = -linear_flow(model, -T, pt.F);
  double cost = 0.0;
  for (std::size_t j = 0; j < pt.arcs.u.size(); ++j)
    for (int i = 0; i < Model::m; ++i) cost += pt.arcs.tau[j] * laws[i].cost(pt.arcs.u[j](i));
  pt.g = cost + p0.dot(pt.grad);
  return pt;
}

// The Lagrange dual g(p0): a lower bound on the cost of every admissible control that reaches the
// origin at T, equal to the optimal cost at the optimum.
template <class Model>
double costate_dual(const Model& model, const dmat<Model::n>& x0, double T,
                    const std::array<pmp::scalar_law, Model::m>& laws, const dmat<Model::n>& p0, int samples = 32) {
  return evaluate_dual(model, x0, T, laws, p0, samples).g;
}

struct costate_shooting_result {
  bool converged = false;
  double miss = 0.0;  // |x(T)|
  int iterations = 0;
  double dual = 0.0;  // the Lagrange dual g(p0) at the end (= the cost when converged)
};

// Newton on p0 (modified in place) so that the control built from it by arcs_from_costate brings
// x0 to the origin at T, safeguarded by the Lagrange dual of the fixed-T problem
//     g(p0) = min over admissible u of [ int sum_i cost_i(u_i) - nu . x(T) ],  p0 = Phi(T)^T nu,
//           = cost(u(p0)) - p0 . Phi(T)^{-1} x(T; p0),
// which is concave, with gradient -Phi(T)^{-1} x(T) and Hessian -Phi(T)^{-1} d x(T) / d p0
// (symmetric, negative semidefinite). Where a channel has no switch, x(T) does not depend on its
// costate and plain Newton stalls (the dead zone of the on-off law); the dual's gradient still
// points the way. Each iteration tries the Newton step, accepted when it raises g or halves
// |x(T)| (near the solution g is flat to rounding), and otherwise Levenberg-Marquardt steps on g,
// (-Hess + mu I) d = grad, accepted if g rises.
template <class Model>
costate_shooting_result shoot_costate(const Model& model, const dmat<Model::n>& x0, double T,
                                      const std::array<pmp::scalar_law, Model::m>& laws, dmat<Model::n>& p0,
                                      int samples = 32, int max_iterations = 100, double tolerance = 1e-14) {
  constexpr int n = Model::n, m = Model::m;
  using matrix = Eigen::Matrix<double, n, n>;
  costate_shooting_result res;
  using point = dual_point<n, m>;
  auto evaluate = [&](const dmat<n>& p, point& pt, matrix* J, matrix* hess) {
    pt = evaluate_dual(model, x0, T, laws, p, samples);
    if (!J) return;
    J->setZero();
    hess->setZero();
    for (const auto& s : pt.arcs.switches) {
      const dmat<n> kick = model.input() * s.jump;
      *J += linear_flow(model, T - s.t, kick) * s.dt_dp0.transpose();
      *hess -= linear_flow(model, -s.t, kick) * s.dt_dp0.transpose();
    }
    *hess = 0.5 * (*hess + hess->transpose()).eval();
  };
  const double scale = 1.0 + x0.norm();
  point cur, trial;
  matrix J, hess;
  evaluate(p0, cur, &J, &hess);
  double mu = 0.0;
  for (res.iterations = 0; res.iterations < max_iterations; ++res.iterations) {
    if (cur.F.norm() <= tolerance * scale) break;
    bool accepted = false;
    const dmat<n> newton = J.completeOrthogonalDecomposition().solve(-cur.F);
    if (newton.allFinite()) {
      evaluate(p0 + newton, trial, nullptr, nullptr);
      if (trial.g > cur.g || trial.F.norm() <= 0.5 * cur.F.norm()) {
        p0 += newton;
        accepted = true;
      }
    }
    if (!accepted) {
      const double base = std::max(hess.norm(), 1e-12);
      mu = std::max(mu, 1e-6 * base);
      for (int k = 0; k < 40 && !accepted; ++k, mu *= 4.0) {
        const dmat<n> d = (matrix(-hess) + mu * matrix::Identity()).ldlt().solve(cur.grad);
        if (!d.allFinite()) break;
        evaluate(p0 + d, trial, nullptr, nullptr);
        if (trial.g > cur.g) {
          p0 += d;
          accepted = true;
          mu *= 0.1;
        }
      }
    }
    if (!accepted) break;
    evaluate(p0, cur, &J, &hess);
  }
  res.miss = cur.F.norm();
  res.dual = cur.g;
  // Near a tangency (a short arc, sigma' small at its ends) rounding stalls the iteration a little
  // above the target; a miss within 100 times the target still counts.
  res.converged = res.miss <= 100 * tolerance * scale;
  return res;
}

// Quasi-Newton ascent of the concave dual g(p0) of shoot_costate, for starts far from the optimum.
// There the Hessian of g is a poor model: a switching function nearly tangent to a boundary of its
// law (a short burn being born or dying) makes it huge, a channel with no switch makes it vanish,
// and the Newton and Levenberg-Marquardt steps of shoot_costate crawl. g itself is concave and
// continuously differentiable (the switch times move continuously with p0), so BFGS (Nocedal and
// Wright, Numerical Optimization, 2nd ed., alg. 6.1) on -g with a line search that brackets and
// bisects the root of the directional derivative phi'(lambda) = grad g(p0 + lambda d) . d,
// non-increasing by concavity, until the strong Wolfe conditions hold (eqs. 3.7, c1 = 1e-4,
// c2 = 0.1). Stops once |x(T)| <= target, for shoot_costate to finish; p0 is modified in place.
template <class Model>
costate_shooting_result maximise_costate_dual(const Model& model, const dmat<Model::n>& x0, double T,
                                              const std::array<pmp::scalar_law, Model::m>& laws, dmat<Model::n>& p0,
                                              double target, int samples = 32, int max_iterations = 200) {
  constexpr int n = Model::n, m = Model::m;
  using matrix = Eigen::Matrix<double, n, n>;
  costate_shooting_result res;
  dual_point<n, m> cur = evaluate_dual(model, x0, T, laws, p0, samples), trial;
  matrix Hinv = matrix::Identity();  // inverse Hessian model of -g; scaled after the first step (eq. 6.20)
  bool scaled = false;
  for (res.iterations = 0; res.iterations < max_iterations; ++res.iterations) {
    if (cur.F.norm() <= target) break;
    dmat<n> d = Hinv * cur.grad;
    double slope0 = cur.grad.dot(d);
    if (!(slope0 > 0.0)) {  // the model lost positive definiteness to rounding: restart on the gradient
      Hinv.setIdentity();
      d = cur.grad;
      slope0 = d.squaredNorm();
    }
    if (!(slope0 > 0.0)) break;
    double lo = 0.0, hi = 0.0, lambda = 1.0;
    bool wolfe = false;
    for (int k = 0; k < 60 && !wolfe; ++k) {
      trial = evaluate_dual(model, x0, T, laws, dmat<n>(p0 + lambda * d), samples);
      const double slope = trial.grad.dot(d);
      const bool sufficient = trial.g >= cur.g + 1e-4 * lambda * slope0;
      wolfe = sufficient && std::abs(slope) <= 0.1 * slope0;
      if (wolfe) break;
      if (sufficient && slope > 0.0) lo = lambda;
      else hi = lambda;
      lambda = hi > 0.0 ? 0.5 * (lo + hi) : 2.0 * lambda;
    }
    if (!wolfe && !(trial.g > cur.g)) break;
    const dmat<n> step = lambda * d, y = cur.grad - trial.grad;  // y: the change of grad(-g)
    const double sy = step.dot(y);
    if (sy > 0.0) {  // eq. (6.17)
      if (!scaled) Hinv = (sy / y.squaredNorm()) * matrix::Identity();
      scaled = true;
      const double rho = 1.0 / sy;
      const matrix V = matrix::Identity() - rho * y * step.transpose();
      Hinv = (V.transpose() * Hinv * V + rho * step * step.transpose()).eval();
    }
    p0 += step;
    cur = trial;
  }
  res.miss = cur.F.norm();
  res.dual = cur.g;
  res.converged = res.miss <= target;
  return res;
}

}  // namespace primer::solve
