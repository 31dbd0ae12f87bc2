// Reaction-wheel roll/yaw axes, seed 000 sections 2.3(b), 2.4(b) and Appendix II: the exact flow,
// the time-optimal solution against the generic engine and a linear program, the seed's first-order
// relations and mode tables, and the minimum-energy solution against a direct transcription.
#include "primer/attitude/wheels_roll_yaw.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <random>
#include <set>

#include "primer/attitude/wheels_pitch.hpp"
#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"
#include "primer/solve/optimal_control.hpp"
#include "support/lp.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace att = primer::attitude;
using primer::solve::status;
using vec4 = Eigen::Vector4d;
using vec2 = Eigen::Vector2d;

// Eq. (2.4) written out, integrated numerically (independently of the closed-form flow).
vec4 rhs_2_4(double k, double c, const vec2& b, const vec4& x, const vec2& u) {
  return {x(1), -k * x(1) + k * c * x(2) + c * x(3) + k * b(0) + u(0), x(3),
          -k * c * x(0) - c * x(1) - k * x(3) + k * b(1) + u(1)};
}

vec4 integrate_arcs(double k, double c, vec4 x, const std::vector<att::jets_arc>& arcs) {
  const vec2 b = att::wheels_initial_rates(x, c);
  primer::ode::options opt;
  opt.rtol = opt.atol = 1e-14;
  double t = 0.0;
  for (const auto& a : arcs) {
    auto rhs = [&](double, const vec4& y, vec4& dy) { dy = rhs_2_4(k, c, b, y, a.u); };
    x = primer::ode::integrate<4>(rhs, t, x, t + a.duration, opt).x;
    t += a.duration;
  }
  return x;
}

TEST(WheelsFlow, MatchesNumericalIntegrationAndTheMatrixExponential) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), ut(-3.0, 3.0);
  for (double k : {0.0, 1e-9, 1.0, 4.0}) {
    for (double c : {0.0, 1e-9, 0.1, 0.9}) {
      for (int trial = 0; trial < 12; ++trial) {
        const att::roll_yaw_wheels model{k, c, vec2(ux(rng), ux(rng))};
        const vec4 x(ux(rng), ux(rng), ux(rng), ux(rng));
        const vec2 u(ux(rng) > 0 ? 1 : -1, ux(rng) > 0 ? 1 : -1);
        const double tau = ut(rng);
        primer::ode::options opt;
        opt.rtol = opt.atol = 1e-14;
        auto rhs = [&](double, const vec4& y, vec4& dy) { dy = rhs_2_4(k, c, model.b, y, u); };
        const vec4 expected = primer::ode::integrate<4>(rhs, 0.0, x, tau, opt).x;
        const vec4 got = model.flow(tau, x, u);
        const double scale = 1.0 + expected.norm();
        EXPECT_LE((got - expected).norm(), 1e-12 * scale) << k << " " << c << " " << tau;
        // The homogeneous part against Eigen's matrix exponential (Pade, scaling and squaring).
        const vec4 hom = (model.system_matrix() * tau).exp() * x;
        EXPECT_LE((model.propagate(tau, x) - hom).norm(), 1e-12 * (1.0 + hom.norm())) << k << " " << c;
      }
    }
  }
}

// ---- time-optimal ----

vec4 random_state(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> ux(-r, r);
  return vec4(ux(rng), ux(rng), ux(rng), ux(rng));
}

TEST(WheelsTime, CertifiedOnRandomStates) {
  std::mt19937_64 rng(2026);
  for (int k = 0; k < primer::test::trials(600); ++k) {
    const vec4 x0 = random_state(rng, 0.3);
    const auto s = att::wheels_time_optimal(x0, 1.0, 0.1);
    ASSERT_EQ(s.summary.status, status::optimal) << x0.transpose() << ": " << s.summary.reason;
    EXPECT_LE(s.terminal_miss, 1e-12);
    EXPECT_LE(s.summary.max_condition_violation, 1e-10);
    EXPECT_LE(s.summary.switching_residual, 1e-10);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-10);
    // At most three switches in all (section 2.3b), and a Table 1.2 mode.
    EXPECT_LE(s.switch_times[0].size() + s.switch_times[1].size(), 3u);
    EXPECT_FALSE(s.mode.empty()) << x0.transpose();
    // H = p . f - 1 = 0 at t = 0 (free final time), from p0 and eq. (2.4) written out here.
    EXPECT_LE(std::abs(s.costate0.dot(rhs_2_4(1.0, 0.1, att::wheels_initial_rates(x0, 0.1), x0, s.arcs.front().u)) - 1.0),
              1e-9);
    if (k % 50 == 0) {
      EXPECT_LE(integrate_arcs(1.0, 0.1, x0, s.arcs).norm(), 1e-11);
    }
  }
}

TEST(WheelsTime, OtherDampingsAndCouplings) {
  std::mt19937_64 rng(99);
  // (c = 0 with k > 0 is left out: the faster axis is then singular, its switching function
  // identically zero, and no bang-bang certificate exists.)
  for (double k : {0.2, 3.0}) {
    for (double c : {0.02, 0.5}) {
      for (int j = 0; j < primer::test::trials(25); ++j) {
        const vec4 x0 = random_state(rng, 0.3);
        // Initial body rates whose disturbance k b nears the control authority 1 make the
        // manoeuvre long and the continuation fragile: kept to |k b_i| <= 0.6 here.
        if (k * att::wheels_initial_rates(x0, c).cwiseAbs().maxCoeff() > 0.6) continue;
        const auto s = att::wheels_time_optimal(x0, k, c);
        ASSERT_EQ(s.summary.status, status::optimal) << k << " " << c << " " << x0.transpose();
        EXPECT_LE(integrate_arcs(k, c, x0, s.arcs).norm(), 1e-11);
        EXPECT_LE(s.switch_times[0].size() + s.switch_times[1].size(), 3u);
      }
    }
  }
}

TEST(WheelsTime, ZeroDampingIsTheReactionJetProblem) {
  std::mt19937_64 rng(8);
  for (int k = 0; k < 50; ++k) {
    const vec4 x0 = random_state(rng, 0.3);
    const auto s = att::wheels_time_optimal(x0, 0.0, 0.1);
    ASSERT_EQ(s.summary.status, status::optimal);
    EXPECT_TRUE(near(s.settling_time, att::roll_yaw_time_optimal(x0, 0.1).settling_time, 1e-12));
  }
}

