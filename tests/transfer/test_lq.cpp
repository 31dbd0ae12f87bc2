// The linear-quadratic engine (primer/transfer/lq.hpp) against closed forms derived by hand
// (docs/SEEDS.md, chapter 3: the double integrator) and against a direct transcription.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "primer/transfer/lq.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"
#include "transcription.hpp"

namespace {

using primer::test::near;
using namespace primer::transfer;

// x'' = u, Phi integrated by the engine.
struct double_integrator {
  static constexpr int state_dim = 2, control_dim = 1;
  [[nodiscard]] matrix<2, 2> a(double) const { return (matrix<2, 2>() << 0, 1, 0, 0).finished(); }
  [[nodiscard]] matrix<2, 1> b(double) const { return {0.0, 1.0}; }
};

// The same with its closed-form Phi(t, s): W by quadrature.
struct double_integrator_closed : double_integrator {
  [[nodiscard]] matrix<2, 2> transition(double t, double s) const {
    return (matrix<2, 2>() << 1, t - s, 0, 1).finished();
  }
};

// x1' = u, x2' = 0: x2 is uncontrollable.
struct half_controllable {
  static constexpr int state_dim = 2, control_dim = 1;
  [[nodiscard]] matrix<2, 2> a(double) const { return matrix<2, 2>::Zero(); }
  [[nodiscard]] matrix<2, 1> b(double) const { return {1.0, 0.0}; }
};

// A parametrically forced oscillator x'' = -(1 + 0.5 cos 2 tau) x + (1 + 0.3 sin tau) u.
struct mathieu {
  static constexpr int state_dim = 2, control_dim = 1;
  [[nodiscard]] matrix<2, 2> a(double t) const {
    return (matrix<2, 2>() << 0, 1, -1.0 - 0.5 * std::cos(2.0 * t), 0).finished();
  }
  [[nodiscard]] matrix<2, 1> b(double t) const { return {0.0, 1.0 + 0.3 * std::sin(t)}; }
};

lq_problem<2> fixed_end(double tau0, double T, const matrix<2>& x0, const matrix<2>& x1) {
  lq_problem<2> pb;
  pb.tau0 = tau0;
  pb.T = T;
  pb.x0 = x0;
  pb.c = Eigen::Matrix2d::Identity();
  pb.d = x1;
  pb.dq.resize(2, 0);
  return pb;
}

// Closed form (docs/SEEDS.md): with r = (a1 - a0 - v0 T, v1 - v0),
// J = (6 / T^3) (r1^2 - T r1 r2 + T^2 r2^2 / 3), u(t) = nu1 (tauf - t) + nu2 with
// nu1 = 12 r1 / T^3 - 6 r2 / T^2, nu2 = -6 r1 / T^2 + 4 r2 / T.
TEST(LinearQuadratic, DoubleIntegratorMatchesTheClosedForm) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-1.0, 1.0), dur(0.3, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double T = dur(rng), tau0 = 3.0 * x(rng);
    const matrix<2> x0(x(rng), x(rng)), x1(x(rng), x(rng));
    const auto sol = solve_lq(double_integrator{}, fixed_end(tau0, T, x0, x1));
    ASSERT_EQ(sol.summary.status, primer::solve::status::optimal) << sol.summary.reason;
    const double r1 = x1(0) - x0(0) - x0(1) * T, r2 = x1(1) - x0(1);
    const double j = 6.0 / (T * T * T) * (r1 * r1 - T * r1 * r2 + T * T * r2 * r2 / 3.0);
    EXPECT_TRUE(near(sol.cost, j, 1e-11, 1e-14));
    const double nu1 = 12.0 * r1 / (T * T * T) - 6.0 * r2 / (T * T),
                 nu2 = -6.0 * r1 / (T * T) + 4.0 * r2 / T;
    for (double f : {0.0, 0.3, 0.77, 1.0}) {
      const double t = tau0 + f * T;
      EXPECT_TRUE(near(sol.control(t)(0), nu1 * (tau0 + T - t) + nu2, 1e-9, 1e-10));
    }
    EXPECT_LT(sol.terminal_residual, 1e-10);
    EXPECT_LT(sol.cost_residual, 1e-9);
  }
  // Rest to rest over unit distance: J = 6 / T^3.
  const auto unit = solve_lq(double_integrator{}, fixed_end(0.0, 2.0, {0, 0}, {1, 0}));
  EXPECT_TRUE(near(unit.cost, 6.0 / 8.0, 1e-12));
}

