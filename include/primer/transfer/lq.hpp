#pragma once
// The linear-quadratic engine: the exact minimum-energy control of a linear time-varying system
//     x' = A(tau) x + B(tau) u,   J = 1/2 int_{tau0}^{tau0+T} |u|^2 dtau,
// from a given x(tau0) to affine terminal conditions with free parameters q,
//     C x(tauf) = d + D q,   tauf = tau0 + T,
// where C (k x n) selects the constrained terminal combinations (components left out of C are
// free) and D (k x r) carries the free parameters (the seed's arrival angle Delta-theta).
//
// Method (Pontryagin; seed 000_1a232b0191bd1e3e.txt eqs. 3.21-3.24 and the transversality
// condition 3.43 for this class): H = p.(A x + B u) - |u|^2 / 2 gives u = B^T p, p' = -A^T p. The
// free terminal components and the terminal constraint give p(tauf) = C^T nu, and stationarity in
// q (eq. 3.43: sum_i p_i(tauf) dx_i(tauf)/dq = 0) gives D^T nu = 0. With Phi = Phi(tauf, tau0)
// and the controllability Gramian W = int Phi(tauf, s) B B^T Phi(tauf, s)^T ds,
//     C Phi x0 + G nu = d + D q,   D^T nu = 0,   G = C W C^T,   J = nu^T G nu / 2.
// It is solved by the null-space method: D = Q [R; 0], nu = N y with N the last k - r columns of
// Q, (N^T G N) y = N^T (d - C Phi x0) (the reduced Gramian), then q from R q = Q1^T (G nu - d +
// C Phi x0). No series in eps (the seed's expansion): Phi and W come either from integrating
//     Phi' = A Phi, Phi(tau0) = I;   W' = A W + W A^T + B B^T, W(tau0) = 0
// with the RKF7(8) integrator of ode/integrator.hpp, or by Taylor series of order 28
// (ode/series.hpp) when the coefficients are a first harmonic in tau (harmonic_model, as eqs.
// 3.11-3.12 are), or, when the model supplies a closed-form transition(t, s) = Phi(t, s), from it
// with W by composite Gauss-Legendre quadrature.
//
// Quality: the solution is then propagated independently as the Hamiltonian system [x; p; j]
// (j' = |u|^2 / 2) from (x0, p(tau0) = Phi^T C^T nu), by the same integrator as [Phi; W] but on
// other equations (the Hamiltonian system, not the matrix equations), over the whole span (no
// periodic composition), and reports the terminal residual |C x(tauf) - d - D q| of that
// propagation, the transversality residual |D^T nu| with nu recovered from the propagated
// p(tauf), the relative difference between the quadrature and the algebraic cost, and the
// condition number of the reduced Gramian. A singular reduced
// Gramian (uncontrollable directions, or free parameters that do not enter) is a status, not a
// NaN: the minimum-norm solution is returned as optimal when the target is nevertheless
// reachable, else the status is infeasible with J = +inf (the infimum over an empty set).
//
// Models: anything with `static constexpr int state_dim, control_dim;` and
// `a(double tau) -> Matrix<n, n>`, `b(double tau) -> Matrix<n, m>`; optionally
// `transition(double t, double s) -> Matrix<n, n>` (Phi(t, s)), or `period() -> double` (A and B
// periodic: Phi and W composed from one period's, so the integration spans at most one period),
// and `harmonics() -> harmonic_coefficients<n, m>` (A a first harmonic in tau, B constant:
// integrated by Taylor series).
#include <Eigen/Dense>
#include <array>
#include <boost/math/quadrature/gauss.hpp>
#include <chrono>
#include <cmath>
#include <concepts>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>

#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/ode/series.hpp"
#include "primer/solve/summary.hpp"

namespace primer::transfer {

template <int R, int C = 1>
using matrix = Eigen::Matrix<double, R, C>;

template <class M>
concept linear_model = requires(const M& m, double tau) {
  { M::state_dim } -> std::convertible_to<int>;
  { M::control_dim } -> std::convertible_to<int>;
  { m.a(tau) } -> std::convertible_to<matrix<M::state_dim, M::state_dim>>;
  { m.b(tau) } -> std::convertible_to<matrix<M::state_dim, M::control_dim>>;
};

// A model whose state-transition matrix Phi(t, s) is known in closed form.
template <class M>
concept closed_form_transition = linear_model<M> && requires(const M& m, double t, double s) {
  { m.transition(t, s) } -> std::convertible_to<matrix<M::state_dim, M::state_dim>>;
};

// A model whose coefficients A(tau), B(tau) repeat with period() (> 0), as eqs. 3.11-3.12 do with
// 2 pi: over a duration T > period() the transition matrix and the Gramian are composed from one
// period's (detail::integrate_periodic), so the integration never spans more than one period.
template <class M>
concept periodic_model = linear_model<M> && requires(const M& m) {
  { m.period() } -> std::convertible_to<double>;
};

// Coefficients that are a first harmonic in tau: A(tau) = a0 + cos(tau) a_cos + sin(tau) a_sin,
// B(tau) = b (constant), as in eqs. 3.11-3.12.
template <int N, int M>
struct harmonic_coefficients {
  matrix<N, N> a0 = matrix<N, N>::Zero(), a_cos = matrix<N, N>::Zero(),
               a_sin = matrix<N, N>::Zero();
  matrix<N, M> b = matrix<N, M>::Zero();
  [[nodiscard]] matrix<N, N> a(double tau) const {
    return a0 + std::cos(tau) * a_cos + std::sin(tau) * a_sin;
  }
};

// A linear model given by its harmonic coefficients: a(tau), b(tau) and the period 2 pi derived
// from them, so that they agree with harmonics() by construction. A model derives from it and
// sets m_h in its constructor.
template <int N, int M>
class harmonic_linear_model {
 public:
  static constexpr int state_dim = N;
  static constexpr int control_dim = M;
  [[nodiscard]] const harmonic_coefficients<N, M>& harmonics() const { return m_h; }
  [[nodiscard]] matrix<N, N> a(double tau) const { return m_h.a(tau); }
  [[nodiscard]] matrix<N, M> b(double) const { return m_h.b; }
  [[nodiscard]] static double period() { return 2.0 * 3.141592653589793; }

