# Time-optimal reaction-wheel control of the pitch axis (seed 000, section 2.3a, eqs. 2.15-2.17),
# d-c motor damping k = 1, initial pitch 0.1 rad at rest.
problem: attitude
actuator: wheels
axes: pitch
criterion: time
k: 1.0
x0: [0.1, 0.0]
model: exact
