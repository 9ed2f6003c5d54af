"""The generated batch kernels (fem.batch, fem.batch_kernel): straight chains from closed-form
flexibility constants, curved and bent chains element by element, retained-node coordinates.

References: the Euler-Bernoulli cantilever (tip deflection P L^3 / (3 E I), rotation
P L^2 / (2 E I), elongation N L / (E A)); for a linearly tapered I(x) the force-method
integrals int (L - x)^k / (E I(x)) dx by mpmath quadrature; the single-model solver
(fem.solve: sparse assembly of every element, master-slave elimination) for the rest.
"""
from __future__ import annotations

import mpmath
import numpy as np
import pytest

from fem import FrameModel, ModelError, Section
from fem.batch import plan_batch, solve_batch

E = 2.0e11


def cantilever(n_elements: int, section: Section, angle: float = 0.3, length: float = 1.7) -> FrameModel:
    m = FrameModel()
    root = m.add_node(0.0, 0.0, "root")
    tip = m.add_node(length * np.cos(angle), length * np.sin(angle), "tip")
    m.add_member(root, tip, section, n_elements)
    m.fix(root, name="clamp")
    return m


def tip_loads(model: FrameModel) -> np.ndarray:
    """Three unit load cases at the tip (node 1): f_y, f_z, m_x."""
    loads = np.zeros((3, model.n_nodes, 3))
    loads[:, 1] = np.eye(3)
    return loads


def local_compliance(angle: float, EA_int, EI_int) -> np.ndarray:
    """Tip compliance (global axes) of a cantilever along ``angle`` from its flexibility
    integrals: EA_int = int dx / EA, EI_int[k] = int (L - x)^k / EI dx."""
    F = np.array([[EA_int, 0.0, 0.0], [0.0, EI_int[2], EI_int[1]], [0.0, EI_int[1], EI_int[0]]])
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # local -> global
    return R @ F @ R.T


@pytest.mark.parametrize("n_elements", [1, 7, 1000])
def test_uniform_cantilever_tip_compliance_for_any_mesh(n_elements):
    """P L^3 / 3EI, P L^2 / 2EI, L / EI and L / EA at the tip, whatever the number of elements,
    from the end points only (retained-node coordinates)."""
    A, I, L, angle = 3.0e-4, 2.0e-9, 1.7, 0.3
    model = cantilever(n_elements, Section(E, A, I), angle, L)
    plan = plan_batch(model, loaded_nodes=[1])
    assert plan.all_straight and len(plan.retained) == 2
    coords = np.asarray(model.nodes)[plan.retained][None]
    C = np.swapaxes(solve_batch(plan, coords, tip_loads(model)[:, plan.retained]).displacement(1)[0], 0, 1)
    expected = local_compliance(angle, L / (E * A), [L / (E * I), L**2 / (2 * E * I), L**3 / (3 * E * I)])
    np.testing.assert_allclose(C, expected, rtol=1e-12, atol=1e-14 * np.abs(expected).max())


@pytest.mark.parametrize("n_elements", [1, 5, 300])
def test_tapered_cantilever_matches_quadrature(n_elements):
    """A linear law in A and I over the member (xi = 0 at the root): the flexibility integrals
    by 30-digit quadrature.  The batch sums the element constants once at plan time."""
    A0, A1, I0, I1, L, angle = 4.0e-4, 1.5e-4, 3.0e-9, 0.8e-9, 1.3, -0.7
    model = cantilever(n_elements, Section(E, (A0, A1), (I0, I1)), angle, L)
    mpmath.mp.dps = 30
    law = lambda a, b: (lambda x: a + (b - a) * x / L)  # noqa: E731
    A, I = law(A0, A1), law(I0, I1)
    EA_int = float(mpmath.quad(lambda x: 1 / (E * A(x)), [0, L]))
    EI_int = [float(mpmath.quad(lambda x, k=k: (L - x) ** k / (E * I(x)), [0, L])) for k in range(3)]
    plan = plan_batch(model, loaded_nodes=[1])
    coords = np.asarray(model.nodes)[None]
    C = np.swapaxes(solve_batch(plan, coords, tip_loads(model)).displacement(1)[0], 0, 1)
    np.testing.assert_allclose(C, local_compliance(angle, EA_int, EI_int), rtol=1e-11)


