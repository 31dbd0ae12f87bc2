#pragma once
// The maximising control of the standard control sets, as functions of the switching values.
//
// Every standard set reduces to one scalar problem. With the Hamiltonian written (normal case,
// lambda0 = 1, maximum principle)
//     H = p . f0(t, x) + sum_i sigma_i u_i - cost(u) - L0(t, x),
// a box set chooses each u_i in [lo_i, hi_i] to maximise
//     sigma_i u_i - l1_i |u_i| - (l2_i / 2) u_i^2,                                   (*)
// where sigma_i = (G^T p)_i is the switching function of component i. Special cases:
//   l1 = l2 = 0          bang-bang (time-optimal jets, seed 000 eqs 1.14-1.15)
//   l1 > 0, l2 = 0       on-off with a dead zone |sigma| <= l1 (L1 fuel, eqs 1.28-1.29)
//   l2 > 0, finite box   saturated linear (box-constrained quadratic, energy with bounds)
//   l2 > 0, no box       unbounded quadratic u = sigma / l2 (power-limited transfers)
// A ball set |u| <= rho (thrust direction on the unit sphere with a throttle) chooses the
// direction of the primer vector s = G^T p, u = m s / |s|, and the magnitude m in [0, rho] by (*)
// with sigma = |s| + q, where q is the coefficient of |u| in p . f (the mass-flow term); sigma is
// then the switching function of the engine.
//
// The maximiser of (*) over sigma is monotone and piecewise affine: u = a + b sigma on consecutive
// intervals of sigma (the "pieces"). A piece index is the control's mode; a mode holds while sigma
// stays inside its interval, which gives the guards for event detection.
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace primer::pmp {

// Maximiser of  sigma u - l1 |u| - (l2/2) u^2  over lo <= u <= hi, with lo <= 0 <= hi.
class scalar_law {
 public:
  struct piece {
    double sigma_lo;  // interval of sigma on which this piece holds
    double sigma_hi;
    double a;  // u = a + b sigma
    double b;
  };
  static constexpr int max_pieces = 5;

  scalar_law() : scalar_law(-1.0, 1.0, 0.0, 0.0) {}
  // Throws primer::input_error unless lo <= 0 <= hi, l1 >= 0, l2 >= 0 and (l2 > 0 or the box is
  // finite); `name` labels the control in messages.
  scalar_law(double lo, double hi, double l1, double l2, const std::string& name = "u");

  [[nodiscard]] int piece_count() const { return m_count; }
  [[nodiscard]] const piece& at(int k) const { return m_pieces[k]; }
  // The piece containing sigma (the upper one on a shared boundary).
  [[nodiscard]] int piece_of(double sigma) const;
  // The control of piece k at switching value sigma.
  template <class S>
  [[nodiscard]] S control(int k, const S& sigma) const {
    const piece& p = m_pieces[k];
    if (p.b == 0.0) return S(p.a);
    return S(p.a + p.b * sigma);
  }
  // Distance by which sigma lies outside piece k (0 inside): the maximum-condition violation.
  [[nodiscard]] double violation(int k, double sigma) const;
  // The running cost l1 |u| + (l2/2) u^2 of a control value.
  template <class S>
  [[nodiscard]] S cost(const S& u) const {
    using std::abs;
    return m_l1 * abs(u) + 0.5 * m_l2 * u * u;
  }
  [[nodiscard]] double lo() const { return m_lo; }
  [[nodiscard]] double hi() const { return m_hi; }
  [[nodiscard]] double l1() const { return m_l1; }
  [[nodiscard]] double l2() const { return m_l2; }

 private:
  std::array<piece, max_pieces> m_pieces{};
  int m_count = 0;
  double m_lo, m_hi, m_l1, m_l2;
};

}  // namespace primer::pmp
