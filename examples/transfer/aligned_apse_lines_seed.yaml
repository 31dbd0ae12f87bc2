# Section 3.5a by the seed's own first-order theory (sections 3.3-3.4, Appendix III: the 26 linear
# equations, J = J0 + eps J1 of eq. 3.32), its departure the minimum of J0 + eps J1; the exact
# J of the same equations at that departure is reported beside it (exact_cost).
problem: power_limited
model: rotating_frame
expansion: seed
T: 3.141592653589793
tau0: optimal
lambda: 0.1
eps0: 0.05
E: 1
omega_f: 0