// A model with data, solved as a temporary: the solution's control(tau) must not depend on the
// model object outliving solve_lq (it once kept a reference to it: under ASan a
// stack-use-after-scope, in Release a control that drifted off at some samples). The reference is
// p' = -A^T p integrated here from p(tau0), u = B^T p.
struct forced_oscillator {
  static constexpr int state_dim = 2, control_dim = 1;
  double q = 0.0;
  [[nodiscard]] matrix<2, 2> a(double t) const {
    return (matrix<2, 2>() << 0, 1, -1.0 - q * std::cos(2.0 * t), 0).finished();
  }
  [[nodiscard]] matrix<2, 1> b(double t) const { return {0.0, 1.0 + q * std::sin(t)}; }
};

lq_solution<2, 1> solve_with_temporary_model(double q, const lq_problem<2>& pb) {
  return solve_lq(forced_oscillator{q}, pb);
}

TEST(LinearQuadratic, SolutionOutlivesItsModel) {
  const double q = 0.7;
  const auto pb = fixed_end(0.2, 4.0, {0.3, -0.1}, {-0.2, 0.4});
  const auto sol = solve_with_temporary_model(q, pb);
  ASSERT_EQ(sol.summary.status, primer::solve::status::optimal);
  const forced_oscillator m{q};
  auto rhs = [&m](double t, const primer::ode::vec<2>& p, primer::ode::vec<2>& dp) { dp = -m.a(t).transpose() * p; };
  primer::ode::options o;
  o.rtol = o.atol = 1e-13;
  for (double f : {0.1, 0.35, 0.5, 0.8, 1.0}) {
    const double t = pb.tau0 + f * pb.T;
    const auto out = primer::ode::integrate<2>(rhs, pb.tau0, sol.p_initial, t, o);
    EXPECT_TRUE(near(sol.control(t)(0), (m.b(t).transpose() * out.x)(0), 1e-9, 1e-10)) << t;
  }
}

// A target the uncontrolled motion reaches to rounding: |d - C Phi x0| ~ 1e-16, so a miss
// relative to it alone would call any rounding in the check propagation ill-conditioned. The
// optimum is u = 0 with J at rounding level (the double integrator coasts x0 -> (a0 + v0 T, v0)).
TEST(LinearQuadratic, TargetOnTheFreeMotionIsOptimalWithZeroCost) {
  for (const double offset : {0.0, 1e-16, 1e-15}) {
    const double T = 1.7;
    const matrix<2> x0(0.3, 0.2);
    const matrix<2> x1(0.3 + 0.2 * T + offset, 0.2);
    const auto sol = solve_lq(double_integrator{}, fixed_end(0.4, T, x0, x1));
    ASSERT_EQ(sol.summary.status, primer::solve::status::optimal) << offset << ": " << sol.summary.reason;
    EXPECT_LT(sol.cost, 1e-24) << offset;
    EXPECT_LT(sol.terminal_residual, 1e-12) << offset;
  }
}

TEST(LinearQuadratic, ClosedFormTransitionWithQuadratureGramianAgrees) {
  const auto pb = fixed_end(0.4, 3.0, {0.1, -0.2}, {1.0, 0.5});
  const auto a = solve_lq(double_integrator{}, pb);
  const auto b = solve_lq(double_integrator_closed{}, pb);
  EXPECT_TRUE(near(b.cost, a.cost, 1e-12));
  EXPECT_TRUE(near(b.gramian(0, 0), 9.0, 1e-13));  // T^3 / 3
  EXPECT_TRUE(near(b.gramian(0, 1), 4.5, 1e-13));  // T^2 / 2
  EXPECT_LT(b.terminal_residual, 1e-10);
}

