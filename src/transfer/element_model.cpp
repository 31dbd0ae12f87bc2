#include "primer/transfer/element_model.hpp"

#include <algorithm>

#include "primer/error.hpp"

namespace primer::transfer {

namespace {
constexpr const char* context = "elements";
}

void element_problem::validate() const {
  require_finite(context, "lambda", lambda);
  if (lambda <= -1.0) throw_input_error(context, "lambda", "> -1", lambda);
  require_finite(context, "eps0", eps0);
  if (eps0 < 0.0 || eps0 >= 1.0) throw_input_error(context, "eps0", "in [0, 1)", eps0);
  require_finite(context, "E", E);
  if (E < 0.0 || eps0 * E >= 1.0)
    throw_input_error(context, "E", ">= 0 with eps0 * E < 1 (eps0 = " + format_number(eps0) + ")",
                      E);
  require_finite(context, "omega_f", omega_f);
  require_finite(context, "i_f", i_f);
  require_finite(context, "Omega_f", Omega_f);
  require_finite(context, "T", T);
  if (!(T > 0.0)) throw_input_error(context, "T", "> 0", T);
  require_finite(context, "tau0", tau0);
}

lq_problem<6> element_lq_problem(const element_problem& pb) {
  pb.validate();
  lq_problem<6> q;
  q.tau0 = pb.tau0;
  q.T = pb.T;
  q.x0 << 0.0, 0.0, 0.0, pb.eps0, 0.0, 0.0;  // eq. 3.70
  // Eq. 3.71 on x1, x3, x4, x5, x6; x2 free (eq. 3.72: p2(tauf) = 0).
  q.c = Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(5, 6);
  q.c(0, 0) = q.c(1, 2) = q.c(2, 3) = q.c(3, 4) = q.c(4, 5) = 1.0;
  q.d.resize(5);
  q.d << pb.lambda, pb.eps0 * pb.E * std::sin(pb.omega_f), pb.eps0 * pb.E * std::cos(pb.omega_f),
      pb.i_f * std::sin(pb.Omega_f), pb.i_f * std::cos(pb.Omega_f);
  q.dq.resize(5, 0);
  return q;
}

element_solution solve_elements(const element_problem& pb, const lq_options& opt) {
  element_solution sol;
  sol.eps0 = pb.eps0;
  sol.lq = solve_lq(element_linear_model{}, element_lq_problem(pb), opt);
  sol.summary = sol.lq.summary;
  sol.cost = sol.lq.cost;
  if (sol.summary.status == solve::status::optimal) {
    sol.summary.reason = "exact LQ solution of eq. 3.65 with eqs. 3.70-3.72 (orbital elements)";
    // The in-plane and out-of-plane rows decouple (B is block diagonal, u1, u2 reach x1, x3, x4
    // and u3 reaches x5, x6): J splits along nu = (nu_in, nu_out) with the Gramian's blocks.
    const Eigen::VectorXd& nu = sol.lq.nu;
    const Eigen::Matrix<double, 5, 6> c = element_lq_problem(pb).c;
    const Eigen::Matrix<double, 5, 5> g = c * sol.lq.gramian * c.transpose();
    sol.cost_in_plane = 0.5 * nu.head<3>().dot(g.topLeftCorner<3, 3>() * nu.head<3>());
    sol.cost_out_of_plane = 0.5 * nu.tail<2>().dot(g.bottomRightCorner<2, 2>() * nu.tail<2>());
  }
  return sol;
}

matrix<3> element_solution::control(double tau) const { return lq.control(tau); }

matrix<6> element_solution::state(double tau) const {
  matrix<6> x = lq.state(tau);
  const double t = std::clamp(tau, lq.tau0, lq.tauf);
  x(1) += -2.0 * eps0 * (std::sin(t) - std::sin(lq.tau0));  // the drift of eq. 3.65
  return x;
}

osculating_elements element_solution::elements(double tau) const {
  const matrix<6> x = state(tau);
  osculating_elements o;
  o.a_ratio = x(0);
  o.e = std::hypot(x(2), x(3));
  o.varpi = o.e > 0.0 ? std::atan2(x(2), x(3)) : 0.0;
  const double si = std::min(1.0, std::hypot(x(4), x(5)));
  o.i = std::asin(si);
  o.Omega = si > 0.0 ? std::atan2(x(4), x(5)) : 0.0;
  return o;
}

matrix<3> element_control_closed_form(const element_problem& pb, double tau) {
  // Eq. 3.73 (derived in docs/SEEDS.md), with the eps0 E sin varpi_f term of u1 restored.
  pb.validate();
  const double T = pb.T, t0 = pb.tau0, st = std::sin(T), sh = std::sin(0.5 * T);
  const double a = 5.0 * T - 3.0 * st;
  const double den = a * (5.0 * T * T + 3.0 * T * st - 32.0 * sh * sh);
  const double k1 = 5.0 * T * T - 16.0 * sh * sh;   // coefficient of the e^{i tau} terms
  const double k2 = 3.0 * T * st - 16.0 * sh * sh;  // of the e^{i (tau - 2 tau0 - T)} terms
  const double phase = tau - 2.0 * t0 - T;
  const double ds = pb.eps0 * pb.E * std::sin(pb.omega_f);          // Delta x3
  const double dc = pb.eps0 * (pb.E * std::cos(pb.omega_f) - 1.0);  // Delta x4
  const double l = pb.lambda;
  const double u1 =
      (l * a * (0.5 * (5.0 * T + 3.0 * st) - 8.0 * sh * std::cos(tau - t0 - 0.5 * T)) -
       4.0 * dc *
           (2.0 * a * sh * std::cos(t0 + 0.5 * T) - k1 * std::cos(tau) + k2 * std::cos(phase)) -
       4.0 * ds *
           (2.0 * a * sh * std::sin(t0 + 0.5 * T) - k1 * std::sin(tau) - k2 * std::sin(phase))) /
      den;
  const double u2 = -(4.0 * l * a * sh * std::sin(tau - t0 - 0.5 * T) +
                      2.0 * ds * (k1 * std::cos(tau) + k2 * std::cos(phase)) -
                      2.0 * dc * (k1 * std::sin(tau) - k2 * std::sin(phase))) /
                    den;
  const double u3 = 2.0 * pb.i_f / (T * T - st * st) *
                    (st * std::cos(phase + pb.Omega_f) - T * std::cos(tau - pb.Omega_f));
  return {u1, u2, u3};
}

double element_cost_closed_form(const element_problem& pb) {
  pb.validate();
  elements_cost_parameters p;
  p.lambda = pb.lambda;
  p.eps0 = pb.eps0;
  p.E = pb.E;
  p.omega_f = pb.omega_f;
  p.i_f = pb.i_f;
  p.Omega_f = pb.Omega_f;
  p.tau0 = pb.tau0;
  p.T = pb.T;
  return elements_cost(p);
}

}  // namespace primer::transfer
