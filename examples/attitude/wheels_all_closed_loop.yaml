# Reaction wheels on all three axes, closed loop on the nonlinear plant (seed 000, section 2.2,
# Fig. 2.4's state, c = 0.1, k = 1): every sample period the linear time-optimal wheel problem
# (eqs. 2.4-2.5) is re-solved from the plant's state, with the body rates b that the spinning
# wheels fix (b = L x + y / k), until all angles and rates are within 1e-6. Compare
# settling_time and energy with the open_loop figures.
problem: attitude
actuator: wheels
axes: all
criterion: time
c: 0.1
k: 1.0
x0: [0.074, 0.013, 0.134, -0.007, 0.100, 0.000]
plant: nonlinear
loop: closed
sample_period: 0.05
