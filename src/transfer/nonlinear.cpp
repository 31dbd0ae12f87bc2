#include "primer/transfer/nonlinear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "primer/error.hpp"
#include "primer/ode/variational.hpp"
#include "primer/orbit/elements.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/transfer/elliptic_linear.hpp"
#include "primer/transfer/lq.hpp"

namespace primer::transfer {

namespace {

constexpr const char* context = "nonlinear_transfer";
constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;
using vec3 = Eigen::Vector3d;
using mat6 = Eigen::Matrix<double, 6, 6>;
using vec12 = Eigen::Matrix<double, 12, 1>;
using vec13 = Eigen::Matrix<double, 13, 1>;

double wrap(double x) {
  const double w = std::fmod(x, two_pi);
  return w < 0.0 ? w + two_pi : w;
}
// x - 2 pi k nearest to ref.
double unwrap_near(double x, double ref) { return x - two_pi * std::round((x - ref) / two_pi); }

// Equinoctial elements (a, h = e sin w~, k = e cos w~, p = tan(i/2) sin raan, q = tan(i/2) cos
// raan), regular for e < 1 and i < pi: the homotopy blends them linearly.
struct equinoctial {
  double a, h, k, p, q;
};
equinoctial to_equinoctial(const orbit_elements& el) {
  const double w = el.raan + el.argp, t = std::tan(0.5 * el.i);
  return {el.a, el.e * std::sin(w), el.e * std::cos(w), t * std::sin(el.raan),
          t * std::cos(el.raan)};
}
equinoctial blend(const equinoctial& x, const equinoctial& y, double s) {
  auto mix = [s](double u, double v) { return u + s * (v - u); };
  return {mix(x.a, y.a), mix(x.h, y.h), mix(x.k, y.k), mix(x.p, y.p), mix(x.q, y.q)};
}

// A point of an orbit given by its mean longitude l, with dX/dl and d2X/dl2 (mu = 1).
struct curve_point {
  vec6 x, dx, ddx;
};
vec6 kepler_field(const vec6& x) {
  const vec3 r = x.head<3>();
  const double r2 = r.squaredNorm();
  vec6 f;
  f << x.tail<3>(), -r / (r2 * std::sqrt(r2));
  return f;
}
curve_point point_on(const equinoctial& q, double l) {
  const double e = std::hypot(q.h, q.k);
  const double w = std::atan2(q.h, q.k);  // longitude of perigee (0 when e = 0)
  const double t = std::hypot(q.p, q.q);
  const double raan = std::atan2(q.p, q.q);
  const double nu = orbit::true_from_mean(l - w, e);
  const orbit::state3 s =
      orbit::to_state(orbit::elements3{q.a, e, 2.0 * std::atan(t), raan, w - raan, nu}, 1.0);
  curve_point c;
  c.x << s.r, s.v;
  const double n = std::pow(q.a, -1.5);
  const vec6 f = kepler_field(c.x);
  c.dx = f / n;
  // Df f = [g(r); G v], G = (3 r r^T / r^2 - I) / r^3.
  const vec3 r = s.r, v = s.v;
  const double r2 = r.squaredNorm(), r3 = r2 * std::sqrt(r2);
  vec6 dff;
  dff << f.tail<3>(), (3.0 * r * r.dot(v) / r2 - v) / r3;
  c.ddx = dff / (n * n);
  return c;
}

// The rotating frame of transfer/rotating_frame.hpp at a point O (i along-track, j radial, k =
// i x j): the Jacobian M of xi = (x, x', y, y', z, z') with respect to the inertial (r, v), for
// rho = R (r - r_O), rho' = R (v - v_O - omega x (r - r_O)), omega = h / |r_O|^2.
mat6 frame_jacobian(const vec6& o) {
  const vec3 r = o.head<3>(), v = o.tail<3>();
  const vec3 h = r.cross(v);
  const vec3 j = r.normalized();
  const vec3 i = h.normalized().cross(j);
  const vec3 k = i.cross(j);
  Eigen::Matrix3d rot;
  rot.row(0) = i;
  rot.row(1) = j;
  rot.row(2) = k;
  const vec3 w = h / r.squaredNorm();
  Eigen::Matrix3d wx;
  wx << 0.0, -w(2), w(1), w(2), 0.0, -w(0), -w(1), w(0), 0.0;
  const Eigen::Matrix3d rw = rot * wx;
  mat6 m = mat6::Zero();
  for (int c = 0; c < 3; ++c) {
    m.block<1, 3>(2 * c, 0) = rot.row(c);
    m.block<1, 3>(2 * c + 1, 0) = -rw.row(c);
    m.block<1, 3>(2 * c + 1, 3) = rot.row(c);
  }
  return m;
}

// The problem in normalised units (a0 = 1, mu = 1, n0 = 1).
struct normalised {
  orbit_elements initial, target;
  equinoctial q0, q1;
  transfer_target kind;
  double tau0, tf;
  vec6 x0;                // O at tau0: the departure state
  vec6 o_f;               // O at tauf
  double l_o = 0.0;       // mean longitude of O at tauf (initial orbit)
  double l_body = 0.0;    // rendezvous: the body's mean longitude at tauf, unwrapped near l_o
  double w_target = 0.0;  // the target's raan + argp
};

vec6 state_on(const orbit_elements& el, double mean_anomaly) {
  const orbit::state3 s = orbit::to_state(
      orbit::elements3{el.a, el.e, el.i, el.raan, el.argp,
                       orbit::true_from_mean(mean_anomaly, el.e)},
      1.0);
  vec6 x;
  x << s.r, s.v;
  return x;
}

normalised normalise(const nonlinear_problem& pb) {
  normalised c;
  const double a0 = pb.initial_orbit.a;
  c.initial = pb.initial_orbit;
  c.initial.a = 1.0;
  c.target = pb.target_orbit;
  c.target.a = pb.target_orbit.a / a0;
  c.q0 = to_equinoctial(c.initial);
  c.q1 = to_equinoctial(c.target);
  c.kind = pb.target;
  c.tau0 = pb.tau0;
  c.tf = pb.tau0 + pb.T;
  c.x0 = state_on(c.initial, c.tau0);
  c.o_f = state_on(c.initial, c.tf);
  c.l_o = c.initial.raan + c.initial.argp + c.tf;
  c.w_target = c.target.raan + c.target.argp;
  const double n_t = std::pow(c.target.a, -1.5);
  c.l_body = unwrap_near(c.w_target + pb.target_phase + n_t * c.tf, c.l_o);
  return c;
}

// z(tauf) and its sensitivity to p(tau0), by the variational equations (AD Jacobian).
struct shot {
  bool ok = false;
  vec12 z;
  Eigen::Matrix<double, 12, 6> s;
};
shot propagate_with_sensitivity(const normalised& c, const vec6& p0, const ode::options& opt) {
  constexpr int dim = 12 + 72;
  auto f = [](const auto&, const auto& z) { return extremal_rhs(z); };
  auto rhs = [&f](double t, const ode::vec<dim>& y, ode::vec<dim>& dy) {
    vec12 fz;
    Eigen::Matrix<double, 12, 12> jac;
    ode::value_and_jacobian<12>(f, t, vec12(y.head<12>()), fz, jac);
    dy.head<12>() = fz;
    Eigen::Map<const Eigen::Matrix<double, 12, 6>> s(y.data() + 12);
    Eigen::Map<Eigen::Matrix<double, 12, 6>>(dy.data() + 12).noalias() = jac * s;
  };
  ode::vec<dim> y0 = ode::vec<dim>::Zero();
  y0.head<6>() = c.x0;
  y0.segment<6>(6) = p0;
  Eigen::Map<Eigen::Matrix<double, 12, 6>> s0(y0.data() + 12);
  s0.bottomRows<6>().setIdentity();
  const auto out = ode::integrate<dim>(rhs, c.tau0, y0, c.tf, opt);
  shot res;
  res.ok = out.status == ode::status::completed && out.x.allFinite();
  res.z = out.x.head<12>();
  res.s = Eigen::Map<const Eigen::Matrix<double, 12, 6>>(out.x.data() + 12);
  return res;
}

// z(tauf) alone.
shot propagate(const normalised& c, const vec6& p0, const ode::options& opt) {
  auto rhs = [](double, const vec12& z, vec12& dz) { dz = extremal_rhs(z); };
  vec12 z0;
  z0 << c.x0, p0;
  const auto out = ode::integrate<12>(rhs, c.tau0, z0, c.tf, opt);
  shot res;
  res.ok = out.status == ode::status::completed && out.x.allFinite();
  res.z = out.x;
  return res;
}

// The shooting function at homotopy parameter s (s = 1: the problem itself). Unknowns [p0] for a
// rendezvous, [p0; l] for an orbit.
struct shooting_function {
  const normalised& c;
  double s;
  const ode::options& opt;
  // Rendezvous only: finite for the continuation of the arrival point along the target orbit
  // (l = l_from + s (c.l_body - l_from) on it), else the homotopy from O (orbit and arrival both
  // blended from the initial orbit's O at s = 0).
  double l_from = std::numeric_limits<double>::quiet_NaN();

  bool operator()(const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* jac) const {
    if (!y.allFinite()) return false;
    // The sensitivities only when the Jacobian is asked for (the hybrid method's other
    // evaluations need F alone).
    const shot sh = jac ? propagate_with_sensitivity(c, y.head<6>(), opt) : propagate(c, y.head<6>(), opt);
    if (!sh.ok) return false;
    const bool orbit = c.kind == transfer_target::orbit;
    const bool along = !orbit && std::isfinite(l_from);
    const equinoctial q = along ? c.q1 : blend(c.q0, c.q1, s);
    const double l = orbit   ? y(6)
                     : along ? l_from + s * (c.l_body - l_from)
                             : c.l_o + s * (c.l_body - c.l_o);
    const curve_point cp = point_on(q, l);
    F.resize(orbit ? 7 : 6);
    F.head<6>() = sh.z.head<6>() - cp.x;
    if (orbit) F(6) = sh.z.tail<6>().dot(cp.dx);
    if (jac) {
      jac->setZero(F.size(), F.size());
      jac->topLeftCorner<6, 6>() = sh.s.topRows<6>();
      if (orbit) {
        jac->block<6, 1>(0, 6) = -cp.dx;
        jac->block<1, 6>(6, 0) = cp.dx.transpose() * sh.s.bottomRows<6>();
        (*jac)(6, 6) = sh.z.tail<6>().dot(cp.ddx);
      }
    }
    return F.allFinite();
  }
};

// Newton's method with the exact Jacobian and backtracking on |F| (halving the step until |F|
// falls, at most 12 times). Written when solve::solve_nonlinear (Powell's hybrid, Eigen's hybrj
// port) read uninitialised memory on coplanar transfers (exact zeros in the Broyden update; now
// mended in src/solve/nonlinear.cpp). Kept: swapped for the hybrid method, the direct shot from
// the linear start of NonlinearTransfer.HomotopyInTheBoundaryConditions (a = 1.5, T = 8) no
// longer ends on the extremal that test expects to be beaten by the homotopy (checked 2026-12-20).
solve::nonlinear_result damped_newton(const shooting_function& f, const Eigen::VectorXd& y0,
                                      const solve::nonlinear_options& opt) {
  solve::nonlinear_result res;
  res.y = y0;
  Eigen::VectorXd F, trial_f;
  Eigen::MatrixXd J;
  ++res.evaluations;
  if (!f(res.y, F, &J)) {
    res.status = solve::nonlinear_status::evaluation_failed;
    res.residual_norm = std::numeric_limits<double>::infinity();
    return res;
  }
  res.iterations = 1;
  double norm = F.norm();
  while (true) {
    res.residual = F;
    res.residual_norm = norm;
    if (norm <= opt.tolerance) {
      res.status = solve::nonlinear_status::converged;
      return res;
    }
    if (res.iterations >= opt.max_iterations) {
      res.status = solve::nonlinear_status::max_iterations;
      return res;
    }
    const Eigen::VectorXd step = J.colPivHouseholderQr().solve(F);
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 12 && !accepted; ++k, alpha *= 0.5) {
      const Eigen::VectorXd y = res.y - alpha * step;
      ++res.evaluations;
      if (f(y, trial_f, nullptr) && trial_f.norm() < norm) {
        res.y = y;
        accepted = true;
      }
    }
    if (!accepted) {
      res.status = solve::nonlinear_status::no_progress;
      return res;
    }
    ++res.evaluations;
    ++res.iterations;
    if (!f(res.y, F, &J)) {
      res.status = solve::nonlinear_status::evaluation_failed;
      return res;
    }
    norm = F.norm();
  }
}

double hamiltonian_of(const vec12& z) {
  const vec3 r = z.head<3>(), v = z.segment<3>(3), pr = z.segment<3>(6), pv = z.tail<3>();
  const double r2 = r.squaredNorm();
  return pr.dot(v) - pv.dot(r) / (r2 * std::sqrt(r2)) + 0.5 * pv.squaredNorm();
}

}  // namespace

const char* to_string(transfer_target t) {
  switch (t) {
    case transfer_target::rendezvous:
      return "rendezvous";
    case transfer_target::orbit:
      return "orbit";
  }
  return "unknown";
}

transfer_target transfer_target_from_string(std::string_view name, std::string_view field) {
  if (name == "rendezvous") return transfer_target::rendezvous;
  if (name == "orbit") return transfer_target::orbit;
  throw_input_error(context, field, "'rendezvous' or 'orbit'", "'" + std::string(name) + "'");
}

void orbit_elements::validate(std::string_view ctx, std::string_view name) const {
  const std::string n(name);
  require_finite(ctx, n + ".a", a);
  if (!(a > 0.0)) throw_input_error(ctx, n + ".a", "> 0", a);
  require_finite(ctx, n + ".e", e);
  if (e < 0.0 || e >= 1.0) throw_input_error(ctx, n + ".e", "in [0, 1)", e);
  require_finite(ctx, n + ".i", i);
  if (i < 0.0 || i >= pi) throw_input_error(ctx, n + ".i", "in [0, pi)", i);
  require_finite(ctx, n + ".raan", raan);
  require_finite(ctx, n + ".argp", argp);
}

void nonlinear_problem::validate() const {
  require_finite(context, "mu", mu);
  if (!(mu > 0.0)) throw_input_error(context, "mu", "> 0", mu);
  initial_orbit.validate(context, "initial_orbit");
  target_orbit.validate(context, "target_orbit");
  if (target != transfer_target::rendezvous && target != transfer_target::orbit)
    throw_input_error(context, "target", "'rendezvous' or 'orbit'",
                      std::to_string(static_cast<int>(target)));
  require_finite(context, "target_phase", target_phase);
  require_finite(context, "T", T);
  if (!(T > 0.0)) throw_input_error(context, "T", "> 0", T);
  require_finite(context, "tau0", tau0);
}

namespace {

// The target's state X(l) mapped into O(tauf)'s frame: d = M_f (X(l) - X_O), and M_f X'(l).
void set_target(const normalised& c, const mat6& mf, double l, lq_problem<6>& q) {
  const curve_point cp = point_on(c.q1, l);
  q.d = mf * (cp.x - c.o_f);
  if (c.kind == transfer_target::orbit) {
    q.dq = mf * cp.dx;
  } else {
    q.dq.resize(6, 0);
  }
}

// The revolutions a path near O makes when it arrives at the target point of mean longitude l
// (orbit) or at the body (rendezvous): O's true-anomaly advance over [tau0, tauf] plus the angle of
// the arrival position ahead of O(tauf) about h0, in (-pi, pi], over 2 pi.
double linear_revolutions(const normalised& c, double l) {
  const double e0 = c.initial.e;
  auto centre = [e0](double m) {  // equation of the centre, nu - M in (-pi, pi]
    return std::remainder(orbit::true_from_mean(m, e0) - m, two_pi);
  };
  const double swept_o = (c.tf - c.tau0) + centre(c.tf) - centre(c.tau0);
  const vec3 ro = c.o_f.head<3>(), rf = point_on(c.q1, l).x.head<3>();
  const vec3 h0 = c.x0.head<3>().cross(c.x0.tail<3>()).normalized();
  return (swept_o + std::atan2(h0.dot(ro.cross(rf)), ro.dot(rf))) / two_pi;
}

}  // namespace

std::vector<linear_start> solve_linear_starts(const nonlinear_problem& pb,
                                              const nonlinear_options& opt) {
  pb.validate();
  const normalised c = normalise(pb);
  lq_problem<6> q;
  const elliptic_linear model{c.initial.e};
  const mat6 m0 = frame_jacobian(c.x0);
  const mat6 mf = frame_jacobian(c.o_f);
  q.tau0 = c.tau0;
  q.T = pb.T;
  q.c = mat6::Identity();
  lq_options lo;
  lo.verify = false;
  const bool orbit = c.kind == transfer_target::orbit;
  // The first solve (for Phi and W; an orbit's arrival points are then chosen below): the body's
  // state, or the target orbit's point at O's mean longitude.
  double l = orbit ? c.l_o : c.l_body;
  // Orbit: a scan of the target orbit in true anomaly (no Kepler equation), r and v from its
  // perifocal directions P, Q: mean longitudes and states of its points.
  constexpr int scan = 72;
  std::vector<std::pair<double, vec6>> points;
  if (orbit) {
    const orbit_elements& t = c.target;
    auto at = [&t](double nu) {
      return orbit::to_state(orbit::elements3{t.a, t.e, t.i, t.raan, t.argp, nu}, 1.0).r.normalized();
    };
    const vec3 P = at(0.0), Q = at(0.5 * pi);
    const double p = t.a * (1.0 - t.e * t.e), vs = 1.0 / std::sqrt(p);
    for (int k = 0; k < scan; ++k) {
      const double nu = two_pi * k / scan, cn = std::cos(nu), sn = std::sin(nu);
      vec6 x;
      x << p / (1.0 + t.e * cn) * (cn * P + sn * Q), vs * (-sn * P + (t.e + cn) * Q);
      points.emplace_back(c.w_target + orbit::mean_from_true(nu, t.e), x);
    }
  }
  set_target(c, mf, l, q);
  lq_core<6> core = solve_lq_core(model, q, lo);  // Phi(tauf, tau0) and W, once
  auto take = [&](linear_start& out) {
    out.status = core.status;
    out.reason = core.reason;
    out.cost = core.cost;
    out.p0 = m0.transpose() * (core.phi.transpose() * (q.c.transpose() * core.nu));
    out.arrival_longitude = l;
    out.revolutions = linear_revolutions(c, l);
    return core.status == solve::status::optimal;
  };
  std::vector<linear_start> starts(1);
  if (!take(starts[0]) || !orbit) return starts;
  starts.clear();

  // J(l) = r^T W^-1 r / 2 with its derivatives in l (C = I, so the engine's G is W).
  const Eigen::LDLT<mat6> w(core.gramian);
  const vec6 free = core.phi * q.x0;
  struct along {
    double j, g, h, gn;  // J, dJ/dl, d2J/dl2, the Gauss-Newton r'^T W^-1 r'
  };
  auto eval = [&](double li) {
    const curve_point cp = point_on(c.q1, li);
    const vec6 r = mf * (cp.x - c.o_f) - free, r1 = mf * cp.dx, r2 = mf * cp.ddx;
    const vec6 y = w.solve(r), z = w.solve(r1);
    along a;
    a.j = 0.5 * r.dot(y);
    a.g = r1.dot(y);
    a.gn = r1.dot(z);
    a.h = a.gn + r2.dot(y);
    return a;
  };
  std::vector<double> js;
  for (const auto& pt : points) {
    const vec6 r = mf * (pt.second - c.o_f) - free;
    js.push_back(0.5 * r.dot(w.solve(r)));
  }
  // Every local minimum of the cyclic scan, refined by Newton's method on dJ/dl = 0.
  for (int k = 0; k < scan; ++k) {
    const double jk = js[k];
    if (!(jk <= js[(k + scan - 1) % scan] && jk < js[(k + 1) % scan])) continue;
    linear_start out;
    out.arrival_converged = false;
    l = points[k].first;
    along a = eval(l);
    for (int it = 0; it < std::max(1, opt.linear_iterations) && !out.arrival_converged; ++it) {
      double step = -a.g / (a.h > 0.0 ? a.h : a.gn);
      step = std::clamp(step, -0.5, 0.5);
      along trial = eval(l + step);
      for (int halving = 0;
           halving < 30 && trial.j > a.j && std::abs(step) >= opt.linear_tolerance; ++halving) {
        step *= 0.5;
        trial = eval(l + step);
      }
      ++out.arrival_iterations;
      out.arrival_converged = std::abs(step) < opt.linear_tolerance;
      l += step;
      a = trial;
    }
    // Two scan minima that Newton took to the same point count once.
    const bool seen = std::any_of(starts.begin(), starts.end(), [&](const linear_start& s) {
      return std::abs(unwrap_near(l, s.arrival_longitude) - s.arrival_longitude) < 1e-6;
    });
    if (seen) continue;
    out.arrival_curvature = a.h;
    // The engine at the arrival point: q = dl ~ 0, the costate and J.
    set_target(c, mf, l, q);
    core.status = solve::status::optimal;
    detail::solve_from_transition(q, lo, "the transition matrix of the linear start failed", core);
    take(out);
    starts.push_back(std::move(out));
  }
  if (starts.empty()) {  // a scan without a strict local minimum (J constant along the orbit)
    starts.resize(1);
    l = points[0].first;
    set_target(c, mf, l, q);
    core.status = solve::status::optimal;
    detail::solve_from_transition(q, lo, "the transition matrix of the linear start failed", core);
    take(starts[0]);
  }
  std::stable_sort(starts.begin(), starts.end(), [](const linear_start& a, const linear_start& b) {
    const bool oa = a.status == solve::status::optimal, ob = b.status == solve::status::optimal;
    return oa != ob ? oa : a.cost < b.cost;
  });
  return starts;
}

