"""Tapered space members, one exact element each, against an independent 30-digit quadrature.

A cantilever clamped at its first node, loaded at its last, deforms by the flexibility
integrals of the section laws (Castigliano; Gere & Timoshenko, *Mechanics of Materials*,
Sect. 2.3 and 9.10, for non-uniform members): under a torque T, phi = T int ds / (G J); under a
tip force P along local y, v = P (int (L - s)^2 ds / (E Iz) + int ds / (G Asy)) and rz =
P int (L - s) ds / (E Iz); along local z, w = P (int (L - s)^2 ds / (E Iy) + int ds / (G Asz)) and
ry = -P int (L - s) ds / (E Iy); along x, u = P int ds / (E A).  The integrals here are mpmath's
``quad`` at 30 digits of the laws, which share no code with fem.
"""
from __future__ import annotations

import numpy as np
import pytest

mp = pytest.importorskip("mpmath")

from fem import SpaceFrameModel, SpaceSection  # noqa: E402
from fem.sections import SquaredLinear  # noqa: E402

E, G, L = 200e9, 77e9, 1.7


def _linear(a, b):
    return lambda x: a + (b - a) * x


def _squared(a, b):
    return lambda x: (mp.sqrt(a) + (mp.sqrt(b) - mp.sqrt(a)) * x) ** 2


def _general(x):  # a law only quadrature can integrate (fem takes it as "general": Gauss)
    return 3e-6 * (1 + 0.5 * np.sin(2.0 * x)) if not isinstance(x, mp.mpf) else 3e-6 * (1 + mp.mpf(0.5) * mp.sin(2 * x))


CASES = {
    "linear": (dict(A=(4e-3, 1e-3), Iy=(8e-6, 1e-6), Iz=(2e-6, 5e-6), J=(6e-6, 1.5e-6), Asy=(3e-3, 1e-3),
                    Asz=(2e-3, 2.5e-3)),
               dict(A=_linear(4e-3, 1e-3), Iy=_linear(8e-6, 1e-6), Iz=_linear(2e-6, 5e-6), J=_linear(6e-6, 1.5e-6),
                    Asy=_linear(3e-3, 1e-3), Asz=_linear(2e-3, 2.5e-3))),
    "squared and general": (dict(A=2e-3, Iy=SquaredLinear(9e-6, 1e-6), Iz=lambda x: _general(x),
                                 J=SquaredLinear(4e-6, 9e-6), Asy=None, Asz=1e-3),
                            dict(A=lambda x: mp.mpf(2e-3), Iy=_squared(9e-6, 1e-6), Iz=_general,
                                 J=_squared(4e-6, 9e-6), Asy=None, Asz=lambda x: mp.mpf(1e-3))),
}


def reference(laws):
    """The tip flexibility (6x6 in local axes, forces -> displacements) at 30 digits."""
    with mp.workdps(30):
        def q(f):
            return mp.quad(f, [0, 1]) * L   # s = L xi

        Lm = mp.mpf(L)
        inv = {k: (lambda law, mod: (lambda x: 1 / (mod * law(x))))(v, G if k in ("J", "Asy", "Asz") else E)
               for k, v in laws.items() if v is not None}
        F = np.zeros((6, 6))
        F[0, 0] = q(inv["A"])
        F[3, 3] = q(inv["J"])
        for p, r, I, As, sign in ((1, 5, "Iz", "Asy", 1), (2, 4, "Iy", "Asz", -1)):
            F[p, p] = q(lambda x: (Lm * (1 - x)) ** 2 * inv[I](x)) + (q(inv[As]) if As in inv else 0)
            F[p, r] = F[r, p] = sign * q(lambda x: Lm * (1 - x) * inv[I](x))
            F[r, r] = q(inv[I])
        return F


@pytest.mark.parametrize("name", CASES)
def test_tapered_member_in_torsion_and_biaxial_bending_matches_30_digit_quadrature(name):
    """One exact element along an inclined axis, six unit tip loads in local axes: the tip
    flexibility matches the 30-digit integrals to 1e-12 (closed forms for linear and squared
    laws, adaptive Gauss for the general one)."""
    fem_laws, mp_laws = CASES[name]
    section = SpaceSection(E=E, G=G, **fem_laws)
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    vecxz = np.array([0.0, 1.0, 0.3])
    y = np.cross(vecxz, axis)
    y /= np.linalg.norm(y)
    z = np.cross(axis, y)
    R = np.array([axis, y, z])
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(*(L * axis))
    m.add_beam(root, tip, section, vecxz=vecxz)
    m.fix(root)
    for k in range(6):   # unit force or moment along local axis k % 3
        f = np.zeros(6)
        f[3 * (k // 3): 3 * (k // 3) + 3] = R[k % 3]
        m.add_load(tip, *f, case=k)
    sol = m.solve()
    flex = np.array([np.r_[R @ sol.displacement(tip, k)[:3], R @ sol.displacement(tip, k)[3:]] for k in range(6)]).T
    F = reference(mp_laws)
    assert np.abs(flex - F).max() <= 1e-12 * np.abs(F).max()
    assert np.abs(np.diag(flex) - np.diag(F)).max() <= 1e-12 * np.abs(np.diag(F)).max()
    for k in range(6):
        assert flex[k, k] == pytest.approx(F[k, k], rel=1e-12)
