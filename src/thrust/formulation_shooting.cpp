#include "primer/thrust/formulation_shooting.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <type_traits>
#include <utility>

#include "primer/error.hpp"
#include "primer/ode/clocked.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/solve/nonlinear.hpp"
#include "primer/thrust/orbital_linear.hpp"
#include "primer/thrust/psi_state.hpp"

namespace primer::thrust {

const char* to_string(canonical_formulation f) {
  return f == canonical_formulation::psi_state ? "psi_state" : "orbital_linear";
}

namespace {

using vecX = Eigen::VectorXd;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// ---- the end conditions shared by the cases ---------------------------------------------------

// Bryson and Ho at b, polar formulation, seed (Mayer) multipliers of J = -r(b)
// (max_radius.hpp): u_r = 0, u_theta = r^{-1/2}, lambda_theta = 0 (3.18-3.19), lambda_mu = 0,
// lambda_r = 1 + lambda_u_theta / (2 r^{3/2}).
vecX bryson_ho_end(const polar_point& p) {
  const double r = p.x(polar::r);
  vecX F(5);
  F << p.x(polar::u_r), p.x(polar::u_theta) - 1.0 / std::sqrt(r), p.lambda(polar::theta),
      p.lambda(polar::mu), p.lambda(polar::r) - 1.0 - p.lambda(polar::u_theta) / (2.0 * r * std::sqrt(r));
  return F;
}

// The fuel problem as the shooting in F sees it: what is fixed and free (transfer_shape,
// orbit_transfer.hpp: the polar solver's own reading of the problem), the departure state, and
// where the unknowns beyond F's five initial multipliers sit in y.
struct fuel_spec {
  transfer_shape shape;
  orbit_spec departure;  // the departure orbit (departure_free: the point on it at f0 = y(i_f0))
  orbit_spec target;
  vec5 x0 = vec5::Zero();  // the departure state when it is fixed (a circle or initial_state)
  double angle = 0.0;      // theta(b) - theta(a) when fixed (3.26)
  double duration = 0.0;   // t(b) - t(a) when fixed (3.28)
  int i_end = -1;          // the free end of F's independent variable (-1: fixed)
  int i_f0 = -1;           // the departure's true anomaly (-1: fixed point)

  [[nodiscard]] vec5 departure_state(const vecX& y) const {
    return i_f0 >= 0 ? orbit_point(departure.eccentricity(), departure.k(), y(i_f0)) : x0;
  }
};

// The polar end conditions of the fuel problem (orbit_transfer.hpp, derived in docs/SEEDS.md) at
// the departure a and the arrival b, seed (Mayer) multipliers of J = -M(b) = -1 / mu(b):
//   target circle: r, u_r, u_theta fixed (the multipliers free); target ellipse: (3.14), (3.15)
//     and (3.27) at b, H0(b) - lambda_theta u_theta / r = 0 (3.24 when lambda_theta = 0);
//   lambda_mu(b) = -dJ/dmu = -1 / mu^2 (3.25 in this scale);
//   angle free: lambda_theta(b) = 0 (3.18); fixed: theta(b) - theta(a) - angle = 0 (3.26);
//   departure point free on an ellipse: (3.27) at a (3.23 when lambda_theta = 0).
// The duration's condition (H(b) = 0, 3.20, or H1(a) = 0 in its place) is F's own function: added
// by the case.
vecX polar_fuel_end(const polar_point& a, const polar_point& b, const fuel_spec& s) {
  const transfer_shape& L = s.shape;
  vecX F(5 + (L.departure_free ? 1 : 0));
  const vec5& x = b.x;
  if (L.circle_target) {
    const double rb = s.target.alpha();
    F(0) = x(polar::r) - rb;
    F(1) = x(polar::u_r);
    F(2) = x(polar::u_theta) - 1.0 / std::sqrt(rb);
  } else {
    F(0) = 0.5 * (x(polar::u_r) * x(polar::u_r) + x(polar::u_theta) * x(polar::u_theta)) - 1.0 / x(polar::r) -
           s.target.q();                                   // (3.14)
    F(1) = x(polar::r) * x(polar::u_theta) - s.target.k();  // (3.15)
    F(2) = polar_h0(x, b.lambda) - b.lambda(polar::theta) * x(polar::u_theta) / x(polar::r);  // (3.27)
  }
  const double mu = x(polar::mu);
  F(3) = b.lambda(polar::mu) + 1.0 / (mu * mu);
  F(4) = L.angle_fixed ? x(polar::theta) - a.x(polar::theta) - s.angle : b.lambda(polar::theta);
  if (L.departure_free)
    F(5) = polar_h0(a.x, a.lambda) - a.lambda(polar::theta) * a.x(polar::u_theta) / a.x(polar::r);  // (3.27) at a
  return F;
}

// ---- psi as a state (section 6) -------------------------------------------------------------

// F's departure point: the state (r, theta, mu) and velocity (u_r, u_theta) given, the unknowns
// y = (lambda_r, lambda_theta, lambda, psi, lambda_mu); u_lambda and lambda_psi by (6.3).
bool psi_departure(const vec5& x0, const vecX& y, vec10& z0) {
  const double lam = y(2), psi = y(3);
  if (!(lam > 0.0) || !y.allFinite()) return false;  // the domain of (6.2): lambda > 0
  const double s = std::sin(psi), c = std::cos(psi), ur = x0(polar::u_r), ut = x0(polar::u_theta);
  z0 << x0(polar::r), x0(polar::theta), ur * s + ut * c, psi, x0(polar::mu),  // (6.3)
      y(0), y(1), lam, lam * (ut * s - ur * c), y(4);
  return true;
}

// F's unknowns from a polar departure point with the seed's multipliers, by (6.2)-(6.3).
vecX psi_unknowns(const polar_point& p) {
  const psi_state_point q = to_psi_state(p);
  vecX y(5);
  y << q.lambda(psi_state::r), q.lambda(psi_state::theta), q.lambda(psi_state::lambda), q.x(psi_state::psi),
      q.lambda(psi_state::mu);
  return y;
}

// The arcs held by the scheduled shooting (shoot, below): the mode of each arc; the unknowns from
// `base` on are the switch values of F's independent variable. Empty: the switches are where F's
// switching function changes sign (event-located).
struct held_arcs {
  std::vector<int> modes;
  int base = 0;
};

// y = (lambda_r, lambda_theta, lambda, psi, lambda_mu), then t(b) when the duration is free
// (spec.i_end), then f0 when the departure point is free on an ellipse (spec.i_f0).
struct psi_case {
  psi_state_system system;
  vec5 x0;           // Bryson-Ho: the polar departure state
  double tf = 0.0;   // Bryson-Ho: the duration
  bool fuel = false;
  fuel_spec spec;    // fuel
  held_arcs held;

