#include "primer/thrust/orbit_transfer.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "primer/error.hpp"
#include "primer/ode/clocked.hpp"
#include "primer/ode/hybrid.hpp"
#include "primer/thrust/coast_jump.hpp"
#include "primer/solve/continuation.hpp"
#include "primer/solve/dense_check.hpp"
#include "primer/solve/nonlinear.hpp"

namespace primer::thrust {

// ---- orbits ------------------------------------------------------------------------------------

double orbit_spec::q() const {
  return given == kind::apsides ? -1.0 / (apocenter + pericenter) : energy;  // (3.12)
}
double orbit_spec::k() const {
  return given == kind::apsides ? std::sqrt(2 * apocenter * pericenter / (apocenter + pericenter))
                                : angular_momentum;  // (3.13)
}
double orbit_spec::eccentricity() const {
  if (given == kind::apsides) return (apocenter - pericenter) / (apocenter + pericenter);
  return std::sqrt(std::max(0.0, 1 + 2 * energy * angular_momentum * angular_momentum));
}
// (3.12)-(3.13) inverted: alpha + beta = -1/q, alpha beta = -k^2 / (2q), i.e. a (1 +- e).
double orbit_spec::alpha() const {
  return given == kind::apsides ? apocenter : -0.5 / energy * (1 + eccentricity());
}
double orbit_spec::beta() const {
  return given == kind::apsides ? pericenter : -0.5 / energy * (1 - eccentricity());
}
bool orbit_spec::is_circle() const { return alpha() - beta() <= 1e-12 * alpha(); }

void orbit_spec::validate(const std::string& field) const {
  constexpr const char* ctx = "limited_thrust";
  if (given == kind::apsides) {
    require_finite(ctx, field + ".apocenter", apocenter);
    require_finite(ctx, field + ".pericenter", pericenter);
    if (!(pericenter > 0)) throw_input_error(ctx, field + ".pericenter", "> 0", pericenter);
    if (!(pericenter <= apocenter))
      throw_input_error(ctx, field + ".pericenter",
                        "<= the apocenter " + format_number(apocenter), pericenter);
  } else {
    require_finite(ctx, field + ".energy", energy);
    require_finite(ctx, field + ".angular_momentum", angular_momentum);
    if (!(energy < 0)) throw_input_error(ctx, field + ".energy", "< 0 (an elliptic orbit)", energy);
    if (!(angular_momentum > 0))
      throw_input_error(ctx, field + ".angular_momentum", "> 0 (prograde)", angular_momentum);
    // e^2 = 1 + 2 q k^2 >= 0: k at most that of the circle of this energy.
    const double k_max = std::sqrt(-0.5 / energy);
    if (!(1 + 2 * energy * angular_momentum * angular_momentum >= -1e-14))
      throw_input_error(ctx, field + ".angular_momentum",
                        "<= " + format_number(k_max) + " (the circular orbit of this energy)",
                        angular_momentum);
  }
}

void orbit_transfer_problem::validate() const {
  constexpr const char* ctx = "limited_thrust";
  engine.validate();
  if (initial_state) {
    const departure_state& s = *initial_state;
    require_finite(ctx, "initial_state.r", s.r);
    if (!(s.r > 0)) throw_input_error(ctx, "initial_state.r", "> 0", s.r);
    require_finite(ctx, "initial_state.theta", s.theta);
    require_finite(ctx, "initial_state.u_r", s.u_r);
    require_finite(ctx, "initial_state.u_theta", s.u_theta);
    if (!(s.u_theta > 0)) throw_input_error(ctx, "initial_state.u_theta", "> 0 (prograde)", s.u_theta);
    const double energy = 0.5 * (s.u_r * s.u_r + s.u_theta * s.u_theta) - 1 / s.r;
    if (!(energy < 0))
      throw_input_error(ctx, "initial_state", "an elliptic orbit (energy < 0)", energy);
  } else {
    initial_orbit.validate("initial_orbit");
  }
  target_orbit.validate("target_orbit");
  if (criterion == transfer_criterion::energy && !duration)
    throw_input_error(ctx, "duration",
                      "a number > 0 for criterion energy (with the duration free the energy has no minimum: "
                      "it falls towards 0 as the duration grows)",
                      "free");
  if (duration) {
    require_finite(ctx, "duration", *duration);
    if (!(*duration > 0)) throw_input_error(ctx, "duration", "> 0 or free", *duration);
  }
  if (polar_angle) {
    require_finite(ctx, "polar_angle", *polar_angle);
    if (!(*polar_angle > 0)) throw_input_error(ctx, "polar_angle", "> 0 or free", *polar_angle);
  }
}

// ---- the impulsive limit -----------------------------------------------------------------------

namespace {
// Speed on a Kepler orbit of semi-major axis sma at radius r (vis-viva, mu = 1).
double vis_viva(double r, double sma) { return std::sqrt(2 / r - 1 / sma); }
}  // namespace

double hohmann_delta_v(double r1, double r2) {
  const double at = 0.5 * (r1 + r2);
  return std::abs(vis_viva(r1, at) - 1 / std::sqrt(r1)) + std::abs(1 / std::sqrt(r2) - vis_viva(r2, at));
}

impulsive_transfer apse_to_apse(const orbit_spec& from, const orbit_spec& to) {
  impulsive_transfer t;
  // Raise from the departure pericentre to the target apocentre, or lower from the departure
  // apocentre to the target pericentre.
  t.raising = to.alpha() > from.beta();
  t.r_dep = t.raising ? from.beta() : from.alpha();
  t.r_arr = t.raising ? to.alpha() : to.beta();
  const double at = 0.5 * (t.r_dep + t.r_arr);
  const double a_from = 0.5 * (from.alpha() + from.beta()), a_to = 0.5 * (to.alpha() + to.beta());
  t.dv1 = std::abs(vis_viva(t.r_dep, at) - vis_viva(t.r_dep, a_from));
  t.dv2 = std::abs(vis_viva(t.r_arr, a_to) - vis_viva(t.r_arr, at));
  t.transfer_time = std::numbers::pi * at * std::sqrt(at);
  return t;
}

Eigen::Vector3d hohmann_primer(double e, double k, double f) {
  // (7.28): Lambda_t = K = 0, Q0 = 0: Lambda_u_r = P0 sin f, Lambda_u_theta = P0 cos f, and
  // (7.22) Lambda_z = R0 - Lambda_u_theta; then (7.2) through to_polar.
  const double P0 = 0.5 * e, R0 = 0.5 * (e * e - 2);
  orbital_linear_point o;
  o.z = 1 / k;
  o.u_r = e * std::sin(f) / k;            // (7.10)
  o.u_theta = (1 + e * std::cos(f)) / k;  // (7.11)
  o.mu = 1;
  o.Lambda_u_r = P0 * std::sin(f);
  o.Lambda_u_theta = P0 * std::cos(f);
  o.Lambda_z = R0 - o.Lambda_u_theta;
  const polar_point p = to_polar(o);
  return {p.lambda(polar::r), p.lambda(polar::u_r), p.lambda(polar::u_theta)};
}

// ---- the shape of a problem, shared with formulation_shooting.hpp -------------------------------

vec5 orbit_point(double e, double k, double f, vec5* d_df) {
  const double w = 1 + e * std::cos(f);
  vec5 x;
  x << k * k / w, 0.0, e * std::sin(f) / k, w / k, 1.0;
  if (d_df) *d_df << k * k * e * std::sin(f) / (w * w), 0.0, e * std::cos(f) / k, -e * std::sin(f) / k, 0.0;
  return x;
}

transfer_shape shape_of(const orbit_transfer_problem& pb) {
  transfer_shape L;
  L.fixed_point = pb.initial_state.has_value();
  L.circle_departure = !L.fixed_point && pb.initial_orbit.is_circle();
  L.departure_free = !L.fixed_point && !L.circle_departure;
  L.circle_target = pb.target_orbit.is_circle();
  L.angle_fixed = pb.polar_angle.has_value();
  L.time_free = !pb.duration.has_value();
  // A fixed point on a circle is, with the angle free, any point of that circle.
  bool circular_point = false;
  if (L.fixed_point) {
    const departure_state& s = *pb.initial_state;
    circular_point = std::abs(s.u_r) <= 1e-12 && std::abs(s.u_theta * std::sqrt(s.r) - 1) <= 1e-12;
  }
  L.burn_at_departure = L.time_free && !L.angle_fixed && (!L.fixed_point || circular_point);
  return L;
}

orbit_spec departure_orbit(const orbit_transfer_problem& pb) {
  if (!pb.initial_state) return pb.initial_orbit;
  const departure_state& s = *pb.initial_state;
  const double q = 0.5 * (s.u_r * s.u_r + s.u_theta * s.u_theta) - 1 / s.r;
  return orbit_spec::from_energy_momentum(q, std::min(s.r * s.u_theta, std::sqrt(-0.5 / q)));
}

// ---- the shooting problem ----------------------------------------------------------------------

namespace {

using system = pmp::extremal_system<polar_model, pmp::ball_set<2>>;
using z_type = Eigen::Matrix<double, 10, 1>;
constexpr int n = 5;

// The engine's shooting needs a terminal type only for evaluate(); the equations are ours.
struct no_terminal {
  static constexpr int count = 0;
  static constexpr int parameters = 0;
  template <class S>
  Eigen::Matrix<S, 0, 1> operator()(const S&, const Eigen::Matrix<S, 5, 1>&,
                                    const Eigen::Matrix<S, 0, 1>&) const {
    return {};
  }
};

// What is free and what is fixed (transfer_shape, orbit_transfer.hpp), and where each unknown
// sits in y.
struct layout : transfer_shape {
  int i_ptheta = -1, i_tf = -1, i_f0 = -1, size = 4;
};

layout layout_of(const orbit_transfer_problem& pb) {
  layout L;
  static_cast<transfer_shape&>(L) = shape_of(pb);
  if (L.angle_fixed) L.i_ptheta = L.size++;
  if (L.time_free) L.i_tf = L.size++;
  if (L.departure_free) L.i_f0 = L.size++;
  return L;
}

// The running cost l1 |u| + (l2 / 2) |u|^2 of the magnitude law (pmp::scalar_law on [0, a]).
struct weights {
  double l1 = 0.0, l2 = 0.0;
};
// Fuel: the propellant int |u| / c dt (see the header).
weights fuel_weights(double c) { return {1 / c, 0.0}; }
// The energy-to-fuel homotopy's member eps: (1/c) [(1 - eps) |u| + eps |u|^2 / (2 a)]; eps = 1 is
// the energy cost (1/(2 a c)) int |u|^2, eps = 0 the fuel.
weights homotopy_weights(double a, double c, double eps) { return {(1 - eps) / c, eps / (a * c)}; }

// A trial propagation that spends the whole mass (1/mu -> 0 after c / a of full thrust) crawls
// into the singularity: the steps shrink like 1/mu and it ends at max_steps (mu ~ 1e7 - 1e8 there;
// 8 such trials, ~3.5 s each at Odeint's 200000 steps, in the 34 s the circle 1 -> 6 with c = 0.3,
// a = 0.1 took to fail, measured). Beyond mu = M*/M = 1e4 (99.99 % of the mass spent) the
// right-hand side is NaN, which ends the propagation as non-finite at once: such a trial is a
// failed evaluation (a large residual for the trust region), and no solution is sought there.
template <class Base>
class mass_bounded : public Base {
 public:
  static constexpr double mu_max = 1e4;
  using Base::Base;
  template <class S>
  Eigen::Matrix<S, 10, 1> rhs(int mode, const S& t, const Eigen::Matrix<S, 10, 1>& z) const {
    Eigen::Matrix<S, 10, 1> dz = Base::rhs(mode, t, z);
    if (pmp::detail::value_of(z(polar::mu)) > mu_max) dz.setConstant(S(std::numeric_limits<double>::quiet_NaN()));
    return dz;
  }
};

class transfer_shooting {
 public:
  transfer_shooting(const orbit_transfer_problem& pb, double a, weights w, double duration,
                    double angle)
      : m_pb(pb), m_L(layout_of(pb)), m_a(a), m_l1(w.l1), m_duration(duration),
        m_angle(angle), m_sys(make_system(pb.engine.c, a, w)), m_flow(m_sys, pb.closed_form_coasts) {
    m_prop.ode.rtol = m_prop.ode.atol = 1e-12;
    m_prop.max_switches = 40;
    m_prop.max_step_fraction = 1.0 / 64;
  }

