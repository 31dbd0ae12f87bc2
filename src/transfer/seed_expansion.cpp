#include "primer/transfer/seed_expansion.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace primer::transfer {

namespace {

// Positions of the unknowns in z (seed_equations).
constexpr int in0 = 0;    // c_1^0..c_8^0, then Delta-theta^0 at 8
constexpr int in1 = 9;    // c_1^1..c_8^1, then Delta-theta^1 at 17
constexpr int out0 = 18;  // c_9^0..c_12^0
constexpr int out1 = 22;  // c_9^1..c_12^1

// Eqs. 3.41-3.42 split into their eps^0 and eps^1 parts (both are affine in eps): the in-plane
// target is base + Delta-theta per_delta_theta at each order, with Delta-theta = Delta-theta^0 +
// eps Delta-theta^1 (so the order-1 part carries Delta-theta^1 d^0 + Delta-theta^0 d^1).
struct target_orders {
  in_plane_target order0, order1;
  matrix<2> out0, out1;
};

target_orders split_target(const rotating_frame_problem& pb) {
  rotating_frame_problem p0 = pb, p1 = pb;
  p0.eps = 0.0;
  p1.eps = 1.0;  // only for the coefficient of eps; eqs. 3.41-3.42 are affine in it
  target_orders t;
  t.order0 = in_plane_terminal(p0);
  const in_plane_target one = in_plane_terminal(p1);
  t.order1.base = one.base - t.order0.base;
  t.order1.per_delta_theta = one.per_delta_theta - t.order0.per_delta_theta;
  t.out0 = out_of_plane_terminal(p0);
  t.out1 = out_of_plane_terminal(p1) - t.out0;
  return t;
}

}  // namespace