TEST(WheelsTime, AgreesWithTheGenericEngine) {
  std::mt19937_64 rng(77);
  for (int k = 0; k < primer::test::trials(8); ++k) {
    const vec4 x0 = random_state(rng, 0.3);
    const auto s = att::wheels_time_optimal(x0, 1.0, 0.1);
    const auto e = att::wheels_time_optimal_shooting(x0, 1.0, 0.1);
    ASSERT_EQ(e.summary.status, status::optimal) << e.summary.report();
    EXPECT_TRUE(near(e.settling_time, s.settling_time, 1e-9)) << x0.transpose();
    EXPECT_EQ(e.mode, s.mode) << x0.transpose();
  }
}

// LP feasibility of reaching the origin in time T: x(T) = free response (drift included) + sum of
// the cell integrals of the input, carried by exp(A t) alone.
bool reachable_lp(const vec4& x0, double k, double c, double T, int cells) {
  const att::roll_yaw_wheels model{k, c, att::wheels_initial_rates(x0, c)};
  const att::roll_yaw_wheels bare{k, c, vec2::Zero()};
  const double h = T / cells;
  const vec4 free = model.flow(T, x0, vec2::Zero());
  return primer::test::min_fuel_lp(free, cells, h, [&](int j) {
           Eigen::MatrixXd mk(4, 2);
           for (int i = 0; i < 2; ++i)
             mk.col(i) = bare.propagate(T - (j + 1) * h, bare.flow(h, vec4::Zero(), vec2::Unit(i)));
           return mk;
         }).has_value();
}

TEST(WheelsTime, MinimumTimeIsBracketedByALinearProgram) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < primer::test::trials(5); ++k) {
    const vec4 x0 = random_state(rng, 0.3);
    const double T = att::wheels_time_optimal(x0, 1.0, 0.1).settling_time;
    EXPECT_TRUE(reachable_lp(x0, 1.0, 0.1, T * 1.003, 800)) << x0.transpose();
    EXPECT_FALSE(reachable_lp(x0, 1.0, 0.1, T * 0.997, 800)) << x0.transpose();
  }
}

TEST(WheelsTime, AtRestNeedsNoControlAndBadInputThrows) {
  EXPECT_EQ(att::wheels_time_optimal(vec4::Zero(), 1.0, 0.1).mode, "rest");
  try {
    (void)att::wheels_time_optimal(vec4(0.1, 0, 0, 0), -1.0, 0.1);
    FAIL() << "no throw";
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "k");
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
}

// ---- Appendix II ----

// (b1, b2, x1^0, x3^0) of the exact initial state of a mode with intervals tau.
vec4 exact_relations(const std::string& mode, const std::array<double, 4>& tau, double k, double c) {
  const vec4 x0 = att::wheels_mode_initial_state(mode, tau, k, c);
  const vec2 b = att::wheels_initial_rates(x0, c);
  return {b(0), b(1), x0(0), x0(2)};
}

TEST(WheelsSeed, ModeInitialStateIsBroughtToTheOrigin) {
  const std::array<double, 4> tau{0.3, 0.2, 0.4, 0.1};
  for (const auto& m : att::time_optimal_modes()) {
    const vec4 x0 = att::wheels_mode_initial_state(m.label, tau, 1.0, 0.1);
    std::vector<att::jets_arc> arcs;
    for (int j = 0; j < 4; ++j) arcs.push_back({tau[j], vec2(m.u[j][0], m.u[j][1])});
    EXPECT_LE(integrate_arcs(1.0, 0.1, x0, arcs).norm(), 1e-12) << m.label;
  }
}

// Eqs. (II.1)-(II.7) are the expansion of the exact relation to first order in c: the error must
// fall like c^2 for every mode. An OCR slip in a c-term leaves an O(c) error; one in a c-free term
// an O(1) error at c = 0.
TEST(WheelsSeed, AppendixII1IsTheFirstOrderExpansionForAllTwelveModes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ut(0.05, 0.6);
  for (const auto& m : att::time_optimal_modes()) {
    for (int j = 0; j < 6; ++j) {
      const std::array<double, 4> tau{ut(rng), ut(rng), ut(rng), ut(rng)};
      for (double k : {1.0, 0.4}) {
        auto err = [&](double c) {
          return (att::seed_wheels_time_optimal_relations(m.label, tau, k, c) - exact_relations(m.label, tau, k, c))
              .norm();
        };
        EXPECT_LE(err(0.0), 1e-13) << m.label;
        const double e1 = err(0.02), e2 = err(0.01);
        EXPECT_GT(e1 / e2, 3.5) << m.label << " " << e1 << " " << e2;
        EXPECT_LT(e1 / e2, 4.5) << m.label << " " << e1 << " " << e2;
      }
    }
  }
}

TEST(WheelsSeed, FirstOrderSettlingTimeIsCloseForSmallC) {
  const vec4 x0(0.074, 0.013, 0.134, -0.007);  // the initial state of Fig. 2.4
  const auto exact = att::wheels_time_optimal(x0, 1.0, 0.1);
  const auto seed = att::wheels_time_optimal(x0, 1.0, 0.1, att::roll_yaw_model::seed);
  ASSERT_EQ(exact.summary.status, status::optimal) << exact.summary.reason;
  ASSERT_EQ(seed.summary.status, status::optimal) << seed.summary.reason;
  EXPECT_EQ(seed.mode, exact.mode);
  EXPECT_TRUE(near(seed.settling_time, exact.settling_time, 2e-3)) << seed.settling_time << " " << exact.settling_time;
  EXPECT_LT(seed.terminal_miss, 1e-2);
}

// The seed's numerical example of section 2.3(b) and Appendix II.2: with b1 = b2 = 0 only Modes
// I.2, II.2, III.2 and IV.2 occur (Fig. 2.1); with b1 = b2 = 0.2 Modes I.2, II.2, III.2, III.3,
// IV.1 and IV.2 (Fig. 2.3). The exact solutions on a grid of (x1^0, x3^0) must use those modes.
std::set<std::string> modes_on_grid(const vec2& b, double radius, int n) {
  std::set<std::string> seen;
  for (int i = 1; i <= n; ++i)
    for (int j = 0; j < 4 * n; ++j) {
      const double r = radius * i / n, th = 2 * M_PI * (j + 0.37) / (4 * n);
      const double x1 = r * std::cos(th), x3 = r * std::sin(th);
      const vec4 x0(x1, b(0) + 0.1 * x3, x3, b(1) - 0.1 * x1);  // eq. (2.7) with c = 0.1
      const auto s = att::wheels_time_optimal(x0, 1.0, 0.1);
      EXPECT_EQ(s.summary.status, status::optimal) << x0.transpose();
      seen.insert(s.mode);
    }
  return seen;
}