linear_start solve_linear_start(const nonlinear_problem& pb, const nonlinear_options& opt) {
  return solve_linear_starts(pb, opt).front();
}

elliptic_linear_solution solve_elliptic_linear(const nonlinear_problem& pb, bool verify) {
  const auto start = std::chrono::steady_clock::now();
  pb.validate();
  const normalised c = normalise(pb);
  const bool orbit = c.kind == transfer_target::orbit;
  const mat6 mf = frame_jacobian(c.o_f);
  // The first-order target: dX/dq (q1 - q0) by the 5-point central difference along the unit
  // direction of q1 - q0, and X'(l_O) on the initial orbit.
  const Eigen::Matrix<double, 5, 1> q0(c.q0.a, c.q0.h, c.q0.k, c.q0.p, c.q0.q),
      q1(c.q1.a, c.q1.h, c.q1.k, c.q1.p, c.q1.q);
  const double size = (q1 - q0).norm();
  vec6 dx = vec6::Zero();
  if (size > 0.0) {
    const Eigen::Matrix<double, 5, 1> u = (q1 - q0) / size;
    auto x_at = [&](double s) {
      const Eigen::Matrix<double, 5, 1> q = q0 + s * u;
      return point_on(equinoctial{q(0), q(1), q(2), q(3), q(4)}, c.l_o).x;
    };
    constexpr double h = 1e-3;
    dx = size * (8.0 * (x_at(h) - x_at(-h)) - (x_at(2 * h) - x_at(-2 * h))) / (12.0 * h);
  }
  const vec6 tangent = mf * point_on(c.q0, c.l_o).dx;
  lq_problem<6> q;
  q.tau0 = c.tau0;
  q.T = pb.T;
  q.c = mat6::Identity();
  q.d = mf * dx;
  if (orbit) {
    q.dq = tangent;
  } else {
    q.d += tangent * (c.l_body - c.l_o);
    q.dq.resize(6, 0);
  }
  lq_options lo;
  lo.verify = verify;
  elliptic_linear_solution sol;
  sol.target = c.kind;
  sol.tau0 = c.tau0;
  sol.tauf = c.tf;
  sol.lq = solve_lq(elliptic_linear{c.initial.e}, q, lo);
  solve::summary& sum = sol.summary;
  sum = sol.lq.summary;
  sol.cost = sol.lq.cost;
  sol.terminal_residual = sol.lq.terminal_residual;
  sol.transversality_residual = sol.lq.transversality_residual;
  sol.cost_residual = sol.lq.cost_residual;
  sol.gramian_condition = sol.lq.gramian_condition;
  if (sum.status == solve::status::optimal) {
    sol.arrival_angle = orbit ? sol.lq.q(0) : c.l_body - c.l_o;
    const double m = c.l_o + sol.arrival_angle - c.w_target;
    sol.arrival_mean_anomaly = wrap(m);
    sol.arrival_true_anomaly = wrap(orbit::true_from_mean(m, c.target.e));
    // The linear arrival position O + R^T (x, y, z), R the frame's rows (M_f's position block).
    const vec6 xf = q.d + q.dq * sol.lq.q;
    Eigen::Matrix3d rot;
    for (int k = 0; k < 3; ++k) rot.row(k) = mf.block<1, 3>(2 * k, 0);
    const vec3 ro = c.o_f.head<3>();
    const vec3 rf = ro + rot.transpose() * vec3(xf(0), xf(2), xf(4));
    const vec3 h0 = c.x0.head<3>().cross(c.x0.tail<3>()).normalized();
    sol.delta_theta = std::atan2(h0.dot(ro.cross(rf)), ro.dot(rf));
    sum.reason = std::string("exact LQ solution of the Tschauner-Hempel equations, the target first "
                             "order in the separation") +
                 (orbit ? " and the arrival angle (eq. 3.43 for it)" : "");
  }
  sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sol;
}

