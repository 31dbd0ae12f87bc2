// The nonlinear satellite with reaction wheels (seed 000 section 2.2): the linear time-optimal
// wheel controls of Fig. 2.4's state (c = 0.1, k = 1) solved and applied open loop to the
// nine-state plant, and the propagation alone; minimum energy (T = 2) likewise; the closed loops
// (time-optimal, and minimum energy with T = 3) on the nonlinear plant at h = 0.05.
#include <benchmark/benchmark.h>

#include "primer/attitude/wheels_nonlinear.hpp"

namespace {

namespace att = primer::attitude;

att::vec6 figure_2_4_state() {
  att::vec6 x0;
  x0 << 0.074, 0.013, 0.134, -0.007, 0.100, 0.000;
  return x0;
}

att::wheeled_body plant() {
  att::wheeled_body p;
  p.body.orbit.c = 0.1;
  return p;
}

// Solve (roll/yaw and pitch wheel time-optimal) and propagate.
void BM_WheelsOpenLoopTime(benchmark::State& state) {
  const auto p = plant();
  const auto x0 = figure_2_4_state();
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_open_loop(p, x0, att::wheels_criterion::time).response.miss);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsOpenLoopTime)->Unit(benchmark::kMicrosecond);

// The propagation of the solved control alone.
void BM_WheelsPlantPropagation(benchmark::State& state) {
  const auto p = plant();
  const auto x0 = figure_2_4_state();
  const auto sol = att::wheels_open_loop(p, x0, att::wheels_criterion::time);
  for (auto _ : state) benchmark::DoNotOptimize(att::apply_open_loop(p, x0, sol.program).miss);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsPlantPropagation)->Unit(benchmark::kMicrosecond);

// Minimum energy over T = 2 from rest in inertial space (eq. 2.18), solve and propagate.
void BM_WheelsOpenLoopEnergy(benchmark::State& state) {
  const auto p = plant();
  att::vec6 x0;
  x0 << 0.1, 0.1 * 0.08, 0.08, -0.1 * 0.1, 0.12, 0.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(att::wheels_open_loop(p, x0, att::wheels_criterion::energy, 2.0).response.miss);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsOpenLoopEnergy)->Unit(benchmark::kMillisecond);

// The receding-horizon loops from Fig. 2.4's state to 1e-6, h = 0.05.
att::closed_loop_options loop_options() {
  att::closed_loop_options o;
  o.sample_period = 0.05;
  return o;
}

void BM_WheelsClosedLoopTime(benchmark::State& state) {
  const auto p = plant();
  const auto x0 = figure_2_4_state();
  const auto o = loop_options();
  int solves = 0;
  for (auto _ : state) {
    const auto r = att::closed_loop_wheels_time_optimal(p, x0, o);
    solves = r.solves;
    benchmark::DoNotOptimize(r.time);
  }
  state.counters["solves"] = solves;
}
BENCHMARK(BM_WheelsClosedLoopTime)->Unit(benchmark::kMillisecond);

// Minimum energy with T = 3: 60 re-solves of eq. (2.21) over T - tau (nonsaturating roll/yaw, an
// 10 x 10 exponential per voltage evaluation).
void BM_WheelsClosedLoopEnergy(benchmark::State& state) {
  const auto p = plant();
  const auto x0 = figure_2_4_state();
  const auto o = loop_options();
  int solves = 0;
  for (auto _ : state) {
    const auto r = att::closed_loop_wheels_min_energy(p, x0, 3.0, o);
    solves = r.solves;
    benchmark::DoNotOptimize(r.energy);
  }
  state.counters["solves"] = solves;
}
BENCHMARK(BM_WheelsClosedLoopEnergy)->Unit(benchmark::kMillisecond);

}  // namespace
