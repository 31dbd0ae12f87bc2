// Relight after a cutoff (seed 002, section 8): the closed form (orbital transfer of variables)
// against the numerical fallback (RKF78 on the polar state + costate with a rising event on the
// switching signal, TOMS 748 location) on the same 64 random free-angle, free-time cutoffs
// (e in [0.02, 0.9], symmetric and asymmetric relights). Each numerical benchmark reports its
// worst difference from the closed form over the set (`diff`: relight time relative to the
// period, and state relative to its size), so the speed-up is quoted at a stated accuracy.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "primer/thrust/coast.hpp"
#include "primer/thrust/relight.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
constexpr double pi = std::numbers::pi;
const rocket engine{};

// As in tests/thrust/test_relight.cpp: a cutoff on the coast of pericentre rp, eccentricity e,
// at true anomaly f, multipliers (7.28) with P0, R0, Hbar_1 = 0.
std::vector<polar_point> cutoffs() {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<polar_point> out;
  while (out.size() < 64) {
    const double rp = 0.8 + 0.8 * u(rng), e = 0.02 + 0.88 * u(rng), f0 = pi * (0.02 + 0.96 * u(rng));
    const double P0 = (u(rng) < 0.5 ? -1 : 1) * (0.2 + u(rng)), R0 = P0 * (-3 + 6 * u(rng));
    for (const double f : {f0, -f0}) {  // one of the two is a cutoff
      orbital_linear_point o = free_coast_at(1 / std::sqrt(rp * (1 + e)), e, f, P0, R0);
      o.theta = f;
      o.mu = 1.3;
      polar_point p = to_polar(o);
      p.lambda(polar::mu) =
          -engine.c * std::hypot(p.lambda(polar::u_r), p.lambda(polar::u_theta)) / p.x(polar::mu);
      p.H = polar_h0<double>(p.x, p.lambda);
      if (next_relight(p, engine).status == relight_status::found) out.push_back(p);
    }
  }
  return out;
}
const std::vector<polar_point> set = cutoffs();

void bm_relight_closed_form(benchmark::State& state) {
  std::size_t i = 0, symmetric = 0;
  for (const auto& p : set) symmetric += next_relight(p, engine).rule == relight_rule::symmetric;
  for (auto _ : state) {
    const auto r = next_relight(set[i++ % set.size()], engine);
    benchmark::DoNotOptimize(r.point.t);
  }
  state.counters["symmetric"] = static_cast<double>(symmetric);
}
BENCHMARK(bm_relight_closed_form)->Unit(benchmark::kMicrosecond);

// Argument: -log10 of the integration tolerance.
void bm_relight_numerical(benchmark::State& state) {
  relight_options o;
  o.closed_form = false;
  o.integration_tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  double diff_t = 0, diff_x = 0;
  for (const auto& p : set) {
    const auto c = next_relight(p, engine), n = next_relight(p, engine, o);
    const double period = 2 * pi / coast_elements_of(p).mean_motion();
    diff_t = std::max(diff_t, std::abs(n.point.t - c.point.t) / period);
    diff_x = std::max(diff_x, (n.point.x - c.point.x).norm() / c.point.x.norm());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = next_relight(set[i++ % set.size()], engine, o);
    benchmark::DoNotOptimize(r.point.t);
  }
  state.counters["diff_t"] = diff_t;
  state.counters["diff_x"] = diff_x;
}
BENCHMARK(bm_relight_numerical)->Arg(13)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace
