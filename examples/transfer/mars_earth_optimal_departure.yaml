# Mars orbit to Earth orbit in 90 days, 3-D, nonlinear (inverse-square field), departing at the
# global minimum of the nonlinear J over Mars' mean anomaly: the Tschauner-Hempel J scanned over
# [0, 2 pi) for the candidates, the nonlinear problem solved at the best of them, then Brent's
# method on the nonlinear J. `departure` reports the linear optimum beside it and the solves taken.
problem: power_limited
model: nonlinear
bodies: [mars, earth]
target: orbit
T_days: 90
tau0: optimal
