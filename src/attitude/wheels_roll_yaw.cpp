#include "primer/attitude/wheels_roll_yaw.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <Eigen/Dense>
#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <type_traits>

#include "primer/attitude/detail/arc_sequences.hpp"
#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/arcs.hpp"
#include "primer/solve/optimal_control.hpp"

namespace primer::attitude {

namespace {

using cplx = std::complex<double>;
using detail::compress;
using detail::exact_from_guess;
using detail::fill_figures;
using vec4 = Eigen::Vector4d;
using vec8 = Eigen::Matrix<double, 8, 1>;
using mat8 = Eigen::Matrix<double, 8, 8>;

// phi1(s) = (e^s - 1) / s, by its series for small |s|.
cplx phi1(cplx s) {
  if (std::abs(s) < 0.25) {
    cplx term = 1.0, sum = 0.0;
    for (int j = 0; j < 14; ++j) {
      sum += term;
      term *= s / double(j + 2);
    }
    return sum;
  }
  return (std::exp(s) - 1.0) / s;
}

// The 2 x 2 complex flow of the header: coefficients of f(M) = f(a) I + f[a, b] (M - a I) with
// a = -k, b = -i c, for f = exp(. t) (e0, e1) and f = (exp(. t) - 1) / . (g0, g1).
struct flow_coefficients {
  cplx e0, e1, g0, g1;
};
flow_coefficients coefficients(double k, double c, double t) {
  const cplx a(-k, 0.0), b(0.0, -c);
  const cplx x = a * t, y = b * t, delta = y - x;
  flow_coefficients f;
  f.e0 = std::exp(x);
  f.e1 = t * f.e0 * phi1(delta);  // (e^{bt} - e^{at}) / (b - a)
  f.g0 = t * phi1(x);
  if (std::abs(delta) >= 0.5) {
    f.g1 = (t * phi1(y) - f.g0) / (b - a);
  } else {
    // G[a, b] = t^2 sum_{j >= 1} h_j(x, y) / (j + 1)!, h_1 = 1, h_{j+1} = y h_j + x^j; here
    // |x|, |y| <= |delta| < 0.5 (|a|, |b| <= |b - a|), so 22 terms reach double precision.
    cplx h = 1.0, xp = x, sum = 0.0;
    double fact = 2.0;
    for (int j = 1; j < 22; ++j) {
      sum += h / fact;
      h = y * h + xp;
      xp *= x;
      fact *= double(j + 2);
    }
    f.g1 = t * t * sum;
  }
  return f;
}

// Rotation of (v0 + i v1, v2 + i v3) by i^quadrant-1 (Modes II-IV from Mode I).
template <class S>
Eigen::Matrix<S, 4, 1> rotate_pairs(int quadrant, const Eigen::Matrix<S, 4, 1>& v) {
  switch (quadrant) {
    case 2: return {-v(1), v(0), -v(3), v(2)};
    case 3: return {-v(0), -v(1), -v(2), -v(3)};
    case 4: return {v(1), -v(0), v(3), -v(2)};
    default: return v;
  }
}

const table_mode& mode_by_label(const std::string& mode) {
  for (const auto& m : time_optimal_modes())
    if (mode == m.label) return m;
  throw_input_error("attitude", "mode", "a Table 1.2 label I.1 ... IV.3", "'" + mode + "'");
}

// Appendix II.1, eqs. (II.1)-(II.4), for Modes I.1-I.3: (b1, b2, x1^0, x3^0), templated for AD.
template <class S>
Eigen::Matrix<S, 4, 1> seed_mode_one(int sub, const std::array<S, 4>& t, double k, double c) {
  using std::exp;
  const S& t1 = t[0];
  const S& t2 = t[1];
  const S& t3 = t[2];
  const S& t4 = t[3];
  const S tau = t1 + t2 + t3 + t4;
  const S kt1 = k * tau + 1.0;
  // Eq. (II.4); b1, b2 are filled first.
  Eigen::Matrix<S, 4, 1> r;
  switch (sub) {
    case 1:  // eq. (II.1)
      r(0) = (exp(-k * tau) - 2.0 * exp(-k * (tau - t1)) + 2.0 * exp(-k * (t3 + t4)) - 1.0) / k;
      r(1) = (-exp(-k * tau) + 2.0 * exp(-k * t4) - 1.0) / k;
      break;
    case 2:  // eq. (II.2)
      r(0) = (exp(-k * tau) - 2.0 * exp(-k * (tau - t1)) + 2.0 * exp(-k * t4) - 1.0) / k;
      r(1) = (-exp(-k * tau) + 2.0 * exp(-k * (t3 + t4)) - 1.0) / k;
      break;
    default:  // eq. (II.3)
      r(0) = (exp(-k * tau) - 2.0 * exp(-k * (t3 + t4)) + 2.0 * exp(-k * t4) - 1.0) / k;
      r(1) = (-exp(-k * tau) + 2.0 * exp(-k * (tau - t1)) - 1.0) / k;
      break;
  }
  const S& b1 = r(0);
  const S& b2 = r(1);
  const S q = k * tau * (0.5 * k * tau + 1.0) + 1.0;
  const S alpha = b1 * q - 0.5 * k * tau * tau;  // eq. (II.4)
  const S beta = b2 * q + 0.5 * k * tau * tau;
  const double k2 = k * k;
  auto sq = [](const S& v) { return v * v; };
  switch (sub) {
    case 1:  // eq. (II.1)
      r(2) = -(tau - 2.0 * t2 + b1 * kt1) / k - c / k2 * (kt1 * (tau - 2.0 * t4) + k * sq(t4) - beta);
      r(3) = (tau - 2.0 * t4 - b2 * kt1) / k -
             c / k2 * (kt1 * (tau - 2.0 * t2) + k * sq(tau - t1) - k * sq(t3 + t4) + alpha);
      break;
    case 2:  // eq. (II.2)
      r(2) = (-t1 + t2 + t3 - t4 - b1 * kt1) / k - c / k2 * (kt1 * (t1 + t2 - t3 - t4) + k * sq(t3 + t4) - beta);
      r(3) = (t1 + t2 - t3 - t4 - b2 * kt1) / k -
             c / k2 * (kt1 * (t1 - t2 - t3 + t4) + k * sq(tau - t1) - k * sq(t4) + alpha);
      break;
    default:  // eq. (II.3)
      r(2) = -(tau - 2.0 * t3 + b1 * kt1) / k + c / k2 * (kt1 * (tau - 2.0 * t1) - k * sq(tau - t1) + beta);
      r(3) = -(tau - 2.0 * t1 + b2 * kt1) / k -
             c / k2 * (kt1 * (tau - 2.0 * t3) + k * sq(t3 + t4) - k * sq(t4) + alpha);
      break;
  }
  return r;
}

void require_parameters(double k, double c) {
  require_in_range("attitude", "k", k, 0.0, 100.0);
  require_in_range("attitude", "c", c, 0.0, 10.0);
}

// Modes of Table 1.2 from equal intervals of T and from `previous` durations; the certified
// solution of least settling time.
bool search_modes(const roll_yaw_wheels& dyn, const vec4& x0, double T, const std::vector<double>& previous,
                  roll_yaw_solution& out) {
  bool ok = false;
  double best_T = 0.0;
  int iterations = 0;
  for (const auto& m : time_optimal_modes()) {
    for (int guess = 0; guess < 2; ++guess) {
      if (guess == 1 && previous.size() != 4) continue;
      std::vector<jets_arc> arcs;
      for (int j = 0; j < 4; ++j)
        arcs.push_back({guess == 0 ? T / 4 : std::max(previous[j], 1e-3 * T), Eigen::Vector2d(m.u[j][0], m.u[j][1])});
      roll_yaw_solution trial;
      const bool certified = exact_from_guess(dyn, x0, arcs, trial);
      iterations += trial.summary.iterations;
      if (!certified) continue;
      double Tt = 0.0;
      for (const auto& a : trial.arcs) Tt += a.duration;
      if (!ok || Tt < best_T) {
        out = trial;
        best_T = Tt;
        ok = true;
      }
    }
  }
  out.summary.iterations = iterations;
  return ok;
}

}  // namespace

// ---- the model ----

Eigen::Matrix4d roll_yaw_wheels::system_matrix() const {
  Eigen::Matrix4d A;
  A << 0, 1, 0, 0,  //
      0, -k, k * c, c,  //
      0, 0, 0, 1,  //
      -k * c, -c, 0, -k;  // eq. (2.4)
  return A;
}

Eigen::Vector4d roll_yaw_wheels::rate(const Eigen::Vector4d& x, const Eigen::Vector2d& u) const {
  return drift(0.0, x) + input() * u;
}

Eigen::Vector4d roll_yaw_wheels::flow(double tau, const Eigen::Vector4d& x, const Eigen::Vector2d& u) const {
  const auto f = coefficients(k, c, tau);
  const cplx z0(x(0), x(2)), w0(x(1), x(3)), force = k * cplx(b(0), b(1)) + cplx(u(0), u(1));
  const cplx ic(0.0, c);
  // f(M) (z0, w0) + G(M) (0, force), M + k I = [[k, 1], [-i k c, -i c]].
  const cplx z = f.e0 * z0 + f.e1 * (k * z0 + w0) + f.g1 * force;
  const cplx w = f.e0 * w0 + f.e1 * (-ic * k * z0 - ic * w0) + (f.g0 - ic * f.g1) * force;
  return {z.real(), w.real(), z.imag(), w.imag()};
}

Eigen::Vector4d roll_yaw_wheels::propagate(double tau, const Eigen::Vector4d& v) const {
  const auto f = coefficients(k, c, tau);
  const cplx z0(v(0), v(2)), w0(v(1), v(3));
  const cplx ic(0.0, c);
  const cplx z = f.e0 * z0 + f.e1 * (k * z0 + w0);
  const cplx w = f.e0 * w0 + f.e1 * (-ic * k * z0 - ic * w0);
  return {z.real(), w.real(), z.imag(), w.imag()};
}

Eigen::Vector2d wheels_initial_rates(const Eigen::Vector4d& x0, double c) {
  return {x0(1) - c * x0(2), x0(3) + c * x0(0)};  // eq. (2.7)
}

// ---- time-optimal ----

roll_yaw_solution wheels_time_optimal(const Eigen::Vector4d& x0, double k, double c, roll_yaw_model model,
                                      std::optional<Eigen::Vector2d> rates) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_parameters(k, c);
  if (rates) {
    for (int i = 0; i < 2; ++i) require_finite("attitude", "b[" + std::to_string(i) + "]", (*rates)(i));
    if (model == roll_yaw_model::seed && (*rates - wheels_initial_rates(x0, c)).norm() > 0.0)
      throw input_error("b", "attitude: the seed's Appendix II.1 starts the wheels at rest: b must be eq. (2.7)'s");
  }
  const Eigen::Vector2d b = rates.value_or(wheels_initial_rates(x0, c));
  const roll_yaw_wheels dyn{k, c, b};
  roll_yaw_solution s;
  auto finish = [&]() -> roll_yaw_solution& {
    s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  };
  if (x0.isZero()) {
    s.summary.status = solve::status::optimal;
    s.summary.reason = "already at rest: no control";
    s.mode = "rest";
    return finish();
  }
  if (model == roll_yaw_model::seed && !(k > 0.0))
    throw_input_error("attitude", "k", "> 0 for the seed's eqs. (II.1)-(II.3) (they divide by k)", k);

