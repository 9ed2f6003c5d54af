"""Where load control stops: a limit point (snap-through) and a bifurcation (buckling) are
reported, with the load factor they lie at, never solved past in silence
(``FrameModel.solve_nonlinear``, :mod:`fem.nonlinear`).

Sources: the shallow two-bar (von Mises) truss, whose equilibrium P(v) = 2 k (l_0 - l)(h - v) / l,
l = sqrt(a^2 + (h - v)^2), has its limit load at the maximum of P(v) (Bazant & Cedolin,
*Stability of Structures*, 1991, sec. 2.1 / Crisfield 1991 sec. 9.1; the maximum found here by
scipy from that closed form); the Euler load of a fixed-free column, pi^2 EI / (4 L^2)
(Timoshenko & Gere 1961 ch. 2), where a straight column's tangent stiffness loses positive
definiteness.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from fem import FrameModel, Section
from fem.errors import NonlinearSolveError

A_HALF, H, K = 1.0, 0.2, 1.0e4


def von_mises_truss(P: float, kind: str = "spring") -> tuple[FrameModel, int]:
    """Two springs k -- or two beams released at both ends, E A / l_0 = k -- from the supports
    (+-a, 0) to the apex (0, h), the apex loaded down by P."""
    m = FrameModel()
    left, right, apex = m.add_node(-A_HALF, 0.0), m.add_node(A_HALF, 0.0), m.add_node(0.0, H)
    for end in (left, right):
        m.fix(end)
        if kind == "spring":
            m.add_spring(end, apex, K, direction=np.subtract(m.nodes[apex], m.nodes[end]))
        else:
            beam = m.add_beam(end, apex, Section(E=1.0, A=K * np.hypot(A_HALF, H), I=1.0))
            m.release(beam, "i")
            m.release(beam, "j")
    if kind == "spring":
        m.fix(apex, "rx")
    m.add_load(apex, fz=-P)
    return m, apex


def limit_load() -> float:
    """max_v 2 k (l_0 - l)(h - v) / l of the symmetric truss (closed form, maximized by scipy)."""
    l0 = np.hypot(A_HALF, H)

    def load(v):
        l = np.hypot(A_HALF, H - v)
        return 2.0 * K * (l0 - l) * (H - v) / l

    best = minimize_scalar(lambda v: -load(v), bounds=(0.0, H), method="bounded", options={"xatol": 1e-12})
    return float(load(best.x))


@pytest.mark.parametrize("kind", ["spring", "bar"])
def test_below_the_limit_the_truss_follows_its_closed_form(kind):
    """At 0.8 of the limit load the apex deflection satisfies P(v) = P to 1e-9 (the closed form,
    solved for v by bisection on the stable branch), with chord springs and with beams released
    at both ends (bars; the apex a hinge of releases)."""
    from scipy.optimize import brentq

    P = 0.8 * limit_load()
    m, apex = von_mises_truss(P, kind)
    v = -m.solve_nonlinear(steps=4).displacement(apex)[1]
    l0 = np.hypot(A_HALF, H)
    peak = minimize_scalar(lambda x: -(l0 - np.hypot(A_HALF, H - x)) * (H - x) / np.hypot(A_HALF, H - x),
                           bounds=(0.0, H), method="bounded").x
    exact = brentq(lambda x: 2 * K * (l0 - np.hypot(A_HALF, H - x)) * (H - x) / np.hypot(A_HALF, H - x) - P, 0.0, peak)
    assert v == pytest.approx(exact, rel=1e-9)


def test_past_the_limit_point_the_snap_is_reported_with_its_load_factor():
    """Loaded to 1.5 times its limit load, the truss is reported at a limit point (raised, the
    partial result attached), its last converged load factor within 1e-3 below 1 / 1.5 (the
    bracket is 2^-8 of the increment wide here; no jump to the inverted branch is returned)."""
    P_limit = limit_load()
    m, apex = von_mises_truss(1.5 * P_limit)
    with pytest.raises(NonlinearSolveError, match="limit point") as caught:
        m.solve_nonlinear(steps=5, max_halvings=8, max_iter=15)
    r = caught.value.result
    assert r.status == "limit point" and not r.converged
    assert 0.0 < 1.0 / 1.5 - r.load_factor < 1e-3
    assert -r.displacement(apex)[1] < H                  # still on the upper branch


def test_a_straight_column_past_its_euler_load_is_a_bifurcation():
    """A fixed-free column under 1.2 times pi^2 EI / (4 L^2): its tangent loses positive
    definiteness at the Euler load -- the solve stops there (within 1e-4 relative of the closed
    form at 8 elements), and the bracket agrees with the linearized buckling factor."""
    L, EI = 2.0, 5.0
    P_cr = np.pi**2 * EI / (4 * L**2)
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_member(a, b, Section(E=1.0, A=1e6, I=EI), n_elements=8)
    m.fix(a)
    m.add_load(b, fz=-1.2 * P_cr)
    r = m.solve_nonlinear(steps=6, on_failure="return")     # returned, marked, not raised
    assert r.status == "limit point" and not r.converged and "loses positive definiteness" in r.message
    assert r.load_factor * 1.2 == pytest.approx(1.0, rel=1e-4)
    assert r.load_factor <= m.buckling(1).load_factors[0] <= r.load_factor + 2.0 / 6 / 2**12
