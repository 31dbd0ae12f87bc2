# Bryson and Ho's maximum-radius transfer (bryson_ho_max_radius.yaml) shot in seed 002's
# section-6 formulation, psi as a state: the unknowns are (lambda_r, lambda_theta, lambda, psi,
# lambda_mu) at departure, the propagation integrates H = H0 + a xi mu H1 of eq. (6.5), and the end
# conditions are the polar ones through the canonical map (6.2)-(6.4). `--set
# formulation=orbital_linear` shoots in section 7's variables (theta independent, t(theta_b) = t_f
# a terminal condition). Published r(t_f) = 1.525278; the result also reports the polar solver's
# answer and the difference (polar_comparison).
problem: limited_thrust
criterion: final_radius
formulation: psi_state
a: 0.1405                 # thrust / (g* M*)
c: 1.8758344459279038     # exhaust velocity: a / mass rate = 0.1405 / 0.0749
initial_orbit: {apocenter: 1, pericenter: 1}
target_orbit: circular
duration: 3.32
polar_angle: free
throttle: always_on