  // Continuation in lambda from the reaction-jet problem (lambda = 0: k = 0, where the drift k b
  // vanishes too) to the wheels (lambda = 1), switching-time Newton and the certificate each step;
  // where a mode of Table 1.2 gives way to another, the twelve modes are searched from the last
  // durations.
  int iterations = 0;
  bool ok = false;
  const auto jets = roll_yaw_time_optimal(x0, c);
  iterations += jets.summary.iterations;
  double T_guess = jets.settling_time > 0 ? jets.settling_time : std::max(1e-3, std::sqrt(x0.norm()));
  if (jets.summary.status == solve::status::optimal && k > 0.0) {
    std::vector<jets_arc> arcs = jets.arcs;
    double lambda = 0.0, step = 0.125;
    bool path = true;
    while (lambda < 1.0 && path) {
      const double next = std::min(1.0, lambda + step);
      const roll_yaw_wheels dl{next * k, c, b};
      roll_yaw_solution trial;
      bool stepped = exact_from_guess(dl, x0, arcs, trial);
      if (!stepped) {
        double T = 0.0;
        for (const auto& a : arcs) T += a.duration;
        stepped = search_modes(dl, x0, T, arcs.size() == 4 ? detail::durations_of(arcs) : std::vector<double>{},
                               trial);
      }
      iterations += trial.summary.iterations;
      if (stepped) {
        arcs = trial.arcs;
        lambda = next;
        if (lambda == 1.0) {
          s = trial;
          ok = true;
        }
      } else if (step > 1.0 / 256) {
        step *= 0.5;
      } else {
        path = false;
      }
    }
    if (!arcs.empty()) {
      T_guess = 0.0;
      for (const auto& a : arcs) T_guess += a.duration;
    }
  } else if (jets.summary.status == solve::status::optimal) {
    ok = exact_from_guess(dyn, x0, jets.arcs, s);  // k = 0: the jets, up to the certificate
  }
  if (!ok) ok = search_modes(dyn, x0, T_guess, {}, s);
  iterations += s.summary.iterations;
  if (!ok) {
    const auto engine = wheels_time_optimal_shooting(x0, k, c, b);
    iterations += engine.summary.iterations;
    if (engine.summary.status == solve::status::optimal) ok = exact_from_guess(dyn, x0, engine.arcs, s);
    if (!ok) {
      s = {};
      s.summary.status = solve::status::not_converged;
      s.summary.iterations = iterations;
      s.summary.reason = "no certified time-optimal control found (continuation from the reaction-jet "
                         "solution, switching-time Newton on every mode of Table 1.2, the generic engine: " +
                         engine.summary.reason + ")";
      return finish();
    }
  }
  s.summary.iterations = iterations;
  fill_figures(s, dyn, x0);
  s.summary.status = solve::status::optimal;
  s.summary.reason = "exact: switching-time Newton on the exact flow of eq. (2.4), certified by the maximum "
                     "principle (eqs. 2.9, 2.11)";
  if (model == roll_yaw_model::exact) return finish();

