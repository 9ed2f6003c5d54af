"""Member loads and self-weight of space beams against closed forms and the plane solver.

Sources: Timoshenko & Gere, *Mechanics of Materials*, Table G-1 (a cantilever under a uniform
load q: tip deflection q L^4 / (8 E I), rotation q L^3 / (6 E I), root moment q L^2 / 2; the
shear deflection q L^2 / (2 G As) of a Timoshenko cantilever); the plane solver (verified on its
own against closed forms and OpenSees) for tapered members under linear loads and gravity,
built in the plane x = 0 as in tests/test_space_plane_in_space.py.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, Section, SpaceFrameModel, SpaceSection

E, G, A, IY, IZ, J = 2.0e11, 8.0e10, 2e-3, 5e-6, 2e-6, 3e-6


def cantilever(section, L=1.6, n=2):
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.add_member(root, tip, section, n, vecxz=(0, 0, 1))   # local axes = global
    m.fix(root)
    return m, root, tip, L


@pytest.mark.parametrize("shear", [False, True])
def test_uniform_load_on_a_cantilever_in_both_planes(shear):
    """q along local y: v = q L^4 / (8 E Iz) (+ q L^2 / (2 G Asy)), rz = q L^3 / (6 E Iz);
    along local z: w = q L^4 / (8 E Iy) (+ q L^2 / (2 G Asz)), ry = -q L^3 / (6 E Iy); the root's
    resultants Vy = q L, Mz = q L^2 / 2 (and Vz = q L, My = -q L^2 / 2), at mid-span q L^2 / 8."""
    Asy, Asz = (1.5e-3, 1.1e-3) if shear else (None, None)
    s = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, Asy=Asy, Asz=Asz)
    m, root, tip, L = cantilever(s)
    q = 1.2e3
    m.add_member_load(0, q, "local_y", case=0)
    m.add_member_load(0, q, "local_z", case=1)
    sol = m.solve()
    sy = q * L**2 / (2 * G * Asy) if shear else 0.0
    sz = q * L**2 / (2 * G * Asz) if shear else 0.0
    assert sol.displacement(tip, 0)[[1, 5]] == pytest.approx([q * L**4 / (8 * E * IZ) + sy, q * L**3 / (6 * E * IZ)],
                                                             rel=1e-12)
    assert sol.displacement(tip, 1)[[2, 4]] == pytest.approx([q * L**4 / (8 * E * IY) + sz, -q * L**3 / (6 * E * IY)],
                                                             rel=1e-12)
    R = sol.section_end_forces   # (case, element, end, 6); element 0 runs from the root to mid-span
    assert R[0, 0, :, 1] == pytest.approx([q * L, q * L / 2], rel=1e-12)
    assert R[0, 0, :, 5] == pytest.approx([q * L**2 / 2, q * L**2 / 8], rel=1e-12)
    assert R[1, 0, :, 2] == pytest.approx([q * L, q * L / 2], rel=1e-12)
    assert R[1, 0, :, 4] == pytest.approx([-q * L**2 / 2, -q * L**2 / 8], rel=1e-12)
    assert sol.reactions(0)[root] == pytest.approx([0, -q * L, 0, 0, 0, -q * L**2 / 2], abs=1e-9)


def test_self_weight_of_an_inclined_cantilever():
    """rho A g on a member along (3, 0, 4) / 5 (L = 5 m): the reactions carry the whole weight
    W = rho A g L, and the root moment W times the lever arm of the centroid, 1.5 m; the tip
    deflection across the member is (g . local z) rho A L^4 / (8 E Iy)."""
    rho = 7850.0
    s = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, rho=rho)
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(3, 0, 4)
    m.add_member(root, tip, s, 4, vecxz=(0, 0, 1))
    m.fix(root)
    case = m.add_gravity()
    sol = m.solve()
    W = rho * A * 9.81 * 5.0
    assert sol.reactions(case)[root][:3] == pytest.approx([0, 0, W], rel=1e-12, abs=1e-12 * W)
    assert sol.reactions(case)[root][3:] == pytest.approx([0, -W * 1.5, 0], rel=1e-12, abs=1e-12 * W)
    x = np.array([3, 0, 4]) / 5.0
    z = np.cross(x, np.cross([0, 0, 1], x) / np.linalg.norm(np.cross([0, 0, 1], x)))
    q = rho * A * np.array([0, 0, -9.81]) @ z
    assert sol.displacement(tip, case)[:3] @ z == pytest.approx(q * 5.0**4 / (8 * E * IY), rel=1e-12)


def test_tapered_members_under_linear_loads_and_gravity_give_the_plane_numbers():
    """A plane frame of tapered members with linear member loads along every plane direction
    and self-weight, built in space in the plane x = 0 (plane "local_z", the element's y', is
    the space member's local y), gives the plane solver's displacements and end forces."""
    plane = FrameModel()
    a, b, c = plane.add_node(0, 0), plane.add_node(1.2, 0.9), plane.add_node(2.5, 0.4)
    s1 = Section(E=2e11, A=(3e-3, 1e-3), I=(6e-6, 1e-6), rho=7800.0)
    s2 = Section(E=1e11, A=2e-3, I=(2e-6, 4e-6), rho=(2700.0, 5000.0))
    plane.add_member(a, b, s1, 3)
    plane.add_member(b, c, s2, 2)
    plane.fix(a)
    plane.fix(c, dofs=("uz",))
    for member, (q, direction) in enumerate([((800.0, -300.0), "local_z"), ((200.0, 500.0), "global_z")]):
        plane.add_member_load(member, q, direction, case=0)
    plane.add_member_load(0, 400.0, "local_x", case=1)
    plane.add_member_load(1, (100.0, -50.0), "global_y", case=1)
    plane.add_gravity(case=2)
    space = SpaceFrameModel()
    for y, z in plane.nodes:
        space.add_node(0.0, y, z)
    sections = {}
    for i, j, k, xi0, xi1, member in plane.beams:
        p = plane.sections[k]
        section = sections.setdefault(k, SpaceSection(E=p.E, G=0.4 * p.E, A=p.A, Iy=1e-5, Iz=p.I, J=1e-5, rho=p.rho))
        space.add_beam(i, j, section, vecxz=(1, 0, 0), xi=(xi0, xi1), member=member)
    space.fix(a)
    space.fix(c, dofs=("uz",))
    for node in range(1, space.n_nodes):
        space.fix(node, dofs=("ux", "ry", "rz"))
    names = {"local_z": "local_y", "local_x": "local_x", "global_y": "global_y", "global_z": "global_z"}
    for member, q0, q1, direction, case in plane.member_loads:
        space.add_member_load(member, (q0, q1), names[direction], case=case)
    space.add_gravity((0.0, 0.0, -9.81), case=2)
    p, s = plane.solve(), space.solve()
    scale = np.abs(p.u).max()
    assert np.abs(s.u[:, :, 1:4] - p.u).max() <= 1e-12 * scale
    q = p.end_forces
    assert np.abs(s.end_forces[:, :, [0, 1, 5, 6, 7, 11]] - q).max() <= 1e-11 * np.abs(q).max()
    N, V, M = p.section_forces(stations=5)
    R = s.resultants_at(s.beams.L[:, None] * np.linspace(0, 1, 5))
    assert np.abs(R[..., 0] - N).max() <= 1e-11 * np.abs(N).max()
    assert np.abs(R[..., 1] + V).max() <= 1e-11 * np.abs(V).max()     # the plane's V is along -y'
    assert np.abs(R[..., 5] - M).max() <= 1e-11 * np.abs(M).max()


def test_the_x_z_plane_of_a_round_tapered_timoshenko_member_mirrors_the_x_y_plane():
    """A member whose Iy and Iz (and Asy, Asz) are the same tapered laws bends alike in both
    planes: a linear load along local z gives the w and -ry that the same load along local y
    gives as v and rz (the x-z plane is the x-y plane in (w, -ry))."""
    s = SpaceSection(E=E, G=G, A=(3e-3, 1e-3), Iy=(6e-6, 1e-6), Iz=(6e-6, 1e-6), J=(5e-6, 2e-6),
                     Asy=(2e-3, 0.8e-3), Asz=(2e-3, 0.8e-3))
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(0.5, 1.0, -0.4)
    m.add_member(a, b, s, 3, vecxz=(0.2, 0.1, 1.0))
    m.fix(a)
    m.fix(b, dofs=("ux", "uy", "uz"))   # propped: statically indeterminate
    m.add_member_load(0, (900.0, 200.0), "local_y", case=0)
    m.add_member_load(0, (900.0, 200.0), "local_z", case=1)
    sol = m.solve()
    u = sol.element_local_displacements
    assert u[1][:, [2, 4, 8, 10]] == pytest.approx(u[0][:, [1, 5, 7, 11]] * [1, -1, 1, -1], rel=1e-10, abs=1e-18)
    f = sol.end_forces
    assert f[1][:, [2, 4, 8, 10]] == pytest.approx(f[0][:, [1, 5, 7, 11]] * [1, -1, 1, -1], rel=1e-10, abs=1e-9)


def test_gravity_includes_the_point_masses_weight():
    """A massless cantilever along x with a tip mass m: gravity g along -z bends it by
    m g L^3 / (3 E Iy) and the root carries m g up (Timoshenko & Gere, the cantilever's tip load)."""
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(1.5, 0, 0)
    m.add_beam(root, tip, SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J), vecxz=(0, 0, 1))
    m.fix(root)
    m.add_mass(tip, 40.0, J=(0.1, 0.1, 0.1))
    case = m.add_gravity((0.0, 0.0, -9.81))
    sol = m.solve()
    W = 40.0 * 9.81
    assert sol.displacement(tip, case)[2] == pytest.approx(-W * 1.5**3 / (3 * E * IY), rel=1e-12)
    assert sol.reactions(case)[root][2] == pytest.approx(W, rel=1e-12)
