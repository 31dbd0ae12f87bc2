#include "primer/transfer/departure.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace primer::transfer {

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
  auto wrap = [period](double a) {
    const double w = std::fmod(a, period);
    return w < 0.0 ? w + period : w;
  };
  for (int i = 0; i < s; ++i) {
    const double prev = v[(i + s - 1) % s], next = v[(i + 1) % s];
    if (!(v[i] <= prev && v[i] < next)) continue;
    ++out.local_minima;
    std::uintmax_t iters = 100;
    const double centre = i * h;
    auto shifted = [&](double t) { return f(wrap(t)); };
    const auto m =
        boost::math::tools::brent_find_minima(shifted, centre - h, centre + h, opt.bits, iters);
    out.evaluations += static_cast<int>(iters);
    out.candidates.push_back(wrap(m.first));
    if (m.second < out.value) {
      out.value = m.second;
      out.argument = wrap(m.first);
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

}  // namespace primer::transfer
