# Minimum fuel from the unit circle to the ellipse of apocenter 1.8 and pericenter 1.4 with the
# polar angle fixed (seed 002 eqs. 3.14-3.15, 3.26-3.27), shot in the section-6 formulation with
# the thrust angle psi a state: unknowns (lambda_r, lambda_theta, lambda, psi, lambda_mu) at
# departure and t(b); lambda_theta is the isoperimetric constant the fixed angle determines. The
# end conditions are the polar ones on F's end point mapped by (6.2)-(6.4) (docs/SEEDS.md). Started
# from the impulsive start or the polar solution mapped into these variables; the polar solver's
# cost is reported beside (polar_comparison).
problem: limited_thrust
criterion: fuel
formulation: psi_state
a: 0.1
c: 1
initial_orbit: {apocenter: 1, pericenter: 1}
target_orbit: {apocenter: 1.8, pericenter: 1.4}
duration: free
polar_angle: 3.2