// A free final position, either as a free parameter q (x1(T) = q) or as a free component (C has
// the velocity row only): u is constant, J = (v1 - v0)^2 / (2 T), q = a0 + (v0 + v1) T / 2.
TEST(LinearQuadratic, FreeParameterAndFreeComponentGiveTheTransversalityOptimum) {
  const double T = 1.7, a0 = 0.2, v0 = -0.3, v1 = 0.8;
  lq_problem<2> p = fixed_end(0.0, T, {a0, v0}, {0.0, v1});
  p.dq = Eigen::Vector2d(1.0, 0.0);
  const auto s = solve_lq(double_integrator{}, p);
  ASSERT_EQ(s.summary.status, primer::solve::status::optimal);
  EXPECT_TRUE(near(s.cost, (v1 - v0) * (v1 - v0) / (2 * T), 1e-12));
  EXPECT_TRUE(near(s.q(0), a0 + 0.5 * (v0 + v1) * T, 1e-12));
  EXPECT_LT(s.transversality_residual, 1e-10);
  EXPECT_TRUE(near(s.control(0.3)(0), (v1 - v0) / T, 1e-10));
  lq_problem<2> f = p;
  f.c = Eigen::RowVector2d(0.0, 1.0);
  f.d = Eigen::VectorXd::Constant(1, v1);
  f.dq.resize(1, 0);
  const auto g = solve_lq(double_integrator{}, f);
  EXPECT_TRUE(near(g.cost, s.cost, 1e-12));
  EXPECT_TRUE(near(g.state(T)(0), s.q(0), 1e-10));
}

TEST(LinearQuadratic, UncontrollableDirectionsAreAStatusNotANan) {
  // Reachable: x2 keeps its value. Minimum-norm solution, J = dx1^2 / (2 T).
  auto reach = fixed_end(0.0, 2.0, {0.0, 0.5}, {1.0, 0.5});
  const auto a = solve_lq(half_controllable{}, reach);
  EXPECT_EQ(a.summary.status, primer::solve::status::optimal);
  EXPECT_NE(a.summary.reason.find("rank 1 of 2"), std::string::npos) << a.summary.reason;
  EXPECT_TRUE(near(a.cost, 0.25, 1e-12));
  EXPECT_EQ(a.gramian_rank, 1);
  // Unreachable: x2 would have to change.
  auto far = fixed_end(0.0, 2.0, {0.0, 0.5}, {1.0, 0.6});
  const auto b = solve_lq(half_controllable{}, far);
  EXPECT_EQ(b.summary.status, primer::solve::status::infeasible);
  EXPECT_NE(b.summary.reason.find("not reachable"), std::string::npos) << b.summary.reason;
  EXPECT_TRUE(std::isinf(b.cost));
  EXPECT_FALSE(std::isnan(b.gramian_condition));
  // A free parameter that does not enter (dq = 0) is not determined.
  auto p = fixed_end(0.0, 2.0, {0.0, 0.0}, {1.0, 0.0});
  p.dq = Eigen::Vector2d::Zero();
  const auto c = solve_lq(double_integrator{}, p);
  EXPECT_EQ(c.summary.status, primer::solve::status::infeasible);
  EXPECT_NE(c.summary.reason.find("not determined"), std::string::npos) << c.summary.reason;
}

TEST(LinearQuadratic, TimeVaryingSystemAgreesWithADirectTranscriptionFromAbove) {
  lq_problem<2> pb = fixed_end(0.3, 4.0, {0.0, 0.2}, {1.0, 0.0});
  pb.dq = Eigen::Vector2d(1.0, 0.5);  // x(T) = (1, 0) + q (1, 0.5)
  const auto s = solve_lq(mathieu{}, pb);
  ASSERT_EQ(s.summary.status, primer::solve::status::optimal);
  EXPECT_LT(s.terminal_residual, 1e-10);
  EXPECT_LT(s.transversality_residual, 1e-9);
  EXPECT_LT(s.cost_residual, 1e-9);
  const auto t40 = primer::test::transcribe_lq(mathieu{}, pb, 40);
  const auto t80 = primer::test::transcribe_lq(mathieu{}, pb, 80);
  const double e40 = t40.cost - s.cost, e80 = t80.cost - s.cost;
  std::printf("[ measured ] J = %.12e, transcription excess %.3e (40 cells), %.3e (80 cells)\n",
              s.cost, e40, e80);
  EXPECT_GT(e80, 0.0);
  EXPECT_GT(e40, e80);
  // Second order in the cell width: the error ratio is 4 up to higher-order terms.
  EXPECT_GT(e40 / e80, 3.5);
  EXPECT_LT(e40 / e80, 4.5);
  EXPECT_LT(e80 / s.cost, 1e-3);
  EXPECT_TRUE(near(t80.q(0), s.q(0), 1e-2));
}

// A transition table of one span gives every window's Phi and W (from Psi = Phi^-1 and K) as the
// direct integration does; 1e-10 allows for the digits K(tauf) - K(tau0) costs.
TEST(TransitionTable, WindowsAgreeWithDirectIntegration) {
  const transition_table<mathieu> table(mathieu{}, 0.0, 10.0, lq_options{}.integration);
  ASSERT_TRUE(table.ok());
  for (auto [t0, t1] : {std::pair{0.5, 4.5}, std::pair{3.0, 9.7}, std::pair{0.0, 10.0}}) {
    matrix<2, 2> phi, w, phi_d, w_d;
    table.window(t0, t1, phi, w);
    primer::transfer::detail::integrate_transition(mathieu{}, t0, t1, lq_options{}.integration,
                                                   phi_d, w_d);
    EXPECT_LT((phi - phi_d).norm() / phi_d.norm(), 1e-10);
    EXPECT_LT((w - w_d).norm() / w_d.norm(), 1e-10);
    auto pb = fixed_end(t0, t1 - t0, {0.0, 0.2}, {1.0, 0.0});
    EXPECT_TRUE(near(solve_lq_core(table, pb).cost, solve_lq_core(mathieu{}, pb).cost, 1e-9));
  }
  matrix<2, 2> phi, w;
  EXPECT_EQ(primer::test::input_error_message([&] { table.window(-1.0, 2.0, phi, w); }),
            "transition_table: 'window' must be inside [0, 10], got [-1, 2]");
}

// The same oscillator declared periodic (its coefficients repeat with 2 pi): Phi and W over
// several periods composed from one period's (detail::integrate_periodic) agree with one
// integration over the whole span, with and without a remainder, and so does J.
struct periodic_mathieu : mathieu {
  [[nodiscard]] static double period() { return 2.0 * 3.141592653589793; }
};

TEST(LinearQuadratic, PeriodicCompositionAgreesWithOneIntegrationOverTheWholeSpan) {
  static_assert(periodic_model<periodic_mathieu> && !periodic_model<mathieu>);
  const double P = periodic_mathieu::period();
  for (auto [t0, T] : {std::pair{0.4, 2.0 * P}, std::pair{1.3, 2.0 * P + 0.9}, std::pair{-0.7, 3.0 * P + 5.5},
                       std::pair{0.2, 0.6 * P}}) {
    matrix<2, 2> phi, w, phi_d, w_d;
    ASSERT_TRUE(primer::transfer::detail::integrate_periodic(periodic_mathieu{}, t0, t0 + T,
                                                             lq_options{}.integration, phi, w));
    ASSERT_TRUE(primer::transfer::detail::integrate_transition(mathieu{}, t0, t0 + T, lq_options{}.integration,
                                                               phi_d, w_d));
    EXPECT_LT((phi - phi_d).norm() / phi_d.norm(), 1e-10) << "T = " << T;
    EXPECT_LT((w - w_d).norm() / w_d.norm(), 1e-10) << "T = " << T;
    const auto pb = fixed_end(t0, T, {0.0, 0.2}, {1.0, 0.0});
    const auto composed = solve_lq(periodic_mathieu{}, pb), direct = solve_lq(mathieu{}, pb);
    ASSERT_EQ(composed.summary.status, primer::solve::status::optimal);
    EXPECT_TRUE(near(composed.cost, direct.cost, 1e-10)) << composed.cost << " vs " << direct.cost;
    // The check propagation (one integration over the whole span) meets the composed solution's target.
    EXPECT_LT(composed.terminal_residual, 1e-9);
  }
}