 protected:
  harmonic_coefficients<N, M> m_h;
};

// A model with such coefficients (its a(tau), b(tau) must equal harmonics().a(tau), .b): Phi, W,
// the check propagation and the transition table are integrated by Taylor series, whose
// coefficients the harmonic form gives exactly (detail::transition_recurrence,
// hamiltonian_recurrence, table_recurrence).
template <class M>
concept harmonic_model = linear_model<M> && requires(const M& m) {
  {
    m.harmonics()
  } -> std::convertible_to<harmonic_coefficients<M::state_dim, M::control_dim>>;
};

// Terminal conditions and data of one LQ problem.
template <int N>
struct lq_problem {
  double tau0 = 0.0;                           // initial time
  double T = 1.0;                              // duration, > 0; tauf = tau0 + T
  matrix<N> x0 = matrix<N>::Zero();            // x(tau0)
  Eigen::Matrix<double, Eigen::Dynamic, N> c;  // k x n terminal rows, 1 <= k <= n
  Eigen::VectorXd d;                           // k right-hand sides
  Eigen::MatrixXd dq;  // k x r coefficients of the free parameters q (r = 0: none), r <= k

  // Throws primer::input_error naming the field (sizes, finiteness, T > 0).
  void validate(std::string_view context = "lq") const {
    require_finite(context, "tau0", tau0);
    require_finite(context, "T", T);
    if (!(T > 0.0)) throw_input_error(context, "T", "> 0", T);
    if (!x0.allFinite()) throw_input_error(context, "x0", "finite", "a non-finite component");
    const auto k = c.rows();
    if (k < 1 || k > N)
      throw_input_error(context, "c", "a matrix of 1 to " + std::to_string(N) + " rows",
                        std::to_string(k) + " rows");
    if (d.size() != k)
      throw_input_error(context, "d", "of size " + std::to_string(k) + " (the rows of c)",
                        "size " + std::to_string(d.size()));
    if (dq.size() != 0 && dq.rows() != k)
      throw_input_error(context, "dq", "a matrix of " + std::to_string(k) + " rows (those of c)",
                        std::to_string(dq.rows()) + " rows");
    if (dq.cols() > k)
      throw_input_error(context, "dq", "at most " + std::to_string(k) + " columns (the rows of c)",
                        std::to_string(dq.cols()) + " columns");
    if (!c.allFinite() || !d.allFinite() || !dq.allFinite())
      throw_input_error(context, "c, d, dq", "finite", "a non-finite entry");
  }
};

struct lq_options {
  // Integration of [Phi; W] and of the Hamiltonian check by RKF7(8). Harmonic models take the
  // Taylor series instead (order 28, truncation 1e-15 per step: Phi and W to about 1e-14), and of
  // these settings only max_steps applies to them.
  ode::options integration = [] {
    ode::options o;
    // 1e-12 puts W within about 1e-14 relative of the 1e-13 result (rotating frame, T = pi) at 3/4
    // of the right-hand-side evaluations.
    o.rtol = 1e-12;
    o.atol = 1e-13;
    return o;
  }();
  // An eigenvalue of the reduced Gramian below this times the largest counts as zero: the
  // problem has uncontrollable directions (or a free parameter that does not enter).
  double rank_tolerance = 1e-11;
  // With a rank-deficient reduced Gramian, beyond this relative mismatch of the projected
  // equations the target counts as unreachable.
  double reachability_tolerance = 1e-8;
  // The check propagation's terminal miss, relative to that of the uncontrolled motion
  // |d - C Phi x0|, beyond which the solution is reported not_converged (ill-conditioned: the
  // rounding of the Gramian's solve, amplified by its condition number, shows in the miss).
  double residual_tolerance = 1e-7;
  // ... and its floor, relative to the size of the states (max |d|, |C Phi x0|): a target the
  // uncontrolled motion nearly reaches (|d - C Phi x0| at rounding level) is not ill-conditioned.
  double residual_floor = 1e-12;
  // Closed-form models: Gauss-Legendre panels of 20 nodes per unit of tau for W.
  double quadrature_panels_per_unit = 1.0;
  // Propagate the Hamiltonian system to check the solution (and to give x(tau), p(tau)).
  bool verify = true;
};

// Phi(tauf, tau0), W(tauf) and the solution of the terminal and transversality equations.
template <int N>
struct lq_core {
  matrix<N, N> phi = matrix<N, N>::Identity();
  matrix<N, N> gramian = matrix<N, N>::Zero();
  Eigen::VectorXd nu;               // terminal multipliers, p(tauf) = C^T nu
  Eigen::VectorXd q;                // free parameters
  double cost = 0.0;                // J = nu^T G nu / 2
  double condition = 1.0;           // condition number of the reduced Gramian N^T G N
  int rank = 0;                     // its numerical rank
  int reduced_size = 0;             // k - r
  double projected_residual = 0.0;  // relative |N^T (G nu - r0)|, > 0 when unreachable
  solve::status status = solve::status::optimal;
  std::string reason;
  bool integration_ok = true;
};

template <int N, int M>
struct lq_solution {
  solve::summary summary;
  double cost = 0.0;                            // J
  Eigen::VectorXd q;                            // free parameters (e.g. Delta-theta)
  Eigen::VectorXd nu;                           // terminal multipliers
  matrix<N> p_initial = matrix<N>::Zero();      // p(tau0)
  matrix<N> p_final = matrix<N>::Zero();        // p(tauf) = C^T nu
  matrix<N, N> phi = matrix<N, N>::Identity();  // Phi(tauf, tau0)
  matrix<N, N> gramian = matrix<N, N>::Zero();  // W(tauf)
  double gramian_condition = 1.0;               // condition number of the reduced Gramian
  int gramian_rank = 0;                         // its numerical rank (of k - r)
  double terminal_residual = 0.0;               // |C x(tauf) - d - D q| of the propagated solution
  double transversality_residual = 0.0;  // |D^T nu| / |nu| with nu from the propagated p(tauf)
  double cost_residual = 0.0;            // |J_quadrature - J| / max(J, tiny)
  double tau0 = 0.0, tauf = 0.0;

