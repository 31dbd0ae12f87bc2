#include "primer/thrust/huv.hpp"

#include "primer/error.hpp"

namespace primer::thrust {

namespace {
constexpr const char* context = "thrust (h, u, v)";
void require_point(const vec5& x, const vec5& l, double H, double t, int radial,
                   const char* radial_name) {
  for (int k = 0; k < 5; ++k) {
    require_finite(context, "x", x(k));
    require_finite(context, "lambda", l(k));
  }
  require_finite(context, "H", H);
  require_finite(context, "t", t);
  if (!(x(radial) > 0)) throw_input_error(context, radial_name, "> 0", x(radial));
}
}  // namespace

huv_point to_huv(const polar_point& p) {
  require_point(p.x, p.lambda, p.H, p.t, polar::r, "r");
  const double r = p.x(polar::r), ur = p.x(polar::u_r), ut = p.x(polar::u_theta);
  huv_point q;
  q.t = p.t;
  q.H = p.H;
  q.x << 1 / r, p.x(polar::theta), ur / r, ut / r, p.x(polar::mu);  // (4.1)
  // (4.3) solved for the new multipliers.
  const double lu = r * p.lambda(polar::u_r), lv = r * p.lambda(polar::u_theta);
  q.lambda << -r * r * p.lambda(polar::r) - r * ur * p.lambda(polar::u_r) -
                  r * ut * p.lambda(polar::u_theta),
      p.lambda(polar::theta), lu, lv, p.lambda(polar::mu);
  return q;
}

polar_point to_polar(const huv_point& q) {
  require_point(q.x, q.lambda, q.H, q.t, huv::h, "h");
  const double h = q.x(huv::h), u = q.x(huv::u), v = q.x(huv::v);
  polar_point p;
  p.t = q.t;
  p.H = q.H;
  p.x << 1 / h, q.x(huv::theta), u / h, v / h, q.x(huv::mu);
  p.lambda << -h * h * q.lambda(huv::h) - u * h * q.lambda(huv::u) -
                  v * h * q.lambda(huv::v),  // (4.3)
      q.lambda(huv::theta), h * q.lambda(huv::u), h * q.lambda(huv::v), q.lambda(huv::mu);
  return p;
}

}  // namespace primer::thrust