  // Seed: eqs. (II.1)-(II.7) solved for tau1..tau4 by Newton from the exact intervals, in the
  // exact solution's mode; the unknowns' images are (b1, b2, x1^0, x3^0).
  detail::seed_intervals(
      s, dyn, x0, Eigen::Vector4d(b(0), b(1), x0(0), x0(2)),
      [k, c](int quadrant, int sub, const auto& tau) {
        using S = typename std::decay_t<decltype(tau)>::value_type;
        return rotate_pairs<S>(quadrant, seed_mode_one(sub, tau, k, c));
      },
      "Appendix II.1, eqs. (II.1)-(II.7)");
  return finish();
}

roll_yaw_solution wheels_time_optimal_shooting(const Eigen::Vector4d& x0, double k, double c,
                                               std::optional<Eigen::Vector2d> rates) {
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_parameters(k, c);
  return detail::engine_time_optimal(roll_yaw_wheels{k, c, rates.value_or(wheels_initial_rates(x0, c))}, x0);
}

Eigen::Vector4d wheels_mode_initial_state(const std::string& mode, const std::array<double, 4>& tau, double k,
                                          double c) {
  require_parameters(k, c);
  const auto& m = mode_by_label(mode);
  // x(T) = F(x0, b) is affine in (x0, b); with b = G x0 (eq. 2.7) x(T) = 0 is linear in x0.
  std::vector<Eigen::Vector2d> u;
  for (const auto& uu : m.u) u.push_back(Eigen::Vector2d(uu[0], uu[1]));
  const std::vector<double> d(tau.begin(), tau.end());
  auto final_state = [&](const vec4& x, const Eigen::Vector2d& b) {
    return solve::flow_arcs(roll_yaw_wheels{k, c, b}, x, u, d);
  };
  const vec4 base = final_state(vec4::Zero(), Eigen::Vector2d::Zero());
  Eigen::Matrix4d L;
  for (int i = 0; i < 4; ++i) {
    const vec4 e = vec4::Unit(i);
    L.col(i) = final_state(e, wheels_initial_rates(e, c)) - base;
  }
  return L.partialPivLu().solve(-base);
}

Eigen::Vector4d seed_wheels_time_optimal_relations(const std::string& mode, const std::array<double, 4>& tau,
                                                   double k, double c) {
  int quadrant = 0, sub = 0;
  if (!detail::parse_mode(mode, quadrant, sub))
    throw_input_error("attitude", "mode", "a Table 1.2 label I.1 ... IV.3", "'" + mode + "'");
  require_in_range("attitude", "k", k, 1e-6, 100.0);
  // Eqs. (II.5)-(II.7), with the b-rows as the rotation of the dynamics gives them: Mode II is
  // Mode I with (x1 + i x3, b1 + i b2) multiplied by i, III by -1, IV by -i.
  return rotate_pairs<double>(quadrant, seed_mode_one<double>(sub, tau, k, c));
}

char wheels_rate_region(double b1, double b2) {
  // Fig. II.1: the lines b1 = b2 and b1 = -b2; A contains b1 >= |b2|, C is b1 < -|b2|.
  const bool one = b1 - b2 < 0.0;   // Mode I.1 possible (eq. II.9)
  const bool three = b1 + b2 < 0.0;  // Mode I.3 possible (eq. II.10)
  if (!one && !three) return 'A';
  if (one && three) return 'C';
  return three ? 'B' : 'D';
}