def test_kernel_does_not_grow_with_the_mesh():
    """The generated code of a straight member is the same for 1 and 500 elements: nothing per
    interior element exists per model."""
    section = Section(E, 3.0e-4, 2.0e-9)
    one, many = (plan_batch(cantilever(n, section), loaded_nodes=[1]) for n in (1, 500))
    assert one.kernel.source == many.kernel.source


def arc(shift: np.ndarray, n: int = 6, radius: float = 0.8) -> FrameModel:
    """A quarter circle of n beams clamped at one end with a rigid arm and a spring at the other
    (a curved chain); ``shift`` (n + 2, 2) moves every node."""
    m = FrameModel()
    angles = np.linspace(0.0, np.pi / 2, n + 1)
    nodes = [m.add_node(radius * np.cos(a) + shift[k, 0], radius * np.sin(a) + shift[k, 1]) for k, a in enumerate(angles)]
    section = Section(E, (3e-4, 2e-4), (4e-9, 2e-9))
    for k in range(n):
        if k % 2:  # some beams run against the chain
            m.add_beam(nodes[k + 1], nodes[k], section, xi=(1.0, 0.0))
        else:
            m.add_beam(nodes[k], nodes[k + 1], section)
    m.fix(nodes[0], name="clamp")
    arm = m.add_node(0.3 + shift[n + 1, 0], radius + shift[n + 1, 1])
    m.rigid_link(nodes[-1], arm, name="arm")
    m.add_ground_spring(arm, 2e5, (0.6, 0.8), name="spring")
    m.add_load(arm, 40.0, -70.0, 3.0, case=0)
    m.add_load(arm, mx=-5.0, case=1)
    return m


def compare_with_single(models, plan, coords, loads):
    batch = solve_batch(plan, coords, loads)
    for k, model in enumerate(models):
        single = model.solve()
        for node in plan.retained:
            np.testing.assert_allclose(batch.displacement(node)[k], single.u[:, node], rtol=1e-10,
                                       atol=1e-12 * np.abs(single.u).max())
        np.testing.assert_allclose(batch.chain_energy[k].sum(axis=1), single.beam_energy.sum(axis=1), rtol=1e-10)
        np.testing.assert_allclose(batch.spring_forces[k], single.spring_forces, rtol=1e-10)
    return batch


def test_curved_chain_equals_single_models():
    """A chain whose nodes are not on a line is summed element by element; same numbers as
    the single-model solver for every model of the batch."""
    shifts = np.random.default_rng(3).normal(scale=0.02, size=(5, 8, 2))
    models = [arc(s) for s in shifts]
    plan = plan_batch(models[0])
    assert not plan.all_straight
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(models[0].load_matrix().reshape(-1, 3, 2), 2, 0)
    compare_with_single(models, plan, coords, loads)
    with pytest.raises(ModelError, match="coords must have shape"):
        solve_batch(plan, coords[:, plan.retained], loads)


def test_batch_that_bends_a_straight_chain():
    """Template straight, batch not: the interior nodes are checked and the bent chain solved
    element by element (a kernel with full 3 x 3 chain stiffnesses, compiled on demand)."""
    section = Section(E, (3e-4, 1e-4), (2e-9, 1e-9))
    template = cantilever(4, section)
    template.add_load(1, 10.0, -20.0, 1.0)
    plan = plan_batch(template, loaded_nodes=[1])
    models = []
    for bend in (0.0, 0.01, -0.03):
        m = cantilever(4, section)
        m.nodes[2] = (m.nodes[2][0] - bend * np.sin(0.3), m.nodes[2][1] + bend * np.cos(0.3))  # the middle node
        m.add_load(1, 10.0, -20.0, 1.0)
        models.append(m)
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(template.load_matrix().reshape(-1, 3, 1), 2, 0)
    compare_with_single(models, plan, coords, loads)


