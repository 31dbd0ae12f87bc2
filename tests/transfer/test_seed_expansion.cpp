// The seed's small-parameter solution (primer/transfer/seed_expansion.hpp, `expansion: seed`):
// Appendix III and eq. 3.31 against the differential equations they solve, eq. 3.44 against the
// transversality condition 3.43 it comes from, J^0 against the exact LQ cost at eps = 0 and the
// closed forms 3.75 / 3.56, J^0 + eps J^1 and the controls against the exact LQ solution of eqs.
// 3.11-3.12 (second order in eps), and the statements of section 3.5 about J^1.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/departure.hpp"
#include "primer/transfer/seed_expansion.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

using primer::test::near;
using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

// |a - b| on the circle.
double circular_distance(double a, double b) { return std::abs(std::remainder(a - b, 2 * pi)); }

// The Hamiltonian matrix of the optimal system z' = H z, z = (x, p), u = B^T p (eqs. 3.21-3.24):
// H = [[A, B B^T], [0, -A^T]], from the models of rotating_frame.hpp (not from the basis).
template <class Model>
Eigen::Matrix<double, 2 * Model::state_dim, 2 * Model::state_dim> hamiltonian_matrix(const Model& m,
                                                                                     double tau) {
  constexpr int n = Model::state_dim;
  Eigen::Matrix<double, 2 * n, 2 * n> h = Eigen::Matrix<double, 2 * n, 2 * n>::Zero();
  h.template topLeftCorner<n, n>() = m.a(tau);
  h.template topRightCorner<n, n>() = m.b(tau) * m.b(tau).transpose();
  h.template bottomRightCorner<n, n>() = -m.a(tau).transpose();
  return h;
}

// Appendix III and eq. 3.31 are the general solution of eqs. 3.26-3.29 and 3.34-3.37: at each
// order z^0' = H0 z^0, z^1' = H0 z^1 + H1(tau) z^0, with H = H0 + eps H1 (eq. 3.11 is affine in
// eps). The derivative by a 6th-order central difference (h = 1e-2: truncation ~ h^6 f^(7) / 140,
// rounding ~ 1e-16 |f| / h). A slip in any printed coefficient leaves a residual of its size.
TEST(SeedBasis, AppendixIIIAndEq331SolveTheExpandedEquations) {
  const double h = 1e-2;
  double worst = 0.0, scale = 0.0;
  for (double tau : {-2.0, 0.0, 0.7, 2.5, 4.0, 7.5, 11.0}) {
    auto d = [&](auto get) {
      const auto f = [&](double t) { return get(seed_basis_at(t)); };
      using result = decltype(f(tau));
      const result d3 = f(tau + 3 * h) - f(tau - 3 * h), d2 = f(tau + 2 * h) - f(tau - 2 * h),
                   d1 = f(tau + h) - f(tau - h);
      return result((d3 / 60.0 - 3.0 * d2 / 20.0 + 3.0 * d1 / 4.0) / h);
    };
    const seed_basis b = seed_basis_at(tau);
    using m8 = Eigen::Matrix<double, 8, 8>;
    using m4 = Eigen::Matrix<double, 4, 4>;
    const m8 h0 = hamiltonian_matrix(rotating_frame_in_plane{0.0}, tau);
    const m8 h1 = hamiltonian_matrix(rotating_frame_in_plane{1.0}, tau) - h0;
    const m4 g0 = hamiltonian_matrix(rotating_frame_out_of_plane{0.0}, tau);
    const m4 g1 = hamiltonian_matrix(rotating_frame_out_of_plane{1.0}, tau) - g0;
    const Eigen::Matrix<double, 8, 8> r0 =
        d([](const seed_basis& s) { return Eigen::Matrix<double, 8, 8>(s.in_plane0); }) -
        h0 * b.in_plane0;
    const Eigen::Matrix<double, 8, 8> r1 =
        d([](const seed_basis& s) { return Eigen::Matrix<double, 8, 8>(s.in_plane1); }) -
        h0 * b.in_plane1 - h1 * b.in_plane0;
    const Eigen::Matrix<double, 4, 4> q0 =
        d([](const seed_basis& s) { return Eigen::Matrix<double, 4, 4>(s.out_of_plane0); }) -
        g0 * b.out_of_plane0;
    const Eigen::Matrix<double, 4, 4> q1 =
        d([](const seed_basis& s) { return Eigen::Matrix<double, 4, 4>(s.out_of_plane1); }) -
        g0 * b.out_of_plane1 - g1 * b.out_of_plane0;
    worst = std::max({worst, r0.cwiseAbs().maxCoeff(), r1.cwiseAbs().maxCoeff(),
                      q0.cwiseAbs().maxCoeff(), q1.cwiseAbs().maxCoeff()});
    scale = std::max({scale, b.in_plane1.cwiseAbs().maxCoeff(), b.in_plane0.cwiseAbs().maxCoeff()});
  }
  std::printf("[ measured ] Appendix III / eq. 3.31: max ODE residual %.3e (basis scale %.3e)\n",
              worst, scale);
  EXPECT_LT(worst, 1e-8 * scale);
  // The basis is independent (z^0 spans the 8 + 4 solutions): its Wronskian is nonzero.
  EXPECT_GT(std::abs(seed_basis_at(1.0).in_plane0.determinant()), 1e-6);
  EXPECT_GT(std::abs(seed_basis_at(1.0).out_of_plane0.determinant()), 1e-6);
}

