#pragma once
// Minimum-fuel limited-thrust transfer between two coplanar orbits, with the thrust structure
// (how many burns, where the coasts are) found by the solver from the switching-function events.
//
// Seed 002_386553c48b327123.txt (Fraeijs de Veubeke 1965), sections 2-3, polar formulation
// (thrust/polar.hpp: state (r, theta, u_r, u_theta, mu), mu = M* / M, units of section 2).
//
// Cost. The seed minimises mu(b) (eq. 3.17, Mayer form, lambda_mu(b) = -1 by eq. 3.25). The engine
// works in Lagrange form: the propellant 1 - M(b)/M* = int |u| / c dt (|u| = a xi, the mass flow
// a xi / c), i.e. the ball set's magnitude law on [0, a] with l1 = 1 / c. Both costs are monotone
// in M(b), so they have the same extremals; the engine's costate is p = lambda_seed / mu(b)^2 in
// the position and velocity components and p_mu = lambda_mu + 1 / mu^2 (scaled likewise), so that
// p_mu(b) = 0 replaces (3.25), and the engine's switching function
//     sigma - l1 = mu |p_u| + mu^2 p_mu / c - 1 / c = mu Hbar_1 (in the engine's scaling)
// has the sign of the seed's Hbar_1, eq. (3.5): full thrust when > 0, cutoff when < 0 (3.6).
//
// Boundary conditions and transversality (derived in docs/SEEDS.md, "Orbit transfer"):
//  - departure from an orbit of energy q(a) and angular momentum k(a), (3.10)-(3.11), or of
//    apocenter and pericenter, (3.12)-(3.13); mu(a) = 1 (3.16). With the departure point free on
//    that orbit (its true anomaly f0 an unknown), eliminating the multipliers of (3.22) gives
//    (3.23) H0(a) = 0 when the polar angle is free, (3.27) H0(a) - lambda_theta u_theta/r = 0 when
//    it is fixed. On a circle the constraints (3.10)-(3.11) fix (r, u_r, u_theta) (their gradients
//    are parallel there: no condition on lambda(a)); likewise a fixed departure point.
//  - arrival on an orbit (q(b), k(b)): (3.14)-(3.15) and (3.24) / (3.27) at b (the determinant of
//    [lambda; grad c3; grad c4] over (r, u_r, u_theta) is r H0); on a circle (r, u_r, u_theta) are
//    fixed instead, the multipliers free.
//  - polar angle free: lambda_theta = 0 (3.18)-(3.19); fixed, (3.26): lambda_theta an unknown
//    constant and theta(b) - theta(a) = the angle.
//  - duration free: H = 0 (3.20)-(3.21); fixed, (3.28): H an unknown constant.
// Departure-coast symmetry: with the departure point free (always on a circle) and both the angle
// and the duration free, a coast along the departure orbit before the first burn gives a family of
// equivalent extremals (the rest rotated and delayed), and the shooting Jacobian is singular.
// There H(a) = H0(a) + a (sigma - l1)^+ with H0(a) = 0, so H = 0 is equivalent to sigma(a) <= l1;
// the solver imposes sigma(a) = l1 (the first burn starts at departure) in place of H = 0, and
// reports H as a check.
//
// Automatic start (no user guess): the impulsive two-burn apse-to-apse transfer (Hohmann between
// circles) from the departure orbit's pericentre to the target's apocentre (or apocentre to
// pericentre when lowering), with its primer vector in closed form on the transfer ellipse from
// the coast multipliers of seed section 7, eq. (7.28) (angle and time free: Lambda_t = K = Q0 = 0)
// with P0 = e/2, R0 = (e^2 - 2)/2 (derived in docs/SEEDS.md: then lambda_u = (0, 1) at both apses
// and |lambda_u| < 1 between), carried back along the departure orbit by half the first burn
// (integrate_coast) and scaled so that the switching function is at its threshold there: the
// first burn starts at departure, centred on the impulse. The impulses are inflated by a small
// delta-v margin (0.02, else 0.05, 0.1, 0.01): finite burns lose delta-v to gravity, and with the
// exact impulsive values the switching function only touches its threshold at the second apse,
// so the second burn would be missed. Shot directly on the bang-bang law with the burns found by
// the switching events; if that fails, the same start without margin on the "scheduled shooting"
// (below): its two burns as arcs by construction, [0, t1] and the second centred on the arrival
// apse, with the switch times as unknowns (the event-located shot misses the second burn where
// sigma only grazes l1 there: the circle 1 -> 6 with c = 0.3 at every a tried, 0.1 ... 10, and
// the circles 1 -> 1.5 with c = 1 at a >= 2; measured); kept if its arcs satisfy the maximum
// condition. If that fails too, a continuation in the thrust a from the value a0 at which
// the first burn spans one radian (wide switching windows, where the direct shot converges): the
// arcs (modes and their order) are those the switching events give at a0, and each member is
// solved on the scheduled shooting (the switch times as unknowns beside the costate, the
// switching conditions sigma(t_k) = l1 as equations, the arcs integrated in their modes);
// members geometric in a (ratio 1.5, squared after an easy member up to 4), each predicted from the
// last two linearly in 1/a (burn lengths, and the offsets of the costate and switch times from
// their impulsive limits, go like 1/a); the path stops where a member's arcs violate the maximum
// condition (the structure changed). Why: shot event-located, the burn lengths come from where
// sigma crosses l1, and at high thrust sigma grazes it (sigma - l1 ~ w^2 over a burn of length
// w ~ 1/a, crossing rates ~ w): one ulp of p_u_theta(a) moves the terminal velocity by ~1e-9 at
// a = 1 between the circles 1 and 1.5 (measured: gain 1e7), rising like a^2, so the residual's
// rounding floor passes the tolerance at a ~ 1-2. With the switch times as unknowns the terminal
// conditions depend on them with gain ~a, and the floor is ~1e-14 (measured to a = 100). The
// solution's evidence is then the extremal along those arcs (switches at the solved times) with
// the maximum condition checked along it (a violation > 1e-9 is not_converged). A fixed duration or
// angle is then reached by continuation from the free solution, on the scheduled shooting with its
// arcs held when the free solution came from it (a = 2 and 10 between the circles 1 and 1.5,
// duration 0.95 x or angle 0.2 rad below the free optimum's: 0.09-0.14 s; event-located the first
// member did not converge).
// If all fail: the energy-to-fuel homotopy (below) at a fixed duration, then the duration
// released.
// The shooting's propagations jump the coasts in closed form (thrust/coast_jump.hpp; the
// solution's evidence is integrated); where the direct bang-bang shot from the impulsive start
// does not converge that way, it is shot again with the coasts integrated before any homotopy.
// Trial propagations beyond mu = 1e4 (99.99 % of the mass spent) are failed evaluations (they
// would crawl into the singularity 1/mu -> 0; named simplification: no solution is sought there).
// Covered: the circles 1 -> 1.5 with c = 1 for a = 0.05 ... 1 by the direct shot and a = 2 ... 100
// by the scheduled impulsive start (burns of 2.6 degrees at a = 2 down to 0.05 degree at a = 100;
// gap to Hohmann 2.79e-7 at a = 2, 1.115e-8 at a = 10, 1.1e-10 at a = 100, i.e. 1.115e-6 / a^2;
// 0.06-0.2 s each; the thrust continuation, the route before that start existed (19cb824), reached
// the same delta-v to 12 digits from a0 in 0.13-0.14 s, and forced (thrust_continuation_only) ends
// on the same final mass to 1e-12 at a = 10, tested; docs/VALIDATION.md); two, three and four burns found by the solver (circle 1 ->
// r2 <= 6, 36 of 36 cases of the sweep, r2 = 6 with c = 0.3, a = 0.1 and 0.3 by the scheduled
// impulsive start).
//
// Energy criterion (criterion::energy): minimise (1/2) int |u|^2 dt with |u| <= a, same dynamics
// (3.7), boundary conditions and transversality as fuel (they do not involve the running cost),
// the duration fixed (with it free the infimum 0 is approached as the duration grows: many short
// burns at the apses). The magnitude law is scalar_law(0, a, l1 = 0, l2 = 1): |u| = sat(sigma, 0,
// a) along the primer (3.4) (the homotopy's member eps = 1 below is the same problem with the cost
// and the costate scaled by 1 / (a c), saturating at sigma = 1/c, the fuel threshold). Since
// p_mu >= 0 (p_mu(b) = 0 and p_mu' = -|u| (|p_u| + 2 mu p_mu / c)) and so sigma = mu |p_u| +
// mu^2 p_mu / c >= 0, the engine never cuts off: one thrust arc with saturated sub-arcs. The
// energy is (1/2) int |u|^2 of the thrust at reference mass, not of the acceleration mu u: a
// lighter rocket accelerates more for the same cost, so with a small c the extremal spends much
// of the mass (named here as the model's simplification). Automatic start: continuation in the target orbit, from the departure orbit (where the
// extremal is u = 0 and the shooting equations are nearly linear in the costate) to the target:
// intermediate targets interpolate the apsides (circles of interpolated radius when both orbits
// are circles); the first member (5 % of the way) is solved from a small costate guess by Powell's
// method (its first step is the linear-quadratic solution about the departure orbit). A fixed
// polar angle by continuation from the angle-free solution, as for fuel.
//
// Energy-to-fuel homotopy: the running cost (1/c) [(1 - eps) |u| + eps |u|^2 / (2 a)], i.e. the
// magnitude law l1 = (1 - eps) / c, l2 = eps / (a c): |u| = 0 for sigma <= (1 - eps)/c, linear,
// and a for sigma >= 1/c whatever eps (the saturation threshold is the fuel threshold), so the
// thrust set of each member contains the fuel burns and shrinks onto them as eps -> 0. Path: the
// duration fixed at T = 0.95 x the impulsive start's estimate (half the transfer ellipse's period
// plus half the two burns), short of the free optimum so that H > 0 (d cost / dT = -H) and no
// coast sits on the departure or the target circle (where, the angle free, its place would be
// undetermined); the member eps0 by the start above (eps0 = 1: the energy problem, scaled; if the
// path from it fails, eps0 = 0.5, with the dead zone l1 grown from 0 along the same target
// continuation: with a small c the energy extremal spends most of the mass, mu large, and the
// propagation crawls); eps from eps0 to 1e-4 geometrically by solve::continue_path; the bang-bang
// law (eps = 0) at T from wherever the path stopped; then the duration released: the free
// problem's shooting from that solution, and if that fails, continuation of the fixed-duration
// fuel solutions in T towards H = 0 (the sign change bracketed by the last two members, then
// Illinois regula falsi on H(T)) and the release there.
// Covered (circle-to-circle sweep of docs/VALIDATION.md): seven 2-burn cases the other starts miss
// (c = 0.3 with a = 0.3 or 0.1, r2 <= 3; r2 = 6 with c = 1 or 3), 3 to 30 s each; not a = 2 or 5
// of 1 -> 1.5, c = 1 (the fixed-duration fuel path stalls at H ~ 3e-5 and the release fails: the
// event-located floor above), nor r2 = 6 with c = 0.3, a >= 0.1 (the energy start's target
// continuation stops at 0.87 / 0.83 of the way: its trials spend the whole mass); the scheduled
// impulsive start solves all four before this path is tried.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "primer/solve/shooting.hpp"
#include "primer/solve/summary.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/polar.hpp"

