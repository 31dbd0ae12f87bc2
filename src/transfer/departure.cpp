#include "primer/transfer/departure.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace primer::transfer {

namespace {

// a reduced to [0, period).
double wrap(double a, double period) {
  const double w = std::fmod(a, period);
  return w < 0.0 ? w + period : w;
}

}  // namespace

periodic_minimum minimise_periodic(const std::function<double(double)>& f, double period,
                                   const periodic_search_options& opt) {
  require_finite("minimise_periodic", "period", period);
  if (!(period > 0.0)) throw_input_error("minimise_periodic", "period", "> 0", period);
  if (opt.scan_points < 8)
    throw_input_error("minimise_periodic", "scan_points", ">= 8", opt.scan_points);
  const int s = opt.scan_points;
  const double h = period / s;
  std::vector<double> v(s);
  periodic_minimum out;
  for (int i = 0; i < s; ++i) v[i] = f(i * h);
  out.evaluations = s;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const int best_scan = static_cast<int>(lo - v.begin());
  out.argument = best_scan * h;
  out.value = *lo;
  if (*hi - *lo <= opt.flat_tolerance * std::abs(*hi)) {
    out.flat = true;
    return out;
  }
  for (int i = 0; i < s; ++i) {
    const double prev = v[(i + s - 1) % s], next = v[(i + 1) % s];
    if (!(v[i] <= prev && v[i] < next)) continue;
    ++out.local_minima;
    std::uintmax_t iters = 100;
    const double centre = i * h;
    auto shifted = [&](double t) { return f(wrap(t, period)); };
    const auto m =
        boost::math::tools::brent_find_minima(shifted, centre - h, centre + h, opt.bits, iters);
    out.evaluations += static_cast<int>(iters);
    out.candidates.push_back(wrap(m.first, period));
    out.candidate_values.push_back(m.second);
    if (m.second < out.value) {
      out.value = m.second;
      out.argument = wrap(m.first, period);
    }
  }
  return out;
}