rotating_frame_problem general_case() {
  rotating_frame_problem p;
  p.eps = 0.02;
  p.lambda = 0.05;
  p.E = 1.5;
  p.psi = 0.7;
  p.alpha = 0.03;
  p.phi1 = 0.5;
  p.tau0 = 1.2;
  p.T = 2.5;
  return p;
}

// Eq. 3.44 is eq. 3.43 expanded: with p from the basis (p^0 = Z^0 c^0, p^1 = Z^0 c^1 + Z^1 c^0)
// and dx(tauf)/dDelta-theta = d^0 + eps d^1 from eq. 3.41, p^0 . d^0 = 0 and
// p^1 . d^0 + p^0 . d^1 = 0 at the solution of the 26 equations (whose row is the printed 3.44).
TEST(SeedExpansion, Eq344IsTheTransversalityCondition343Expanded) {
  for (double psi : {0.0, 0.7, pi}) {
    for (double E : {1.0, 1.5}) {
      rotating_frame_problem p = general_case();
      p.psi = psi;
      p.E = E;
      const auto s = solve_seed_expansion(p);
      ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
      EXPECT_LT(s.linear_residual, 1e-14);
      const seed_basis b = seed_basis_at(s.tauf);
      const matrix<4> p0 = b.in_plane0.bottomRows<4>() * s.c0.head<8>();
      const matrix<4> p1 = b.in_plane0.bottomRows<4>() * s.c1.head<8>() +
                           b.in_plane1.bottomRows<4>() * s.c0.head<8>();
      rotating_frame_problem q0 = p, q1 = p;
      q0.eps = 0.0;
      q1.eps = 1.0;
      const matrix<4> d0 = in_plane_terminal(q0).per_delta_theta;
      const matrix<4> d1 = in_plane_terminal(q1).per_delta_theta - d0;
      const double scale = p0.norm() + p1.norm();
      EXPECT_LT(std::abs(p0.dot(d0)), 1e-13 * scale);
      EXPECT_LT(std::abs(p1.dot(d0) + p0.dot(d1)), 1e-12 * scale) << "psi " << psi << " E " << E;
    }
  }
}

// J^0 is the exact cost at eps = 0 (circle to circle): the exact LQ solution of eqs. 3.11-3.12
// at eps = 0 and the closed forms eq. 3.75 (= J^0 of eq. 3.76, section 3.10a) and eq. 3.56
// (J3^0). The first-order state starts at 0 (eq. 3.40).
TEST(SeedExpansion, J0IsTheExactCircleToCircleCost) {
  for (double T : {0.5, 2.0, pi, 5.0, 4 * pi}) {
    for (double tau0 : {0.0, 1.3, 4.0}) {
      rotating_frame_problem p = general_case();
      p.eps = 0.2;  // J^0 does not depend on it
      p.T = T;
      p.tau0 = tau0;
      const auto s = solve_seed_expansion(p);
      ASSERT_EQ(s.summary.status, primer::solve::status::optimal) << s.summary.reason;
      rotating_frame_problem c = p;
      c.eps = 0.0;
      const auto exact = solve_rotating_frame(c);
      EXPECT_TRUE(near(s.J0_in_plane, exact.cost_in_plane, 1e-9)) << "T " << T;
      EXPECT_TRUE(near(s.J0_out_of_plane, exact.cost_out_of_plane, 1e-9)) << "T " << T;
      EXPECT_TRUE(near(s.J0_in_plane, circle_in_plane_cost(p.lambda, T), 1e-9)) << "T " << T;
      EXPECT_TRUE(
          near(s.J0_out_of_plane, circle_out_of_plane_cost(p.alpha, p.phi1, tau0, T), 1e-9));
      EXPECT_TRUE(near(s.delta_theta0, exact.delta_theta, 1e-8, 1e-12));
      EXPECT_LT(s.state(tau0).norm(), 1e-11);  // rounding of the tau^3 terms of the basis
    }
  }
}

