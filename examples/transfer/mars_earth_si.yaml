# Mars orbit to Earth orbit in SI units (`units: SI`): the elements of Table 3.1 written out in
# metres and radians (a = 1.5237 AU and 1 AU with the IAU AU, argp = longitude of perihelion less
# the node), the Sun's mu in m^3/s^2, the duration in days (or T_seconds). The same transfer as
# mars_earth_nonlinear.yaml, which takes them from the built-in bodies; J_SI in kW/kg by eq. 3.79.
problem: power_limited
model: nonlinear
units: SI
mu: 1.32712440018e20
initial_orbit: {a: 227942275585.59, e: 0.0934, i: 0.0322885911618951, Omega: 0.8587019919812102, omega: 4.993386989955777}
target_orbit: {a: 149597870700.0, e: 0.0167, i: 0.0, Omega: 0.0, omega: 1.785471824790199}
target: orbit
T_days: 90
tau0: 0