  [[nodiscard]] const layout& shape() const { return m_L; }
  [[nodiscard]] const system& sys() const { return m_sys; }
  [[nodiscard]] const ode::hybrid_options& propagation() const { return m_prop; }
  [[nodiscard]] double tf(const Eigen::VectorXd& y) const { return m_L.time_free ? y(m_L.i_tf) : m_duration; }
  [[nodiscard]] double f0(const Eigen::VectorXd& y) const { return m_L.departure_free ? y(m_L.i_f0) : 0.0; }

  // z(a) and its derivative in y.
  z_type z0(const Eigen::VectorXd& y, Eigen::Matrix<double, 10, Eigen::Dynamic>* dz = nullptr) const {
    vec5 x, dx = vec5::Zero();
    if (m_L.fixed_point) {
      const departure_state& s = *m_pb.initial_state;
      x << s.r, s.theta, s.u_r, s.u_theta, 1.0;
    } else {
      const orbit_spec& o = m_pb.initial_orbit;
      x = orbit_point(m_L.circle_departure ? 0.0 : o.eccentricity(), o.k(), f0(y), &dx);
    }
    z_type z;
    z << x, y(0), m_L.angle_fixed ? y(m_L.i_ptheta) : 0.0, y(1), y(2), y(3);
    if (dz) {
      dz->setZero(10, m_L.size);
      (*dz)(n + polar::r, 0) = 1;
      (*dz)(n + polar::u_r, 1) = 1;
      (*dz)(n + polar::u_theta, 2) = 1;
      (*dz)(n + polar::mu, 3) = 1;
      if (m_L.angle_fixed) (*dz)(n + polar::theta, m_L.i_ptheta) = 1;
      if (m_L.departure_free) dz->block<5, 1>(0, m_L.i_f0) = dx;
    }
    return z;
  }

  // The shooting equations as functions of (z(a), z(b)) in the final mode.
  template <class S>
  Eigen::Matrix<S, Eigen::Dynamic, 1> equations(const Eigen::Matrix<S, 10, 1>& za,
                                                const Eigen::Matrix<S, 10, 1>& zb, int final_mode) const {
    Eigen::Matrix<S, Eigen::Dynamic, 1> F(m_L.size);
    const Eigen::Matrix<S, 5, 1> xb = zb.template head<5>(), pb = zb.template tail<5>();
    const Eigen::Matrix<S, 5, 1> xa = za.template head<5>(), pa = za.template tail<5>();
    int k = 0;
    const orbit_spec& to = m_pb.target_orbit;
    if (m_L.circle_target) {
      const double rb = to.alpha();
      F(k++) = xb(polar::r) - rb;
      F(k++) = xb(polar::u_r);
      F(k++) = xb(polar::u_theta) - 1 / std::sqrt(rb);
    } else {
      F(k++) = 0.5 * (xb(polar::u_r) * xb(polar::u_r) + xb(polar::u_theta) * xb(polar::u_theta)) -
               1.0 / xb(polar::r) - to.q();                // (3.14)
      F(k++) = xb(polar::r) * xb(polar::u_theta) - to.k();  // (3.15)
      // (3.24), or (3.27) with the angle fixed: H0(b) - lambda_theta u_theta / r = 0.
      F(k++) = polar_h0(xb, pb) - pb(polar::theta) * xb(polar::u_theta) / xb(polar::r);
    }
    F(k++) = pb(polar::mu);  // p_mu(b) = 0: M(b) free, the propellant in the running cost
    if (m_L.angle_fixed) F(k++) = xb(polar::theta) - xa(polar::theta) - m_angle;  // (3.26)
    if (m_L.time_free) {
      if (m_L.burn_at_departure)
        F(k++) = m_sys.switching(S(0.0), za)(0) - m_l1;
      else
        F(k++) = m_sys.hamiltonian(final_mode, S(0.0), zb);  // (3.20) / (3.28)
    }
    if (m_L.departure_free)  // (3.23), or (3.27) at a
      F(k++) = polar_h0(xa, pa) - pa(polar::theta) * xa(polar::u_theta) / xa(polar::r);
    return F;
  }

