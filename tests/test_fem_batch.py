"""The batched solver (fem.batch) gives the single-model solver's numbers for every model."""
from __future__ import annotations

import numpy as np
import pytest

from analytic import BRANCHES, RobotParameters, analyze
from compare.casefiles.case import FemOptions
from compare.models.paper_fem import analyze_fem, analyze_fem_batch, compliance_fem_batch
from conftest import random_reachable_poses
from fem import FrameModel, MechanismError, ModelError, Section
from fem.batch import plan_batch, solve_batch

SECTION = Section(2.0e11, (3e-3, 1e-3), (8e-6, 2e-6))


def frame(shift: np.ndarray, flip: bool = False, settle: float = 0.0, pinned: bool = False) -> FrameModel:
    """A bent tapered member (two straight parts), a rigid arm with a spring, a prescribed
    support settlement and loads at the retained nodes; ``shift`` moves every node.  With
    ``pinned`` the root is a pin and the spring is left out: the member can swing (a mechanism)."""
    m = FrameModel()
    root = m.add_node(*(np.array([0.0, 0.0]) + shift[0]), "root")
    knee = m.add_node(*(np.array([1.0, 0.2]) + shift[1]), "knee")
    tip = m.add_node(*(np.array([2.0, 0.1]) + shift[2]), "tip")
    m.add_member(root, knee, SECTION, 4)
    if flip:  # the second part built from its far end: the chain runs against these elements
        nodes = m.add_member(tip, knee, SECTION, 3)
    else:
        nodes = m.add_member(knee, tip, SECTION, 3)
    del nodes
    if pinned:
        m.fix(root, ("uy", "uz"), name="pin")
    else:
        m.fix(root, ("uy", "uz", "rx"), values=[settle, 0.0, 0.0], name="clamp")
    arm = m.add_node(*(np.array([2.0, 0.5]) + shift[3]), "arm")
    m.rigid_link(tip, arm, name="arm")
    if not pinned:
        m.add_ground_spring(arm, 1e6, (1.0, 0.3), name="spring")
    m.add_load(arm, 100.0, -300.0, 40.0, case=0)
    m.add_load(tip, fz=50.0, case=1)
    return m


def shifts(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).normal(scale=0.05, size=(n, 4, 2))


@pytest.mark.parametrize("flip", [False, True])
@pytest.mark.parametrize("settle", [0.0, 1e-4])
def test_batch_equals_single_models(flip, settle):
    moves = shifts(6)
    models = [frame(s, flip, settle) for s in moves]
    template = models[0]
    plan = plan_batch(template, loaded_nodes=[1])  # keep the knee; tip and arm are constraint nodes
    assert plan.node_position[[0, 1, 2, 8]].min() >= 0
    assert len(plan.chains) == 2 and sorted(len(c.beams) for c in plan.chains) == [3, 4]
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(template.load_matrix().reshape(-1, 3, 2), 2, 0)
    batch = solve_batch(plan, coords, loads, chunk=4)  # two chunks
    for k, model in enumerate(models):
        single = model.solve()
        for node in plan.retained:
            np.testing.assert_allclose(batch.displacement(node)[k], single.u[:, node], rtol=1e-10,
                                       atol=1e-12 * np.abs(single.u).max())
        chain_energy = batch.chain_energy[k].sum(axis=1)
        np.testing.assert_allclose(chain_energy, single.beam_energy.sum(axis=1), rtol=1e-10)
        np.testing.assert_allclose(batch.spring_forces[k], single.spring_forces, rtol=1e-10)
        np.testing.assert_allclose(batch.reaction(0)[k], np.stack([single.constraint_force("clamp", c)
                                                                    for c in range(2)]), rtol=1e-9, atol=1e-6)
        for c, chain in enumerate(plan.chains):  # the axial force at the chain's last element
            last = chain.beams[-1]
            N = single.section_forces()[0][:, last]
            expected = N[:, 0] if chain.flip[-1] else N[:, 1]
            np.testing.assert_allclose(batch.chain_axial_force(c, -1)[k], expected, rtol=1e-9, atol=1e-9)


def test_mechanism_is_named():
    """A member pinned at its root and free elsewhere swings: the batch names the model and DOFs."""
    models = [frame(sh, pinned=True) for sh in shifts(3)]
    plan = plan_batch(models[0])
    coords = np.stack([np.asarray(m.nodes) for m in models])
    with pytest.raises(MechanismError, match=r"model #0 of the batch is a mechanism \(1 zero-energy mode\(s\)\); free: .*root.* rx"):
        solve_batch(plan, coords, np.zeros((1, models[0].n_nodes, 3)))


