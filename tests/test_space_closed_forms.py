"""The space frame solver (fem.space) against closed forms.

Sources: Timoshenko & Gere, *Mechanics of Materials* (cantilever deflections P L^3 / 3EI and
P L^2 / 2EI, torsion phi = T L / (G J), shear deflection P L / (k G A) of a Timoshenko
cantilever); the unit-load method (virtual work, Hibbeler, *Structural Analysis*, Ch. 9) for the
L-frame with torsion-bending coupling; hand statics of a tripod space truss.  The local axes are
the OpenSees geomTransf convention (its manual: local y = vecxz x x, z = x x y), computed here in
the test from that definition.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import MechanismError, SpaceFrameModel, SpaceSection

E, G = 210e9, 80e9
A, IY, IZ, J = 3.0e-3, 4.0e-6, 1.5e-6, 2.5e-6
SECTION = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J)


def opensees_axes(axis, vecxz):
    """(x, y, z) local axes from the OpenSees definition."""
    x = np.asarray(axis, float) / np.linalg.norm(axis)
    y = np.cross(vecxz, x)
    y /= np.linalg.norm(y)
    return x, y, np.cross(x, y)


def inclined_cantilever(section=SECTION, n=1):
    """A cantilever from the origin along (1, 2, 2) (L = 3 m), vecxz = (0, 0, 1)."""
    m = SpaceFrameModel()
    root, tip = m.add_node(0.0, 0.0, 0.0), m.add_node(1.0, 2.0, 2.0)
    m.add_member(root, tip, section, n_elements=n, vecxz=(0.0, 0.0, 1.0))
    m.fix(root, name="clamp")
    return m, root, tip, opensees_axes((1.0, 2.0, 2.0), (0.0, 0.0, 1.0)), 3.0


def test_biaxial_cantilever_inclined_member_both_planes():
    """An inclined cantilever, Iy != Iz: a tip force P along local y deflects v = P L^3 / (3 E Iz)
    along y and turns rz = P L^2 / (2 E Iz); along local z, w = P L^3 / (3 E Iy) and ry =
    -P L^2 / (2 E Iy); along x, u = P L / (E A).  Three load cases on one factorization; the
    displacements read in the local axes of the OpenSees definition."""
    m, root, tip, (x, y, z), L = inclined_cantilever(n=2)
    P = 1.0e3
    for case, d in enumerate((y, z, x)):
        m.add_load(tip, *(P * d), case=case)
    sol = m.solve()
    local = [np.r_[np.array([x, y, z]) @ sol.displacement(tip, c)[:3], np.array([x, y, z]) @ sol.displacement(tip, c)[3:]]
             for c in range(3)]
    expected = ([0, P * L**3 / (3 * E * IZ), 0, 0, 0, P * L**2 / (2 * E * IZ)],
                [0, 0, P * L**3 / (3 * E * IY), 0, -P * L**2 / (2 * E * IY), 0],
                [P * L / (E * A), 0, 0, 0, 0, 0])
    for got, want in zip(local, expected):   # to 1e-12 of the largest component
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12 * np.abs(want).max())
    # stress resultants on the face with outward normal +x (fem.space.element): the part beyond
    # the cut carries the tip force P along y at the arm L - s, so Vy = P and Mz = P (L - s);
    # the tip force along z gives Vz = P and My = -P (L - s); along x, N = P (tension)
    res = sol.section_end_forces   # (case, element of 2, end, 6)
    assert res[0, :, :, 1] == pytest.approx(np.full((2, 2), P), rel=1e-12)
    assert res[0, :, :, 5].ravel() == pytest.approx([P * L, P * L / 2, P * L / 2, 0.0], rel=1e-12, abs=1e-9)
    assert res[1, :, :, 2] == pytest.approx(np.full((2, 2), P), rel=1e-12)
    assert res[1, :, :, 4].ravel() == pytest.approx([-P * L, -P * L / 2, -P * L / 2, 0.0], rel=1e-12, abs=1e-9)
    assert res[2, :, :, 0] == pytest.approx(np.full((2, 2), P), rel=1e-12)


def test_torsion_of_an_inclined_shaft():
    """phi = T L / (G J) for a torque about the member's axis (Timoshenko & Gere 3.3); the
    resultant T = torque along the whole member."""
    m, root, tip, (x, _, _), L = inclined_cantilever(n=3)
    T = 250.0
    m.add_load(tip, mx=T * x[0], my=T * x[1], mz=T * x[2])
    sol = m.solve()
    assert sol.displacement(tip)[3:] == pytest.approx(T * L / (G * J) * x, rel=1e-12)
    assert sol.displacement(tip)[:3] == pytest.approx(np.zeros(3), abs=1e-12 * T * L / (G * J))
    assert sol.section_end_forces[0, :, :, 3] == pytest.approx(np.full((3, 2), T), rel=1e-12)


def test_timoshenko_cantilever_adds_the_shear_deflection_in_each_plane():
    """With shear areas, the tip deflection is P L^3 / (3 E I) + P L / (G As) in each plane
    (Timoshenko & Gere 9.11, As = k A); without, the Euler-Bernoulli value."""
    Asy, Asz = 2.0e-3, 1.2e-3
    shear = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, Asy=Asy, Asz=Asz)
    m, root, tip, (x, y, z), L = inclined_cantilever(shear)
    P = 1.0e3
    m.add_load(tip, *(P * y), case=0)
    m.add_load(tip, *(P * z), case=1)
    sol = m.solve()
    assert y @ sol.displacement(tip, 0)[:3] == pytest.approx(P * L**3 / (3 * E * IZ) + P * L / (G * Asy), rel=1e-12)
    assert z @ sol.displacement(tip, 1)[:3] == pytest.approx(P * L**3 / (3 * E * IY) + P * L / (G * Asz), rel=1e-12)
    # the rotation is the bending one alone: P L^2 / (2 E I)
    assert z @ sol.displacement(tip, 0)[3:] == pytest.approx(P * L**2 / (2 * E * IZ), rel=1e-12)


def test_space_truss_tripod_by_hand_statics():
    """A tripod: three bars (axial springs k = E A / l) from base points at radius r, 120 deg
    apart, to an apex at height h; a vertical load P down.  Statics: each bar carries the
    compression N = P l / (3 h); virtual work: the apex sinks by delta = 3 N (l / 3h) / k =
    P l^2 / (3 h^2 k).  The base reactions are P / 3 up each, and N r / l inwards."""
    r, h, k, P = 1.0, 2.0, 5.0e6, 3.0e3
    l = np.hypot(r, h)
    m = SpaceFrameModel()
    apex = m.add_node(0.0, 0.0, h)
    bases = []
    for angle in np.radians([0.0, 120.0, 240.0]):
        b = m.add_node(r * np.cos(angle), r * np.sin(angle), 0.0)
        m.fix(b)
        bases.append(b)
        m.add_spring(b, apex, k, direction=np.subtract(m.nodes[apex], m.nodes[b]))
    m.fix(apex, dofs=("rx", "ry", "rz"))
    m.add_load(apex, fz=-P)
    sol = m.solve()
    assert sol.displacement(apex)[:3] == pytest.approx([0.0, 0.0, -P * l**2 / (3 * h**2 * k)], abs=1e-15)
    N = P * l / (3 * h)
    assert sol.spring_forces[0] == pytest.approx(np.full(3, -N), rel=1e-12)   # shortened: compression
    for b in bases:
        radial = np.asarray(m.nodes[b][:2]) / r
        assert sol.reactions()[b][:3] == pytest.approx(np.r_[-N * r / l * radial, P / 3], rel=1e-12, abs=1e-9)


def test_l_frame_torsion_bending_coupling_by_the_unit_load_method():
    """An L-frame in the plane z = 0: member 1 clamped at A = (0, 0, 0) to B = (L1, 0, 0), member
    2 from B to C = (L1, L2, 0), both vecxz = (0, 0, 1) (member 1: y = +Y, z = +Z; member 2:
    y = -X, z = +Z).  Unit-load method, load at C:

    - P along -Z: member 2 bends (M = P s2, E Iy2), member 1 bends (M = P s1, E Iy1) and twists
      (T = P L2, G J1):  w_C = P (L2^3 / (3 E Iy2) + L1^3 / (3 E Iy1) + L2^2 L1 / (G J1)),
      and B twists by P L2 L1 / (G J1) about X;
    - P along +X: member 2 bends in its x-y plane (E Iz2), member 1 is stretched (E A1) and bent
      by the constant moment P L2 (E Iz1), which turns B and swings C by L2 that rotation:
      u_C = P (L2^3 / (3 E Iz2) + L1 / (E A1) + L2^2 L1 / (E Iz1)).
    """
    L1, L2, P = 1.5, 0.8, 2.0e3
    s1 = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J)
    s2 = SpaceSection(E=E, G=G, A=2 * A, Iy=0.7 * IY, Iz=1.9 * IZ, J=0.5 * J)
    m = SpaceFrameModel()
    a, b, c = m.add_node(0, 0, 0), m.add_node(L1, 0, 0), m.add_node(L1, L2, 0)
    m.add_member(a, b, s1, 2, vecxz=(0, 0, 1))
    m.add_member(b, c, s2, 3, vecxz=(0, 0, 1))
    m.fix(a)
    m.add_load(c, fz=-P, case=0)
    m.add_load(c, fx=P, case=1)
    sol = m.solve()
    w = P * (L2**3 / (3 * E * s2.Iy) + L1**3 / (3 * E * s1.Iy) + L2**2 * L1 / (G * s1.J))
    assert sol.displacement(c, 0)[2] == pytest.approx(-w, rel=1e-12)
    assert sol.displacement(b, 0)[3] == pytest.approx(-P * L2 * L1 / (G * s1.J), rel=1e-12)
    u = P * (L2**3 / (3 * E * s2.Iz) + L1 / (E * s1.A) + L2**2 * L1 / (E * s1.Iz))
    assert sol.displacement(c, 1)[0] == pytest.approx(u, rel=1e-12)
    # the energy of the structure is the work of the load: (1/2) P w
    total = sol.beam_energy.sum(axis=1)
    assert total == pytest.approx([0.5 * P * w, 0.5 * P * u], rel=1e-10)   # u^T K u: EA / L cancels


def random_space_frame(rng, n_nodes=6):
    """A clamped tree of beams in random directions with random vecxz, springs and bushings to
    the ground, a rigid link and random loads (two cases)."""
    m = SpaceFrameModel()
    m.add_node(0, 0, 0)
    m.fix(0)
    for k in range(1, n_nodes):
        m.add_node(*rng.uniform(-1, 1, 3))
        s = SpaceSection(E=rng.uniform(1, 3) * 1e11, G=rng.uniform(0.5, 1) * 1e11, A=tuple(rng.uniform(1, 3, 2) * 1e-3),
                         Iy=tuple(rng.uniform(1, 3, 2) * 1e-6), Iz=rng.uniform(1, 3) * 1e-6, J=rng.uniform(1, 3) * 1e-6,
                         Asy=rng.uniform(1, 2) * 1e-3)
        m.add_beam(int(rng.integers(0, k)), k, s, vecxz=rng.normal(size=3))
    m.add_spring(3, None, 1e6, direction=rng.normal(size=3))
    m.add_rotational_spring(4, None, 1e5, axis=rng.normal(size=3))
    B = rng.normal(size=(6, 6))
    m.add_bushing(5, None, 1e6 * (B @ B.T))
    slave = m.add_node(*rng.uniform(-1, 1, 3))
    m.rigid_link(2, slave)
    for case in range(2):
        for node in range(m.n_nodes):
            m.add_load(node, *rng.normal(size=6) * 1e3, case=case)
    return m


@pytest.mark.parametrize("seed", range(3))
def test_reactions_balance_the_loads_forces_and_moments(seed):
    """Statics of the whole frame: the reactions (supports, springs and bushings to the ground)
    and the applied loads sum to zero, forces and moments about the origin."""
    m = random_space_frame(np.random.default_rng(seed))
    sol = m.solve()
    X = np.asarray(m.nodes)
    for case in range(2):
        total = sol.reactions(case) + m.load_matrix()[:, case].reshape(-1, 6)
        force = total[:, :3].sum(axis=0)
        moment = total[:, 3:].sum(axis=0) + np.cross(X, total[:, :3]).sum(axis=0)
        scale = np.abs(m.load_matrix()).max()
        assert np.abs(force).max() < 1e-10 * scale
        assert np.abs(moment).max() < 1e-10 * scale


def test_a_free_rotation_is_a_mechanism_named_by_its_dof():
    """A bar held only by ball joints spins about its own axis: the verdict names that DOF."""
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(1, 0, 0)
    g1, g2 = m.add_node(0, 0, 0), m.add_node(1, 0, 0)
    m.add_beam(a, b, SECTION, vecxz=(0, 0, 1))
    m.fix(g1)
    m.fix(g2)
    m.spherical(g1, a)
    m.spherical(g2, b)
    with pytest.raises(MechanismError) as info:
        m.solve()
    assert {dof for _, dof in info.value.free} == {"rx"}


def test_inclined_revolute_with_a_rotational_spring_about_its_axis():
    """A clamped node a and a coincident node b joined by a revolute about n = (0, 0.6, 0.8)
    with a rotational spring k about n; a cantilever b -> c along x (vecxz = z: local axes =
    global).  A tip moment M n turns the joint by M / k about n (the joint carries no moment
    about its axis but the spring's) and bends the beam as a cantilever under an end moment,
    rotation M L / (E I) per plane:  theta_c = M n / k + M L (0, 0.6 / (E Iy), 0.8 / (E Iz))."""
    n, k, M, L = np.array([0.0, 0.6, 0.8]), 4.0e4, 150.0, 1.2
    m = SpaceFrameModel()
    a, b, c = m.add_node(0, 0, 0), m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.fix(a)
    m.revolute(a, b, axis=n)
    m.add_rotational_spring(a, b, k, axis=n)
    m.add_beam(b, c, SECTION, vecxz=(0, 0, 1))
    m.add_load(c, mx=0.0, my=M * n[1], mz=M * n[2])
    sol = m.solve()
    expected = M * n / k + M * L * np.array([0.0, n[1] / (E * IY), n[2] / (E * IZ)])
    assert sol.displacement(c)[3:] == pytest.approx(expected, rel=1e-12)
    assert sol.displacement(b)[3:] == pytest.approx(M * n / k, rel=1e-12)
    assert sol.spring_forces[0, 0] == pytest.approx(M, rel=1e-12)   # the spring carries M about n


def test_bushing_to_ground_and_an_mpc():
    """A node held only by a full 6x6 bushing to the ground moves by u = K6^-1 f (so does a
    second node tied to it by the general MPC uz_2 = 2 uz_1 + 0.001, carried by the same bushing
    through the constraint: K6 sees f + its share 2 f_z2 of the second node's load)."""
    rng = np.random.default_rng(4)
    B = rng.normal(size=(6, 6))
    K6 = B @ B.T * 1e5 + np.eye(6) * 1e4
    f = rng.normal(size=6) * 100
    m = SpaceFrameModel()
    a = m.add_node(0.3, 0.2, 0.1)
    m.add_bushing(a, None, K6)
    m.add_load(a, *f)
    sol = m.solve()
    assert sol.displacement(a) == pytest.approx(np.linalg.solve(K6, f), rel=1e-12)
    assert sol.reactions()[a] == pytest.approx(-f, rel=1e-12)
    assert sol.link_energy[0, 0] == pytest.approx(0.5 * f @ np.linalg.solve(K6, f), rel=1e-12)
    b = m.add_node(1.0, 0.0, 0.0)
    m.fix(b, dofs=("ux", "uy", "rx", "ry", "rz"))
    m.mpc((b, "uz"), [((a, "uz"), 2.0)], g=0.001)
    m.add_load(b, fz=50.0)
    sol = m.solve()
    g = f.copy()
    g[2] += 2.0 * 50.0   # the virtual work of the slave's load through uz_b = 2 uz_a + g
    u = np.linalg.solve(K6, g)
    assert sol.displacement(a) == pytest.approx(u, rel=1e-12)
    assert sol.displacement(b)[2] == pytest.approx(2.0 * u[2] + 0.001, rel=1e-12)


def test_biaxial_bending_stress_at_the_root_corner_and_no_number_without_fibres():
    """A rectangular cantilever b x h under tip forces Py and Pz and an axial P: the root corner
    carries sigma = P / A + Pz L (h / 2) / Iy + Py L (b / 2) / Iz (Timoshenko & Gere 6.4, bending
    about both axes); a section without cy, cz gets NaN, not 0."""
    b, h, L, Py, Pz, P = 0.04, 0.06, 1.3, 300.0, 500.0, 2.0e4
    rect = SpaceSection(E=E, G=G, A=b * h, Iy=b * h**3 / 12, Iz=h * b**3 / 12, J=1e-7, cy=b / 2, cz=h / 2)
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.add_member(root, tip, rect, 3, vecxz=(0, 0, 1))
    m.fix(root)
    m.add_load(tip, fx=P, fy=Py, fz=Pz)
    sol = m.solve()
    sigma = sol.sigma_max()
    expected = P / rect.A + Pz * L * (h / 2) / rect.Iy + Py * L * (b / 2) / rect.Iz
    assert sigma[0, 0] == pytest.approx(expected, rel=1e-12)
    assert sigma[0, 2] == pytest.approx(P / rect.A + (Pz * (h / 2) / rect.Iy + Py * (b / 2) / rect.Iz) * L / 3, rel=1e-12)
    m2, root2, tip2, _, _ = inclined_cantilever()
    m2.add_load(tip2, fz=1.0)
    assert np.isnan(m2.solve().sigma_max()).all()


def test_a_tube_from_fem_shapes_in_torsion_and_bending():
    """SpaceSection.from_shape(fem.shapes.tube(d, t)): a tube cantilever twists T L / (G J) with
    J = pi (d^4 - (d - 2 t)^4) / 32 and bends P L^3 / (3 E I) + P L / (G As) with I = J / 2 (hand
    forms of a circular tube, Timoshenko & Gere 3.3 and 9.11; As the shape's shear area), and
    without shear areas the Euler-Bernoulli value alone."""
    from fem import ModelError
    from fem.shapes import tube

    d, t, L, T, P = 0.05, 0.004, 1.4, 80.0, 300.0
    props = tube(d, t)
    J_hand = np.pi * (d**4 - (d - 2 * t) ** 4) / 32
    for shear in (True, False):
        m = SpaceFrameModel()
        root, tip = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
        m.add_beam(root, tip, SpaceSection.from_shape(E, G, props, shear=shear))   # round: no vecxz needed
        m.fix(root)
        m.add_load(tip, fy=P, mx=T)
        u = m.solve().displacement(tip)
        assert u[3] == pytest.approx(T * L / (G * J_hand), rel=1e-12)
        bending = P * L**3 / (3 * E * J_hand / 2)
        assert u[1] == pytest.approx(bending + (P * L / (G * props.Asy) if shear else 0.0), rel=1e-12)
    with pytest.raises(ModelError, match="shape must be a fem.shapes.ShapeProperties"):
        SpaceSection.from_shape(E, G, "tube")
