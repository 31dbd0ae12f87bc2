// Roll/yaw reaction wheels (k = 1, c = 0.1): the exact time-optimal solver (continuation from the
// reaction-jet solution, switching-time Newton, PMP certificate), the seed's Appendix II.1
// relations, the generic engine; minimum energy: the exact LQ solution (8 x 8 matrix exponential)
// and the saturating shooting with continuation in the bound, from rest in inertial space (b = 0)
// and from states with initial body rates (b != 0, the 10 x 10 affine exponential). Fixed random
// states.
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

// Initial body rates b != 0 (k = 1, c = 0.1, T = 1.5): random directions in x0, at half
// (nonsaturating) and 1.3 times (saturating; kept where T exceeds the minimum settling time) the
// nonsaturating radius along each (the unbounded solution is linear in x0).
std::vector<Eigen::Vector4d> rate_states(double factor) {
  std::mt19937_64 rng(577);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  std::vector<Eigen::Vector4d> out;
  while (out.size() < 16) {
    // Small enough that k |b_i| < 1 (otherwise infeasible, and no radius is computed).
    const Eigen::Vector4d d = 0.1 * Eigen::Vector4d(ux(rng), ux(rng), ux(rng), ux(rng));
    const Eigen::Vector4d x0 = factor / att::wheels_min_energy_from_state(d, 1.5, 1.0, 0.1).max_control * d;
    if (att::wheels_min_energy_from_state(x0, 1.5, 1.0, 0.1).summary.status == primer::solve::status::optimal)
      out.push_back(x0);
  }
  return out;
}

void BM_WheelsEnergyRatesNonsaturating(benchmark::State& state) {
  const auto xs = rate_states(0.5);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_min_energy_from_state(xs[k++ % xs.size()], 1.5, 1.0, 0.1).energy);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsEnergyRatesNonsaturating)->Unit(benchmark::kMicrosecond);

void BM_WheelsEnergyRatesSaturating(benchmark::State& state) {
  const auto xs = rate_states(1.3);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::wheels_min_energy_from_state(xs[k++ % xs.size()], 1.5, 1.0, 0.1).energy);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsEnergyRatesSaturating)->Unit(benchmark::kMillisecond)->Iterations(32);

}  // namespace