  // The optimal control, state and costate at tau in [tau0, tauf] (clamped); they need
  // lq_options::verify (the propagated Hamiltonian system), else throw std::logic_error.
  [[nodiscard]] matrix<M> control(double tau) const {
    return m_input(tau).transpose() * costate(tau);
  }
  [[nodiscard]] matrix<N> state(double tau) const { return path(tau).template head<N>(); }
  [[nodiscard]] matrix<N> costate(double tau) const { return path(tau).template segment<N>(N); }

  // Internal: set by solve_lq ([x; p; j] of the check propagation at tau, and B(tau)).
  std::function<matrix<2 * N + 1>(double)> m_path;
  std::function<matrix<N, M>(double)> m_input;

 private:
  [[nodiscard]] matrix<2 * N + 1> path(double tau) const {
    if (!m_path) throw std::logic_error("lq_solution: no trajectory (solved with verify = false)");
    return m_path(tau);
  }
};

namespace detail {

// Order of the Taylor series of harmonic models (ode/series.hpp).
constexpr int series_order = 28;

// Taylor coefficients of cos s (even j: (-1)^(j/2) / j!) and sin s (odd j: (-1)^((j-1)/2) / j!).
constexpr std::array<double, series_order + 1> trig_series = [] {
  std::array<double, series_order + 1> t{};
  double f = 1.0;
  for (int j = 0; j <= series_order; ++j) {
    if (j > 0) f /= j;
    t[j] = ((j / 2) % 2 == 0 ? 1.0 : -1.0) * f;
  }
  return t;
}();

// The harmonic coefficients about the expansion point t: A(t + s) = a0 + cos s cr + sin s sr, and
// the convolutions of the series c with those of cos s (even) and sin s (odd), order k.
template <int N, int M>
struct harmonic_expansion {
  explicit harmonic_expansion(const harmonic_coefficients<N, M>& coefficients)
      : h(coefficients), bb(h.b * h.b.transpose()) {}
  harmonic_coefficients<N, M> h;
  matrix<N, N> bb;
  matrix<N, N> cr = matrix<N, N>::Zero(), sr = matrix<N, N>::Zero();

