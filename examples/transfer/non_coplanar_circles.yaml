# Seed 000, section 3.5c (Figs. 3.10-3.12): circles of the same radius inclined by 0.05 rad, the
# line of intersection at phi1 = 0, a quarter revolution; J3 of eq. 3.56 has period pi in tau0 and
# its minimum at tau0 = phi1 - T/2 (mod pi).
problem: power_limited
model: rotating_frame
T: 1.5707963267948966
tau0: optimal
lambda: 0
eps0: 0
i_f: 0.05
Omega_f: 0
