// The nonlinear Mars-to-Earth orbit transfer (transfer/nonlinear.hpp) including its automatic
// initialisation (issue 4 target: <= 20 ms), and its parts: the linear (Tschauner-Hempel) start
// alone. Cases of seed 000 section 3.10c: T = 90 days 3-D (Fig. 3.19), 180 days planar with the
// Earth circular (Fig. 3.20). The Tschauner-Hempel model on its own (solve_elliptic_linear) and
// the optimal departure (transfer/departure.hpp; issue 4 target for the linear models <= 5 ms)
// for it and for the nonlinear model.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>

#include "primer/transfer/bodies.hpp"
#include "primer/transfer/departure.hpp"
#include "primer/transfer/nonlinear.hpp"

namespace {

using namespace primer::transfer;

nonlinear_problem problem(double days, bool three_d, double tau0) {
  mars_earth_setup s;
  s.T = days_to_tau(days, mars);
  s.tau0 = tau0;
  s.three_d = three_d;
  s.circular_earth = !three_d;
  return mars_earth_problem(s);
}

void bm_mars_earth_orbit(benchmark::State& state) {
  const double days = static_cast<double>(state.range(0));
  const bool three_d = state.range(1) != 0;
  const nonlinear_problem pb = problem(days, three_d, 2.0);
  int iterations = 0;
  for (auto _ : state) {
    const auto s = solve_nonlinear(pb);
    if (s.summary.status != primer::solve::status::optimal) state.SkipWithError("not optimal");
    iterations = s.summary.iterations;
    benchmark::DoNotOptimize(s.cost);
  }
  state.counters["jacobians"] = iterations;
}
BENCHMARK(bm_mars_earth_orbit)->Args({90, 1})->Args({180, 0})->Args({180, 1})
    ->Unit(benchmark::kMillisecond);

// Argument 1: linear_trust = infinity, the linear start trusted whatever its extremal's J (the
// solve before solve_nonlinear compared starts); 0: the default.
nonlinear_options trust_options(bool trusting) {
  nonlinear_options o;
  if (trusting) o.linear_trust = std::numeric_limits<double>::infinity();
  return o;
}

void bm_mars_earth_rendezvous(benchmark::State& state) {
  nonlinear_problem pb = problem(180.0, true, 2.0);
  const auto orbit = solve_nonlinear(pb);
  pb.target = transfer_target::rendezvous;
  const double n_t = std::pow(pb.target_orbit.a / pb.initial_orbit.a, -1.5);
  pb.target_phase = orbit.arrival_mean_anomaly + 0.3 - n_t * (pb.tau0 + pb.T);
  const nonlinear_options opt = trust_options(state.range(0) != 0);
  std::size_t starts = 0;
  for (auto _ : state) {
    const auto s = solve_nonlinear(pb, opt);
    if (s.summary.status != primer::solve::status::optimal) state.SkipWithError("not optimal");
    starts = s.extremals.size();
    benchmark::DoNotOptimize(s.cost);
  }
  state.counters["starts"] = static_cast<double>(starts);
}
BENCHMARK(bm_mars_earth_rendezvous)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void bm_linear_start(benchmark::State& state) {
  const nonlinear_problem pb = problem(180.0, true, 2.0);
  for (auto _ : state) benchmark::DoNotOptimize(solve_linear_start(pb).cost);
}
BENCHMARK(bm_linear_start)->Unit(benchmark::kMicrosecond);

void bm_elliptic_linear(benchmark::State& state) {
  const nonlinear_problem pb = problem(static_cast<double>(state.range(0)), true, 2.0);
  for (auto _ : state) {
    const auto s = solve_elliptic_linear(pb);
    if (s.summary.status != primer::solve::status::optimal) state.SkipWithError("not optimal");
    benchmark::DoNotOptimize(s.cost);
  }
}
BENCHMARK(bm_elliptic_linear)->Arg(90)->Arg(180)->Unit(benchmark::kMicrosecond);

void bm_elliptic_linear_departure(benchmark::State& state) {
  const nonlinear_problem pb = problem(static_cast<double>(state.range(0)), true, 0.0);
  int evaluations = 0;
  for (auto _ : state) {
    const auto d = elliptic_linear_departure(pb);
    if (d.summary.status != primer::solve::status::optimal) state.SkipWithError("not optimal");
    evaluations = d.linear_evaluations;
    benchmark::DoNotOptimize(d.cost);
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(bm_elliptic_linear_departure)->Arg(90)->Arg(180)->Unit(benchmark::kMillisecond);

void bm_nonlinear_departure(benchmark::State& state) {
  const nonlinear_problem pb = problem(static_cast<double>(state.range(0)), true, 0.0);
  transfer_departure_options o;
  o.solver = trust_options(state.range(1) != 0);
  int solves = 0;
  for (auto _ : state) {
    const auto d = nonlinear_departure(pb, o);
    if (d.summary.status != primer::solve::status::optimal) state.SkipWithError("not optimal");
    solves = d.nonlinear_solves;
    benchmark::DoNotOptimize(d.cost);
  }
  state.counters["nonlinear_solves"] = solves;
}
BENCHMARK(bm_nonlinear_departure)->Args({90, 0})->Args({180, 0})->Args({90, 1})->Args({180, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