  [[nodiscard]] bool initial(const vecX& y, vec10& z0) const {
    return psi_departure(fuel ? spec.departure_state(y) : x0, y, z0);
  }
  [[nodiscard]] int end_index() const { return fuel ? spec.i_end : -1; }
  [[nodiscard]] double end(const vecX& y) const {
    return end_index() >= 0 ? y(end_index()) : (fuel ? spec.duration : tf);
  }
  [[nodiscard]] int initial_mode(const vec10& z0) const {
    // H1(a) = 0 imposed: the first burn starts at departure.
    return fuel && spec.shape.burn_at_departure ? 1 : system.mode_at(z0);
  }
  [[nodiscard]] double hamiltonian(int mode, double, const vec10& z) const { return system.hamiltonian(mode, z); }
  [[nodiscard]] polar_point to_polar_point(double t, const vec10& z, double H) const {
    return to_polar(psi_state_point{t, z.head<5>(), z.tail<5>(), H});
  }
  [[nodiscard]] vecX residual(const vec10& z0, const ode::hybrid_outcome<10>& out, const vecX&) const {
    const double Hb = system.hamiltonian(out.final_mode, out.x);
    const polar_point b = to_polar_point(out.t, out.x, Hb);
    if (!fuel) return bryson_ho_end(b);
    const polar_point a = to_polar_point(0.0, z0, system.hamiltonian(initial_mode(z0), z0));
    vecX F = polar_fuel_end(a, b, spec);
    if (spec.shape.time_free) {
      F.conservativeResize(F.size() + 1);
      // H1(a) = 0 of (6.5) (the first burn starts at departure) in place of H(b) = 0 (3.20).
      F(F.size() - 1) = spec.shape.burn_at_departure ? system.switching(z0) : Hb;
    }
    return F;
  }
  // The invariants at a step point: H, (no Lambda_t), the maximum condition (mode 1 needs H1 >= 0).
  [[nodiscard]] Eigen::Vector3d check(int mode, double s, const vec10& z) const {
    const double h1 = system.switching(z);
    return {hamiltonian(mode, s, z), 0.0, std::max(0.0, mode == 1 ? -h1 : h1)};
  }
  [[nodiscard]] double switching(int, double, const vec10& z) const { return system.switching(z); }
  [[nodiscard]] double time_of(double s, const vec10&) const { return s; }
  [[nodiscard]] bool coasting(int mode) const { return mode == 0; }
  [[nodiscard]] int mode_of(bool burn) const { return burn ? 1 : 0; }
  [[nodiscard]] bool trims_final_coast() const { return fuel && spec.shape.time_free && !spec.shape.angle_fixed; }
};

// ---- orbital linear, theta independent (section 7) ------------------------------------------

using ol_system = pmp::extremal_system<orbital_linear_model, pmp::ball_set<2>>;

ol_system make_ol_system(const rocket& engine) {
  orbital_linear_model m;
  m.c = engine.c;
  // Mayer form: no running cost (l1 = l2 = 0), time weight 0, so the engine's H is K (7.3).
  return ol_system(m, pmp::ball_set<2>{pmp::scalar_law(0.0, engine.a, 0.0, 0.0, "thrust")}, 0.0);
}

// (u_theta - z) Lambda_u_r - u_r Lambda_u_theta = K0 - Lambda_t / (z u_theta^2) (7.4): the
// transversality of a point free on an orbit of given (q, k) (docs/SEEDS.md), the image of (3.27).
double ol_orbit_transversality(const vec10& x) {
  using namespace orbital_linear;
  return (x(u_theta) - x(z)) * x(5 + u_r) - x(u_r) * x(5 + u_theta);
}

// y = (Lambda_z, Lambda_t, Lambda_u_r, Lambda_u_theta, Lambda_mu), then theta(b) when the polar
// angle is free (i_end), then f0 when the departure point is free on an ellipse (spec.i_f0).
struct ol_case {
  ol_system system;
  vec5 x0;  // Bryson-Ho: the polar departure state
  double tf = 0.0;
  bool fuel = false;
  fuel_spec spec;       // fuel
  double theta0 = 0.0;  // theta(a): F's independent variable starts at 0, theta is ignorable
  held_arcs held;

