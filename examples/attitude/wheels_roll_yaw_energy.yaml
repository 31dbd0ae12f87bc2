# Minimum-energy reaction-wheel control of roll and yaw in T = 1 (seed 000, section 2.4b,
# eq. 2.21), from rest in inertial space (eq. 2.18: x2 = c x3, x4 = -c x1), c = 0.1, k = 1.
problem: attitude
actuator: wheels
axes: roll_yaw
criterion: energy
c: 0.1
k: 1.0
T: 1.0
x0: [0.07, 0.005, 0.05, -0.007]
model: exact
