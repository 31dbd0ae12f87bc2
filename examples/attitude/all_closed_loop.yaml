# Closed loop on the nonlinear plant: the linear time-optimal problem is re-solved from the plant's
# state every sample period until all angles and rates are within 1e-6 (Fig. 1.9's x0, c = 0.1).
# An asymmetric satellite (inertia A, B, C) on an orbit of eccentricity 0.05.
problem: attitude
actuator: jets
axes: all
criterion: time
c: 0.1
x0: [0.087, 0.0, 0.099, 0.0, 0.090, 0.0]
plant: nonlinear
loop: closed
sample_period: 0.05
inertia: [1.0, 1.2, 0.9]
eccentricity: 0.05
