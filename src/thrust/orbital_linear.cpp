#include "primer/thrust/orbital_linear.hpp"

namespace primer::thrust {

Eigen::Matrix<double, 10, 1> to_vector(const orbital_linear_point& o) {
  Eigen::Matrix<double, 10, 1> z;
  z << o.z, o.t, o.u_r, o.u_theta, o.mu, o.Lambda_z, o.Lambda_t, o.Lambda_u_r, o.Lambda_u_theta,
      o.Lambda_mu;
  return z;
}

orbital_linear_point orbital_linear_point_of(double theta, const Eigen::Matrix<double, 10, 1>& z,
                                             double K) {
  orbital_linear_point o;
  o.theta = theta;
  o.z = z(0);
  o.t = z(1);
  o.u_r = z(2);
  o.u_theta = z(3);
  o.mu = z(4);
  o.Lambda_z = z(5);
  o.Lambda_t = z(6);
  o.Lambda_u_r = z(7);
  o.Lambda_u_theta = z(8);
  o.Lambda_mu = z(9);
  o.K = K;
  return o;
}

}  // namespace primer::thrust