namespace primer::thrust {

// A Kepler orbit of the plane (units of seed section 2, gravitational parameter 1), given by its
// apocenter and pericenter radii or by its energy and angular momentum, eqs. (3.12)-(3.13).
struct orbit_spec {
  enum class kind { apsides, energy_momentum };
  orbit_spec::kind given = kind::apsides;
  double apocenter = 1.0;         // alpha > 0 (kind::apsides)
  double pericenter = 1.0;        // beta in (0, alpha] (kind::apsides)
  double energy = -0.5;           // q < 0 (kind::energy_momentum)
  double angular_momentum = 1.0;  // k > 0 with 1 + 2 q k^2 in [0, 1) (kind::energy_momentum)

  static orbit_spec circle(double radius) { return {kind::apsides, radius, radius, 0.0, 0.0}; }
  static orbit_spec apsides(double alpha, double beta) { return {kind::apsides, alpha, beta, 0, 0}; }
  static orbit_spec from_energy_momentum(double q, double k) {
    return {kind::energy_momentum, 0, 0, q, k};
  }
  // The four quantities whatever was given: (3.12)-(3.13) and their inverse.
  [[nodiscard]] double q() const;
  [[nodiscard]] double k() const;
  [[nodiscard]] double alpha() const;
  [[nodiscard]] double beta() const;
  [[nodiscard]] double eccentricity() const;  // (alpha - beta) / (alpha + beta)
  [[nodiscard]] bool is_circle() const;       // alpha - beta <= 1e-12 alpha
  // Throws primer::input_error naming `field` (e.g. "initial_orbit.pericenter").
  void validate(const std::string& field) const;
};

// A fixed departure state (r, theta, u_r, u_theta); mu = 1.
struct departure_state {
  double r = 1.0, theta = 0.0, u_r = 0.0, u_theta = 1.0;
};

enum class transfer_criterion {
  fuel,    // minimise the propellant (eqs. 3.16-3.17)
  energy,  // minimise (1/2) int |u|^2 dt, |u| <= a; the duration must be given
};

struct orbit_transfer_problem {
  transfer_criterion criterion = transfer_criterion::fuel;
  rocket engine{0.1, 1.0};  // a, c of seed section 2
  orbit_spec initial_orbit = orbit_spec::circle(1.0);
  orbit_spec target_orbit = orbit_spec::circle(1.5);
  // When set, the departure point is fixed there (initial_orbit is then not used); otherwise it
  // is free on initial_orbit (the apse line of both orbits free).
  std::optional<departure_state> initial_state;
  std::optional<double> duration;     // t(b) - t(a), free when unset (> 0)
  std::optional<double> polar_angle;  // theta(b) - theta(a), free when unset (> 0)
  // A solver setting rather than part of the problem: the shooting's Newton propagations jump the
  // coasts in closed form (thrust/coast_jump.hpp); false integrates them (the benchmark's
  // comparison). The evidence propagation of the solution is integrated either way.
  bool closed_form_coasts = true;
  // Throws primer::input_error naming the field, the allowed range and the value.
  void validate() const;
};

// What a fuel or energy problem fixes and frees: the shooting's unknowns and equations follow from
// it (the boundary conditions and transversality of the header comment). Shared by the polar
// solver and formulation_shooting.hpp.
struct transfer_shape {
  bool circle_departure = false;   // x(a) fixed by a circular initial orbit
  bool fixed_point = false;        // x(a) fixed by initial_state
  bool departure_free = false;     // the true anomaly f0 of x(a) an unknown (elliptic orbit, point free)
  bool circle_target = false;      // (r, u_r, u_theta)(b) fixed; else (3.14)-(3.15) and (3.24) / (3.27)
  bool angle_fixed = false;        // (3.26), lambda_theta an unknown constant; else (3.18)
  bool time_free = false;          // H = 0 (3.20); else (3.28), H an unknown constant
  bool burn_at_departure = false;  // sigma(a) = threshold replaces H = 0 (the departure-coast symmetry)
};
transfer_shape shape_of(const orbit_transfer_problem& pb);
// The departure orbit, or the osculating orbit of a fixed departure point.
orbit_spec departure_orbit(const orbit_transfer_problem& pb);
// The state (mu = 1) on the orbit of angular momentum k and eccentricity e at true anomaly f
// (theta = 0), and its derivative in f: r = k^2 / (1 + e cos f), u_r = e sin f / k, u_theta =
// (1 + e cos f) / k (eqs. 7.10-7.13 with Z = 1/k).
vec5 orbit_point(double e, double k, double f, vec5* d_df = nullptr);

// One burn (full thrust) of the solution.
struct burn {
  double start = 0.0, end = 0.0;
  double delta_v = 0.0;  // c ln(mu(end) / mu(start)) = int a mu dt (the thrust acceleration)
};

// The necessary conditions, checked on the solution.
struct transfer_checks {
  Eigen::VectorXd boundary_residuals;  // the shooting equations (terminal, transversality)
  double hamiltonian = 0.0;            // H (engine form); 0 when the duration is free
  double hamiltonian_drift = 0.0;      // max |H(t) - H(0)|
  double lambda_theta = 0.0;           // the isoperimetric constant (0 when the angle is free)
  double max_condition_violation = 0.0;  // sign of Hbar_1 against the throttle applied, max over
                                         // the step points of the distance into the wrong side
  // The same between the step points as well (solve::dense_max_condition_violation: a cubic
  // Hermite model of z over each step of the evidence propagation, its error bounded at the
  // midpoint, Brent at each local extremum of sigma): a burn or coast the extremal misses within
  // one step. Above 1e-9 the solution is not optimal.
  double dense_max_condition_violation = 0.0;
  double switching_residual = 0.0;       // max |sigma - l1| at the switches
  double departure_switching = 0.0;      // sigma(a) - l1 (0 when imposed, see above)
};

struct orbit_transfer_solution {
  solve::summary summary;
  double final_mass = 0.0;   // M(b) / M*, departure mass 1
  double delta_v = 0.0;      // c ln(M(a) / M(b))
  double cost = 0.0;         // fuel: propellant 1 - final_mass; energy: (1/2) int |u|^2 dt
  double duration = 0.0;     // t(b) - t(a)
  double polar_angle = 0.0;  // theta(b) - theta(a)
  double departure_true_anomaly = 0.0;  // of the departure point on initial_orbit (0 on a circle)
  double impulsive_delta_v = 0.0;  // the two-impulse apse-to-apse transfer of the start
  std::vector<burn> burns;           // thrust arcs (|u| > 0)
  std::vector<burn> saturated_arcs;  // arcs at |u| = a (the burns themselves for fuel)
  std::vector<double> switch_times;
  transfer_checks checks;
  vec5 x0 = vec5::Zero();        // departure state
  vec5 costate0 = vec5::Zero();  // engine costate p(a)
  solve::extremal<10> extremal;  // dense state and costate, z = [x; p]
  std::vector<std::string> stages;
};

// Solves the problem (fuel or energy) by the indirect engine with the automatic start described
// above.
// Numerical failure is a status with a reason.
struct orbit_transfer_options {
  // Fuel: skip the impulsive start and the thrust homotopy, start by the energy-to-fuel homotopy
  // (to compare the two routes on one problem).
  bool energy_homotopy_only = false;
  // Fuel: skip the shots from the impulsive start at a, start by the thrust continuation from a0
  // (to compare the routes on one problem).
  bool thrust_continuation_only = false;
};
orbit_transfer_solution solve_orbit_transfer(const orbit_transfer_problem& problem,
                                             const orbit_transfer_options& options = {});

// Closed forms for the impulsive limit (vis-viva; used for the start and reported, and checked
// against an independent computation in the tests).
// Hohmann transfer between circles r1, r2: the sum of the two tangential impulses.
double hohmann_delta_v(double r1, double r2);
// The two tangential impulses of the apse-to-apse transfer from radius r_dep on the departure
// orbit (an apse of it) to radius r_arr on the target orbit (an apse of it).
struct impulsive_transfer {
  double r_dep = 0.0, r_arr = 0.0;  // apses of the transfer ellipse
  double dv1 = 0.0, dv2 = 0.0;      // magnitudes of the impulses
  double transfer_time = 0.0;       // half the transfer ellipse's period
  bool raising = true;              // r_arr > r_dep: prograde impulses
};
impulsive_transfer apse_to_apse(const orbit_spec& from, const orbit_spec& to);

// The primer vector of the impulsive transfer along its ellipse (eccentricity e, pericentre at
// f = 0), seed multipliers (lambda_r, lambda_u_r, lambda_u_theta) at true anomaly f for the
// ellipse of angular momentum k = 1 / Z: eqs. (7.28) and (7.2) with P0 = e/2, R0 = (e^2 - 2)/2.
Eigen::Vector3d hohmann_primer(double e, double k, double f);

// The finite-burn start the impulsive transfer from `from` to `to` gives a rocket of acceleration
// factor a and exhaust velocity c (the automatic start above; also used by
// formulation_shooting.hpp): the impulses inflated by `margin` (finite burns lose delta-v to
// gravity), the burn durations from the mass they spend (1/mu linear in time), and the primer of
// eq. (7.28) at the departure apse carried back along the departure orbit by half the first burn
// (integrate_coast), where the first burn starts, centred on the impulse.
struct impulsive_burn_start {
  impulsive_transfer transfer;
  double first_burn = 0.0, second_burn = 0.0;  // durations t1, t2
  double final_mass = 0.0;                     // M(b) / M(a) after the inflated impulses
  double duration = 0.0;  // half the transfer ellipse's period plus half the two burns
  double apse_true_anomaly = 0.0;  // of the departure apse on `from` (0 raising, pi lowering)
  // The start of the first burn on `from` (theta = 0 at the apse, mu = 1): (lambda_r,
  // lambda_u_r, lambda_u_theta) the carried primer scaled to |lambda_u| = M(b) / c (the switching
  // threshold there), lambda_theta = 0, lambda_mu by the costate's scale (below).
  polar_point start;
};
// The mass multiplier at the start: the engine's p_mu = 1 - M(b) (this solver's Lagrange form) or
// the seed's Mayer lambda_mu = -M(b) (J = -M(b)); the others are the same in both scales.
enum class costate_scale { engine, mayer };
impulsive_burn_start impulsive_burn(const orbit_spec& from, const orbit_spec& to, double a, double c,
                                    double margin, costate_scale scale);

// The high-thrust limit: the same problem solved for each acceleration factor.
struct high_thrust_row {
  double a = 0.0;
  solve::status status = solve::status::not_converged;
  double delta_v = 0.0;
  double final_mass = 0.0;
  int burns = 0;
  double duration = 0.0;
};
std::vector<high_thrust_row> high_thrust_table(const orbit_transfer_problem& problem,
                                               const std::vector<double>& a_values);

}  // namespace primer::thrust
