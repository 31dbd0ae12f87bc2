// Roll/yaw jets, time-optimal: the exact switching-time solver (with its PMP certificate) and the
// seed's first-order relations, over 256 fixed random initial states in [-0.3, 0.3]^4, c = 0.1.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "primer/attitude/roll_yaw.hpp"

namespace {

namespace att = primer::attitude;

std::vector<Eigen::Vector4d> states() {
  std::mt19937_64 rng(314);
  std::uniform_real_distribution<double> ux(-0.3, 0.3);
  std::vector<Eigen::Vector4d> out(256);
  for (auto& x : out) x << ux(rng), ux(rng), ux(rng), ux(rng);
  return out;
}

void BM_RollYawTimeExact(benchmark::State& state) {
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::roll_yaw_time_optimal(xs[k++ % xs.size()], 0.1).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RollYawTimeExact)->Unit(benchmark::kMicrosecond);

void BM_RollYawTimeSeed(benchmark::State& state) {
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(att::roll_yaw_time_optimal(xs[k++ % xs.size()], 0.1, att::roll_yaw_model::seed).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RollYawTimeSeed)->Unit(benchmark::kMicrosecond);

void BM_RollYawTimeShooting(benchmark::State& state) {
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::roll_yaw_time_optimal_shooting(xs[k++ % xs.size()], 0.1).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RollYawTimeShooting)->Unit(benchmark::kMillisecond)->Iterations(32);

}  // namespace
