#pragma once
// Small control-affine problems shared by the engine tests (pmp/, solve/), written here so that
// the engine is tested without any of the library's models.
#include <Eigen/Core>

#include <cmath>

namespace primer::test {

// x'' = u (the pitch axis of seed 000, eq. 1.10).
struct double_integrator {
  static constexpr int state_dim = 2, control_dim = 1;
  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    return {x(1), S(0.0)};
  }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>&) const {
    return {S(0.0), S(1.0)};
  }
};

// Forced pendulum x1' = x2, x2' = -sin x1 + (b + k cos x1) u: nonlinear in the state and in the
// control matrix.
struct pendulum {
  static constexpr int state_dim = 2, control_dim = 1;
  double b = 0.0;
  double k = 1.0;
  template <class S>
  Eigen::Matrix<S, 2, 1> drift(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    using std::sin;
    return {x(1), -sin(x(0))};
  }
  template <class S>
  Eigen::Matrix<S, 2, 1> input(const S&, const Eigen::Matrix<S, 2, 1>& x) const {
    using std::cos;
    return {S(0.0), b + k * cos(x(0))};
  }
};

}  // namespace primer::test
