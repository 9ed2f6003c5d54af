"""The space co-rotational solve at large rotations against closed forms and a published 3D
benchmark (``SpaceFrameModel.solve_nonlinear``, :mod:`fem.space.nonlinear`).

Sources: the elastica of a cantilever under a tip load (Bisshopp & Drucker, Q. Appl. Math. 3
(1945) 272-275; 30-digit mpmath values from tests/test_nonlinear_elastica.py's closed form), here
in a plane that is no coordinate plane; a tip moment M = 2 pi EI / L rolling a cantilever into a
full circle (Timoshenko & Gere, *Theory of Elastic Stability*, 1961, sec. 2.7) about an axis that
is no coordinate axis; the 45-degree bend cantilever under an out-of-plane tip load of Bathe &
Bolourchi, "Large displacement analysis of three-dimensional beam structures", IJNME 14 (1979)
961-986 (R = 100 in, 1 in x 1 in section, E = 1e7 psi, G J = 8.333e5 lb in^2 as listed with the
problem in OpenFAST's r-test bd_curved_beam; tip displacement at P = 600 lb printed there as
(-13.4, 53.4, -23.5) in (curving direction, load direction, along the root tangent)).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import SpaceFrameModel, SpaceSection
from test_nonlinear_elastica import elastica

AXIS = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
"""The cantilever's axis: along no coordinate axis."""


def skew_cantilever(n: int, L: float = 2.0, EI: float = 3.0, slenderness: float = 1e8):
    """A cantilever of ``n`` elements from the origin along :data:`AXIS`, bending stiffness EI about
    its local z (local y along ``across``, a direction across it in no coordinate plane), EI_y =
    3 EI, GJ = EI; returns (model, tip, across)."""
    across = np.cross(AXIS, [0.3, 0.1, 1.0])
    across /= np.linalg.norm(across)
    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(*(L * AXIS))
    m.add_member(a, b, SpaceSection(E=1.0, G=0.4, A=slenderness * EI / L**2, Iy=3.0 * EI, Iz=EI, J=2.5 * EI),
                 n_elements=n, vecxz=np.cross(AXIS, across))
    m.fix(a)
    return m, b, across


@pytest.mark.slow
@pytest.mark.parametrize("alpha", [1.0, 2.0, 5.0, 10.0])
def test_tip_load_elastica_in_a_skew_plane_to_1e_6(alpha):
    """P L^2 / EI = 1, 2, 5, 10 across the skew cantilever (32 elements): the tip's displacement
    along and across the axis and its rotation to <= 1e-6 relative (measured <= 1.3e-7), the
    rotation about the plane's normal (the out-of-plane motion stays below 1e-9 L)."""
    L, EI = 2.0, 3.0
    m, tip, across = skew_cantilever(32, L, EI)
    m.add_load(tip, *(-alpha * EI / L**2 * across))
    r = m.solve_nonlinear(steps=5)
    dh, dv, theta = elastica(alpha)
    u = r.displacement(tip)
    normal = np.cross(AXIS, across)
    assert r.status == "converged"
    np.testing.assert_allclose([-(u[:3] @ AXIS) / L, -(u[:3] @ across) / L, -(u[3:] @ normal)], [dh, dv, theta],
                               rtol=1e-6)
    assert abs(u[:3] @ normal) < 1e-9 * L and np.linalg.norm(np.cross(u[3:], normal)) < 1e-9


@pytest.mark.parametrize("n", [4, pytest.param(7, marks=pytest.mark.slow)])
def test_tip_moment_rolls_a_skew_cantilever_into_a_circle(n):
    """M = 2 pi EI / L about the skew normal brings the tip back to the root turned by a full turn
    (rotation matrix I again), every element's end moments EI 2 pi / L, no axial force (exact for
    any mesh: the chords are the sides of a regular polygon; Timoshenko & Gere sec. 2.7)."""
    L, EI = 2.0, 3.0
    m, tip, across = skew_cantilever(n, L, EI, slenderness=1e4)
    normal = np.cross(AXIS, across)
    m.add_load(tip, *np.zeros(3), *(2.0 * np.pi * EI / L * normal))
    r = m.solve_nonlinear(steps=8)
    assert r.status == "converged"
    np.testing.assert_allclose(r.u[tip, :3], -L * AXIS, atol=1e-9 * L)
    np.testing.assert_allclose(r.rotations[tip], np.eye(3), atol=1e-9)
    np.testing.assert_allclose(r.forces[:, 6], 2.0 * np.pi * EI / L, rtol=1e-9)   # M_z at end j of every element
    assert np.all(np.abs(r.forces[:, 0]) < 1e-6 * 2.0 * np.pi * EI / L**2)


def bend_cantilever(n: int, P: float) -> tuple[SpaceFrameModel, int]:
    """Bathe & Bolourchi's 45-degree bend: the arc x = R sin(phi), z = R (1 - cos(phi)), phi to pi/4,
    in ``n`` straight elements, fixed at phi = 0, the tip loaded by P along +y."""
    m = SpaceFrameModel()
    s = SpaceSection(E=1e7, G=5e6, A=1.0, Iy=1.0 / 12.0, Iz=1.0 / 12.0, J=1.0 / 6.0)
    nodes = [m.add_node(100.0 * np.sin(p), 0.0, 100.0 * (1.0 - np.cos(p))) for p in np.linspace(0.0, np.pi / 4, n + 1)]
    for i, j in zip(nodes[:-1], nodes[1:]):
        m.add_beam(i, j, s, vecxz=(0.0, 1.0, 0.0))
    m.fix(nodes[0])
    m.add_load(nodes[-1], fy=P)
    return m, nodes[-1]


@pytest.mark.slow
def test_the_45_degree_bend_meets_bathe_and_bolourchi():
    """At P = 600 lb, 8 elements: the tip displacement (-23.5 along the root tangent, 53.4 along
    the load, -13.4 in the curving direction, Bathe & Bolourchi 1979) to 0.2 in (0.4 % of the
    deflection; the published digits are 0.05 apart, formulations differ by ~0.2: Wang et al.
    2015 print -23.7 and -13.5; measured here -23.56, 53.43, -13.55)."""
    m, tip = bend_cantilever(8, 600.0)
    r = m.solve_nonlinear(steps=6)
    assert r.status == "converged"
    np.testing.assert_allclose(r.displacement(tip)[:3], [-23.5, 53.4, -13.4], atol=0.2)


def test_a_bar_on_a_grounded_revolute_turns_as_its_closed_form():
    """A stiff bar on a revolute joint about a skew axis a (its master fixed), held by a rotational
    spring k about a, loaded at its tip by a dead load P across bar and axis: k phi = P L cos(phi)
    (statics of the rigid bar; the bar's own bending, EI = 1e8 k L, moves it by ~1e-8), phi ~ 1
    rad here, to 1e-6; a revolute on a master that may turn solves too (its axis turning with the
    master, :mod:`fem.space.nonlinear_joints`)."""
    from scipy.optimize import brentq

    a = np.array([0.2, -0.4, 1.0]) / np.linalg.norm([0.2, -0.4, 1.0])
    e = np.cross(a, [1.0, 0.3, 0.1])
    e /= np.linalg.norm(e)
    L, k, P = 1.5, 4.0, 2.0 * 4.0 / 1.5
    m = SpaceFrameModel()
    ground, hub = m.add_node(0.0, 0.0, 0.0), m.add_node(0.0, 0.0, 0.0)
    tip = m.add_node(*(L * e))
    EI = 1e8 * k * L
    m.add_member(hub, tip, SpaceSection(E=1.0, G=0.4, A=1e4 * EI / L**2, Iy=EI, Iz=EI, J=EI), n_elements=2, vecxz=a)
    m.fix(ground)
    m.revolute(ground, hub, a, name="hinge")
    m.add_rotational_spring(ground, hub, k, axis=a)
    m.add_load(tip, *(P * np.cross(a, e)))
    r = m.solve_nonlinear(steps=4)
    phi = brentq(lambda x: k * x - P * L * np.cos(x), 0.0, np.pi / 2)
    np.testing.assert_allclose(r.displacement(hub)[3:], phi * a, rtol=1e-6, atol=1e-9)
    free = SpaceFrameModel()
    n0, n1 = free.add_node(0.0, 0.0, 0.0), free.add_node(0.0, 0.0, 0.0)
    n2 = free.add_node(*(L * e))
    free.add_beam(n1, n2, SpaceSection(E=1.0, G=0.4, A=1.0, Iy=1.0, Iz=1.0, J=1.0), vecxz=a)
    free.fix(n0, ["ux", "uy", "uz"])
    free.add_rotational_spring(n0, None, 1.0, axis=(1.0, 0.0, 0.0))
    free.add_rotational_spring(n0, None, 1.0, axis=(0.0, 1.0, 0.0))
    free.add_rotational_spring(n0, None, 1.0, axis=(0.0, 0.0, 1.0))
    free.revolute(n0, n1, a, name="loose hinge")
    free.add_rotational_spring(n0, n1, 1.0, axis=a)
    free.add_load(n2, fx=1e-3)
    assert free.solve_nonlinear(steps=2).converged     # modelled (tests/test_space_nonlinear_joints.py)


def test_a_prescribed_tip_rotation_of_a_half_turn_rolls_a_semicircle():
    """The tip's rotation prescribed to pi about the skew normal n (a support with values, grown
    with the load factor as a turn about its fixed axis): constant curvature, the tip's reaction
    the moment pi EI / L about n (Timoshenko & Gere sec. 2.7), and -- with the linear local
    element, whose chords keep their length at N = 0 -- the nodes a regular polygon inscribed in
    the semicircle: chord k of length h = L / n along (k + 1/2) pi / n from the root's axis."""
    L, EI, n = 2.0, 3.0, 4
    m, tip, across = skew_cantilever(n, L, EI, slenderness=1e4)
    normal = np.cross(AXIS, across)
    m.fix(tip, ["rx", "ry", "rz"], values=list(np.pi * normal))
    r = m.solve_nonlinear(steps=4, local="linear")
    assert r.status == "converged"
    angles = (np.arange(n) + 0.5) * np.pi / n
    polygon = L / n * (np.cos(angles).sum() * AXIS + np.sin(angles).sum() * across)
    np.testing.assert_allclose(r.u[tip, :3], polygon - L * AXIS, atol=1e-9 * L)
    np.testing.assert_allclose(r.constraint_forces[tip, 3:], np.pi * EI / L * normal, rtol=1e-8, atol=1e-9 * EI / L)