struct expansion_errors {
  double cost = 0.0;     // |J_exact - (J^0 + eps J^1)| / J_exact
  double control = 0.0;  // max |u_exact - u_seed| / max |u_exact| on a grid
  double j1_fd = 0.0;    // J^1 against the one-sided difference quotient of the exact J
  double miss = 0.0;     // the first-order state's miss of eqs. 3.41-3.42 at tauf
};

expansion_errors errors_at(rotating_frame_problem p, double e) {
  p.eps = e;
  const auto seed = solve_seed_expansion(p);
  const auto exact = solve_rotating_frame(p);
  expansion_errors r;
  r.cost = std::abs(exact.cost - seed.cost) / exact.cost;
  r.miss = seed.truncation_miss;
  double umax = 0.0, du = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double tau = p.tau0 + p.T * i / 40;
    umax = std::max(umax, exact.control(tau).norm());
    du = std::max(du, (exact.control(tau) - seed.control(tau)).norm());
  }
  r.control = du / umax;
  // dJ/deps at 0 = (-3 J(0) + 4 J(h) - J(2h)) / (2h) + O(h^2), h = 2e-4.
  const double hh = 2e-4;
  auto j = [&](double x) {
    rotating_frame_problem q = p;
    q.eps = x;
    return rotating_frame_cost(q);
  };
  const double fd = (-3 * j(0.0) + 4 * j(hh) - j(2 * hh)) / (2 * hh);
  r.j1_fd = std::abs(seed.J1 - fd) / std::max(std::abs(fd), seed.J0);
  return r;
}

// J^0 + eps J^1 and u^0 + eps u^1 are the first-order Taylor polynomials of the exact J and u of
// eqs. 3.11-3.12: their errors fall by 4 when eps halves (a wrong J^1 would leave O(eps), ratio 2).
TEST(SeedExpansion, CostAndControlsDifferFromTheExactSolutionAtSecondOrderInEps) {
  // For opposite apse lines the target's eps-terms are of order lambda^0 (eq. 3.41), so J =
  // J^0 (lambda^2) + eps J^1 (lambda) + eps^2 J^2 (1): the series is asymptotic only for eps <<
  // lambda, hence the larger lambda there.
  struct geometry {
    const char* name;
    double E, psi, alpha, lambda, T, tau0;
  };
  for (const geometry g : {geometry{"aligned", 1.0, 0.0, 0.0, 0.05, pi, 0.4},
                           geometry{"opposite", 1.0, pi, 0.0, 0.4, 2.0, 3.0},
                           geometry{"general 3-D", 1.5, 0.7, 0.03, 0.05, 5.0, 1.2}}) {
    rotating_frame_problem p = general_case();
    p.E = g.E;
    p.psi = g.psi;
    p.alpha = g.alpha;
    p.lambda = g.lambda;
    p.T = g.T;
    p.tau0 = g.tau0;
    const expansion_errors a = errors_at(p, 0.02), b = errors_at(p, 0.01);
    std::printf(
        "[ measured ] seed expansion, %s: rel. J error %.3e, %.3e (ratio %.2f); control error "
        "%.3e, %.3e (ratio %.2f) at eps 0.02, 0.01; J1 vs dJ/deps %.1e\n",
        g.name, a.cost, b.cost, a.cost / b.cost, a.control, b.control, a.control / b.control,
        b.j1_fd);
    EXPECT_GT(a.cost / b.cost, 3.5) << g.name;
    EXPECT_LT(a.cost / b.cost, 4.5) << g.name;
    EXPECT_GT(a.control / b.control, 3.5) << g.name;
    EXPECT_LT(a.control / b.control, 4.5) << g.name;
    EXPECT_LT(b.j1_fd, 1e-4) << g.name;  // the difference quotient's own O(h^2) error
    // x^0 + eps x^1 meets the target up to the eps^2 Delta-theta^1 d^1 term it drops.
    EXPECT_GT(a.miss / b.miss, 3.5) << g.name;
    EXPECT_LT(a.miss / b.miss, 4.5) << g.name;
  }
}