TEST(WheelsModes, ZeroRatesUseModesI2ToIV2Only) {
  const auto seen = modes_on_grid(vec2::Zero(), 0.5, std::max(3, primer::test::trials(6)));
  EXPECT_EQ(seen, (std::set<std::string>{"I.2", "II.2", "III.2", "IV.2"}));
  const auto admissible = att::wheels_admissible_modes(0.0, 0.0);
  EXPECT_EQ(std::set<std::string>(admissible.begin(), admissible.end()), seen);
}

TEST(WheelsModes, RatesPointTwoUseTheSixModesOfAppendixII2) {
  const auto admissible = att::wheels_admissible_modes(0.2, 0.2);
  const std::set<std::string> stated{"I.2", "II.2", "III.2", "III.3", "IV.1", "IV.2"};
  EXPECT_EQ(std::set<std::string>(admissible.begin(), admissible.end()), stated);
  const int n = std::max(3, primer::test::trials(8));
  const auto seen = modes_on_grid(vec2(0.2, 0.2), 0.8, n);
  for (const auto& m : seen) EXPECT_TRUE(stated.count(m)) << m;
  // On the full grid (256 states) every one of the six is used ("have to be used", App. II.2).
  if (n == 8) {
    EXPECT_EQ(seen, stated);
  }
}

TEST(WheelsModes, TableII1HoldsForTheExactSolutions) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ub(-0.3, 0.3), ux(-0.5, 0.5);
  for (int j = 0; j < primer::test::trials(300); ++j) {
    const vec2 b(ub(rng), ub(rng));
    const double x1 = ux(rng), x3 = ux(rng);
    const vec4 x0(x1, b(0) + 0.1 * x3, x3, b(1) - 0.1 * x1);
    const auto s = att::wheels_time_optimal(x0, 1.0, 0.1);
    ASSERT_EQ(s.summary.status, status::optimal);
    const auto admissible = att::wheels_admissible_modes(b(0), b(1));
    EXPECT_NE(std::find(admissible.begin(), admissible.end(), s.mode), admissible.end())
        << s.mode << " at b = " << b.transpose() << " (region " << att::wheels_rate_region(b(0), b(1)) << ")";
  }
}

// ---- minimum energy ----

// Direct transcription, independent of the Hamiltonian system: u piecewise constant on N cells,
// x(t) from the exact flow, E of eq. (2.21) by 6-point Gauss-Legendre on each cell (exact for the
// polynomial-times-exponential integrand to ~1e-15 on short cells), minimised subject to x(T) = 0
// through the KKT system of the quadratic program.
struct transcription {
  Eigen::MatrixXd Q;  // E = w^T Q w, w = (1, u_0, ..., u_{N-1})
  Eigen::MatrixXd X;  // x(T) = X w
};

