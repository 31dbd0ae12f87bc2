# Time-optimal reaction-jet control of the coupled roll and yaw axes (seed 000, section 1.5b,
# eq. 1.9; Table 1.2 modes). Initial angles of the seed's Fig. 1.9, c = t_m Omega = 0.1.
# x0 = [x1, x2, x3, x4] = [roll, roll rate, yaw, yaw rate], normalised (eq. 1.8).
problem: attitude
actuator: jets
axes: roll_yaw
criterion: time
c: 0.1
x0: [0.087, 0.0, 0.099, 0.0]
model: exact
