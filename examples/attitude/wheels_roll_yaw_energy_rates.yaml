# Minimum-energy reaction-wheel control of roll and yaw in T = 1.4 from a state with initial body
# rates b = (x2 - c x3, x4 + c x1) = (0.205, 0.11) (eq. 2.7; the seed's section 2.4 assumes b = 0):
# the motor energy int u.(u - k y), y the wheel speeds (eqs. 2.1-2.3, 2.20), k = 2, c = 0.1.
# The minimum settling time is 1.1407, so T = 1.4 is feasible; u1 saturates.
problem: attitude
actuator: wheels
axes: roll_yaw
criterion: energy
c: 0.1
k: 2.0
T: 1.4
x0: [0.1, 0.2, -0.05, 0.1]
model: exact
