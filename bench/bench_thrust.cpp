// Limited thrust (seed 002): the Bryson-Ho maximum-radius solve by the indirect engine with its
// automatic start, and a coast arc's state and multipliers by the closed form of section 7
// against numerical integration of the polar state + costate (the engine's AD right-hand side,
// RKF78) over the same span. Each coast benchmark also reports the other method's difference
// from the closed form as a counter (`diff`), so the speed-up is quoted at a stated accuracy.
#include <benchmark/benchmark.h>

#include <numbers>

#include "primer/ode/integrator.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/coast.hpp"
#include "primer/thrust/max_radius.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using vec10 = Eigen::Matrix<double, 10, 1>;
constexpr double pi = std::numbers::pi;

void bm_bryson_ho_solve(benchmark::State& state) {
  for (auto _ : state) {
    const auto s = solve_max_radius({});
    benchmark::DoNotOptimize(s.final_radius);
  }
}
BENCHMARK(bm_bryson_ho_solve)->Unit(benchmark::kMillisecond);

void bm_bryson_ho_solve_huv(benchmark::State& state) {
  max_radius_problem p;
  p.formulation = formulation::huv;
  for (auto _ : state) {
    const auto s = solve_max_radius(p);
    benchmark::DoNotOptimize(s.final_radius);
  }
}
BENCHMARK(bm_bryson_ho_solve_huv)->Unit(benchmark::kMillisecond);

// A point on an e = 0.3 orbit with a general costate (lambda_theta, H != 0: every term
// of 7.18-7.22).
polar_point coast_start() {
  const double e = 0.3, p_semi = 1.1 * (1 + e), Z = 1 / std::sqrt(p_semi), f = 0.4;
  polar_point p;
  p.x << p_semi / (1 + e * std::cos(f)), 0.3 + f, Z * e * std::sin(f), Z * (1 + e * std::cos(f)),
      1.25;
  p.lambda << 0.3, 0.2, -0.4, 0.7, -0.5;
  p.H = polar_h0<double>(p.x, p.lambda);
  return p;
}

double span(const polar_point& p, double revolutions) {
  return revolutions * 2 * pi / coast_elements_of(p).mean_motion();
}

// Arguments: revolutions.
void bm_coast_closed_form(benchmark::State& state) {
  const polar_point p = coast_start();
  const double t1 = p.t + span(p, static_cast<double>(state.range(0)));
  for (auto _ : state) {
    const polar_point q = coast_at(coast_elements_of(p), t1);
    benchmark::DoNotOptimize(q.lambda.data());
  }
}
BENCHMARK(bm_coast_closed_form)->Arg(1)->Arg(20)->Unit(benchmark::kMicrosecond);

// Arguments: revolutions, -log10 of the integration tolerance.
void bm_coast_integrated(benchmark::State& state) {
  const polar_point p = coast_start();
  const double t1 = p.t + span(p, static_cast<double>(state.range(0)));
  const double tol = std::pow(10.0, -static_cast<double>(state.range(1)));
  polar_point q;
  for (auto _ : state) {
    q = integrate_coast(p, t1, tol).point;
    benchmark::DoNotOptimize(q.lambda.data());
  }
  const polar_point exact = coast_at(coast_elements_of(p), t1);
  state.counters["diff"] = ((q.x - exact.x).norm() + (q.lambda - exact.lambda).norm()) /
                           (1 + exact.x.norm() + exact.lambda.norm());
}
BENCHMARK(bm_coast_integrated)
    ->Args({1, 10})
    ->Args({1, 13})
    ->Args({20, 10})
    ->Args({20, 13})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
