# Minimum-energy transfer between the circles r = 1 and r = 1.5 in a fixed duration 4.5 (about
# 0.7 of a revolution of the unit circle): minimise (1/2) int |u|^2 dt with the thrust bounded,
# |u| <= a = 0.1, exhaust velocity c = 1, departure point and polar angle free. The thrust is never
# cut off; it saturates at |u| = a on two arcs (saturated_arcs). The duration must be given for
# this criterion: with it free the energy falls towards 0 as the duration grows.
problem: limited_thrust
criterion: energy
a: 0.1
c: 1
initial_orbit: {apocenter: 1, pericenter: 1}
target_orbit: {apocenter: 1.5, pericenter: 1.5}
duration: 4.5
polar_angle: free
