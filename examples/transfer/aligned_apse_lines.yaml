# Seed 000, section 3.5a (Figs. 3.3-3.6): coplanar ellipses of the same eccentricity with aligned
# apse lines, the target's semilatus rectum 10 % larger, half a revolution, optimal departure.
# The seed's rule eq. 3.50 (tau0 = -T/2 + (n - 1) pi) is reported beside the exact optimum.
problem: power_limited
model: rotating_frame
expansion: exact
target: orbit
T: 3.141592653589793
tau0: optimal
lambda: 0.1
eps0: 0.05
E: 1
omega_f: 0
