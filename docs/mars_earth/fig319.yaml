# Analogue of Fig. 3.19 of seed 000 (docs/VALIDATION.md, "Figs. 3.19-3.20"): Mars' orbit (Table 3.1,
# 3-D: inclination 1.850 deg, node 49.2 deg) to the Earth's orbit taken circular (as Melbourne and Saltzer assumed, eq. 3.77), target
# orbit (arrival point free), the departure point on Mars' orbit swept by docs/mars_earth/run.sh.
# By time reversal of the power-limited problem (J = 1/2 int |a|^2 in an inverse-square field) this
# is the seed's Earth-to-Mars transfer with the rendezvous point on Mars' orbit where this one departs.
problem: power_limited
model: nonlinear
units: SI
mu: 1.32712440018e20
initial_orbit: {a: 227942275585.59, e: 0.0934, i: 0.0322885911618951, Omega: 0.8587019919812102, omega: 4.993386989955777}
target_orbit: {a: 149597870700.0, e: 0.0, i: 0.0, Omega: 0.0, omega: 0.0}
target: orbit
T_days: 90
tau0: 0