// Any x0: b of eq. (2.7) enters the drift k b (the column of the constant 1 in w) and the wheel
// speed y = C x - b of the integrand u.(u - k y).
transcription transcribe_state(const vec4& x0, double T, double k, double c, int N) {
  const vec2 b = att::wheels_initial_rates(x0, c);
  const att::roll_yaw_wheels dyn{k, c, b};
  const att::roll_yaw_wheels free{k, c, vec2::Zero()};
  const int nw = 1 + 2 * N;  // w = (1, u_0, ..., u_{N-1})
  const double h = T / N;
  static const double gx[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                               0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
  static const double gw[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                               0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  Eigen::Matrix<double, 2, 4> C;
  C << 0, 1, -c, 0, c, 0, 0, 1;
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(4, nw);  // x_j = X w
  X.col(0) = x0;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(nw, nw);
  for (int j = 0; j < N; ++j) {
    Eigen::MatrixXd Uj = Eigen::MatrixXd::Zero(2, nw);
    Uj(0, 1 + 2 * j) = 1.0;
    Uj(1, 2 + 2 * j) = 1.0;
    for (int g = 0; g < 6; ++g) {
      const double s = 0.5 * h * (gx[g] + 1.0), wgt = 0.5 * h * gw[g];
      Eigen::MatrixXd Xs(4, nw);  // x(t_j + s) = exp(A s) x_j + int_0^s exp(A r) (B u_j + k B b) dr
      for (int col = 0; col < nw; ++col) Xs.col(col) = dyn.propagate(s, X.col(col));
      for (int i = 0; i < 2; ++i) Xs += free.flow(s, vec4::Zero(), vec2::Unit(i)) * Uj.row(i);
      Xs.col(0) += dyn.flow(s, vec4::Zero(), vec2::Zero());
      Eigen::MatrixXd Ys = C * Xs;  // y = C x - b
      Ys.col(0) -= b;
      Q += wgt * (Uj.transpose() * Uj - k * Uj.transpose() * Ys);
    }
    Eigen::MatrixXd Xn(4, nw);
    for (int col = 0; col < nw; ++col) Xn.col(col) = dyn.propagate(h, X.col(col));
    for (int i = 0; i < 2; ++i) Xn += free.flow(h, vec4::Zero(), vec2::Unit(i)) * Uj.row(i);
    Xn.col(0) += dyn.flow(h, vec4::Zero(), vec2::Zero());
    X = Xn;
  }
  Q = (0.5 * (Q + Q.transpose())).eval();  // eval: Q.transpose() aliases Q
  return {Q, X};
}

// min w^T Q w subject to X w = 0 and |u| <= bound, by a primal active-set method: the cells in
// `held` are fixed at +-bound, the rest solve the equality-constrained QP (KKT system); a free cell
// beyond the bound is held, a held cell whose multiplier has the wrong sign is released.
double transcribed_energy_state(const vec4& x0, double T, double k, double c, int N, double bound = 1e300) {
  const auto [Q, X] = transcribe_state(x0, T, k, c, N);
  const int nu = 2 * N;
  std::vector<int> held(nu, 0);  // 0 free, +-1 held at +-bound
  Eigen::VectorXd w(1 + nu);
  for (int round = 0; round < 200; ++round) {
    std::vector<int> free;
    for (int i = 0; i < nu; ++i)
      if (!held[i]) free.push_back(i);
    const int nf = static_cast<int>(free.size());
    Eigen::VectorXd fixed = Eigen::VectorXd::Zero(1 + nu);  // w with the free cells at 0
    fixed(0) = 1.0;
    for (int i = 0; i < nu; ++i) fixed(1 + i) = held[i] * bound;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nf + 4, nf + 4);
    Eigen::VectorXd r(nf + 4);
    const Eigen::VectorXd Qf = Q * fixed;
    for (int a = 0; a < nf; ++a) {
      for (int b = 0; b < nf; ++b) K(a, b) = 2.0 * Q(1 + free[a], 1 + free[b]);
      K.block(a, nf, 1, 4) = X.col(1 + free[a]).transpose();
      K.block(nf, a, 4, 1) = X.col(1 + free[a]);
      r(a) = -2.0 * Qf(1 + free[a]);
    }
    r.tail(4) = -X * fixed;
    const Eigen::VectorXd sol = K.partialPivLu().solve(r);
    w = fixed;
    for (int a = 0; a < nf; ++a) w(1 + free[a]) = sol(a);
    const Eigen::VectorXd lambda = sol.tail(4);
    bool changed = false;
    for (int a = 0; a < nf; ++a)
      if (std::abs(w(1 + free[a])) > bound) {
        held[free[a]] = w(1 + free[a]) > 0 ? 1 : -1;
        changed = true;
      }
    if (changed) continue;
    const Eigen::VectorXd grad = 2.0 * Q * w;
    for (int i = 0; i < nu; ++i) {
      if (!held[i]) continue;
      const double g = grad(1 + i) + X.col(1 + i).dot(lambda);  // d/du of the Lagrangian
      if (held[i] * g > 0) {  // moving inwards lowers E: release
        held[i] = 0;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return w.dot(Q * w);
}

double transcribed_energy(const vec2& angles0, double T, double k, double c, int N, double bound = 1e300) {
  return transcribed_energy_state(vec4(angles0(0), c * angles0(1), angles0(1), -c * angles0(0)), T, k, c, N, bound);
}

TEST(WheelsEnergy, ExactLQAgreesWithADirectTranscription) {
  for (const auto& [c, k] : std::vector<std::pair<double, double>>{{0.0, 1.0}, {0.1, 1.0}, {0.5, 2.0}}) {
    {
      const vec2 a(0.05, -0.03);
      const auto s = att::wheels_min_energy(a, 1.5, k, c);
      ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
      ASSERT_EQ(s.mode, "nonsaturating");
      EXPECT_LE(s.terminal_miss, 1e-12);
      EXPECT_LE(s.summary.hamiltonian_drift, 1e-12);
      const double e1 = transcribed_energy(a, 1.5, k, c, 40), e2 = transcribed_energy(a, 1.5, k, c, 80);
      // Piecewise-constant controls: the energy error falls like h^2 and is above the optimum.
      EXPECT_GT(e1, s.energy);
      EXPECT_GT(e2, s.energy);
      const double r = (e1 - s.energy) / (e2 - s.energy);
      EXPECT_GT(r, 3.6) << c << " " << k;
      EXPECT_LT(r, 4.4) << c << " " << k;
      EXPECT_LT((e2 - s.energy) / s.energy, 1e-3);
    }
  }
}

// E of eq. (2.21) along the exact solution, by quadrature of the integrand with the control applied
// to eq. (2.4) numerically: the value -p0.x0/2 and the terminal state are checked independently.
TEST(WheelsEnergy, EnergyIntegralAndTerminalStateByQuadrature) {
  const double k = 1.0, c = 0.1, T = 1.2;
  const auto s = att::wheels_min_energy(vec2(0.06, 0.04), T, k, c);
  ASSERT_EQ(s.mode, "nonsaturating");
  using vec5 = Eigen::Matrix<double, 5, 1>;
  auto rhs = [&](double t, const vec5& y, vec5& dy) {
    const vec4 x = y.head<4>();
    const vec2 u = att::wheels_energy_control(s, k, c, t);
    dy.head<4>() = rhs_2_4(k, c, vec2::Zero(), x, u);
    dy(4) = u(0) * (u(0) - k * (x(1) - c * x(2))) + u(1) * (u(1) - k * (x(3) + c * x(0)));
  };
  vec5 y0;
  y0 << s.x0, 0.0;
  primer::ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  const auto r = primer::ode::integrate<5>(rhs, 0.0, y0, T, opt);
  EXPECT_LE(r.x.head<4>().norm(), 1e-11);
  EXPECT_TRUE(near(r.x(4), s.energy, 1e-10));
}

// At c = 0 eq. (2.41) is exact for every k: with y = x2 the integrand of eq. (2.21) is
// (y' + k y)^2 - k (y' + k y) y, whose integral is int y'^2 (boundary terms vanish), minimised by
// the cubic. For c > 0 the seed claims first order; the error must vanish faster than c.
TEST(WheelsEnergy, SeedEnergy241IsExactAtZeroCouplingAndFirstOrderInC) {
  const vec2 a(0.07, 0.05);
  for (double k : {1.0, 2.5})
    EXPECT_TRUE(near(att::wheels_min_energy(a, 1.3, k, 0.0).energy, att::seed_energy(a, 1.3), 1e-12));
  auto err = [&](double c) { return std::abs(att::wheels_min_energy(a, 1.0, 1.0, c).energy - att::seed_energy(a, 1.0)); };
  const double e1 = err(0.04), e2 = err(0.02);
  EXPECT_GT(e1 / e2, 3.5) << e1 << " " << e2;  // O(c^2)
  EXPECT_LT(e1 / e2, 4.5) << e1 << " " << e2;
}

// Eqs. (2.39) against the exact extremal (k = 1): the difference falls like c^2.
TEST(WheelsEnergy, SeedExtremal239IsTheFirstOrderSolution) {
  const vec2 a(0.08, -0.05);
  const double T = 1.0;
  auto err = [&](double c) {
    const auto ex = att::wheels_min_energy(a, T, 1.0, c);
    const vec2 ab = att::seed_energy_constants(a, T, c);
    double e = 0.0;
    for (int j = 0; j <= 20; ++j) {
      const double t = T * j / 20;
      e = std::max(e, (att::wheels_energy_control(ex, 1.0, c, t) - att::seed_energy_control(t, ab(0), ab(1), T, c)).norm());
    }
    e = std::max(e, (ex.costate0 - att::seed_energy_extremal(0.0, ab(0), ab(1), T, c).tail<4>()).norm());
    return e;
  };
  EXPECT_LE(err(0.0), 1e-12);
  const double e1 = err(0.04), e2 = err(0.02);
  EXPECT_GT(e1 / e2, 3.5) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 4.5) << e1 << " " << e2;
}

// Eq. (2.40) is -u1 and u2 of eqs. (2.37), (2.39) to first order in c.
TEST(WheelsEnergy, SaturationPolynomials240AreTheSeedControls) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ua(-0.2, 0.2), ut(0.0, 1.0);
  for (int j = 0; j < 50; ++j) {
    const double al = ua(rng), be = ua(rng), T = 0.5 + 2 * ut(rng), t = T * ut(rng);
    auto err = [&](double c) {
      const vec2 u = att::seed_energy_control(t, al, be, T, c);
      const vec2 P = att::seed_saturation_polynomials(t, al, be, T, c);
      return std::abs(P(0) + u(0)) + std::abs(P(1) - u(1));
    };
    EXPECT_LE(err(0.0), 1e-13);
    EXPECT_LE(err(1e-3), 1e-6 * (1 + T * T * T * T));  // no O(c) residue
  }
}

// Eq. (2.42) is eq. (2.40) for c = 0.1, T = 1 (the extremes lie at tau = 0 and T).
TEST(WheelsEnergy, Region242IsCondition240ForTheSeedExample) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> ua(-0.25, 0.25);
  int inside = 0;
  for (int j = 0; j < 4000; ++j) {
    const double al = ua(rng), be = ua(rng);
    const bool seed = att::seed_region_2_42(al, be);
    EXPECT_EQ(seed, att::seed_nonsaturating(al, be, 1.0, 0.1)) << al << " " << be;
    inside += seed;
  }
  EXPECT_GT(inside, 100);
}

// The boundary of the nonsaturating region (Fig. 2.10, eqs. 2.40/2.42) against the exact one: the
// exact control is linear in x0, so along a ray the exact boundary is at 1 / max|u(unit x0)|.
TEST(WheelsEnergy, NonsaturatingRegionBoundaryMatchesTheExactOneToFirstOrder) {
  const double T = 1.0;
  auto radii = [&](double c, double th) {
    const vec2 dir(std::cos(th), std::sin(th));
    const double r_exact = 1.0 / att::wheels_min_energy(dir, T, 1.0, c).max_control;
    const vec2 ab = att::seed_energy_constants(dir, T, c);
    // Bisection on the seed's test (scale-invariant: alpha, beta are linear in x0).
    double lo = 0.0, hi = 1.0;
    for (int j = 0; j < 60; ++j) {
      const double mid = 0.5 * (lo + hi);
      (att::seed_nonsaturating(mid * ab(0), mid * ab(1), T, c) ? lo : hi) = mid;
    }
    return std::pair{r_exact, lo};
  };
  for (double th : {0.1, 0.8, 2.0, 3.5, 5.0}) {
    const auto [re1, rs1] = radii(0.1, th);
    EXPECT_LT(std::abs(re1 - rs1) / re1, 0.02) << th << " " << re1 << " " << rs1;
    const auto [re2, rs2] = radii(0.05, th);
    const auto [re0, rs0] = radii(0.0, th);
    // c = 0: each axis is the pitch problem, |x^0| <= T^2 / 6 per axis (eq. 2.30, kT <= 2).
    EXPECT_TRUE(near(rs0, re0, 1e-9));
    EXPECT_TRUE(near(re0, T * T / 6 / std::max(std::abs(std::cos(th)), std::abs(std::sin(th))), 1e-9));
    EXPECT_LT(std::abs(re2 - rs2), 0.35 * std::abs(re1 - rs1) + 1e-12) << th;  // shrinks at least like c^1.5
  }
  // Where eq. (2.42) says the boundary is, the exact control just reaches 1 to within first order.
  const vec2 a = 0.999 * radii(0.1, 0.8).second * vec2(std::cos(0.8), std::sin(0.8));
  EXPECT_EQ(att::wheels_min_energy(a, T, 1.0, 0.1, att::roll_yaw_model::seed).mode, "nonsaturating");
}

TEST(WheelsEnergy, SaturatingControlByShootingWithContinuation) {
  const double k = 1.0, c = 0.1, T = 1.0;
  const vec2 a(0.2, 0.1);  // outside the nonsaturating region of Fig. 2.10, inside the reachable one
  const auto lq = att::wheels_min_energy(0.01 * a, T, k, c);
  ASSERT_EQ(lq.mode, "nonsaturating");
  const auto s = att::wheels_min_energy(a, T, k, c);
  ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
  EXPECT_EQ(s.mode, "saturating");
  EXPECT_LE(s.terminal_miss, 1e-10);
  EXPECT_LE(s.max_control, 1.0 + 1e-12);
  EXPECT_LE(s.summary.hamiltonian_drift, 1e-9);
  EXPECT_FALSE(s.switch_times[0].empty() && s.switch_times[1].empty());
  // More than the unbounded optimum (which scales with |x0|^2), less than twice it here.
  const double unbounded = lq.energy * 1e4;
  EXPECT_GT(s.energy, unbounded);
  EXPECT_LT(s.energy, 2 * unbounded);
  // The control applied to eq. (2.4) numerically (piecewise between the saturation switches,
  // where u has kinks) reaches the origin.
  auto rhs = [&](double t, const vec4& x, vec4& dx) { dx = rhs_2_4(k, c, vec2::Zero(), x, att::wheels_energy_control(s, k, c, t)); };
  primer::ode::options opt;
  opt.rtol = opt.atol = 1e-12;
  std::vector<double> cuts = {0.0, T};
  for (const auto& ch : s.switch_times) cuts.insert(cuts.end(), ch.begin(), ch.end());
  std::sort(cuts.begin(), cuts.end());
  vec4 x = s.x0;
  for (std::size_t j = 0; j + 1 < cuts.size(); ++j) x = primer::ode::integrate<4>(rhs, cuts[j], x, cuts[j + 1], opt).x;
  EXPECT_LE(x.norm(), 1e-10);
}

// The saturating solution against the bounded direct transcription (an active-set QP on piecewise-
// constant controls, independent of the costate): its energy converges to the shooting one.
TEST(WheelsEnergy, SaturatingEnergyAgreesWithABoundedDirectTranscription) {
  const vec2 a(0.2, 0.1);
  const auto s = att::wheels_min_energy(a, 1.0, 1.0, 0.1);
  ASSERT_EQ(s.mode, "saturating");
  const double e1 = transcribed_energy(a, 1.0, 1.0, 0.1, 40, 1.0), e2 = transcribed_energy(a, 1.0, 1.0, 0.1, 80, 1.0);
  EXPECT_GT(e1, s.energy);
  EXPECT_GT(e2, s.energy);
  EXPECT_LT(e2 - s.energy, 0.6 * (e1 - s.energy)) << e1 << " " << e2 << " " << s.energy;
  EXPECT_LT((e2 - s.energy) / s.energy, 2e-3);
}

// Fig. 2.10: the broken line (states restorable in time <= 1, from the time-optimal solution)
// encloses the nonsaturating region; between them the control saturates, beyond it T = 1 is
// infeasible. Along rays: the radius where the minimum time is 1, by bisection on the exact
// time-optimal solver, against the energy solver's verdicts just inside and outside.
// (th = 0 is also the regression case of a short excursion of |q2| beyond the bound that a long
// integration step stepped over, which made x(T; p0) jump and stalled the continuation at 1.0012.)
TEST(WheelsEnergy, Figure210TimeOneBoundaryEnclosesTheNonsaturatingRegion) {
  for (double th : {0.0, 0.3, 1.2, 4.0}) {
    const vec2 dir(std::cos(th), std::sin(th));
    auto tmin = [&](double r) {
      const vec4 x0(r * dir(0), 0.1 * r * dir(1), r * dir(1), -0.1 * r * dir(0));  // eq. (2.18)
      return att::wheels_time_optimal(x0, 1.0, 0.1).settling_time;
    };
    double lo = 0.05, hi = 1.0;
    for (int j = 0; j < 40; ++j) {
      const double mid = 0.5 * (lo + hi);
      (tmin(mid) < 1.0 ? lo : hi) = mid;
    }
    const double r_time = lo, r_free = 1.0 / att::wheels_min_energy(dir, 1.0, 1.0, 0.1).max_control;
    EXPECT_GT(r_time, 1.05 * r_free) << th;
    const auto inside = att::wheels_min_energy(0.99 * r_time * dir, 1.0, 1.0, 0.1);
    EXPECT_EQ(inside.summary.status, status::optimal) << th << ": " << inside.summary.reason;
    EXPECT_EQ(inside.mode, "saturating");
    EXPECT_LE(inside.terminal_miss, 1e-10);
    EXPECT_EQ(att::wheels_min_energy(1.01 * r_time * dir, 1.0, 1.0, 0.1).summary.status, status::infeasible) << th;
  }
}

TEST(WheelsEnergy, BelowTheMinimumSettlingTimeIsInfeasible) {
  const vec2 a(0.3, 0.2);
  const vec4 x0(0.3, 0.02, 0.2, -0.03);
  const double Tmin = att::wheels_time_optimal(x0, 1.0, 0.1).settling_time;
  const auto s = att::wheels_min_energy(a, 0.9 * Tmin, 1.0, 0.1);
  EXPECT_EQ(s.summary.status, status::infeasible);
  EXPECT_TRUE(near(s.min_settling_time, Tmin, 1e-12));
  EXPECT_NE(s.summary.reason.find(primer::format_number(Tmin)), std::string::npos) << s.summary.reason;
}

TEST(WheelsEnergy, SeedModelNeedsUnitDamping) {
  try {
    (void)att::wheels_min_energy(vec2(0.1, 0.1), 1.0, 2.0, 0.1, att::roll_yaw_model::seed);
    FAIL() << "no throw";
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "k");
  }
  try {
    (void)att::wheels_min_energy(vec2(0.1, 0.1), -1.0, 1.0, 0.1);
    FAIL() << "no throw";
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "T");
  }
}