departure_result optimal_departure(const rotating_frame_problem& pb,
                                   const departure_options& options, const lq_options& opt) {
  const auto start = std::chrono::steady_clock::now();
  const auto& search = options.search;
  pb.validate();
  rotating_frame_problem trial = pb;
  constexpr double period = 2.0 * std::numbers::pi;
  std::optional<transition_table<rotating_frame_in_plane>> in_table;
  std::optional<transition_table<rotating_frame_out_of_plane>> out_table;
  if (options.sweep) {
    in_table.emplace(rotating_frame_in_plane{pb.eps}, 0.0, period + pb.T, opt.integration);
    if (pb.alpha != 0.0)
      out_table.emplace(rotating_frame_out_of_plane{pb.eps}, 0.0, period + pb.T, opt.integration);
  }
  auto cost = [&](double tau0) {
    trial.tau0 = tau0;
    if (!options.sweep) return rotating_frame_cost(trial, opt);
    const auto in = solve_lq_core(*in_table, in_plane_lq_problem(trial), opt);
    double j =
        in.status == solve::status::optimal ? in.cost : std::numeric_limits<double>::infinity();
    if (out_table) {
      const auto out = solve_lq_core(*out_table, out_of_plane_lq_problem(trial), opt);
      j +=
          out.status == solve::status::optimal ? out.cost : std::numeric_limits<double>::infinity();
    }
    return j;
  };
  const periodic_minimum m = minimise_periodic(cost, period, search);
  departure_result res;
  res.tau0 = m.argument;
  res.local_minima = m.local_minima;
  res.evaluations = m.evaluations;
  res.flat = m.flat;
  trial.tau0 = m.argument;
  res.solution = solve_rotating_frame(trial, opt);
  res.cost = res.solution.cost;
  res.summary = res.solution.summary;
  res.summary.evaluations = m.evaluations;
  if (res.summary.status == solve::status::optimal)
    res.summary.reason = m.flat
                             ? "J is independent of tau0 (flat scan); tau0 is the scan's best point"
                             : "global minimum over tau0 of " + std::to_string(m.local_minima) +
                                   " local minima of a " + std::to_string(search.scan_points) +
                                   "-point scan, each refined by Brent's method";
  res.summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

// The linear J's search, shared by both departures.
periodic_minimum linear_search(const nonlinear_problem& pb, const transfer_departure_options& o,
                               transfer_departure_result& res) {
  pb.validate();
  if (o.candidates < 1) throw_input_error("optimal_departure", "candidates", ">= 1", o.candidates);
  nonlinear_problem trial = pb;
  auto cost = [&](double tau0) {
    trial.tau0 = tau0;
    const elliptic_linear_solution s = solve_elliptic_linear(trial, false);
    return s.summary.status == solve::status::optimal ? s.cost
                                                      : std::numeric_limits<double>::infinity();
  };
  const periodic_minimum m = minimise_periodic(cost, two_pi, o.search);
  res.linear_tau0 = m.argument;
  res.linear_cost = m.value;
  res.local_minima = m.local_minima;
  res.linear_evaluations = m.evaluations;
  res.flat = m.flat;
  return m;
}

double elapsed(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

elliptic_linear_departure_result elliptic_linear_departure(const nonlinear_problem& pb,
                                                           const transfer_departure_options& o) {
  const auto start = std::chrono::steady_clock::now();
  elliptic_linear_departure_result res;
  const periodic_minimum m = linear_search(pb, o, res);
  nonlinear_problem at = pb;
  at.tau0 = m.argument;
  res.solution = solve_elliptic_linear(at);
  res.tau0 = m.argument;
  res.cost = res.solution.cost;
  res.summary = res.solution.summary;
  res.summary.evaluations = m.evaluations;
  if (res.summary.status == solve::status::optimal)
    res.summary.reason += m.flat ? "; J independent of tau0 (flat scan), tau0 the scan's best point"
                                 : "; tau0 the global minimum over " +
                                       std::to_string(m.local_minima) + " local minima of a " +
                                       std::to_string(o.search.scan_points) + "-point scan";
  res.summary.wall_time = elapsed(start);
  return res;
}

nonlinear_departure_result nonlinear_departure(const nonlinear_problem& pb,
                                               const transfer_departure_options& o) {
  const auto start = std::chrono::steady_clock::now();
  nonlinear_departure_result res;
  const periodic_minimum m = linear_search(pb, o, res);
  constexpr double inf = std::numeric_limits<double>::infinity();
  nonlinear_problem trial = pb;
  std::optional<nonlinear_solution> best;
  auto solve_at = [&](double tau0) {
    trial.tau0 = wrap(tau0, two_pi);
    nonlinear_solution s = solve_nonlinear(trial, o.solver);
    ++res.nonlinear_solves;
    const bool ok = s.summary.status == solve::status::optimal;
    const double j = ok ? s.cost : inf;
    if (ok && (!best || j < best->cost)) best = std::move(s);
    return j;
  };
  // The candidates: the linear minima by increasing linear J (the scan's best when flat).
  std::vector<std::pair<double, double>> linear;
  for (std::size_t k = 0; k < m.candidates.size(); ++k)
    linear.emplace_back(m.candidate_values[k], m.candidates[k]);
  if (linear.empty()) linear.emplace_back(m.value, m.argument);
  std::sort(linear.begin(), linear.end());
  if (static_cast<int>(linear.size()) > o.candidates) linear.resize(o.candidates);
  std::vector<double> half_width;  // of each candidate's Brent bracket
  for (const auto& [jl, t] : linear) {
    res.candidates.push_back(t);
    res.candidate_costs.push_back(solve_at(t));
    half_width.push_back(two_pi / o.search.scan_points);
  }
  // The nonlinear scan, for minima of the nonlinear J away from the linear ones. Skipped only
  // when the nonlinear J cannot depend on tau0: circular initial orbit, circular coplanar target
  // orbit (a shift of tau0 is a rotation of the whole problem). A flat linear J is not enough:
  // over whole revolutions the Tschauner-Hempel J of a change of a is flat in tau0 for any e0
  // (docs/SEEDS.md, "Whole revolutions") while the nonlinear one is not (T = 2 pi, lambda = 0.45,
  // eps0 = 0.4: J 0.053 at tau0 = 3.67, 0.0097 at 0).
  const auto& o0 = pb.initial_orbit;
  const auto& of = pb.target_orbit;
  const bool symmetric = pb.target == transfer_target::orbit && o0.e == 0.0 && of.e == 0.0 &&
                         of.i == o0.i && (o0.i == 0.0 || of.raan == o0.raan);
  if (!symmetric)
    for (int k = 0; k < o.nonlinear_scan; ++k) {
      const double t = two_pi * k / o.nonlinear_scan;
      res.candidates.push_back(t);
      res.candidate_costs.push_back(solve_at(t));
      half_width.push_back(two_pi / o.nonlinear_scan);
    }
  const double best_candidate =
      *std::min_element(res.candidate_costs.begin(), res.candidate_costs.end());
  // Brent on the nonlinear J from each candidate within the margin (none in the symmetric case).
  // A scan point is refined only where the scan has a local minimum
  // (not above either neighbour), so that two neighbours of one minimum do not both walk to it.
  const std::size_t first_scan = linear.size();
  auto scan_local_minimum = [&](std::size_t k) {
    if (k < first_scan) return true;
    const std::size_t n = res.candidates.size() - first_scan, i = k - first_scan;
    const double j = res.candidate_costs[k];
    return j <= res.candidate_costs[first_scan + (i + n - 1) % n] &&
           j <= res.candidate_costs[first_scan + (i + 1) % n];
  };
  if (!symmetric && std::isfinite(best_candidate)) {
    for (std::size_t k = 0; k < res.candidates.size(); ++k) {
      if (!(res.candidate_costs[k] <= best_candidate * (1.0 + o.refine_margin))) continue;
      if (k < first_scan && m.flat) continue;  // a flat linear J's "minimum" is arbitrary
      if (!scan_local_minimum(k)) continue;
      const double h = half_width[k];
      double centre = res.candidates[k];
      for (int walk = 0; walk < 5; ++walk) {
        std::uintmax_t iters = 60;
        const auto r = boost::math::tools::brent_find_minima(solve_at, centre - h, centre + h,
                                                             o.bits, iters);
        const bool at_edge = std::abs(std::abs(r.first - centre) - h) < 1e-3 * h;
        centre = r.first;
        if (!at_edge) break;
      }
    }
  }
  if (best) {
    res.solution = std::move(*best);
  } else {
    trial.tau0 = m.argument;
    res.solution = solve_nonlinear(trial, o.solver);
    ++res.nonlinear_solves;
  }
  res.tau0 = res.solution.tau0;
  res.cost = res.solution.summary.status == solve::status::optimal ? res.solution.cost : inf;
  res.summary = res.solution.summary;
  if (res.summary.status == solve::status::optimal)
    res.summary.reason += "; tau0 the best of " + std::to_string(linear.size()) +
                          " minima of the linear J and " + std::to_string(res.candidates.size() - linear.size()) +
                          " evenly spaced departures, refined by Brent's method on the nonlinear J (" +
                          std::to_string(res.nonlinear_solves) + " nonlinear solves)";
  else
    res.summary.reason = "no nonlinear solve of the departure search converged (" +
                         std::to_string(res.nonlinear_solves) + " tried): " + res.summary.reason;
  res.summary.wall_time = elapsed(start);
  return res;
}

}  // namespace primer::transfer
