// Bryson-Ho (and the fuel transfer between the circles 1 and 1.5) shot in the psi-state (seed 002
// section 6) and orbital-linear (section 7) formulations (thrust/formulation_shooting.hpp). The
// time per call includes the polar solve that each call runs for its comparison (and, for fuel,
// its second start); the counter `shot_ms` is the shooting in the formulation alone (the
// summary's wall time), from the polar solver's automatic start mapped into it.
#include <benchmark/benchmark.h>

#include "primer/thrust/formulation_shooting.hpp"

namespace {

using namespace primer::thrust;

void run(benchmark::State& state, const auto& shoot) {
  double shot = 0.0;
  for (auto _ : state) {
    const formulation_shot s = shoot();
    benchmark::DoNotOptimize(s.cost);
    shot += s.summary.wall_time;
  }
  state.counters["shot_ms"] = benchmark::Counter(1e3 * shot / static_cast<double>(state.iterations()));
}

void bm_bryson_ho_psi_state(benchmark::State& state) {
  run(state, [] { return shoot_max_radius({}, canonical_formulation::psi_state); });
}
BENCHMARK(bm_bryson_ho_psi_state)->Unit(benchmark::kMillisecond);

void bm_bryson_ho_orbital_linear(benchmark::State& state) {
  run(state, [] { return shoot_max_radius({}, canonical_formulation::orbital_linear); });
}
BENCHMARK(bm_bryson_ho_orbital_linear)->Unit(benchmark::kMillisecond);

orbit_transfer_problem circles() {
  orbit_transfer_problem p;
  p.engine = {0.1, 1.0};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(1.5);
  return p;
}

void bm_fuel_circles_psi_state(benchmark::State& state) {
  run(state, [] { return shoot_fuel(circles(), canonical_formulation::psi_state); });
}
BENCHMARK(bm_fuel_circles_psi_state)->Unit(benchmark::kMillisecond);

void bm_fuel_circles_orbital_linear(benchmark::State& state) {
  run(state, [] { return shoot_fuel(circles(), canonical_formulation::orbital_linear); });
}
BENCHMARK(bm_fuel_circles_orbital_linear)->Unit(benchmark::kMillisecond);

}  // namespace
