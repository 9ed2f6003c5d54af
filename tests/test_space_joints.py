"""The space joints (prismatic, cylindrical, universal) by hand: each joint lets through exactly
the relative motions it frees, which a spring across it then carries (the relative motion is
the spring's load over its stiffness), and transmits the rest rigidly.  Sources: the joints'
definitions (Shabana, *Computational Dynamics*, Ch. 3: the constraint equations of the
prismatic, cylindrical and universal joints) and the cantilever tip formulas (Timoshenko &
Gere): a tip force F bends w = F L^3 / (3 E I), stretches F L / (E A); a tip moment M turns
M L / (E I) or, about the axis, M L / (G J)."""
from __future__ import annotations

import numpy as np
import pytest

from fem import MechanismError, ModelError, SpaceFrameModel, SpaceSection

E, G, A, IY, IZ, J, L = 2.1e11, 8.0e10, 2e-3, 3e-6, 1e-6, 2e-6, 1.1
SECTION = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J)
BEAM = np.array([L / (E * A), L**3 / (3 * E * IZ), L**3 / (3 * E * IY)])   # tip force -> tip motion, local = global
TWIST = np.array([L / (G * J), L / (E * IY), L / (E * IZ)])                  # tip moment -> tip rotation


def jointed_cantilever(joint, *axes):
    """Ground node a, coincident node b joined to it by ``joint``, a cantilever b -> c along x."""
    m = SpaceFrameModel()
    a, b, c = m.add_node(0, 0, 0), m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.fix(a)
    getattr(m, joint)(a, b, *axes)
    m.add_beam(b, c, SECTION, vecxz=(0, 0, 1))
    return m, a, b, c


def test_prismatic_slides_along_its_direction_only():
    """Slider along the inclined unit d with a spring k along d: a tip force F d moves the tip by
    F d / k (the slide) plus the cantilever's own F d_k BEAM_k; a tip moment is carried rigidly."""
    d, k, F = np.array([0.48, 0.6, 0.64]), 3.0e5, 800.0
    m, a, b, c = jointed_cantilever("prismatic", d)
    m.add_spring(a, b, k, direction=d)
    m.add_load(c, *(F * d), case=0)
    m.add_load(c, mx=10.0, my=20.0, mz=30.0, case=1)
    sol = m.solve()
    assert sol.displacement(c, 0)[:3] == pytest.approx(F * d / k + F * d * BEAM, rel=1e-11)
    assert sol.displacement(b, 1) == pytest.approx(np.zeros(6), abs=1e-14)
    assert sol.displacement(c, 1)[3:] == pytest.approx(np.array([10.0, 20.0, 30.0]) * TWIST, rel=1e-11)


def test_cylindrical_slides_along_and_turns_about_its_axis():
    """A cylindrical joint about the beam's axis x with an axial spring k and a torsion spring
    kt: a tip force F x moves F / k + F L / (E A); a torque T x turns T / kt + T L / (G J); a
    transverse tip force meets the joint's full rigidity across the axis (the cantilever alone)."""
    k, kt, F, T = 2.0e5, 4.0e3, 500.0, 60.0
    m, a, b, c = jointed_cantilever("cylindrical", (1.0, 0.0, 0.0))
    m.add_spring(a, b, k, direction=(1, 0, 0))
    m.add_rotational_spring(a, b, kt, axis=(1, 0, 0))
    m.add_load(c, fx=F, mx=T, case=0)
    m.add_load(c, fy=F, case=1)
    sol = m.solve()
    assert sol.displacement(c, 0)[[0, 3]] == pytest.approx([F / k + F * BEAM[0], T / kt + T * TWIST[0]], rel=1e-12)
    assert sol.displacement(c, 1)[1] == pytest.approx(F * BEAM[1], rel=1e-12)


def test_universal_turns_about_both_axes_and_holds_the_third():
    """A universal joint with the orthogonal inclined axes a1, a2 and rotational springs k1, k2
    about them: a moment M1 a1 + M2 a2 + M3 n (n = a1 x a2) at the joint's slave turns it by
    M1 / k1 a1 + M2 / k2 a2 -- the joint carries M3 -- and without the springs it is a mechanism
    of those two rotations."""
    a1 = np.array([1.0, 2.0, 2.0]) / 3.0
    a2 = np.cross(a1, [0.0, 0.0, 1.0])
    a2 /= np.linalg.norm(a2)
    n = np.cross(a1, a2)
    k1, k2, M = 5.0e3, 2.0e3, np.array([30.0, -40.0, 70.0])
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(0, 0, 0)
    m.fix(a)
    m.universal(a, b, a1, a2)
    m.add_load(b, *np.r_[0.0, 0.0, 0.0, M[0] * a1 + M[1] * a2 + M[2] * n])
    with pytest.raises(MechanismError) as info:
        m.solve()
    assert {dof for _, dof in info.value.free} <= {"rx", "ry", "rz"}
    m.add_rotational_spring(a, b, k1, axis=a1)
    m.add_rotational_spring(a, b, k2, axis=a2)
    sol = m.solve()
    assert sol.displacement(b)[3:] == pytest.approx(M[0] / k1 * a1 + M[1] / k2 * a2, rel=1e-12, abs=1e-15)
    assert sol.constraint_force([c.name for c in m.constraints if c.kind == "universal"][0])[3:] @ n == \
        pytest.approx(-M[2], rel=1e-12)


def test_joint_misuse_is_named():
    m = SpaceFrameModel()
    a, b, c = m.add_node(0, 0, 0), m.add_node(0, 0, 0), m.add_node(1, 0, 0)
    with pytest.raises(ModelError, match="universal 0: axis1 .* and axis2 .* are not orthogonal"):
        m.universal(a, b, (1, 0, 0), (1, 1, 0))
    with pytest.raises(ModelError, match="prismatic 0: direction must be a non-zero"):
        m.prismatic(a, b, (0, 0, 0))
    with pytest.raises(ModelError, match="cylindrical 0: node 0 and node 2 must coincide"):
        m.cylindrical(a, c, (1, 0, 0))
    assert m.constraints == []


def test_joint_forces_both_sides_of_a_rigid_link_obey_newtons_third_law():
    """A clamped node a carrying node b on a rigid arm r = (0.4, -0.3, 0.5) (nothing else): a
    load (F, M) at b is carried by the link alone, which exerts (-F, -M) on b and (F, M + r x F)
    on a; the support's reaction at a is the opposite of that (hand statics)."""
    r, F, M = np.array([0.4, -0.3, 0.5]), np.array([100.0, -250.0, 75.0]), np.array([12.0, 30.0, -8.0])
    m = SpaceFrameModel()
    a, b = m.add_node(0.1, 0.2, 0.3), m.add_node(*(np.array([0.1, 0.2, 0.3]) + r))
    m.fix(a, name="clamp")
    m.rigid_link(a, b, name="arm")
    m.add_load(b, *F, *M)
    sol = m.solve()
    sides = sol.joint_forces("arm")
    assert sides["slave"][0] == b and sides["master"][0] == a
    assert sides["slave"][1] == pytest.approx(np.r_[-F, -M], rel=1e-12)
    assert sides["master"][1] == pytest.approx(np.r_[F, M + np.cross(r, F)], rel=1e-12)
    assert sol.joint_forces("clamp")["slave"][1] == pytest.approx(-np.r_[F, M + np.cross(r, F)], rel=1e-12)
    assert sol.reactions()[a] == pytest.approx(-np.r_[F, M + np.cross(r, F)], rel=1e-12)
