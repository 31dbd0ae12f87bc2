# Seed 000, section 3.5b (Fig. 3.8): opposite apse lines (omega_f = pi), same eccentricity; the
# seed's rule eq. 3.54 (tau0 = -T/2 + n pi) reported beside the exact optimum.
problem: power_limited
model: rotating_frame
T: 4.71238898038469
tau0: optimal
lambda: 0.1
eps0: 0.05
E: 1
omega_f: 3.141592653589793