  void start(double t) {
    const double c = std::cos(t), s = std::sin(t);
    cr = c * h.a_cos + s * h.a_sin;
    sr = c * h.a_sin - s * h.a_cos;
  }
  template <int D>
  static void convolve(int k, std::span<const ode::vec<D>> c, ode::vec<D>& even, ode::vec<D>& odd) {
    even = c[k];
    odd.setZero();
    for (int j = 2; j <= k; j += 2) even += trig_series[j] * c[k - j];
    for (int j = 1; j <= k; j += 2) odd += trig_series[j] * c[k - j];
  }
};

// Series recurrence of [Phi; W] (column-major blocks): Phi' = A Phi, W' = A W + W A^T + B B^T.
template <int N, int M>
struct transition_recurrence : harmonic_expansion<N, M> {
  using harmonic_expansion<N, M>::harmonic_expansion;
  static constexpr int dim = 2 * N * N;
  using mat = matrix<N, N>;
  void next(int k, std::span<const ode::vec<dim>> c, ode::vec<dim>& out) const {
    ode::vec<dim> ev, od;
    this->convolve(k, c, ev, od);
    const double inv = 1.0 / (k + 1);
    Eigen::Map<const mat> pk(c[k].data()), wk(c[k].data() + N * N);
    Eigen::Map<const mat> pe(ev.data()), we(ev.data() + N * N);
    Eigen::Map<const mat> po(od.data()), wo(od.data() + N * N);
    Eigen::Map<mat> dp(out.data()), dw(out.data() + N * N);
    dp.noalias() = this->h.a0 * pk;
    dp.noalias() += this->cr * pe;
    dp.noalias() += this->sr * po;
    dp *= inv;
    mat m;
    m.noalias() = this->h.a0 * wk;
    m.noalias() += this->cr * we;
    m.noalias() += this->sr * wo;
    dw = (m + m.transpose()) * inv;
    if (k == 0) dw += this->bb;
  }
};

// Series recurrence of the check's Hamiltonian system [x; p; j]: x' = A x + B B^T p,
// p' = -A^T p, j' = |B^T p|^2 / 2 (the last by the Cauchy product of u = B^T p).
template <int N, int M>
struct hamiltonian_recurrence : harmonic_expansion<N, M> {
  using harmonic_expansion<N, M>::harmonic_expansion;
  static constexpr int dim = 2 * N + 1;
  std::array<matrix<M>, series_order + 1> u{};
  void next(int k, std::span<const ode::vec<dim>> c, ode::vec<dim>& out) {
    ode::vec<dim> ev, od;
    this->convolve(k, c, ev, od);
    const double inv = 1.0 / (k + 1);
    const matrix<N> pk = c[k].template segment<N>(N);
    u[k] = this->h.b.transpose() * pk;
    out.template head<N>() =
        (this->h.a0 * c[k].template head<N>() + this->cr * ev.template head<N>() +
         this->sr * od.template head<N>() + this->bb * pk) *
        inv;
    out.template segment<N>(N) =
        -(this->h.a0.transpose() * pk + this->cr.transpose() * ev.template segment<N>(N) +
          this->sr.transpose() * od.template segment<N>(N)) *
        inv;
    double uu = 0.0;
    for (int i = 0; i <= k; ++i) uu += u[i].dot(u[k - i]);
    out(2 * N) = 0.5 * uu * inv;
  }
};

// Series recurrence of the transition table's [Psi; K] (column-major blocks): Psi' = -Psi A,
// K' = (Psi B) (Psi B)^T (the Cauchy product of g = Psi B).
template <int N, int M>
struct table_recurrence : harmonic_expansion<N, M> {
  using harmonic_expansion<N, M>::harmonic_expansion;
  static constexpr int dim = 2 * N * N;
  using mat = matrix<N, N>;
  std::array<matrix<N, M>, series_order + 1> g{};
  void next(int k, std::span<const ode::vec<dim>> c, ode::vec<dim>& out) {
    ode::vec<dim> ev, od;
    this->convolve(k, c, ev, od);
    const double inv = 1.0 / (k + 1);
    Eigen::Map<const mat> psi(c[k].data()), pe(ev.data()), po(od.data());
    Eigen::Map<mat> dpsi(out.data()), dk(out.data() + N * N);
    g[k].noalias() = psi * this->h.b;
    dpsi.noalias() = -psi * this->h.a0;
    dpsi.noalias() -= pe * this->cr;
    dpsi.noalias() -= po * this->sr;
    dpsi *= inv;
    dk.setZero();
    for (int i = 0; i <= k; ++i) dk.noalias() += g[i] * g[k - i].transpose();
    dk *= inv;
  }
};

// Phi(tauf, tau0) and W(tauf) by integrating the matrix equations.
template <linear_model Model>
bool integrate_transition(const Model& model, double tau0, double tauf, const ode::options& opt,
                          matrix<Model::state_dim, Model::state_dim>& phi,
                          matrix<Model::state_dim, Model::state_dim>& w) {
  constexpr int n = Model::state_dim;
  constexpr int dim = 2 * n * n;
  matrix<dim> y0 = matrix<dim>::Zero();
  Eigen::Map<matrix<n, n>>(y0.data()).setIdentity();
  ode::outcome<dim> out;
  if constexpr (harmonic_model<Model>) {
    transition_recurrence<n, Model::control_dim> rec(model.harmonics());
    out = ode::integrate_series<series_order>(rec, tau0, y0, tauf, {.max_steps = opt.max_steps});
  } else {
    auto rhs = [&model](double t, const matrix<dim>& y, matrix<dim>& dy) {
      const matrix<n, n> a = model.a(t);
      const matrix<n, Model::control_dim> b = model.b(t);
      Eigen::Map<const matrix<n, n>> p(y.data()), g(y.data() + n * n);
      Eigen::Map<matrix<n, n>> dp(dy.data()), dg(dy.data() + n * n);
      dp.noalias() = a * p;
      const matrix<n, n> ag = a * g;
      dg = ag + ag.transpose();
      dg.noalias() += b * b.transpose();
    };
    out = ode::integrate<dim>(rhs, tau0, y0, tauf, opt);
  }
  phi = Eigen::Map<const matrix<n, n>>(out.x.data());
  const matrix<n, n> g = Eigen::Map<const matrix<n, n>>(out.x.data() + n * n);
  w = 0.5 * (g + g.transpose());
  return out.status == ode::status::completed;
}

// Phi(tauf, tau0) and W(tauf) of a periodic model for T = tauf - tau0 = k P + r (P the period,
// k >= 1, 0 <= r < P): (Phi_r, W_r) over [tau0, tau0 + r] and (Phi_s, W_s) over [tau0 + r, tau0 + P]
// by integration, the period's M = Phi_s Phi_r and W_1 = Phi_s W_r Phi_s^T + W_s, then, because
// Phi(t + P, s + P) = Phi(t, s),
//     Phi = Phi_r M^k,   W = Phi_r W_k Phi_r^T + W_r,   W_j = M W_{j-1} M^T + W_1, W_0 = 0
// (the Gramian of j whole periods from tau0). Falls back to one integration when T <= P.
template <periodic_model Model>
bool integrate_periodic(const Model& model, double tau0, double tauf, const ode::options& opt,
                        matrix<Model::state_dim, Model::state_dim>& phi,
                        matrix<Model::state_dim, Model::state_dim>& w) {
  constexpr int n = Model::state_dim;
  using mat = matrix<n, n>;
  const double P = model.period();
  const double T = tauf - tau0;
  if (!(P > 0.0) || !(T > P)) return integrate_transition(model, tau0, tauf, opt, phi, w);
  const int k = static_cast<int>(std::floor(T / P));
  const double r = T - k * P;
  mat phi_r = mat::Identity(), w_r = mat::Zero(), phi_s, w_s;
  bool ok = true;
  if (r > 0.0) ok = integrate_transition(model, tau0, tau0 + r, opt, phi_r, w_r);
  ok = integrate_transition(model, tau0 + r, tau0 + P, opt, phi_s, w_s) && ok;
  const mat m = phi_s * phi_r;
  const mat w1 = phi_s * w_r * phi_s.transpose() + w_s;
  mat mk = mat::Identity(), wk = mat::Zero();
  for (int j = 0; j < k; ++j) {
    wk = m * wk * m.transpose() + w1;
    mk = m * mk;
  }
  phi = phi_r * mk;
  const mat g = phi_r * wk * phi_r.transpose() + w_r;
  w = 0.5 * (g + g.transpose());
  return ok;
}

// Composite 20-point Gauss-Legendre over [a, b] in `panels` equal panels: add(s, weight) for
// every node.
template <class Add>
void gauss_legendre_panels(double a, double b, int panels, Add&& add) {
  using rule = boost::math::quadrature::gauss<double, 20>;
  const double h = (b - a) / panels;
  const auto& x = rule::abscissa();
  const auto& wt = rule::weights();
  for (int k = 0; k < panels; ++k) {
    const double mid = a + (k + 0.5) * h;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double weight = 0.5 * h * wt[i];
      if (x[i] == 0.0) {
        add(mid, weight);
      } else {
        add(mid + 0.5 * h * x[i], weight);
        add(mid - 0.5 * h * x[i], weight);
      }
    }
  }
}

// W(tauf) = int Phi(tauf, s) B B^T Phi(tauf, s)^T ds by composite 20-point Gauss-Legendre.
template <closed_form_transition Model>
void quadrature_gramian(const Model& model, double tau0, double tauf, double panels_per_unit,
                        matrix<Model::state_dim, Model::state_dim>& w) {
  constexpr int n = Model::state_dim;
  const int panels = std::max(1, static_cast<int>(std::ceil((tauf - tau0) * panels_per_unit)));
  w.setZero();
  gauss_legendre_panels(tau0, tauf, panels, [&](double s, double weight) {
    const matrix<n, Model::control_dim> g = model.transition(tauf, s) * model.b(s);
    w.noalias() += weight * g * g.transpose();
  });
  w = 0.5 * (w + w.transpose());
}

// Terminal and transversality equations by the null-space method, given Phi and W.
template <int N>
void solve_terminal(const lq_problem<N>& pb, const lq_options& opt, lq_core<N>& core) {
  const Eigen::Index k = pb.c.rows();
  const Eigen::Index r = pb.dq.cols();
  const Eigen::VectorXd r0 = pb.d - pb.c * (core.phi * pb.x0);
  const Eigen::MatrixXd g = pb.c * core.gramian * pb.c.transpose();
  Eigen::MatrixXd null_basis = Eigen::MatrixXd::Identity(k, k);
  Eigen::MatrixXd q1, rr;
  if (r > 0) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(pb.dq);
    const Eigen::MatrixXd qfull = qr.householderQ() * Eigen::MatrixXd::Identity(k, k);
    null_basis = qfull.rightCols(k - r);
    q1 = qfull.leftCols(r);
    rr = qr.matrixQR().topLeftCorner(r, r).template triangularView<Eigen::Upper>();
  }
  core.reduced_size = static_cast<int>(k - r);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(k - r);
  core.rank = 0;
  core.condition = 1.0;
  if (k - r > 0) {
    const Eigen::MatrixXd gr = null_basis.transpose() * g * null_basis;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gr);
    const Eigen::VectorXd ev = es.eigenvalues();
    const double top = ev.cwiseAbs().maxCoeff();
    const double floor = opt.rank_tolerance * top;
    const Eigen::VectorXd rhs = es.eigenvectors().transpose() * (null_basis.transpose() * r0);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(k - r);
    for (Eigen::Index i = 0; i < k - r; ++i)
      if (top > 0.0 && ev(i) > floor) {
        z(i) = rhs(i) / ev(i);
        ++core.rank;
      }
    y = es.eigenvectors() * z;
    const double low = ev.minCoeff();
    core.condition = low > 0.0 ? top / low : std::numeric_limits<double>::infinity();
    const Eigen::VectorXd miss = gr * y - null_basis.transpose() * r0;
    const double scale = std::max(r0.norm(), std::numeric_limits<double>::min());
    core.projected_residual = miss.norm() / scale;
  }
  core.nu = null_basis * y;
  core.q = Eigen::VectorXd::Zero(r);
  if (r > 0) {
    // D must have full column rank for q to be determined.
    const double dmax = rr.diagonal().cwiseAbs().maxCoeff();
    const double dmin = rr.diagonal().cwiseAbs().minCoeff();
    if (!(dmin > 1e-12 * dmax)) {
      core.status = solve::status::infeasible;
      core.reason = "the free parameters are not determined: their coefficients dq have rank < " +
                    std::to_string(r);
      core.cost = std::numeric_limits<double>::infinity();
      return;
    }
    core.q = rr.template triangularView<Eigen::Upper>().solve(q1.transpose() * (g * core.nu - r0));
  }
  core.cost = 0.5 * core.nu.dot(g * core.nu);
  // Only a rank-deficient Gramian can leave the target out of reach; at full rank the projected
  // miss is rounding amplified by the condition number and is reported, not judged.
  if (core.rank < k - r && core.projected_residual > opt.reachability_tolerance) {
    core.status = solve::status::infeasible;
    core.reason = "the target is not reachable: the reduced controllability Gramian has rank " +
                  std::to_string(core.rank) + " of " + std::to_string(k - r) +
                  " and the terminal conditions leave its range (relative miss " +
                  format_number(core.projected_residual) + ")";
    core.cost = std::numeric_limits<double>::infinity();
  } else if (core.rank < k - r) {
    core.status = solve::status::optimal;
    core.reason = "minimum-norm solution: the reduced controllability Gramian has rank " +
                  std::to_string(core.rank) + " of " + std::to_string(k - r) +
                  " (uncontrollable directions) but the target lies in its range";
  } else {
    core.status = solve::status::optimal;
    core.reason = "exact linear-quadratic solution from the transition matrix and the Gramian";
  }
}