// Eq. (2.21)'s normalisation: for one axis (c = 0) the SI equations (2.1)-(2.3) with V = V0 u(t/t_m)
// give the motor energy int V (V + J/K_s) / R_a dt = (V0^2 t_m / R_a) E.
TEST(WheelsEnergy, Equation221IsTheMotorEnergyInUnitsOfV0SquaredTmOverRa) {
  const double A = 40.0, Iw = 0.05, Ra = 2.0, Kt = 0.3, Ks = 0.4, V0 = 12.0, w0 = 0.01;
  const double tm = std::sqrt(A * Ra / (Kt * V0)), k = tm * Kt / (Ks * Iw * Ra);  // eq. (2.6)
  auto u = [](double tau) { return 0.8 * std::sin(3.0 * tau) - 0.2; };
  const double T = 2.0;
  using vec3 = Eigen::Vector3d;
  primer::ode::options opt;
  opt.rtol = opt.atol = 1e-13;
  // SI: A w' = M = (K_t / R_a)(V + J / K_s), J = A (w0 - w) / I_w; the power W = V (V + J/K_s) / R_a.
  auto si = [&](double t, const vec3& y, vec3& dy) {
    const double V = V0 * u(t / tm), J = A * (w0 - y(0)) / Iw;
    dy << (Kt / Ra) * (V + J / Ks) / A, V * (V + J / Ks) / Ra, 0.0;
  };
  const auto r_si = primer::ode::integrate<3>(si, 0.0, vec3(w0, 0, 0), T * tm, opt);
  // Normalised: x2 = t_m w, x2' = -k x2 + k b + u, b = t_m w0; E = int u (u - k (x2 - b)).
  auto nd = [&](double tau, const vec3& y, vec3& dy) {
    const double b = tm * w0;
    dy << -k * y(0) + k * b + u(tau), u(tau) * (u(tau) - k * (y(0) - b)), 0.0;
  };
  const auto r_nd = primer::ode::integrate<3>(nd, 0.0, vec3(tm * w0, 0, 0), T, opt);
  EXPECT_TRUE(near(r_nd.x(0), tm * r_si.x(0), 1e-10));
  EXPECT_TRUE(near(r_si.x(1), V0 * V0 * tm / Ra * r_nd.x(1), 1e-10));
}

