#include "primer/thrust/psi_state.hpp"

#include "primer/error.hpp"

namespace primer::thrust {

namespace {
constexpr const char* context = "thrust psi-state";

void require_finite_point(const vec5& x, const vec5& l, double H, double t) {
  for (int k = 0; k < 5; ++k) {
    require_finite(context, "x", x(k));
    require_finite(context, "lambda", l(k));
  }
  require_finite(context, "H", H);
  require_finite(context, "t", t);
}
}  // namespace

psi_state_point to_psi_state(const polar_point& p) {
  require_finite_point(p.x, p.lambda, p.H, p.t);
  if (!(p.x(polar::r) > 0)) throw_input_error(context, "r", "> 0", p.x(polar::r));
  const double lr = p.lambda(polar::u_r), lt = p.lambda(polar::u_theta);
  const double lam = std::hypot(lr, lt);
  if (!(lam > 0))
    throw_input_error(context, "|(lambda_u_r, lambda_u_theta)|", "> 0 (psi undefined)", lam);
  const double psi = std::atan2(lr, lt);  // (6.2): sin psi = lambda_u_r / lambda
  const double s = lr / lam, c = lt / lam;
  const double ur = p.x(polar::u_r), ut = p.x(polar::u_theta);
  psi_state_point q;
  q.t = p.t;
  q.H = p.H;
  q.x << p.x(polar::r), p.x(polar::theta), ur * s + ut * c, psi, p.x(polar::mu);  // (6.3)
  q.lambda << p.lambda(polar::r), p.lambda(polar::theta), lam, lam * (ut * s - ur * c),
      p.lambda(polar::mu);
  return q;
}

polar_point to_polar(const psi_state_point& q) {
  require_finite_point(q.x, q.lambda, q.H, q.t);
  if (!(q.x(psi_state::r) > 0)) throw_input_error(context, "r", "> 0", q.x(psi_state::r));
  const double lam = q.lambda(psi_state::lambda);
  if (!(lam > 0)) throw_input_error(context, "lambda", "> 0", lam);
  const double s = std::sin(q.x(psi_state::psi)), c = std::cos(q.x(psi_state::psi));
  const double ul = q.x(psi_state::u_lambda), lp = q.lambda(psi_state::psi);
  polar_point p;
  p.t = q.t;
  p.H = q.H;
  p.x << q.x(psi_state::r), q.x(psi_state::theta), ul * s - lp * c / lam, ul * c + lp * s / lam,
      q.x(psi_state::mu);  // (6.4)
  p.lambda << q.lambda(psi_state::r), q.lambda(psi_state::theta), lam * s, lam * c,
      q.lambda(psi_state::mu);  // (6.2)
  return p;
}

double psi_state_system::hamiltonian(int mode, const vec10& z) const {
  const vec5 x = z.head<5>(), l = z.tail<5>();
  return psi_state_h0<double>(x, l) +
         (mode == 1 ? engine.a : 0.0) * x(psi_state::mu) * psi_state_h1<double>(x, l, engine.c);
}

}  // namespace primer::thrust
