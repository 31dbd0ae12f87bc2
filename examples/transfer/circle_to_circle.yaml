# Coplanar circles, radii 1 and 1.1, in three quarters of a revolution from tau0 = 0: the exact J
# equals Gobetz's closed form eq. 3.75 (J0 of eq. 3.76).
problem: power_limited
model: rotating_frame
T: 4.71238898038469
tau0: 0
lambda: 0.1
