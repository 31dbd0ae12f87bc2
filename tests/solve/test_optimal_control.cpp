// The guess-free driver on problems with known answers.
#include "primer/solve/optimal_control.hpp"

#include <gtest/gtest.h>

#include "support/tolerance.hpp"

namespace {

using primer::test::near;
namespace solve = primer::solve;
namespace pmp = primer::pmp;

// Harmonic oscillator x'' = -x + u, |u| <= 1: the classic time-optimal problem (Pontryagin et
// al. 1962, ch. 1 sec. 6): the switching function is sinusoidal, so switches come every pi.
struct oscillator {
  static constexpr int state_dim = 2, control_dim = 1;
  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S&, const Eigen::Matrix<S, 2, 1>& x) const { return {x(1), -x(0)}; }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>&) const { return {S(0.0), S(1.0)}; }
};

TEST(OptimalControl, TimeOptimalOscillatorSwitchesEveryPi) {
  // From (x, v) = (3.5, 0), several bang arcs are needed; inner arcs last exactly pi.
  solve::boundary_data<2> bc;
  bc.x0 << 3.5, 0.0;
  bc.free_final_time = true;
  pmp::box_set<1> set{{pmp::scalar_law(-1.0, 1.0, 0.0, 0.0)}};
  const auto r = solve::solve_optimal_control(oscillator{}, set, 1.0, solve::fixed_final_state<2>{}, bc);
  ASSERT_EQ(r.summary.status, solve::status::optimal) << r.summary.report() << "\n" << [&] { std::string s; for (auto& l : r.stages) s += l + "\n"; return s; }();
  const auto& sw = r.solution.switches;
  ASSERT_GE(sw.size(), 2u);
  for (std::size_t k = 1; k < sw.size(); ++k) EXPECT_TRUE(near(sw[k].t - sw[k - 1].t, M_PI, 1e-9));
  EXPECT_LE(r.summary.residual_norm, 1e-10);
  EXPECT_LE(r.summary.hamiltonian_drift, 1e-10);
  // Independent check: the phase-plane construction. With u = -1 first the state circles about
  // (-1, 0), then about (+1, 0) and so on; the final arc ends at the origin, so the last switch
  // point lies on the unit circle about the final centre. Simulate the arcs exactly.
  double x = 3.5, v = 0.0, t = 0.0;
  double u = -1.0;
  std::vector<double> times;
  for (const auto& s : sw) times.push_back(s.t);
  times.push_back(r.solution.tf);
  for (double tk : times) {
    const double dt = tk - t, c = std::cos(dt), s = std::sin(dt);
    const double xr = x - u;  // rotate about (u, 0)
    x = u + xr * c + v * s;
    v = -xr * s + v * c;
    t = tk;
    u = -u;
  }
  EXPECT_TRUE(near(x, 0.0, 0.0, 1e-9));
  EXPECT_TRUE(near(v, 0.0, 0.0, 1e-9));
}

TEST(OptimalControl, UnreachableTargetIsNotReportedOptimal) {
  // Fuel-optimal with T shorter than any admissible transfer: must not claim optimality.
  solve::boundary_data<2> bc;
  bc.x0 << 5.0, 0.0;
  bc.tf = 0.5;
  pmp::box_set<1> set{{pmp::scalar_law(-1.0, 1.0, 1.0, 0.0)}};
  const auto r = solve::solve_optimal_control(oscillator{}, set, 0.0, solve::fixed_final_state<2>{}, bc);
  EXPECT_NE(r.summary.status, solve::status::optimal);
  EXPECT_FALSE(r.summary.reason.empty());
}

}  // namespace
