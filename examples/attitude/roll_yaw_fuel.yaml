# Fuel-optimal reaction-jet control of the coupled roll and yaw axes with a prescribed settling
# time (seed 000, section 1.6b, eqs. 1.26-1.28; Table 1.4 modes). Initial angles of the seed's
# Fig. 1.14, c = t_m Omega = 0.1, T = 1 (the case of Fig. 1.12).
problem: attitude
actuator: jets
axes: roll_yaw
criterion: fuel
c: 0.1
T: 1.0
x0: [0.103, 0.0, 0.100, 0.0]
model: exact