// The terminal solution once core.phi and core.gramian are set, or the error status.
template <int N>
void solve_from_transition(const lq_problem<N>& pb, const lq_options& opt, const char* failure,
                           lq_core<N>& core) {
  if (!core.integration_ok || !core.phi.allFinite() || !core.gramian.allFinite()) {
    core.status = solve::status::error;
    core.reason = failure;
    core.cost = std::numeric_limits<double>::infinity();
    return;
  }
  solve_terminal(pb, opt, core);
}

}  // namespace detail

// Phi and W of every window [tau0, tauf] inside a span [tau_a, tau_b], from one integration
// (Taylor series for a harmonic model) of
//     Psi = Phi(tau_a, tau):  Psi' = -Psi A, Psi(tau_a) = I;   K' = Psi B B^T Psi^T, K(tau_a) = 0,
// as Phi(tauf, tau0) = Psi(tauf)^{-1} Psi(tau0), W = Psi(tauf)^{-1} (K(tauf) - K(tau0))
// Psi(tauf)^{-T}, evaluated on the dense output: for searches over tau0 (the optimal departure),
// where it replaces an integration per trial by two dense evaluations. The difference K(tauf) -
// K(tau0) costs digits when the window is short against the span (K grows like tau^3 for Hill's
// equations): J to about 1e-9 relative for T = 0.5 in a span of 6 pi, against 1e-13 direct.
template <linear_model Model>
class transition_table {
 public:
  static constexpr int n = Model::state_dim;
  static constexpr int dim = 2 * n * n;

