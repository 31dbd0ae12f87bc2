#pragma once
// Random polar points (state, multipliers) for the thrust formulation tests: prograde, both
// throttle pieces represented (lambda_mu spread wide), H left for the caller to set.
#include <random>

#include "primer/thrust/coast.hpp"

namespace primer::test {

inline thrust::polar_point random_polar_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1), R(0.5, 3), M(1, 2);
  thrust::polar_point p;
  p.x << R(rng), U(rng), 0.5 * U(rng), 0.75 + 0.45 * U(rng), M(rng);
  for (int i = 0; i < 5; ++i) p.lambda(i) = U(rng);
  p.lambda(thrust::polar::mu) *= 3;
  return p;
}

inline Eigen::Matrix<double, 10, 1> stack(const thrust::vec5& x, const thrust::vec5& l) {
  Eigen::Matrix<double, 10, 1> z;
  z << x, l;
  return z;
}

}  // namespace primer::test
