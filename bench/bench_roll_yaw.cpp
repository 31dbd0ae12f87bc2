// Roll/yaw jets, time-optimal: the exact switching-time solver (with its PMP certificate) and the
// seed's first-order relations, over 256 fixed random initial states in [-0.3, 0.3]^4, c = 0.1.
// Fuel-optimal: 256 states (angles in [-0.3, 0.3], rates in [-0.1, 0.1]) with T = 1.5 times their
// minimum settling time; the exact costate Newton (certified, duality gap), the seed's Appendix
// I.2, and the independent GLPK linear program (1000 cells) used by the tests. Long manoeuvres:
// the same states at 10 T_min, and Fig. 1.14's state held for T = 20, 30, 60.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "primer/attitude/roll_yaw.hpp"
#include "support/lp.hpp"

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

struct fuel_case {
  Eigen::Vector4d x0;
  double T;
};

std::vector<fuel_case> fuel_cases() {
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> ux(-0.3, 0.3), ur(-0.1, 0.1);
  std::vector<fuel_case> out(256);
  for (auto& f : out) {
    f.x0 << ux(rng), ur(rng), ux(rng), ur(rng);
    f.T = 1.5 * att::roll_yaw_time_optimal(f.x0, 0.1).settling_time;
  }
  return out;
}

// Mean over the cases per iteration; the per-case median and 90th percentile as counters.
template <class Solve>
void run_cases(benchmark::State& state, const std::vector<fuel_case>& cs, Solve solve) {
  std::vector<double> us;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& c = cs[k++ % cs.size()];
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(solve(c));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p90_us"] = us[us.size() * 9 / 10];
  state.SetItemsProcessed(state.iterations());
}

void BM_RollYawFuelExact(benchmark::State& state) {
  const auto cs = fuel_cases();
  run_cases(state, cs, [](const fuel_case& c) { return att::roll_yaw_fuel_optimal(c.x0, 0.1, c.T).cost; });
}
BENCHMARK(BM_RollYawFuelExact)->Unit(benchmark::kMicrosecond);

// Long manoeuvres: the same states held for 10 T_min (c T about 0.6-1.3), and Fig. 1.14's state
// for T = 20, 30, 60 (singular optima).
void BM_RollYawFuelLong(benchmark::State& state) {
  auto cs = fuel_cases();
  for (auto& c : cs) c.T *= 10.0 / 1.5;
  run_cases(state, cs, [](const fuel_case& c) { return att::roll_yaw_fuel_optimal(c.x0, 0.1, c.T).cost; });
}
BENCHMARK(BM_RollYawFuelLong)->Unit(benchmark::kMicrosecond);

void BM_RollYawFuelFigure114Long(benchmark::State& state) {
  const std::vector<fuel_case> cs = {{Eigen::Vector4d(0.103, 0, 0.100, 0), 20.0},
                                     {Eigen::Vector4d(0.103, 0, 0.100, 0), 30.0},
                                     {Eigen::Vector4d(0.103, 0, 0.100, 0), 60.0}};
  run_cases(state, cs, [](const fuel_case& c) { return att::roll_yaw_fuel_optimal(c.x0, 0.1, c.T).cost; });
}
BENCHMARK(BM_RollYawFuelFigure114Long)->Unit(benchmark::kMicrosecond);

void BM_RollYawFuelSeed(benchmark::State& state) {
  const auto cs = fuel_cases();
  run_cases(state, cs, [](const fuel_case& c) {
    return att::roll_yaw_fuel_optimal(c.x0, 0.1, c.T, att::roll_yaw_model::seed).cost;
  });
}
BENCHMARK(BM_RollYawFuelSeed)->Unit(benchmark::kMicrosecond);

void BM_RollYawFuelLinearProgram(benchmark::State& state) {
  const auto cs = fuel_cases();
  const att::roll_yaw_jets model{0.1};
  run_cases(state, cs, [&](const fuel_case& c) {
    constexpr int cells = 1000;
    const double h = c.T / cells;
    const Eigen::Vector4d free = model.flow(c.T, c.x0, Eigen::Vector2d::Zero());
    return primer::test::min_fuel_lp(free, cells, h, [&](int k) {
             Eigen::MatrixXd mk(4, 2);
             for (int i = 0; i < 2; ++i) {
               const Eigen::Vector4d cell = model.flow(h, Eigen::Vector4d::Zero(), Eigen::Vector2d::Unit(i));
               mk.col(i) = model.flow(c.T - (k + 1) * h, cell, Eigen::Vector2d::Zero());
             }
             return mk;
           }).value_or(-1.0);
  });
}
BENCHMARK(BM_RollYawFuelLinearProgram)->Unit(benchmark::kMillisecond)->Iterations(32);

}  // namespace
