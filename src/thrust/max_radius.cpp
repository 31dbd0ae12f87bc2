#include "primer/thrust/max_radius.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/continuation.hpp"
#include "primer/solve/dense_check.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::thrust {

void max_radius_problem::validate() const {
  engine.validate();
  require_finite("limited_thrust", "tf", tf);
  if (!(tf > 0.0)) throw_input_error("limited_thrust", "tf", "> 0", tf);
  require_finite("limited_thrust", "r0", r0);
  if (!(r0 > 0.0)) throw_input_error("limited_thrust", "r0", "> 0", r0);
}

// The full-thrust flow by hand (declared in max_radius.hpp). Polar, eqs. (3.7)-(3.8) in engine
// form: with q = |(p_u_r, p_u_theta)| the primer direction is (s_1, s_2) = (p_u_r, p_u_theta) / q
// (mu > 0 cancels), p . G u = a mu q and
//   r' = u_r, theta' = u_theta / r, u_r' = u_theta^2 / r - 1 / r^2 + a mu s_1,
//   u_theta' = -u_r u_theta / r + a mu s_2, mu' = a mu^2 / c,
//   p_r' = -(-p_theta u_theta + p_u_r (2 / r - u_theta^2) + p_u_theta u_r u_theta) / r^2,
//   p_theta' = 0, p_u_r' = -p_r + p_u_theta u_theta / r - w,
//   p_u_theta' = -(p_theta + 2 p_u_r u_theta - p_u_theta u_r) / r, p_mu' = -a q - 2 a p_mu mu / c
// (polar_model::adjoint_drift with u = a s, plus dL0/dx = -w e_u_r). (h, u, v), eq. (5.7) and
// max_radius_huv_model::adjoint_drift, the primer direction (p_u, p_v) / q (mu h > 0 cancels):
//   h' = -u h, theta' = v, u' = v^2 - u^2 - h^3 + a mu h s_1, v' = -2 u v + a mu h s_2,
//   mu' = a mu^2 / c, p_h' = p_h u + 3 p_u h^2 - a mu q + w u / h^2, p_theta' = 0,
//   p_u' = p_h h + 2 p_u u + 2 p_v v - w / h, p_v' = -p_theta - 2 p_u v + 2 p_v u,
//   p_mu' = -a h q - 2 a p_mu mu / c.
// The Jacobians are the derivatives of these lines, with ds_1/dp_1 = s_2^2 / q,
// ds_1/dp_2 = ds_2/dp_1 = -s_1 s_2 / q, ds_2/dp_2 = s_1^2 / q and dq/dp_i = s_i.
namespace {

// z' and, when Z is given, dZ = (dz'/dz) Z, row by row over the Jacobian's nonzero entries (the
// Jacobian itself is this with Z = I).
template <formulation F, int C>
inline void flow(const rocket& engine, double w, const vec10& z, vec10& dz,
                 const Eigen::Matrix<double, 10, C>* Z, Eigen::Matrix<double, 10, C>* dZ) {
  const double a = engine.a, c = engine.c;
  constexpr int P = 5;  // offset of the costate in z
  auto R = [Z](int i) { return Z->row(i); };
  if constexpr (F == formulation::polar) {
    using namespace polar;
    const double rr = z(r), ur = z(u_r), ut = z(u_theta), m = z(mu);
    const double pr = z(P + r), pth = z(P + theta), pu = z(P + u_r), pv = z(P + u_theta),
                 pm = z(P + mu);
    const double q = std::sqrt(pu * pu + pv * pv), s1 = pu / q, s2 = pv / q;
    const double ir = 1.0 / rr, ir2 = ir * ir;
    const double B = -pth * ut + pu * (2.0 * ir - ut * ut) + pv * ur * ut;
    const double Cc = pth + 2.0 * pu * ut - pv * ur;
    dz(r) = ur;
    dz(theta) = ut * ir;
    dz(u_r) = ut * ut * ir - ir2 + a * m * s1;
    dz(u_theta) = -ur * ut * ir + a * m * s2;
    dz(mu) = a * m * m / c;
    dz(P + r) = -ir2 * B;
    dz(P + theta) = 0.0;
    dz(P + u_r) = -pr + pv * ut * ir - w;
    dz(P + u_theta) = -ir * Cc;
    dz(P + mu) = -a * q - 2.0 * a * pm * m / c;
    if (!Z) return;
    const double d11 = s2 * s2 / q, d12 = -s1 * s2 / q, d22 = s1 * s1 / q;
    auto& D = *dZ;
    D.row(r) = R(u_r);
    D.row(theta) = -ut * ir2 * R(r) + ir * R(u_theta);
    D.row(u_r) = (2.0 * ir2 * ir - ut * ut * ir2) * R(r) + 2.0 * ut * ir * R(u_theta) +
                 a * s1 * R(mu) + a * m * d11 * R(P + u_r) + a * m * d12 * R(P + u_theta);
    D.row(u_theta) = ur * ut * ir2 * R(r) - ut * ir * R(u_r) - ur * ir * R(u_theta) +
                     a * s2 * R(mu) + a * m * d12 * R(P + u_r) + a * m * d22 * R(P + u_theta);
    D.row(mu) = 2.0 * a * m / c * R(mu);
    D.row(P + r) = (2.0 * ir2 * ir * B + 2.0 * pu * ir2 * ir2) * R(r) - ir2 * pv * ut * R(u_r) +
                   ir2 * (pth + 2.0 * pu * ut - pv * ur) * R(u_theta) + ir2 * ut * R(P + theta) -
                   ir2 * (2.0 * ir - ut * ut) * R(P + u_r) - ir2 * ur * ut * R(P + u_theta);
    D.row(P + theta).setZero();
    D.row(P + u_r) = -pv * ut * ir2 * R(r) + pv * ir * R(u_theta) - R(P + r) + ut * ir * R(P + u_theta);
    D.row(P + u_theta) = ir2 * Cc * R(r) + ir * pv * R(u_r) - 2.0 * pu * ir * R(u_theta) -
                         ir * R(P + theta) - 2.0 * ut * ir * R(P + u_r) + ur * ir * R(P + u_theta);
    D.row(P + mu) = -2.0 * a * pm / c * R(mu) - a * s1 * R(P + u_r) - a * s2 * R(P + u_theta) -
                    2.0 * a * m / c * R(P + mu);
  } else {
    using namespace huv;
    const double hh = z(h), uu = z(u), vv = z(v), m = z(mu);
    const double ph = z(P + h), pth = z(P + theta), pu = z(P + u), pv = z(P + v), pm = z(P + mu);
    const double q = std::sqrt(pu * pu + pv * pv), s1 = pu / q, s2 = pv / q;
    const double ih = 1.0 / hh, ih2 = ih * ih;
    dz(h) = -uu * hh;
    dz(theta) = vv;
    dz(u) = vv * vv - uu * uu - hh * hh * hh + a * m * hh * s1;
    dz(v) = -2.0 * uu * vv + a * m * hh * s2;
    dz(mu) = a * m * m / c;
    dz(P + h) = ph * uu + 3.0 * pu * hh * hh - a * m * q + w * uu * ih2;
    dz(P + theta) = 0.0;
    dz(P + u) = ph * hh + 2.0 * pu * uu + 2.0 * pv * vv - w * ih;
    dz(P + v) = -pth - 2.0 * pu * vv + 2.0 * pv * uu;
    dz(P + mu) = -a * hh * q - 2.0 * a * pm * m / c;
    if (!Z) return;
    const double d11 = s2 * s2 / q, d12 = -s1 * s2 / q, d22 = s1 * s1 / q;
    auto& D = *dZ;
    D.row(h) = -uu * R(h) - hh * R(u);
    D.row(theta) = R(v);
    D.row(u) = (a * m * s1 - 3.0 * hh * hh) * R(h) - 2.0 * uu * R(u) + 2.0 * vv * R(v) +
               a * hh * s1 * R(mu) + a * m * hh * d11 * R(P + u) + a * m * hh * d12 * R(P + v);
    D.row(v) = a * m * s2 * R(h) - 2.0 * vv * R(u) - 2.0 * uu * R(v) + a * hh * s2 * R(mu) +
               a * m * hh * d12 * R(P + u) + a * m * hh * d22 * R(P + v);
    D.row(mu) = 2.0 * a * m / c * R(mu);
    D.row(P + h) = (6.0 * pu * hh - 2.0 * w * uu * ih2 * ih) * R(h) + (ph + w * ih2) * R(u) -
                   a * q * R(mu) + uu * R(P + h) + (3.0 * hh * hh - a * m * s1) * R(P + u) -
                   a * m * s2 * R(P + v);
    D.row(P + theta).setZero();
    D.row(P + u) = (ph + w * ih2) * R(h) + 2.0 * pu * R(u) + 2.0 * pv * R(v) + hh * R(P + h) +
                   2.0 * uu * R(P + u) + 2.0 * vv * R(P + v);
    D.row(P + v) = 2.0 * pv * R(u) - 2.0 * pu * R(v) - R(P + theta) - 2.0 * vv * R(P + u) +
                   2.0 * uu * R(P + v);
    D.row(P + mu) = -a * q * R(h) - 2.0 * a * pm / c * R(mu) - a * hh * s1 * R(P + u) -
                    a * hh * s2 * R(P + v) - 2.0 * a * m / c * R(P + mu);
  }
}

}  // namespace

void full_thrust_flow(formulation f, const rocket& engine, double w, const vec10& z, vec10& dz,
                      Eigen::Matrix<double, 10, 10>* jac) {
  const Eigen::Matrix<double, 10, 10> I = Eigen::Matrix<double, 10, 10>::Identity();
  const Eigen::Matrix<double, 10, 10>* Z = jac ? &I : nullptr;
  if (f == formulation::polar)
    flow<formulation::polar, 10>(engine, w, z, dz, Z, jac);
  else
    flow<formulation::huv, 10>(engine, w, z, dz, Z, jac);
}

// Automatic start by a cost homotopy on the throttle law, l2 = eps: the magnitude is
// sat(sigma / eps, 0, a) (pmp/control_law.hpp). For large eps the thrust is small, the arc stays
// near the departure circle and the shooting equations are nearly linear; the first costate guess
// is the adjoint of the running cost alone (nu = 0, p(t_f) = 0, integrated backwards along the
// uncontrolled circle); eps = 10 (100, 1000 if needed) converges from it in a few iterations. The
// bang-bang law (eps = 0) is shot straight from there; if that fails, eps falls geometrically to
// eps_min by continuation and the bang-bang law is shot from the end of the path. The extremals of
// every member are those of max r(t_f) - (eps/2) int |u|^2.
namespace {

// What differs between the formulations: the model, the terminal function, the departure state.
struct polar_case {
  using model = max_radius_model;
  using terminal = circular_arrival;
  static constexpr thrust::formulation kind = formulation::polar;
  static vec5 departure(double r0) { return {r0, 0.0, 0.0, 1.0 / std::sqrt(r0), 1.0}; }
};
struct huv_case {
  using model = max_radius_huv_model;
  using terminal = circular_arrival_huv;
  static constexpr thrust::formulation kind = formulation::huv;
  static vec5 departure(double r0) {
    return {1.0 / r0, 0.0, 0.0, std::pow(r0, -1.5), 1.0};
  }  // (4.1)
};

using vec7 = Eigen::Matrix<double, 7, 1>;
using mat7 = Eigen::Matrix<double, 7, 7>;

// psi, psi_x and the Hessian in x of nu . psi at the final state, by nested forward AD of the
// terminal function (as solve::shooting does).
struct terminal_parts {
  Eigen::Vector2d psi;
  Eigen::Matrix<double, 2, 5> psi_x;
  Eigen::Matrix<double, 5, 5> w_xx;
};
template <class Terminal>
terminal_parts terminal_at(const vec5& x, const Eigen::Vector2d& nu) {
  using a1 = Eigen::AutoDiffScalar<vec5>;
  using a2 = Eigen::AutoDiffScalar<Eigen::Matrix<a1, 5, 1>>;
  Eigen::Matrix<a2, 5, 1> x2;
  for (int k = 0; k < 5; ++k) {
    x2(k).value() = a1(x(k), 5, k);
    for (int j = 0; j < 5; ++j) x2(k).derivatives()(j) = a1(j == k ? 1.0 : 0.0);
  }
  a2 t2;
  t2.value() = a1(0.0);
  t2.derivatives().setZero();
  const Eigen::Matrix<a2, 2, 1> psi2 = Terminal{}(t2, x2, Eigen::Matrix<a2, 0, 1>());
  terminal_parts d;
  d.w_xx.setZero();
  for (int k = 0; k < 2; ++k) {
    d.psi(k) = psi2(k).value().value();
    for (int j = 0; j < 5; ++j) {
      d.psi_x(k, j) = psi2(k).derivatives()(j).value();
      d.w_xx.row(j) += nu(k) * psi2(k).derivatives()(j).derivatives().transpose();
    }
  }
  return d;
}

// The shooting residual F = [psi; p(t_f) - psi_x^T nu] at the final z (unknowns y = [p(0); nu]),
// and, from the columns dz(t_f)/dp(0), its Jacobian.
template <class Terminal>
vec7 shooting_residual(const vec10& zf, const vec7& y, const Eigen::Matrix<double, 10, 5>* Zp,
                       mat7* J) {
  const Eigen::Vector2d nu = y.tail<2>();
  const terminal_parts d = terminal_at<Terminal>(zf.head<5>(), nu);
  vec7 F;
  F.head<2>() = d.psi;
  F.tail<5>() = zf.tail<5>() - d.psi_x.transpose() * nu;
  if (J) {
    const Eigen::Matrix<double, 5, 5> Xp = Zp->topRows<5>(), Pp = Zp->bottomRows<5>();
    J->setZero();
    J->topLeftCorner<2, 5>() = d.psi_x * Xp;
    J->bottomLeftCorner<5, 5>() = Pp - d.w_xx * Xp;
    J->bottomRightCorner<5, 2>() = -d.psi_x.transpose();
  }
  return F;
}

// The fast path: on data where the thrust stays on throughout (Bryson and Ho's), the bang-bang law
// is the full-thrust law, whose flow and Jacobian full_thrust_flow() writes out. Damped Newton on
// that flow (with the five columns dz/dp(0) of the transition matrix, not all ten; rtol 1e-5 far
// from the root, 1e-8 at the end) from the costate guess, without looking at Hbar_1 (its root is
// the extremal of "always on, steered along the primer vector", a candidate); then chord
// iterations at 1e-14 whose last propagation is the solution's evidence, with an event on Hbar_1
// falling through zero. A coast met there (the full-thrust law is not the maximiser), or a Newton
// stage that does not converge, hands over to the general path.
struct fast_result {
  bool ok = false;
  vec7 y;
  double residual = 0.0;
  ode::dense_trajectory<10> trajectory;
  vec10 zf;
  int iterations = 0, evaluations = 0;
  std::string stage;
};

template <class Case>
fast_result fast_path(const max_radius_problem& problem, const vec5& x0, const vec5& p0,
                      double weight) {
  using terminal = typename Case::terminal;
  constexpr formulation kind = Case::kind;
  const rocket eng = problem.engine;
  const double tf = problem.tf;
  fast_result res;
  auto h1 = [c = eng.c](const vec10& z) {
    const vec5 x = z.head<5>(), p = z.tail<5>();
    return kind == formulation::polar ? polar_h1_max(x, p, c) : huv_h1_max(x, p, c);
  };
  constexpr int M = 60;  // z and the five columns dz/dp(0)
  auto rhs_stm = [&](double, const ode::vec<M>& yv, ode::vec<M>& dy) {
    const vec10 z = yv.head<10>();
    const Eigen::Matrix<double, 10, 5> Z = Eigen::Map<const Eigen::Matrix<double, 10, 5>>(yv.data() + 10);
    vec10 dz;
    Eigen::Matrix<double, 10, 5> dZ;
    flow<kind, 5>(eng, weight, z, dz, &Z, &dZ);
    dy.head<10>() = dz;
    Eigen::Map<Eigen::Matrix<double, 10, 5>>(dy.data() + 10) = dZ;
  };
  auto rhs = [eng, weight](double, const vec10& z, vec10& dz) {
    flow<kind, 1>(eng, weight, z, dz, nullptr, nullptr);
  };
  // F, and J when asked (then with the transition-matrix columns), at y by one propagation at
  // rtol tol; false when it fails.
  auto eval = [&](const vec7& y, double tol, vec7& F, mat7* J) {
    ode::options o;
    o.rtol = o.atol = tol;
    o.initial_step = tf / 16;  // the start rule's first step is short and its growth gets rejected
    ++res.evaluations;
    if (!J) {
      vec10 z0;
      z0 << x0, y.head<5>();
      const auto out = ode::integrate<10>(rhs, 0.0, z0, tf, o);
      if (out.status != ode::status::completed) return false;
      F = shooting_residual<terminal>(out.x, y, nullptr, nullptr);
      return F.allFinite();
    }
    ode::vec<M> y0 = ode::vec<M>::Zero();
    y0.head<5>() = x0;
    y0.segment<5>(5) = y.head<5>();
    for (int k = 0; k < 5; ++k) y0(10 + 10 * k + 5 + k) = 1.0;
    const auto out = ode::integrate<M>(rhs_stm, 0.0, y0, tf, o);
    if (out.status != ode::status::completed) return false;
    const Eigen::Matrix<double, 10, 5> Zp =
        Eigen::Map<const Eigen::Matrix<double, 10, 5>>(out.x.data() + 10);
    F = shooting_residual<terminal>(out.x.template head<10>(), y, &Zp, J);
    return F.allFinite() && J->allFinite();
  };
  // The propagation tolerance follows |F|: coarse (fewer steps) while far from the root, 1e-8 for
  // the last iterations; the discretisation error stays well below the decrease asked of a step.
  static constexpr double finest = 1e-8;
  auto tol_for = [](double norm) { return std::clamp(1e-4 * norm, finest, 1e-5); };
  vec7 y;
  y.head<5>() = p0;
  y.tail<2>().setZero();
  vec7 F;
  mat7 J;
  // nu from p(t_f) by least squares (as solve::shooting::complete_guess).
  double norm = 0.0, tol = 1e-5;
  {
    vec10 z0;
    z0 << x0, y.head<5>();
    ode::options o;
    o.rtol = o.atol = tol;
    const auto out = ode::integrate<10>(rhs, 0.0, z0, tf, o);
    if (out.status != ode::status::completed) return res;
    const terminal_parts d = terminal_at<terminal>(out.x.template head<5>(), Eigen::Vector2d::Zero());
    y.tail<2>() = d.psi_x.transpose().colPivHouseholderQr().solve(out.x.template tail<5>());
  }
  if (!eval(y, tol, F, nullptr)) return res;
  tol = tol_for(F.norm());
  if (!eval(y, tol, F, &J)) return res;
  norm = F.norm();
  // Damped Newton: the full step if it lowers |F|, else halved (at most 12 times).
  bool converged = false;
  for (int it = 0; it < 30; ++it) {
    if (norm <= 1e-6 && tol == finest) {
      converged = true;
      break;
    }
    ++res.iterations;
    const vec7 step = Eigen::PartialPivLU<mat7>(J).solve(F);
    if (norm <= 1e-3) {
      // Near the root the full step, checked by the propagation that gives the next Jacobian (the
      // state-only trial at the same rtol would differ from it by its own discretisation error).
      y -= step;
      tol = tol_for(1e-3 * norm);
      if (!eval(y, tol, F, &J) || !(F.norm() < norm)) return res;
      norm = F.norm();
      continue;
    }
    double lambda = 1.0;
    bool moved = false;
    vec7 yt, Ft;
    for (int k = 0; k < 12 && !moved; ++k, lambda *= 0.5) {
      yt = y - lambda * step;
      moved = eval(yt, tol, Ft, nullptr) && Ft.norm() < (1.0 - 1e-4 * lambda) * norm;
    }
    if (!moved) return res;
    y = yt;
    tol = tol_for(Ft.norm());
    if (!eval(y, tol, F, &J)) return res;
    norm = F.norm();
  }
  if (!converged) return res;
  res.stage = "full-thrust Newton (rtol 1e-5 to 1e-8): " + std::to_string(res.iterations) + " iterations";
  // Chord iterations at rtol 1e-14, steps at most t_f / 32 (as the general path's evidence).
  const Eigen::PartialPivLU<mat7> lu(J);
  const std::array<ode::event<10>, 1> events{
      ode::event<10>{[h1](double, const vec10& z) { return h1(z); }, ode::direction::falling}};
  ode::options tight;
  tight.rtol = tight.atol = 1e-14;
  tight.max_step = tf / 32;
  double prev = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    vec10 z0;
    z0 << x0, y.head<5>();
    ode::dense_trajectory<10> tr;
    const auto out = ode::integrate<10>(rhs, 0.0, z0, tf, tight, events, &tr);
    ++res.evaluations;
    if (out.status != ode::status::completed) return res;
    F = shooting_residual<terminal>(out.x, y, nullptr, nullptr);
    const double fn = F.norm();
    if (!std::isfinite(fn)) return res;
    if (fn <= 1e-11) {
      res.ok = true;
      res.y = y;
      res.residual = fn;
      res.trajectory = std::move(tr);
      res.zf = out.x;
      return res;
    }
    if (!(fn < 0.5 * prev)) return res;
    prev = fn;
    y -= lu.solve(F);
  }
  return res;
}

// min Hbar_1 along the fast path's evidence propagation, cheaply: solve::min_between_steps
// (solve/dense_check.hpp), the cubic Hermite model of z over each step with its error measured at
// the midpoint by one partial RKF78 step, Brent at each local minimum, less 2 |grad Hbar_1| e.
// Hbar_1's minimum can be sharp (about 40 in its second derivative where the primer nearly
// vanishes, t_f = 1: 8 samples per step then miss it by 2e-6). Cost: one partial step per step
// instead of the seven of solve::sample_extremal (25 % of a Bryson-Ho solve, callgrind).
template <formulation F>
double min_switching_along(const ode::dense_trajectory<10>& tr, const vec10& zf, const rocket& eng,
                           double weight) {
  auto h1 = [&eng](double, const vec10& z) {
    const vec5 x = z.head<5>(), p = z.tail<5>();
    return F == formulation::polar ? polar_h1_max(x, p, eng.c) : huv_h1_max(x, p, eng.c);
  };
  using ad = Eigen::AutoDiffScalar<vec10>;
  auto h1_gradient = [&eng](double, const vec10& z) {
    Eigen::Matrix<ad, 5, 1> x, p;
    for (int k = 0; k < 5; ++k) {
      x(k) = ad(z(k), 10, k);
      p(k) = ad(z(5 + k), 10, 5 + k);
    }
    const ad g = F == formulation::polar ? polar_h1_max<ad>(x, p, eng.c) : huv_h1_max<ad>(x, p, eng.c);
    return vec10(g.derivatives());
  };
  auto rate = [&](double, const vec10& z) {
    vec10 dz;
    flow<F, 1>(eng, weight, z, dz, nullptr, nullptr);
    return dz;
  };
  return solve::min_between_steps<10>(tr, zf, h1, h1_gradient, rate);
}

template <class Case>
max_radius_solution solve_in(const max_radius_problem& problem, const max_radius_options& options) {
  const auto start = std::chrono::steady_clock::now();
  constexpr int n = 5;
  using system = pmp::extremal_system<typename Case::model, pmp::ball_set<2>>;
  using shooter = solve::shooting<system, typename Case::terminal>;
  typename Case::model model;
  model.c = problem.engine.c;
  // Two propagation settings. The Newton stages shoot at rtol 1e-8 (10 RKF78 steps on Bryson and
  // Ho's data instead of 34 at 1e-13), with the step left free: their root is that of the 1e-8
  // discretisation, within about 1e-8 of the true one, and they only make the guess of the
  // refinement. The refinement and the solution's evidence use 1e-14 with steps limited to 1/32 of
  // the span, so that the evidence propagation sees a coast if there is one (a switch of the
  // saturating eps > 0 start law missed between two steps only changes the guess; a coast missed
  // by the bang-bang Newton stage shows in the final checks, which sample Hbar_1 eight times per
  // step of the 1e-14 propagation).
  ode::hybrid_options tight;
  tight.ode.rtol = tight.ode.atol = 1e-14;
  tight.max_switches = 50;
  tight.max_step_fraction = 1.0 / 32;
  ode::hybrid_options loose = tight;
  loose.ode.rtol = loose.ode.atol = 1e-8;
  ode::hybrid_options loose_free = loose;
  loose_free.max_step_fraction = 0.0;
  solve::boundary_data<n> bc;
  bc.tf = problem.tf;
  bc.x0 = Case::departure(problem.r0);
  auto make = [&](double eps, const ode::hybrid_options& prop) {
    const system sys(model, {pmp::scalar_law(0.0, problem.engine.a, 0.0, eps, "thrust")}, 0.0);
    return shooter(sys, typename Case::terminal{}, bc, prop);
  };
  // Newton stages to 1e-9 on the 1e-8 discretisation; the refinement to 1e-11 at 1e-14 (the issue
  // asks 1e-10). At 1e-13 the residual itself jitters by about 2e-11 from one iterate to the next
  // (the step sequence changes), at 1e-14 by about 1e-12 (measured on Bryson and Ho's data).
  solve::nonlinear_options nl;
  nl.tolerance = 1e-9;
  solve::nonlinear_options nl_tight;
  nl_tight.tolerance = 1e-11;
  max_radius_solution out;
  out.formulation = Case::kind;
  solve::summary& sum = out.summary;
  auto finish = [&](solve::status st, std::string reason) {
    sum.status = st;
    sum.reason = std::move(reason);
    sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  constexpr double eps_min = 1e-6;
  Eigen::Matrix<double, n, 1> p0;
  {
    // The adjoint of the running cost along the uncontrolled circle, from p(t_f) = 0.
    const shooter sh = make(1.0, loose);  // piece 0 (engine off) does not depend on eps
    Eigen::Matrix<double, 2 * n, 1> zf = Eigen::Matrix<double, 2 * n, 1>::Zero();
    zf.template head<n>() = bc.x0;
    zf(polar::theta) = problem.tf / std::pow(problem.r0, 1.5);  // theta is index 1 in both
    ode::options o = loose.ode;  // a guess
    auto rhs = [&](double t, const Eigen::Matrix<double, 2 * n, 1>& z,
                   Eigen::Matrix<double, 2 * n, 1>& dz) {
      dz = sh.system().rhs(0, t, z);  // piece 0: engine off
    };
    const auto back = ode::integrate<2 * n>(rhs, problem.tf, zf, 0.0, o);
    p0 = back.x.template tail<n>();
  }
  Eigen::VectorXd y, F;
  const fast_result fast = options.fast_path ? fast_path<Case>(problem, bc.x0, p0, model.weight)
                                             : fast_result{};
  sum.iterations += fast.iterations;
  sum.evaluations += fast.evaluations;
  const system full(model, {pmp::scalar_law(0.0, problem.engine.a, 0.0, 0.0, "thrust")}, 0.0);
  Eigen::Matrix<double, 2 * n, 1> z0;
  z0 << bc.x0, fast.y.template head<n>();
  const int full_mode = fast.ok ? full.mode_at(0.0, z0) : 0;
  double full_magnitude = 0.0;
  if (fast.ok) full.control(full_mode, 0.0, z0, &full_magnitude);
  const bool fast_solution = fast.ok && full_magnitude == problem.engine.a;
  if (fast_solution) {
    // The evidence from the last chord propagation: H and the maximum condition by the engine's
    // own functions at every step point (as solve::shooting::evaluate, whose explicit dH/dt
    // integral is zero for this autonomous problem); the cost int -dr/dt = r0 - r(t_f) exactly.
    out.stages.push_back(fast.stage);
    out.stages.push_back("refinement at rtol 1e-14 by chord iterations");
    y = fast.y;
    F.resize(0);
    solve::extremal<2 * n>& e = out.extremal;
    e.t0 = 0.0;
    e.tf = problem.tf;
    e.hamiltonian = full.hamiltonian(full_mode, 0.0, z0);
    auto check = [&](double t, const Eigen::Matrix<double, 2 * n, 1>& z) {
      e.hamiltonian_drift =
          std::max(e.hamiltonian_drift, std::abs(full.hamiltonian(full_mode, t, z) - e.hamiltonian));
      e.max_condition_violation =
          std::max(e.max_condition_violation, full.max_condition_violation(full_mode, t, z));
    };
    for (const auto& st : fast.trajectory.steps()) check(st.t, st.x);
    check(problem.tf, fast.zf);
    e.flow.status = ode::status::completed;
    e.flow.t = problem.tf;
    e.flow.x = fast.zf;
    e.flow.xdot = full.rhs(full_mode, problem.tf, fast.zf);
    e.flow.final_mode = full_mode;
    e.flow.accepted_steps = static_cast<std::int64_t>(fast.trajectory.steps().size());
    e.flow.segments.push_back({full_mode, fast.trajectory});
    const double rf_end = Case::kind == formulation::polar ? fast.zf(polar::r) : 1.0 / fast.zf(huv::h);
    e.cost = problem.r0 - rf_end;
    sum.residual_norm = fast.residual;
  } else {
  // The smaller the thrust, the more nearly linear the start; eps = 10 is enough for most cases,
  // longer transfers (t_f = 8 with a = 0.14, tested) need eps = 100 or 1000.
  double eps0 = 0.0;
  solve::nonlinear_result r0;
  for (const double eps : {10.0, 100.0, 1000.0}) {
    const shooter first = make(eps, loose_free);
    r0 = first.solve(first.complete_guess(p0, {}, problem.tf), nl);
    sum.iterations += r0.iterations;
    sum.evaluations += r0.evaluations;
    eps0 = eps;
    if (r0.status == solve::nonlinear_status::converged) break;
  }
  if (r0.status != solve::nonlinear_status::converged)
    return finish(
        solve::status::not_converged,
        std::string("small-thrust start (eps = 10, 100, 1000): ") + solve::to_string(r0.status));
  out.stages.push_back("small-thrust start eps = " + format_number(eps0) + ": " +
                       std::to_string(r0.iterations) + " iterations");
  const shooter fin = make(0.0, loose_free);
  auto accepted = [](const solve::nonlinear_result& r) {
    return r.status == solve::nonlinear_status::converged;
  };
  // First the bang-bang law straight from the small-thrust solution (its costate already steers
  // close to the optimum); when that fails, the homotopy in eps.
  solve::nonlinear_options direct_budget = nl;
  direct_budget.max_iterations = 15;
  solve::nonlinear_result rf;
  if (options.direct_start) {
    rf = fin.solve(r0.y, direct_budget);
    sum.iterations += rf.iterations;
    sum.evaluations += rf.evaluations;
  }
  if (options.direct_start && accepted(rf)) {
    out.stages.push_back("bang-bang throttle straight from eps = " + format_number(eps0) + ": " +
                         std::to_string(rf.iterations) + " iterations");
  } else {
    auto eps_of = [&](double lambda) { return eps0 * std::pow(eps_min / eps0, lambda); };
    auto at = [&](double lambda, const Eigen::VectorXd& guess) {
      auto r = make(eps_of(lambda), loose).solve(guess, nl);
      sum.iterations += r.iterations;
      sum.evaluations += r.evaluations;
      return r;
    };
    const auto c = solve::continue_path(at, 0.0, 1.0, r0.y);
    sum.continuation_steps = c.steps;
    if (!c.success)
      return finish(solve::status::not_converged,
                    "throttle homotopy stopped at eps = " + format_number(eps_of(c.lambda)));
    out.stages.push_back("throttle homotopy eps " + format_number(eps0) +
                         " -> 1e-6: " + std::to_string(c.steps) + " steps");
    rf = fin.solve(c.y, nl);
    sum.iterations += rf.iterations;
    sum.evaluations += rf.evaluations;
    // The 1e-8 discretisation's residual jitters with its step sequence (longer transfers: about
    // 1e-8); when the dogleg stalls on it, the refinement at 1e-14 starts from its best iterate.
    out.stages.push_back("bang-bang throttle: " + std::to_string(rf.iterations) + " iterations" +
                         (accepted(rf) ? "" : std::string(", ") + solve::to_string(rf.status) +
                                                  " at |F| = " + format_number(rf.residual_norm)));
  }
  // Refinement at 1e-14: chord iterations with the Jacobian of the 1e-8 discretisation at its root
  // (which differs from the 1e-14 one by about 1e-8: on Bryson and Ho's data the first iteration
  // takes |F| from 9e-7 to 2e-12); Powell's hybrid method at 1e-14, from the best iterate, if they
  // stall.
  const shooter exact = make(0.0, tight);
  y = rf.y;
  Eigen::VectorXd F_loose;
  Eigen::MatrixXd J;
  bool refined = false;
  if (fin.residual(y, F_loose, &J)) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
    ++sum.iterations;
    ++sum.evaluations;
    double norm = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best = y;
    for (int k = 0; k < 4 && exact.residual(y, F, nullptr); ++k) {
      ++sum.evaluations;
      const double next = F.norm();
      if (next <= nl_tight.tolerance) {
        refined = true;
        break;
      }
      if (!(next < 0.5 * norm)) break;
      norm = next;
      best = y;
      y -= lu.solve(F);
    }
    if (!refined) y = best;
  }
  if (!refined) {
    const auto rt = exact.solve(y, nl_tight);
    sum.iterations += rt.iterations;
    sum.evaluations += rt.evaluations;
    y = rt.y;
    F = rt.residual;
    out.stages.push_back("refinement at rtol 1e-14 by Powell's hybrid method: " +
                         std::to_string(rt.iterations) + " iterations");
  } else {
    out.stages.push_back("refinement at rtol 1e-14 by chord iterations");
  }
  out.extremal = exact.evaluate(y);
  sum.residual_norm = F.norm();
  }
  sum.hamiltonian_drift = out.extremal.hamiltonian_drift;
  sum.max_condition_violation = out.extremal.max_condition_violation;
  sum.switching_residual = out.extremal.switching_residual;
  out.costate0 = y.head(n);
  const polar_point end = polar_at(out, problem.tf);
  out.final_radius = end.x(polar::r);
  out.final_mass = 1.0 / end.x(polar::mu);
  out.hamiltonian = out.extremal.hamiltonian;
  double smin = std::numeric_limits<double>::infinity();
  // Hbar_1 is the same in both formulations (h Lambda = lambda, eq. 4.7) and has the sign of the
  // engine's switching function mu Hbar_1; the engine costate and the Mayer one share it.
  if (fast_solution) {
    smin = min_switching_along<Case::kind>(fast.trajectory, fast.zf, problem.engine, model.weight);
  } else {
    solve::sample_extremal(out.extremal, [&](int, double, const Eigen::Matrix<double, 10, 1>& z) {
      const vec5 x = z.head<5>(), p = z.tail<5>();
      smin = std::min(smin, Case::kind == formulation::polar ? polar_h1_max(x, p, problem.engine.c)
                                                             : huv_h1_max(x, p, problem.engine.c));
    });
  }
  out.min_switching = smin;
  if (!out.extremal.switches.empty() || !(smin > 0.0))
    return finish(
        solve::status::not_converged,
        "the extremal found has a coast (Hbar_1 <= 0): not the always-on maximum-radius solution");
  if (!(sum.residual_norm <= 1e-10))
    return finish(solve::status::not_converged,
                  "boundary residual " + format_number(sum.residual_norm) + " > 1e-10");
  return finish(solve::status::optimal,
                "indirect shooting after the throttle homotopy from small thrust");
}

}  // namespace

max_radius_solution solve_max_radius(const max_radius_problem& problem,
                                     const max_radius_options& options) {
  problem.validate();
  return problem.formulation == formulation::huv ? solve_in<huv_case>(problem, options)
                                                 : solve_in<polar_case>(problem, options);
}

polar_point polar_at(const max_radius_solution& s, double t) {
  const Eigen::Matrix<double, 10, 1> z = s.extremal.flow.state(t);
  const vec5 x = z.head<5>();
  vec5 lambda = z.tail<5>();
  if (s.formulation == formulation::polar) {
    lambda(polar::r) += 1.0;  // grad r = e_r
    return {t, x, lambda, s.extremal.hamiltonian};
  }
  lambda(huv::h) -= 1.0 / (x(huv::h) * x(huv::h));  // grad r = (-1 / h^2, 0, 0, 0, 0)
  return to_polar(huv_point{t, x, lambda, s.extremal.hamiltonian});
}

}  // namespace primer::thrust