namespace {

// The solution of converged unknowns y with its evidence: the final propagation with dense output,
// J, H drift, terminal and transversality residuals, d2J/dl2, the arrival point. Status optimal,
// or not_converged when the arrival point is not a minimum along the target orbit.
nonlinear_solution evaluate(const normalised& c, const Eigen::VectorXd& y, const nonlinear_options& opt) {
  nonlinear_solution sol;
  sol.target = c.kind;
  sol.tau0 = c.tau0;
  sol.tauf = c.tf;
  solve::summary& sum = sol.summary;
  const bool orbit = c.kind == transfer_target::orbit;
  sol.p0 = y.head<6>();
  auto rhs = [](double, const vec13& w, vec13& dw) {
    const vec12 z = w.head<12>();
    dw.head<12>() = extremal_rhs(z);
    dw(12) = 0.5 * z.tail<3>().squaredNorm();
  };
  vec13 w0;
  w0 << c.x0, sol.p0, 0.0;
  auto traj = std::make_shared<ode::dense_trajectory<13>>();
  const auto out = ode::integrate<13>(rhs, c.tau0, w0, c.tf, opt.integration, {}, traj.get());
  sol.m_path = traj;
  if (out.status != ode::status::completed) {
    sum.status = solve::status::error;
    sum.reason = std::string("the final propagation failed: ") + ode::to_string(out.status);
    return sol;
  }
  sol.cost = out.x(12);
  sol.hamiltonian = hamiltonian_of(w0.head<12>());
  for (const auto& st : traj->steps())
    sum.hamiltonian_drift =
        std::max(sum.hamiltonian_drift, std::abs(hamiltonian_of(st.x.head<12>()) - sol.hamiltonian));
  sum.hamiltonian_drift = std::max(
      sum.hamiltonian_drift, std::abs(hamiltonian_of(out.x.head<12>()) - sol.hamiltonian));
  const vec12 zf = out.x.head<12>();
  const double l = orbit ? y(6) : c.l_body;
  const curve_point cp = point_on(c.q1, l);
  sol.terminal_residual = (zf.head<6>() - cp.x).norm();
  if (orbit) {
    const double scale = std::max(zf.tail<6>().norm() * cp.dx.norm(), 1e-300);
    sol.transversality_residual = std::abs(zf.tail<6>().dot(cp.dx)) / scale;
    // d2J/dl2 = X'^T P_p X_p^{-1} X' + p_f . X'' (the Schur complement of the shooting Jacobian).
    const shot sh = propagate_with_sensitivity(c, sol.p0, opt.integration);
    const Eigen::Matrix<double, 6, 6> xp = sh.s.topRows<6>(), pp = sh.s.bottomRows<6>();
    sol.arrival_curvature =
        cp.dx.dot(pp * xp.partialPivLu().solve(cp.dx)) + zf.tail<6>().dot(cp.ddx);
  }
  const double m = l - c.w_target;
  sol.arrival_mean_anomaly = wrap(m);
  sol.arrival_true_anomaly = wrap(orbit::true_from_mean(m, c.target.e));
  const vec3 ro = c.o_f.head<3>(), rf = zf.head<3>();
  const vec3 h0 = c.x0.head<3>().cross(c.x0.tail<3>()).normalized();
  sol.delta_theta = std::atan2(h0.dot(ro.cross(rf)), ro.dot(rf));
  // The angle r sweeps about h0, summed over the integrator's steps (each far below pi).
  double swept = 0.0;
  vec3 prev = c.x0.head<3>();
  auto sweep_to = [&](const vec3& r) {
    swept += std::atan2(h0.dot(prev.cross(r)), prev.dot(r));
    prev = r;
  };
  for (const auto& st : traj->steps()) sweep_to(st.x.head<3>());
  sweep_to(rf);
  sol.revolutions = swept / two_pi;
  Eigen::VectorXd F;
  shooting_function{c, 1.0, opt.integration}(y, F, nullptr);
  sum.residual_norm = F.norm();
  if (orbit && !(sol.arrival_curvature > 0.0)) {
    sum.status = solve::status::not_converged;
    sum.reason = "the arrival point is a stationary point of J along the target orbit that is "
                 "not a minimum (d2J/dl2 = " + format_number(sol.arrival_curvature) + ")";
  } else {
    sum.status = solve::status::optimal;
  }
  return sol;
}

}  // namespace

