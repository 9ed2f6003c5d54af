"""A tapered column's buckling load against its 30-digit value.

A pinned-pinned column of length L whose second moment grows linearly, I(x) = I0 (1 + x / L)
(I = 2 I0 at the top): E I(x) w'' + P w = 0 with w(0) = w(L) = 0.  With t = 1 + x / L and
p = P L^2 / (E I0), t w'' + p w = 0 has the solutions sqrt(t) Z_1(2 sqrt(p t)) (Bessel functions;
Timoshenko & Gere, *Theory of Elastic Stability*, 2nd ed., 1961, ch. 2, bars of variable cross section), so p is the first
root of J_1(2 sqrt(p)) Y_1(2 sqrt(2 p)) - J_1(2 sqrt(2 p)) Y_1(2 sqrt(p)) = 0:
p = 14.5112495395319728428303947908 (mpmath at 40 digits; a shooting of the ODE with mpmath's
Taylor integrator, odefun, gave the same to its 20 digits asked).

The FE: the exact (force-method) tapered element for K, the cubic interpolation's K_G
(:mod:`fem.geometric`): the error falls as h^4 (measured: 16.0 per halving, from 6.2e-4 at 4
elements to 2.4e-6 at 16).
"""
from __future__ import annotations

import mpmath as mp
import pytest

from fem import FrameModel, Section

P_REFERENCE = "14.5112495395319728428303947908"


def bessel_root() -> mp.mpf:
    with mp.workdps(40):
        f = lambda p: (mp.besselj(1, 2 * mp.sqrt(p)) * mp.bessely(1, 2 * mp.sqrt(2 * p))
                       - mp.besselj(1, 2 * mp.sqrt(2 * p)) * mp.bessely(1, 2 * mp.sqrt(p)))
        return mp.findroot(f, 14.0)


def test_the_reference_is_the_bessel_root_to_30_digits():
    assert mp.nstr(bessel_root(), 30) == P_REFERENCE


def tapered_column_factor(n: int) -> float:
    E, I0, L = 2.0e11, 1.0e-6, 2.0
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_member(a, b, Section(E=E, A=1e-3, I=(I0, 2 * I0)), n_elements=n)
    m.fix(a, ["uy", "uz"])
    m.fix(b, ["uy"])
    m.add_load(b, fz=-1.0)
    return m.buckling(1).load_factors[0] * L**2 / (E * I0)


def test_tapered_column_converges_as_h4_to_the_bessel_root():
    p = float(P_REFERENCE)
    errors = [tapered_column_factor(n) / p - 1 for n in (4, 8, 16)]
    assert errors[2] == pytest.approx(2.4e-6, rel=0.05)
    assert 15.0 < errors[0] / errors[1] < 17.5 and 15.0 < errors[1] / errors[2] < 17.0
