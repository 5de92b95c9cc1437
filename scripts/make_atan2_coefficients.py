#!/usr/bin/env python3
"""The coefficients of lnss::fastAtan2 (src/core/include/lnss/core/fast_atan2.hpp).

atan(t) = t + t z P(z), z = t^2, for |t| <= tan(pi/8) (the reduced argument): P is the
degree-10 polynomial interpolating f(z) = (atan(sqrt z) - sqrt z) / z^(3/2) at the 11 Chebyshev
nodes of [0, tan(pi/8)^2], computed with mpmath at 50 digits (Debian: python3-mpmath). The
script prints the coefficients (c0 .. c10), the approximation's own largest relative error on
the interval (about 5e-18, far below the 1.1e-16 of one rounding of the double result) and the
two-double splits of pi/4, pi/2 and pi that the header adds the reduced result to.

Usage: python3 scripts/make_atan2_coefficients.py
"""
import mpmath as mp

mp.mp.dps = 50
DEGREE = 10
Z_MAX = mp.tan(mp.pi / 8) ** 2


def f(z):
    t = mp.sqrt(z)
    return (mp.atan(t) - t) / (z * t)


def main():
    nodes = [Z_MAX / 2 * (1 + mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (DEGREE + 1))) for k in range(DEGREE + 1)]
    a = mp.matrix([[x ** j for j in range(DEGREE + 1)] for x in nodes])
    c = mp.lu_solve(a, mp.matrix([f(x) for x in nodes]))
    worst = mp.mpf(0)
    for i in range(1, 2001):
        z = Z_MAX * i / 2000
        t = mp.sqrt(z)
        p = sum(c[j] * z ** j for j in range(DEGREE + 1))
        worst = max(worst, abs((t + t * z * p - mp.atan(t)) / mp.atan(t)))
    for j in range(DEGREE + 1):
        print(f"c{j} = {mp.nstr(c[j], 20, min_fixed=0, max_fixed=0)}")
    print(f"largest relative error of the approximation on [0, tan(pi/8)]: {mp.nstr(worst, 3)}")
    print(f"tan(pi/8) = {mp.nstr(mp.tan(mp.pi / 8), 20)}")
    for name, v in (("pi/4", mp.pi / 4), ("pi/2", mp.pi / 2), ("pi", mp.pi)):
        hi = float(v)
        print(f"{name} = {hi!r} + {float(v - mp.mpf(hi))!r}")


if __name__ == "__main__":
    main()