nonlinear_solution solve_nonlinear(const nonlinear_problem& pb, const nonlinear_options& opt) {
  const auto start = std::chrono::steady_clock::now();
  pb.validate();
  if (!(opt.linear_trust >= 0.0) && !std::isnan(opt.linear_trust))
    throw_input_error(context, "linear_trust", ">= 0 (or NaN: explore always)", opt.linear_trust);
  const normalised c = normalise(pb);
  const bool orbit = c.kind == transfer_target::orbit;
  const int unknowns = orbit ? 7 : 6;
  solve::summary work;  // iterations over all stages
  std::vector<std::string> stages;
  std::vector<nonlinear_extremal> tried;
  // Newton on the shooting function of cc at s (l_from: see shooting_function).
  auto newton_on = [&](const normalised& cc, double l_from, double s,
                       const Eigen::VectorXd& guess) {
    auto r = damped_newton(shooting_function{cc, s, opt.integration, l_from}, guess, opt.newton);
    work.iterations += r.iterations;
    work.evaluations += r.evaluations;
    return r;
  };
  constexpr double from_o = std::numeric_limits<double>::quiet_NaN();
  auto newton = [&](double s, const Eigen::VectorXd& guess) {
    return newton_on(c, from_o, s, guess);
  };
  std::optional<nonlinear_solution> best;
  std::string failure;
  auto have = [&] { return best && best->summary.status == solve::status::optimal; };
  // The extremal of converged unknowns y from a start: evaluated, reported, kept when the
  // cheapest certified one so far.
  auto consider = [&](const Eigen::VectorXd& y, bool continued, nonlinear_extremal& e) {
    nonlinear_solution s = evaluate(c, y, opt);
    s.continued = continued;
    e.status = s.summary.status;
    e.cost = s.cost;
    e.arrival_mean_anomaly = s.arrival_mean_anomaly;
    e.revolutions = s.revolutions;
    if (s.summary.status != solve::status::optimal) {
      stages.push_back(e.origin + " solution rejected: " + s.summary.reason);
      failure = s.summary.reason;
      if (!best) best = std::move(s);
      return;
    }
    if (!have() || s.cost < best->cost) best = std::move(s);
  };

  // A start's outcome: its stage line (the last one) gets the extremal's J and revolutions.
  auto settle = [&](bool converged, const Eigen::VectorXd& y, bool continued,
                    nonlinear_extremal e) {
    const std::size_t at = stages.size() - 1;
    if (converged) {
      consider(y, continued, e);
      stages[at] += "; J = " + format_number(e.cost) + ", " + format_number(e.revolutions) +
                    " revolutions";
    } else {
      e.status = solve::status::not_converged;
    }
    tried.push_back(std::move(e));
  };

  // Stage 1: the linear start (the linear J's best arrival point, for an orbit) and Newton from it.
  const std::vector<linear_start> starts = solve_linear_starts(pb, opt);
  const linear_start& lin = starts.front();
  auto from_linear = [&](const linear_start& ls, const std::string& origin) {
    nonlinear_extremal e;
    e.origin = origin;
    e.start_cost = ls.cost;
    Eigen::VectorXd y0(unknowns);
    y0.head<6>() = ls.p0;
    if (orbit) y0(6) = ls.arrival_longitude;
    const auto r = newton(1.0, y0);
    e.iterations = r.iterations;
    std::string line = origin + " (Tschauner-Hempel LQ, J = " + format_number(ls.cost);
    if (orbit)
      line += ", arrival mean anomaly " + format_number(wrap(ls.arrival_longitude - c.w_target));
    line += "), Newton: " + std::string(solve::to_string(r.status)) + " in " +
            std::to_string(r.iterations) + " iterations, |F| = " + format_number(r.residual_norm);
    stages.push_back(line);
    settle(r.status == solve::nonlinear_status::converged, r.y, false, std::move(e));
  };
  if (!opt.use_linear_start) {
    stages.push_back("linear start computed (J = " + format_number(lin.cost) +
                     ") but not used: use_linear_start is off");
  } else if (lin.status == solve::status::optimal) {
    from_linear(lin, "linear start");
  } else {
    stages.push_back(std::string("linear start failed: ") + solve::to_string(lin.status));
  }
  // The linear start vouches for its extremal only in the linear regime: when that extremal's J
  // is within linear_trust of the linear J and it makes as many revolutions as the linear path
  // (within half a revolution). Otherwise (or when stage 1 gave nothing optimal) the
  // other starts are tried too and the cheapest certified extremal is kept: Newton from the
  // linear J's other local minima along the target orbit, then the homotopy. With trust, another
  // linear minimum is still tried when its linear J is below (1 + linear_trust) J: the linear
  // theory's error could then reorder the two.
  const double ratio = have() ? best->cost / lin.cost - 1.0 : 0.0;
  const double turns = have() ? best->revolutions - lin.revolutions : 0.0;
  const bool far_ratio = !(std::abs(ratio) <= opt.linear_trust);
  const bool other_turn = std::isfinite(opt.linear_trust) && std::abs(turns) > 0.5;
  const bool explore = opt.use_linear_start && (!have() || far_ratio || other_turn);
  if (explore && have())
    stages.push_back("linear start not trusted: its extremal's J / J_lin - 1 = " +
                     format_number(ratio) + " (linear_trust " + format_number(opt.linear_trust) +
                     "), revolutions " + format_number(best->revolutions) + " against the linear " +
                     format_number(lin.revolutions) + "; the other starts are tried too");
  if (opt.use_linear_start)
    for (std::size_t k = 1; k < starts.size(); ++k) {
      const linear_start& ls = starts[k];
      if (ls.status != solve::status::optimal) continue;
      if (!explore && !(std::isfinite(opt.linear_trust) && have() &&
                        ls.cost < (1.0 + opt.linear_trust) * best->cost))
        continue;
      from_linear(ls, "linear start " + std::to_string(k + 1) + " of " +
                          std::to_string(starts.size()));
    }
  // Stage 2: homotopy in the boundary conditions from the initial orbit (a = 0) to the target,
  // when stage 1 gave no optimal solution, when the linear start is not trusted, or when asked to
  // compare.
  // A continuation path from y0 (solved at s = 0) to s = 1 on the shooting function of cc: the
  // homotopy from O (l_from NaN) or the arrival continuation along the target orbit from l_from.
  auto follow = [&](const normalised& cc, double l_from, const Eigen::VectorXd& y0,
                    const solve::continuation_options& co, const std::string& origin,
                    const std::string& what) {
    nonlinear_extremal e;
    e.origin = origin;
    const int before = work.iterations;
    auto on = [&](double s, const Eigen::VectorXd& guess) {
      return newton_on(cc, l_from, s, guess);
    };
    const auto path = solve::continue_path(on, 0.0, 1.0, y0, co);
    work.continuation_steps += path.steps;
    e.iterations = work.iterations - before;
    stages.push_back(what + ": " + std::to_string(path.steps) + " steps, " +
                     std::to_string(path.failures) + " rejected, reached s = " +
                     format_number(path.lambda));
    settle(path.success, path.y, true, std::move(e));
  };
  if (opt.allow_continuation && (!have() || explore || opt.compare_homotopy)) {
    Eigen::VectorXd y0 = Eigen::VectorXd::Zero(unknowns);
    if (orbit) y0(6) = c.l_o;
    follow(c, from_o, y0, opt.continuation, "homotopy",
           "homotopy in the boundary conditions");
  }
  // Stage 3 (rendezvous): from the position-free optimum along the body's orbit. Cartesian
  // shooting does not fix how many revolutions the vehicle makes before it meets the body, and
  // stages 1-2 follow paths (the linear start about O, the homotopy from O to the body's branch
  // nearest O) that can miss the cheapest: when the transfer's own drift carries the vehicle far
  // from O, meeting the body one revolution later or earlier can cost less. The position-free
  // optimum l* of the orbit transfer to the body's orbit (r* revolutions) has the body's arrival
  // branches L either side of it, with about r* + (L - l*) / 2 pi revolutions; a branch no
  // certified extremal has reached yet (within a quarter of a revolution) is reached by
  // continuation of the arrival point along the orbit from l* to L. Branches with no positive
  // revolutions (retrograde paths) are not modelled. The linear theory's l* and revolutions
  // screen the branches first, so the nonlinear orbit transfer is solved only when a branch is
  // left; and no branch is followed when the cheapest certified J is within 4 J* (in the sweep of
  // docs/VALIDATION.md every cheaper branch was found where the first stages' J was above 5 J*).
  // The quadratic estimate J* + kappa (L - l*)^2 / 2 (kappa = d2J/dl2 at l*) gates nothing: it
  // was 0.09 to 7.5 times off the J found.
  if (!orbit && opt.allow_continuation) {
    nonlinear_problem free = pb;
    free.target = transfer_target::orbit;
    auto branches = [&](double l_star, double turns_star) {
      const double ahead = std::fmod(std::fmod(c.l_body - l_star, two_pi) + two_pi, two_pi);
      const double above = l_star + ahead;  // the body's branch in [l*, l* + 2 pi)
      std::vector<std::pair<double, double>> open;  // (L, revolutions)
      for (const double L : {above, above - two_pi}) {
        const double turns = turns_star + (L - l_star) / two_pi;
        const bool found = std::any_of(tried.begin(), tried.end(), [&](const auto& e) {
          return e.status == solve::status::optimal && std::abs(e.revolutions - turns) < 0.25;
        });
        if (!found && turns > 0.0) open.emplace_back(L, turns);
      }
      return open;
    };
    const linear_start ls = solve_linear_start(free, opt);
    if (ls.status != solve::status::optimal ||
        !branches(ls.arrival_longitude, ls.revolutions).empty()) {
      const nonlinear_solution fo = solve_nonlinear(free, opt);
      work.iterations += fo.summary.iterations;
      work.evaluations += fo.summary.evaluations;
      work.continuation_steps += fo.summary.continuation_steps;
      const double l_star = c.w_target + fo.arrival_mean_anomaly;
      if (fo.summary.status != solve::status::optimal)
        stages.push_back("arrival continuation not started: the orbit transfer to the body's "
                         "orbit is " + std::string(solve::to_string(fo.summary.status)));
      else if (have() && best->cost <= 4.0 * fo.cost)
        stages.push_back("arrival continuation not needed: J = " + format_number(best->cost) +
                         " is within 4 times the position-free optimum J* = " +
                         format_number(fo.cost));
      else
        for (const auto& [L, turns] : branches(l_star, fo.revolutions)) {
          normalised at = c;
          at.l_body = L;
          // At most half a radian of arrival motion per step: longer steps let Newton slip onto
          // the extremal of another branch.
          solve::continuation_options steps = opt.continuation;
          steps.max_step = std::min(steps.max_step, 0.5 / std::abs(L - l_star));
          steps.initial_step = std::min(steps.initial_step, steps.max_step);
          follow(at, l_star, fo.p0, steps, "arrival continuation",
                 "arrival continuation along the body's orbit from the orbit transfer's optimum "
                 "(J* = " + format_number(fo.cost) + ", " + format_number(fo.revolutions) +
                     " revolutions) over " + format_number(L - l_star) + " rad (about " +
                     format_number(turns) + " revolutions)");
        }
    }
  }

  nonlinear_solution sol;
  if (best) sol = std::move(*best);
  sol.target = pb.target;
  sol.tau0 = c.tau0;
  sol.tauf = c.tf;
  sol.linear_cost = lin.cost;
  sol.stages = std::move(stages);
  sol.extremals = std::move(tried);
  solve::summary& sum = sol.summary;
  sum.iterations = work.iterations;
  sum.evaluations = work.evaluations;
  sum.continuation_steps = work.continuation_steps;
  if (!best) {
    sum.status = solve::status::not_converged;
    sum.reason = "shooting did not converge from the linear start" +
                 std::string(opt.allow_continuation ? " nor along the homotopy" : "");
  } else if (sum.status == solve::status::optimal) {
    sum.reason = std::string("indirect shooting on the inverse-square extremal from the ") +
                 (sol.continued ? "homotopy in the boundary conditions"
                                : "linear (Tschauner-Hempel) start");
    int certified = 0;
    for (const auto& e : sol.extremals) certified += e.status == solve::status::optimal;
    if (certified > 1)
      sum.reason += ", the cheapest of " + std::to_string(certified) + " certified extremals";
  }
  sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sol;
}

vec13 nonlinear_solution::point(double tau) const {
  if (!m_path) throw std::logic_error("nonlinear_solution: no trajectory (the solve failed)");
  return m_path->state(tau);
}
Eigen::Vector3d nonlinear_solution::control(double tau) const { return point(tau).segment<3>(9); }
vec6 nonlinear_solution::state(double tau) const { return point(tau).head<6>(); }
vec6 nonlinear_solution::costate(double tau) const { return point(tau).segment<6>(6); }
double nonlinear_solution::hamiltonian_at(double tau) const {
  return hamiltonian_of(point(tau).head<12>());
}

}  // namespace primer::transfer
