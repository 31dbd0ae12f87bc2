// The nonlinear attitude plant (seed 000 eqs. 1.4, 1.6): propagation of the open-loop
// time-optimal manoeuvre of Fig. 1.9 (c = 0.1, circular orbit, and a Kepler orbit e = 0.1 with
// gravity gradient and general inertia), and one receding-horizon closed-loop run from the same
// initial state to 1e-6; the fuel closed loop from Fig. 1.14's state.
#include <benchmark/benchmark.h>

#include "primer/attitude/nonlinear.hpp"

namespace {

namespace att = primer::attitude;

att::vec6 figure_1_9_state() {
  att::vec6 x0;
  x0 << 0.087, 0, 0.099, 0, 0.090, 0;
  return x0;
}

att::rigid_body circular_body() {
  att::rigid_body b;
  b.orbit.c = 0.1;
  return b;
}

att::rigid_body elliptic_body() {
  att::rigid_body b;
  b.inertia_b = 1.2;
  b.inertia_c = 0.9;
  b.gravity_gradient = true;
  b.orbit = {att::orbit_rate_model::kepler, 0.1, 0.1, 0.0};
  return b;
}

// One propagation of the Fig. 1.9 open-loop time-optimal control (arcs merged beforehand).
void BM_NonlinearOpenLoop(benchmark::State& state, const att::rigid_body& body) {
  const auto x0 = figure_1_9_state();
  const auto lin = att::linear_time_optimal_control(x0, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(att::apply_open_loop(body, x0, lin.arcs).miss);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_NonlinearOpenLoop, circular, circular_body())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_NonlinearOpenLoop, kepler_asymmetric, elliptic_body())->Unit(benchmark::kMicrosecond);

// One closed-loop run from Fig. 1.9's state to 1e-6 (h = 0.05).
void BM_NonlinearClosedLoop(benchmark::State& state, const att::rigid_body& body) {
  const auto x0 = figure_1_9_state();
  for (auto _ : state) benchmark::DoNotOptimize(att::closed_loop_time_optimal(body, x0).time);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_NonlinearClosedLoop, circular, circular_body())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NonlinearClosedLoop, kepler_asymmetric, elliptic_body())->Unit(benchmark::kMillisecond);

// The same closed loop re-solving the A = B = C model (eqs. 1.9-1.10) instead of the body's own
// linearisation.
void BM_NonlinearClosedLoopSphericalModel(benchmark::State& state, const att::rigid_body& body) {
  const auto x0 = figure_1_9_state();
  att::closed_loop_options opt;
  opt.model = att::loop_model::spherical;
  for (auto _ : state) benchmark::DoNotOptimize(att::closed_loop_time_optimal(body, x0, opt).time);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_NonlinearClosedLoopSphericalModel, kepler_asymmetric, elliptic_body())->Unit(benchmark::kMillisecond);

// One linear time-optimal solve of the general-inertia linearisation (matrix-exponential flow).
void BM_GeneralLinearTimeOptimal(benchmark::State& state) {
  const auto x0 = figure_1_9_state();
  const auto body = elliptic_body();
  for (auto _ : state) benchmark::DoNotOptimize(att::linear_time_optimal_control(body, x0, 0.0).settling_time);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GeneralLinearTimeOptimal)->Unit(benchmark::kMicrosecond);

// One closed-loop FUEL run from Fig. 1.14's state (T = 1, h = 0.05) to 1e-6.
void BM_NonlinearFuelClosedLoop(benchmark::State& state) {
  att::vec6 x0;
  x0 << 0.103, 0, 0.100, 0, 0.100, 0;
  const auto body = circular_body();
  for (auto _ : state) benchmark::DoNotOptimize(att::closed_loop_fuel_optimal(body, x0, 1.0).time);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NonlinearFuelClosedLoop)->Unit(benchmark::kMillisecond);

}  // namespace
