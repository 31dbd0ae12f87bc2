// Jets attitude control on an elliptic orbit (seed 000 section 1.7, elliptic.hpp): one exact
// time-varying solve per initial state (roll/yaw time- and fuel-optimal, pitch time- and
// fuel-optimal), Kepler rate e = 0.2, mean rate c = 0.3, from states cycled over a fixed random set;
// the constant-rate replacement (which each solve also computes) is timed alone for comparison.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "primer/attitude/elliptic.hpp"

namespace {

namespace att = primer::attitude;

att::elliptic_plant plant() {
  att::elliptic_plant p;
  p.body.orbit = {att::orbit_rate_model::kepler, 0.3, 0.2, 4.0};
  return p;
}

std::vector<Eigen::Vector4d> states() {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> ua(-0.3, 0.3), ur(-0.1, 0.1);
  std::vector<Eigen::Vector4d> out;
  for (int k = 0; k < 64; ++k) out.emplace_back(ua(rng), ur(rng), ua(rng), ur(rng));
  return out;
}

void BM_EllipticRollYawTime(benchmark::State& state) {
  const auto p = plant();
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::elliptic_roll_yaw_time_optimal(p, xs[k++ % xs.size()]).exact.cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EllipticRollYawTime)->Unit(benchmark::kMillisecond);

void BM_ConstantRateRollYawTime(benchmark::State& state) {
  const double c0 = plant().departure_rate();
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(att::roll_yaw_time_optimal(xs[k++ % xs.size()], c0).cost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ConstantRateRollYawTime)->Unit(benchmark::kMicrosecond);

// Fuel with T = 1.5 times the state's minimum settling time (precomputed).
void BM_EllipticRollYawFuel(benchmark::State& state) {
  const auto p = plant();
  const auto xs = states();
  std::vector<double> T;
  for (const auto& x : xs) T.push_back(1.5 * att::elliptic_roll_yaw_time_optimal(p, x).exact.settling_time);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % xs.size();
    benchmark::DoNotOptimize(att::elliptic_roll_yaw_fuel_optimal(p, xs[i], T[i]).exact.cost);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EllipticRollYawFuel)->Unit(benchmark::kMillisecond);

void BM_EllipticPitch(benchmark::State& state, bool fuel) {
  const auto p = plant();
  const auto xs = states();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& x = xs[k++ % xs.size()];
    const Eigen::Vector2d x0(x(0), x(1));
    benchmark::DoNotOptimize(fuel ? att::elliptic_pitch_fuel_optimal(p, x0, 2.0).exact.cost
                                  : att::elliptic_pitch_time_optimal(p, x0).exact.cost);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_EllipticPitch, time, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EllipticPitch, fuel_T2, true)->Unit(benchmark::kMillisecond);

}  // namespace
