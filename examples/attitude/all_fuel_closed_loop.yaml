# Closed-loop fuel-optimal jets on the nonlinear plant: every sample period the fixed-time fuel
# problem (eq. 1.26) is re-solved with the remaining time T - tau from the plant's state; once the
# remaining time is below an axis's minimum settling time that axis re-solves time-optimally,
# until all angles and rates are within 1e-6. Fig. 1.14's x0, c = 0.1, T = 1.
problem: attitude
actuator: jets
axes: all
criterion: fuel
T: 1.0
c: 0.1
x0: [0.103, 0.0, 0.100, 0.0, 0.100, 0.0]
plant: nonlinear
loop: closed
sample_period: 0.05
