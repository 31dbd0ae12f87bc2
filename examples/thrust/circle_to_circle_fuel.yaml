# Minimum-fuel transfer between the circles r = 1 and r = 1.5 (seed 002, sections 2-3): thrust
# a = 0.1, exhaust velocity c = 1, departure point, duration and polar angle all free. The solver
# finds the thrust-coast-thrust structure itself from the switching function (two burns, a coast
# of about half the transfer ellipse); Hohmann's impulsive delta-v is 0.18164.
problem: limited_thrust
criterion: fuel
a: 0.1
c: 1
initial_orbit: {apocenter: 1, pericenter: 1}
target_orbit: {apocenter: 1.5, pericenter: 1.5}
duration: free
polar_angle: free
