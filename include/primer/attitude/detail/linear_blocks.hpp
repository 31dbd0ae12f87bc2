#pragma once
// The body's own linearisation (nonlinear.hpp linearise(), the Jacobian at rest; the elliptic
// forcing f0 left out, the rate frozen at tau) split into its decoupled blocks as linear
// time-invariant models: roll/yaw (x1..x4, u1, u2) and pitch (x5, x6, u3). Shared by the general
// linear solvers of nonlinear.cpp and the frozen-linearisation start of elliptic.cpp.
#include "primer/attitude/nonlinear.hpp"
#include "primer/solve/lti.hpp"

namespace primer::attitude::detail {

struct linear_blocks {
  solve::lti_model<4, 2> roll_yaw;
  solve::lti_model<2, 1> pitch;
};

inline linear_blocks blocks_of(const rigid_body& body, double tau) {
  const linear_plant lin = linearise(body, tau);
  linear_blocks m;
  m.roll_yaw.a = lin.a.topLeftCorner<4, 4>();
  m.roll_yaw.b = lin.b.topLeftCorner<4, 2>();
  m.pitch.a = lin.a.bottomRightCorner<2, 2>();
  m.pitch.b = lin.b.block<2, 1>(4, 2);
  return m;
}

// The linearisation is eqs. (1.9)-(1.10) exactly: A = B = C without the gravity gradient.
inline bool spherical(const rigid_body& body) {
  return body.inertia_b == 1.0 && body.inertia_c == 1.0 && !body.gravity_gradient;
}

}  // namespace primer::attitude::detail
