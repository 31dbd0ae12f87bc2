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
  std::vector<double> candidates;  // the refined local minima (arguments)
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

}  // namespace primer::transfer
