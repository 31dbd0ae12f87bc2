// The nonlinear satellite with reaction wheels (seed 000 section 2.2): the linear time-optimal
// wheel controls of Fig. 2.4's state (c = 0.1, k = 1) solved and applied open loop to the
// nine-state plant, and the propagation alone; minimum energy (T = 2) likewise.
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

}  // namespace