seed_basis seed_basis_at(double t) {
  // x rows: Appendix III, X^0(i,j) and X^1(i,j) as printed (each checked against eqs. 3.34-3.37
  // in tests/transfer/test_seed_expansion.cpp); p rows: eq. 3.31 for p2, p4, p6 (the c^0 parts
  // of p^1 in Z^1), and p1, p3, p5 from eqs. 3.26-3.29 (docs/SEEDS.md).
  const double s = std::sin(t), c = std::cos(t), s2 = 2.0 * s * c, c2 = c * c - s * s;
  const double t2 = t * t, t3 = t2 * t;
  seed_basis b;
  auto& x0 = b.in_plane0;
  auto& x1 = b.in_plane1;
  auto& y0 = b.out_of_plane0;
  auto& y1 = b.out_of_plane1;
  x0.setZero();
  x1.setZero();
  y0.setZero();
  y1.setZero();
  x0(0, 0) = 16 * s - 16 * t + (3.0 / 2.0) * t3;
  x0(1, 0) = 16 * c + (9.0 / 2.0) * t2 - 16;
  x0(2, 0) = -8 * c - 3 * t2 + 8;
  x0(3, 0) = 8 * s - 6 * t;
  x0(4, 0) = -1;
  x0(5, 0) = -3 * t;
  x0(6, 0) = -6 * t;
  x0(7, 0) = 2;
  x0(0, 1) = 16 * c + 10 * s * t - 16;
  x0(1, 1) = 10 * c * t - 6 * s;
  x0(2, 1) = -5 * c * t + 5 * s;
  x0(3, 1) = 5 * s * t;
  x0(5, 1) = 4 * c;
  x0(6, 1) = 6 * c;
  x0(7, 1) = 2 * s;
  x0(0, 2) = 10 * c * t - 22 * s + 12 * t;
  x0(1, 2) = -12 * c - 10 * s * t + 12;
  x0(2, 2) = 8 * c + 5 * s * t - 8;
  x0(3, 2) = 5 * c * t - 3 * s;
  x0(5, 2) = -4 * s;
  x0(6, 2) = -6 * s;
  x0(7, 2) = 2 * c;
  x0(0, 3) = 12 * c + (9.0 / 2.0) * t2 - 12;
  x0(1, 3) = -12 * s + 9 * t;
  x0(2, 3) = 6 * s - 6 * t;
  x0(3, 3) = 6 * c - 6;
  x0(5, 3) = -3;
  x0(6, 3) = -6;
  x0(0, 4) = -1;
  x0(0, 5) = -4 * s + 3 * t;
  x0(1, 5) = 3 - 4 * c;
  x0(2, 5) = 2 * c - 2;
  x0(3, 5) = -2 * s;
  x0(0, 6) = 6 * s - 6 * t;
  x0(1, 6) = 6 * c - 6;
  x0(2, 6) = 4 - 3 * c;
  x0(3, 6) = 3 * s;
  x0(0, 7) = 2 * c - 2;
  x0(1, 7) = -2 * s;
  x0(2, 7) = s;
  x0(3, 7) = c;
  x1(0, 0) = -20 * c * t + (3.0 / 2.0) * c * t3 - 20 * s + 12 * s2 + 16 * t - 3.0 / 2.0 * t3;
  x1(1, 0) = (9.0 / 2.0) * c * t2 - 40 * c + 24 * c2 + 20 * s * t - 3.0 / 2.0 * s * t3 -
             9.0 / 2.0 * t2 + 16;
  x1(2, 0) = 3 * c * t2 + 8 * c - 8 * c2 - 18 * s * t + (3.0 / 2.0) * s * t3 + 3 * t2;
  x1(3, 0) = -12 * c * t + (3.0 / 2.0) * c * t3 + (3.0 / 2.0) * s * t2 - 26 * s + 16 * s2 + 6 * t;
  x1(4, 0) = -c + 3 * s * t + 1;
  x1(5, 0) = -3 * c * t - 8 * s + 3 * t;
  x1(6, 0) = -15 * c * t - 11 * s + 6 * t;
  x1(7, 0) = 2 * c - 3 * s * t - 2;
  x1(0, 1) = (544.0 / 3.0) * c + (61.0 / 6.0) * c2 + 60 * s * t + (15.0 / 2.0) * s2 * t + 36 * t2 -
             383.0 / 2.0;
  x1(1, 1) = 60 * c * t + 15 * c2 * t - 364.0 / 3.0 * s - 77.0 / 6.0 * s2 + 72 * t;
  x1(2, 1) = -30 * c * t - 5 * c2 * t + (194.0 / 3.0) * s + (20.0 / 3.0) * s2 - 43 * t;
  x1(3, 1) = (104.0 / 3.0) * c + (25.0 / 3.0) * c2 + 30 * s * t + 10 * s2 * t - 43;
  x1(4, 1) = -2 * s2;
  x1(5, 1) = 24 * c + 3 * c2 - 27;
  x1(6, 1) = 36 * c + 10 * c2 - 46;
  x1(7, 1) = 12 * s + 2 * s2;
  x1(0, 2) = 32 * c * t + (15.0 / 2.0) * c2 * t - 212.0 / 3.0 * s - 44.0 / 3.0 * s2 +
             (121.0 / 2.0) * t - 3 * t3;
  x1(1, 2) = -116.0 / 3.0 * c - 131.0 / 6.0 * c2 - 32 * s * t - 15 * s2 * t - 9 * t2 + 121.0 / 2.0;
  x1(2, 2) = (112.0 / 3.0) * c + (29.0 / 3.0) * c2 + 22 * s * t + 5 * s2 * t + 6 * t2 - 47;
  x1(3, 2) = 22 * c * t + 10 * c2 * t - 46.0 / 3.0 * s - 43.0 / 3.0 * s2 + 12 * t;
  x1(4, 2) = 2 - 2 * c2;
  x1(5, 2) = -8 * s - 3 * s2 + 6 * t;
  x1(6, 2) = -12 * s - 10 * s2 + 12 * t;
  x1(7, 2) = 4 * c + 2 * c2 - 6;
  x1(0, 3) = (9.0 / 2.0) * c * t2 - 180 * c + 9 * c2 - 45 * s * t - 63.0 / 2.0 * t2 + 171;
  x1(1, 3) = -36 * c * t - 9.0 / 2.0 * s * t2 + 135 * s - 18 * s2 - 63 * t;
  x1(2, 3) = (57.0 / 2.0) * c * t + (9.0 / 2.0) * s * t2 - 165.0 / 2.0 * s + 6 * s2 + 42 * t;
  x1(3, 3) = (9.0 / 2.0) * c * t2 - 54 * c + 12 * c2 - 39.0 / 2.0 * s * t + 42;
  x1(4, 3) = 3 * s;
  x1(5, 3) = 21 - 21 * c;
  x1(6, 3) = 42 - 42 * c;
  x1(7, 3) = -12 * s;
  x1(0, 4) = c - 1;
  x1(1, 4) = -s;
  x1(0, 5) = 3 * c * t - 3 * s2 + 3 * t;
  x1(1, 5) = 3 * c - 6 * c2 - 3 * s * t + 3;
  x1(2, 5) = 2 * c + 2 * c2 + 3 * s * t - 4;
  x1(3, 5) = 3 * c * t + s - 4 * s2;
  x1(0, 6) = -6 * c * t + 12 * s + (9.0 / 2.0) * s2 - 15 * t;
  x1(1, 6) = 6 * c + 9 * c2 + 6 * s * t - 15;
  x1(2, 6) = -10 * c - 3 * c2 - 6 * s * t + 13;
  x1(3, 6) = -6 * c * t + 4 * s + 6 * s2;
  x1(0, 7) = -2 * c + (3.0 / 2.0) * c2 + 1.0 / 2.0;
  x1(1, 7) = 2 * s - 3 * s2;
  x1(2, 7) = -2 * s + s2;
  x1(3, 7) = -2 * c + 2 * c2;
  y0(0, 0) = (1.0 / 2.0) * c * t - 1.0 / 2.0 * s;
  y0(1, 0) = -1.0 / 2.0 * s * t;
  y0(2, 0) = c;
  y0(3, 0) = -s;
  y0(0, 1) = (1.0 / 2.0) * s * t;
  y0(1, 1) = (1.0 / 2.0) * c * t + (1.0 / 2.0) * s;
  y0(2, 1) = s;
  y0(3, 1) = c;
  y0(0, 2) = c;
  y0(1, 2) = -s;
  y0(0, 3) = s;
  y0(1, 3) = c;
  y1(0, 0) = -1.0 / 2.0 * c * t + (1.0 / 4.0) * c2 * t + (11.0 / 6.0) * s - 5.0 / 12.0 * s2 -
             3.0 / 4.0 * t;
  y1(1, 0) =
      (4.0 / 3.0) * c - 7.0 / 12.0 * c2 + (1.0 / 2.0) * s * t - 1.0 / 2.0 * s2 * t - 3.0 / 4.0;
  y1(2, 0) = -c + c2;
  y1(3, 0) = s - 1.0 / 2.0 * s2;
  y1(0, 1) =
      (4.0 / 3.0) * c + (1.0 / 6.0) * c2 + (1.0 / 2.0) * s * t + (1.0 / 4.0) * s2 * t - 3.0 / 2.0;
  y1(1, 1) = (1.0 / 2.0) * c * t + (1.0 / 2.0) * c2 * t - 5.0 / 6.0 * s - 1.0 / 12.0 * s2;
  y1(2, 1) = s + s2;
  y1(3, 1) = c + (1.0 / 2.0) * c2 - 3.0 / 2.0;
  y1(0, 2) = c + (1.0 / 2.0) * c2 - 3.0 / 2.0;
  y1(1, 2) = -s - s2;
  y1(0, 3) = -s + (1.0 / 2.0) * s2;
  y1(1, 3) = -c + c2;
  return b;
}

