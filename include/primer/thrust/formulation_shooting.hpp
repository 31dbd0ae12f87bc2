#pragma once
// Shooting genuinely in the formulations of seed 002 sections 6 (psi as a state) and 7 (orbital
// linear, theta the independent variable): the unknowns are that formulation's initial
// multipliers (and the free end of its independent variable), the propagation integrates its own
// Hamiltonian equations, and the boundary and transversality conditions are written in it.
//
// One mechanism for every case (formulation_shooting.cpp): a "case" gives the initial point of F
// as a function of the unknowns y, the end of the independent variable, the residual of the
// end conditions and the invariants to watch; the shooting (below) works on F's residual with a
// central-difference Jacobian of F's propagation, the evidence is a propagation at rtol 1e-13
// whose every step point is checked.
//
// psi_state (thrust/psi_state.hpp, eqs. 6.1-6.8): state (r, theta, u_lambda, psi, mu), multipliers
// (lambda_r, lambda_theta, lambda, lambda_psi, lambda_mu), Hamiltonian H = H0 + a xi mu H1
// (6.5), integrated by psi_state_system (the switching guard H1 = 0 finds the burns).
//   Unknowns: (lambda_r, lambda_theta, lambda, psi, lambda_mu) at departure; (u_lambda,
//   lambda_psi) follow from the departure velocity by (6.3), which is the departure manifold
//   u_r = u_r(a), u_theta = u_theta(a) written in F's variables; then t(b) when the duration is
//   free; then the departure's true anomaly f0 when the point is free on an ellipse (the state
//   there orbit_point(e, k, f0), orbit_transfer.hpp). End conditions: the orbit constraints
//   (3.10)-(3.15) involve u_r and u_theta, which in F are functions of state AND multipliers (6.4):
//   they are not manifolds of F's state, so their transversality cannot be written as lambda(b) =
//   -dJ/dx(b) in F. They are imposed by mapping F's end points to polar by the canonical
//   transformation (6.2)-(6.4) (to_polar) and applying the polar conditions there: equivalent,
//   because the map is canonical (a Mathieu transformation, eq. 1.11: it carries the Lagrangian
//   manifold of admissible end points and the Hamiltonian flow of one formulation onto the
//   other's). Fuel (J = -M(b) = -1 / mu(b)): target circle (r, u_r, u_theta)(b) fixed, or ellipse
//   (3.14), (3.15), (3.27) at b; lambda_mu(b) = -1 / mu^2; angle free lambda_theta(b) = 0 (3.18),
//   fixed theta(b) - theta(a) = angle (3.26); f0 free: (3.27) at a; duration free: H(b) = 0 (3.20,
//   F's own H), or H1(a) = 0 of (6.5) in its place where the polar solver imposes the first burn at
//   departure (the departure-coast symmetry: duration and angle free, departure on a circle or an
//   ellipse); duration fixed: the end of the integration (3.28), H an unknown constant.
// orbital_linear (thrust/orbital_linear.hpp, eqs. 7.1-7.8): extended state X = (z, t, u_r,
//   u_theta, mu), multipliers Lambda, Hamiltonian K; pmp::extremal_system of
//   orbital_linear_model (Mayer form: no running cost, time weight 0, so the engine's H is K) with
//   the ball set's bang-bang magnitude law on [0, a] at threshold 0 (sigma = mu K1max, the sign of
//   Hbar_1). The map (7.1)-(7.2) is a point transformation (with the change of independent
//   variable), so the end conditions are derived in F itself (docs/SEEDS.md, "Shooting in the
//   formulations of sections 6 and 7"):
//   Bryson-Ho (J = -r(b) = -1 / (z u_theta)): unknowns Lambda(0) and theta(b); at b
//     u_r = 0, u_theta - z = 0 (circular: 7.10-7.13 with e = 0), t - t_f = 0, Lambda_mu = 0,
//     Lambda_z + Lambda_u_theta + 2 / z^3 = 0, K = 0 (theta(b) free).
//   Fuel (J = -M(b) = -1 / mu(b)): unknowns Lambda(0), then theta(b) when the angle is free, then
//     f0 when the departure point is free on an ellipse; theta(a) = 0 (ignorable). At b: target
//     circle z = u_theta = r_b^{-1/2}, u_r = 0, or ellipse z = 1 / k_b, (u_r^2 + u_theta^2) / 2 -
//     z u_theta = q_b and (u_theta - z) Lambda_u_r - u_r Lambda_u_theta = 0 (the multipliers of
//     the two constraints eliminated: K0 - Lambda_t / (z u_theta^2) = 0, the image of 3.27);
//     Lambda_mu = -1 / mu^2; angle free K = 0, fixed: theta(b) = angle is the end of the
//     integration, K = -lambda_theta an unknown constant; duration free Lambda_t(b) = 0 (H = 0),
//     or sigma(a) = 0 in its place as for psi_state (Lambda_t = 0 then holds and is reported),
//     fixed t(b) - T = 0 (t is a state, 3.28), Lambda_t = -H an unknown constant; f0 free: the
//     same orbit transversality at a.
// Fixed departure state (initial_state): the state given, no departure condition, in both.
//
// Initial guesses (never a user's): first the polar solver's own automatic start mapped into F,
// then, if the shooting from it fails, the converged polar solution mapped into F (to_psi_state /
// to_orbital_linear at departure, with its duration, polar angle and f0; from its first relight
// when the first burn is imposed at departure and it begins with a coast on the departure
// circle); `stages` says which.
//   Bryson-Ho: the adjoint along the uncontrolled circle from lambda(t_f) = e_r (the polar
//   engine's p(t_f) = 0 with lambda = p + e_r), by the closed-form coast; orbital_linear's
//   theta(b) is where t reaches t_f on F's own flow from those multipliers.
//   Fuel: the impulsive start of orbit_transfer.hpp (impulsive_burn: the primer of eq. (7.28) at
//   the departure apse, H1 = 0 there, carried back by half the first burn, delta-v margins 0.02
//   then 0.05), its multipliers at F's departure state (a fixed state: the polar solver's rule,
//   the start of its osculating orbit's); with a fixed duration or angle it is far from the
//   answer and the converged polar solution is the start that converges (stages).
// The shooting: Powell's hybrid method at rtol 1e-10 to |F| <= 1e-7 (where it stops on an iterate
// it cannot propagate, a damped Newton iteration), then damped Newton at rtol 1e-13 to 1e-11,
// accepted at 1e-10. Where that refinement stalls (the event-located floor at high thrust, see
// docs/SEEDS.md), the scheduled shooting: the arcs the events found held (switches at given values
// of F's independent variable), the switch values as unknowns, F's switching function at each as
// equations, damped Newton at rtol 1e-13; the maximum condition is then checked along the held
// arcs (a violation > 1e-9 is not_converged). `unknowns` then ends with the switch values.
// Fuel, duration and angle free: a coast on the target orbit after the last burn changes none
// of the end conditions, so the roots form a family; the member reported arrives at the end of
// the last burn (the polar solver's), the end moved back to the last cutoff.
//
// Fuel: after the first start that converges, the converged polar solution mapped into F is shot
// too and the extremal spending less propellant (by more than 1e-9 in mu(b)) is kept (`start`
// names it): two starts may reach different extremals of F (measured: the unit circle to the
// ellipse 1.8 x 1.4 in the duration 5.8, orbital_linear from the impulsive start, 2.5e-3 more
// propellant than polar's). The polar solution's start carries its arcs, for the scheduled
// shooting when the event-located one fails from it.
//
// Covered: criterion final_radius with full thrust throughout (measured t_f = 1 ... 8,
// a = 0.02 ... 0.5, within 7e-12 of polar; an extremal with a coast is reported not_converged by
// the CLI) and criterion fuel with every combination the polar solver takes: orbits given by
// {apocenter, pericenter} or {energy, angular_momentum} at departure and arrival (circles
// included), the departure point free on the initial orbit or fixed (initial_state), the duration
// and the polar angle each free or fixed. Measured in both formulations (`sh
// bench/formulations_sweep.sh`, the CLI against polar; docs/PROBLEM_FILES.md): 23 problems (a = 0.1 with c = 1 between the circles 1 and
// 1.5, duration 4.5 or 5, angle 3.3 or 3.6, both; to the ellipse 1.8 x 1.4, free, angle 3.2,
// duration 5.8; from the ellipse 1.2 x 1 by apsides or (q, k), free or duration 4.8, and to the
// ellipse; from the fixed states (1, 0.3, 0.05, 1.02), free, duration 4.5 or angle 3.0, and
// (1, 0.5, 0, 1); a = 0.5, 1, 2, 5, 10; c = 0.3 to the circle 3) all optimal, boundary residual
// <= 6e-11; cost within 5e-12 of polar's at a = 0.1, 8e-11 at a = 0.5 and 1 (polar's event-located
// residual is accepted at 1e-9 there; at a = 1 the two formulations agree with each other to
// 1e-14), 1.3e-14 at a = 2 ... 10 (both scheduled). Not converged: a = 1 with the duration fixed
// at 5 (the polar solver fails too, its continuation to the duration stopping at 0.25, and the
// impulsive start does not converge in F).
// Propagation steps at most 1/32 of the span (Bryson-Ho at rtol 1e-13 and in the evidence; free
// at 1e-10) or 1/128 (fuel: a shorter burn between two step ends would be missed). Not covered
// (an input_error naming the field): criterion energy.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "primer/ode/hybrid.hpp"
#include "primer/solve/summary.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/orbit_transfer.hpp"

namespace primer::thrust {

// The formulations shot by this file (the polar and (h, u, v) ones are max_radius.hpp's and
// orbit_transfer.hpp's).
enum class canonical_formulation { psi_state, orbital_linear };
const char* to_string(canonical_formulation f);

struct formulation_shot {
  solve::summary summary;  // status, reason, iterations, residual_norm (F's shooting function),
                           // hamiltonian_drift (H for psi_state, K for orbital_linear),
                           // max_condition_violation, switching_residual
  canonical_formulation formulation = canonical_formulation::psi_state;
  Eigen::VectorXd unknowns;            // F's unknowns at the root (see the header)
  Eigen::VectorXd boundary_residuals;  // F's shooting function there
  double cost = 0.0;          // final_radius: r(t_f); fuel: the propellant 1 - M(b)
  double final_radius = 0.0;  // r(b)
  double final_mass = 0.0;    // M(b) / M(a)
  double duration = 0.0;      // t(b) - t(a)
  double polar_angle = 0.0;   // theta(b) - theta(a)
  double departure_true_anomaly = 0.0;  // f0 on an elliptic departure orbit (point free), else 0
  double hamiltonian = 0.0;        // H (psi_state) or K (orbital_linear) at departure
  double hamiltonian_drift = 0.0;  // max |H - H(a)| or |K - K(a)| over the step points
  double lambda_t = 0.0;           // orbital_linear: Lambda_t = -H (the duration's constant)
  double lambda_t_drift = 0.0;     // max |Lambda_t - Lambda_t(a)|
  double lambda_theta = 0.0;       // psi_state: the polar angle's constant (-K)
  std::vector<double> switch_times;  // t of the engine's cutoffs and relights
  std::vector<burn> burns;           // the thrust arcs (times t, delta-v c ln(mu(end) / mu(start)))
  // The polar solver's answer on the same problem and the difference (cost - polar_cost).
  solve::status polar_status = solve::status::not_converged;
  double polar_cost = 0.0;
  double cost_difference = 0.0;
  std::vector<std::string> stages;
  std::string start;  // the start whose extremal is reported (the names in `stages`)
  // The evidence propagation in F (independent variable t or theta), with its dense output.
  ode::hybrid_outcome<10> flow;
  double c = 1.0;       // exhaust velocity (for polar_at)
  double theta0 = 0.0;  // orbital_linear: theta(a) (F's independent variable starts at 0)
};

// Bryson and Ho's maximum radius shot in F (problem.formulation is not used). The polar solver
// (solve_max_radius) runs too, for the comparison and the second start.
formulation_shot shoot_max_radius(const max_radius_problem& problem, canonical_formulation f);

// Minimum fuel shot in F. Throws primer::input_error (field named) for criterion energy.
formulation_shot shoot_fuel(const orbit_transfer_problem& problem, canonical_formulation f);

// The solution at time t (in [0, duration]) mapped to polar with the seed's (Mayer) multipliers,
// by (6.2)-(6.4) or (7.1)-(7.2); for orbital_linear the theta of t is found on the dense output.
polar_point polar_at(const formulation_shot& s, double t);

}  // namespace primer::thrust
