// Steering without multipliers (seed 002 section 5): Bryson-Ho's steering program integrated over
// t_f = 3.32 by the multiplier-free (psi, q, s) system of thrust/steering.hpp (8 equations, hand
// written right-hand side) against the (h, u, v) state + costate system of the PMP engine (10
// equations, costate by automatic differentiation), both RKF78 at rtol = atol = 1e-13 from the
// same solved departure, switch detection on in both. Counter `diff`: the final-radius difference
// between the two.
#include <benchmark/benchmark.h>

#include "primer/ode/hybrid.hpp"
#include "primer/pmp/extremal.hpp"
#include "primer/thrust/max_radius.hpp"
#include "primer/thrust/steering.hpp"

namespace {

using namespace primer;
using namespace primer::thrust;
using vec10 = Eigen::Matrix<double, 10, 1>;

struct setup {
  max_radius_problem prob;
  huv_point q0;
  setup() : q0(to_huv(polar_at(solve_max_radius(prob), 0.0))) {}
};
const setup& bryson_ho() {
  static const setup s;
  return s;
}
ode::hybrid_options options() {
  ode::hybrid_options o;
  o.ode.rtol = o.ode.atol = 1e-13;
  return o;
}

double costate_final_radius() {
  const setup& s = bryson_ho();
  huv_model m;
  m.c = s.prob.engine.c;
  const pmp::extremal_system<huv_model, pmp::ball_set<2>> sys(
      m, {pmp::scalar_law(0.0, s.prob.engine.a, 0.0, 0.0)}, 0.0);
  vec10 z;
  z << s.q0.x, s.q0.lambda;
  return 1 / ode::propagate(sys, 1, 0.0, z, s.prob.tf, options()).x(huv::h);
}
double steering_final_radius() {
  const setup& s = bryson_ho();
  const steering_system sys{s.prob.engine, steering_form::regular};
  const vec8 y0 = steering_state(s.q0, s.prob.engine.c, sys.form);
  return 1 / integrate_steering(sys, y0, 0.0, s.prob.tf, options()).x(huv::h);
}

void bm_steering_multiplier_free(benchmark::State& state) {
  bryson_ho();
  double r = 0.0;
  for (auto _ : state) {
    r = steering_final_radius();
    benchmark::DoNotOptimize(r);
  }
  state.counters["diff"] = std::abs(r - costate_final_radius());
}
BENCHMARK(bm_steering_multiplier_free)->Unit(benchmark::kMicrosecond);

void bm_steering_costate(benchmark::State& state) {
  bryson_ho();
  double r = 0.0;
  for (auto _ : state) {
    r = costate_final_radius();
    benchmark::DoNotOptimize(r);
  }
  state.counters["diff"] = std::abs(r - steering_final_radius());
}
BENCHMARK(bm_steering_costate)->Unit(benchmark::kMicrosecond);

}  // namespace