  transition_table(const Model& model, double tau_a, double tau_b, const ode::options& opt) {
    require_finite("transition_table", "tau_a", tau_a);
    require_finite("transition_table", "tau_b", tau_b);
    if (!(tau_b > tau_a))
      throw_input_error("transition_table", "tau_b", "> tau_a = " + format_number(tau_a), tau_b);
    matrix<dim> y0 = matrix<dim>::Zero();
    Eigen::Map<matrix<n, n>>(y0.data()).setIdentity();
    ode::outcome<dim> out;
    if constexpr (harmonic_model<Model>) {
      detail::table_recurrence<n, Model::control_dim> rec(model.harmonics());
      out = ode::integrate_series<detail::series_order>(rec, tau_a, y0, tau_b,
                                                        {.max_steps = opt.max_steps}, &m_traj);
    } else {
      auto rhs = [model](double t, const matrix<dim>& y, matrix<dim>& dy) {
        const matrix<n, n> a = model.a(t);
        const matrix<n, Model::control_dim> b = model.b(t);
        Eigen::Map<const matrix<n, n>> psi(y.data());
        Eigen::Map<matrix<n, n>> dpsi(dy.data()), dk(dy.data() + n * n);
        dpsi.noalias() = -psi * a;
        const matrix<n, Model::control_dim> g = psi * b;
        dk.noalias() = g * g.transpose();
      };
      out = ode::integrate<dim>(rhs, tau_a, y0, tau_b, opt, {}, &m_traj);
    }
    m_ok = out.status == ode::status::completed && out.x.allFinite();
  }
  [[nodiscard]] bool ok() const { return m_ok; }
  [[nodiscard]] double tau_a() const { return m_traj.t_begin(); }
  [[nodiscard]] double tau_b() const { return m_traj.t_end(); }

