# Time-optimal reaction-wheel control of roll and yaw (seed 000, section 2.3b, Appendix II):
# the initial state of the seed's Fig. 2.4, c = 0.1, k = 1 (Table 1.2 mode labels; the modes
# Table II.1 admits for these initial body rates are listed in the result).
problem: attitude
actuator: wheels
axes: roll_yaw
criterion: time
c: 0.1
k: 1.0
x0: [0.074, 0.013, 0.134, -0.007]
model: exact
