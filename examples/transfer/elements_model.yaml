# The orbital-element theory of sections 3.6-3.9 (eqs. 3.65, 3.70-3.72): a 5 % larger orbit of
# eccentricity 0.06 with its perigee 0.5 rad ahead and inclined by 0.02 rad, half a revolution,
# optimal departure; the exact LQ solution beside the closed-form cost eq. 3.74.
problem: power_limited
model: elements
T: 3.141592653589793
tau0: optimal
lambda: 0.05
eps0: 0.05
E: 1.2
omega_f: 0.5
i_f: 0.02
Omega_f: 1.0