std::vector<std::string> wheels_admissible_modes(double b1, double b2) {
  require_finite("attitude", "b1", b1);
  require_finite("attitude", "b2", b2);
  static const char* names[] = {"I", "II", "III", "IV"};
  std::vector<std::string> out;
  // Mode q at b is Mode I at b' = b / i^(q-1) (eqs. II.5-II.7): the clockwise rotations of Fig. II.1.
  for (int q = 1; q <= 4; ++q) {
    const Eigen::Vector4d r = rotate_pairs<double>(q == 2 ? 4 : q == 4 ? 2 : q, Eigen::Vector4d(b1, b2, 0, 0));
    const char region = wheels_rate_region(r(0), r(1));  // Table II.1
    const std::string subs = region == 'A' ? "2" : region == 'B' ? "23" : region == 'C' ? "123" : "12";
    for (char sub : subs) out.push_back(std::string(names[q - 1]) + "." + sub);
  }
  return out;
}

// ---- minimum energy ----

namespace {

// Wheel-speed rows: the wheel speeds of the header are y = C x - b with C x = (x2 - c x3, x4 + c x1),
// the x-dependence of eq. (2.26).
Eigen::Matrix<double, 2, 4> speed_rows(double c) {
  Eigen::Matrix<double, 2, 4> C;
  C << 0, 1, -c, 0,  //
      c, 0, 0, 1;
  return C;
}

// The Hamiltonian system of eqs. (2.4), (2.22) with u = q of eq. (2.26):
// z = (x, p), z' = H z + (terms constant in z), for the channels whose mask entry is 1 (the others
// saturated, their control constant and so absent from the Jacobian). b enters only the constant
// terms (affine_hamiltonian).
mat8 hamiltonian_matrix(double k, double c, const Eigen::Vector2d& mask) {
  const roll_yaw_wheels dyn{k, c, Eigen::Vector2d::Zero()};
  const Eigen::Matrix4d A = dyn.system_matrix();
  const Eigen::Matrix<double, 4, 2> B = dyn.input();
  const Eigen::Matrix<double, 2, 4> C = speed_rows(c);
  const Eigen::Matrix2d D = mask.asDiagonal();
  mat8 H;
  H.topLeftCorner<4, 4>() = A + 0.5 * k * B * D * C;
  H.topRightCorner<4, 4>() = 0.5 * B * D * B.transpose();
  H.bottomLeftCorner<4, 4>() = -0.5 * k * k * C.transpose() * D * C;
  H.bottomRightCorner<4, 4>() = -A.transpose() - 0.5 * k * C.transpose() * D * B.transpose();
  return H;
}

// The unbounded extremal with the initial body rates b as one linear system in
// zt = (x, p, 1, e): zt' = G zt. With u = q = ((p2, p4) + k (C x - b)) / 2 (eq. 2.26 for b != 0)
// the drift of eq. (2.4) and the costate equations (2.22) give z' = H z + h,
//     h = (k B b / 2, k^2 C^T b / 2),
// and e' = (k / 2) b.(u - (p2, p4)) is chosen so that E = -p0.x0 / 2 + e(T): along the extremal
// d/dtau (p.x) = 2 L - k b.u + k b.(p2, p4), L the integrand of E, and x(T) = 0.
Eigen::Matrix<double, 10, 10> affine_hamiltonian(double k, double c, const Eigen::Vector2d& b) {
  const Eigen::Matrix<double, 4, 2> B = roll_yaw_wheels{k, c, b}.input();
  const Eigen::Matrix<double, 2, 4> C = speed_rows(c);
  Eigen::Matrix<double, 10, 10> G = Eigen::Matrix<double, 10, 10>::Zero();
  G.topLeftCorner<8, 8>() = hamiltonian_matrix(k, c, Eigen::Vector2d::Ones());
  G.block<4, 1>(0, 8) = 0.5 * k * B * b;
  G.block<4, 1>(4, 8) = 0.5 * k * k * C.transpose() * b;
  G.block<1, 4>(9, 0) = 0.25 * k * k * b.transpose() * C;
  G.block<1, 4>(9, 4) = -0.25 * k * b.transpose() * B.transpose();
  G(9, 8) = -0.25 * k * k * b.squaredNorm();
  return G;
}

// q of eq. (2.26) at z = (x, p), the wheel speed taken relative to its initial value
// (y = C x - b, eq. 2.7).
Eigen::Vector2d switching_values(double k, double c, const Eigen::Vector2d& b, const vec8& z) {
  return 0.5 * (Eigen::Vector2d(z(5), z(7)) + k * (speed_rows(c) * z.head<4>() - b));
}

Eigen::Vector2d saturate(const Eigen::Vector2d& q, double bound) {
  return q.cwiseMax(-bound).cwiseMin(bound);  // eqs. (2.24)-(2.25)
}

// The integrand of E: the motor input power u.(u - k y) (eqs. 2.20-2.21 with y = C x - b; b = 0 is
// eq. 2.21 as printed).
double energy_rate(double k, double c, const Eigen::Vector2d& b, const vec4& x, const Eigen::Vector2d& u) {
  return u.dot(u) - k * u.dot(speed_rows(c) * x - b);
}

// H = p.(A x + B u + k B b) - u.(u - k y) (the maximum principle of eq. 2.22, H = p.f - L).
double hamiltonian(double k, double c, const Eigen::Vector2d& b, const vec8& z, const Eigen::Vector2d& u) {
  const roll_yaw_wheels dyn{k, c, b};
  const vec4 x = z.head<4>(), p = z.tail<4>();
  return p.dot(dyn.rate(x, u)) - energy_rate(k, c, b, x, u);
}

// The saturated Hamiltonian flow with energy and the sensitivity d z / d p0:
// y = (z (8), E (1), S (8 x 4 column-major)).
constexpr int shoot_dim = 8 + 1 + 32;
using shoot_vec = Eigen::Matrix<double, shoot_dim, 1>;

// On each piece between saturation events every channel is either free (mode 0, u = q) or held at
// mode * bound, so the right-hand side is smooth there and the sensitivity exact.
struct saturated_flow {
  double k, c;
  Eigen::Vector2d b;  // initial body rates (eq. 2.7)
  double bound;
  std::array<int, 2> mode;
  void operator()(double, const shoot_vec& y, shoot_vec& dy) const {
    const vec8 z = y.head<8>();
    const Eigen::Vector2d q = switching_values(k, c, b, z);
    Eigen::Vector2d u, mask;
    for (int i = 0; i < 2; ++i) {
      u(i) = mode[i] == 0 ? q(i) : mode[i] * bound;
      mask(i) = mode[i] == 0 ? 1.0 : 0.0;
    }
    const mat8 H = hamiltonian_matrix(k, c, mask);
    const mat8 H0 = hamiltonian_matrix(k, c, Eigen::Vector2d::Zero());  // the control-free part
    const roll_yaw_wheels dyn{k, c, b};
    vec8 dz = H0 * z;
    dz.head<4>() += dyn.input() * (u + k * b);  // the drift k b of eq. (2.4)
    dz.tail<4>() -= k * speed_rows(c).transpose() * u;
    dy.head<8>() = dz;
    dy(8) = energy_rate(k, c, b, z.head<4>(), u);
    const Eigen::Map<const Eigen::Matrix<double, 8, 4>> S(y.data() + 9);
    Eigen::Map<Eigen::Matrix<double, 8, 4>>(dy.data() + 9) = H * S;
  }
};

struct shot {
  bool ok = false;
  shoot_vec end = shoot_vec::Zero();
  vec4 miss = vec4::Zero();
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();
  double energy = 0.0;
  std::array<std::vector<double>, 2> switches;  // saturation entries and exits per channel
  std::vector<ode::dense_trajectory<shoot_dim>> pieces;  // when asked for
};

ode::options shooting_options() {
  ode::options o;
  o.rtol = o.atol = 1e-13;
  return o;
}

// The saturated extremal from (x0, p0) over [0, T], restarted at every saturation event; steps of
// at most max_step (T / 128 when 0).
shot shoot(double k, double c, const Eigen::Vector2d& b, double bound, const vec4& x0, const vec4& p0, double T,
           bool keep = false, double max_step = 0.0) {
  shoot_vec y = shoot_vec::Zero();
  y.head<4>() = x0;
  y.segment<4>(4) = p0;
  Eigen::Map<Eigen::Matrix<double, 8, 4>>(y.data() + 9).bottomRows<4>().setIdentity();
  saturated_flow f{k, c, b, bound, {0, 0}};
  const Eigen::Vector2d q0 = switching_values(k, c, b, y.head<8>());
  for (int i = 0; i < 2; ++i) f.mode[i] = std::abs(q0(i)) < bound ? 0 : (q0(i) > 0 ? 1 : -1);
  std::vector<ode::event<shoot_dim>> events;
  for (int i = 0; i < 2; ++i)
    events.push_back({[=](double, const shoot_vec& yy) {
                        return std::abs(switching_values(k, c, b, yy.head<8>())(i)) - bound;
                      },
                      ode::direction::both});
  shot out;
  double t = 0.0;
  for (int piece = 0; piece < 256; ++piece) {
    ode::dense_trajectory<shoot_dim> tr;
    // Steps of at most T / 128, so that a short excursion of |q_i| beyond the bound (two
    // crossings) is not stepped over between two accepted steps.
    ode::options opt = shooting_options();
    opt.max_step = max_step > 0.0 ? max_step : T / 128;
    const auto r = ode::integrate<shoot_dim>(f, t, y, T, opt, events, keep ? &tr : nullptr);
    if (keep) out.pieces.push_back(std::move(tr));
    t = r.t;
    y = r.x;
    if (r.status == ode::status::completed) {
      out.ok = true;
      break;
    }
    if (r.status != ode::status::event) break;
    // |q_i| = bound: hold the channel if |q_i| is rising, free it if falling (u is continuous, so
    // the rate of q is the same in either mode); a grazing touch changes nothing.
    const int i = r.event_index;
    shoot_vec dy;
    f(t, y, dy);
    const double qi = switching_values(k, c, b, y.head<8>())(i);
    // q is affine in z: its rate is the linear part applied to z'.
    const double rising = (qi > 0 ? 1.0 : -1.0) * switching_values(k, c, Eigen::Vector2d::Zero(), dy.head<8>())(i);
    const int before = f.mode[i];
    if (before == 0 && rising > 0) f.mode[i] = qi > 0 ? 1 : -1;
    if (before != 0 && rising < 0) f.mode[i] = 0;
    if (f.mode[i] != before) out.switches[i].push_back(t);
  }
  out.end = y;
  out.miss = y.head<4>();
  out.jacobian = Eigen::Map<const Eigen::Matrix<double, 8, 4>>(y.data() + 9).topRows<4>();
  out.energy = y(8);
  return out;
}

// Newton on p0 for x(T) = 0 with the control bound `bound`; backtracking on |x(T)|.
bool newton_costate(double k, double c, const Eigen::Vector2d& b, double bound, const vec4& x0, double T, vec4& p0,
                    int& iterations, double& miss) {
  const double tol = 1e-12 * (1.0 + x0.norm());
  shot s = shoot(k, c, b, bound, x0, p0, T);
  for (int it = 0; it < 40 && s.ok; ++it) {
    miss = s.miss.norm();
    if (miss <= tol) return true;
    ++iterations;
    const vec4 step = s.jacobian.colPivHouseholderQr().solve(-s.miss);
    if (!step.allFinite()) return false;
    double lambda = 1.0;
    bool accepted = false;
    for (int bt = 0; bt < 20; ++bt, lambda *= 0.5) {
      const shot t = shoot(k, c, b, bound, x0, p0 + lambda * step, T);
      if (t.ok && t.miss.norm() < miss) {
        p0 += lambda * step;
        s = t;
        accepted = true;
        break;
      }
    }
    if (!accepted) return false;
  }
  miss = s.miss.norm();
  return s.ok && miss <= tol;
}

Eigen::Vector4d angles_to_state(const Eigen::Vector2d& angles0, double c) {
  return {angles0(0), c * angles0(1), angles0(1), -c * angles0(0)};  // eq. (2.18)
}

}  // namespace

