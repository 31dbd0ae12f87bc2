# Fuel-optimal reaction-jet pitch control on an elliptic orbit (seed 000, section 1.7): the pitch is
# forced by the orbit's angular acceleration, x6' = u3 - c'(tau) (eq. 1.7, third row), with c(tau)
# of eq. (1.36) (orbit_rate: seed). Settling time T prescribed; `constant_rate` is the seed's
# replacement (no forcing) and its miss on the forced plant.
problem: attitude
actuator: jets
axes: pitch
criterion: fuel
c: 0.5
x0: [0.2, -0.05]
T: 1.5
eccentricity: 0.3
orbit_rate: seed
perigee_time: 1.0
