# Accuracy study (docs/ACCURACY.md): the nonlinear power-limited orbit transfer in the seed's
# parameters (a0 = 1, mu = 1; target a = 1 + lambda, e_f = eps0 E, coplanar, apse lines aligned),
# beside every linear model's J for the same transfer (`linear_models`). Swept by `primer map`.
problem: power_limited
model: nonlinear
target: orbit
lambda: 0.1
eps0: 0.1
E: 1
T: 3.141592653589793
tau0: 0
