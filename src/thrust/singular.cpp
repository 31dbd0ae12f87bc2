#include "primer/thrust/singular.hpp"

#include <algorithm>
#include <cmath>

#include "primer/error.hpp"
#include "primer/ode/integrator.hpp"

namespace primer::thrust {

namespace {
constexpr const char* context = "thrust singular arc";

double quartic_sigma_derivative(double lambda_theta, double psi, double sigma) {
  const double s = std::sin(psi), k = 1 - 3 * s * s;
  return 12 * s * s * sigma * sigma * sigma + 3 * lambda_theta * k * sigma * sigma;
}
double quartic_psi_derivative(double lambda_theta, double H, double psi, double sigma) {
  const double s = std::sin(psi), k = 1 - 3 * s * s;
  const double dP_ds = 6 * s * std::pow(sigma, 4) - 6 * lambda_theta * s * std::pow(sigma, 3) +
                       3 * H * s * s * k * (1 - 7 * s * s);
  return dP_ds * std::cos(psi);
}

// Newton on the quartic from a guess; returns false when it does not settle.
bool polish_sigma(double lambda_theta, double H, double psi, double& sigma) {
  for (int it = 0; it < 50; ++it) {
    const double f = lawden_quartic(lambda_theta, H, psi, sigma);
    const double d = quartic_sigma_derivative(lambda_theta, psi, sigma);
    if (!(d != 0.0) || !std::isfinite(f)) return false;
    const double step = f / d;
    sigma -= step;
    if (std::abs(step) <= 1e-15 * (1 + std::abs(sigma))) return std::isfinite(sigma);
  }
  return std::abs(lawden_quartic(lambda_theta, H, psi, sigma)) <= 1e-12;
}
}  // namespace

double lawden_quartic(double lambda_theta, double H, double psi, double sigma) {
  const double s = std::sin(psi), k = 1 - 3 * s * s;
  return 3 * s * s * std::pow(sigma, 4) + lambda_theta * k * std::pow(sigma, 3) +
         H * s * s * s * k * k;
}

double singular_thrust(double lambda_theta, double r, double psi, double u_lambda,
                       double lambda_psi) {
  const double s = std::sin(psi), c = std::cos(psi), tp = std::tan(psi);
  const double sigma = lambda_theta + lambda_psi;
  const double psi_dot = sigma / (r * s) + (u_lambda * c + lambda_psi * s) / r;
  const double lp_dot = u_lambda * sigma / (r * s) + c / (r * r);
  // F = (6.14) = tan psi (3 - 5 s^2) u_lambda + 4 lambda_theta + (3 + 5 s^2) lambda_psi.
  const double F_u = tp * (3 - 5 * s * s);
  const double F_lp = 3 + 5 * s * s;
  const double F_psi =
      (3 - 5 * s * s) * u_lambda / (c * c) - 10 * s * s * u_lambda + 10 * s * c * lambda_psi;
  const double ul_dot_needed = -(F_psi * psi_dot + F_lp * lp_dot) / F_u;
  return ul_dot_needed + lambda_psi * sigma / (r * s) + s / (r * r);
}

lawden_point lawden_point_at(double lambda_theta, double psi, double sigma) {
  const double s = std::sin(psi), c = std::cos(psi);
  lawden_point p;
  p.psi = psi;
  p.sigma = sigma;
  p.r = s * s * (1 - 3 * s * s) / (sigma * sigma);  // (6.12)
  p.lambda_psi = sigma - lambda_theta;
  p.u_lambda = -(4 * lambda_theta + (3 + 5 * s * s) * p.lambda_psi) /
               (std::tan(psi) * (3 - 5 * s * s));  // (6.14)
  p.lambda_r = -sigma * c / (s * p.r);             // (6.11)
  p.thrust = singular_thrust(lambda_theta, p.r, psi, p.u_lambda, p.lambda_psi);
  p.psi_dot = sigma / (p.r * s) + (p.u_lambda * c + p.lambda_psi * s) / p.r;
  return p;
}

void singular_arc_problem::validate() const {
  engine.validate();
  for (const auto& [name, v] :
       {std::pair{"lambda_theta", lambda_theta}, std::pair{"H", H}, std::pair{"psi0", psi0},
        std::pair{"psi1", psi1}, std::pair{"sigma_guess", sigma_guess}, std::pair{"t0", t0},
        std::pair{"theta0", theta0}, std::pair{"mu0", mu0}})
    require_finite(context, name, v);
  const double s0 = std::abs(std::sin(psi0));
  if (!(s0 > 0 && 3 * s0 * s0 < 1))
    throw_input_error(context, "psi0", "0 < |sin psi0| < 1/sqrt(3) (eq. 6.12)", psi0);
  if (!(mu0 > 0)) throw_input_error(context, "mu0", "> 0", mu0);
  if (!(samples >= 2)) throw_input_error(context, "samples", ">= 2", samples);
}

singular_arc construct_singular_arc(const singular_arc_problem& pr) {
  pr.validate();
  singular_arc out;
  double sigma0 = pr.sigma_guess;
  if (!polish_sigma(pr.lambda_theta, pr.H, pr.psi0, sigma0) || sigma0 == 0.0) {
    out.reason = "no root of Lawden's quartic (6.12)-(6.13) near sigma_guess at psi0";
    return out;
  }
  // y = (t, theta, ln(1/mu), sigma) as functions of psi.
  using vec4 = Eigen::Matrix<double, 4, 1>;
  auto rhs = [&](double psi, const vec4& y, vec4& dy) {
    const lawden_point p = lawden_point_at(pr.lambda_theta, psi, y(3));
    const double dt = 1 / p.psi_dot;
    const double ut = p.u_lambda * std::cos(psi) + p.lambda_psi * std::sin(psi);  // (6.4)
    dy << dt, ut / p.r * dt, -p.thrust / pr.engine.c * dt,
        -quartic_psi_derivative(pr.lambda_theta, pr.H, psi, y(3)) /
            quartic_sigma_derivative(pr.lambda_theta, psi, y(3));
  };
  ode::options o;
  o.rtol = o.atol = 1e-13;
  vec4 y(pr.t0, pr.theta0, -std::log(pr.mu0), sigma0);
  double psi = pr.psi0;
  out.admissible = true;
  for (int k = 0; k < pr.samples; ++k) {
    const double target = pr.psi0 + (pr.psi1 - pr.psi0) * k / (pr.samples - 1);
    if (k > 0) {
      const auto step = ode::integrate<4>(rhs, psi, y, target, o);
      if (step.status != ode::status::completed) {
        out.reason = std::string("quadrature in psi stopped: ") + ode::to_string(step.status);
        return out;
      }
      y = step.x;
      psi = target;
      if (!polish_sigma(pr.lambda_theta, pr.H, psi, y(3))) {
        out.reason = "Lawden's quartic lost its root at psi = " + format_number(psi);
        return out;
      }
    }
    const double s = std::sin(psi);
    if (!(3 * s * s < 1) || s == 0.0) {
      out.reason = "the arc leaves 0 < |sin psi| < 1/sqrt(3) at psi = " + format_number(psi);
      return out;
    }
    singular_arc_sample smp;
    smp.point = lawden_point_at(pr.lambda_theta, psi, y(3));
    smp.t = y(0);
    smp.theta = y(1);
    smp.mu = std::exp(-y(2));
    smp.xi = smp.point.thrust / (pr.engine.a * smp.mu);
    if (!std::isfinite(smp.point.psi_dot) || smp.point.psi_dot == 0.0) {
      out.reason = "psi' = 0 on the arc: psi is not a parameter there";
      return out;
    }
    out.admissible = out.admissible && smp.xi >= 0.0 && smp.xi <= 1.0;
    out.max_quartic_residual = std::max(out.max_quartic_residual,
                                        std::abs(lawden_quartic(pr.lambda_theta, pr.H, psi, y(3))));
    const lawden_point& p = smp.point;
    out.max_6_13_residual = std::max(
        out.max_6_13_residual, std::abs(s * (s + p.r * p.r * pr.H) - p.r * p.lambda_psi * p.sigma));
    out.samples.push_back(smp);
  }
  out.status = solve::status::optimal;
  out.reason = out.admissible ? "singular arc by Lawden's relations, thrust within [0, a]"
                              : "singular arc by Lawden's relations; the thrust it needs leaves "
                                "[0, a] (not admissible for this engine)";
  return out;
}

psi_state_point psi_state_of(const singular_arc_sample& s, double lambda_theta, double H,
                             double c) {
  psi_state_point q;
  q.t = s.t;
  q.H = H;
  q.x << s.point.r, s.theta, s.point.u_lambda, s.point.psi, s.mu;
  q.lambda << s.point.lambda_r, lambda_theta, 1.0, s.point.lambda_psi, -c / s.mu;
  return q;
}

Eigen::Vector4d lawden_residuals(const psi_state_point& q0) {
  const double L = q0.lambda(psi_state::lambda);
  const vec5 l = q0.lambda / L;  // (6.10): lambda = 1
  const double H = q0.H / L;
  const double r = q0.x(psi_state::r), psi = q0.x(psi_state::psi), ul = q0.x(psi_state::u_lambda);
  const double s = std::sin(psi), c = std::cos(psi);
  const double lt = l(psi_state::theta), lp = l(psi_state::psi), sigma = lt + lp;
  return {l(psi_state::r) * s + sigma * c / r,                                    // (6.11)
          s * s * (1 - 3 * s * s) - r * sigma * sigma,                            // (6.12)
          s * (s + r * r * H) - r * lp * sigma,                                   // (6.13)
          std::tan(psi) * (3 - 5 * s * s) * ul + 4 * lt + (3 + 5 * s * s) * lp};  // (6.14)
}

std::vector<singular_arc_report> find_singular_arcs(const std::vector<polar_point>& samples,
                                                    double c, double tolerance, int min_run) {
  std::vector<singular_arc_report> arcs;
  singular_arc_report run;
  auto close = [&] {
    if (run.samples >= min_run) arcs.push_back(run);
    run = {};
  };
  for (const polar_point& p : samples) {
    const double L = std::hypot(p.lambda(polar::u_r), p.lambda(polar::u_theta));
    bool on = L > 0;
    double sw = 0.0, rel = 0.0;
    if (on) {
      sw = std::abs(polar_h1_max<double>(p.x, p.lambda, c)) / L;
      const psi_state_point q = to_psi_state(p);
      rel = lawden_residuals(q).cwiseAbs().maxCoeff();
      on = sw <= tolerance && rel <= tolerance;
    }
    if (!on) {
      close();
      continue;
    }
    if (run.samples == 0) run.t_begin = p.t;
    run.t_end = p.t;
    ++run.samples;
    run.max_switching = std::max(run.max_switching, sw);
    run.max_relation = std::max(run.max_relation, rel);
  }
  close();
  return arcs;
}

}  // namespace primer::thrust
