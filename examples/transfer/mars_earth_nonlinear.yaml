# Mars orbit to Earth orbit (section 3.10c, Table 3.1 built in), 3-D with Mars' inclination 1.850
# deg and node 49.2 deg, in 90 days (Fig. 3.19's duration), departing at Mars' perihelion: the
# nonlinear inverse-square solution by indirect shooting from the Tschauner-Hempel start, J in
# kW/kg by eq. 3.79, and the linear start's J beside it.
problem: power_limited
model: nonlinear
bodies: [mars, earth]
target: orbit
T_days: 90
tau0: 0
