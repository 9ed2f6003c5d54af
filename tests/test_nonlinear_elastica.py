"""The elastica: a cantilever under a tip load at large deflection, and one rolled into a circle
by a tip moment, against their closed forms (``FrameModel.solve_nonlinear``, :mod:`fem.nonlinear`).

Sources: Bisshopp & Drucker, "Large deflection of cantilever beams", Q. Appl. Math. 3 (1945)
272-275; Timoshenko & Gere, *Theory of Elastic Stability*, 2nd ed. (1961), sec. 2.7 (the
elastica).  With alpha = P L^2 / EI, k^2 = (1 + sin theta_0) / 2 and phi_1 = asin(1 / (k sqrt 2)):

    sqrt(alpha) = K(k) - F(phi_1, k),                        (fixes theta_0, the tip rotation)
    delta_v / L = 1 - 2 (E(k) - E(phi_1, k)) / sqrt(alpha),  delta_h / L = 1 - sqrt(2 sin theta_0 / alpha),

computed here at 30 digits with mpmath.  The beam is inextensible there: EA L^2 / EI = 1e8 here
(its stretch moves the tip by ~1e-8 of L, far below the tolerance).
"""
from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from fem import FrameModel, Section

EA_OVER_EI = 1.0e8


def elastica(alpha: float) -> tuple[float, float, float]:
    """(delta_h / L, delta_v / L, theta_0) of the inextensible cantilever under a tip load
    (Bisshopp & Drucker 1945), 30 digits."""
    with mp.workdps(30):
        a = mp.mpf(alpha)

        def phi1(m):
            return mp.asin(1 / (mp.sqrt(m) * mp.sqrt(2)))

        m = mp.findroot(lambda m: mp.ellipk(m) - mp.ellipf(phi1(m), m) - mp.sqrt(a),
                        (mp.mpf("0.5") + mp.mpf("1e-12"), 1 - mp.mpf("1e-12")), solver="anderson")
        dv = 1 - 2 * (mp.ellipe(m) - mp.ellipe(phi1(m), m)) / mp.sqrt(a)
        sin0 = 2 * m - 1
        return float(1 - mp.sqrt(2 * sin0 / a)), float(dv), float(mp.asin(sin0))


def cantilever(n: int, load: tuple[float, float, float], angle: float = 0.0, L: float = 2.0, EI: float = 3.0,
               slenderness: float = EA_OVER_EI):
    """A cantilever of ``n`` elements from the origin along ``angle`` (rad), EA L^2 / EI =
    ``slenderness``, the tip loaded by (f_y, f_z, m_x); returns (model, tip)."""
    m = FrameModel()
    a = m.add_node(0.0, 0.0)
    b = m.add_node(L * np.cos(angle), L * np.sin(angle))
    m.add_member(a, b, Section(E=1.0, A=slenderness * EI / L**2, I=EI), n_elements=n)
    m.fix(a)
    m.add_load(b, *load)
    return m, b


def test_the_closed_form_reproduces_the_published_table():
    """Bisshopp & Drucker's table (and Timoshenko & Gere's): at P L^2 / EI = 1 the tip moves
    0.0564 L across and 0.3017 L down, at 10 0.5550 L and 0.8106 L."""
    assert np.round(elastica(1.0)[:2], 4).tolist() == [0.0564, 0.3017]
    assert np.round(elastica(10.0)[:2], 4).tolist() == [0.5550, 0.8106]


@pytest.mark.parametrize("alpha", [1.0, 2.0, 5.0, 10.0])
def test_tip_load_elastica_to_1e_6_at_32_elements(alpha):
    """The tip's two displacements and its rotation to <= 1e-6 relative at 32 elements (measured
    <= 1.3e-7), for P L^2 / EI = 1, 2, 5, 10 (Bisshopp & Drucker 1945)."""
    L, EI = 2.0, 3.0
    m, tip = cantilever(32, (0.0, -alpha * EI / L**2, 0.0), L=L, EI=EI)
    r = m.solve_nonlinear(steps=5)
    dh, dv, theta = elastica(alpha)
    u = r.displacement(tip)
    assert r.converged and r.status == "converged"
    np.testing.assert_allclose([-u[0] / L, -u[1] / L, -u[2]], [dh, dv, theta], rtol=1e-6)


def test_elastica_converges_as_h4():
    """Mesh convergence at P L^2 / EI = 10: the tip deflection's error falls by > 12x per halving
    of the elements (h^4: 16x; measured 16.5x from 8 to 16), to 2.3e-6 at 16 (Bisshopp & Drucker
    1945).  The linear local element (``local="linear"``) converges as h^2 (4x)."""
    L, EI, alpha = 2.0, 3.0, 10.0
    _, dv, _ = elastica(alpha)

    def error(n, local="arch"):
        m, tip = cantilever(n, (0.0, -alpha * EI / L**2, 0.0), L=L, EI=EI)
        return abs(-m.solve_nonlinear(steps=5, local=local).displacement(tip)[1] / L - dv) / dv

    e8, e16 = error(8), error(16)
    assert e8 / e16 > 12.0 and e16 < 3e-6
    l8, l16 = error(8, "linear"), error(16, "linear")
    assert 3.5 < l8 / l16 < 4.5


