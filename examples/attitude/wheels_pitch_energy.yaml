# Minimum-energy reaction-wheel control of the pitch axis in a prescribed time (seed 000,
# section 2.4a, eq. 2.21): k = 1, T = 3, x5 = 1.6 lies between (x5^0)_2 = 1.456 and
# (x5^0)max = 1.711, so the motor voltage saturates (a Table 2.2 mode, reported as `mode`).
problem: attitude
actuator: wheels
axes: pitch
criterion: energy
k: 1.0
T: 3.0
x0: [1.6, 0.0]
model: exact