  bool residual(const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) const {
    const double t_f = tf(y);
    if (!y.allFinite() || !(t_f > 0)) return false;
    Eigen::Matrix<double, 10, Eigen::Dynamic> dz0;
    const z_type za = z0(y, &dz0);
    if (!(za(polar::r) > 0)) return false;
    ode::hybrid_options opt = m_prop;
    opt.stm = J != nullptr;
    const auto out = ode::propagate(m_flow, m_sys.mode_at(0.0, za), 0.0, za, t_f, opt);
    if (out.status != ode::status::completed) {
      // A trial step of the dogleg that spends the whole mass (mu -> infinity) or falls into the
      // centre: a large residual makes the trust region reject it and shrink, where a failed
      // evaluation would end the solve. The Jacobian is only asked at accepted points.
      if (J) return false;
      F.setConstant(m_L.size, 1e6);
      return true;
    }
    Eigen::MatrixXd dzb;
    if (J) {
      dzb = out.stm * dz0;
      if (m_L.time_free) dzb.col(m_L.i_tf) += out.xdot;
    }
    return boundary(za, out.x, out.final_mode, dz0, dzb, F, J);
  }

  // The shooting equations at (z(a), z(b)) and, when J is given, their Jacobian from the
  // derivatives dza, dzb of z(a), z(b) in the unknowns (any number of columns).
  bool boundary(const z_type& za, const z_type& zb, int final_mode, const Eigen::MatrixXd& dza,
                const Eigen::MatrixXd& dzb, Eigen::VectorXd& F, Eigen::MatrixXd* J) const {
    if (!J) {
      F = equations<double>(za, zb, final_mode);
      return F.allFinite();
    }
    using ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 20, 1>>;
    Eigen::Matrix<ad, 10, 1> za_ad, zb_ad;
    for (int i = 0; i < 10; ++i) {
      za_ad(i) = ad(za(i), 20, i);
      zb_ad(i) = ad(zb(i), 20, 10 + i);
    }
    const auto Fa = equations<ad>(za_ad, zb_ad, final_mode);
    F.resize(m_L.size);
    Eigen::MatrixXd dFa(m_L.size, 10), dFb(m_L.size, 10);
    for (int i = 0; i < m_L.size; ++i) {
      F(i) = Fa(i).value();
      const Eigen::Matrix<double, 20, 1> g =
          Fa(i).derivatives().size() == 20 ? Eigen::Matrix<double, 20, 1>(Fa(i).derivatives())
                                           : Eigen::Matrix<double, 20, 1>::Zero();
      dFa.row(i) = g.head<10>().transpose();
      dFb.row(i) = g.tail<10>().transpose();
    }
    *J = dFa * dza + dFb * dzb;
    return F.allFinite() && J->allFinite();
  }

  [[nodiscard]] solve::nonlinear_result solve(const Eigen::VectorXd& y0, const solve::nonlinear_options& o) const {
    return solve::solve_nonlinear(
        [this](const Eigen::VectorXd& y, Eigen::VectorXd& F, Eigen::MatrixXd* J) { return residual(y, F, J); },
        y0, o);
  }

 private:
  static system make_system(double c, double a, weights w) {
    polar_model model;
    model.c = c;
    return system(model, {pmp::scalar_law(0.0, a, w.l1, w.l2, "thrust")}, 0.0);
  }
  const orbit_transfer_problem& m_pb;
  layout m_L;
  double m_a, m_l1, m_duration, m_angle;
  system m_sys;
  mass_bounded<coast_jumping<system>> m_flow;  // m_sys with its coasts in closed form (when the
                                               // problem asks), trials spending the mass cut short
  ode::hybrid_options m_prop;
};

// The arcs of an extremal: the mode (throttle law piece) of each and the switch times between.
struct schedule {
  std::vector<int> modes;     // one per arc
  std::vector<double> times;  // modes.size() - 1 increasing switch times
};

// The arcs of the event-located propagation of y. Arcs shorter than 1e-9 tf (a relight grazing
// the departure, where sigma(a) = l1 is met to rounding) are merged into their neighbours, and with
// the duration free a final coast is left out: it runs along the target orbit, where the transfer
// has ended (the extremals ending anywhere on it are equivalent).
schedule schedule_of(const transfer_shooting& sh, const Eigen::VectorXd& y) {
  const z_type za = sh.z0(y);
  const double t_f = sh.tf(y);
  const int mode0 = sh.sys().mode_at(0.0, za);
  const auto pr = ode::propagate(sh.sys(), mode0, 0.0, za, t_f, sh.propagation());
  schedule s;
  s.modes.push_back(mode0);
  for (const auto& sw : pr.switches) {
    const double start = s.times.empty() ? 0.0 : s.times.back();
    if (sw.t - start <= 1e-9 * t_f) {
      // The arc that just ended is too short: drop it with the switch that opened it.
      if (s.times.empty()) {
        s.modes.back() = sw.to;
      } else {
        s.times.pop_back();
        s.modes.pop_back();
      }
      continue;
    }
    s.times.push_back(sw.t);
    s.modes.push_back(sw.to);
  }
  while (!s.times.empty() && t_f - s.times.back() <= 1e-9 * t_f) {
    s.times.pop_back();
    s.modes.pop_back();
  }
  if (sh.shape().time_free && s.modes.back() == 0 && !s.times.empty()) {
    s.times.pop_back();
    s.modes.pop_back();
  }
  return s;
}

// The same shooting problem with the mode sequence held and the switch times as unknowns beside
// the costate (and the duration), with the switching conditions sigma(t_k) = the law's threshold
// as equations: the arcs are integrated in their mode (no event location). Event-located, the
// burn lengths come from where sigma crosses its threshold, and at high thrust sigma grazes it: a
// burn of length w ~ 1/a has sigma within ~w^2 of the threshold and crossing rates ~w, so the
// terminal miss moves by ~a / rate per unit of sigma, 1e7 per unit of p_u_theta(a) at a = 1
// between the circles 1 and 1.5 (measured), and the residual's rounding floor (one ulp of the
// costate) is ~1e-9 at a = 1, rising like a^2. Here the burn lengths are unknowns on which the
// terminal conditions depend with gain ~a, and sigma(t_k) with the costate at O(1 .. 1e3): the
// floor is ~1e-13. The structure itself is the one the events found (schedule_of); the solution
// is checked against it (the maximum condition along the whole extremal, the evidence).
class scheduled_shooting {
 public:
  scheduled_shooting(const transfer_shooting& base, std::vector<int> modes)
      : m_base(base), m_modes(std::move(modes)), m_n(base.shape().size), m_s(static_cast<int>(m_modes.size()) - 1) {}

  [[nodiscard]] int size() const { return m_n + m_s; }
  [[nodiscard]] const transfer_shooting& base() const { return m_base; }
  [[nodiscard]] const std::vector<int>& modes() const { return m_modes; }
  [[nodiscard]] Eigen::VectorXd join(const Eigen::VectorXd& y, const std::vector<double>& times) const {
    Eigen::VectorXd v(size());
    v.head(m_n) = y.head(m_n);
    for (int k = 0; k < m_s; ++k) v(m_n + k) = times[k];
    return v;
  }

  bool residual(const Eigen::VectorXd& v, Eigen::VectorXd& F, Eigen::MatrixXd* J) const {
    if (!v.allFinite()) return false;
    const Eigen::VectorXd y = v.head(m_n);
    const double t_f = m_base.tf(y);
    // A trial step that reorders the switches (or puts one outside (0, tf)) or whose propagation
    // fails is rejected by a large residual, as in transfer_shooting::residual.
    auto reject = [&] {
      if (J) return false;
      F.setConstant(size(), 1e6);
      return true;
    };
    double prev = 0.0;
    for (int k = 0; k <= m_s; ++k) {
      const double tk = k < m_s ? v(m_n + k) : t_f;
      if (!(tk > prev)) return reject();
      prev = tk;
    }
    Eigen::Matrix<double, 10, Eigen::Dynamic> dz0;
    const z_type za = m_base.z0(y, &dz0);
    if (!(za(polar::r) > 0)) return reject();
    const int N = size();
    Eigen::MatrixXd dza = Eigen::MatrixXd::Zero(10, N), D;
    dza.leftCols(m_n) = dz0;
    if (J) D = dza;
    ode::options o = m_base.propagation().ode;
    o.max_step = std::min(o.max_step, m_base.propagation().max_step_fraction * t_f);
    const system& sys = m_base.sys();
    Eigen::VectorXd G(m_s);
    Eigen::MatrixXd dG(m_s, N);
    z_type z = za;
    double t = 0.0;
    for (int k = 0; k <= m_s; ++k) {
      const int mode = m_modes[k];
      const double t1 = k < m_s ? v(m_n + k) : t_f;
      auto f = [&sys, mode](const auto& tt, const auto& zz) { return sys.rhs(mode, tt, zz); };
      if (J) {
        if (k > 0) D.col(m_n + k - 1) -= f(t, z);  // d/dt_k of the flow from t_k
        const auto out = ode::integrate_with_stm<10>(f, t, z, t1, o);
        if (out.status != ode::status::completed) return reject();
        D = out.stm * D;
        z = out.x;
      } else {
        auto rhs = [&f](double tt, const z_type& zz, z_type& dz) { dz = f(tt, zz); };
        const auto out = ode::integrate<10>(rhs, t, z, t1, o);
        if (out.status != ode::status::completed) return reject();
        z = out.x;
      }
      t = t1;
      if (k < m_s) {
        if (J) D.col(m_n + k) += f(t, z);
        // The guard of the piece the switch leaves: its upper end when the next mode is the
        // piece above, its lower end otherwise (pmp::extremal_system::guard).
        const int j = m_modes[k + 1] > mode ? 1 : 0;
        using ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 10, 1>>;
        Eigen::Matrix<ad, 10, 1> zk;
        for (int i = 0; i < 10; ++i) zk(i) = ad(z(i), 10, i);
        const ad g = sys.guard(mode, j, ad(t), zk);
        G(k) = g.value();
        if (J) dG.row(k) = g.derivatives().transpose() * D;
      } else if (J && m_base.shape().time_free) {
        D.col(m_base.shape().i_tf) += f(t, z);
      }
    }
    Eigen::VectorXd Fb;
    Eigen::MatrixXd Jb;
    if (!m_base.boundary(za, z, m_modes.back(), dza, D, Fb, J ? &Jb : nullptr)) return false;
    F.resize(N);
    F << Fb, G;
    if (J) {
      J->resize(N, N);
      *J << Jb, dG;
    }
    return F.allFinite();
  }

  [[nodiscard]] solve::nonlinear_result solve(const Eigen::VectorXd& v0, const solve::nonlinear_options& o) const {
    return solve::solve_nonlinear(
        [this](const Eigen::VectorXd& v, Eigen::VectorXd& F, Eigen::MatrixXd* J) { return residual(v, F, J); }, v0,
        o);
  }

