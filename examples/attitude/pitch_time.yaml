# Time-optimal reaction-jet control of the pitch axis (seed 000, section 1.5a, eqs. 1.18-1.20).
# Normalised units of eq. (1.8): x5 = pitch angle [rad], x6 = d x5 / d tau, tau = t / t_m.
problem: attitude
actuator: jets
axes: pitch
criterion: time
x0: [0.2, 0.0]
method: closed_form
