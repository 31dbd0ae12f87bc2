#include "primer/thrust/formulation_shooting.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "primer/error.hpp"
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

// Arrival on the circle rb with the polar angle and the duration free, Mayer cost J = -M(b) =
// -1 / mu(b) (orbit_transfer.hpp: (r, u_r, u_theta) fixed, the multipliers free; lambda_theta = 0,
// (3.18); lambda_mu(b) = -dJ/dmu = -1 / mu^2, the engine's scale, eq. 3.25's analogue).
vecX circle_fuel_end(const polar_point& p, double rb) {
  const double mu = p.x(polar::mu);
  vecX F(5);
  F << p.x(polar::r) - rb, p.x(polar::u_r), p.x(polar::u_theta) - 1.0 / std::sqrt(rb),
      p.lambda(polar::theta), p.lambda(polar::mu) + 1.0 / (mu * mu);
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

struct psi_case {
  psi_state_system system;
  vec5 x0;               // polar departure state
  double tf = 0.0;       // fixed duration (Bryson-Ho); 0: free, the last unknown
  double rb = 0.0;       // fuel: the target circle
  bool fuel = false;

  [[nodiscard]] bool initial(const vecX& y, vec10& z0) const { return psi_departure(x0, y, z0); }
  [[nodiscard]] double end(const vecX& y) const { return fuel ? y(5) : tf; }
  [[nodiscard]] int initial_mode(const vec10& z0) const {
    return fuel ? 1 : system.mode_at(z0);  // fuel: the first burn starts at departure
  }
  [[nodiscard]] double hamiltonian(int mode, double, const vec10& z) const { return system.hamiltonian(mode, z); }
  [[nodiscard]] polar_point to_polar_point(double t, const vec10& z, double H) const {
    return to_polar(psi_state_point{t, z.head<5>(), z.tail<5>(), H});
  }
  [[nodiscard]] vecX residual(const vec10& z0, const ode::hybrid_outcome<10>& out, const vecX& y) const {
    const polar_point b = to_polar_point(out.t, out.x, system.hamiltonian(out.final_mode, out.x));
    if (!fuel) return bryson_ho_end(b);
    vecX F(6);
    F.head<5>() = circle_fuel_end(b, rb);
    F(5) = system.switching(z0);  // H1(a) = 0 of (6.5): the first burn starts at departure
    (void)y;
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
  [[nodiscard]] bool trims_final_coast() const { return fuel; }
};

// ---- orbital linear, theta independent (section 7) ------------------------------------------

using ol_system = pmp::extremal_system<orbital_linear_model, pmp::ball_set<2>>;

ol_system make_ol_system(const rocket& engine) {
  orbital_linear_model m;
  m.c = engine.c;
  // Mayer form: no running cost (l1 = l2 = 0), time weight 0, so the engine's H is K (7.3).
  return ol_system(m, pmp::ball_set<2>{pmp::scalar_law(0.0, engine.a, 0.0, 0.0, "thrust")}, 0.0);
}

struct ol_case {
  ol_system system;
  vec5 x0;  // polar departure state
  double tf = 0.0;
  double rb = 0.0;
  bool fuel = false;

  [[nodiscard]] bool initial(const vecX& y, vec10& z0) const {
    if (!y.allFinite() || !(y(5) > 0.0)) return false;
    const double ut = x0(polar::u_theta);
    z0 << 1.0 / (x0(polar::r) * ut), 0.0, x0(polar::u_r), ut, x0(polar::mu),  // (7.1), t(a) = 0
        y(0), y(1), y(2), y(3), y(4);
    return true;
  }
  [[nodiscard]] double end(const vecX& y) const { return y(5); }
  [[nodiscard]] int initial_mode(const vec10& z0) const {
    return fuel ? system.law(0).piece_of(1.0) : system.mode_at(0.0, z0);
  }
  [[nodiscard]] double hamiltonian(int mode, double s, const vec10& z) const {
    return system.hamiltonian(mode, s, z);
  }
  [[nodiscard]] polar_point to_polar_point(double theta, const vec10& z, double K) const {
    return to_polar(orbital_linear_point_of(theta, z, K));
  }
  // Derived in F (docs/SEEDS.md): see the header.
  [[nodiscard]] vecX residual(const vec10& z0, const ode::hybrid_outcome<10>& out, const vecX&) const {
    using namespace orbital_linear;
    const vec10& b = out.x;
    const double K = system.hamiltonian(out.final_mode, out.t, b);
    constexpr int L = 5;  // offset of Lambda in z
    vecX F(6);
    if (!fuel) {
      const double z = b(orbital_linear::z);
      F << b(u_r), b(u_theta) - z, b(t) - tf, b(L + mu), b(L + orbital_linear::z) + b(L + u_theta) + 2.0 / (z * z * z),
          K;
    } else {
      const double m = b(mu), zb = 1.0 / std::sqrt(rb);
      F << b(orbital_linear::z) - zb, b(u_r), b(u_theta) - zb, b(L + mu) + 1.0 / (m * m), K,
          system.switching(0.0, z0)(0);  // sigma(a) = 0: the first burn starts at departure
    }
    return F;
  }
  [[nodiscard]] Eigen::Vector3d check(int mode, double s, const vec10& z) const {
    return {hamiltonian(mode, s, z), z(5 + orbital_linear::t), system.max_condition_violation(mode, s, z)};
  }
  [[nodiscard]] double switching(int, double s, const vec10& z) const { return system.switching(s, z)(0); }
  [[nodiscard]] double time_of(double, const vec10& z) const { return z(orbital_linear::t); }
  [[nodiscard]] bool coasting(int mode) const { return mode == system.law(0).piece_of(-1.0); }
  [[nodiscard]] bool trims_final_coast() const { return fuel; }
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

vecX ol_unknowns(const polar_point& p, double theta_b) {
  const orbital_linear_point o = to_orbital_linear(p);
  vecX y(6);
  y << o.Lambda_z, o.Lambda_t, o.Lambda_u_r, o.Lambda_u_theta, o.Lambda_mu, theta_b;
  return y;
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
  if (!c.initial(y, z0)) return false;
  out = ode::propagate(c.system, c.initial_mode(z0), 0.0, z0, c.end(y),
                       propagation(rtol, keep, c.fuel ? 1.0 / 128 : (rtol >= 1e-10 ? 0.0 : 1.0 / 32)));
  return out.status == ode::status::completed && out.x.allFinite();
}

template <class Case>
bool residual(const Case& c, const vecX& y, double rtol, vecX& F) {
  vec10 z0;
  ode::hybrid_outcome<10> out;
  try {
    if (!propagate(c, y, rtol, false, z0, out)) return false;
    F = c.residual(z0, out, y);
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
template <class Case>
void shoot(const Case& c, const std::vector<std::pair<std::string, vecX>>& starts, formulation_shot& out) {
  const auto clock = std::chrono::steady_clock::now();
  solve::summary& sum = out.summary;
  constexpr double tight = 1e-13;
  bool converged = false;
  vecX y;
  std::string why;
  const std::string in = std::string("shooting in ") + to_string(out.formulation) + " from ";
  for (const auto& [name, y0] : starts) {
    // Powell's hybrid method (solve/nonlinear.hpp) first; where it stops (it cannot step past an
    // iterate it fails to evaluate), the damped Newton iteration from the same start.
    std::string method = "Powell's hybrid method";
    solve::nonlinear_options coarse;
    coarse.tolerance = 1e-7;
    coarse.max_iterations = 60;
    coarse.step_bound = 1.0;  // the default 10 steps psi_state's start out of lambda > 0 (measured)
    const auto pw = solve::solve_nonlinear(
        [&c](const vecX& yy, vecX& F, Eigen::MatrixXd* J) {
          return residual(c, yy, 1e-10, F) && (!J || jacobian(c, yy, 1e-10, static_cast<int>(F.size()), *J));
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
      r1 = newton(c, y0, 1e-10, 1e-7, 40);
      sum.iterations += r1.iterations;
      sum.evaluations += r1.evaluations;
    }
    if (!r1.converged) {
      why = name + ": " + method + ": " + r1.failure + " at |F| = " + format_number(r1.norm);
      out.stages.push_back(in + why);
      continue;
    }
    // Refinement at rtol 1e-13 towards 1e-11, accepted at 1e-10 (the boundary residual).
    newton_result r2 = newton(c, r1.y, tight, 1e-11, 5);
    if (!r2.converged && r2.norm <= 1e-10) r2.converged = true;
    sum.iterations += r2.iterations;
    sum.evaluations += r2.evaluations;
    out.stages.push_back(in + name + ": " + method + ", " + std::to_string(r1.iterations) +
                         " Jacobians at rtol 1e-10; damped Newton at rtol 1e-13, " + std::to_string(r2.iterations) +
                         " iterations" + (r2.converged ? "" : " (" + r2.failure + ")"));
    if (r2.converged) {
      converged = true;
      y = r2.y;
      break;
    }
    why = name + ": refinement " + r2.failure + " at |F| = " + format_number(r2.norm);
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
  // Fuel with the duration and the angle free: a coast on the target circle after the last burn
  // changes nothing the end conditions see (r, u_r, u_theta, lambda_theta, lambda_mu are constant
  // there), so the roots form a family and Newton may stop on any member. The member reported is
  // the one that arrives at the end of the last burn (as the polar solver's): the end moved back
  // to the last cutoff, the evidence propagated again.
  if (c.trims_final_coast() && !out.flow.switches.empty() && c.coasting(out.flow.final_mode)) {
    const auto& last = out.flow.switches.back();
    if (std::abs(out.flow.t - last.t) > 1e-9 * (1.0 + std::abs(out.flow.t))) {
      y(y.size() - 1) = last.t;
      out.stages.push_back("end moved back from a coast on the target circle to the last cutoff (s = " +
                           format_number(last.t) + ")");
      if (!propagate(c, y, tight, true, z0, out.flow))
        return finish(solve::status::not_converged, "the evidence propagation failed");
    }
  }
  out.unknowns = y;
  out.boundary_residuals = c.residual(z0, out.flow, y);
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
  const polar_point b = c.to_polar_point(out.flow.t, out.flow.x, c.hamiltonian(out.flow.final_mode, out.flow.t, out.flow.x));
  out.final_radius = b.x(polar::r);
  out.final_mass = 1.0 / b.x(polar::mu);
  out.duration = b.t;
  out.polar_angle = b.x(polar::theta) - c.to_polar_point(0.0, z0, out.hamiltonian).x(polar::theta);
  out.lambda_theta = b.lambda(polar::theta);
  if (!(sum.residual_norm <= 1e-10))
    return finish(solve::status::not_converged,
                  "boundary residual " + format_number(sum.residual_norm) + " > 1e-10 on the evidence propagation");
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
// H1 = 0 there. Duration: the half ellipse plus half the two burns; polar angle: pi plus the
// angles of the half burns on the two circles.
struct impulsive_guess {
  polar_point departure;
  double duration = 0.0, polar_angle = 0.0;
};
impulsive_guess impulsive_start(const orbit_transfer_problem& pb, double margin) {
  const impulsive_burn_start b =
      impulsive_burn(pb.initial_orbit, pb.target_orbit, pb.engine.a, pb.engine.c, margin, costate_scale::mayer);
  const double r0 = b.transfer.r_dep, rb = b.transfer.r_arr;
  impulsive_guess g;
  g.departure = b.start;  // lambda_mu = -M(b): H1 = 0 at departure
  g.departure.x(polar::theta) = 0.0;  // theta is ignorable
  g.departure.t = 0.0;
  g.duration = b.duration;
  g.polar_angle = 3.141592653589793 + 0.5 * b.first_burn / (r0 * std::sqrt(r0)) +
                  0.5 * b.second_burn / (rb * std::sqrt(rb));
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
  std::vector<std::pair<std::string, vecX>> starts;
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
    const psi_case c{psi_state_system{problem.engine}, x0, tf, 0.0, false};
    mapped(auto_name, [&] { return psi_unknowns(automatic); });
    if (polar_ok) mapped(polar_name, [&] { return psi_unknowns(polar_at(ps, 0.0)); });
    shoot(c, starts, out);
  } else {
    const ol_case c{make_ol_system(problem.engine), x0, tf, 0.0, false};
    // theta(b) of the automatic start from F's own flow: where t reaches t_f (7.6).
    mapped(auto_name, [&] {
      vecX y = ol_unknowns(automatic, 1.0);
      y(5) = theta_at_time(c, y, tf);
      return y;
    });
    if (polar_ok) mapped(polar_name, [&] { return ol_unknowns(polar_at(ps, 0.0), polar_at(ps, tf).x(polar::theta)); });
    shoot(c, starts, out);
  }
  out.cost = out.final_radius;
  compare(out, ps.summary.status, ps.final_radius);
  return out;
}

formulation_shot shoot_fuel(const orbit_transfer_problem& problem, canonical_formulation f) {
  problem.validate();
  const std::string ctx = "limited_thrust";
  const std::string in = std::string("formulation ") + to_string(f);
  if (problem.criterion != transfer_criterion::fuel)
    throw_input_error(ctx, "criterion", "'fuel' or 'final_radius' for " + in, "'energy'");
  if (problem.initial_state)
    throw_input_error(ctx, "initial_state", "absent for " + in + " (departure point free on a circle)", "a state");
  if (!problem.initial_orbit.is_circle())
    throw_input_error(ctx, "initial_orbit", "a circle (apocenter = pericenter) for " + in,
                      "apocenter " + format_number(problem.initial_orbit.alpha()) + ", pericenter " +
                          format_number(problem.initial_orbit.beta()));
  if (!problem.target_orbit.is_circle())
    throw_input_error(ctx, "target_orbit", "a circle (apocenter = pericenter) for " + in,
                      "apocenter " + format_number(problem.target_orbit.alpha()) + ", pericenter " +
                          format_number(problem.target_orbit.beta()));
  if (problem.duration) throw_input_error(ctx, "duration", "'free' for " + in, *problem.duration);
  if (problem.polar_angle) throw_input_error(ctx, "polar_angle", "'free' for " + in, *problem.polar_angle);

  const orbit_transfer_solution ps = solve_orbit_transfer(problem);
  formulation_shot out;
  out.formulation = f;
  out.c = problem.engine.c;
  const double r0 = problem.initial_orbit.beta(), rb = problem.target_orbit.beta();
  const vec5 x0{r0, 0.0, 0.0, 1.0 / std::sqrt(r0), 1.0};
  std::vector<std::pair<std::string, vecX>> starts;
  const bool polar_ok = ps.summary.status == solve::status::optimal;
  auto to_unknowns = [&](const polar_point& p, double duration, double angle) {
    vecX y = f == canonical_formulation::psi_state ? psi_unknowns(p) : ol_unknowns(p, angle);
    if (f == canonical_formulation::psi_state) {
      y.conservativeResize(6);
      y(5) = duration;
    }
    return y;
  };
  for (const double margin : {0.02, 0.05}) {
    const std::string name = "the impulsive (Hohmann) start with delta-v margin " + format_number(margin) + " mapped into F";
    try {
      const impulsive_guess g = impulsive_start(problem, margin);
      starts.emplace_back(name, to_unknowns(g.departure, g.duration, g.polar_angle));
    } catch (const input_error& e) {
      out.stages.push_back(name + ": not in F's domain (" + e.what() + ")");
    }
  }
  if (polar_ok) {
    // The seed's Mayer multipliers of J = -M(b) from the engine's Lagrange costate:
    // lambda = p - e_mu / mu^2 (orbit_transfer.hpp); rotated to theta(a) = 0 (theta is
    // ignorable).
    // When the polar solution starts with a coast on the departure circle (a member of the
    // departure-coast family, orbit_transfer.hpp), F's departure is its first relight, the rest
    // shifted in t and theta (both ignorable).
    const double ts = ps.burns.empty() ? 0.0 : ps.burns.front().start;
    const Eigen::Matrix<double, 10, 1> zs = ps.extremal.flow.state(ts);
    polar_point p0;
    p0.x = zs.head<5>();
    p0.lambda = zs.tail<5>();
    p0.lambda(polar::mu) -= 1.0 / (p0.x(polar::mu) * p0.x(polar::mu));
    const double angle = ps.polar_angle - (p0.x(polar::theta) - ps.x0(polar::theta));
    p0.x(polar::theta) = 0.0;
    try {
      starts.emplace_back("the converged polar solution mapped into F" +
                              (ts > 0.0 ? " from its first relight (t = " + format_number(ts) + ")" : std::string()),
                          to_unknowns(p0, ps.duration - ts, angle));
    } catch (const input_error& e) {
      out.stages.push_back(std::string("the polar solution not mapped into F: ") + e.what());
    }
  }
  if (f == canonical_formulation::psi_state) {
    const psi_case c{psi_state_system{problem.engine}, x0, 0.0, rb, true};
    shoot(c, starts, out);
  } else {
    const ol_case c{make_ol_system(problem.engine), x0, 0.0, rb, true};
    shoot(c, starts, out);
  }
  if (starts.empty())
    out.summary.reason = "no start: the polar solver did not converge (" + ps.summary.reason + ")";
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
  p.t = t;
  return p;
}

}  // namespace primer::thrust
