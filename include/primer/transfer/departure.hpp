#pragma once
// The optimal departure: the global minimum of J over tau0 in [0, 2 pi) (J is 2 pi-periodic in
// tau0, tau0 being the mean anomaly at departure; seed 000_1a232b0191bd1e3e.txt section 3.4: "we
// directly calculate the cost function J for various values of tau0").
//
// Method: a uniform scan of the period, then Brent's method (Boost.Math brent_find_minima) on the
// bracket [t_{i-1}, t_{i+1}] of every local minimum of the cyclic scan, keeping the best. A scan of
// s points resolves every minimum of a function whose Fourier content stops below harmonic s/4
// (two points per half-period of the highest harmonic between neighbouring extrema); J(tau0) of
// the rotating-frame model has harmonics of order k weighted by eps^k (eq. 3.11 is linear in
// cos tau, sin tau), so the default 48 points leave a margin of 12 harmonics. Brent locates each
// minimum to about sqrt(machine epsilon) in tau0 (its limit; J itself is then exact to rounding).
#include <functional>
#include <vector>

#include "primer/transfer/nonlinear.hpp"
#include "primer/transfer/rotating_frame.hpp"

namespace primer::transfer {

struct periodic_search_options {
  int scan_points = 48;  // >= 8
  int bits = 26;         // Brent precision (at most half the mantissa: 26 for double)
  // A scan whose spread max - min is within this times |max| counts as flat: every argument is
  // optimal (e.g. T = 2 n pi at eps = 0), reported as flat with the scan's best point.
  double flat_tolerance = 1e-11;
};

struct periodic_minimum {
  double argument = 0.0;  // in [0, period)
  double value = 0.0;
  int local_minima = 0;  // local minima of the cyclic scan, each refined by Brent
  int evaluations = 0;
  bool flat = false;
  std::vector<double> candidates;        // the refined local minima (arguments)
  std::vector<double> candidate_values;  // f at each
};

// Global minimum of a period-periodic f; throws primer::input_error for period <= 0 or fewer than
// 8 scan points.
periodic_minimum minimise_periodic(const std::function<double(double)>& f, double period,
                                   const periodic_search_options& opt = {});

struct departure_result {
  solve::summary summary;
  double tau0 = 0.0;  // optimal departure in [0, 2 pi)
  double cost = 0.0;  // J at tau0
  int local_minima = 0;
  int evaluations = 0;
  bool flat = false;                 // J independent of tau0 to the flat tolerance
  rotating_frame_solution solution;  // the full solution at tau0
};

struct departure_options {
  periodic_search_options search;
  // Evaluate J(tau0) on a transition table of [0, 2 pi + T] (lq.hpp: one integration for all
  // tau0) instead of one integration per trial; the solution at the optimum is always solved
  // directly. The table's J is accurate to about 1e-9 relative (short T), so the optimum's
  // location, about sqrt of that relative to J's curvature; off: each trial solved directly.
  bool sweep = true;
};

// The transfer pb with its tau0 replaced by the global minimiser of J over [0, 2 pi).
departure_result optimal_departure(const rotating_frame_problem& pb,
                                   const departure_options& options = {},
                                   const lq_options& opt = {});

// The optimal departure of a transfer between two orbits (nonlinear.hpp's problem), for the
// Tschauner-Hempel model and for the nonlinear one. J(tau0) is 2 pi-periodic (tau0 the initial
// orbit's mean anomaly; the target's phase, for a rendezvous, is fixed at tau = 0, so the
// rendezvous J is periodic only when the body's mean motion is commensurate; the search is then
// over one period of the initial orbit's tau0 all the same).
//
// Linear (elliptic_linear_departure): minimise_periodic on solve_elliptic_linear's J (no check
// propagation), then solve_elliptic_linear at the optimum.
//
// Nonlinear (nonlinear_departure): each nonlinear J costs a shooting solve, so the linear J (the
// same solve_elliptic_linear J) locates the candidates: minimise_periodic on it, then a nonlinear solve at the `candidates`
// best of its local minima, then Brent's method on the nonlinear J (each evaluation a
// solve_nonlinear) from every candidate whose nonlinear J is within refine_margin of the best, on
// the bracket of one scan spacing either side; a minimum at a bracket end moves the bracket there
// (at most 4 times). A failed nonlinear solve counts as J = +inf. So that a nonlinear minimum with
// no linear minimum near it is found too, the nonlinear J is also solved at `nonlinear_scan`
// evenly spaced tau0 (k 2 pi / nonlinear_scan), each a candidate refined like the others on the
// bracket of its own spacing either side. The scan and Brent are skipped only when the nonlinear
// J cannot depend on tau0 (circular initial orbit, circular coplanar target orbit); a flat linear
// J is not enough (over whole revolutions the Tschauner-Hempel J of a change of a is flat for any
// e0, the nonlinear one is not), and a flat linear J's minimum is then not refined. Simplification
// left: a nonlinear minimum narrower than that spacing and away from every linear minimum can
// still be missed.
struct transfer_departure_options {
  periodic_search_options search;  // the scan of the linear J
  int candidates = 3;              // nonlinear: solves at the best linear minima, >= 1
  int nonlinear_scan = 8;          // nonlinear: solves at evenly spaced tau0 as well, >= 0
  double refine_margin = 0.05;     // nonlinear: refine candidates within this of the best J
  int bits = 20;                   // nonlinear Brent: tau0 to about 2^(1 - bits)
  nonlinear_options solver;  // the nonlinear solves
};

struct transfer_departure_result {
  solve::summary summary;  // of the solution at tau0, with the search's evaluations
  double tau0 = 0.0;       // the optimum, in [0, 2 pi)
  double cost = 0.0;       // J there
  double linear_tau0 = 0.0, linear_cost = 0.0;  // the linear J's global minimum
  int local_minima = 0;                         // of the linear J's scan
  int linear_evaluations = 0;                   // linear J evaluations
  int nonlinear_solves = 0;                     // nonlinear: solve_nonlinear calls
  bool flat = false;                            // the linear J independent of tau0
  std::vector<double> candidates;        // nonlinear: the tau0 solved as candidates (the linear
                                         // minima, then the nonlinear scan's points)
  std::vector<double> candidate_costs;   // their nonlinear J (+inf: failed)
};

struct elliptic_linear_departure_result : transfer_departure_result {
  elliptic_linear_solution solution;
};
struct nonlinear_departure_result : transfer_departure_result {
  nonlinear_solution solution;
};

// Both throw primer::input_error for bad input (pb.tau0 is ignored).
elliptic_linear_departure_result elliptic_linear_departure(
    const nonlinear_problem& pb, const transfer_departure_options& options = {});
nonlinear_departure_result nonlinear_departure(const nonlinear_problem& pb,
                                               const transfer_departure_options& options = {});

}  // namespace primer::transfer