  [[nodiscard]] int end_index() const { return fuel ? spec.i_end : 5; }
  [[nodiscard]] double end(const vecX& y) const { return end_index() >= 0 ? y(end_index()) : spec.angle; }
  [[nodiscard]] bool initial(const vecX& y, vec10& z0) const {
    if (!y.allFinite() || !(end(y) > 0.0)) return false;
    const vec5 x = fuel ? spec.departure_state(y) : x0;
    const double ut = x(polar::u_theta);
    z0 << 1.0 / (x(polar::r) * ut), 0.0, x(polar::u_r), ut, x(polar::mu),  // (7.1), t(a) = 0
        y(0), y(1), y(2), y(3), y(4);
    return true;
  }
  [[nodiscard]] int initial_mode(const vec10& z0) const {
    return fuel && spec.shape.burn_at_departure ? system.law(0).piece_of(1.0) : system.mode_at(0.0, z0);
  }
  [[nodiscard]] double hamiltonian(int mode, double s, const vec10& z) const {
    return system.hamiltonian(mode, s, z);
  }
  [[nodiscard]] polar_point to_polar_point(double theta, const vec10& z, double K) const {
    polar_point p = to_polar(orbital_linear_point_of(theta, z, K));
    p.x(polar::theta) += theta0;
    return p;
  }
  // Derived in F (docs/SEEDS.md, "Shooting in the formulations of sections 6 and 7").
  [[nodiscard]] vecX residual(const vec10& z0, const ode::hybrid_outcome<10>& out, const vecX&) const {
    using namespace orbital_linear;
    const vec10& b = out.x;
    const double K = system.hamiltonian(out.final_mode, out.t, b);
    constexpr int L = 5;  // offset of Lambda in z
    if (!fuel) {
      vecX F(6);
      const double z = b(orbital_linear::z);
      F << b(u_r), b(u_theta) - z, b(t) - tf, b(L + mu), b(L + orbital_linear::z) + b(L + u_theta) + 2.0 / (z * z * z),
          K;
      return F;
    }
    const transfer_shape& S = spec.shape;
    vecX F(5 + (S.angle_fixed ? 0 : 1) + (S.departure_free ? 1 : 0));
    int k = 0;
    if (S.circle_target) {  // e = 0 in (7.10)-(7.13): z = u_theta = r_b^{-1/2}, u_r = 0
      const double zb = 1.0 / std::sqrt(spec.target.alpha());
      F(k++) = b(orbital_linear::z) - zb;
      F(k++) = b(u_r);
      F(k++) = b(u_theta) - zb;
    } else {  // k(b) = 1 / z (7.1), q(b) = (u_r^2 + u_theta^2) / 2 - z u_theta, and their transversality
      F(k++) = b(orbital_linear::z) - 1.0 / spec.target.k();
      F(k++) = 0.5 * (b(u_r) * b(u_r) + b(u_theta) * b(u_theta)) - b(orbital_linear::z) * b(u_theta) - spec.target.q();
      F(k++) = ol_orbit_transversality(b);
    }
    const double m = b(mu);
    F(k++) = b(L + mu) + 1.0 / (m * m);  // Lambda_mu(b) = -dJ/dmu
    if (!S.angle_fixed) F(k++) = K;      // theta(b) free: K(b) = 0 (lambda_theta = -K = 0, 3.18)
    if (S.time_free)
      // Lambda_t(b) = 0 (t(b) free; H = -Lambda_t, 3.20), or sigma(a) = 0 in its place (the first
      // burn starts at departure).
      F(k++) = S.burn_at_departure ? system.switching(0.0, z0)(0) : b(L + t);
    else
      F(k++) = b(t) - spec.duration;  // (3.28): t is a state
    if (S.departure_free) F(k++) = ol_orbit_transversality(z0);
    return F;
  }
  [[nodiscard]] Eigen::Vector3d check(int mode, double s, const vec10& z) const {
    return {hamiltonian(mode, s, z), z(5 + orbital_linear::t), system.max_condition_violation(mode, s, z)};
  }
  [[nodiscard]] double switching(int, double s, const vec10& z) const { return system.switching(s, z)(0); }
  [[nodiscard]] double time_of(double, const vec10& z) const { return z(orbital_linear::t); }
  [[nodiscard]] bool coasting(int mode) const { return mode == system.law(0).piece_of(-1.0); }
  [[nodiscard]] int mode_of(bool burn) const { return system.law(0).piece_of(burn ? 1.0 : -1.0); }
  [[nodiscard]] bool trims_final_coast() const { return fuel && spec.shape.time_free && !spec.shape.angle_fixed; }
};

// The theta at which t reaches t1 on the flow of F's initial mode from the unknowns y (their
// theta(b) unused), at rtol 1e-10: the free end of the independent variable for a start.
double theta_at_time(const ol_case& c, const vecX& y, double t1) {
  vec10 z0;
  vecX y1 = y;
  y1(5) = 1.0;
  if (!c.initial(y1, z0)) return nan;
  const int mode = c.initial_mode(z0);
  auto rhs = [&](double s, const vec10& z, vec10& dz) { dz = c.system.rhs(mode, s, z); };
  ode::options o;
  o.rtol = o.atol = 1e-10;
  const std::array<ode::event<10>, 1> events{
      ode::event<10>{[t1](double, const vec10& z) { return z(orbital_linear::t) - t1; }, ode::direction::rising}};
  const double theta_max = 8.0 * (t1 * z0(orbital_linear::z) * z0(orbital_linear::u_theta) * z0(orbital_linear::u_theta) + 1.0);
  const auto end = ode::integrate<10>(rhs, 0.0, z0, theta_max, o, events);
  return end.status == ode::status::event ? end.t : nan;
}

// F's five initial multipliers from a polar departure point with the seed's multipliers, by (7.2).
vecX ol_unknowns(const polar_point& p) {
  const orbital_linear_point o = to_orbital_linear(p);
  vecX y(5);
  y << o.Lambda_z, o.Lambda_t, o.Lambda_u_r, o.Lambda_u_theta, o.Lambda_mu;
  return y;
}

// y with the values v appended.
vecX append(const vecX& y, std::initializer_list<double> v) {
  vecX out(y.size() + static_cast<Eigen::Index>(v.size()));
  out << y, Eigen::Map<const vecX>(v.begin(), static_cast<Eigen::Index>(v.size()));
  return out;
}

// ---- the shooting, one mechanism for every case ----------------------------------------------

// Steps at most `fraction` of the span (0: free): a burn or a coast shorter than a step would be
// missed (the guards are looked at step ends). Bryson-Ho: free in the Newton stage at rtol 1e-10
// (no switch is expected; about 15 steps instead of 32 or more), 1/32 at 1e-13 and in the evidence,
// as the polar solver's, where a coast would show and is reported; fuel 1/128 throughout (a = 1:
// the second burn spans 1/80 of the transfer angle).
ode::hybrid_options propagation(double rtol, bool keep, double fraction) {
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = rtol;
  o.max_switches = 50;
  o.max_step_fraction = fraction;
  o.keep_trajectory = keep;
  return o;
}

template <class Case>
bool propagate(const Case& c, const vecX& y, double rtol, bool keep, vec10& z0, ode::hybrid_outcome<10>& out) {
  // A trial with the end of the independent variable at or before its start is a failed evaluation
  // (a trial step of Powell's method to psi_state's t(b) = -1.2e7 ran the flow backwards before
  // failing: the shot to the ellipse 1.8 x 1.4 took 1.7 s, 0.26 s with this check, measured).
  if (!c.initial(y, z0) || !(c.end(y) > 0.0)) return false;
  const ode::hybrid_options o = propagation(rtol, keep, c.fuel ? 1.0 / 128 : (rtol >= 1e-10 ? 0.0 : 1.0 / 32));
  const double end = c.end(y);
  const auto& held = c.held;
  if (held.modes.empty()) {
    out = ode::propagate(c.system, c.initial_mode(z0), 0.0, z0, end, o);
  } else {
    // The arcs held: the switch values increasing inside (0, end), each one reached.
    const int m = static_cast<int>(held.modes.size()) - 1;
    double prev = 0.0;
    for (int k = 0; k <= m; ++k) {
      const double sk = k < m ? y(held.base + k) : end;
      if (!(sk > prev)) return false;
      prev = sk;
    }
    using sys_type = std::decay_t<decltype(c.system)>;
    // F's system with its switches at the held values of the independent variable (the scheduled
    // shooting, below).
    const ode::clocked<sys_type> sys(c.system, held.modes,
                                     std::vector<double>(y.data() + held.base, y.data() + held.base + m));
    out = ode::propagate(sys, held.modes.front(), 0.0, z0, end, o);
    if (static_cast<int>(out.switches.size()) != m) return false;
  }
  return out.status == ode::status::completed && out.x.allFinite();
}

// F's shooting function: the case's end conditions, and with the arcs held the switching function
// at each switch (the scheduled shooting's switching conditions).
template <class Case>
vecX shooting_function(const Case& c, const vec10& z0, const ode::hybrid_outcome<10>& out, const vecX& y) {
  vecX F = c.residual(z0, out, y);
  if (c.held.modes.empty()) return F;
  const Eigen::Index n = F.size();
  F.conservativeResize(n + static_cast<Eigen::Index>(out.switches.size()));
  for (std::size_t k = 0; k < out.switches.size(); ++k) {
    const auto& sw = out.switches[k];
    F(n + static_cast<Eigen::Index>(k)) = c.switching(sw.from, sw.t, sw.x);
  }
  return F;
}

template <class Case>
bool residual(const Case& c, const vecX& y, double rtol, vecX& F) {
  vec10 z0;
  ode::hybrid_outcome<10> out;
  try {
    if (!propagate(c, y, rtol, false, z0, out)) return false;
    F = shooting_function(c, z0, out, y);
  } catch (const input_error&) {  // a map left its domain (lambda <= 0, u_theta <= 0)
    return false;
  }
  return F.allFinite();
}

// The Jacobian of F's shooting function by central differences of F's own propagation (the
// propagation error, ~rtol, over the step 1e-6 leaves it accurate to ~1e-7 at rtol 1e-13: it only
// sets Newton's rate, not the root).
template <class Case>
bool jacobian(const Case& c, const vecX& y, double rtol, int rows, Eigen::MatrixXd& J) {
  J.resize(rows, y.size());
  for (int j = 0; j < y.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(y(j)));
    vecX yp = y, ym = y, Fp, Fm;
    yp(j) += h;
    ym(j) -= h;
    if (!residual(c, yp, rtol, Fp) || !residual(c, ym, rtol, Fm)) return false;
    J.col(j) = (Fp - Fm) / (2.0 * h);
  }
  return true;
}

// Damped Newton (as max_radius.cpp's fast path): the full step when it lowers |F|, else halved
// up to 12 times, a step whose propagation fails (a map leaving its domain, r or u_theta
// collapsing) counting as no decrease (solve::solve_nonlinear's dogleg stops at the first iterate
// it cannot evaluate: from the automatic start of psi_state its first step takes lambda < 0).
struct newton_result {
  bool converged = false;
  vecX y;
  double norm = std::numeric_limits<double>::infinity();
  int iterations = 0, evaluations = 0;
  std::string failure;
};
template <class Case>
newton_result newton(const Case& c, const vecX& y0, double rtol, double tolerance, int max_iterations) {
  newton_result r;
  r.y = y0;
  vecX F;
  ++r.evaluations;
  if (!residual(c, r.y, rtol, F)) {
    r.failure = "the start cannot be propagated";
    return r;
  }
  r.norm = F.norm();
  Eigen::MatrixXd J;
  while (r.norm > tolerance) {
    if (r.iterations == max_iterations) {
      r.failure = "max_iterations";
      return r;
    }
    ++r.iterations;
    r.evaluations += 2 * static_cast<int>(y0.size());
    if (!jacobian(c, r.y, rtol, static_cast<int>(F.size()), J)) {
      r.failure = "the Jacobian's propagations failed";
      return r;
    }
    const vecX step = J.colPivHouseholderQr().solve(F);
    double lambda = 1.0;
    bool moved = false;
    vecX yt, Ft;
    for (int k = 0; k < 12 && !moved; ++k, lambda *= 0.5) {
      yt = r.y - lambda * step;
      ++r.evaluations;
      moved = residual(c, yt, rtol, Ft) && Ft.norm() < (1.0 - 1e-4 * lambda) * r.norm;
    }
    if (!moved) {
      r.failure = "no decrease along the Newton step";
      return r;
    }
    r.y = yt;
    F = Ft;
    r.norm = F.norm();
  }
  r.converged = true;
  return r;
}

// Damped Newton from each start in turn: first at rtol 1e-10 to |F| <= 1e-7,
// then at rtol 1e-13 to |F| <= 1e-10 (the boundary residual); the first start that
// converges wins. Then the evidence propagation (rtol 1e-13, dense output) and its checks.
// A start of the shooting: F's unknowns, and when it comes with its arcs (the converged polar
// solution), their throttle (1 burn, 0 coast) and the switch values of F's independent variable.
struct start {
  std::string name;
  vecX y;
  std::vector<int> arcs = {};
  std::vector<double> switches = {};
};

// The arcs of the event-located propagation of y held (c.held), the unknowns v = y and the switch
// values after it. Arcs shorter than 1e-9 of the span (a relight grazing an end, where the
// switching function is met to rounding) are merged into their neighbours; with the duration and
// the angle free a final coast runs on the target orbit, where the transfer has ended, and is left
// out (the end moved to the last cutoff), as in the polar solver's schedule_of.
template <class Case>
bool hold_arcs(Case& c, const vecX& y, vecX& v) {
  vec10 z0;
  ode::hybrid_outcome<10> fl;
  if (!propagate(c, y, 1e-13, false, z0, fl)) return false;
  const double tol = 1e-9 * (1.0 + std::abs(fl.t));
  std::vector<int> modes{c.initial_mode(z0)};
  std::vector<double> times;
  for (const auto& sw : fl.switches) {
    if (sw.t - (times.empty() ? 0.0 : times.back()) <= tol) {
      if (times.empty()) {
        modes.back() = sw.to;
      } else {
        times.pop_back();
        modes.pop_back();
      }
      continue;
    }
    times.push_back(sw.t);
    modes.push_back(sw.to);
  }
  while (!times.empty() && fl.t - times.back() <= tol) {
    times.pop_back();
    modes.pop_back();
  }
  vecX yy = y;
  if (c.trims_final_coast() && c.coasting(modes.back()) && !times.empty()) {
    yy(c.end_index()) = times.back();
    times.pop_back();
    modes.pop_back();
  }
  if (times.empty()) return false;
  c.held = {modes, static_cast<int>(yy.size())};
  v.resize(yy.size() + static_cast<Eigen::Index>(times.size()));
  v << yy, Eigen::Map<const vecX>(times.data(), static_cast<Eigen::Index>(times.size()));
  return true;
}

// The largest violation of the maximum condition over the step points of y's propagation at rtol
// 1e-13 (NaN when it fails).
template <class Case>
double max_condition_violation(const Case& c, const vecX& y) {
  vec10 z0;
  ode::hybrid_outcome<10> fl;
  if (!propagate(c, y, 1e-13, true, z0, fl)) return nan;
  double v = 0.0;
  for (const auto& seg : fl.segments)
    for (const auto& st : seg.trajectory.steps()) v = std::max(v, c.check(seg.mode, st.t, st.x)(2));
  return v;
}

template <class Case>
void shoot(const Case& c0, const std::vector<start>& starts, formulation_shot& out) {
  const auto clock = std::chrono::steady_clock::now();
  Case c = c0;  // c.held set when the solution is the scheduled shooting's
  solve::summary& sum = out.summary;
  constexpr double tight = 1e-13;
  bool converged = false;
  vecX y;
  std::string why;
  const std::string in = std::string("shooting in ") + to_string(out.formulation) + " from ";
  // Fuel: after the first start that converges, the last one (the converged polar solution mapped
  // into F) is shot too and the extremal of F that spends less propellant is kept (two starts may
  // reach different extremals: measured, the unit circle to the ellipse 1.8 x 1.4 in the duration
  // 5.8, orbital_linear from the impulsive start, 2.5e-3 more propellant).
  double best_mu = std::numeric_limits<double>::infinity();
  auto accept = [&](const Case& cc, const vecX& yy, const std::string& name) {
    vec10 z0;
    ode::hybrid_outcome<10> fl;
    const double mu = c.fuel && propagate(cc, yy, tight, false, z0, fl) ? fl.x(4) : 0.0;  // mu: index 4 in F
    if (converged && !(mu < best_mu - 1e-9)) return;  // the same extremal to the solve's accuracy
    if (converged)
      out.stages.push_back("kept this one: less propellant (mu(b) " + format_number(mu) + " against " +
                           format_number(best_mu) + ")");
    best_mu = mu;
    out.start = name;
    converged = true;
    c = cc;
    y = yy;
  };
  for (std::size_t is = 0; is < starts.size(); ++is) {
    if (converged && (!c0.fuel || is + 1 < starts.size())) continue;
    const auto& [name, y0, arcs, switches] = starts[is];
    // Powell's hybrid method (solve/nonlinear.hpp) first; where it stops (it cannot step past an
    // iterate it fails to evaluate), the damped Newton iteration from the same start.
    std::string method = "Powell's hybrid method";
    solve::nonlinear_options coarse;
    coarse.tolerance = 1e-7;
    coarse.max_iterations = 60;
    coarse.step_bound = 1.0;  // the default 10 steps psi_state's start out of lambda > 0 (measured)
    const auto pw = solve::solve_nonlinear(
        [&c0](const vecX& yy, vecX& F, Eigen::MatrixXd* J) {
          return residual(c0, yy, 1e-10, F) && (!J || jacobian(c0, yy, 1e-10, static_cast<int>(F.size()), *J));
        },
        y0, coarse);
    sum.iterations += pw.iterations;
    sum.evaluations += pw.evaluations + 2 * pw.iterations * static_cast<int>(y0.size());
    newton_result r1;
    if (pw.status == solve::nonlinear_status::converged) {
      r1.converged = true;
      r1.y = pw.y;
      r1.iterations = pw.iterations;
    } else {
      method = std::string("Powell's hybrid method ") + solve::to_string(pw.status) + ", then damped Newton";
      r1 = newton(c0, y0, 1e-10, 1e-7, 40);
      sum.iterations += r1.iterations;
      sum.evaluations += r1.evaluations;
    }
    newton_result r2;
    if (r1.converged) {
      // Refinement at rtol 1e-13 towards 1e-11, accepted at 1e-10 (the boundary residual).
      r2 = newton(c0, r1.y, tight, 1e-11, 5);
      if (!r2.converged && r2.norm <= 1e-10) r2.converged = true;
      sum.iterations += r2.iterations;
      sum.evaluations += r2.evaluations;
      out.stages.push_back(in + name + ": " + method + ", " + std::to_string(r1.iterations) +
                           " Jacobians at rtol 1e-10; damped Newton at rtol 1e-13, " + std::to_string(r2.iterations) +
                           " iterations" +
                           (r2.converged ? "" : " (" + r2.failure + " at |F| = " + format_number(r2.norm) + ")"));
      if (r2.converged) {
        accept(c0, r2.y, name);
        continue;
      }
      why = name + ": refinement " + r2.failure + " at |F| = " + format_number(r2.norm);
    } else {
      why = name + ": " + method + ": " + r1.failure + " at |F| = " + format_number(r1.norm);
      out.stages.push_back(in + why);
      r2 = r1;
    }
    // The event-located shooting stalls on its rounding floor where the switching function grazes
    // its threshold (high thrust: one ulp of the initial multipliers moves the burn ends, located
    // where the function crosses zero at a small rate; orbit_transfer.hpp), or its difference
    // Jacobian loses a burn. From an iterate near a root (|F| <= 1e-3), the arcs the events find
    // there held, the switch values as unknowns and the switching conditions as equations (the
    // terminal conditions then depend on the switch values with a gain ~a, the floor drops); kept
    // if the held arcs satisfy the maximum condition.
    // A start that comes with its arcs (the polar solution's) is held on those, from the start.
    Case sc = c0;
    vecX v;
    if (!arcs.empty()) {
      sc.held.base = static_cast<int>(y0.size());
      for (const int burn : arcs) sc.held.modes.push_back(c0.mode_of(burn == 1));
      std::vector<double> sw = switches;
      vecX yy = y0;
      if (c0.trims_final_coast() && arcs.back() == 0 && !sw.empty()) {  // ends at its last cutoff
        yy(c0.end_index()) = sw.back();
        sw.pop_back();
        sc.held.modes.pop_back();
      }
      v.resize(yy.size() + static_cast<Eigen::Index>(sw.size()));
      v << yy, Eigen::Map<const vecX>(sw.data(), static_cast<Eigen::Index>(sw.size()));
    } else if (!(r2.norm <= 1e-3) || !hold_arcs(sc, r2.y, v)) {
      continue;
    }
    newton_result r3 = newton(sc, v, tight, 1e-11, 12);
    if (!r3.converged && r3.norm <= 1e-10) r3.converged = true;
    sum.iterations += r3.iterations;
    sum.evaluations += r3.evaluations;
    const double violation = r3.converged ? max_condition_violation(sc, r3.y) : nan;
    out.stages.push_back(in + name + ": the " + std::to_string(sc.held.modes.size()) +
                         (arcs.empty() ? " arcs found there held" : " arcs of the polar solution held") +
                         ", switch values as unknowns (scheduled shooting) at rtol 1e-13, " +
                         std::to_string(r3.iterations) + " iterations" +
                         (r3.converged ? ", maximum condition violated by " + format_number(violation)
                                       : " (" + r3.failure + " at |F| = " + format_number(r3.norm) + ")"));
    if (r3.converged && violation <= 1e-9) {
      accept(sc, r3.y, name);
      continue;
    }
    why += "; scheduled: " + (r3.converged ? "the held arcs violate the maximum condition by " + format_number(violation)
                                           : r3.failure + " at |F| = " + format_number(r3.norm));
  }
  auto finish = [&](solve::status st, std::string reason) {
    sum.status = st;
    sum.reason = std::move(reason);
    sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
  };
  if (!converged) return finish(solve::status::not_converged, "no start converged (" + why + ")");
  // The evidence: the root's propagation at rtol 1e-13 with its dense output.
  vec10 z0;
  if (!propagate(c, y, tight, true, z0, out.flow))
    return finish(solve::status::not_converged, "the evidence propagation failed");
  // Fuel with the duration and the angle free: a coast on the target orbit after the last burn
  // changes nothing the end conditions see (its q and k, H0, lambda_theta, lambda_mu are constant
  // there), so the roots form a family and Newton may stop on any member. The member reported is
  // the one that arrives at the end of the last burn (as the polar solver's): the end moved back
  // to the last cutoff, the evidence propagated again.
  if (c.held.modes.empty() && c.trims_final_coast() && !out.flow.switches.empty() &&
      c.coasting(out.flow.final_mode)) {
    const auto& last = out.flow.switches.back();
    if (std::abs(out.flow.t - last.t) > 1e-9 * (1.0 + std::abs(out.flow.t))) {
      y(c.end_index()) = last.t;
      out.stages.push_back("end moved back from a coast on the target orbit to the last cutoff (s = " +
                           format_number(last.t) + ")");
      if (!propagate(c, y, tight, true, z0, out.flow))
        return finish(solve::status::not_converged, "the evidence propagation failed");
    }
  }
  out.unknowns = y;
  out.boundary_residuals = shooting_function(c, z0, out.flow, y);
  sum.residual_norm = out.boundary_residuals.norm();
  const Eigen::Vector3d first = c.check(out.flow.segments.front().mode, 0.0, z0);
  out.hamiltonian = first(0);
  out.lambda_t = first(1);
  for (const auto& seg : out.flow.segments)
    for (const auto& st : seg.trajectory.steps()) {
      const Eigen::Vector3d k = c.check(seg.mode, st.t, st.x);
      out.hamiltonian_drift = std::max(out.hamiltonian_drift, std::abs(k(0) - first(0)));
      out.lambda_t_drift = std::max(out.lambda_t_drift, std::abs(k(1) - first(1)));
      sum.max_condition_violation = std::max(sum.max_condition_violation, k(2));
    }
  sum.hamiltonian_drift = out.hamiltonian_drift;
  // A guard reaching zero at an end is the end of the arc, not a switch: with the duration and the
  // angle free the fuel burns end where the switching function vanishes (H0 = 0 on a circle with
  // lambda_theta = 0, so H = a mu H1^+ = 0), and the event may be located a rounding short of it.
  const double end_tol = 1e-9 * (1.0 + std::abs(out.flow.t));
  for (const auto& sw : out.flow.switches) {
    if (std::abs(sw.t - out.flow.t) <= end_tol || std::abs(sw.t) <= end_tol) continue;
    out.switch_times.push_back(c.time_of(sw.t, sw.x));
    sum.switching_residual = std::max(sum.switching_residual, std::abs(c.switching(sw.from, sw.t, sw.x)));
  }
  // The burns from the modes of the segments (mu is the fifth state in every formulation).
  for (const auto& seg : out.flow.segments) {
    const auto& tr = seg.trajectory;
    if (c.coasting(seg.mode) || tr.steps().empty() || !(tr.t_end() > tr.t_begin())) continue;
    const vec10 xa = tr.steps().front().x, xb = tr.x_end();
    const burn bu{c.time_of(tr.t_begin(), xa), c.time_of(tr.t_end(), xb), out.c * std::log(xb(4) / xa(4))};
    if (!out.burns.empty() && std::abs(out.burns.back().end - bu.start) < 1e-14) {
      out.burns.back().end = bu.end;  // one arc split by a step boundary
      out.burns.back().delta_v += bu.delta_v;
    } else {
      out.burns.push_back(bu);
    }
  }
  const polar_point b = c.to_polar_point(out.flow.t, out.flow.x, c.hamiltonian(out.flow.final_mode, out.flow.t, out.flow.x));
  out.final_radius = b.x(polar::r);
  out.final_mass = 1.0 / b.x(polar::mu);
  out.duration = b.t;
  out.polar_angle = b.x(polar::theta) - c.to_polar_point(0.0, z0, out.hamiltonian).x(polar::theta);
  out.lambda_theta = b.lambda(polar::theta);
  if (!(sum.residual_norm <= 1e-10))
    return finish(solve::status::not_converged,
                  "boundary residual " + format_number(sum.residual_norm) + " > 1e-10 on the evidence propagation");
  // Held arcs must still be those of the maximum principle (the switching function's sign on each).
  if (!c.held.modes.empty() && !(sum.max_condition_violation <= 1e-9))
    return finish(solve::status::not_converged, "the arcs held violate the maximum condition by " +
                                                    format_number(sum.max_condition_violation));
  finish(solve::status::optimal, std::string("indirect shooting in the ") + to_string(out.formulation) +
                                     " formulation (its own equations and end conditions)");
}

// The polar answer's comparison, after the shot.
void compare(formulation_shot& s, solve::status polar_status, double polar_cost) {
  s.polar_status = polar_status;
  s.polar_cost = polar_cost;
  s.cost_difference = s.summary.status == solve::status::optimal ? s.cost - polar_cost : nan;
}

// The polar solver's impulsive start (orbit_transfer.hpp, impulsive_burn) in the Mayer scale of
// J = -M(b): |lambda_u| = M(b) / c and lambda_mu = -M(b) at the start of the first burn, so that
// H1 = 0 there; its multipliers put at F's departure state (the point on the departure orbit where
// the first burn starts when that point is free, f0 as the polar solver's start; the fixed point
// otherwise). Duration: the half ellipse plus half the two burns; polar angle: pi plus the angles
// of the half burns at the two apses.
struct polar_guess {
  polar_point departure;
  double duration = 0.0, polar_angle = 0.0, f0 = 0.0;
};
polar_guess impulsive_start(const orbit_transfer_problem& pb, const fuel_spec& spec, double margin) {
  const orbit_spec from = departure_orbit(pb);
  const impulsive_burn_start b = impulsive_burn(from, pb.target_orbit, pb.engine.a, pb.engine.c, margin, costate_scale::mayer);
  const double r0 = b.transfer.r_dep, rb = b.transfer.r_arr;
  polar_guess g;
  g.departure = b.start;  // lambda_mu = -M(b): H1 = 0 at departure
  g.departure.t = 0.0;
  if (spec.shape.departure_free) {
    const double k0 = from.k();
    g.f0 = std::atan2(b.start.x(polar::u_r) * k0, b.start.x(polar::u_theta) * k0 - 1.0);
    if (g.f0 > b.apse_true_anomaly + 3.141592653589793) g.f0 -= 2.0 * 3.141592653589793;
  }
  g.departure.x = spec.departure_state(vecX::Constant(std::max(spec.i_f0 + 1, 1), g.f0));
  g.duration = b.duration;
  g.polar_angle = 3.141592653589793 + 0.5 * b.first_burn / (r0 * std::sqrt(r0)) +
                  0.5 * b.second_burn / (rb * std::sqrt(rb));
  return g;
}

// The converged polar solution at F's departure with the seed's Mayer multipliers of J = -M(b)
// from the engine's Lagrange costate: lambda = p - e_mu / mu^2 (orbit_transfer.hpp). When the
// first burn is imposed at departure and the polar solution starts with a coast on the departure
// circle (a member of the departure-coast family, orbit_transfer.hpp), F's departure is its first
// relight, the rest shifted in t and theta (both ignorable).
polar_guess polar_solution_start(const orbit_transfer_solution& ps, const fuel_spec& spec, double& ts) {
  ts = spec.shape.burn_at_departure && !ps.burns.empty() ? ps.burns.front().start : 0.0;
  const Eigen::Matrix<double, 10, 1> zs = ps.extremal.flow.state(ts);
  polar_guess g;
  g.departure.x = zs.head<5>();
  g.departure.lambda = zs.tail<5>();
  g.departure.lambda(polar::mu) -= 1.0 / (g.departure.x(polar::mu) * g.departure.x(polar::mu));
  g.polar_angle = ps.polar_angle - (g.departure.x(polar::theta) - ps.x0(polar::theta));
  g.departure.x(polar::theta) = ps.x0(polar::theta);
  g.departure.H = ps.checks.hamiltonian;  // the engine's H is the Mayer one (H = -Lambda_t in 7.2)
  g.duration = ps.duration - ts;
  g.f0 = ps.departure_true_anomaly;
  if (ts > 0.0 && spec.shape.departure_free) {  // the relight's true anomaly on the departure orbit
    const double k = spec.departure.k();
    g.f0 = std::atan2(g.departure.x(polar::u_r) * k, g.departure.x(polar::u_theta) * k - 1.0);
  }
  return g;
}

}  // namespace

