"""Modal analysis of space models with end releases (the released rotations follow the
element's static shape: M_c = T^T M T, as the plane solver does).

Sources: Blevins, *Formulas for Natural Frequency and Mode Shape*, Table 8-1 (a pinned-pinned
beam: f_n = (n pi / L)^2 sqrt(E I / (rho A)) / (2 pi); a clamped-clamped one: beta_1 L =
4.73004074) and Table 8-19 (a clamped-free shaft in torsion: f_n = (2 n - 1) sqrt(G J / (rho
Ip)) / (4 L), Ip the polar moment); the plane solver (fem.modal, an independent code path for
the plane element and its release condensation, fem/mass.py) on the same released frame in the
plane x = 0; OpenSeesPy 3D (eigen, the hinge built of coincident nodes tied by equalDOF),
skipped where openseespy is absent.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, MechanismError, Section, SpaceFrameModel, SpaceSection

E, G, RHO, A, IY, IZ, J, L = 2e11, 8e10, 7850.0, 1e-3, 2e-7, 8e-8, 1e-9, 1.0


def clamped_member(n: int, section=None) -> tuple[SpaceFrameModel, list[int]]:
    """A member along x of ``n`` elements, both end nodes clamped (local y = global y)."""
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    nodes = m.add_member(a, b, section or SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, rho=RHO), n,
                         vecxz=(0, 0, 1))
    m.fix(a)
    m.fix(b)
    return m, nodes


def family(sol, k: int) -> int:
    """The motion mode k mostly is (its largest kinetic share): 0 bending along y (the x-y
    plane), 1 bending along z (x-z), 2 twist."""
    s = sol.shapes[k]
    return int(np.argmax([A * np.sum(s[:, 1] ** 2), A * np.sum(s[:, 2] ** 2), (IY + IZ) * np.sum(s[:, 3] ** 2)]))


def test_clamped_member_released_in_one_plane_is_pinned_pinned_in_that_plane():
    """rz released at both member ends: the x-y bending is pinned-pinned, f_n = (n pi / L)^2
    sqrt(E Iz / (rho A)) / (2 pi) (n = 1, 2, 3), and the x-z bending stays clamped-clamped
    (beta_1 L = 4.73004074, Iy); 24 consistent elements (Hermite: (k h)^4): the first pinned-pinned
    to 1e-6, the first three to 3e-5 (measured 2e-7, 3e-6, 1.6e-5), the clamped one to 3e-6
    (measured 1.05e-6)."""
    m, _ = clamped_member(24)
    m.release(0, "i", dofs=("rz",))
    m.release(23, "j", dofs=("rz",))
    sol = m.modal(12)
    f = sol.frequencies
    ours = [f[k] for k in range(len(f)) if family(sol, k) == 0][:3]
    expected = [(n * np.pi / L) ** 2 * np.sqrt(E * IZ / (RHO * A)) / (2 * np.pi) for n in (1, 2, 3)]
    assert ours[0] == pytest.approx(expected[0], rel=1e-6)
    assert ours == pytest.approx(expected, rel=3e-5)
    out = [f[k] for k in range(len(f)) if family(sol, k) == 1]
    assert out[0] == pytest.approx(4.73004074**2 / (2 * np.pi * L**2) * np.sqrt(E * IY / (RHO * A)), rel=3e-6)


def plane_released_frame(n: int, lumped_ok: bool = True):
    """(plane model, space model in the plane x = 0): a clamped-clamped beam along y of ``n``
    one-element members with its first element released at i, its last at j and an interior
    hinge (member 1 released at j), plus a point mass; out-of-plane DOFs held in space."""
    plane, space = FrameModel(), SpaceFrameModel()
    ps = Section(E=E, A=A, I=IZ, rho=RHO)
    ss = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, rho=RHO)
    for k in range(n + 1):
        plane.add_node(k * L / n, 0.1 * k**2 * L / n**2)     # a slight polygon: axial and bending mix
        space.add_node(0.0, k * L / n, 0.1 * k**2 * L / n**2)
    for k in range(n):
        plane.add_member(k, k + 1, ps)
        space.add_member(k, k + 1, ss, vecxz=(1.0, 0.0, 0.0))
    for model in (plane, space):
        model.fix(0)
        model.fix(n)
    plane.release(0, "i"), plane.release(1, "j"), plane.release(n - 1, "j")
    for beam, end in ((0, "i"), (1, "j"), (n - 1, "j")):
        space.release(beam, end, dofs=("rz",))
    plane.add_mass(2, 0.3, J=1e-3)
    space.add_mass(2, 0.3, J=(1e-3, 0.0, 0.0))
    for node in range(1, n):
        space.fix(node, dofs=("ux", "ry", "rz"))
    return plane, space


@pytest.mark.parametrize("mass, rotary", [("consistent", False), ("consistent", True), ("lumped", False)])
def test_released_frame_in_the_plane_x0_gives_the_plane_solvers_frequencies(mass, rotary):
    """One element per member (so the condensed mass, not the mesh, decides the numbers): the
    space solver's frequencies equal the plane solver's to 1e-10, consistent (with and without
    rotary inertia) and lumped."""
    plane, space = plane_released_frame(4)
    ours = space.modal(6, mass=mass, rotary_inertia=rotary).frequencies
    theirs = plane.modal(6, mass=mass, rotary_inertia=rotary).frequencies
    assert ours == pytest.approx(theirs, rel=1e-10)


def test_twist_released_at_one_end_makes_a_clamped_free_shaft():
    """rx released at the far end: the torsion is clamped-free, f_1 = sqrt(G J / (rho Ip)) /
    (4 L) (Ip = Iy + Iz), 40 consistent elements to 1e-4 (linear twist: (k h)^2 / 24)."""
    m, _ = clamped_member(40)
    m.release(39, "j", dofs=("rx",))
    f = m.modal(6).frequencies
    torsion = np.sqrt(G * J / (RHO * (IY + IZ))) / (4 * L)
    assert np.min(np.abs(f / torsion - 1)) < 1e-4, (torsion, f)


def test_twist_released_at_both_ends_of_an_element_drops_its_spin():
    """The twist of element 19 of 40 released at both its ends: it carries no torque and its
    spin is its own (dropped), so the shaft is two clamped-free shafts of 19 and 20 elements,
    f_1 = sqrt(G J / (rho Ip)) / (4 l) for l = 19 L / 40 and 20 L / 40, to 5e-4 (linear twist:
    (k h)^2 / 24 = 2.8e-4; had the spin's inertia stayed on the free ends, ~2% lower)."""
    m, _ = clamped_member(40)
    m.release(19, "i", dofs=("rx",))
    m.release(19, "j", dofs=("rx",))
    f = m.modal(8).frequencies
    c = np.sqrt(G * J / (RHO * (IY + IZ)))
    for length in (19 * L / 40, 20 * L / 40):
        assert np.min(np.abs(f / (c / (4 * length)) - 1)) < 5e-4, (c / (4 * length), f)


def test_releases_that_make_a_mechanism_are_refused_as_the_static_solve_refuses_them():
    """Both bending rotations released at the two beam ends that meet at a node: nothing holds
    that node's ry, rz -- modal refuses it with the static solve's verdict (same DOFs)."""
    m, nodes = clamped_member(2)
    m.release(0, "j", dofs=("ry", "rz"))
    m.release(1, "i", dofs=("ry", "rz"))
    with pytest.raises(MechanismError) as static:
        m.solve()
    with pytest.raises(MechanismError) as modal:
        m.modal(2)
    assert modal.value.free == static.value.free
    assert {(nodes[1], "ry"), (nodes[1], "rz")} <= set(modal.value.free)


def test_released_space_frame_matches_opensees():
    """An L-frame (a column along z, beams along x and y from its top, 12 elements each) with a
    hinge about the local y axis at the near end of the x-beam and at the far end of the
    y-beam (axis-aligned: global rotations).  OpenSeesPy 3D: elasticBeamColumn -cMass, each
    hinge a coincident node tied by equalDOF in every DOF but that rotation (the released
    rotation a DOF of its own, not condensed: the two discretizations differ, both converge to
    the same continuum); OpenSees' consistent mass has no torsional inertia, so the section is
    thick in A (rho Ip / (rho A L^2) = 3e-6).  The first four frequencies agree to 1e-7
    (measured 7.5e-9)."""
    ops = pytest.importorskip("openseespy.opensees")
    from fem.space.assembly import beam_arrays

    A_, Iy, Iz, Jt, n = 1e-1, 2e-7, 1e-7, 3e-7, 12
    m = SpaceFrameModel()
    base, top, x_end, y_end = (m.add_node(*p) for p in ((0, 0, 0), (0, 0, 1.0), (1.0, 0, 1.0), (0, 0.8, 1.0)))
    s = SpaceSection(E=E, G=G, A=A_, Iy=Iy, Iz=Iz, J=Jt, rho=RHO)
    m.add_member(base, top, s, n, vecxz=(1, 0, 0))
    m.add_member(top, x_end, s, n, vecxz=(0, 1, 0))
    m.add_member(top, y_end, s, n, vecxz=(0, 0, 1))
    m.fix(base)
    m.fix(x_end, dofs=("ux", "uy", "uz"))
    m.fix(y_end)
    hinges = {n: (m.beams[n][0], "i"), 3 * n - 1: (m.beams[3 * n - 1][1], "j")}   # element: (node, end)
    for e, (_, end) in hinges.items():
        m.release(e, end, dofs=("ry",))
    ours = m.modal(4).frequencies

    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for k, p in enumerate(m.nodes):
        ops.node(k + 1, *p)
    local_y = beam_arrays(m).axes[:, 1]
    twin = {}
    for e, (node, _) in hinges.items():
        twin[e] = len(m.nodes) + len(twin) + 1
        ops.node(twin[e], *m.nodes[node])
        k = int(np.argmax(np.abs(local_y[e])))
        assert abs(abs(local_y[e][k]) - 1) < 1e-12                   # the hinge axis is a global axis
        ops.equalDOF(node + 1, twin[e], *[d for d in range(1, 7) if d != 4 + k])
    ops.fix(base + 1, 1, 1, 1, 1, 1, 1)
    ops.fix(x_end + 1, 1, 1, 1, 0, 0, 0)
    ops.fix(y_end + 1, 1, 1, 1, 1, 1, 1)
    transforms = {}
    for e, (i, j, *_) in enumerate(m.beams):
        vecxz = tuple(m.beam_vecxz[e])
        if vecxz not in transforms:
            transforms[vecxz] = len(transforms) + 1
            ops.geomTransf("Linear", transforms[vecxz], *vecxz)
        a = twin[e] if e in twin and hinges[e][1] == "i" else i + 1
        b = twin[e] if e in twin and hinges[e][1] == "j" else j + 1
        ops.element("elasticBeamColumn", e + 1, a, b, A_, E, G, Jt, Iy, Iz, transforms[vecxz], "-mass", RHO * A_,
                    "-cMass")
    theirs = np.sqrt(np.array(ops.eigen("-fullGenLapack", 4))) / (2 * np.pi)
    ops.wipe()
    assert ours == pytest.approx(theirs, rel=1e-7)
