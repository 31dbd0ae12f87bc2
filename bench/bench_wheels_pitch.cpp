// The reaction-wheel pitch slice: seed closed forms, the exact paths of wheels_pitch.hpp and the
// generic shooting engine, over fixed sets of 64 random cases. k in [0.3, 2]; time: x6 = 0 (the
// seed's case) and |k x6| <= 0.6; energy: x6 = 0 with x5 uniform in (-0.999, 0.999) (x5)max
// (all modes of Tables 2.1-2.2), and |k x6| <= 0.6 with T in [1.05, 2.5] T_min (exact only).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "primer/attitude/wheels_pitch.hpp"

namespace {

namespace att = primer::attitude;

struct sample {
  double x5, x6, T, k;
};

// kind 0: time, x6 = 0; 1: time, any x6; 2: energy, x6 = 0; 3: energy, any x6.
std::vector<sample> samples(int kind) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uk(0.3, 2.0), ux(-1.0, 1.0), uf(-0.6, 0.6), ug(1.05, 2.5),
      uT(0.5, 4.0), uw(-0.999, 0.999);
  std::vector<sample> out;
  while (out.size() < 64) {
    sample s{ux(rng), 0.0, 0.0, uk(rng)};
    if (kind == 1 || kind == 3) s.x6 = uf(rng) / s.k;
    if (kind == 2) {
      s.T = uT(rng);
      s.x5 = uw(rng) * att::wheels_pitch_max_initial_angle(s.T, s.k);
    }
    if (kind == 3) s.T = att::wheels_pitch_min_settling_time(s.x5, s.x6, s.k) * ug(rng);
    out.push_back(s);
  }
  return out;
}

template <class F>
void run(benchmark::State& state, int kind, F solve) {
  const auto set = samples(kind);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& s = set[i++ % set.size()];
    benchmark::DoNotOptimize(solve(s));
  }
  state.SetItemsProcessed(state.iterations());
}

using M = att::wheels_model;
void BM_WheelsTimeSeedZeroRate(benchmark::State& st) {
  run(st, 0, [](const sample& s) { return att::wheels_pitch_time_optimal(s.x5, 0, s.k, M::seed).cost; });
}
void BM_WheelsTimeExactZeroRate(benchmark::State& st) {
  run(st, 0, [](const sample& s) { return att::wheels_pitch_time_optimal(s.x5, 0, s.k).cost; });
}
void BM_WheelsTimeExactAnyRate(benchmark::State& st) {
  run(st, 1, [](const sample& s) { return att::wheels_pitch_time_optimal(s.x5, s.x6, s.k).cost; });
}
void BM_WheelsTimeEngineAnyRate(benchmark::State& st) {
  run(st, 1, [](const sample& s) { return att::wheels_pitch_shooting(false, s.x5, s.x6, s.k).cost; });
}
void BM_WheelsEnergySeedZeroRate(benchmark::State& st) {
  run(st, 2, [](const sample& s) { return att::wheels_pitch_energy_optimal(s.x5, 0, s.T, s.k, M::seed).cost; });
}
void BM_WheelsEnergyExactZeroRate(benchmark::State& st) {
  run(st, 2, [](const sample& s) { return att::wheels_pitch_energy_optimal(s.x5, 0, s.T, s.k).cost; });
}
void BM_WheelsEnergyEngineZeroRate(benchmark::State& st) {
  run(st, 2, [](const sample& s) { return att::wheels_pitch_shooting(true, s.x5, 0, s.k, s.T).cost; });
}
void BM_WheelsEnergyExactAnyRate(benchmark::State& st) {
  run(st, 3, [](const sample& s) { return att::wheels_pitch_energy_optimal(s.x5, s.x6, s.T, s.k).cost; });
}
void BM_WheelsEnergyEngineAnyRate(benchmark::State& st) {
  run(st, 3, [](const sample& s) { return att::wheels_pitch_shooting(true, s.x5, s.x6, s.k, s.T).cost; });
}

}  // namespace

BENCHMARK(BM_WheelsTimeSeedZeroRate);
BENCHMARK(BM_WheelsTimeExactZeroRate);
BENCHMARK(BM_WheelsTimeExactAnyRate);
BENCHMARK(BM_WheelsTimeEngineAnyRate);
BENCHMARK(BM_WheelsEnergySeedZeroRate);
BENCHMARK(BM_WheelsEnergyExactZeroRate);
BENCHMARK(BM_WheelsEnergyEngineZeroRate);
BENCHMARK(BM_WheelsEnergyExactAnyRate);
BENCHMARK(BM_WheelsEnergyEngineAnyRate);