def test_loads_inside_a_chain_are_refused():
    template = frame(np.zeros((4, 2)))
    plan = plan_batch(template)
    interior = int(np.flatnonzero(plan.node_position < 0)[0])
    loads = np.zeros((1, template.n_nodes, 3))
    loads[0, interior, 1] = 1.0
    with pytest.raises(ModelError, match="loads on nodes inside a chain"):
        solve_batch(plan, np.asarray(template.nodes)[None], loads)


@pytest.mark.parametrize("branch", BRANCHES)
@pytest.mark.parametrize("options", [FemOptions(10, "exact"), FemOptions(3, "stepped"), FemOptions(1, "exact")])
def test_robot_batch_equals_single_path(branch, options):
    params = RobotParameters(b2=0.75, d2=0.12, h2=0.09, k_tor=(3e4, 2e4, 4e4))
    poses = random_reachable_poses(params, 30, seed=4)
    W = np.array([500.0, -300.0, 20.0])
    ana = analyze(params, poses, W, branch)
    single = analyze_fem(params, ana.config, W, options)
    batch = analyze_fem_batch(params, ana.config, W, options, chunk=7)
    for name in ("displacement", "compliance", "joint_forces", "nut_forces", "energies"):
        a, b = getattr(single, name), getattr(batch, name)
        scale = np.abs(a).max(axis=tuple(range(1, a.ndim)), keepdims=True)
        assert np.max(np.abs(a - b) / scale) < 1e-8, name
    np.testing.assert_allclose(compliance_fem_batch(params, ana.config, options, chunk=11), batch.compliance,
                               rtol=1e-12)
    if options.taper == "exact":
        gap = np.abs(batch.displacement - ana.displacement) / np.abs(ana.displacement).max(axis=1, keepdims=True)
        assert gap.max() < 1e-6


def test_conflicting_constraints_are_named_by_the_plan():
    template = frame(np.zeros((4, 2)))
    template.fix(2, ("uy",), name="extra support")  # the tip's uy is a rigid-link master: fine
    template.fix(8, ("uz",), name="arm support")     # the arm's uz is the rigid link's slave: twice
    with pytest.raises(ModelError, match=r"node 8 \(arm\) DOF uz is constrained twice \(by arm and arm support\)"):
        plan_batch(template)


def inclined_cantilever(angle: float, shift: np.ndarray) -> FrameModel:
    """A clamped two-element member whose tip rides a roller on a rail inclined at ``angle`` (rad)
    and carries a ground spring: the roller's equation has the rail's direction cosines as its
    coefficients."""
    m = FrameModel()
    root = m.add_node(*(np.array([0.0, 0.0]) + shift[0]))
    tip = m.add_node(*(np.array([1.0, 0.1]) + shift[1]))
    m.add_member(root, tip, SECTION, 2)
    m.fix(root, ("uy", "uz", "rx"))
    m.roller(tip, (np.cos(angle), np.sin(angle)))
    m.add_ground_spring(tip, 2e6, (0.3, 1.0))
    m.add_load(tip, 100.0, -300.0, 20.0)
    return m


def test_plans_whose_rails_differ_share_one_generated_kernel():
    """Two frames whose rollers ride rails at other angles (the same constraint structure, other
    coefficients, fem.batch_kernel.parametrize) share one generated kernel, and each batch equals
    FrameModel.solve of its own models (reference: the single-model solver) to 1e-10."""
    kernels = []
    for angle in (0.2, 0.5):  # both rails nearer y than z: the same slave DOF
        models = [inclined_cantilever(angle, s) for s in shifts(3, seed=4)[:, :2]]
        plan = plan_batch(models[0])
        coords = np.stack([np.asarray(m.nodes) for m in models])
        loads = np.moveaxis(models[0].load_matrix().reshape(-1, 3, 1), 2, 0)
        batch = solve_batch(plan, coords, loads)
        for k, model in enumerate(models):
            single = model.solve()
            np.testing.assert_allclose(batch.displacement(1)[k], single.u[:, 1], rtol=1e-10,
                                       atol=1e-12 * np.abs(single.u).max())
        assert plan.coefficients  # the rail's direction cosines are parameters of the code
        kernels.append(plan.kernel)
    assert kernels[0] is kernels[1]
