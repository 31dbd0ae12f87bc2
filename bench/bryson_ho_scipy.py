#!/usr/bin/env python3
"""Bryson-Ho maximum-radius transfer by scipy's solve_bvp (collocation), the reference the issue
compares primer's indirect solve with. Same necessary conditions as primer (Mayer form, see
include/primer/thrust/max_radius.hpp): states r, u_r, u_theta; multipliers l_r, l_u, l_v; thrust
acceleration a / (1 - mdot t) along (l_u, l_v); boundary conditions r(0) = 1, u_r(0) = 0,
u_theta(0) = 1, u_r(T) = 0, u_theta(T) = r(T)^(-1/2), l_r(T) = 1 + l_v(T) / (2 r(T)^(3/2)).
The initial mesh guess is a hand-made rough shape (scipy needs one; primer needs none).

Usage: /usr/bin/python3 bench/bryson_ho_scipy.py [runs]   (Debian python3-scipy)
Prints r(T), the residual reached and the median wall time of `runs` solves at tol 1e-8.
"""
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_bvp

A, MDOT, T = 0.1405, 0.0749, 3.32


def rhs(t, y):
    r, u, v, lr, lu, lv = y
    acc = A / (1.0 - MDOT * t)
    n = np.hypot(lu, lv)
    s, c = lu / n, lv / n
    return np.vstack([
        u,
        v * v / r - 1.0 / r**2 + acc * s,
        -u * v / r + acc * c,
        lu * (v * v / r**2 - 2.0 / r**3) - lv * u * v / r**2,
        -lr + lv * v / r,
        -2.0 * lu * v / r + lv * u / r,
    ])


def bc(ya, yb):
    r, u, v, lr, lu, lv = yb
    return np.array([ya[0] - 1.0, ya[1], ya[2] - 1.0, u, v - r**-0.5, lr - 1.0 - lv / (2.0 * r**1.5)])


def solve():
    t = np.linspace(0.0, T, 41)
    s = t / T
    guess = np.vstack([1.0 + 0.5 * s, 0.3 * np.sin(np.pi * s), 1.0 - 0.2 * s, np.ones_like(t),
                       0.8 - 1.6 * s, 0.6 * np.ones_like(t)])
    return solve_bvp(rhs, bc, t, guess, tol=1e-8, max_nodes=100000)


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        sol = solve()
        times.append(time.perf_counter() - start)
    print(f"scipy solve_bvp tol 1e-8: status {sol.status} ({sol.message}), r(T) = {sol.y[0, -1]:.10f}, "
          f"max rms residual {sol.rms_residuals.max():.2e}, nodes {sol.x.size}, "
          f"median {1e3 * statistics.median(times):.1f} ms over {runs} runs")


if __name__ == "__main__":
    main()
