#pragma once
// Built-in heliocentric orbits and the SI conversion of the power-limited cost.
//
// Seed 000_1a232b0191bd1e3e.txt, section 3.10c: Table 3.1 (orbital elements of the Earth and Mars,
// from the seed's ref. [1], pp. 377-379, mean elements of about epoch 1960, referred to the
// ecliptic) and eqs. 3.77-3.79. The table is kept as printed (the OCR checked against the mean
// elements of that epoch: docs/SEEDS.md, "Nonlinear power-limited transfer"); the seed's own
// constants are kept beside the IAU values, so that either can be used.
//
// Units of the cost. With tau = n0 t and accelerations in a0 n0^2 (transfer/nonlinear.hpp,
// eq. 3.60), J = 1/2 int |A|^2 dt (eq. 3.19, m^2/s^3 = W/kg) is
//     J_SI = (a0 n0^2)^2 / n0 * J = a0^2 n0^3 J = mu^(3/2) a0^(-5/2) J        (eq. 3.79),
// the change of 1 / M per unit of power, 1/M_T - 1/M_0 = J_SI / P_max (eq. 3.18).
#include <string_view>

#include "primer/transfer/nonlinear.hpp"

namespace primer::transfer {

// The seed's constants (footnote to eq. 3.79) and the IAU 2012/2015 values.
inline constexpr double seed_astronomical_unit = 1.495e11;   // m
inline constexpr double seed_mu_sun = 1.328e20;              // m^3/s^2 (6.670e-11 x 1.991e30)
inline constexpr double astronomical_unit = 1.495978707e11;  // m (IAU 2012 B2)
inline constexpr double mu_sun = 1.32712440018e20;           // m^3/s^2 (IAU 2015 B3)

// One row of Table 3.1: the ecliptic elements as the seed prints them.
struct body_elements {
  std::string_view name;
  double a_au = 1.0;                     // semimajor axis, AU
  double e = 0.0;                        // eccentricity
  double i_deg = 0.0;                    // inclination to the ecliptic
  double longitude_of_perihelion_deg = 0.0;  // w~ = raan + argp
  double node_deg = 0.0;                 // longitude of the ascending node raan

  // The elements in metres (given the AU) and radians, argp = w~ - raan.
  [[nodiscard]] orbit_elements elements(double au = astronomical_unit) const;
};

// Table 3.1.
inline constexpr body_elements earth{"earth", 1.0000, 0.0167, 0.0, 102.3, 0.0};
inline constexpr body_elements mars{"mars", 1.5237, 0.0934, 1.850, 335.3, 49.2};

// "earth" or "mars"; anything else throws input_error naming `field`.
const body_elements& body_by_name(std::string_view name, std::string_view field = "bodies");

// Eq. 3.79: J_SI = mu^(3/2) a0^(-5/2) J in kW/kg for mu in m^3/s^2 and a0 in m.
double cost_kw_per_kg(double J, double mu, double a0);

// A Mars-to-Earth transfer as the seed sets it up (section 3.10c): Mars' orbit initial (a0 =
// a_Mars, tau = n_Mars t, tau = 0 at Mars' perihelion), the Earth's orbit the target, ecliptic
// frame. `three_d` keeps Mars' inclination 1.850 deg and node 49.2 deg (else both orbits lie in
// the ecliptic, the longitudes of perihelion kept); `circular_earth` sets the Earth's
// eccentricity to 0 (the seed's E ~ 0 of eq. 3.77, as Melbourne and Saltzer assumed).
struct mars_earth_setup {
  double T = 3.141592653589793;  // in tau = n_Mars t
  double tau0 = 0.0;             // Mars' mean anomaly at departure
  bool three_d = false;
  bool circular_earth = false;
  transfer_target target = transfer_target::orbit;
  double target_phase = 0.0;  // rendezvous: the Earth's mean anomaly at tau = 0
};
nonlinear_problem mars_earth_problem(const mars_earth_setup& setup);

// Days to tau = n t for a body's orbit (mean motion from mu and a), and back.
double days_to_tau(double days, const body_elements& body, double mu = mu_sun,
                   double au = astronomical_unit);
double tau_to_days(double tau, const body_elements& body, double mu = mu_sun,
                   double au = astronomical_unit);

}  // namespace primer::transfer