Eigen::Vector2d seed_energy_constants(const Eigen::Vector2d& angles0, double T, double c) {
  // Eqs. (2.39) at tau = 0: x1^0 = -alpha T^3 + c beta T^4 / 2, x3^0 = -beta T^3 - c alpha T^4 / 2.
  Eigen::Matrix2d M;
  const double T3 = T * T * T, T4 = T3 * T;
  M << -T3, 0.5 * c * T4,  //
      -0.5 * c * T4, -T3;
  return M.partialPivLu().solve(angles0);
}

Eigen::Matrix<double, 8, 1> seed_energy_extremal(double tau, double alpha, double beta, double T, double c) {
  const double s = tau - T, s2 = s * s, s3 = s2 * s, s4 = s3 * s;
  Eigen::Matrix<double, 8, 1> y;  // eqs. (2.39)
  y(0) = -c * beta * s4 - 2 * (alpha + c * T * beta) * s3 - T * (6 * alpha + c * T * beta) * s2 / 2;
  y(1) = -4 * c * beta * s3 - 6 * (alpha + c * T * beta) * s2 - T * (6 * alpha + c * T * beta) * s;
  y(2) = c * alpha * s4 - 2 * (beta - c * T * alpha) * s3 - T * (6 * beta - c * T * alpha) * s2 / 2;
  y(3) = 4 * c * alpha * s3 - 6 * (beta - c * T * alpha) * s2 - T * (6 * beta - c * T * alpha) * s;
  y(4) = -6 * (c * beta * s2 + c * T * beta * s - 4 * alpha);
  y(5) = -2 * c * beta * s3 - 3 * (2 * alpha + c * (T + 4) * beta) * s2 -
         (6 * (T + 4) * alpha + c * T * (T + 12) * beta) * s - 2 * T * (6 * alpha + c * T * beta);
  y(6) = 6 * (c * alpha * s2 + c * T * alpha * s + 4 * beta);
  y(7) = 2 * c * alpha * s3 - 3 * (2 * beta - c * (T + 4) * alpha) * s2 -
         (6 * (T + 4) * beta - c * T * (T + 12) * alpha) * s - 2 * T * (6 * beta - c * T * alpha);
  return y;
}

