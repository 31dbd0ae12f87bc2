# Minimum fuel from the unit circle to the ellipse of apocenter 1.8 and pericenter 1.4 (seed 002,
# eqs. 3.12-3.15 and 3.24 at arrival), a = 0.1, c = 1, everything else free.
problem: limited_thrust
criterion: fuel
a: 0.1
c: 1
initial_orbit: {energy: -0.5, angular_momentum: 1}
target_orbit: {apocenter: 1.8, pericenter: 1.4}
