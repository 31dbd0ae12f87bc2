// Bryson-Ho and the fuel transfers (between the circles 1 and 1.5, free or with the duration or
// the angle fixed, to an ellipse, and at a = 1) shot in the psi-state (seed 002
// section 6) and orbital-linear (section 7) formulations (thrust/formulation_shooting.hpp). The
// time per call includes the polar solve that each call runs for its comparison (and, for fuel,
// its second start); the counter `shot_ms` is the shooting in the formulation alone (the
// summary's wall time), from the polar solver's automatic start mapped into it.
#include <benchmark/benchmark.h>

#include <string>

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

// The rest of the fuel problems (as in tests/thrust/test_formulation_shooting.cpp): a fixed
// duration (5.0, the free optimum 5.23) and a fixed polar angle (3.6, free 3.81) between the
// circles 1 and 1.5, the unit circle to the ellipse 1.8 x 1.4, and a = 1 between the circles (the
// scheduled shooting).
orbit_transfer_problem fixed_duration() {
  orbit_transfer_problem p = circles();
  p.duration = 5.0;
  return p;
}
orbit_transfer_problem fixed_angle() {
  orbit_transfer_problem p = circles();
  p.polar_angle = 3.6;
  return p;
}
orbit_transfer_problem to_ellipse() {
  orbit_transfer_problem p = circles();
  p.target_orbit = orbit_spec::apsides(1.8, 1.4);
  return p;
}
orbit_transfer_problem high_thrust() {
  orbit_transfer_problem p = circles();
  p.engine.a = 1.0;
  return p;
}

// Registered as bm_fuel/<case>_<formulation>.
struct fuel_case {
  const char* name;
  orbit_transfer_problem (*problem)();
};
const int registered = [] {
  for (const fuel_case& fc : {fuel_case{"fixed_duration", fixed_duration}, fuel_case{"fixed_angle", fixed_angle},
                              fuel_case{"ellipse", to_ellipse}, fuel_case{"a1", high_thrust}})
    for (const canonical_formulation f : {canonical_formulation::psi_state, canonical_formulation::orbital_linear})
      benchmark::RegisterBenchmark((std::string("bm_fuel/") + fc.name + "_" + to_string(f)).c_str(),
                                   [fc, f](benchmark::State& state) { run(state, [&] { return shoot_fuel(fc.problem(), f); }); })
          ->Unit(benchmark::kMillisecond);
  return 0;
}();

}  // namespace