Eigen::Vector2d seed_energy_control(double tau, double alpha, double beta, double T, double c) {
  const auto y = seed_energy_extremal(tau, alpha, beta, T, c);
  // Eqs. (2.37) with k = 1 (the OCR's "x2 - c x5" is x2 - c x3, as eq. 2.26 has it).
  return {0.5 * (y(5) + y(1) - c * y(2)), 0.5 * (y(7) + y(3) + c * y(0))};
}

Eigen::Vector2d seed_saturation_polynomials(double tau, double alpha, double beta, double T, double c) {
  const double t2 = tau * tau, t3 = t2 * tau;  // eq. (2.40)
  const double P1 = 2 * c * beta * t3 + 3 * (2 * alpha - c * (T - 2) * beta) * t2 -
                    (6 * (T - 2) * alpha - c * T * (T - 6) * beta) * tau - T * (6 * alpha - c * T * beta);
  const double P2 = 2 * c * alpha * t3 - 3 * (2 * beta + c * (T - 2) * alpha) * t2 +
                    (6 * (T - 2) * beta + c * T * (T - 6) * alpha) * tau + T * (6 * beta + c * T * alpha);
  return {P1, P2};
}

bool seed_nonsaturating(double alpha, double beta, double T, double c) {
  // The cubics of eq. (2.40) peak at the ends of [0, T] or where their derivative vanishes.
  std::vector<double> points = {0.0, T};
  const std::array<std::array<double, 3>, 2> deriv = {{
      {6 * c * beta, 6 * (2 * alpha - c * (T - 2) * beta), -(6 * (T - 2) * alpha - c * T * (T - 6) * beta)},
      {6 * c * alpha, -6 * (2 * beta + c * (T - 2) * alpha), 6 * (T - 2) * beta + c * T * (T - 6) * alpha},
  }};
  for (const auto& d : deriv) {
    // d0 t^2 + d1 t + d2 = 0
    if (std::abs(d[0]) < 1e-300) {
      if (d[1] != 0.0) points.push_back(-d[2] / d[1]);
      continue;
    }
    const double disc = d[1] * d[1] - 4 * d[0] * d[2];
    if (disc < 0) continue;
    const double r = std::sqrt(disc);
    points.push_back((-d[1] + r) / (2 * d[0]));
    points.push_back((-d[1] - r) / (2 * d[0]));
  }
  for (double t : points) {
    if (!(t >= 0.0 && t <= T)) continue;
    if (seed_saturation_polynomials(t, alpha, beta, T, c).cwiseAbs().maxCoeff() > 1.0) return false;
  }
  return true;
}

bool seed_region_2_42(double alpha, double beta) {
  // Eq. (2.42) as printed (c = 0.1, T = 1); for alpha beta = 0 the two pairs coincide.
  if (alpha * beta >= 0) return std::abs(60 * alpha + beta) <= 10 && std::abs(60 * beta + alpha) <= 10;
  return std::abs(60 * alpha - beta) <= 10 && std::abs(60 * beta - alpha) <= 10;
}

double seed_energy(const Eigen::Vector2d& angles0, double T) {
  return 12.0 * angles0.squaredNorm() / (T * T * T);  // eq. (2.41)
}