seed_linear_system seed_equations(const rotating_frame_problem& pb) {
  pb.validate();
  const double t0 = pb.tau0, tf = pb.tau0 + pb.T;
  const seed_basis a = seed_basis_at(t0), f = seed_basis_at(tf);
  const target_orders g = split_target(pb);
  seed_linear_system sys;
  auto& m = sys.lhs;
  auto& b = sys.rhs;
  m.setZero();
  b.setZero();
  // In-plane, order 0: eq. 3.40 (x^0(tau0) = 0), eq. 3.41 at eps = 0, eq. 3.44 first line.
  m.block<4, 8>(0, in0) = a.in_plane0.topRows<4>();
  m.block<4, 8>(4, in0) = f.in_plane0.topRows<4>();
  m.block<4, 1>(4, in0 + 8) = -g.order0.per_delta_theta;
  b.segment<4>(4) = g.order0.base;
  m(8, in0) = 1.0;  // c_1^0 = 0
  // In-plane, order 1 (eqs. 3.38, 3.40, 3.41).
  m.block<4, 8>(9, in1) = a.in_plane0.topRows<4>();
  m.block<4, 8>(9, in0) = a.in_plane1.topRows<4>();
  m.block<4, 8>(13, in1) = f.in_plane0.topRows<4>();
  m.block<4, 8>(13, in0) = f.in_plane1.topRows<4>();
  m.block<4, 1>(13, in1 + 8) = -g.order0.per_delta_theta;
  m.block<4, 1>(13, in0 + 8) = -g.order1.per_delta_theta;
  b.segment<4>(13) = g.order1.base;
  // Eq. 3.44, second line: c_1^1 + 2 c_2^0 E sin psi + 2 c_3^0 (E cos psi - 2)
  //                        + 3 c_4^0 [E sin(tauf - psi) - sin tauf] = 0.
  m(17, in1) = 1.0;
  m(17, in0 + 1) = 2.0 * pb.E * std::sin(pb.psi);
  m(17, in0 + 2) = 2.0 * (pb.E * std::cos(pb.psi) - 2.0);
  m(17, in0 + 3) = 3.0 * (pb.E * std::sin(tf - pb.psi) - std::sin(tf));
  // Out-of-plane, orders 0 and 1: eq. 3.40 and eq. 3.42.
  m.block<2, 4>(18, out0) = a.out_of_plane0.topRows<2>();
  m.block<2, 4>(20, out0) = f.out_of_plane0.topRows<2>();
  b.segment<2>(20) = g.out0;
  m.block<2, 4>(22, out1) = a.out_of_plane0.topRows<2>();
  m.block<2, 4>(22, out0) = a.out_of_plane1.topRows<2>();
  m.block<2, 4>(24, out1) = f.out_of_plane0.topRows<2>();
  m.block<2, 4>(24, out0) = f.out_of_plane1.topRows<2>();
  b.segment<2>(24) = g.out1;
  return sys;
}

