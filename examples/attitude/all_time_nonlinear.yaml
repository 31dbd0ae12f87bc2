# The linear time-optimal control of all three axes (eqs. 1.9-1.10) applied open loop to the
# nonlinear rigid-body plant (eqs. 1.4, 1.6): the example of the seed's Fig. 1.9, c = 0.1.
# terminal_miss is the nonlinear plant's |x(T)|.
problem: attitude
actuator: jets
axes: all
criterion: time
c: 0.1
x0: [0.087, 0.0, 0.099, 0.0, 0.090, 0.0]
plant: nonlinear
loop: open
