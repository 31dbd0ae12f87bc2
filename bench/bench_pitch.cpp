// The pitch-axis slice: closed forms against the generic shooting engine, over a fixed set of
// 64 random initial states (time) and (state, T) pairs (fuel, regular region).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "primer/attitude/pitch.hpp"

namespace {

namespace att = primer::attitude;

struct sample {
  double x5, x6, T;
};

std::vector<sample> samples(bool fuel) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uf(1.05, 3.0);
  std::vector<sample> out;
  while (out.size() < 64) {
    sample s{ux(rng), ux(rng), 0.0};
    if (fuel) {
      s.T = att::pitch_min_settling_time(s.x5, s.x6) * uf(rng);
      if (att::pitch_fuel_optimal(s.x5, s.x6, s.T).mode.find(".s") != std::string::npos) continue;
    }
    out.push_back(s);
  }
  return out;
}

template <class F>
void run(benchmark::State& state, bool fuel, F solve) {
  const auto set = samples(fuel);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& s = set[k++ % set.size()];
    benchmark::DoNotOptimize(solve(s));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PitchTimeClosedForm(benchmark::State& st) {
  run(st, false, [](const sample& s) { return att::pitch_time_optimal(s.x5, s.x6).cost; });
}
void BM_PitchTimeShooting(benchmark::State& st) {
  run(st, false, [](const sample& s) { return att::pitch_shooting(att::criterion::time, s.x5, s.x6).cost; });
}
void BM_PitchFuelClosedForm(benchmark::State& st) {
  run(st, true, [](const sample& s) { return att::pitch_fuel_optimal(s.x5, s.x6, s.T).cost; });
}
void BM_PitchFuelShooting(benchmark::State& st) {
  run(st, true, [](const sample& s) { return att::pitch_shooting(att::criterion::fuel, s.x5, s.x6, s.T).cost; });
}
BENCHMARK(BM_PitchTimeClosedForm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PitchTimeShooting)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PitchFuelClosedForm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PitchFuelShooting)->Unit(benchmark::kMicrosecond);

}  // namespace