Eigen::Vector2d wheels_energy_control(const wheels_energy_solution& s, double k, double c, double tau) {
  const Eigen::Vector2d& b = s.rates;
  if (s.mode == "rest") return -k * b;  // the voltage that cancels the back-EMF: zero motor torque
  if (s.alpha != 0.0 || s.beta != 0.0) return seed_energy_control(tau, s.alpha, s.beta, s.T, c);
  if (s.mode == "nonsaturating") {
    Eigen::Matrix<double, 10, 1> z0;
    z0 << s.x0, s.costate0, 1.0, 0.0;
    const Eigen::Matrix<double, 10, 1> z = (affine_hamiltonian(k, c, b) * tau).exp() * z0;
    return switching_values(k, c, b, z.head<8>());
  }
  // From the last knot at or before tau (the extremal at an interior step of the solve's own
  // integration), a short integration at the solve's step bound, instead of one from tau = 0.
  vec8 z0;
  z0 << s.x0, s.costate0;
  double t0 = 0.0;
  if (!s.knot_times.empty()) {
    const auto it = std::upper_bound(s.knot_times.begin(), s.knot_times.end(), tau);
    const std::size_t j = it == s.knot_times.begin() ? 0 : static_cast<std::size_t>(it - s.knot_times.begin()) - 1;
    z0 = s.knots[j];
    t0 = s.knot_times[j];
  }
  if (!(tau > t0)) return saturate(switching_values(k, c, b, z0), s.bound_scale);
  const shot r = shoot(k, c, b, s.bound_scale, z0.head<4>(), z0.tail<4>(), tau - t0, false, s.T / 128);
  return saturate(switching_values(k, c, b, r.end.head<8>()), s.bound_scale);
}

wheels_energy_solution wheels_min_energy(const Eigen::Vector2d& angles0, double T, double k, double c,
                                         roll_yaw_model model) {
  require_finite("attitude", "x0[0]", angles0(0));
  require_finite("attitude", "x0[2]", angles0(1));
  return wheels_min_energy_from_state(angles_to_state(angles0, c), T, k, c, model);
}