// ---- minimum energy from any initial state (b != 0) ----

// The unbounded optimum in closed form, independent of the Hamiltonian system and of k: with
// z = x1 + i x3, w = z' and the wheel speeds Y = y1 + i y2 = w + i c z - b (Y(0) = 0 by eq. 2.7),
// E = int |Y'|^2 + (k/2) |b|^2 and Y' = e^{-ict} g' for g = e^{ict} w. Minimising int |g'|^2 subject
// to g(0) = w0, g(T) = 0 and int e^{-ict} g = -z0 gives g'' proportional to e^{ict}:
// g = A + B t + M e^{ict} (c > 0). The control is U = Y' + k Y: U(0) = g'(0), U(T) = e^{-icT} g'(T) - k b.
struct closed_form_energy {
  double energy;
  vec2 u0, uT;
};
closed_form_energy unbounded_closed_form(const vec4& x0, double T, double k, double c) {
  using cplx = std::complex<double>;
  const cplx z0(x0(0), x0(2)), w0(x0(1), x0(3)), ic(0.0, c), s = -ic;
  const vec2 bv = att::wheels_initial_rates(x0, c);
  const cplx b(bv(0), bv(1)), E = std::exp(ic * T), Es = std::exp(s * T);
  const cplx I0 = (Es - 1.0) / s, I1 = (Es * (s * T - 1.0) + 1.0) / (s * s);  // int e^{st}, int t e^{st}
  Eigen::Matrix3cd M;
  M << 1.0, 0.0, 1.0,  //
      1.0, T, E,       //
      I0, I1, T;
  const Eigen::Vector3cd abm = M.partialPivLu().solve(Eigen::Vector3cd(w0, 0.0, -z0));
  const cplx A = abm(0), B = abm(1), Mc = abm(2);
  (void)A;
  const double g2 = (std::norm(B) + c * c * std::norm(Mc)) * T + 2.0 * (std::conj(B) * Mc * (E - 1.0)).real();
  const cplx u0 = B + ic * Mc, uT = std::conj(E) * (B + ic * Mc * E) - k * b;
  return {g2 + 0.5 * k * std::norm(b), vec2(u0.real(), u0.imag()), vec2(uT.real(), uT.imag())};
}

