// ode/: two-body propagation with the RKF7(8) integrator, state only and state + STM.
#include <benchmark/benchmark.h>

#include <cmath>

#include "primer/ode/variational.hpp"
#include "primer/orbit/propagate.hpp"

namespace {

using primer::ode::vec;

// An orbit with e = 0.3, mu = 1, a = 1 (period 2 pi), integrated over 10 revolutions.
vec<6> start_state() {
  const double e = 0.3, rp = 1 - e, vp = std::sqrt((1 + e) / (1 - e));
  vec<6> y;
  y << rp, 0.0, 0.0, 0.0, vp * std::cos(0.2), vp * std::sin(0.2);
  return y;
}

primer::ode::options tight() {
  primer::ode::options o;
  o.rtol = o.atol = 1e-12;
  return o;
}

void BM_TwoBodyStateOnly(benchmark::State& state) {
  const auto y0 = start_state();
  auto rhs = [](double, const vec<6>& y, vec<6>& dy) { dy = primer::orbit::two_body_rhs<double, 3>(y, 1.0); };
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto out = primer::ode::integrate<6>(rhs, 0.0, y0, 20 * M_PI, tight());
    steps += out.accepted_steps;
    benchmark::DoNotOptimize(out.x);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TwoBodyStateOnly)->Unit(benchmark::kMillisecond);

void BM_TwoBodyStateAndStm(benchmark::State& state) {
  const auto y0 = start_state();
  auto f = [](const auto&, const auto& y) {
    using S = typename std::decay_t<decltype(y)>::Scalar;
    return primer::orbit::two_body_rhs<S, 3>(y, 1.0);
  };
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto out = primer::ode::integrate_with_stm<6>(f, 0.0, y0, 20 * M_PI, tight());
    steps += out.accepted_steps;
    benchmark::DoNotOptimize(out.stm);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TwoBodyStateAndStm)->Unit(benchmark::kMillisecond);

}  // namespace