  // Phi(tauf, tau0) and W(tauf) for tau_a <= tau0 < tauf <= tau_b (throws input_error outside).
  void window(double tau0, double tauf, matrix<n, n>& phi, matrix<n, n>& w) const {
    const double slack = 1e-12 * std::max(1.0, std::abs(tau_b()));
    if (tau0 < tau_a() - slack || tauf > tau_b() + slack)
      throw_input_error("transition_table", "window",
                        "inside [" + format_number(tau_a()) + ", " + format_number(tau_b()) + "]",
                        "[" + format_number(tau0) + ", " + format_number(tauf) + "]");
    const matrix<dim> y0 = m_traj.state(tau0), y1 = m_traj.state(tauf);
    const Eigen::PartialPivLU<matrix<n, n>> lu(Eigen::Map<const matrix<n, n>>(y1.data()));
    phi = lu.solve(Eigen::Map<const matrix<n, n>>(y0.data()));
    const matrix<n, n> dk = Eigen::Map<const matrix<n, n>>(y1.data() + n * n) -
                            Eigen::Map<const matrix<n, n>>(y0.data() + n * n);
    const matrix<n, n> left = lu.solve(dk);                // Psi(tauf)^{-1} dK
    const matrix<n, n> full = lu.solve(left.transpose());  // Psi^{-1} (Psi^{-1} dK)^T = W^T
    w = 0.5 * (full + full.transpose());
  }

 private:
  // Harmonic models: Taylor series with polynomial dense output; others: RKF7(8).
  std::conditional_t<harmonic_model<Model>, ode::series_trajectory<dim, detail::series_order>,
                     ode::dense_trajectory<dim>>
      m_traj;
  bool m_ok = false;
};

// The terminal solution for a window of a transition table (no check propagation).
template <linear_model Model>
lq_core<Model::state_dim> solve_lq_core(const transition_table<Model>& table,
                                        const lq_problem<Model::state_dim>& pb,
                                        const lq_options& opt = {}) {
  pb.validate();
  lq_core<Model::state_dim> core;
  core.integration_ok = table.ok();
  if (core.integration_ok) table.window(pb.tau0, pb.tau0 + pb.T, core.phi, core.gramian);
  detail::solve_from_transition(pb, opt, "the integration of the transition table failed", core);
  return core;
}

// Phi, W and the terminal solution without the check propagation: the cost J and q only, for
// searches over tau0 or T.
template <linear_model Model>
lq_core<Model::state_dim> solve_lq_core(const Model& model, const lq_problem<Model::state_dim>& pb,
                                        const lq_options& opt = {}) {
  pb.validate();
  lq_core<Model::state_dim> core;
  const double tauf = pb.tau0 + pb.T;
  if constexpr (closed_form_transition<Model>) {
    core.phi = model.transition(tauf, pb.tau0);
    detail::quadrature_gramian(model, pb.tau0, tauf, opt.quadrature_panels_per_unit, core.gramian);
  } else {
    if constexpr (periodic_model<Model>)
      core.integration_ok =
          detail::integrate_periodic(model, pb.tau0, tauf, opt.integration, core.phi, core.gramian);
    else
      core.integration_ok =
          detail::integrate_transition(model, pb.tau0, tauf, opt.integration, core.phi, core.gramian);
  }
  detail::solve_from_transition(
      pb, opt, "the integration of the transition matrix and the Gramian failed", core);
  return core;
}

