# Fuel-optimal reaction-jet control of the pitch axis with a prescribed settling time T
# (seed 000, section 1.6a, eqs. 1.30-1.34). F = int |u3| d tau (eq. 1.26).
problem: attitude
actuator: jets
axes: pitch
criterion: fuel
x0: [0.3, 0.0]
T: 2.0
method: closed_form
