# Minimum fuel from a fixed departure state (off the circle: r = 1, u_r = 0.05, u_theta = 1.02) to
# the circle r = 1.5 in a fixed duration (seed 002 eq. 3.28), shot in the section-7 orbital-linear
# formulation: theta the independent variable and t a state, so the duration is the terminal
# condition t(b) = T and Lambda_t = -H the unknown constant it determines; unknowns
# (Lambda_z, Lambda_t, Lambda_u_r, Lambda_u_theta, Lambda_mu) at departure and theta(b), the end
# conditions derived in F (docs/SEEDS.md). The polar solver's cost is reported beside.
problem: limited_thrust
criterion: fuel
formulation: orbital_linear
a: 0.1
c: 1
initial_state: {r: 1, theta: 0.3, u_r: 0.05, u_theta: 1.02}
target_orbit: {apocenter: 1.5, pericenter: 1.5}
duration: 4.5
polar_angle: free
