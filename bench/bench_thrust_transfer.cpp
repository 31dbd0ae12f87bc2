// Limited thrust (seed 002): a minimum-fuel thrust-coast-thrust transfer between the circles
// r = 1 and r = 1.5 (a = 0.1, c = 1), solved with the automatic start (impulsive apse-to-apse
// transfer, its closed-form primer, bang-bang shooting with the burns found from the switching
// events). Target: <= 20 ms per solve. Counters: burns found, delta-v, and the solve's own
// breakdown (Newton iterations, shooting evaluations). Arguments: (closed-form coasts 1 /
// integrated 0, duration free 0 / fixed at 5.0 1): the speed-up of jumping the coasts in closed
// form (thrust/coast_jump.hpp) inside the shooting. Also the minimum-energy transfer between
// the same circles in the fixed duration 4.5 (|u| <= 0.1, c = 1; examples/thrust/
// circle_to_circle_energy.yaml), solved by the target continuation from the departure circle.
#include <benchmark/benchmark.h>

#include "primer/thrust/orbit_transfer.hpp"

namespace {

using namespace primer::thrust;

void bm_thrust_coast_thrust(benchmark::State& state) {
  orbit_transfer_problem p;
  p.engine = {0.1, 1.0};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(1.5);
  p.closed_form_coasts = state.range(0) != 0;
  if (state.range(1) != 0) p.duration = 5.0;
  orbit_transfer_solution s;
  for (auto _ : state) {
    s = solve_orbit_transfer(p);
    benchmark::DoNotOptimize(s.final_mass);
  }
  state.counters["burns"] = static_cast<double>(s.burns.size());
  state.counters["delta_v"] = s.delta_v;
  state.counters["iterations"] = s.summary.iterations;
  state.counters["evaluations"] = s.summary.evaluations;
  state.counters["optimal"] = s.summary.status == primer::solve::status::optimal ? 1 : 0;
}
BENCHMARK(bm_thrust_coast_thrust)
    ->ArgNames({"closed_form", "fixed_duration"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond);

void bm_thrust_energy(benchmark::State& state) {
  orbit_transfer_problem p;
  p.criterion = transfer_criterion::energy;
  p.engine = {0.1, 1.0};
  p.initial_orbit = orbit_spec::circle(1.0);
  p.target_orbit = orbit_spec::circle(1.5);
  p.duration = 4.5;
  orbit_transfer_solution s;
  for (auto _ : state) {
    s = solve_orbit_transfer(p);
    benchmark::DoNotOptimize(s.cost);
  }
  state.counters["saturated_arcs"] = static_cast<double>(s.saturated_arcs.size());
  state.counters["iterations"] = s.summary.iterations;
  state.counters["evaluations"] = s.summary.evaluations;
  state.counters["continuation_steps"] = s.summary.continuation_steps;
  state.counters["optimal"] = s.summary.status == primer::solve::status::optimal ? 1 : 0;
}
BENCHMARK(bm_thrust_energy)->Unit(benchmark::kMillisecond);

}  // namespace
