#include "primer/transfer/rotating_frame.hpp"

#include <algorithm>
#include <limits>

namespace primer::transfer {

namespace {
constexpr const char* context = "rotating_frame";
}

void rotating_frame_problem::validate() const {
  require_finite(context, "eps", eps);
  if (eps < 0.0 || eps >= 1.0) throw_input_error(context, "eps", "in [0, 1)", eps);
  require_finite(context, "lambda", lambda);
  if (lambda <= -1.0) throw_input_error(context, "lambda", "> -1", lambda);
  require_finite(context, "E", E);
  if (E < 0.0 || eps * E >= 1.0)
    throw_input_error(context, "E", ">= 0 with eps * E < 1 (eps = " + format_number(eps) + ")", E);
  require_finite(context, "psi", psi);
  require_finite(context, "alpha", alpha);
  require_finite(context, "phi1", phi1);
  require_finite(context, "T", T);
  if (!(T > 0.0)) throw_input_error(context, "T", "> 0", T);
  require_finite(context, "tau0", tau0);
}

in_plane_target in_plane_terminal(const rotating_frame_problem& pb) {
  // Eq. 3.41 (derived in docs/SEEDS.md, chapter 3, from eqs. IV.1-IV.6).
  const double tf = pb.tau0 + pb.T;
  const double e = pb.eps, E = pb.E, l = pb.lambda;
  const double c = std::cos(tf), s = std::sin(tf);
  const double cp = std::cos(tf - pb.psi), sp = std::sin(tf - pb.psi);
  in_plane_target t;
  t.base << 0.0,                                                               //
      -1.5 * l - e * (l * (2.0 * c - 0.5 * E * cp) + 2.0 * c - 2.0 * E * cp),  //
      l + e * (-l * E * cp + c - E * cp),                                      //
      e * (-0.5 * l * E * sp - s + E * sp);
  t.per_delta_theta << 1.0 - e * E * cp, -e * E * sp, e * E * sp, e * (2.0 * c - E * cp);
  return t;
}

matrix<2> out_of_plane_terminal(const rotating_frame_problem& pb) {
  // Eq. 3.42, with the OCR's "0.5 eps sin phi2", "0.5 eps sin(...)" and "eps cos phi2" inside the
  // eps-bracket read as E (docs/SEEDS.md, chapter 3).
  const double tf = pb.tau0 + pb.T;
  const double e = pb.eps, E = pb.E, a = pb.alpha, p1 = pb.phi1, p2 = pb.phi1 - pb.psi;
  matrix<2> x;
  x(0) = a * (std::sin(tf - p1) +
              e * (std::sin(p1) + 0.5 * E * std::sin(p2) -
                   0.5 * E * std::sin(2.0 * tf - 2.0 * p1 + p2) + std::sin(2.0 * tf - p1)));
  x(1) = a * (std::cos(tf - p1) + e * (-std::cos(p1) + E * std::cos(p2) + std::cos(2.0 * tf - p1)));
  return x;
}

lq_problem<4> in_plane_lq_problem(const rotating_frame_problem& pb) {
  pb.validate();
  const in_plane_target t = in_plane_terminal(pb);
  lq_problem<4> q;
  q.tau0 = pb.tau0;
  q.T = pb.T;
  q.c = Eigen::Matrix4d::Identity();
  q.d = t.base;
  q.dq = t.per_delta_theta;
  return q;
}

lq_problem<2> out_of_plane_lq_problem(const rotating_frame_problem& pb) {
  pb.validate();
  lq_problem<2> q;
  q.tau0 = pb.tau0;
  q.T = pb.T;
  q.c = Eigen::Matrix2d::Identity();
  q.d = out_of_plane_terminal(pb);
  q.dq.resize(2, 0);
  return q;
}

rotating_frame_solution solve_rotating_frame(const rotating_frame_problem& pb,
                                             const lq_options& opt) {
  rotating_frame_solution sol;
  sol.in_plane = solve_lq(rotating_frame_in_plane{pb.eps}, in_plane_lq_problem(pb), opt);
  sol.out_of_plane =
      solve_lq(rotating_frame_out_of_plane{pb.eps}, out_of_plane_lq_problem(pb), opt);
  sol.cost_in_plane = sol.in_plane.cost;
  sol.cost_out_of_plane = sol.out_of_plane.cost;
  sol.cost = sol.cost_in_plane + sol.cost_out_of_plane;
  sol.delta_theta = sol.in_plane.q.size() > 0 ? sol.in_plane.q(0) : 0.0;
  const auto& worse = sol.in_plane.summary.status != solve::status::optimal
                          ? sol.in_plane.summary
                          : sol.out_of_plane.summary;
  sol.summary.status = worse.status;
  sol.summary.reason = worse.status == solve::status::optimal
                           ? "exact LQ solution of eqs. 3.11-3.12 (in-plane and out-of-plane)"
                           : worse.reason;
  sol.summary.residual_norm =
      std::hypot(sol.in_plane.summary.residual_norm, sol.out_of_plane.summary.residual_norm);
  sol.summary.wall_time = sol.in_plane.summary.wall_time + sol.out_of_plane.summary.wall_time;
  return sol;
}

matrix<3> rotating_frame_solution::control(double tau) const {
  const matrix<2> a = in_plane.control(tau);
  return {a(0), a(1), out_of_plane.control(tau)(0)};
}

matrix<6> rotating_frame_solution::state(double tau) const {
  matrix<6> x;
  x << in_plane.state(tau), out_of_plane.state(tau);
  return x;
}

double rotating_frame_cost(const rotating_frame_problem& pb, const lq_options& opt) {
  const auto in = solve_lq_core(rotating_frame_in_plane{pb.eps}, in_plane_lq_problem(pb), opt);
  if (in.status != solve::status::optimal) return std::numeric_limits<double>::infinity();
  if (pb.alpha == 0.0) return in.cost;  // x(tau0) = 0 and x(tauf) = 0 out of plane: J3 = 0
  const auto out =
      solve_lq_core(rotating_frame_out_of_plane{pb.eps}, out_of_plane_lq_problem(pb), opt);
  if (out.status != solve::status::optimal) return std::numeric_limits<double>::infinity();
  return in.cost + out.cost;
}

}  // namespace primer::transfer
