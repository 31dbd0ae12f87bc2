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

// The asymmetric body of the general-inertia fuel tests: B/A = 1.2, C/A = 0.9, gravity gradient,
// circular orbit c = 0.1; T = 1.25 times its linear minimum settling time from Fig. 1.9's state.
att::rigid_body asymmetric_body() {
  att::rigid_body b = elliptic_body();
  b.orbit = {};
  b.orbit.c = 0.1;
  return b;
}
double asymmetric_fuel_T() {
  return 1.25 * att::linear_time_optimal_control(asymmetric_body(), figure_1_9_state(), 0.0).settling_time;
}

// One linear fuel-optimal solve, both axes: the body's own linearisation (lti_model<4, 2> and
// <2, 1>, matrix-exponential flow, from the A = B = C optimum) or eqs. (1.9)-(1.10).
void BM_LinearFuelOptimal(benchmark::State& state, bool own) {
  const auto x0 = figure_1_9_state();
  const auto body = asymmetric_body();
  const double T = asymmetric_fuel_T();
  for (auto _ : state)
    benchmark::DoNotOptimize(own ? att::linear_fuel_optimal_control(body, x0, 0.0, T).fuel
                                 : att::linear_fuel_optimal_control(x0, 0.1, T).fuel);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_LinearFuelOptimal, general_inertia, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LinearFuelOptimal, spherical_model, false)->Unit(benchmark::kMicrosecond);

// One fuel closed-loop run on the asymmetric body from Fig. 1.9's state (h = 0.05) to 1e-6,
// re-solving its own linearisation or eqs. (1.9)-(1.10).
void BM_NonlinearFuelClosedLoopAsymmetric(benchmark::State& state, att::loop_model model) {
  const auto x0 = figure_1_9_state();
  const auto body = asymmetric_body();
  const double T = asymmetric_fuel_T();
  att::closed_loop_options opt;
  opt.model = model;
  for (auto _ : state) benchmark::DoNotOptimize(att::closed_loop_fuel_optimal(body, x0, T, opt).time);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_NonlinearFuelClosedLoopAsymmetric, own_linearisation, att::loop_model::linearised)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NonlinearFuelClosedLoopAsymmetric, spherical_model, att::loop_model::spherical)
    ->Unit(benchmark::kMillisecond);

}  // namespace
