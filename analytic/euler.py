"""Euler buckling loads of the machines' two-force bars, taper included.

A bar pinned at both ends (length L, modulus E, second moment I(x) along it) buckles under the
smallest compression P of E I(x) w'' + P w = 0, w(0) = w(L) = 0 (Timoshenko & Gere, *Theory of
Elastic Stability*, 2nd ed., 1961, ch. 2: bars of variable cross section).  Uniform: the Euler
load pi^2 E I / L^2.  Tapered: the ODE is shot from w(0) = 0, w'(0) = 1 (scipy's DOP853 at
rtol 1e-12) and w(L) = 0 solved for P by Brent's method between the Euler loads of the smallest
and the largest I (Sturm's comparison theorem brackets the root there).  ``count`` parallel bars
buckle together at count times one bar's load.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

RTOL = 1e-12
"""The relative tolerance of the shooting and of the root."""


def euler_load(E: float, inertia: Callable[[np.ndarray], np.ndarray], L: float, count: int = 1) -> float:
    """The buckling load (N) of ``count`` parallel pin-ended bars of length ``L`` (m), modulus ``E``
    (Pa) and second moment ``inertia(xi)`` (m^4, xi = x / L from 0 to 1, per bar).

    >>> round(float(euler_load(2e11, lambda xi: 1e-8 + 0 * xi, 1.0) / (np.pi**2 * 2e3)), 12)
    1.0
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    xi = np.linspace(0.0, 1.0, 65)
    values = np.asarray(inertia(xi), dtype=float)
    lo, hi = (np.pi**2 * E * v / L**2 for v in (values.min(), values.max()))
    if np.isclose(lo, hi, rtol=1e-14, atol=0.0):
        return count * lo

    def end(P: float) -> float:  # w(1) in xi: w'' + P L^2 / (E I(xi)) w = 0
        k = P * L * L / E
        sol = solve_ivp(lambda s, y: [y[1], -k * y[0] / float(inertia(np.array(s)))], (0.0, 1.0), [0.0, 1.0],
                        method="DOP853", rtol=RTOL, atol=1e-14)
        return float(sol.y[0, -1])

    return count * brentq(end, lo * (1 - 1e-12), hi * (1 + 1e-12), xtol=1e-300, rtol=4 * np.finfo(float).eps * 16)


def linear_law(start: float, end: float) -> Callable[[np.ndarray], np.ndarray]:
    """I(xi) = start + (end - start) xi."""
    return lambda xi: start + (end - start) * np.asarray(xi)


def square_law(area_start: float, area_end: float) -> Callable[[np.ndarray], np.ndarray]:
    """I(xi) = A(xi)^2 / 12 of a solid square bar whose area is linear in xi."""
    return lambda xi: (area_start + (area_end - area_start) * np.asarray(xi)) ** 2 / 12.0
