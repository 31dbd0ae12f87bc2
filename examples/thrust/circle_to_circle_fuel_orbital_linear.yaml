# Minimum fuel between the circles r = 1 and r = 1.5 (circle_to_circle_fuel.yaml) shot in seed
# 002's section-7 orbital-linear formulation: theta the independent variable, unknowns
# (Lambda_z, Lambda_t, Lambda_u_r, Lambda_u_theta, Lambda_mu) at departure and theta(b), the
# burns found by the engine's switching function on that formulation's extremal, the end
# conditions derived in it (docs/SEEDS.md). Started from the impulsive (Hohmann) start mapped
# into these variables; the polar solver's cost is reported beside (polar_comparison).
problem: limited_thrust
criterion: fuel
formulation: orbital_linear
a: 0.1
c: 1
initial_orbit: {apocenter: 1, pericenter: 1}
target_orbit: {apocenter: 1.5, pericenter: 1.5}
duration: free
polar_angle: free
