# Mars orbit to Earth orbit (section 3.10c, Table 3.1 built in), 3-D, in 90 days (Fig. 3.19's
# duration), by the exact linearisation about Mars' orbit (the Tschauner-Hempel equations, any
# eccentricity, solved exactly by the LQ engine; the Earth's orbit mapped exactly into the frame of
# Mars' point O and re-linearised about the arrival point until it settles), departing at the
# global minimum of J over Mars' mean anomaly. J in the nonlinear model's units and in kW/kg.
problem: power_limited
model: elliptic_linear
bodies: [mars, earth]
target: orbit
T_days: 90
tau0: optimal
