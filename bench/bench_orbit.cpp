// Throughput of Kepler's equation and of analytic two-body propagation. "per_item" is the time
// per solve or per propagation.
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "primer/orbit/elements.hpp"
#include "primer/orbit/kepler.hpp"
#include "primer/orbit/propagate.hpp"

namespace {

using namespace primer::orbit;
constexpr double pi = std::numbers::pi;
constexpr int batch = 4096;

void report(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * batch);
  state.counters["per_item"] = benchmark::Counter(
      batch, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// M uniform over four revolutions, e drawn from the given set.
void solve_kepler_batch(benchmark::State& state, std::vector<double> eccentricities) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> m(-4 * pi, 4 * pi);
  std::uniform_int_distribution<std::size_t> pick(0, eccentricities.size() - 1);
  std::vector<std::pair<double, double>> inputs(batch);
  for (auto& [mean_anomaly, e] : inputs) {
    mean_anomaly = m(rng);
    e = eccentricities[pick(rng)];
  }
  for (auto _ : state) {
    for (const auto& [mean_anomaly, e] : inputs) {
      benchmark::DoNotOptimize(solve_kepler(mean_anomaly, e));
    }
  }
  report(state);
}
BENCHMARK_CAPTURE(solve_kepler_batch, e_spread, {0.0, 0.1, 0.5, 0.9, 0.99});
BENCHMARK_CAPTURE(solve_kepler_batch, e_0_99, {0.99});
BENCHMARK_CAPTURE(solve_kepler_batch, e_1_minus_1e_9, {1 - 1e-9});

// Random elliptic states, e in [0, 0.95], over up to ten periods either way.
template <class State>
void propagate_batch(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::pair<State, double>> inputs;
  for (int k = 0; k < batch; ++k) {
    constexpr bool spatial = std::is_same_v<State, state3>;
    const elements3 el{1 + unit(rng),      0.95 * unit(rng),   spatial ? pi * unit(rng) : 0,
                       2 * pi * unit(rng), 2 * pi * unit(rng), 2 * pi * unit(rng)};
    const state3 s = to_state(el, 1.0);
    const double dt = (2 * unit(rng) - 1) * 10 * period(el.a, 1.0);
    if constexpr (spatial) {
      inputs.emplace_back(s, dt);
    } else {
      inputs.emplace_back(state2{s.r.head<2>(), s.v.head<2>()}, dt);
    }
  }
  for (auto _ : state) {
    for (const auto& [start, dt] : inputs) benchmark::DoNotOptimize(propagate(start, dt, 1.0));
  }
  report(state);
}
BENCHMARK_TEMPLATE(propagate_batch, state2);
BENCHMARK_TEMPLATE(propagate_batch, state3);

}  // namespace
