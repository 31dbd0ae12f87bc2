// Roll/yaw reaction wheels (k = 1, c = 0.1): the exact time-optimal solver (continuation from the
// reaction-jet solution, switching-time Newton, PMP certificate), the seed's Appendix II.1
// relations, the generic engine; minimum energy: the exact LQ solution (8 x 8 matrix exponential)
// and the saturating shooting with continuation in the bound. Fixed random states.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "primer/attitude/wheels_roll_yaw.hpp"

namespace {

namespace att = primer::attitude;

std::vector<Eigen::Vector4d> states() {
  std::mt19937_64 rng(314);
  std::uniform_real_distribution<double> ux(-0.3, 0.3);
  std::vector<Eigen::Vector4d> out(256);
  for (auto& x : out) x << ux(rng), ux(rng), ux(rng), ux(rng);
  return out;
}

std::vector<Eigen::Vector2d> angles(double r) {
  std::mt19937_64 rng(271);
  std::uniform_real_distribution<double> ux(-r, r);
  std::vector<Eigen::Vector2d> out(64);
  for (auto& a : out) a << ux(rng), ux(rng);
  return out;
}

void BM_WheelsTimeExact(benchmark::State& state) {
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_time_optimal(xs[k++ % xs.size()], 1.0, 0.1).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsTimeExact)->Unit(benchmark::kMicrosecond);

void BM_WheelsTimeSeed(benchmark::State& state) {
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(att::wheels_time_optimal(xs[k++ % xs.size()], 1.0, 0.1, att::roll_yaw_model::seed).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsTimeSeed)->Unit(benchmark::kMicrosecond);

void BM_WheelsTimeShooting(benchmark::State& state) {
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_time_optimal_shooting(xs[k++ % xs.size()], 1.0, 0.1).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsTimeShooting)->Unit(benchmark::kMillisecond)->Iterations(32);

void BM_WheelsEnergyNonsaturating(benchmark::State& state) {
  const auto as = angles(0.1);  // inside the nonsaturating region for T = 1 (Fig. 2.10)
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_min_energy(as[k++ % as.size()], 1.0, 1.0, 0.1).energy);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsEnergyNonsaturating)->Unit(benchmark::kMicrosecond);

void BM_WheelsEnergySaturating(benchmark::State& state) {
  // Angles of magnitude 0.2 with T = 1: outside the nonsaturating region, inside the reachable one.
  std::vector<Eigen::Vector2d> as;
  for (int j = 0; j < 16; ++j) as.emplace_back(0.2 * std::cos(0.4 * j), 0.2 * std::sin(0.4 * j));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_min_energy(as[k++ % as.size()], 1.0, 1.0, 0.1).energy);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsEnergySaturating)->Unit(benchmark::kMillisecond)->Iterations(32);

}  // namespace