 private:
  const transfer_shooting& m_base;
  std::vector<int> m_modes;
  int m_n, m_s;
};

// The extremal system with its switches at the times of a schedule instead of at the events of
// the switching function (for the evidence of a scheduled solution: the arcs as solved, the
// maximum condition then checked along them against the switching function).
using scheduled_system = ode::clocked<system>;

// The extremal of y along the arcs of s with its evidence (solve::shooting::evaluate), the
// switching residual and the switch records from sigma (evaluate() reads both from the guards,
// here the clock).
solve::extremal<10> scheduled_evidence(const transfer_shooting& sh, const schedule& s, const Eigen::VectorXd& y) {
  const z_type za = sh.z0(y);
  solve::boundary_data<n> bc;
  bc.x0 = za.head<5>();
  bc.tf = sh.tf(y);
  const solve::shooting<scheduled_system, no_terminal> ev(scheduled_system(sh.sys(), s.modes, s.times), no_terminal{}, bc,
                                                          sh.propagation());
  solve::extremal<10> e = ev.evaluate(Eigen::VectorXd(za.tail<5>()));
  e.switching_residual = 0.0;
  e.switches.clear();
  for (const auto& sw : e.flow.switches) {
    e.switching_residual =
        std::max(e.switching_residual, std::abs(sh.sys().guard(sw.from, sw.to > sw.from ? 1 : 0, sw.t, sw.x)));
    e.switches.push_back({sw.t, 0, system::piece(sw.from, 0), system::piece(sw.to, 0)});
  }
  return e;
}

// Whether the arcs of s are those of the maximum principle for y: sigma on the side of each arc's
// piece at every step point (to 1e-9).
bool arcs_hold(const transfer_shooting& sh, const schedule& s, const Eigen::VectorXd& y) {
  return scheduled_evidence(sh, s, y).max_condition_violation <= 1e-9;
}

}  // namespace

impulsive_burn_start impulsive_burn(const orbit_spec& from, const orbit_spec& to, double a, double c,
                                    double margin, costate_scale scale) {
  impulsive_burn_start b;
  const impulsive_transfer& imp = b.transfer = apse_to_apse(from, to);
  // The impulses inflated by `margin`: finite burns lose delta-v to gravity, and with the exact
  // impulsive values the switching function only touches its threshold at the second apse (the
  // impulsive extremal is the limit), so that the second burn would be missed.
  const double m1 = std::exp(-(1 + margin) * imp.dv1 / c);
  b.final_mass = std::exp(-(1 + margin) * (imp.dv1 + imp.dv2) / c);
  const double mf = b.final_mass;
  b.first_burn = (1 - m1) * c / a;  // burn durations (1/mu linear)
  b.second_burn = (m1 - mf) * c / a;
  const double at = 0.5 * (imp.r_dep + imp.r_arr);
  const double et = std::abs(imp.r_arr - imp.r_dep) / (imp.r_arr + imp.r_dep);
  const double kt = std::sqrt(2 * imp.r_dep * imp.r_arr / (imp.r_dep + imp.r_arr));
  b.duration = 0.5 * (b.first_burn + b.second_burn) + std::numbers::pi * at * std::sqrt(at);
  // The impulse's multipliers (the primer at the apse of the transfer ellipse), with the state of
  // the departure orbit there, carried back along the departure orbit by half the first burn's
  // duration: the burn starts there, centred on the impulse.
  b.apse_true_anomaly = imp.raising ? 0.0 : std::numbers::pi;
  Eigen::Vector3d lam = hohmann_primer(et, kt, b.apse_true_anomaly);
  if (!imp.raising) lam = -lam;
  lam *= mf / c;  // |lambda_u| = M(b) / c at the impulse
  polar_point apse;
  apse.x = orbit_point(from.eccentricity(), from.k(), b.apse_true_anomaly);
  apse.lambda << lam(0), 0.0, lam(1), lam(2), scale == costate_scale::engine ? 1 - mf : -mf;
  apse.H = 0.0;
  b.start = integrate_coast(apse, -0.5 * b.first_burn, 1e-12).point;
  // The switching threshold at the start of the burn: the scale of the velocity multipliers.
  const double k = (mf / c) / b.start.lambda.segment<2>(polar::u_r).norm();
  b.start.lambda(polar::r) *= k;
  b.start.lambda.segment<2>(polar::u_r) *= k;
  return b;
}

namespace {

// The start from the impulsive transfer at thrust a: y and a summary of it.
// `burns`, when given, receives the two burn durations of the start.
Eigen::VectorXd impulsive_start(const orbit_transfer_problem& pb, double a, double margin, const layout& L,
                                std::array<double, 2>* burns = nullptr) {
  const orbit_spec from = departure_orbit(pb);
  const impulsive_burn_start b = impulsive_burn(from, pb.target_orbit, a, pb.engine.c, margin, costate_scale::engine);
  if (burns) *burns = {b.first_burn, b.second_burn};
  const polar_point& start = b.start;
  // p_mu = 1 - M(b) there, so that sigma = l1.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(L.size);
  y << start.lambda(polar::r), start.lambda(polar::u_r), start.lambda(polar::u_theta), start.lambda(polar::mu),
      Eigen::VectorXd::Zero(L.size - 4);
  if (L.angle_fixed) y(L.i_ptheta) = 0.0;
  if (L.time_free) y(L.i_tf) = b.duration;
  if (L.departure_free) {
    // The true anomaly of that start on the departure orbit.
    const double k0 = from.k();
    const double ecos = start.x(polar::u_theta) * k0 - 1, esin = start.x(polar::u_r) * k0;
    double f0 = std::atan2(esin, ecos);
    if (f0 > b.apse_true_anomaly + std::numbers::pi) f0 -= 2 * std::numbers::pi;
    y(L.i_f0) = f0;
  }
  return y;
}

// The acceleration at which the first burn of the impulsive start spans one radian.
double start_thrust(const orbit_transfer_problem& pb) {
  const orbit_spec from = departure_orbit(pb);
  const impulsive_transfer imp = apse_to_apse(from, pb.target_orbit);
  const double omega = from.k() / (imp.r_dep * imp.r_dep);
  return (1 - std::exp(-imp.dv1 / pb.engine.c)) * pb.engine.c * omega;
}

// Iteration counts of the nonlinear solves go into the summary.
struct counted_solver {
  solve::summary& sum;
  solve::nonlinear_options nl;
  template <class Shooting>
  solve::nonlinear_result operator()(const Shooting& sh, const Eigen::VectorXd& y) const {
    return (*this)(sh, y, nl);
  }
  template <class Shooting>
  solve::nonlinear_result operator()(const Shooting& sh, const Eigen::VectorXd& y,
                                     const solve::nonlinear_options& o) const {
    const auto r = sh.solve(y, o);
    sum.iterations += r.iterations;
    sum.evaluations += r.evaluations;
    return r;
  }
};

bool accepted(const solve::nonlinear_result& r) {
  return r.status == solve::nonlinear_status::converged || r.residual_norm <= 1e-10;
}

// Continuation in the thrust a on the scheduled shooting, the free problem pb (duration and angle
// free) from its solution y at a_from with the schedule s0 to a_to. Members geometric in a; each
// predicted from the last two linearly in 1/a (the burn lengths, and the shifts of the costate and
// of the switch times from their impulsive limits, go like 1/a: the secant in 1/a is exact to
// first order in 1/a, where one in a or ln a is not, and sigma must be predicted to ~1/a^2 at
// the burns); the ratio squared after an easy member (at most 4 iterations, up to 4), its square
// root after a failure (down to 1.001).
struct thrust_path {
  bool ok = false;
  Eigen::VectorXd y;  // the unknowns of transfer_shooting at the last member
  schedule sched;     // its switch times
  int steps = 0;
  double a_reached = 0.0;
};
thrust_path continue_in_thrust(const orbit_transfer_problem& pb, weights w, double a_from, const Eigen::VectorXd& y,
                               const schedule& s0, double a_to, const counted_solver& solver) {
  thrust_path out;
  const double up = a_to > a_from ? 1.0 : -1.0;
  double a_cur = a_from, a_prev = a_from, ratio = 1.5;
  const int n_y = layout_of(pb).size;
  Eigen::VectorXd v = scheduled_shooting(transfer_shooting(pb, a_from, w, 0.0, 0.0), s0.modes).join(y, s0.times);
  Eigen::VectorXd v_prev = v;
  bool have_prev = false;
  for (int attempt = 0; attempt < 40 && a_cur != a_to; ++attempt) {
    double a_next = a_cur * std::pow(ratio, up);
    if (up * (a_next - a_to) >= 0.0) a_next = a_to;
    Eigen::VectorXd guess = v;
    if (have_prev) guess += (v - v_prev) * ((1 / a_next - 1 / a_cur) / (1 / a_cur - 1 / a_prev));
    const transfer_shooting base(pb, a_next, w, 0.0, 0.0);
    const scheduled_shooting sh(base, s0.modes);
    auto r = solver(sh, guess);
    if (!accepted(r) && have_prev) r = solver(sh, v);
    // A member whose held arcs violate the maximum condition ends the path: the thrust
    // structure changed there (a burn split or appeared), which the held arcs cannot follow.
    if (accepted(r)) {
      if (!arcs_hold(base, {s0.modes, std::vector<double>(r.y.data() + n_y, r.y.data() + r.y.size())},
                     r.y.head(n_y)))
        break;
      v_prev = v;
      a_prev = a_cur;
      v = r.y;
      a_cur = a_next;
      have_prev = true;
      ++out.steps;
      if (r.iterations <= 4) ratio = std::min(ratio * ratio, 4.0);
    } else {
      ratio = std::sqrt(ratio);
      if (ratio < 1.001) break;
    }
  }
  out.ok = a_cur == a_to;
  out.a_reached = a_cur;
  out.y = v.head(n_y);
  out.sched = {s0.modes, std::vector<double>(v.data() + n_y, v.data() + v.size())};
  return out;
}

// A start path's outcome: the unknowns y (in the layout of the problem it was asked for), the
// stage lines, or the reason it stopped.
struct path_result {
  bool ok = false;
  Eigen::VectorXd y;
  std::vector<std::string> stages;
  std::string reason;
};

// The problem with running cost l1 |u| + (l2/2) |u|^2 (l2 > 0; l1 = 0: energy) at the fixed
// duration of `pb`, polar angle free (pb.polar_angle unset), by continuation in the target orbit
// from the departure orbit (see the header); with l1 > 0 the dead zone grows with the same
// parameter from 0.
path_result energy_start(const orbit_transfer_problem& pb, double a, weights w_end, const counted_solver& solver) {
  path_result out;
  const double T = *pb.duration;
  const orbit_spec from = departure_orbit(pb), to = pb.target_orbit;
  auto target_at = [&](double lambda) {
    if (lambda >= 1.0) return to;
    if (from.is_circle() && to.is_circle())
      return orbit_spec::circle(from.alpha() + lambda * (to.alpha() - from.alpha()));
    return orbit_spec::apsides(from.alpha() + lambda * (to.alpha() - from.alpha()),
                               from.beta() + lambda * (to.beta() - from.beta()));
  };
  // The first member, 5 % of the way, at l1 = 0 (see below).
  constexpr double lambda0 = 0.05;
  auto member = [&](double lambda, const Eigen::VectorXd& guess, const solve::nonlinear_options& o) {
    orbit_transfer_problem p = pb;
    p.target_orbit = target_at(lambda);
    const double ramp = std::max(0.0, (lambda - lambda0) / (1 - lambda0));
    return solver(transfer_shooting(p, a, {ramp * w_end.l1, w_end.l2}, T, 0.0), guess, o);
  };
  // The first member from a small primer along the motion (against it when lowering), of the
  // size that gives the mean acceleration of that member's impulsive delta-v over T (|u| = mu
  // |p_u| / l2 in the linear piece); p_mu = 0; the departure point at the apse the impulsive transfer
  // would use.
  const layout L = layout_of(pb);
  const impulsive_transfer imp = apse_to_apse(from, to);
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(L.size);
  const double u_mean = lambda0 * (imp.dv1 + imp.dv2) / T;
  y0(2) = (imp.raising ? 1.0 : -1.0) * u_mean * w_end.l2;
  if (L.departure_free) y0(L.i_f0) = imp.raising ? 0.0 : std::numbers::pi;
  solve::nonlinear_options first = solver.nl;
  first.max_iterations = 60;
  const auto r0 = member(lambda0, y0, first);
  if (!accepted(r0)) {
    out.reason = "energy start: the first member of the target continuation did not converge (" +
                 std::string(solve::to_string(r0.status)) + ", |F| = " + format_number(r0.residual_norm) + ")";
    return out;
  }
  solve::continuation_options co;
  co.initial_step = 0.1;
  co.max_steps = 60;
  const auto cp = solve::continue_path(
      [&](double lambda, const Eigen::VectorXd& guess) { return member(lambda, guess, solver.nl); }, lambda0, 1.0,
      r0.y, co);
  solver.sum.continuation_steps += cp.steps;
  if (!cp.success) {
    out.reason = "energy start: the continuation in the target orbit stopped at " + format_number(cp.lambda) +
                 " of the way (the duration " + format_number(T) + " may be too short for a = " + format_number(a) +
                 ")";
    return out;
  }
  out.ok = true;
  out.y = cp.y;
  out.stages.push_back("energy start: target continuation from the departure orbit, " + std::to_string(cp.steps) +
                       " steps");
  return out;
}

// The energy-to-fuel homotopy (see the header): the free problem's unknowns (layout of free_pb,
// duration and angle free) from the path at the fixed duration T.
path_result energy_to_fuel(const orbit_transfer_problem& free_pb, double a, double T, double eps0,
                           const counted_solver& solver) {
  const double c = free_pb.engine.c;
  orbit_transfer_problem pT = free_pb;
  pT.duration = T;
  constexpr double eps_min = 1e-4;
  path_result out = energy_start(pT, a, homotopy_weights(a, c, eps0), solver);
  if (!out.ok) return out;
  out.ok = false;
  auto eps_of = [&](double lambda) { return eps0 * std::pow(eps_min / eps0, lambda); };
  solve::continuation_options co;
  co.max_steps = 60;
  const auto cp = solve::continue_path(
      [&](double lambda, const Eigen::VectorXd& guess) {
        return solver(transfer_shooting(pT, a, homotopy_weights(a, c, eps_of(lambda)), T, 0.0), guess);
      },
      0.0, 1.0, out.y, co);
  solver.sum.continuation_steps += cp.steps;
  // The bang-bang law from the end of the path, also when the path stopped short of eps_min (its
  // last steps, where the linear piece of the law is narrower than 1e-3 / c, are the hardest).
  const std::string reached = format_number(eps_of(cp.lambda));
  out.stages.push_back("energy-to-fuel homotopy eps " + format_number(eps0) + " -> " + reached + " at duration " +
                       format_number(T) + ": " + std::to_string(cp.steps) + " steps");
  auto fuel_at = [&](double duration, const Eigen::VectorXd& guess) {
    return solver(transfer_shooting(pT, a, fuel_weights(c), duration, 0.0), guess);
  };
  auto rb = fuel_at(T, cp.y);
  if (!accepted(rb)) {
    out.reason = "energy-to-fuel homotopy at duration " + format_number(T) + " reached eps = " + reached +
                 ", the bang-bang law from there did not converge (" + solve::to_string(rb.status) + ")";
    return out;
  }
  const layout LT = layout_of(pT), Lf = layout_of(free_pb);
  auto release = [&](double duration, const Eigen::VectorXd& yT) {
    Eigen::VectorXd yf = Eigen::VectorXd::Zero(Lf.size);
    yf.head<4>() = yT.head<4>();
    if (Lf.time_free) yf(Lf.i_tf) = duration;
    if (Lf.departure_free) yf(Lf.i_f0) = yT(LT.i_f0);
    return solver(transfer_shooting(free_pb, a, fuel_weights(c), 0.0, 0.0), yf);
  };
  auto rf = release(T, rb.y);
  if (!accepted(rf)) {
    // Along the fixed-duration fuel solutions the fuel falls with the duration while H > 0
    // (d cost / dT = -H): continue in the duration towards H = 0 and release it there.
    const transfer_shooting ref(pT, a, fuel_weights(c), T, 0.0);
    auto h_of = [&](const Eigen::VectorXd& yT) {
      const z_type za = ref.z0(yT);
      return ref.sys().hamiltonian(ref.sys().mode_at(0.0, za), 0.0, za);
    };
    const double sign = h_of(rb.y) > 0 ? 1.0 : -1.0;
    const double T_far = sign > 0 ? 2 * T : 0.5 * T;
    // The last two members of the path bracket H = 0; Illinois regula falsi on H(T) inside the
    // bracket (each member solved from the nearer end's solution), then the release there, where
    // the fixed-duration extremal is the free one (H = 0 is (3.21)).
    struct member {
      double T = 0.0, H = 0.0;
      Eigen::VectorXd y;
    };
    member lo{T, h_of(rb.y), rb.y}, hi = lo;
    const auto ct = solve::continue_path(
        [&](double lambda, const Eigen::VectorXd& guess) { return fuel_at(T + lambda * (T_far - T), guess); }, 0.0, 1.0,
        rb.y, co, [&](double lambda, const Eigen::VectorXd& yT) {
          lo = hi;
          hi = {T + lambda * (T_far - T), h_of(yT), yT};
          return sign * hi.H <= 0.0;
        });
    solver.sum.continuation_steps += ct.steps;
    bool found = ct.success && sign * hi.H <= 0.0;
    member best = std::abs(hi.H) < std::abs(lo.H) ? hi : lo;
    int side = 0;
    for (int it = 0; found && it < 20 && std::abs(best.H) > 1e-11; ++it) {
      // The end kept at the last step weighs half (Illinois' variant of regula falsi).
      const double wl = side == 1 ? 0.5 : 1.0, wh = side == -1 ? 0.5 : 1.0;
      const double Tn = (wh * hi.H * lo.T - wl * lo.H * hi.T) / (wh * hi.H - wl * lo.H);
      const member& near_end = std::abs(Tn - lo.T) < std::abs(Tn - hi.T) ? lo : hi;
      const auto rn = fuel_at(Tn, near_end.y);
      if (!accepted(rn)) {
        found = false;
        break;
      }
      const member m{Tn, h_of(rn.y), rn.y};
      if (sign * m.H > 0) {
        lo = m;
        side = -1;
      } else {
        hi = m;
        side = 1;
      }
      best = m;
    }
    // Where the path stopped short of H = 0, the release is tried from its last member.
    const double T1 = best.T;
    rf = release(T1, best.y);
    if (!accepted(rf)) {
      out.reason = "the fuel solution at duration " + format_number(T) +
                   " does not restart the free-duration problem, nor at duration " + format_number(T1);
      return out;
    }
    out.stages.push_back("fixed-duration fuel continued to duration " + format_number(T1) + " (H = " +
                         format_number(best.H) + ")");
  }
  out.stages.push_back("bang-bang, then the duration released: " + std::to_string(rb.iterations + rf.iterations) +
                       " iterations");
  out.ok = true;
  out.y = rf.y;
  return out;
}

}  // namespace

orbit_transfer_solution solve_orbit_transfer(const orbit_transfer_problem& problem,
                                             const orbit_transfer_options& options) {
  problem.validate();
  const auto start = std::chrono::steady_clock::now();
  orbit_transfer_solution out;
  solve::summary& sum = out.summary;
  auto finish = [&](solve::status st, std::string reason) {
    sum.status = st;
    sum.reason = std::move(reason);
    sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  const double a = problem.engine.a, c = problem.engine.c;
  const bool energy = problem.criterion == transfer_criterion::energy;
  // Energy: (1/2) int |u|^2 itself (l2 = 1; the homotopy's eps = 1 member is this times 1/(a c)).
  const weights w = energy ? weights{0.0, 1.0} : fuel_weights(c);
  solve::nonlinear_options nl;
  nl.tolerance = 1e-10;
  nl.max_iterations = 40;
  const counted_solver count{sum, nl};
  auto ok = accepted;

  // Stage 1: the free problem (angle free; the duration free too for fuel); a fixed angle or
  // duration afterwards by continuation from the free solution's values.
  orbit_transfer_problem free_pb = problem;
  if (!energy) free_pb.duration.reset();
  free_pb.polar_angle.reset();
  const layout Lf = layout_of(free_pb);
  Eigen::VectorXd y;
  solve::nonlinear_result r;
  r.residual_norm = std::numeric_limits<double>::infinity();  // nothing solved yet
  // Set when stage 1 ends on the scheduled shooting (the thrust continuation): the arcs solved.
  std::optional<schedule> sched;
  std::string method = energy ? "indirect shooting after the target continuation (energy start)"
                              : "indirect shooting from the impulsive two-burn start";
  const impulsive_transfer imp = apse_to_apse(departure_orbit(free_pb), free_pb.target_orbit);
  out.impulsive_delta_v = imp.dv1 + imp.dv2;
  if (energy) {
    const path_result e = energy_start(free_pb, a, w, count);
    if (!e.ok) return finish(solve::status::not_converged, e.reason);
    y = e.y;
    out.stages = e.stages;
  } else {
    constexpr std::array<double, 4> margins{0.02, 0.05, 0.1, 0.01};
    for (const double margin : margins) {
      if (options.energy_homotopy_only || options.thrust_continuation_only) break;
      y = impulsive_start(free_pb, a, margin, Lf);
      r = count(transfer_shooting(free_pb, a, w, 0.0, 0.0), y);
      std::string coasts;
      if (!ok(r) && free_pb.closed_form_coasts) {
        // The same start with the coasts integrated. Both Newton paths solve the same equations,
        // but where a relight grazes the threshold (crossing rates ~1e-5 at a = 1 between the
        // circles 1 and 1.5) the residual's rounding floor (~1e-8: integration error over the
        // crossing rate) lets one path meet the tolerance and not the other (measured).
        orbit_transfer_problem integrated = free_pb;
        integrated.closed_form_coasts = false;
        r = count(transfer_shooting(integrated, a, w, 0.0, 0.0), y);
        coasts = ", coasts integrated (the closed-form path did not converge)";
      }
      if (ok(r)) {
        out.stages.push_back("bang-bang from the impulsive start (delta-v margin " + format_number(margin) + coasts +
                             "): " + std::to_string(r.iterations) + " iterations");
        break;
      }
    }
    if (!ok(r) && !options.energy_homotopy_only && !options.thrust_continuation_only) {
      // The impulsive start (no margin) on the scheduled shooting: the two burns of the impulsive
      // transfer are arcs by construction, [0, t1] and the second centred on the arrival apse,
      // where the event-located shot must find the second burn from a switching function that
      // only grazes its threshold there (missed, e.g., for the circle 1 -> 6 with c = 0.3 at every
      // a tried, 0.1 ... 10: one switch, then coasting to the end; measured).
      std::array<double, 2> tb{};
      const Eigen::VectorXd y0 = impulsive_start(free_pb, a, 0.0, Lf, &tb);
      const transfer_shooting sh(free_pb, a, w, 0.0, 0.0);
      const scheduled_shooting ss(sh, {1, 0, 1});
      const auto rs = count(ss, ss.join(y0, {tb[0], sh.tf(y0) - tb[1]}));
      const schedule s1{ss.modes(), std::vector<double>(rs.y.data() + Lf.size, rs.y.data() + rs.y.size())};
      if (ok(rs) && arcs_hold(sh, s1, rs.y.head(Lf.size))) {
        r = rs;
        r.y = rs.y.head(Lf.size);
        sched = s1;
        out.stages.push_back("the impulsive start's two burns as arcs, switch times as unknowns: " +
                             std::to_string(rs.iterations) + " iterations");
      }
    }
    std::string failures = "impulsive start and thrust homotopy skipped (energy_homotopy_only)";
    if (!ok(r) && !options.energy_homotopy_only) {
      // Thrust homotopy from the acceleration a0 at which the first burn spans about one radian of
      // the departure orbit: there the switching windows are wide, the impulsive start lies in the
      // basin of the bang-bang shooting, and the burns keep their number along the path in a
      // (they shorten like 1 / a).
      const double a0 = start_thrust(free_pb);
      solve::nonlinear_result r0;
      for (const double margin : margins) {
        r0 = count(transfer_shooting(free_pb, a0, w, 0.0, 0.0), impulsive_start(free_pb, a0, margin, Lf));
        if (ok(r0)) break;
      }
      if (ok(r0)) {
        const transfer_shooting sh0(free_pb, a0, w, 0.0, 0.0);
        const schedule s0 = schedule_of(sh0, r0.y);
        const thrust_path tp = continue_in_thrust(free_pb, w, a0, r0.y, s0, a, count);
        sum.continuation_steps += tp.steps;
        if (tp.ok) {
          r = {};
          r.status = solve::nonlinear_status::converged;
          r.y = tp.y;
          sched = tp.sched;
          out.stages.push_back("impulsive start at a = " + format_number(a0) + " (" + std::to_string(s0.modes.size()) +
                               " arcs), thrust continuation with the switch times as unknowns to a = " +
                               format_number(a) + ": " + std::to_string(tp.steps) + " steps");
        } else {
          failures = "thrust continuation from a = " + format_number(a0) + " stopped at a = " +
                     format_number(tp.a_reached);
        }
      } else {
        failures = "the impulsive start did not converge at a = " + format_number(a) + " nor at a = " +
                   format_number(a0);
      }
    }
    if (!ok(r)) {
      // The energy-to-fuel homotopy at 0.95 of the impulsive start's duration estimate.
      const double T = 0.95 * impulsive_start(free_pb, a, 0.02, Lf)(Lf.i_tf);
      path_result e;
      for (const double eps0 : {1.0, 0.5}) {
        e = energy_to_fuel(free_pb, a, T, eps0, count);
        if (e.ok) break;
        failures += "; " + e.reason;
      }
      if (!e.ok) return finish(solve::status::not_converged, failures);
      out.stages.push_back(failures);
      out.stages.insert(out.stages.end(), e.stages.begin(), e.stages.end());
      method = "indirect shooting after the energy-to-fuel homotopy";
      r.y = e.y;
    }
    y = r.y;
    // With the duration free, a final coast lies on the target orbit (energy and angular momentum
    // are constant on it, as are p_mu and H0): the extremals ending anywhere along it are
    // equivalent, and the solve may stop on one of them. The transfer ends at the last cutoff.
    if (Lf.time_free && !sched) {
      const transfer_shooting sh(free_pb, a, w, 0.0, 0.0);
      const z_type za = sh.z0(y);
      const auto pr = ode::propagate(sh.sys(), sh.sys().mode_at(0.0, za), 0.0, za, sh.tf(y), sh.propagation());
      double mag = 0.0;
      if (!pr.switches.empty()) sh.sys().control(pr.final_mode, sh.tf(y), pr.x, &mag);
      if (!pr.switches.empty() && !(mag > 0.0)) {
        Eigen::VectorXd yt = y;
        yt(Lf.i_tf) = pr.switches.back().t;
        const auto rt = count(sh, yt);
        if (ok(rt)) {
          out.stages.push_back("final coast on the target orbit dropped (" +
                               format_number(sh.tf(y) - pr.switches.back().t) + ")");
          y = rt.y;
        }
      }
    }
  }

  // Stage 2: a fixed angle and/or duration, by continuation from the free solution's values.
  const layout L = layout_of(problem);
  double T_req = problem.duration.value_or(0.0), angle_req = 0.0;
  if ((problem.duration && !energy) || problem.polar_angle) {
    const transfer_shooting sh_free(free_pb, a, w, T_req, 0.0);
    const z_type za = sh_free.z0(y);
    const auto prop = ode::propagate(sh_free.sys(), sh_free.sys().mode_at(0.0, za), 0.0, za, sh_free.tf(y),
                                     sh_free.propagation());
    const double T0 = sh_free.tf(y), angle0 = prop.x(polar::theta) - za(polar::theta);
    T_req = problem.duration.value_or(T0);
    angle_req = problem.polar_angle.value_or(angle0);
    // The unknowns of the constrained problem from the free solution.
    Eigen::VectorXd y1 = Eigen::VectorXd::Zero(L.size);
    y1.head<4>() = y.head<4>();
    if (L.time_free) y1(L.i_tf) = T0;
    if (L.departure_free) y1(L.i_f0) = y(Lf.i_f0);
    // A scheduled free solution is continued on the scheduled shooting with its arcs held (the
    // switch times appended to the unknowns; the maximum condition checked on the result).
    auto at_l = [&](double lambda, const Eigen::VectorXd& guess) {
      const double T = T0 + lambda * (T_req - T0), ang = angle0 + lambda * (angle_req - angle0);
      const transfer_shooting sh(problem, a, w, T, ang);
      return sched ? count(scheduled_shooting(sh, sched->modes), guess) : count(sh, guess);
    };
    if (sched) y1 = scheduled_shooting(transfer_shooting(problem, a, w, T0, angle0), sched->modes).join(y1, sched->times);
    // The first member is the free solution itself, up to the gauge of the free-problem
    // equations; solve it first.
    const auto r1 = at_l(0.0, y1);
    if (!ok(r1))
      return finish(solve::status::not_converged, "the free solution does not restart the constrained problem");
    const auto cp = solve::continue_path(at_l, 0.0, 1.0, r1.y);
    sum.continuation_steps += cp.steps;
    if (!cp.success)
      return finish(solve::status::not_converged,
                    "continuation to the requested duration / angle stopped at " + format_number(cp.lambda));
    y = cp.y.head(L.size);
    if (sched) sched->times.assign(cp.y.data() + L.size, cp.y.data() + cp.y.size());
    out.stages.push_back("continuation to the requested duration / angle: " + std::to_string(cp.steps) + " steps");
  }

  // The solution with its evidence.
  // A scheduled solution: its residual includes the switching conditions at the switch times,
  // and its arcs are those times (the maximum condition checked along them).
  const transfer_shooting fin(problem, a, w, T_req, angle_req);
  Eigen::VectorXd F;
  const bool final_ok = sched ? [&] {
    const scheduled_shooting ss(fin, sched->modes);
    return ss.residual(ss.join(y, sched->times), F, nullptr);
  }() : fin.residual(y, F, nullptr);
  if (!final_ok) return finish(solve::status::not_converged, "the final propagation failed");
  const z_type za = fin.z0(y);
  solve::boundary_data<n> bc;
  bc.x0 = za.head<5>();
  bc.tf = fin.tf(y);
  if (sched) {
    out.extremal = scheduled_evidence(fin, *sched, y);
  } else {
    const solve::shooting<system, no_terminal> ev(fin.sys(), no_terminal{}, bc, fin.propagation());
    out.extremal = ev.evaluate(Eigen::VectorXd(za.tail<5>()));
  }
  out.x0 = za.head<5>();
  out.costate0 = za.tail<5>();
  out.duration = bc.tf;
  out.departure_true_anomaly = fin.f0(y);
  const z_type zb = out.extremal.flow.x;
  out.polar_angle = zb(polar::theta) - za(polar::theta);
  out.final_mass = 1 / zb(polar::mu);
  // Energy: the engine's cost (1/2) int |u|^2 by Gauss-Legendre quadrature over every step.
  out.cost = energy ? out.extremal.cost : 1 - out.final_mass;
  out.delta_v = c * std::log(zb(polar::mu));
  // Burns and switches from the modes of the segments (the throttle applied).
  const auto& segs = out.extremal.flow.segments;
  // A switch found at the very end (the last cutoff where the duration was cut to it) is the end
  // of the transfer, not a switch.
  for (const auto& sw : out.extremal.switches)
    if (sw.t < bc.tf - 1e-9 * (1 + bc.tf)) out.switch_times.push_back(sw.t);
  auto append = [](std::vector<burn>& list, const burn& b) {
    if (!list.empty() && std::abs(list.back().end - b.start) < 1e-14) {
      list.back().end = b.end;  // one arc split by a step-size boundary or a change of piece
      list.back().delta_v += b.delta_v;
    } else {
      list.push_back(b);
    }
  };
  const pmp::scalar_law& law = fin.sys().law(0);
  for (const auto& seg : segs) {
    if (seg.trajectory.steps().empty() || seg.trajectory.t_end() <= seg.trajectory.t_begin()) continue;
    const pmp::scalar_law::piece& pc = law.at(system::piece(seg.mode, 0));
    if (pc.b == 0.0 && pc.a == 0.0) continue;  // coast
    const z_type z_begin = seg.trajectory.steps().front().x, z_end = seg.trajectory.x_end();
    const burn b{seg.trajectory.t_begin(), seg.trajectory.t_end(), c * std::log(z_end(polar::mu) / z_begin(polar::mu))};
    append(out.burns, b);
    if (pc.b == 0.0 && pc.a == law.hi()) append(out.saturated_arcs, b);
  }
  transfer_checks& ch = out.checks;
  ch.boundary_residuals = F;
  ch.hamiltonian = out.extremal.hamiltonian;
  ch.hamiltonian_drift = out.extremal.hamiltonian_drift;
  ch.lambda_theta = za(n + polar::theta);
  ch.max_condition_violation = out.extremal.max_condition_violation;
  // Between the step points too; the scheduled evidence's segments have the same modes, laws and
  // flow as fin.sys() (scheduled_system only moves the switches to the clock).
  ch.dense_max_condition_violation = solve::dense_max_condition_violation(fin.sys(), out.extremal.flow);
  ch.switching_residual = out.extremal.switching_residual;
  ch.departure_switching = fin.sys().switching(0.0, za)(0) - w.l1;
  sum.residual_norm = F.norm();
  sum.hamiltonian_drift = ch.hamiltonian_drift;
  sum.max_condition_violation = ch.max_condition_violation;
  sum.switching_residual = ch.switching_residual;
  if (!(sum.residual_norm <= 1e-9))
    return finish(solve::status::not_converged, "boundary residual " + format_number(sum.residual_norm));
  if (out.burns.empty()) return finish(solve::status::not_converged, "the extremal found has no burn");
  // The arcs held by the thrust continuation must still be those of the maximum principle.
  if (sched && !(ch.max_condition_violation <= 1e-9))
    return finish(solve::status::not_converged,
                  "the arcs held along the thrust continuation violate the maximum condition by " +
                      format_number(ch.max_condition_violation) + " (the thrust structure changed on the way)");
  if (!(ch.dense_max_condition_violation <= 1e-9))
    return finish(solve::status::not_converged,
                  "the maximum condition fails between the step points by " +
                      format_number(ch.dense_max_condition_violation) +
                      " (dense check: sigma crosses its threshold within a step, a burn or coast missed)");
  if (L.time_free && !(std::abs(ch.hamiltonian) <= 1e-8))
    return finish(solve::status::not_converged,
                  "H = " + format_number(ch.hamiltonian) + " on a free-duration extremal");
  return finish(solve::status::optimal, method);
}

std::vector<high_thrust_row> high_thrust_table(const orbit_transfer_problem& problem,
                                               const std::vector<double>& a_values) {
  std::vector<high_thrust_row> rows;
  for (const double a : a_values) {
    orbit_transfer_problem p = problem;
    p.engine.a = a;
    const auto s = solve_orbit_transfer(p);
    rows.push_back({a, s.summary.status, s.delta_v, s.final_mass, static_cast<int>(s.burns.size()), s.duration});
  }
  return rows;
}

}  // namespace primer::thrust
