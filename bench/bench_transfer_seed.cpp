// Power-limited transfers (seed 000 chapter 3): the seed's first-order expansion (the 26 linear
// equations of section 3.4 and the quadrature of eq. 3.32), the orbital-element closed forms
// eqs. 3.73-3.74 and the exact LQ solve of the element model eq. 3.65. Issue 4 target: closed-form
// J <= 1 us.
#include <benchmark/benchmark.h>

#include <numbers>

#include "primer/transfer/element_model.hpp"
#include "primer/transfer/seed_expansion.hpp"

namespace {

using namespace primer::transfer;
constexpr double pi = std::numbers::pi;

// The 3-D case of bench_transfer.cpp: eps = 0.2, lambda = 0.1, E = 1.2, psi = 0.5, alpha = 0.1.
rotating_frame_problem spatial(double T) {
  rotating_frame_problem p;
  p.eps = 0.2;
  p.lambda = 0.1;
  p.E = 1.2;
  p.psi = 0.5;
  p.alpha = 0.1;
  p.phi1 = 0.5 * pi;
  p.T = T;
  p.tau0 = 1.0;
  return p;
}

element_problem elements(double T) {
  element_problem p;
  p.lambda = 0.1;
  p.eps0 = 0.2;
  p.E = 1.2;
  p.omega_f = 0.5;
  p.i_f = 0.1;
  p.Omega_f = 0.5 * pi;
  p.T = T;
  p.tau0 = 1.0;
  return p;
}

void bm_seed_expansion_3d(benchmark::State& state) {
  const auto p = spatial(static_cast<double>(state.range(0)) * pi / 4);
  for (auto _ : state) benchmark::DoNotOptimize(solve_seed_expansion(p).cost);
}
BENCHMARK(bm_seed_expansion_3d)->Arg(4)->Arg(16)->Unit(benchmark::kMicrosecond);

void bm_seed_equations_26(benchmark::State& state) {
  const auto p = spatial(pi);
  for (auto _ : state) benchmark::DoNotOptimize(seed_equations(p).rhs(0));
}
BENCHMARK(bm_seed_equations_26)->Unit(benchmark::kMicrosecond);

void bm_element_cost_eq374(benchmark::State& state) {
  element_problem p = elements(1.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(element_cost_closed_form(p));
    p.tau0 = p.tau0 < 6.0 ? p.tau0 + 0.37 : 0.0;
  }
}
BENCHMARK(bm_element_cost_eq374);

void bm_element_control_eq373(benchmark::State& state) {
  const element_problem p = elements(pi);
  double tau = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(element_control_closed_form(p, tau));
    tau = tau < 4.0 ? tau + 0.11 : 1.0;
  }
}
BENCHMARK(bm_element_control_eq373);

void bm_element_lq_solve(benchmark::State& state) {
  const auto p = elements(static_cast<double>(state.range(0)) * pi / 4);
  for (auto _ : state) benchmark::DoNotOptimize(solve_elements(p).cost);
}
BENCHMARK(bm_element_lq_solve)->Arg(4)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace
