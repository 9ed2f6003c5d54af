"""End releases of space beams against closed forms.

Sources: Timoshenko & Gere, *Mechanics of Materials*, Table G-2 and Sect. 10.3 (a propped
cantilever -- clamped at A, pinned at B -- under a uniform load q: R_B = 3 q L / 8,
M_A = q L^2 / 8; a simply supported beam: w_mid = 5 q L^4 / (384 E I)); hand statics of a tripod
of pin-ended bars (tests/test_space_closed_forms.py: N = P l / (3 h), delta = P l^3 / (3 h^2 E A)).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import MechanismError, ModelError, SpaceFrameModel, SpaceSection

E, G, A, IY, IZ, J, L = 2.0e11, 8.0e10, 2e-3, 5e-6, 2e-6, 3e-6, 2.4
SECTION = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J)


@pytest.mark.parametrize("plane, dof, load", [("x-y", "rz", "local_y"), ("x-z", "ry", "local_z")])
def test_propped_cantilever_by_a_release_at_the_pinned_end(plane, dof, load):
    """Clamped at A, the bending rotation of the plane released at the far end of its last
    element (the node B translations held, its rotations fixed: they carry nothing): the
    reaction at B is 3 q L / 8 and the clamping moment q L^2 / 8, the released end carries no
    moment; the other plane, loaded too, stays a cantilever (its root moment q L^2 / 2)."""
    q = 1.5e3
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.add_member(a, b, SECTION, 3, vecxz=(0, 0, 1))   # local axes = global
    m.fix(a)
    m.fix(b, dofs=("uy",) if dof == "rz" else ("uz",))
    m.fix(b, dofs=(dof,), name="the released rotation held")
    m.release(2, "j", dofs=(dof,))
    m.add_member_load(0, q, load)
    sol = m.solve()
    k = 1 if dof == "rz" else 2
    assert sol.reactions()[b][k] == pytest.approx(-3 * q * L / 8, rel=1e-12)
    moment = 5 if dof == "rz" else 4
    assert abs(sol.reactions()[a][moment]) == pytest.approx(q * L**2 / 8, rel=1e-12)
    assert sol.section_end_forces[0, 2, 1, moment] == pytest.approx(0.0, abs=1e-9 * q * L**2)
    assert sol.constraint_force("the released rotation held")[moment] == pytest.approx(0.0, abs=1e-9 * q * L**2)


def test_simply_supported_beam_by_releases_in_both_planes():
    """Both bending rotations released at both supports of a two-element beam (the supports'
    rotations fixed, torsion held at A): w_mid = 5 q L^4 / (384 E I) in each plane."""
    q = 800.0
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    mid = m.add_member(a, b, SECTION, 2, vecxz=(0, 0, 1))[1]
    m.fix(a)
    m.fix(b, dofs=("uy", "uz", "ry", "rz"))
    m.release(0, "i", dofs=("ry", "rz"))
    m.release(1, "j", dofs=("ry", "rz"))
    m.add_member_load(0, q, "local_y", case=0)
    m.add_member_load(0, q, "local_z", case=1)
    sol = m.solve()
    assert sol.displacement(mid, 0)[1] == pytest.approx(5 * q * L**4 / (384 * E * IZ), rel=1e-12)
    assert sol.displacement(mid, 1)[2] == pytest.approx(5 * q * L**4 / (384 * E * IY), rel=1e-12)


def test_pin_ended_tripod_is_a_space_truss():
    """Three beams with both bending rotations released at both ends and the twist at one (axial
    bars), the apex's rotations fixed: N = P l / (3 h) and delta = P l^3 / (3 h^2 E A) -- the
    condensed elements are of exact rank, so no bending is left in them."""
    r, h, P = 1.0, 2.0, 3.0e4
    l = np.hypot(r, h)
    m = SpaceFrameModel()
    apex = m.add_node(0.0, 0.0, h)
    m.fix(apex, dofs=("rx", "ry", "rz"))
    for k, angle in enumerate(np.radians([0.0, 120.0, 240.0])):
        base = m.add_node(r * np.cos(angle), r * np.sin(angle), 0.0)
        m.fix(base)
        m.add_beam(base, apex, SECTION, vecxz=(0.3, 0.5, 1.0))
        m.release(k, "i", dofs=("rx", "ry", "rz"))
        m.release(k, "j", dofs=("ry", "rz"))
    m.add_load(apex, fz=-P)
    sol = m.solve()
    assert sol.displacement(apex)[:3] == pytest.approx([0, 0, -P * l**3 / (3 * h**2 * E * A)], abs=1e-12 * P * l / (E * A))
    N = sol.section_end_forces[0, :, :, 0]
    assert N == pytest.approx(np.full((3, 2), -P * l / (3 * h)), rel=1e-12)
    assert np.abs(sol.section_end_forces[0, :, :, 1:]).max() < 1e-9 * P


def test_all_bending_released_at_a_free_tip_is_a_mechanism():
    """A cantilever's one element with its bending released at the root: the tip can swing --
    the verdict names the tip's transverse DOFs."""
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.add_beam(a, b, SECTION, vecxz=(0, 0, 1))
    m.fix(a)
    m.release(0, "i", dofs=("ry", "rz"))
    m.add_load(b, fy=1.0)
    with pytest.raises(MechanismError) as info:
        m.solve()
    assert {(1, "uy"), (1, "uz")} <= set(info.value.free)


def test_release_misuse_is_named():
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.add_beam(a, b, SECTION, vecxz=(0, 0, 1))
    with pytest.raises(ModelError, match="release: beam 3 does not exist"):
        m.release(3)
    with pytest.raises(ModelError, match="release: end must be 'i' or 'j', got 'k'"):
        m.release(0, "k")
    with pytest.raises(ModelError, match="release: dofs must be some of rx, ry, rz"):
        m.release(0, "j", dofs=("uz",))
