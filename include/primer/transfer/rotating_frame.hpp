#pragma once
// Power-limited transfer between neighbouring elliptic orbits in the rotating frame of seed
// 000_1a232b0191bd1e3e.txt, sections 3.2-3.4, solved exactly by the LQ engine (`expansion: exact`:
// the exact minimum of J for the seed's linear equations 3.11-3.12, no series in eps).
//
// Frame (section 3.2a): origin O on the initial orbit; i along-track in the direction of motion,
// j radially outward, k = i x j (so k = -h, opposite the orbital angular momentum).
// Units: lengths in the initial orbit's semilatus rectum l, time tau = n t with n the initial
// orbit's mean motion, tau = 0 at its perigee passage, so tau0 is the mean anomaly at departure.
// State x = (x, x', y, y', z, z') / l with ' = d/dtau (eq. 3.10); control u = A / (l n^2).
// Dynamics: eqs. 3.11 (in-plane, x1..x4, u1 circumferential, u2 radial) and 3.12 (out-of-plane,
// x5, x6, u3), first order in eps, linear in the displacement. Cost J = 1/2 int |u|^2 (eq. 3.20).
//
// Target orbit (section 3.4, Fig. 3.2): semilatus rectum l (1 + lambda), eccentricity eps E,
// inclined by alpha about the line of intersection, which lies at true anomaly phi1 on the initial
// orbit and phi2 = phi1 - psi on the target; psi is the angle from the initial to the target
// perigee (exactly so when alpha = 0). Sign of alpha: after the vehicle passes the line of
// intersection (true anomaly phi2 on the target) it lies on the +k side, as in eq. IV.1.
// Boundary conditions: x(tau0) = 0 (eq. 3.40); at tauf = tau0 + T the vehicle is on the target
// orbit at the free angle Delta-theta ahead of O (eq. 3.41, in-plane) and eq. 3.42 (out-of-plane),
// both first order in eps and in lambda, alpha, Delta-theta (derivation in docs/SEEDS.md, chapter
// 3). Delta-theta is the free parameter of the LQ engine; its transversality condition is eq. 3.43.
#include <cmath>

#include "primer/transfer/lq.hpp"

namespace primer::transfer {

// Eq. 3.11: in-plane motion, x = (x1, x2, x3, x4), u = (u1, u2). Its coefficients are a first
// harmonic in tau (lq.hpp's harmonic_model) and 2 pi-periodic (periodic_model).
class rotating_frame_in_plane : public harmonic_linear_model<4, 2> {
 public:
  // eps: eccentricity of the initial orbit.
  explicit rotating_frame_in_plane(double eps) {
    m_h.a0 << 0.0, 1.0, 0.0, 0.0,  //
        0.0, 0.0, 0.0, -2.0,       //
        0.0, 0.0, 0.0, 1.0,        //
        0.0, 2.0, 3.0, 0.0;
    // eps cos(tau) terms
    m_h.a_cos(1, 0) = eps;
    m_h.a_cos(1, 3) = -4.0 * eps;
    m_h.a_cos(3, 1) = 4.0 * eps;
    m_h.a_cos(3, 2) = 10.0 * eps;
    // eps sin(tau) terms
    m_h.a_sin(1, 2) = 2.0 * eps;
    m_h.a_sin(3, 0) = -2.0 * eps;
    m_h.b(1, 0) = 1.0;
    m_h.b(3, 1) = 1.0;
  }
};

// Eq. 3.12: out-of-plane motion, x = (x5, x6), u = u3.
class rotating_frame_out_of_plane : public harmonic_linear_model<2, 1> {
 public:
  explicit rotating_frame_out_of_plane(double eps) {
    m_h.a0 << 0.0, 1.0, -1.0, 0.0;
    m_h.a_cos(1, 0) = -3.0 * eps;
    m_h.b(1, 0) = 1.0;
  }
};

// One transfer of the seed's chapter 3 in its own parameters.
struct rotating_frame_problem {
  double eps = 0.0;     // eccentricity of the initial orbit, in [0, 1) (the model is first order)
  double lambda = 0.0;  // target semilatus rectum l (1 + lambda), lambda > -1
  double E = 1.0;       // eccentricity ratio: the target's eccentricity is eps E, in [0, 1)
  double psi = 0.0;     // angle from the initial to the target perigee, phi1 - phi2
  double alpha = 0.0;   // inclination of the target plane to the initial one
  double phi1 = 0.0;    // true anomaly (initial orbit) of the line of intersection
  double T = 3.141592653589793;  // transfer time in tau, > 0
  double tau0 = 0.0;             // departure: mean anomaly of O, tau = 0 at the initial perigee

  // Throws primer::input_error naming the field, its allowed range and the value.
  void validate() const;
};

// Eq. 3.41: x(tauf) = base + delta_theta * per_delta_theta (in-plane components x1..x4).
struct in_plane_target {
  matrix<4> base = matrix<4>::Zero();
  matrix<4> per_delta_theta = matrix<4>::Zero();
};
in_plane_target in_plane_terminal(const rotating_frame_problem& pb);

// Eq. 3.42: x5(tauf), x6(tauf).
matrix<2> out_of_plane_terminal(const rotating_frame_problem& pb);

// The two LQ problems (eqs. 3.40-3.42) of a transfer.
lq_problem<4> in_plane_lq_problem(const rotating_frame_problem& pb);
lq_problem<2> out_of_plane_lq_problem(const rotating_frame_problem& pb);

struct rotating_frame_solution {
  solve::summary summary;          // the worse of the two parts; residual_norm combines them
  double cost = 0.0;               // J = J_in + J_out (eq. 3.20)
  double cost_in_plane = 0.0;      // from u1, u2
  double cost_out_of_plane = 0.0;  // J3 (eq. 3.55), from u3
  double delta_theta = 0.0;        // arrival angle ahead of O, from eq. 3.43
  lq_solution<4, 2> in_plane;
  lq_solution<2, 1> out_of_plane;

  // u = (u1, u2, u3) and x = (x1..x6) at tau in [tau0, tauf].
  [[nodiscard]] matrix<3> control(double tau) const;
  [[nodiscard]] matrix<6> state(double tau) const;
};

// The exact LQ solution of eqs. 3.11-3.12 with 3.40-3.42 and 3.43.
rotating_frame_solution solve_rotating_frame(const rotating_frame_problem& pb,
                                             const lq_options& opt = {});

// J only (no check propagation), for searches over tau0 and T; +inf when not solvable.
double rotating_frame_cost(const rotating_frame_problem& pb, const lq_options& opt = {});

}  // namespace primer::transfer
