"""Verification problems of the frame solver, each against its closed-form solution.

Sources: Timoshenko & Gere, *Mechanics of Materials* (cantilever, simply supported and
fixed-fixed beams: tables of beam deflections); Gere & Timoshenko, *Mechanics of Materials*,
Sect. 2.3 (non-uniform bars: delta = int N dx / (E A(x))); Hibbeler, *Structural Analysis*
(three-hinged frames, trusses).  Tapered-cantilever closed form derived in the test docstring.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, MechanismError, ModelError, Section

E, A, I = 200e9, 2.0e-3, 8.0e-6
STEEL = Section(E=E, A=A, I=I, c=0.05)


def cantilever(L: float = 2.0, n: int = 1, section: Section = STEEL, taper: str = "exact"):
    m = FrameModel(taper=taper)
    root, tip = m.add_node(0.0, 0.0, "root"), m.add_node(L, 0.0, "tip")
    m.add_member(root, tip, section, n)
    m.fix(root, name="clamp")
    return m, root, tip


def test_cantilever_tip_force_and_tip_moment_two_load_cases():
    """Tip force: w = P L^3 / 3EI, theta = P L^2 / 2EI; tip moment: w = M L^2 / 2EI,
    theta = M L / EI -- two load cases on one factorization."""
    L, P, M = 2.0, 1000.0, 500.0
    m, root, tip = cantilever(L, n=3)
    m.add_load(tip, fz=P, case=0)
    m.add_load(tip, mx=M, case=1)
    sol = m.solve()
    assert sol.displacement(tip, 0)[1:] == pytest.approx([P * L**3 / (3 * E * I), P * L**2 / (2 * E * I)], rel=1e-12)
    assert sol.displacement(tip, 1)[1:] == pytest.approx([M * L**2 / (2 * E * I), M * L / (E * I)], rel=1e-12)
    # root reaction balances the load; the root moment is -P L (hogging convention in fem.elements)
    assert sol.constraint_force("clamp", 0) == pytest.approx([0.0, -P, -P * L], abs=1e-6)


def test_cantilever_root_stress_and_section_forces():
    """An upward tip load P bends the cantilever concave up: in the convention of fem.elements
    V = -P and M(s) = P (L - s) (sagging positive, dM/ds = V); sigma_max = P L c / I at the root."""
    L, P = 2.0, 1000.0
    m, root, tip = cantilever(L)
    m.add_load(tip, fz=P)
    sol = m.solve()
    N, V, M = sol.section_forces(stations=3)
    assert V[0, 0] == pytest.approx([-P, -P, -P])
    assert M[0, 0] == pytest.approx([P * L, P * L / 2, 0.0], abs=1e-9)
    assert sol.sigma_max()[0, 0] == pytest.approx(P * L * 0.05 / I, rel=1e-12)


def test_tapered_axial_bar_one_element():
    """delta = P L ln(A1/A0) / (E (A1 - A0)) for A linear from A0 to A1 (Gere & Timoshenko 2.3)."""
    A0, A1, L, P = 4e-3, 1e-3, 1.5, 2.0e4
    m, root, tip = cantilever(L, section=Section(E, (A0, A1), I))
    m.add_load(tip, fy=P)
    assert m.solve().displacement(tip)[0] == pytest.approx(P * L * np.log(A1 / A0) / (E * (A1 - A0)), rel=1e-13)


def tapered_cantilever_deflection(P, L, I0, I1):
    """w = (P / E) int_0^L (L - s)^2 / I(s) ds with I = I0 (1 + beta s/L), r = I1/I0, beta = r - 1:
    substituting t = 1 + beta s/L, w = P L^3 / (E I0 beta^3) [r^2 ln r - 2 r (r - 1) + (r^2 - 1) / 2]."""
    r = I1 / I0
    beta = r - 1
    return P * L**3 / (E * I0 * beta**3) * (r**2 * np.log(r) - 2 * r * (r - 1) + (r**2 - 1) / 2)


def test_linearly_tapered_cantilever_one_exact_element():
    P, L, I0, I1 = 1000.0, 2.0, 8e-6, 2e-6
    m, root, tip = cantilever(L, section=Section(E, A, (I0, I1)))
    m.add_load(tip, fz=P)
    assert m.solve().displacement(tip)[1] == pytest.approx(tapered_cantilever_deflection(P, L, I0, I1), rel=1e-12)


def test_stepped_taper_converges_at_second_order():
    """Uniform elements with the mid-element section: error O(h^2) (midpoint rule)."""
    P, L, I0, I1 = 1000.0, 2.0, 8e-6, 2e-6
    exact = tapered_cantilever_deflection(P, L, I0, I1)
    errors = []
    for n in (4, 8, 16, 32):
        m, root, tip = cantilever(L, n=n, section=Section(E, A, (I0, I1)), taper="stepped")
        m.add_load(tip, fz=P)
        errors.append(abs(m.solve().displacement(tip)[1] - exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders == pytest.approx([2.0, 2.0, 2.0], abs=0.05)


def test_fixed_fixed_beam_midspan_load():
    """w_mid = P L^3 / (192 E I)."""
    L, P = 3.0, 1000.0
    m = FrameModel()
    a, mid, b = m.add_node(0, 0), m.add_node(L / 2, 0), m.add_node(L, 0)
    m.add_beam(a, mid, STEEL)
    m.add_beam(mid, b, STEEL)
    m.fix(a)
    m.fix(b)
    m.add_load(mid, fz=-P)
    assert m.solve().displacement(mid)[1] == pytest.approx(-P * L**3 / (192 * E * I), rel=1e-12)


def simply_supported(angle: float = 0.0, L: float = 3.0, P: float = 1000.0):
    """Pin at the left end, roller along the beam axis at the right, P across the beam at mid-span."""
    c, s = np.cos(angle), np.sin(angle)
    m = FrameModel()
    a, mid, b = m.add_node(0, 0), m.add_node(L / 2 * c, L / 2 * s), m.add_node(L * c, L * s)
    m.add_beam(a, mid, STEEL)
    m.add_beam(mid, b, STEEL)
    m.fix(a, ("uy", "uz"), name="pin")
    m.roller(b, (c, s), name="roller")
    m.add_load(mid, fy=-P * -s, fz=-P * c)
    return m, a, mid, b


def test_simply_supported_beam():
    """w_mid = P L^3 / (48 E I), end rotation P L^2 / (16 E I), reactions P/2."""
    L, P = 3.0, 1000.0
    m, a, mid, b = simply_supported(0.0, L, P)
    sol = m.solve()
    assert sol.displacement(mid)[1] == pytest.approx(-P * L**3 / (48 * E * I), rel=1e-12)
    assert sol.displacement(a)[2] == pytest.approx(-P * L**2 / (16 * E * I), rel=1e-12)
    assert sol.constraint_force("pin")[1] == pytest.approx(P / 2)
    assert sol.constraint_force("roller")[1] == pytest.approx(P / 2)


def test_inclined_roller_rotating_the_model_rotates_the_results():
    ref = simply_supported(0.0)[0].solve()
    angle = np.radians(30.0)
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    sol = simply_supported(angle)[0].solve()
    np.testing.assert_allclose(sol.u[0, :, :2], ref.u[0, :, :2] @ rot.T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(sol.u[0, :, 2], ref.u[0, :, 2], rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(sol.reactions()[:, :2], ref.reactions()[:, :2] @ rot.T, atol=1e-9)


def test_reactions_balance_the_loads():
    """Sum of reactions + loads = 0 for forces and for moments about the origin."""
    m, a, mid, b = simply_supported(np.radians(20.0))
    m.add_load(mid, mx=300.0)
    sol = m.solve()
    total = sol.reactions() + m.load_matrix()[:, 0].reshape(-1, 3)
    xy = np.asarray(m.nodes)
    assert total[:, :2].sum(axis=0) == pytest.approx([0.0, 0.0], abs=1e-9)
    moment = np.sum(total[:, 2] + xy[:, 0] * total[:, 1] - xy[:, 1] * total[:, 0])
    assert moment == pytest.approx(0.0, abs=1e-9)


def test_pinned_two_bar_truss():
    """Bars of length L at alpha to the horizontal, pinned together at the apex under P:
    N = -P / (2 sin alpha) in each, apex deflection P L / (2 E A sin^2 alpha)."""
    P, half, h = 10_000.0, 1.0, 0.75
    L, sin_a = np.hypot(half, h), h / np.hypot(half, h)
    m = FrameModel()
    s1, s2 = m.add_node(-half, 0.0), m.add_node(half, 0.0)
    a1, a2 = m.add_node(0.0, h), m.add_node(0.0, h)
    m.add_beam(s1, a1, STEEL)
    m.add_beam(s2, a2, STEEL)
    m.fix(s1, ("uy", "uz"))
    m.fix(s2, ("uy", "uz"))
    m.revolute(a1, a2, name="apex pin")
    m.add_load(a1, fz=-P)
    sol = m.solve()
    N = sol.section_forces()[0][0, :, 0]
    assert N == pytest.approx([-P / (2 * sin_a)] * 2, rel=1e-12)
    assert sol.displacement(a1)[1] == pytest.approx(-P * L / (2 * E * A * sin_a**2), rel=1e-12)
    # the pin pushes bar 2's end with the bar force along the bar
    f = sol.constraint_force("apex pin")
    assert np.hypot(f[0], f[1]) == pytest.approx(P / (2 * sin_a), rel=1e-12)
    assert sol.section_forces()[2][0] == pytest.approx(np.zeros((2, 2)), abs=1e-6)


def test_three_hinged_portal_frame():
    """Pinned bases, a revolute at mid-span, P at the hinge: vertical reactions P/2 and
    horizontal thrust H = P L / (4 h), whatever the sections (statically determinate)."""
    P, L, h = 20_000.0, 4.0, 3.0
    m = FrameModel()
    b1, t1, b2, t2 = m.add_node(0, 0), m.add_node(0, h), m.add_node(L, 0), m.add_node(L, h)
    left, right = m.add_node(L / 2, h), m.add_node(L / 2, h)
    for i, j in ((b1, t1), (t1, left), (b2, t2), (t2, right)):
        m.add_member(i, j, STEEL, 3)
    m.fix(b1, ("uy", "uz"), name="left base")
    m.fix(b2, ("uy", "uz"), name="right base")
    m.revolute(left, right, name="crown")
    m.add_load(left, fz=-P)
    sol = m.solve()
    H = P * L / (4 * h)
    assert sol.constraint_force("left base")[:2] == pytest.approx([H, P / 2], rel=1e-10)
    assert sol.constraint_force("right base")[:2] == pytest.approx([-H, P / 2], rel=1e-10)
    # the crown pushes the right half outwards with the thrust and carries its half of P
    assert sol.constraint_force("crown")[:2] == pytest.approx([H, -P / 2], rel=1e-10)


def test_springs_in_series_and_in_parallel():
    """Series: u = F (1/k1 + 1/k2); parallel: u = F / (k1 + k2)."""
    k1, k2, F = 2.0e6, 3.0e6, 100.0
    m = FrameModel()
    n0, n1, n2 = m.add_node(0, 0), m.add_node(1, 0), m.add_node(2, 0)
    m.add_spring(n0, n1, k1, (1, 0))
    m.add_spring(n1, n2, k2, (1, 0))
    m.fix(n0)
    for n in (n1, n2):
        m.fix(n, ("uz", "rx"))
    m.add_load(n2, fy=F)
    sol = m.solve()
    assert sol.displacement(n2)[0] == pytest.approx(F * (1 / k1 + 1 / k2), rel=1e-12)
    assert sol.spring_forces[0] == pytest.approx([F, F], rel=1e-12)

    p = FrameModel()
    a, b = p.add_node(0, 0), p.add_node(1, 0)
    p.add_spring(a, b, k1, (1, 0))
    p.add_spring(a, b, k2, (1, 0))
    p.fix(a)
    p.fix(b, ("uz",))
    p.add_ground_spring(b, 1e3)  # rotational, to hold theta
    p.add_load(b, fy=F)
    assert p.solve().displacement(b)[0] == pytest.approx(F / (k1 + k2), rel=1e-12)


@pytest.mark.parametrize("direction", [(1.0, 0.0), (np.cos(0.5), np.sin(0.5))])
def test_slider_carries_no_force_along_its_axis(direction):
    """A prismatic joint between a clamped node and a loaded node held along the axis by a
    spring: the spring takes the axial load (u = F_axial / k); the joint takes the rest."""
    d = np.array(direction)
    k, load = 1.0e6, np.array([300.0, -200.0, 50.0])
    m = FrameModel()
    base, block = m.add_node(0, 0), m.add_node(0, 0)
    m.fix(base)
    m.prismatic(base, block, d, name="slider")
    m.add_ground_spring(block, k, d)
    m.add_load(block, *load)
    sol = m.solve()
    axial = load[:2] @ d
    assert sol.displacement(block)[:2] == pytest.approx(axial / k * d, rel=1e-12)
    f = sol.constraint_force("slider")
    assert f[:2] @ d == pytest.approx(0.0, abs=1e-9)
    assert f[:2] == pytest.approx(-(load[:2] - axial * d), rel=1e-12)
    assert f[2] == pytest.approx(-load[2])


def test_rigid_link_transfers_the_offset_moment():
    """A rigid arm of height e at the tip of a cantilever, loaded by F along the beam at the
    arm's end: the tip sees F and M = -F e, so theta = -F e L / EI, w = -F e L^2 / 2EI and the
    arm end moves F L / EA + F e^2 L / EI along y."""
    L, e, F = 2.0, 0.3, 1000.0
    m, root, tip = cantilever(L)
    arm = m.add_node(L, e, "arm end")
    m.rigid_link(tip, arm)
    m.add_load(arm, fy=F)
    sol = m.solve()
    assert sol.displacement(tip) == pytest.approx([F * L / (E * A), -F * e * L**2 / (2 * E * I), -F * e * L / (E * I)], rel=1e-12)
    assert sol.displacement(arm)[0] == pytest.approx(F * L / (E * A) + F * e**2 * L / (E * I), rel=1e-12)


def test_strain_energy_equals_work_of_the_loads():
    """Clapeyron: sum of element and spring energies = f . u / 2."""
    m, root, tip = cantilever(2.0, n=4, section=Section(E, (3e-3, 1e-3), (8e-6, 2e-6)))
    mid = m.add_node(1.0, 0.5)
    m.add_spring(mid, tip, 5e6, (1.0, -0.5))
    m.add_ground_spring(mid, 1e6, (0.0, 1.0))
    m.add_ground_spring(mid, 1e6, (1.0, 0.0))
    m.add_ground_spring(mid, 1e4)
    m.add_load(tip, 100.0, -300.0, 40.0)
    sol = m.solve()
    work = 0.5 * m.load_matrix()[:, 0] @ sol.u[0].ravel()
    assert sol.beam_energy.sum() + sol.spring_energy.sum() == pytest.approx(work, rel=1e-12)


def test_mechanism_names_free_nodes_and_dofs():
    """Two rollers along the beam axis: the beam can slide along y -- a mechanism."""
    m = FrameModel()
    a, b = m.add_node(0, 0, "left"), m.add_node(2, 0, "right")
    m.add_beam(a, b, STEEL)
    m.roller(a, (1, 0))
    m.roller(b, (1, 0))
    m.add_load(b, fz=-10.0)
    with pytest.raises(MechanismError, match=r"mechanism: 1 zero-energy mode.*node 0 \(left\) uy.*node 1 \(right\) uy") as info:
        m.solve()
    assert (0, "uy") in info.value.free and (1, "uy") in info.value.free


def test_unconnected_node_is_named():
    m, root, tip = cantilever()
    m.add_node(5.0, 5.0, "loose")
    with pytest.raises(MechanismError, match=r"no stiffness at all: node 2 \(loose\) uy, node 2 \(loose\) uz"):
        m.solve()


def test_conflicting_constraints_are_refused():
    m, root, tip = cantilever()
    other = m.add_node(2.0, 0.0)
    m.revolute(tip, other, name="pin 1")
    m.revolute(root, m.add_node(0.0, 0.0), name="pin 0")
    m.fix(other, ("uy",), name="extra support")
    with pytest.raises(ModelError, match=r"node 2 DOF uy is constrained twice \(by pin 1 and extra support\)"):
        m.solve()


def test_bad_input_is_refused():
    m = FrameModel()
    a = m.add_node(0, 0)
    with pytest.raises(ModelError, match="node 7 does not exist"):
        m.add_beam(a, 7, STEEL)
    with pytest.raises(ModelError, match="coincide"):
        m.add_beam(a, m.add_node(0, 0), STEEL)
    with pytest.raises(ModelError, match="Section.A must be > 0"):
        Section(E, (1e-3, -1e-3), I)
    with pytest.raises(ModelError, match="must coincide"):
        m.revolute(a, m.add_node(1, 0))
    with pytest.raises(ModelError, match="stiffness must be > 0"):
        m.add_ground_spring(a, 0.0, (1, 0))