TEST(WheelsEnergyRates, UnboundedSolutionMatchesTheClosedFormForAnyK) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> ut(0.8, 3.0), uk(0.0, 3.0), uc(0.05, 0.8);
  const int n = primer::test::trials(200);
  int solved = 0;
  for (int j = 0; j < n; ++j) {
    const double T = ut(rng), k = uk(rng), c = uc(rng);
    const vec4 x0 = random_state(rng, 0.02);
    const auto s = att::wheels_min_energy_from_state(x0, T, k, c);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
    if (s.mode != "nonsaturating") continue;
    ++solved;
    const auto cf = unbounded_closed_form(x0, T, k, c);
    EXPECT_TRUE(near(s.energy, cf.energy, 1e-9)) << j;
    EXPECT_LE((att::wheels_energy_control(s, k, c, 0.0) - cf.u0).norm(), 1e-9 * (1 + cf.u0.norm())) << j;
    EXPECT_LE((att::wheels_energy_control(s, k, c, T) - cf.uT).norm(), 1e-9 * (1 + cf.uT.norm())) << j;
    EXPECT_LE(s.terminal_miss, 1e-12);
    EXPECT_LE(s.summary.hamiltonian_drift, 1e-11);
    const vec2 b = att::wheels_initial_rates(x0, c);
    EXPECT_GE(s.energy, 0.5 * k * b.squaredNorm());  // the wheels' final kinetic energy
  }
  EXPECT_GT(solved, n / 2);
}

// E of the b != 0 extremal by quadrature: the control applied to eq. (2.4) (written out here),
// the input power u.(u - k y) and, separately, int |y'|^2 + k |b|^2 / 2 (the two agree only if the
// wheel speed starts at 0 and ends at -b).
TEST(WheelsEnergyRates, EnergyIntegralAndTerminalStateByQuadrature) {
  const double k = 1.3, c = 0.2, T = 1.4;
  for (const vec4& x0 : {vec4(0.05, -0.03, 0.02, 0.04), vec4(0.26, 0.13, -0.13, 0.195)}) {
    const auto s = att::wheels_min_energy_from_state(x0, T, k, c);
    ASSERT_EQ(s.summary.status, status::optimal) << s.summary.reason;
    EXPECT_EQ(s.mode, x0(0) < 0.1 ? "nonsaturating" : "saturating");
    const vec2 b = att::wheels_initial_rates(x0, c);
    using vec6 = Eigen::Matrix<double, 6, 1>;
    auto rhs = [&](double t, const vec6& y, vec6& dy) {
      const vec4 x = y.head<4>();
      const vec2 u = att::wheels_energy_control(s, k, c, t);
      dy.head<4>() = rhs_2_4(k, c, b, x, u);
      const vec2 w(x(1) - c * x(2) - b(0), x(3) + c * x(0) - b(1));  // wheel speeds
      dy(4) = u.dot(u - k * w);
      dy(5) = (u - k * w).squaredNorm();  // |y'|^2
    };
    vec6 y0;
    y0 << x0, 0.0, 0.0;
    primer::ode::options opt;
    opt.rtol = opt.atol = 1e-12;
    std::vector<double> cuts = {0.0, T};
    for (const auto& ch : s.switch_times) cuts.insert(cuts.end(), ch.begin(), ch.end());
    std::sort(cuts.begin(), cuts.end());
    vec6 y = y0;
    for (std::size_t j = 0; j + 1 < cuts.size(); ++j) y = primer::ode::integrate<6>(rhs, cuts[j], y, cuts[j + 1], opt).x;
    EXPECT_LE(y.head<4>().norm(), 1e-10) << s.mode;
    EXPECT_TRUE(near(y(4), s.energy, 1e-9)) << s.mode;
    EXPECT_TRUE(near(y(5) + 0.5 * k * b.squaredNorm(), s.energy, 1e-9)) << s.mode;
  }
}

