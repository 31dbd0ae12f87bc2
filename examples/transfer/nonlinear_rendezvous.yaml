# A rendezvous in the inverse-square field (mu = 1): from a circle of radius 1 to a body on the
# coplanar ellipse a = 1.2, e = 0.05, which is 0.3 rad ahead in mean anomaly at departure, in
# half a revolution of the initial orbit.
problem: power_limited
model: nonlinear
target: rendezvous
initial_orbit: {a: 1, e: 0}
target_orbit: {a: 1.2, e: 0.05, omega: 0.4}
target_phase: 0.3
mu: 1
T: 3.141592653589793
tau0: 0