// A first-harmonic model (harmonic_model: Taylor series) of 3 states and 2 controls, and the same
// equations hidden from the engine's series path (a(tau), b(tau) only: the RKF7(8) path).
struct harmonic3 {
  static constexpr int state_dim = 3, control_dim = 2;
  double e = 0.7;
  [[nodiscard]] harmonic_coefficients<3, 2> harmonics() const {
    harmonic_coefficients<3, 2> h;
    h.a0 << 0.0, 1.0, 0.0, -1.0, 0.0, 0.5, 0.3, 0.0, -0.2;
    h.a_cos << 0.0, 0.0, 0.0, e, 0.0, 0.0, 0.0, 2.0 * e, 0.0;
    h.a_sin << 0.0, 0.0, -e, 0.0, 0.0, 0.0, 1.5 * e, 0.0, 0.0;
    h.b << 0.0, 0.0, 1.0, 0.0, 0.0, 1.0;
    return h;
  }
  [[nodiscard]] matrix<3, 3> a(double tau) const { return harmonics().a(tau); }
  [[nodiscard]] matrix<3, 2> b(double) const { return harmonics().b; }
};
template <class Model>
struct hidden_harmonics {
  static constexpr int state_dim = Model::state_dim, control_dim = Model::control_dim;
  Model m;
  [[nodiscard]] auto a(double tau) const { return m.a(tau); }
  [[nodiscard]] auto b(double tau) const { return m.b(tau); }
};

// Phi and W by Taylor series against the matrix exponential (e = 0: constant A; W from Van Loan's
// block exponential exp([[A, B B^T], [0, -A^T]] T) = [[e^{AT}, G], [0, e^{-A^T T}]], W = G e^{A^T T})
// and against the RKF7(8) integration at rtol 1e-13 (e = 0.7, 1.4: time-varying).
TEST(LinearQuadratic, HarmonicSeriesAgreesWithTheMatrixExponentialAndWithRkf78) {
  static_assert(harmonic_model<harmonic3> && !harmonic_model<hidden_harmonics<harmonic3>>);
  primer::ode::options tight;
  tight.rtol = 1e-13;
  tight.atol = 1e-14;
  for (double T : {0.4, 3.0, 7.5}) {
    const harmonic3 model{0.0};
    matrix<3, 3> phi, w;
    ASSERT_TRUE(primer::transfer::detail::integrate_transition(model, 0.8, 0.8 + T, tight, phi, w));
    const auto h = model.harmonics();
    Eigen::Matrix<double, 6, 6> vl = Eigen::Matrix<double, 6, 6>::Zero();
    vl.topLeftCorner<3, 3>() = h.a0;
    vl.topRightCorner<3, 3>() = h.b * h.b.transpose();
    vl.bottomRightCorner<3, 3>() = -h.a0.transpose();
    const Eigen::Matrix<double, 6, 6> ex = (vl * T).exp();
    const matrix<3, 3> phi_x = ex.topLeftCorner<3, 3>();
    const matrix<3, 3> w_x = ex.topRightCorner<3, 3>() * phi_x.transpose();
    EXPECT_LT((phi - phi_x).norm() / phi_x.norm(), 1e-13) << "T = " << T;
    EXPECT_LT((w - w_x).norm() / w_x.norm(), 1e-13) << "T = " << T;
  }
  double worst = 0.0;
  for (double e : {0.7, 1.4})
    for (auto [t0, T] : {std::pair{0.3, 0.5}, std::pair{2.0, 6.0}, std::pair{-1.0, 13.0}}) {
      const harmonic3 model{e};
      matrix<3, 3> phi, w, phi_r, w_r;
      ASSERT_TRUE(primer::transfer::detail::integrate_transition(model, t0, t0 + T, tight, phi, w));
      ASSERT_TRUE(primer::transfer::detail::integrate_transition(hidden_harmonics<harmonic3>{model}, t0,
                                                                 t0 + T, tight, phi_r, w_r));
      worst = std::max({worst, (phi - phi_r).norm() / phi_r.norm(), (w - w_r).norm() / w_r.norm()});
      // The solve and its check propagation (series) against the RKF7(8) solve: J, the path inside
      // the span and the control.
      lq_problem<3> pb;
      pb.tau0 = t0;
      pb.T = T;
      pb.x0 << 0.1, -0.2, 0.05;
      pb.c = Eigen::Matrix3d::Identity();
      pb.d = matrix<3>(0.3, 0.0, -0.1);
      pb.dq.resize(3, 0);
      lq_options o;
      o.integration = tight;
      const auto s = solve_lq(model, pb, o);
      const auto r = solve_lq(hidden_harmonics<harmonic3>{model}, pb, o);
      ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
      // Both solves lose digits with the reduced Gramian's condition number (up to 9e4 at e = 1.4,
      // T = 13, where the RKF7(8) check misses by 1.6e-10 and the series check by 2e-11).
      const double k = s.gramian_condition;
      EXPECT_TRUE(near(s.cost, r.cost, 1e-13 * k)) << "cond " << k;
      EXPECT_LT(s.terminal_residual, 1e-14 * k * pb.d.norm());
      EXPECT_LT(s.cost_residual, 1e-14 * k);
      for (int i = 1; i < 10; ++i) {
        const double tau = t0 + T * i / 10.0;
        EXPECT_LT((s.state(tau) - r.state(tau)).norm(), 1e-10 * (1.0 + r.state(tau).norm())) << tau;
        EXPECT_LT((s.control(tau) - r.control(tau)).norm(), 1e-10 * (1.0 + r.control(tau).norm()))
            << tau;
      }
    }
  std::printf("[ measured ] series vs RKF7(8) at rtol 1e-13: max relative |dPhi|, |dW| %.2e\n", worst);
  EXPECT_LT(worst, 1e-11);
}