wheels_energy_solution wheels_min_energy_from_state(const Eigen::Vector4d& x0, double T, double k, double c,
                                                    roll_yaw_model model, std::optional<Eigen::Vector2d> rates) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) require_finite("attitude", "x0[" + std::to_string(i) + "]", x0(i));
  require_in_range("attitude", "T", T, 1e-6, 1e4);
  require_parameters(k, c);
  wheels_energy_solution s;
  s.T = T;
  s.x0 = x0;
  if (rates) {
    for (int i = 0; i < 2; ++i) require_finite("attitude", "b[" + std::to_string(i) + "]", (*rates)(i));
    if (model == roll_yaw_model::seed && (*rates - wheels_initial_rates(x0, c)).norm() > 0.0)
      throw input_error("b", "attitude: the seed's eqs. (2.37)-(2.41) start with the wheels at rest (b of eq. 2.7)");
  }
  const Eigen::Vector2d b = rates.value_or(wheels_initial_rates(x0, c));
  s.rates = b;
  auto finish = [&]() -> wheels_energy_solution& {
    s.summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  };
  if (model == roll_yaw_model::seed && k != 1.0)
    throw_input_error("attitude", "k", "1 for the seed's eqs. (2.37)-(2.41) (section 2.4b sets k = 1)", k);
  if (model == roll_yaw_model::seed && b.norm() > 1e-12 * (1.0 + x0.norm()))
    throw_input_error("attitude", "x0",
                      "initial body rates b = (x2 - c x3, x4 + c x1) = 0 for the seed's eqs. (2.37)-(2.41) "
                      "(section 2.4 assumes eq. 2.18; model exact takes any b)",
                      "b = (" + format_number(b(0)) + ", " + format_number(b(1)) + ")");
  if (x0.isZero()) {
    s.summary.status = solve::status::optimal;
    s.summary.reason = "already at rest: no control";
    s.mode = "rest";
    return finish();
  }
  // The wheel speeds y = C x - b start at 0 (eq. 2.3 with J^0 = 0) and must end at -b (x(T) = 0);
  // y_i' = -k y_i + u_i with |u_i| <= 1 keeps |y_i| < 1/k for every T.
  if (k * b.cwiseAbs().maxCoeff() >= 1.0) {
    const int i = k * std::abs(b(0)) >= k * std::abs(b(1)) ? 0 : 1;
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "the origin is unreachable in any T: the wheel speed must reach -b" + std::to_string(i + 1) +
                       " = " + format_number(-b(i)) + " but the back-EMF keeps it inside |y| < 1/k = " +
                       format_number(1.0 / k) + " (b = (x2 - c x3, x4 + c x1) of eq. 2.7)";
    return finish();
  }
  const int samples = 400;

  if (model == roll_yaw_model::seed) {
    const Eigen::Vector2d angles0(x0(0), x0(2));
    const Eigen::Vector2d ab = seed_energy_constants(angles0, T, c);
    s.alpha = ab(0);
    s.beta = ab(1);
    s.costate0 = seed_energy_extremal(0.0, s.alpha, s.beta, T, c).tail<4>();
    s.energy = seed_energy(angles0, T);
    for (int j = 0; j <= samples; ++j)
      s.max_control = std::max(s.max_control, seed_energy_control(T * j / samples, s.alpha, s.beta, T, c).cwiseAbs().maxCoeff());
    if (!seed_nonsaturating(s.alpha, s.beta, T, c)) {
      s.summary.status = solve::status::not_converged;
      s.summary.reason = "seed model: eq. (2.40) says the control saturates for this x0 and T; the seed leaves "
                         "the partly saturating control out (use model exact)";
      return finish();
    }
    // The seed's control applied to the exact dynamics of eq. (2.4).
    const roll_yaw_wheels dyn{k, c, Eigen::Vector2d::Zero()};
    auto rhs = [&](double t, const vec4& x, vec4& dx) {
      dx = dyn.rate(x, seed_energy_control(t, s.alpha, s.beta, T, c));
    };
    ode::options o;
    o.rtol = o.atol = 1e-13;
    s.terminal_miss = ode::integrate<4>(rhs, 0.0, x0, T, o).x.norm();
    s.mode = "nonsaturating";
    s.summary.status = solve::status::optimal;
    s.summary.reason = "seed model: eqs. (2.37)-(2.41), first order in c, nonsaturating by eq. (2.40); "
                       "terminal_miss is the exact-model miss of this control";
    return finish();
  }

  // Exact, unbounded: zt(T) = exp(G T) zt0 with x(T) = 0, zt = (x, p, 1, e).
  using vec10 = Eigen::Matrix<double, 10, 1>;
  using mat10 = Eigen::Matrix<double, 10, 10>;
  const mat10 G = affine_hamiltonian(k, c, b);
  const mat10 Phi = (G * T).exp();
  const vec4 p0 = Phi.block<4, 4>(0, 4).partialPivLu().solve(-Phi.block<4, 4>(0, 0) * x0 - Phi.block<4, 1>(0, 8));
  vec10 z0;
  z0 << x0, p0, 1.0, 0.0;
  {
    const mat10 step = (G * (T / samples)).exp();
    vec10 z = z0;
    const vec8 z0h = z0.head<8>();
    double h0 = hamiltonian(k, c, b, z0h, switching_values(k, c, b, z0h)), drift = 0.0;
    int best = 0;
    for (int j = 0; j <= samples; ++j) {
      const vec8 zh = z.head<8>();
      const Eigen::Vector2d q = switching_values(k, c, b, zh);
      if (q.cwiseAbs().maxCoeff() > s.max_control) {
        s.max_control = q.cwiseAbs().maxCoeff();
        best = j;
      }
      drift = std::max(drift, std::abs(hamiltonian(k, c, b, zh, q) - h0));
      z = step * z;
    }
    // Refine the peak between the neighbouring samples (Brent).
    const double lo = T * std::max(0, best - 1) / samples, hi = T * std::min(samples, best + 1) / samples;
    for (int i = 0; i < 2; ++i) {
      auto neg = [&](double t) {
        return -std::abs(switching_values(k, c, b, ((G * t).exp() * z0).head<8>())(i));
      };
      const auto r = boost::math::tools::brent_find_minima(neg, lo, hi, 40);
      s.max_control = std::max(s.max_control, -r.second);
    }
    s.summary.hamiltonian_drift = drift;
  }
  s.costate0 = p0;
  const vec10 zT = Phi * z0;
  s.terminal_miss = zT.head<4>().norm();
  s.summary.residual_norm = s.terminal_miss;
  if (s.max_control <= 1.0) {
    s.mode = "nonsaturating";
    s.energy = -0.5 * p0.dot(x0) + zT(9);  // = -p0.x0 / 2 for b = 0, the LQ value (p0 = -grad E)
    s.summary.status = solve::status::optimal;
    s.summary.reason = "exact: linear Hamiltonian system of eqs. (2.4), (2.22), (2.26) with the drift k b by its "
                       "matrix exponential; the control does not saturate";
    return finish();
  }

  // Saturating: T must allow the manoeuvre at all.
  const auto fastest = wheels_time_optimal(x0, k, c, roll_yaw_model::exact, b);
  s.min_settling_time = fastest.settling_time;
  if (fastest.summary.status == solve::status::optimal && T <= fastest.settling_time * (1.0 + 1e-9)) {
    s.summary.status = solve::status::infeasible;
    s.summary.reason = "T = " + format_number(T) + " is below the minimum settling time " +
                       format_number(fastest.settling_time) + " for this x0 (eq. 2.4, |u| <= 1)";
    return finish();
  }
  // Continuation in the control bound from the unbounded optimum (bound = max |u|) down to 1.
  vec4 p = p0;
  double bound = s.max_control, delta = 0.25 * (s.max_control - 1.0), miss = 0.0;
  int iterations = 0, steps = 0;
  while (bound > 1.0) {
    const double next = std::max(1.0, bound - delta);
    vec4 trial = p;
    if (newton_costate(k, c, b, next, x0, T, trial, iterations, miss)) {
      p = trial;
      bound = next;
      ++steps;
      delta *= 1.5;
    } else if (delta > 1e-6 * s.max_control) {
      delta *= 0.5;
    } else {
      break;
    }
  }
  s.summary.iterations = iterations;
  s.summary.continuation_steps = steps;
  s.bound_scale = bound;
  if (bound > 1.0) {
    s.summary.status = solve::status::not_converged;
    s.summary.reason = "saturating minimum-energy control: continuation in the control bound stopped at " +
                       format_number(bound) + " (shooting on p0 did not converge" +
                       (fastest.summary.status == solve::status::optimal
                            ? "; minimum settling time " + format_number(fastest.settling_time) + ")"
                            : "; the minimum settling time is unknown: " + fastest.summary.reason + ")");
    return finish();
  }
  const shot final = shoot(k, c, b, 1.0, x0, p, T, true);
  s.costate0 = p;
  // Knots for wheels_energy_control: the start and every step inside a piece (not the pieces'
  // first steps, which start on a saturation event, where the mode is ambiguous).
  s.knot_times = {0.0};
  s.knots = {(vec8() << x0, p).finished()};
  for (const auto& tr : final.pieces)
    for (std::size_t i = 1; i < tr.steps().size(); ++i) {
      s.knot_times.push_back(tr.steps()[i].t);
      s.knots.push_back(tr.steps()[i].x.head<8>());
    }
  s.energy = final.energy;
  s.terminal_miss = final.miss.norm();
  s.summary.residual_norm = s.terminal_miss;
  s.switch_times = final.switches;
  // Evidence along the extremal: H constant (sampled on every piece's steps and midpoints).
  double h0 = 0.0, drift = 0.0;
  bool first = true;
  s.max_control = 0.0;
  for (const auto& tr : final.pieces) {
    for (const auto& st : tr.steps()) {
      for (double frac : {0.0, 0.5}) {
        const vec8 z = tr.state(st.t + frac * st.h).head<8>();
        const Eigen::Vector2d u = saturate(switching_values(k, c, b, z), 1.0);
        const double h = hamiltonian(k, c, b, z, u);
        if (first) h0 = h;
        first = false;
        drift = std::max(drift, std::abs(h - h0));
        s.max_control = std::max(s.max_control, u.cwiseAbs().maxCoeff());
      }
    }
  }
  s.summary.hamiltonian_drift = drift;
  s.summary.max_condition_violation = 0.0;  // u = sat(q) maximises H pointwise by construction
  s.mode = "saturating";
  s.summary.status = solve::status::optimal;
  s.summary.reason = "exact: shooting on p0 with u = sat(q) (eqs. 2.24-2.26) and the exact Jacobian, by "
                     "continuation in the control bound from the unbounded solution";
  return finish();
}

}  // namespace primer::attitude
