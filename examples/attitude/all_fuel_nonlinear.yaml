# Fuel-optimal control of all three axes in T = 1 (roll/yaw eqs. 1.26-1.28 and pitch 1.30), applied
# open loop to the nonlinear plant: the example of the seed's Fig. 1.14, c = 0.1.
problem: attitude
actuator: jets
axes: all
criterion: fuel
T: 1.0
c: 0.1
x0: [0.103, 0.0, 0.100, 0.0, 0.100, 0.0]
plant: nonlinear
loop: open