formulation_shot shoot_max_radius(const max_radius_problem& problem, canonical_formulation f) {
  problem.validate();
  max_radius_problem polar_problem = problem;
  polar_problem.formulation = formulation::polar;
  const max_radius_solution ps = solve_max_radius(polar_problem);
  formulation_shot out;
  out.formulation = f;
  out.c = problem.engine.c;
  const double r0 = problem.r0, tf = problem.tf;
  const vec5 x0{r0, 0.0, 0.0, 1.0 / std::sqrt(r0), 1.0};
  // The polar solver's automatic start: the adjoint along the uncontrolled circle from
  // lambda(t_f) = e_r (engine p(t_f) = 0 with lambda = p + e_r), by the closed-form coast (7.9-7.24).
  polar_point end_on_circle;
  end_on_circle.t = tf;
  end_on_circle.x = vec5{r0, tf / std::pow(r0, 1.5), 0.0, 1.0 / std::sqrt(r0), 1.0};
  end_on_circle.lambda = vec5::Unit(polar::r);
  end_on_circle.H = polar_h0<double>(end_on_circle.x, end_on_circle.lambda);
  const polar_point automatic = coast_at(coast_elements_of(end_on_circle), 0.0);
  std::vector<start> starts;
  const bool polar_ok = ps.summary.status == solve::status::optimal;
  const std::string auto_name = "the polar solver's automatic start (adjoint along the circle) mapped into F";
  const std::string polar_name = "the converged polar solution mapped into F";
  auto mapped = [&](const std::string& name, auto&& map) {
    try {
      starts.emplace_back(name, map());
    } catch (const input_error& e) {
      out.stages.push_back(name + ": not in F's domain (" + e.what() + ")");
    }
  };
  if (f == canonical_formulation::psi_state) {
    const psi_case c{psi_state_system{problem.engine}, x0, tf, false, {}, {}};
    mapped(auto_name, [&] { return psi_unknowns(automatic); });
    if (polar_ok) mapped(polar_name, [&] { return psi_unknowns(polar_at(ps, 0.0)); });
    shoot(c, starts, out);
  } else {
    const ol_case c{make_ol_system(problem.engine), x0, tf, false, {}, 0.0, {}};
    // theta(b) of the automatic start from F's own flow: where t reaches t_f (7.6).
    mapped(auto_name, [&] {
      const vecX y = append(ol_unknowns(automatic), {1.0});
      return append(y.head<5>(), {theta_at_time(c, y, tf)});
    });
    if (polar_ok) mapped(polar_name, [&] { return append(ol_unknowns(polar_at(ps, 0.0)), {polar_at(ps, tf).x(polar::theta)}); });
    shoot(c, starts, out);
  }
  out.cost = out.final_radius;
  compare(out, ps.summary.status, ps.final_radius);
  return out;
}

