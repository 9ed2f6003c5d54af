"""The plane Timoshenko beam: ``Section(..., As=..., G=...)`` adds the shear flexibility int ds / (G As).

Sources of the expected values:
- cantilever under a tip load P: w = P L^3 / (3 E I) + P L / (G As), the tip rotation P L^2 / (2 E I)
  unchanged (Timoshenko & Gere, Mechanics of Materials, the shear deflection by the unit-load
  method: int V v / (G As) ds with V = v = 1);
- a cantilever under a uniform load q: w = q L^4 / (8 E I) + q L^2 / (2 G As) (same method,
  V(s) = q (L - s));
- a fixed-fixed beam under a central load P: w = P L^3 / (192 E I) + P L / (4 G As) (each half a
  guided cantilever carrying P / 2: the shear part (P / 2)(L / 2) / (G As));
- tapered members: the unit-load integrals int M m / (E I) ds + int V v / (G As) ds taken by
  mpmath at 30 digits;
- the space solver (fem.space, verified on its own in tests/test_space_*.py): the same plane
  model in the plane x = 0 with Asy = As gives the same numbers to 1e-12;
- the single-model solve above: the batched solver (fem.batch) gives it to 1e-12.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, ModelError, Section, SpaceFrameModel, SpaceSection
from fem.sections import SquaredLinear

E, G, L, P = 210e9, 80e9, 0.8, 1.0e4
A, I, AS = 2.0e-3, 1.5e-6, 1.0e-3       # the shear part of the tip deflection is 1.8 % of the bending one


def cantilever(section, n_elements=1, load=None):
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(L, 0.0)
    m.add_member(a, b, section, n_elements=n_elements)
    m.fix(a)
    if load is None:
        m.add_load(b, fz=-P)
    else:
        m.add_member_load(0, load)
    return m, b


@pytest.mark.parametrize("n_elements", [1, 3])
def test_cantilever_tip_load_adds_P_L_over_G_As(n_elements):
    m, tip = cantilever(Section(E=E, A=A, I=I, As=AS, G=G), n_elements)
    u = m.solve().displacement(tip)
    bending, shear = P * L**3 / (3 * E * I), P * L / (G * AS)
    assert u[1] == pytest.approx(-(bending + shear), rel=1e-13)
    assert u[2] == pytest.approx(-P * L**2 / (2 * E * I), rel=1e-13)
    assert shear / bending > 0.01                       # the test sees the shear term


def test_without_As_the_cantilever_is_euler_bernoulli_bit_for_bit():
    m, tip = cantilever(Section(E=E, A=A, I=I))
    m2, _ = cantilever(Section(E=E, A=A, I=I, G=G))     # G alone changes nothing
    assert np.array_equal(m.solve().u, m2.solve().u)
    assert m.solve().displacement(tip)[1] == pytest.approx(-P * L**3 / (3 * E * I), rel=1e-13)


def test_cantilever_uniform_load_shear_part_q_L2_over_2_G_As():
    q = -2.0e4
    m, tip = cantilever(Section(E=E, A=A, I=I, As=AS, G=G), load=q)
    w = abs(q) * L**4 / (8 * E * I) + abs(q) * L**2 / (2 * G * AS)
    assert m.solve().displacement(tip)[1] == pytest.approx(-w, rel=1e-13)


def test_fixed_fixed_central_load_P_L3_over_192_EI_plus_P_L_over_4_G_As():
    m = FrameModel()
    a, c, b = m.add_node(0.0, 0.0), m.add_node(L / 2, 0.0), m.add_node(L, 0.0)
    s = Section(E=E, A=A, I=I, As=AS, G=G)
    m.add_beam(a, c, s)
    m.add_beam(c, b, s)
    m.fix(a)
    m.fix(b)
    m.add_load(c, fz=-P)
    w = P * L**3 / (192 * E * I) + P * L / (4 * G * AS)
    assert m.solve().displacement(c)[1] == pytest.approx(-w, rel=1e-12)


mp = pytest.importorskip("mpmath")
mp.mp.dps = 30


def _law(law, x):
    """A Section law at member coordinate x (an mpf), for mpmath."""
    if isinstance(law, SquaredLinear):
        a, b = mp.sqrt(law.start), mp.sqrt(law.end)
        return ((1 - x) * a + x * b) ** 2
    if callable(law):
        return mp.mpf(float(law(np.array(float(x)))))   # only for the smooth test law below
    v = np.atleast_1d(law)
    return (1 - x) * mp.mpf(v[0]) + x * mp.mpf(v[-1])


@pytest.mark.parametrize("I_law, As_law", [
    ((3.0e-6, 0.5e-6), (1.6e-3, 0.4e-3)),                          # linear I and As: closed forms
    (SquaredLinear(3.0e-6, 0.5e-6), (1.6e-3, 0.4e-3)),
    ((3.0e-6, 0.5e-6), lambda xi: 1.6e-3 * (1.0 - 0.6 * np.asarray(xi)**2)),   # a callable As: quadrature
])
@pytest.mark.parametrize("n_elements", [1, 4])
def test_tapered_cantilever_against_30_digit_quadrature(I_law, As_law, n_elements):
    """Tip deflection under a tip load and under a uniform load (unit-load method):
    w = int M m / (E I) ds + int V v / (G As) ds, m = L - s, v = 1."""
    q = -2.0e4
    s = Section(E=E, A=(2e-3, 1e-3), I=I_law, As=As_law, G=G)
    L_ = mp.mpf(L)

    def deflection(M, V):
        bend = mp.quad(lambda x: M(x) * (L_ - x) / (E * _law(I_law, x / L_)), [0, L_])
        shear = mp.quad(lambda x: V(x) / (G * _law(As_law, x / L_)), [0, L_])
        return float(bend + shear)

    tip = deflection(lambda x: P * (L_ - x), lambda x: P)
    uniform = deflection(lambda x: -q * (L_ - x) ** 2 / 2, lambda x: -q * (L_ - x))
    m, node = cantilever(s, n_elements)
    assert m.solve().displacement(node)[1] == pytest.approx(-tip, rel=1e-12)
    m, node = cantilever(s, n_elements, load=q)
    assert m.solve().displacement(node)[1] == pytest.approx(-uniform, rel=1e-12)


def _portal(space: bool):
    """A tapered portal with a member load, a tip load and a spring, in the plane (y, z) or in
    space in the plane x = 0 (vecxz = x: the plane's I and As are the space's Iz and Asy)."""
    sections = [dict(E=E, A=(2e-3, 1.2e-3), I=(2e-6, 1e-6), As=(1.2e-3, 0.7e-3)),
                dict(E=0.7 * E, A=1.5e-3, I=SquaredLinear(1.2e-6, 2.5e-6), As=0.9e-3)]
    if space:
        m = SpaceFrameModel()
        made = [SpaceSection(E=d["E"], G=G, A=d["A"], Iy=1e-5, Iz=d["I"], J=1e-5, Asy=d["As"], Asz=1e-3)
                for d in sections]
        add = lambda y, z: m.add_node(0.0, y, z)                                  # noqa: E731
    else:
        m = FrameModel()
        made = [Section(E=d["E"], A=d["A"], I=d["I"], As=d["As"], G=G) for d in sections]
        add = m.add_node
    nodes = [add(0.0, 0.0), add(0.0, 1.2), add(1.5, 1.4), add(1.6, 0.0)]
    kw = dict(vecxz=(1.0, 0.0, 0.0)) if space else {}
    m.add_member(nodes[0], nodes[1], made[0], n_elements=2, **kw)
    m.add_member(nodes[1], nodes[2], made[1], n_elements=3, **kw)
    m.add_member(nodes[2], nodes[3], made[0], **kw)
    m.fix(nodes[0])
    m.fix(nodes[3])
    if space:
        for node in set(range(m.n_nodes)) - {nodes[0], nodes[3]}:
            m.fix(node, dofs=("ux", "ry", "rz"), name=f"out of plane {node}")
        m.add_load(nodes[1], fy=3e4, fz=-1e4, mx=2e3)
    else:
        m.add_load(nodes[1], fy=3e4, fz=-1e4, mx=2e3)
    m.add_member_load(1, (-4e4, -1e4), direction="local_z" if not space else "local_y")
    return m


def test_plane_timoshenko_model_built_in_space_gives_the_same_numbers():
    p, s = _portal(False).solve(), _portal(True).solve()
    scale = np.abs(p.u).max()
    assert np.abs(s.u[:, :, 1:4] - p.u).max() <= 1e-12 * scale
    forces = s.end_forces[:, :, [0, 1, 5, 6, 7, 11]]
    assert np.abs(forces - p.end_forces).max() <= 1e-12 * np.abs(p.end_forces).max()
    # and the shear areas matter here: the Euler-Bernoulli plane model differs by > 1e-3
    eb = _portal(False)
    eb.sections[:] = [Section(E=x.E, A=x.A, I=x.I) for x in eb.sections]
    assert np.abs(eb.solve().u - p.u).max() > 1e-3 * scale


def test_As_without_G_is_refused_by_name():
    with pytest.raises(ModelError, match=r"Section\.G .*required when Section\.As"):
        Section(E=E, A=A, I=I, As=AS)
    with pytest.raises(ModelError, match=r"Section\.As must be > 0"):
        Section(E=E, A=A, I=I, As=0.0, G=G)


def _kinked_frame(p):
    """A clamped tapered Timoshenko member (a straight chain of 3 elements) and a kinked pair of
    beams (a general chain), a ground spring; ``p`` moves the nodes."""
    m = FrameModel()
    a = m.add_node(0.0, 0.0)
    b = m.add_node(1.0 + 0.2 * p, 0.3)
    c = m.add_node(1.6, 0.9 + 0.3 * p)
    d = m.add_node(2.4 - 0.1 * p, 0.5)
    m.add_member(a, b, Section(E=E, A=(2e-3, 1e-3), I=(3e-6, 1e-6), As=(1.4e-3, 0.6e-3), G=G), n_elements=3)
    kink = Section(E=0.8 * E, A=1.2e-3, I=SquaredLinear(1e-6, 2e-6), As=0.8e-3, G=0.9 * G)
    m.add_beam(b, c, kink)
    m.add_beam(c, d, kink)
    m.fix(a)
    m.add_ground_spring(d, 3e6, direction=(0.3, 1.0))
    m.add_load(b, fy=2e3, fz=-4e3, mx=300.0)
    m.add_load(d, fy=-1e3, fz=-5e3)
    return m


def test_batch_with_As_equals_the_single_solves():
    """The batched solver (straight chains in closed form, general chains element by element)
    with shear areas gives each model's single solve (the plane solver above) to 1e-12."""
    from fem.batch import plan_batch, solve_batch

    ps = np.linspace(-1.0, 1.0, 5)
    models = [_kinked_frame(p) for p in ps]
    template = models[2]
    plan = plan_batch(template, loaded_nodes=[1, 3])
    coords = np.array([m.nodes for m in models], dtype=float)
    loads = template.load_matrix()[:, 0].reshape(1, -1, 3)
    batch = solve_batch(plan, coords, loads)
    for k, m in enumerate(models):
        single = m.solve()
        scale = np.abs(single.u).max()
        for node in (1, 3):      # the retained nodes (2 lies inside the kinked chain)
            assert np.abs(batch.displacement(node)[k, 0] - single.displacement(node)).max() <= 1e-12 * scale
    # the shear areas matter: the Euler-Bernoulli batch differs by > 1e-3
    eb = _kinked_frame(0.0)
    eb.sections[:] = [Section(E=x.E, A=x.A, I=x.I) for x in eb.sections]
    w_eb = solve_batch(plan_batch(eb, loaded_nodes=[1, 3]), coords[2:3], loads).displacement(3)[0, 0]
    assert np.abs(w_eb - batch.displacement(3)[2, 0]).max() > 1e-3 * np.abs(w_eb).max()