// c = 0 uncouples the axes: each is the pitch problem of eq. (2.5) with b3 = the axis rate, solved
// by the pitch solver's closed-form arcs (independent code), saturating or not.
TEST(WheelsEnergyRates, UncoupledAxesAreTwoPitchProblems) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> uk(0.3, 2.0), ur(1.05, 2.0);
  int saturating = 0;
  const int n = primer::test::trials(12, 12);  // 30 ms each under the sanitizers
  for (int j = 0; j < n; ++j) {
    const double k = uk(rng);
    vec4 x0 = random_state(rng, 0.4);
    x0(1) *= 0.8 / k;  // |k x2|, |k x4| < 1 (feasible)
    x0(3) *= 0.8 / k;
    const double Tmin = std::max(att::wheels_pitch_min_settling_time(x0(0), x0(1), k),
                                 att::wheels_pitch_min_settling_time(x0(2), x0(3), k));
    const double T = ur(rng) * Tmin;
    const auto s = att::wheels_min_energy_from_state(x0, T, k, 0.0);
    ASSERT_EQ(s.summary.status, status::optimal) << j << ": " << s.summary.reason;
    const auto roll = att::wheels_pitch_energy_optimal(x0(0), x0(1), T, k);
    const auto yaw = att::wheels_pitch_energy_optimal(x0(2), x0(3), T, k);
    ASSERT_EQ(roll.summary.status, status::optimal) << roll.summary.reason;
    ASSERT_EQ(yaw.summary.status, status::optimal) << yaw.summary.reason;
    EXPECT_TRUE(near(s.energy, roll.energy + yaw.energy, 1e-8)) << j << " " << s.mode;
    for (double t : {0.1 * T, 0.5 * T, 0.9 * T}) {
      const vec2 u = att::wheels_energy_control(s, k, 0.0, t);
      EXPECT_NEAR(u(0), roll.control(t), 1e-6) << j << " " << t;
      EXPECT_NEAR(u(1), yaw.control(t), 1e-6) << j << " " << t;
    }
    saturating += s.mode == "saturating";
  }
  EXPECT_GT(saturating, 0);
}

// Random states with nonzero rates, against the direct transcription (piecewise-constant controls,
// active-set QP on the exact cell integrals with the drift k b): nonsaturating at half the
// nonsaturating radius (the solution is linear in x0, b with it), saturating at 1.3 times it
// where T exceeds the minimum settling time.
TEST(WheelsEnergyRates, AgreesWithADirectTranscription) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> ut(1.0, 2.5);
  const int n = primer::test::trials(6, 6);  // 4 s each under the sanitizers
  int saturating = 0;
  for (int j = 0; j < n; ++j) {
    const double k = 1.0, c = 0.1, T = ut(rng);
    const vec4 dir = random_state(rng, 1.0);
    const double radius = 1.0 / att::wheels_min_energy_from_state(dir, T, k, c).max_control;
    for (double f : {0.5, 1.3}) {
      const vec4 x0 = f * radius * dir;
      const auto s = att::wheels_min_energy_from_state(x0, T, k, c);
      if (s.summary.status == status::infeasible) continue;
      ASSERT_EQ(s.summary.status, status::optimal) << j << " " << f << ": " << s.summary.reason;
      EXPECT_EQ(s.mode, f < 1 ? "nonsaturating" : "saturating");
      const double bound = f < 1 ? 1e300 : 1.0;
      const double e1 = transcribed_energy_state(x0, T, k, c, 40, bound), e2 = transcribed_energy_state(x0, T, k, c, 80, bound);
      EXPECT_GT(e1, s.energy) << j << " " << f;
      EXPECT_GT(e2, s.energy) << j << " " << f;
      EXPECT_LT(e2 - s.energy, 0.6 * (e1 - s.energy)) << e1 << " " << e2 << " " << s.energy;
      EXPECT_LT((e2 - s.energy) / s.energy, 2e-3) << j << " " << f;
      saturating += f > 1;
    }
  }
  EXPECT_GT(saturating, 0);
}

// As b -> 0 the b != 0 solution tends to the b = 0 one of eq. (2.18): E and p0 are continuous
// (the LQ solution is linear in (x0, b)).
TEST(WheelsEnergyRates, ReducesToTheZeroRateSolution) {
  const vec2 a(0.06, -0.04);
  const double k = 1.0, c = 0.1, T = 1.2;
  const auto ref = att::wheels_min_energy(a, T, k, c);
  const vec4 x_rest(a(0), c * a(1), a(1), -c * a(0));
  double prev = 0.0;
  for (double d : {1e-2, 1e-3, 1e-4}) {
    const auto s = att::wheels_min_energy_from_state(x_rest + vec4(0, d, 0, -d), T, k, c);
    const double err = std::abs(s.energy - ref.energy) + (s.costate0 - ref.costate0).norm();
    if (prev > 0) {
      EXPECT_LT(err, 0.2 * prev) << d;
    }
    prev = err;
  }
  const auto same = att::wheels_min_energy_from_state(x_rest, T, k, c);
  EXPECT_TRUE(near(same.energy, 12 * a.squaredNorm() / (T * T * T), 0.02));  // eq. (2.41), first order in c
}

// Feasibility: the wheel speeds must reach -b with |y_i| < 1/k, and T must exceed the minimum
// settling time of the time-optimal solver for this x0 (b != 0).
TEST(WheelsEnergyRates, InfeasibleBeyondTheBackEmfLimitOrBelowTheMinimumTime) {
  const double k = 2.0, c = 0.1;
  const vec4 fast(0.0, 0.55, 0.0, 0.0);  // b1 = 0.55: |k b1| = 1.1
  const auto s = att::wheels_min_energy_from_state(fast, 50.0, k, c);
  EXPECT_EQ(s.summary.status, status::infeasible);
  EXPECT_NE(s.summary.reason.find("back-EMF"), std::string::npos) << s.summary.reason;
  const vec4 x0(0.1, 0.2, -0.05, 0.1);
  const auto fastest = att::wheels_time_optimal(x0, k, c);
  ASSERT_EQ(fastest.summary.status, status::optimal) << fastest.summary.reason;
  const auto low = att::wheels_min_energy_from_state(x0, 0.95 * fastest.settling_time, k, c);
  EXPECT_EQ(low.summary.status, status::infeasible);
  EXPECT_NE(low.summary.reason.find(primer::format_number(fastest.settling_time)), std::string::npos) << low.summary.reason;
  const auto ok = att::wheels_min_energy_from_state(x0, 1.05 * fastest.settling_time, k, c);
  EXPECT_EQ(ok.summary.status, status::optimal) << ok.summary.reason;
  EXPECT_EQ(ok.mode, "saturating");
  EXPECT_LE(ok.terminal_miss, 1e-10);
  try {
    (void)att::wheels_min_energy_from_state(x0, 1.0, 1.0, c, att::roll_yaw_model::seed);
    FAIL() << "no throw";
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "x0");
  }
}

}  // namespace