formulation_shot shoot_fuel(const orbit_transfer_problem& problem, canonical_formulation f) {
  problem.validate();
  const std::string in = std::string("formulation ") + to_string(f);
  if (problem.criterion != transfer_criterion::fuel)
    throw_input_error("limited_thrust", "criterion", "'fuel' or 'final_radius' for " + in, "'energy'");
  const bool psi = f == canonical_formulation::psi_state;
  // The problem as the polar solver reads it, and F's unknowns beyond its five multipliers:
  // psi_state t(b) (duration free), orbital_linear theta(b) (angle free); then f0.
  fuel_spec spec;
  spec.shape = shape_of(problem);
  spec.departure = departure_orbit(problem);
  spec.target = problem.target_orbit;
  if (problem.initial_state) {
    const departure_state& d = *problem.initial_state;
    spec.x0 << d.r, d.theta, d.u_r, d.u_theta, 1.0;
  } else {
    spec.x0 = orbit_point(0.0, problem.initial_orbit.k(), 0.0);
  }
  spec.angle = problem.polar_angle.value_or(0.0);
  spec.duration = problem.duration.value_or(0.0);
  int size = 5;
  if (psi ? spec.shape.time_free : !spec.shape.angle_fixed) spec.i_end = size++;
  if (spec.shape.departure_free) spec.i_f0 = size++;

  const orbit_transfer_solution ps = solve_orbit_transfer(problem);
  formulation_shot out;
  out.formulation = f;
  out.c = problem.engine.c;
  out.theta0 = psi ? 0.0 : spec.x0(polar::theta);
  std::vector<start> starts;
  auto to_unknowns = [&](const polar_guess& g) {
    vecX y = psi ? psi_unknowns(g.departure) : ol_unknowns(g.departure);
    if (spec.i_end >= 0) y = append(y, {psi ? g.duration : g.polar_angle});
    if (spec.i_f0 >= 0) y = append(y, {g.f0});
    return y;
  };
  for (const double margin : {0.02, 0.05}) {
    const std::string name = "the impulsive start with delta-v margin " + format_number(margin) + " mapped into F";
    try {
      starts.emplace_back(name, to_unknowns(impulsive_start(problem, spec, margin)));
    } catch (const input_error& e) {
      out.stages.push_back(name + ": not in F's domain (" + e.what() + ")");
    }
  }
  if (ps.summary.status == solve::status::optimal) {
    double ts = 0.0;
    const polar_guess g = polar_solution_start(ps, spec, ts);
    // Its arcs (the burns) in F's independent variable from F's departure: t - ts (psi_state) or
    // theta(t) - theta(ts) (orbital_linear), for the scheduled shooting where the event-located
    // one fails.
    std::vector<int> arcs;
    std::vector<double> switches;
    const double tol = 1e-9 * (1.0 + ps.duration), theta_s = ps.extremal.flow.state(ts)(polar::theta);
    auto at = [&](double t) { return psi ? t - ts : ps.extremal.flow.state(t)(polar::theta) - theta_s; };
    for (const burn& bu : ps.burns) {
      if (bu.start > ts + tol) {
        if (arcs.empty()) arcs.push_back(0);
        switches.push_back(at(bu.start));
      }
      arcs.push_back(1);
      if (bu.end < ps.duration - tol) {
        switches.push_back(at(bu.end));
        arcs.push_back(0);
      }
    }
    try {
      starts.push_back({"the converged polar solution mapped into F" +
                            (ts > 0.0 ? " from its first relight (t = " + format_number(ts) + ")" : std::string()),
                        to_unknowns(g), arcs, switches});
    } catch (const input_error& e) {
      out.stages.push_back(std::string("the polar solution not mapped into F: ") + e.what());
    }
  }
  if (psi) {
    const psi_case c{psi_state_system{problem.engine}, vec5::Zero(), 0.0, true, spec, {}};
    shoot(c, starts, out);
  } else {
    const ol_case c{make_ol_system(problem.engine), vec5::Zero(), 0.0, true, spec, out.theta0, {}};
    shoot(c, starts, out);
  }
  if (starts.empty())
    out.summary.reason = "no start: the polar solver did not converge (" + ps.summary.reason + ")";
  if (spec.i_f0 >= 0 && out.unknowns.size() > spec.i_f0) out.departure_true_anomaly = out.unknowns(spec.i_f0);
  out.cost = 1.0 - out.final_mass;
  compare(out, ps.summary.status, ps.cost);
  return out;
}

polar_point polar_at(const formulation_shot& s, double t) {
  const auto& fl = s.flow;
  if (s.formulation == canonical_formulation::psi_state) {
    const vec10 z = fl.state(t);
    return to_polar(psi_state_point{t, z.head<5>(), z.tail<5>(), s.hamiltonian});
  }
  // theta of t: t(theta) increases (7.6: dt/dtheta = 1 / (z u_theta^2) > 0); bisection.
  double lo = 0.0, hi = fl.t;
  for (int k = 0; k < 80 && hi - lo > 1e-15 * (1.0 + fl.t); ++k) {
    const double mid = 0.5 * (lo + hi);
    (fl.state(mid)(orbital_linear::t) < t ? lo : hi) = mid;
  }
  const double theta = 0.5 * (lo + hi);
  polar_point p = to_polar(orbital_linear_point_of(theta, fl.state(theta), s.hamiltonian));
  p.x(polar::theta) += s.theta0;
  p.t = t;
  return p;
}

}  // namespace primer::thrust