// The exact minimum-energy solution with its quality report.
template <linear_model Model>
lq_solution<Model::state_dim, Model::control_dim> solve_lq(const Model& model,
                                                           const lq_problem<Model::state_dim>& pb,
                                                           const lq_options& opt = {}) {
  constexpr int n = Model::state_dim;
  constexpr int m = Model::control_dim;
  const auto start = std::chrono::steady_clock::now();
  const lq_core<n> core = solve_lq_core(model, pb, opt);
  lq_solution<n, m> sol;
  sol.tau0 = pb.tau0;
  sol.tauf = pb.tau0 + pb.T;
  sol.cost = core.cost;
  sol.q = core.q;
  sol.nu = core.nu;
  sol.phi = core.phi;
  sol.gramian = core.gramian;
  sol.gramian_condition = core.condition;
  sol.gramian_rank = core.rank;
  sol.summary.status = core.status;
  sol.summary.reason = core.reason;
  sol.m_input = [model](double tau) { return matrix<n, m>(model.b(tau)); };
  auto finish = [&] {
    sol.summary.residual_norm = std::hypot(sol.terminal_residual, sol.transversality_residual);
    sol.summary.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return sol;
  };
  if (core.status != solve::status::optimal) return finish();
  sol.p_final = pb.c.transpose() * core.nu;
  sol.p_initial = core.phi.transpose() * sol.p_final;
  if (!opt.verify) return finish();

  // Independent propagation of the Hamiltonian system [x; p; j]. The trajectory outlives the
  // caller's model (often a temporary) for control(tau), state(tau): a series trajectory holds its
  // Taylor coefficients, an RKF7(8) one a right-hand side that captures the model by value.
  constexpr int dim = 2 * n + 1;
  matrix<dim> z0;
  z0 << pb.x0, sol.p_initial, 0.0;
  ode::outcome<dim> out;
  if constexpr (harmonic_model<Model>) {
    detail::hamiltonian_recurrence<n, m> rec(model.harmonics());
    auto traj = std::make_shared<ode::series_trajectory<dim, detail::series_order>>();
    out = ode::integrate_series<detail::series_order>(
        rec, pb.tau0, z0, sol.tauf, {.max_steps = opt.integration.max_steps}, traj.get());
    sol.m_path = [traj](double tau) { return traj->state(tau); };
  } else {
    auto rhs = [model](double t, const matrix<dim>& z, matrix<dim>& dz) {
      const matrix<n, n> a = model.a(t);
      const matrix<n, m> b = model.b(t);
      const matrix<n> x = z.template head<n>();
      const matrix<n> p = z.template segment<n>(n);
      const matrix<m> u = b.transpose() * p;
      dz.template head<n>() = a * x + b * u;
      dz.template segment<n>(n) = -a.transpose() * p;
      dz(2 * n) = 0.5 * u.squaredNorm();
    };
    auto traj = std::make_shared<ode::dense_trajectory<dim>>();
    out = ode::integrate<dim>(rhs, pb.tau0, z0, sol.tauf, opt.integration, {}, traj.get());
    sol.m_path = [traj](double tau) { return traj->state(tau); };
  }
  if (out.status != ode::status::completed) {
    sol.summary.status = solve::status::error;
    sol.summary.reason = std::string("the check propagation failed: ") + ode::to_string(out.status);
    return finish();
  }
  const matrix<n> xf = out.x.template head<n>();
  const matrix<n> pf = out.x.template segment<n>(n);
  const Eigen::VectorXd miss = pb.c * xf - pb.d - pb.dq * core.q;
  sol.terminal_residual = miss.norm();
  if (pb.dq.cols() > 0) {
    // nu from the propagated p(tauf) = C^T nu (least squares), then D^T nu (eq. 3.43).
    const Eigen::VectorXd nu_hat = pb.c.transpose().colPivHouseholderQr().solve(pf);
    const double scale = std::max(nu_hat.norm(), std::numeric_limits<double>::min());
    sol.transversality_residual = (pb.dq.transpose() * nu_hat).norm() / scale;
  }
  const double jq = out.x(2 * n);
  sol.cost_residual = std::abs(jq - core.cost) / std::max(core.cost, 1e-300);
  const Eigen::VectorXd free_end = pb.c * (core.phi * pb.x0);
  const double miss_scale = (pb.d - free_end).norm();
  const double allowed =
      opt.residual_tolerance * miss_scale + opt.residual_floor * std::max(pb.d.norm(), free_end.norm());
  if (sol.terminal_residual > allowed) {
    sol.summary.status = solve::status::not_converged;
    sol.summary.reason = "ill-conditioned: the reduced Gramian has condition number " +
                         format_number(core.condition) + " and the propagated solution misses " +
                         "the target by " + format_number(sol.terminal_residual) + " (relative " +
                         format_number(sol.terminal_residual / miss_scale) + ")";
  }
  return finish();
}

}  // namespace primer::transfer