namespace {

// u^0 and u^1 at one basis evaluation: u1 = p2, u2 = p4, u3 = p6 (eq. 3.24), p = p^0 + eps p^1.
void controls(const seed_basis& z, const Eigen::Matrix<double, 12, 1>& c0,
              const Eigen::Matrix<double, 12, 1>& c1, matrix<3>& u0, matrix<3>& u1) {
  const Eigen::Matrix<double, 8, 1> a0 = c0.head<8>(), a1 = c1.head<8>();
  const Eigen::Matrix<double, 4, 1> b0 = c0.tail<4>(), b1 = c1.tail<4>();
  u0 << z.in_plane0.row(5).dot(a0), z.in_plane0.row(7).dot(a0), z.out_of_plane0.row(3).dot(b0);
  u1 << z.in_plane0.row(5).dot(a1) + z.in_plane1.row(5).dot(a0),
      z.in_plane0.row(7).dot(a1) + z.in_plane1.row(7).dot(a0),
      z.out_of_plane0.row(3).dot(b1) + z.out_of_plane1.row(3).dot(b0);
}

}  // namespace

matrix<3> seed_expansion_solution::control0(double tau) const {
  matrix<3> u0, u1;
  controls(seed_basis_at(tau), c0, c1, u0, u1);
  return u0;
}

matrix<3> seed_expansion_solution::control1(double tau) const {
  matrix<3> u0, u1;
  controls(seed_basis_at(tau), c0, c1, u0, u1);
  return u1;
}

matrix<3> seed_expansion_solution::control(double tau) const {
  return control0(tau) + eps * control1(tau);
}

