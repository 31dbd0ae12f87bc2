#include "primer/pmp/control_law.hpp"

#include <algorithm>

#include "primer/error.hpp"

namespace primer::pmp {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

scalar_law::scalar_law(double lo, double hi, double l1, double l2, const std::string& name)
    : m_lo(lo), m_hi(hi), m_l1(l1), m_l2(l2) {
  const std::string ctx = "control '" + name + "'";
  if (std::isnan(lo) || lo > 0.0) throw_input_error(ctx, "lower bound", "<= 0", lo);
  if (std::isnan(hi) || hi < 0.0) throw_input_error(ctx, "upper bound", ">= 0", hi);
  if (lo == hi) throw_input_error(ctx, "upper bound", "> the lower bound " + format_number(lo), hi);
  require_in_range(ctx, "l1 weight", l1, 0.0, inf);
  require_in_range(ctx, "l2 weight", l2, 0.0, inf);
  if (l2 == 0.0 && (std::isinf(lo) || std::isinf(hi)))
    throw_input_error(ctx, "bounds", "finite when the quadratic weight is 0", std::isinf(lo) ? lo : hi);

  // Candidate pieces in increasing sigma; empty ones are dropped and equal neighbours merged.
  std::array<piece, max_pieces> c{};
  int nc = 0;
  if (l2 > 0.0) {
    const double b = 1.0 / l2;
    const double s0 = -l1 + l2 * lo, s3 = l1 + l2 * hi;  // saturation onsets (may be -inf / inf)
    c[nc++] = {-inf, s0, lo, 0.0};
    c[nc++] = {s0, -l1, l1 * b, b};
    c[nc++] = {-l1, l1, 0.0, 0.0};
    c[nc++] = {l1, s3, -l1 * b, b};
    c[nc++] = {s3, inf, hi, 0.0};
  } else {
    c[nc++] = {-inf, -l1, lo, 0.0};
    c[nc++] = {-l1, l1, 0.0, 0.0};
    c[nc++] = {l1, inf, hi, 0.0};
  }
  for (int k = 0; k < nc; ++k) {
    const piece& p = c[k];
    if (!(p.sigma_hi > p.sigma_lo)) continue;  // empty (also -inf..-inf)
    if (m_count > 0) {
      piece& last = m_pieces[m_count - 1];
      if (last.a == p.a && last.b == p.b) {
        last.sigma_hi = p.sigma_hi;
        continue;
      }
    }
    m_pieces[m_count++] = p;
  }
}

int scalar_law::piece_of(double sigma) const {
  for (int k = m_count - 1; k > 0; --k)
    if (sigma >= m_pieces[k].sigma_lo) return k;
  return 0;
}

double scalar_law::violation(int k, double sigma) const {
  const piece& p = m_pieces[k];
  return std::max({0.0, p.sigma_lo - sigma, sigma - p.sigma_hi});
}

}  // namespace primer::pmp
