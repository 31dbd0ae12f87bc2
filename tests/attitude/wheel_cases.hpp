#pragma once
// Shared cases of the reaction-wheel tests: the spherical satellite (A = B = C) with damping k on a
// circular orbit of rate c, and the seed's Fig. 2.4 initial state.
#include "primer/attitude/wheels_nonlinear.hpp"

namespace primer::test {

inline attitude::wheeled_body spherical(double k, double c) {
  attitude::wheeled_body p;
  p.k = k;
  p.body.orbit.c = c;
  return p;
}

inline attitude::vec6 fig_2_4() {
  attitude::vec6 x;
  x << 0.074, 0.013, 0.134, -0.007, 0.100, 0.000;
  return x;
}

}  // namespace primer::test