// The transition table of a harmonic model (series, polynomial dense output) against that of the
// same equations by RKF7(8), and against a direct integration of each window.
TEST(TransitionTable, HarmonicSeriesWindowsAgreeWithRkf78) {
  const harmonic3 model{0.7};
  primer::ode::options tight;
  tight.rtol = 1e-13;
  tight.atol = 1e-14;
  const transition_table<harmonic3> table(model, -1.0, 12.0, tight);
  const transition_table<hidden_harmonics<harmonic3>> reference({model}, -1.0, 12.0, tight);
  ASSERT_TRUE(table.ok() && reference.ok());
  for (auto [t0, t1] : {std::pair{-1.0, 12.0}, std::pair{0.5, 4.5}, std::pair{3.0, 9.7},
                        std::pair{6.1, 7.3}}) {
    matrix<3, 3> phi, w, phi_r, w_r, phi_d, w_d;
    table.window(t0, t1, phi, w);
    reference.window(t0, t1, phi_r, w_r);
    ASSERT_TRUE(primer::transfer::detail::integrate_transition(model, t0, t1, tight, phi_d, w_d));
    EXPECT_LT((phi - phi_r).norm() / phi_r.norm(), 1e-11) << t0 << " " << t1;
    EXPECT_LT((w - w_r).norm() / w_r.norm(), 1e-10) << t0 << " " << t1;
    EXPECT_LT((phi - phi_d).norm() / phi_d.norm(), 1e-11) << t0 << " " << t1;
    EXPECT_LT((w - w_d).norm() / w_d.norm(), 1e-10) << t0 << " " << t1;
  }
}

TEST(LinearQuadratic, BadInputNamesTheFieldTheRangeAndTheValue) {
  using primer::test::input_error_message;
  auto pb = fixed_end(0.0, 1.0, {0, 0}, {1, 0});
  auto bad = pb;
  bad.T = 0.0;
  EXPECT_EQ(input_error_message([&] { solve_lq(double_integrator{}, bad); }),
            "lq: 'T' must be > 0, got 0");
  bad = pb;
  bad.T = std::nan("");
  EXPECT_EQ(input_error_message([&] { solve_lq(double_integrator{}, bad); }),
            "lq: 'T' must be a finite number, got nan");
  bad = pb;
  bad.x0(1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(input_error_message([&] { solve_lq(double_integrator{}, bad); }),
            "lq: 'x0' must be finite, got a non-finite component");
  bad = pb;
  bad.d = Eigen::Vector3d::Zero();
  EXPECT_EQ(input_error_message([&] { solve_lq(double_integrator{}, bad); }),
            "lq: 'd' must be of size 2 (the rows of c), got size 3");
  bad = pb;
  bad.dq = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_EQ(input_error_message([&] { solve_lq(double_integrator{}, bad); }),
            "lq: 'dq' must be at most 2 columns (the rows of c), got 3 columns");
}

}  // namespace
