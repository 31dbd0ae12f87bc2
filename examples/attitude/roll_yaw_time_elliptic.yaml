# Time-optimal reaction-jet roll/yaw control on an elliptic orbit (seed 000, section 1.7): eq. (1.7)
# with the orbit's rate c(tau) varying (eq. 1.36 when orbit_rate: seed; here the exact Kepler rate),
# solved exactly as a time-varying problem. `constant_rate` in the result is the seed's replacement
# (c frozen at its value at the start) and its miss when it drives the time-varying plant.
# Fig. 1.9's initial angles; mean rate c = t_m n = 0.3, eccentricity 0.2, perigee 4 time units ahead.
problem: attitude
actuator: jets
axes: roll_yaw
criterion: time
c: 0.3
x0: [0.087, 0.0, 0.099, 0.0]
eccentricity: 0.2
perigee_time: 4.0