matrix<6> seed_expansion_solution::state0(double tau) const {
  const seed_basis z = seed_basis_at(tau);
  matrix<6> x;
  x << z.in_plane0.topRows<4>() * c0.head<8>(), z.out_of_plane0.topRows<2>() * c0.tail<4>();
  return x;
}

matrix<6> seed_expansion_solution::state1(double tau) const {
  const seed_basis z = seed_basis_at(tau);
  matrix<6> x;
  x << z.in_plane0.topRows<4>() * c1.head<8>() + z.in_plane1.topRows<4>() * c0.head<8>(),
      z.out_of_plane0.topRows<2>() * c1.tail<4>() + z.out_of_plane1.topRows<2>() * c0.tail<4>();
  return x;
}

matrix<6> seed_expansion_solution::state(double tau) const {
  return state0(tau) + eps * state1(tau);
}

seed_expansion_solution solve_seed_expansion(const rotating_frame_problem& pb) {
  const auto start = std::chrono::steady_clock::now();
  const seed_linear_system sys = seed_equations(pb);
  seed_expansion_solution sol;
  sol.eps = pb.eps;
  sol.tau0 = pb.tau0;
  sol.tauf = pb.tau0 + pb.T;
  auto finish = [&] {
    sol.summary.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return sol;
  };
  const Eigen::PartialPivLU<Eigen::Matrix<double, 26, 26>> lu(sys.lhs);
  const double rcond = lu.rcond();
  sol.condition = rcond > 0.0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
  const Eigen::Matrix<double, 26, 1> z = lu.solve(sys.rhs);
  if (!(rcond > 1e3 * std::numeric_limits<double>::epsilon()) || !z.allFinite()) {
    sol.summary.status = solve::status::infeasible;
    sol.summary.reason = "the 26 linear equations of section 3.4 are singular (reciprocal " +
                         std::string("condition ") + format_number(rcond) + ")";
    sol.J0 = sol.J1 = sol.cost = std::numeric_limits<double>::infinity();
    return finish();
  }
  sol.linear_residual =
      (sys.lhs * z - sys.rhs).norm() /
      std::max(sys.lhs.norm() * z.norm() + sys.rhs.norm(), std::numeric_limits<double>::min());
  sol.c0 << z.segment<8>(in0), z.segment<4>(out0);
  sol.c1 << z.segment<8>(in1), z.segment<4>(out1);
  sol.delta_theta0 = z(in0 + 8);
  sol.delta_theta1 = z(in1 + 8);
  sol.delta_theta = sol.delta_theta0 + pb.eps * sol.delta_theta1;

  // Eq. 3.32 by composite 20-point Gauss-Legendre on panels of at most one unit of tau.
  detail::gauss_legendre_panels(pb.tau0, sol.tauf, std::max(1, static_cast<int>(std::ceil(pb.T))),
                                [&](double tau, double w) {
                                  matrix<3> u0, u1;
                                  controls(seed_basis_at(tau), sol.c0, sol.c1, u0, u1);
                                  sol.J0_in_plane += 0.5 * w * u0.head<2>().squaredNorm();
                                  sol.J0_out_of_plane += 0.5 * w * u0(2) * u0(2);
                                  sol.J1_in_plane += w * u0.head<2>().dot(u1.head<2>());
                                  sol.J1_out_of_plane += w * u0(2) * u1(2);
                                });
  sol.J0 = sol.J0_in_plane + sol.J0_out_of_plane;
  sol.J1 = sol.J1_in_plane + sol.J1_out_of_plane;
  sol.cost = sol.J0 + pb.eps * sol.J1;

  const in_plane_target target = in_plane_terminal(pb);
  matrix<6> xf;
  xf << target.base + sol.delta_theta * target.per_delta_theta, out_of_plane_terminal(pb);
  sol.truncation_miss = (sol.state(sol.tauf) - xf).norm();
  sol.summary.status = solve::status::optimal;
  sol.summary.reason =
      "first-order small-parameter solution in eps (seed sections 3.3-3.4, Appendix III): the 26 "
      "linear equations solved, J = J0 + eps J1 (eq. 3.32)";
  sol.summary.residual_norm = sol.linear_residual;
  return finish();
}

}  // namespace primer::transfer