// Section 3.5a, Fig. 3.3: J^0 is constant in tau0 and J^1 has period 2 pi (the basis carries
// secular terms in the absolute tau, so this checks the whole construction); eq. 3.50 is the
// minimiser of J = J^0 + eps J^1 over tau0 for every eps (J^0 being flat), and at T = 2 n pi J
// does not change with tau0.
TEST(SeedSection35a, Eq350IsTheMinimiserOfTheFirstOrderCost) {
  for (double T : {pi, 1.5 * pi, 3 * pi, 5.0, 2 * pi, 4 * pi}) {
    rotating_frame_problem p;
    p.eps = 0.2;
    p.lambda = 0.1;
    p.T = T;
    auto at = [&](double tau0) {
      rotating_frame_problem q = p;
      q.tau0 = tau0;
      return solve_seed_expansion(q);
    };
    double j0_lo = 1e300, j0_hi = -1e300, j1_lo = 1e300, j1_hi = -1e300, period = 0.0;
    for (int i = 0; i < 24; ++i) {
      const auto s = at(i * 2 * pi / 24);
      j0_lo = std::min(j0_lo, s.J0);
      j0_hi = std::max(j0_hi, s.J0);
      j1_lo = std::min(j1_lo, s.J1);
      j1_hi = std::max(j1_hi, s.J1);
      period = std::max(period, std::abs(at(i * 2 * pi / 24 + 2 * pi).J1 - s.J1));
    }
    EXPECT_LT(j0_hi - j0_lo, 1e-12 * j0_hi);
    EXPECT_LT(period, 1e-9 * j0_hi);
    const auto m = minimise_periodic([&](double t) { return at(t).cost; }, 2 * pi);
    const auto rule = departure_rule_aligned(T);
    std::printf(
        "[ measured ] eq. 3.50, T = %.4f: J0/lambda^2 = %.6f, J1/lambda^2 in [%.6f, %.6f], argmin "
        "J0 + eps J1 = %.6f (rule %s)\n",
        T, j0_hi / 0.01, j1_lo / 0.01, j1_hi / 0.01, m.argument,
        rule ? std::to_string(*rule).c_str() : "any");
    if (rule) {
      EXPECT_LT(circular_distance(m.argument, *rule), 1e-6) << "T = " << T;
      EXPECT_GT(j1_hi - j1_lo, 1e-3 * j0_hi);
    } else {
      EXPECT_LT(j1_hi - j1_lo, 1e-9 * j0_hi) << "T = " << T;
    }
  }
}

// Section 3.5b (E = 1, psi = pi): J^0 ~ lambda^2 is flat in tau0 and J^1 = lambda a(tau0) +
// lambda^2 b(tau0) (c^0 ~ lambda, c^1 ~ 1 + lambda: the 26 equations are affine in lambda), so
// a = [J^1(lambda) - J^1(-lambda)] / (2 lambda) exactly; a is the J^1 / lambda of the seed, which
// drops the eps lambda terms (eqs. 3.51-3.53), and eq. 3.54 is its minimiser.
TEST(SeedSection35b, Eq354IsTheMinimiserOfTheFirstOrderTermInLambda) {
  for (double T : {0.5 * pi, pi, 3 * pi, 5.0}) {
    auto a = [T](double tau0) {
      rotating_frame_problem p;
      p.eps = 0.1;
      p.psi = pi;
      p.T = T;
      p.tau0 = tau0;
      p.lambda = 0.1;
      const double up = solve_seed_expansion(p).J1;
      p.lambda = -0.1;
      return (up - solve_seed_expansion(p).J1) / 0.2;
    };
    const auto m = minimise_periodic(a, 2 * pi);
    std::printf("[ measured ] eq. 3.54, T = %.4f: argmin J1/lambda = %.6f (rule %.6f), min %.4e\n",
                T, m.argument, *departure_rule_opposite(T), m.value);
    EXPECT_LT(circular_distance(m.argument, *departure_rule_opposite(T)), 1e-6) << "T = " << T;
    EXPECT_LT(m.value, 0.0);
  }
}

