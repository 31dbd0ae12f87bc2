# Bryson and Ho's maximum-radius transfer (Applied Optimal Control, section 2.7) as a case of seed
# 002's polar formulation: from the unit circle, full thrust for t_f = 3.32, arrival on the largest
# circular orbit. Published r(t_f) = 1.525278.
problem: limited_thrust
criterion: final_radius
formulation: polar
a: 0.1405                 # thrust / (g* M*)
c: 1.8758344459279038     # exhaust velocity: a / mass rate = 0.1405 / 0.0749
initial_orbit: {apocenter: 1, pericenter: 1}
target_orbit: circular
duration: 3.32
polar_angle: free
throttle: always_on
