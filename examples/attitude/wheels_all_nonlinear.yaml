# Reaction wheels on all three axes (seed 000, section 2.2): the linear time-optimal wheel controls
# (roll/yaw eq. 2.4 with Appendix II, pitch eqs. 2.15-2.17) applied open loop to the nonlinear
# satellite with its three motor-driven wheels (eqs. 1.4, 1.6 with the motor torque of eq. 2.1 and
# the wheel speeds as states): the example of the seed's Fig. 2.4, c = 0.1, k = 1. terminal_miss is
# the nonlinear plant's |x(T)|; plant: linear gives the seed's "dotted curves" (miss ~ 1e-12).
problem: attitude
actuator: wheels
axes: all
criterion: time
c: 0.1
k: 1.0
x0: [0.074, 0.013, 0.134, -0.007, 0.100, 0.000]
plant: nonlinear