// Figs. 3.5-3.6: "the circumferential components u1^0 and u1^1 are symmetrical about the midline
// in time; while the radial components u2^0 and u2^1 are symmetrical about the midpoint" (even and
// odd about tau0 + T/2), at the optimal departure of eq. 3.50 (the midpoint is then a perigee or
// an apogee). Away from it u^1 has no such symmetry, which the test checks too.
TEST(SeedSection35a, Figures35And36ControlSymmetryAboutTheMidpoint) {
  for (double T : {pi, 5.0}) {
    auto asymmetry = [T](double tau0) {
      rotating_frame_problem p;
      p.eps = 0.2;
      p.lambda = 0.1;
      p.T = T;
      p.tau0 = tau0;
      const auto s = solve_seed_expansion(p);
      double even = 0.0, odd = 0.0, scale = 0.0;
      for (int i = 0; i <= 20; ++i) {
        const double d = 0.5 * T * i / 20;
        const double a = p.tau0 + d, b = p.tau0 + T - d;
        for (const auto& [ua, ub] :
             {std::pair{s.control0(a), s.control0(b)}, std::pair{s.control1(a), s.control1(b)}}) {
          even = std::max(even, std::abs(ua(0) - ub(0)));
          odd = std::max(odd, std::abs(ua(1) + ub(1)));
          scale = std::max(scale, ua.norm());
        }
      }
      return std::max(even, odd) / scale;
    };
    const double at_rule = asymmetry(*departure_rule_aligned(T));
    const double away = asymmetry(*departure_rule_aligned(T) + 1.0);
    std::printf(
        "[ measured ] Figs. 3.5-3.6, T = %.4f: asymmetry %.2e at eq. 3.50, %.2e 1 rad away\n", T,
        at_rule, away);
    EXPECT_LT(at_rule, 1e-11);
    EXPECT_GT(away, 1e-2);
  }
}

// Fig. 3.4 with the seed's own J = J^0 + eps J^1 at eps = 0.2 (E = 1, psi = 0), at the optimal
// departure of eq. 3.50, against the exact J_opt of the same equations (optimal_departure).
TEST(SeedSection35a, Figure34WithTheFirstOrderCost) {
  std::printf(
      "[ measured ] Fig. 3.4 (eps = 0.2): T, seed J_opt / lambda^2, exact J_opt / lambda^2\n");
  double prev = std::numeric_limits<double>::infinity();
  for (double T : {1.0, pi, 1.5 * pi, 2.5 * pi, 3 * pi, 3.5 * pi}) {
    rotating_frame_problem p;
    p.eps = 0.2;
    p.lambda = 1.0;  // J / lambda^2
    p.T = T;
    p.tau0 = *departure_rule_aligned(T);
    const auto s = solve_seed_expansion(p);
    const auto exact = optimal_departure(p);
    std::printf("[ measured ]   %.4f  %.6f  %.6f\n", T, s.cost, exact.cost);
    EXPECT_LT(s.cost, prev) << "T = " << T;
    // J^0 + eps J^1 lies between the exact optimum and J^0 here (J is convex in eps near 0).
    EXPECT_LT(s.cost, s.J0);
    prev = s.cost;
  }
}

// Regression: lq_solution::control(tau) evaluates the dense output of the check propagation,
// whose right-hand side held the model by reference; solve_rotating_frame passes a temporary
// model, so after the solve the interior controls were computed with a dead model (erratic u2,
// found by the control comparison above). The exact control at interior points must equal a
// fresh propagation of the Hamiltonian system from p(tau0).
TEST(SeedExpansion, ExactControlsAfterTheSolveUseALiveModel) {
  rotating_frame_problem p = general_case();
  const auto exact = solve_rotating_frame(p);
  const rotating_frame_in_plane model{p.eps};
  auto rhs = [&model](double t, const Eigen::Matrix<double, 8, 1>& z,
                      Eigen::Matrix<double, 8, 1>& dz) { dz = hamiltonian_matrix(model, t) * z; };
  Eigen::Matrix<double, 8, 1> z0;
  z0 << matrix<4>::Zero(), exact.in_plane.p_initial;
  primer::ode::options o;
  o.rtol = o.atol = 1e-13;
  for (double f : {0.3, 0.55, 0.8}) {
    const double tau = p.tau0 + f * p.T;
    const auto out = primer::ode::integrate<8>(rhs, p.tau0, z0, tau, o);
    const matrix<2> u{out.x(5), out.x(7)};
    EXPECT_LT((exact.control(tau).head<2>() - u).norm(), 1e-9 * u.norm()) << "f = " << f;
  }
}

TEST(SeedExpansion, BadInputNamesTheField) {
  using primer::test::input_error_message;
  rotating_frame_problem p;
  p.T = 0.0;
  EXPECT_EQ(input_error_message([&] { solve_seed_expansion(p); }),
            "rotating_frame: 'T' must be > 0, got 0");
  p.T = 1.0;
  p.eps = -0.1;
  EXPECT_EQ(input_error_message([&] { seed_equations(p); }),
            "rotating_frame: 'eps' must be in [0, 1), got -0.1");
}

}  // namespace
