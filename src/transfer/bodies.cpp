#include "primer/transfer/bodies.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "primer/error.hpp"

namespace primer::transfer {

namespace {
constexpr double degree = std::numbers::pi / 180.0;
}

orbit_elements body_elements::elements(double au) const {
  return {a_au * au, e, i_deg * degree, node_deg * degree,
          (longitude_of_perihelion_deg - node_deg) * degree};
}

const body_elements& body_by_name(std::string_view name, std::string_view field) {
  if (name == earth.name) return earth;
  if (name == mars.name) return mars;
  throw_input_error("bodies", field, "'earth' or 'mars' (Table 3.1)", "'" + std::string(name) + "'");
}

double cost_kw_per_kg(double J, double mu, double a0) {
  require_finite("cost_kw_per_kg", "J", J);
  require_finite("cost_kw_per_kg", "mu", mu);
  if (!(mu > 0.0)) throw_input_error("cost_kw_per_kg", "mu", "> 0", mu);
  require_finite("cost_kw_per_kg", "a0", a0);
  if (!(a0 > 0.0)) throw_input_error("cost_kw_per_kg", "a0", "> 0", a0);
  return std::pow(mu, 1.5) * std::pow(a0, -2.5) * J * 1e-3;  // eq. 3.79, W/kg -> kW/kg
}

nonlinear_problem mars_earth_problem(const mars_earth_setup& setup) {
  nonlinear_problem pb;
  pb.mu = mu_sun;
  pb.initial_orbit = mars.elements();
  pb.target_orbit = earth.elements();
  if (!setup.three_d) {
    // Into the ecliptic, the longitude of perihelion kept.
    pb.initial_orbit.argp += pb.initial_orbit.raan;
    pb.initial_orbit.raan = 0.0;
    pb.initial_orbit.i = 0.0;
  }
  if (setup.circular_earth) pb.target_orbit.e = 0.0;
  pb.target = setup.target;
  pb.target_phase = setup.target_phase;
  pb.T = setup.T;
  pb.tau0 = setup.tau0;
  return pb;
}

double days_to_tau(double days, const body_elements& body, double mu, double au) {
  const double a = body.a_au * au;
  return days * 86400.0 * std::sqrt(mu / (a * a * a));
}

double tau_to_days(double tau, const body_elements& body, double mu, double au) {
  return tau / days_to_tau(1.0, body, mu, au);
}

}  // namespace primer::transfer
