// Power-limited transfers (seed 000 chapter 3): the closed form eq. 3.75, the exact LQ solve of
// the rotating-frame model (with and without the check propagation) and the optimal-departure
// search. Issue 4 targets: closed-form J <= 1 us, exact LQ solve <= 100 us, optimal departure
// <= 5 ms.
#include <benchmark/benchmark.h>

#include <numbers>

#include "primer/transfer/closed_forms.hpp"
#include "primer/transfer/departure.hpp"

namespace {

using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

rotating_frame_problem planar(double T) {
  rotating_frame_problem p;
  p.eps = 0.2;
  p.lambda = 0.1;
  p.E = 1.2;
  p.psi = 0.5;
  p.T = T;
  p.tau0 = 1.0;
  return p;
}

rotating_frame_problem spatial(double T) {
  rotating_frame_problem p = planar(T);
  p.alpha = 0.1;
  p.phi1 = 0.5 * pi;
  return p;
}

void bm_circle_cost_eq375(benchmark::State& state) {
  double T = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(circle_in_plane_cost(0.1, T));
    T = T < 12.0 ? T + 0.37 : 1.0;
  }
}
BENCHMARK(bm_circle_cost_eq375);

// One period of [Phi; W] of eq. 3.11 (eps = 0.2, from tau = 1): the Taylor series of order 28 the
// engine uses for harmonic models (ode/series.hpp) against the RKF7(8) path on the same equations
// (a(tau), b(tau) only), both at the engine's default settings.
struct in_plane_by_rkf78 {
  static constexpr int state_dim = 4, control_dim = 2;
  explicit in_plane_by_rkf78(double eps) : m(eps) {}
  rotating_frame_in_plane m;
  [[nodiscard]] matrix<4, 4> a(double tau) const { return m.a(tau); }
  [[nodiscard]] matrix<4, 2> b(double tau) const { return m.b(tau); }
};

template <class Model>
void bm_transition(benchmark::State& state) {
  const Model model(0.2);
  matrix<4, 4> phi, w;
  for (auto _ : state) {
    detail::integrate_transition(model, 1.0, 1.0 + 2.0 * pi, lq_options{}.integration, phi, w);
    benchmark::DoNotOptimize(w);
  }
}
struct in_plane_by_series : rotating_frame_in_plane {
  using rotating_frame_in_plane::rotating_frame_in_plane;
};
BENCHMARK(bm_transition<in_plane_by_series>)->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_transition<in_plane_by_rkf78>)->Unit(benchmark::kMicrosecond);

void bm_rotating_frame_solve_planar(benchmark::State& state) {
  const auto p = planar(static_cast<double>(state.range(0)) * pi / 4);
  for (auto _ : state) benchmark::DoNotOptimize(solve_rotating_frame(p).cost);
}
BENCHMARK(bm_rotating_frame_solve_planar)->Arg(4)->Arg(16)->Unit(benchmark::kMicrosecond);

void bm_rotating_frame_solve_3d(benchmark::State& state) {
  const auto p = spatial(static_cast<double>(state.range(0)) * pi / 4);
  for (auto _ : state) benchmark::DoNotOptimize(solve_rotating_frame(p).cost);
}
BENCHMARK(bm_rotating_frame_solve_3d)->Arg(4)->Arg(16)->Unit(benchmark::kMicrosecond);

void bm_rotating_frame_cost_3d(benchmark::State& state) {
  const auto p = spatial(static_cast<double>(state.range(0)) * pi / 4);
  for (auto _ : state) benchmark::DoNotOptimize(rotating_frame_cost(p));
}
BENCHMARK(bm_rotating_frame_cost_3d)->Arg(4)->Arg(16)->Unit(benchmark::kMicrosecond);

void bm_optimal_departure_3d(benchmark::State& state) {
  const auto p = spatial(static_cast<double>(state.range(0)) * pi / 4);
  for (auto _ : state) benchmark::DoNotOptimize(optimal_departure(p).tau0);
}
BENCHMARK(bm_optimal_departure_3d)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace
