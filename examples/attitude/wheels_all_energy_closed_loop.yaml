# Reaction wheels on all three axes, minimum-energy closed loop on the nonlinear plant (seed 000,
# section 2.2, Fig. 2.4's state, c = 0.1, k = 1, T = 3): every sample period the fixed-time
# minimum-energy wheel problem (eq. 2.21 with eqs. 2.4-2.5) is re-solved with the remaining time
# T - tau from the plant's state, with the body rates b = L x + y / k that the spinning wheels fix;
# once T - tau is below an axis's minimum settling time (past T: the plant's residual miss) that
# axis re-solves time-optimally, until all angles and rates are within 1e-6. Compare settling_time
# and energy with the open_loop figures.
problem: attitude
actuator: wheels
axes: all
criterion: energy
T: 3.0
c: 0.1
k: 1.0
x0: [0.074, 0.013, 0.134, -0.007, 0.100, 0.000]
plant: nonlinear
loop: closed
sample_period: 0.05