def test_elastica_in_a_turned_plane_direction():
    """The same cantilever along 35 deg, loaded across itself: the tip's displacement is the
    horizontal one turned by 35 deg (frame invariance), to 1e-6 of the closed form."""
    L, EI, alpha, angle = 2.0, 3.0, 5.0, np.radians(35.0)
    P = alpha * EI / L**2
    c, s = np.cos(angle), np.sin(angle)
    m, tip = cantilever(32, (P * s, -P * c, 0.0), angle=angle, L=L, EI=EI)
    u = m.solve_nonlinear(steps=5).displacement(tip)
    dh, dv, theta = elastica(alpha)
    along, across = u[0] * c + u[1] * s, -u[0] * s + u[1] * c
    np.testing.assert_allclose([-along / L, -across / L, -u[2]], [dh, dv, theta], rtol=1e-6)


@pytest.mark.parametrize("n", [4, 12])
def test_tip_moment_rolls_the_cantilever_into_a_circle(n):
    """M = 2 pi EI / L bends the cantilever into a full circle (curvature M / EI = 2 pi / L): the
    tip comes back to the root, turned by 2 pi (Timoshenko & Gere sec. 2.7; exact for any mesh:
    each element's chord is a side of the regular polygon, its local rotations +-pi / n and
    moment 2 EI (pi / n) / (L / n) = M)."""
    L, EI = 2.0, 3.0
    m, tip = cantilever(n, (0.0, 0.0, 2.0 * np.pi * EI / L), L=L, EI=EI, slenderness=1e4)   # N = 0: EA plays no part
    r = m.solve_nonlinear(steps=8)
    u = r.displacement(tip)
    np.testing.assert_allclose(u, [-L, 0.0, 2.0 * np.pi], atol=1e-9 * L)
    np.testing.assert_allclose(r.forces[:, 2], 2.0 * np.pi * EI / L, rtol=1e-9)   # M_j of every element
    assert np.all(np.abs(r.forces[:, 0]) < 1e-6 * 2.0 * np.pi * EI / L**2)       # no axial force


def test_circle_midpoint_converges_to_the_circle():
    """The node at mid-length goes to the far side of the circle, 2 R = L / pi from the root.  The
    nodes form a regular n-gon whose sides are the elements' chords, shortened by their own
    bending at N = 0 (the shallow arch: u_bar = -theta^T G theta / 2 with theta = (-pi/n, pi/n),
    G = h [[2/15, -1/30], [-1/30, 2/15]], so the chord is h (1 - pi^2 / (6 n^2))): its diameter
    h (1 - pi^2 / (6 n^2)) / sin(pi / n) -> L / pi as h^4 (the arc's chord is 2 R sin(pi / n))."""
    L, EI = 2.0, 3.0

    def gap(n):
        m, _ = cantilever(n, (0.0, 0.0, 2.0 * np.pi * EI / L), L=L, EI=EI, slenderness=1e4)
        r = m.solve_nonlinear(steps=8)
        mid = next(k for k, x in enumerate(m.nodes) if abs(x[0] - L / 2) < 1e-12)
        x = np.add(m.nodes[mid], r.displacement(mid)[:2])
        return abs(np.hypot(*x) - L / np.pi)

    g8, g16 = gap(8), gap(16)
    polygon = (L / 8) * (1.0 - np.pi**2 / 384.0) / np.sin(np.pi / 8) - L / np.pi   # the 8-gon's diameter
    assert g8 == pytest.approx(abs(polygon), rel=1e-6)
    assert 15.0 < g8 / g16 < 17.0


@pytest.mark.slow
@pytest.mark.parametrize("alpha", [1.0, 2.0, 5.0, 10.0])
def test_elastica_mesh_convergence_study(alpha):
    """The study behind the 32 elements: from 4 to 64 elements the tip deflection's error falls
    by 16x per halving (h^4, asserted > 12x while above the 1e-7 floor the beam's stretch at
    EA L^2 / EI = 1e8 sets), and is below 1e-6 at 32 and 64 elements (Bisshopp & Drucker 1945)."""
    L, EI = 2.0, 3.0
    _, dv, _ = elastica(alpha)
    errors = []
    for n in (4, 8, 16, 32, 64):
        m, tip = cantilever(n, (0.0, -alpha * EI / L**2, 0.0), L=L, EI=EI)
        errors.append(abs(-m.solve_nonlinear(steps=5).displacement(tip)[1] / L - dv) / dv)
    for coarse, fine in zip(errors, errors[1:]):
        if fine > 1e-7:
            assert coarse / fine > 12.0
    assert errors[3] < 1e-6 and errors[4] < 1e-6
