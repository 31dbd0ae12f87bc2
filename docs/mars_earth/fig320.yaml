# Analogue of Fig. 3.20 of seed 000 (docs/VALIDATION.md, "Figs. 3.19-3.20"): Mars' orbit (Table 3.1,
# in the ecliptic, longitude of perihelion 335.3 deg kept) to the Earth's orbit taken circular (as Melbourne and Saltzer assumed, eq. 3.77), target
# orbit (arrival point free), the departure point on Mars' orbit swept by docs/mars_earth/run.sh.
# By time reversal of the power-limited problem (J = 1/2 int |a|^2 in an inverse-square field) this
# is the seed's Earth-to-Mars transfer with the rendezvous point on Mars' orbit where this one departs.
problem: power_limited
model: nonlinear
units: SI
mu: 1.32712440018e20
initial_orbit: {a: 227942275585.59, e: 0.0934, i: 0.0, Omega: 0.0, omega: 5.852088981936987}
target_orbit: {a: 149597870700.0, e: 0.0, i: 0.0, Omega: 0.0, omega: 0.0}
target: orbit
T_days: 90
tau0: 0