def test_retained_coordinates_equal_full_coordinates():
    section = Section(E, 3e-4, 2e-9)
    model = cantilever(25, section)
    plan = plan_batch(model, loaded_nodes=[1])
    rng = np.random.default_rng(1)
    coords = np.asarray(model.nodes)[None] * rng.uniform(0.8, 1.2, size=(6, 1, 1))  # scaled copies: still straight
    full = solve_batch(plan, coords, tip_loads(model))
    kept = solve_batch(plan, coords[:, plan.retained], tip_loads(model)[:, plan.retained])
    np.testing.assert_allclose(kept.u, full.u, rtol=1e-13)


def test_chain_of_zero_length_is_refused():
    model = cantilever(3, Section(E, 3e-4, 2e-9))
    plan = plan_batch(model, loaded_nodes=[1])
    coords = np.asarray(model.nodes)[plan.retained][None].repeat(3, axis=0)
    coords[2, 1] = coords[2, 0]  # model 2: the tip on the root
    with pytest.raises(ModelError, match=r"model #2 of the batch: the chain from node 0 \(root\) to node 1 \(tip\) "
                                         r"has \(almost\) zero length"):
        solve_batch(plan, coords, tip_loads(model)[:, plan.retained])


def spring_truss(corner: np.ndarray) -> FrameModel:
    """A node held by two springs from fixed nodes at (0, 0) and (1, 0); its rotation fixed."""
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0, "left"), m.add_node(1.0, 0.0, "right")
    c = m.add_node(*corner, "corner")
    m.fix(a, name="left support")
    m.fix(b, name="right support")
    m.fix(c, ("rx",), name="corner rotation")
    for node, k in ((a, 3e5), (b, 7e5)):
        m.add_spring(node, c, k, np.subtract(corner, m.nodes[node]), name=f"spring {node}")
    return m


def test_springs_between_distinct_nodes_follow_their_nodes():
    """A two-node spring acts along the line of its nodes (COMBIN14), so in a batch its
    direction comes from each model's coordinates: u = (sum k e e^T)^-1 f for every corner."""
    rng = np.random.default_rng(5)
    corners = np.column_stack([rng.uniform(0.2, 0.8, 7), rng.uniform(0.3, 1.2, 7)])
    template = spring_truss(corners[0])
    plan = plan_batch(template, loaded_nodes=[2])
    coords = np.repeat(np.asarray(template.nodes)[None], len(corners), axis=0)
    coords[:, 2] = corners
    loads = np.zeros((2, 3, 3))
    loads[0, 2] = [10.0, -4.0, 0.0]
    loads[1, 2] = [0.0, 1.0, 0.0]
    batch = solve_batch(plan, coords, loads)
    for k, corner in enumerate(corners):
        K = np.zeros((2, 2))
        for base, stiffness in (((0.0, 0.0), 3e5), ((1.0, 0.0), 7e5)):
            e = (corner - base) / np.linalg.norm(corner - base)
            K += stiffness * np.outer(e, e)
        for case in range(2):
            np.testing.assert_allclose(batch.displacement(2)[k, case, :2], np.linalg.solve(K, loads[case, 2, :2]),
                                       rtol=1e-12)
        single = spring_truss(corner).solve(np.moveaxis(loads, 0, -1).reshape(-1, 2))
        np.testing.assert_allclose(batch.spring_forces[k], single.spring_forces, rtol=1e-12)
        np.testing.assert_allclose(batch.reaction(0)[k], np.stack([single.constraint_force("left support", c)
                                                                    for c in range(2)]), rtol=1e-10, atol=1e-9)
