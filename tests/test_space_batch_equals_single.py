"""The batched space solver (fem.space.batch) against SpaceFrameModel.solve one model at a time.

Source of the expected values: fem.space.solve, the single-model solver (exact elimination of
the constraints on the full mesh, its own element assembly and sparse factorization), run on
each model of the batch separately; the verdicts against the exceptions it raises.
"""
import numpy as np
import pytest

from benchmarks.space import random_points  # the benchmark's random tripod points (rng from seed)
from fem import SpaceFrameModel, SpaceSection
from fem.errors import IllConditionedError, MechanismError, ModelError
from fem.space.batch import ILL_CONDITIONED, MECHANISM, OK, plan_batch, solve_batch

STEEL = dict(E=210e9, G=81e9)


def tripod(p: dict, n_elements: int = 3, settle: float = 0.0, turn: float = 0.0) -> SpaceFrameModel:
    """Three clamped legs (members of n_elements), a platform node rigidly linked to one leg top,
    to the second through a ball joint, to the third through a universal joint (its axes x and
    y, the second tilted by ``turn`` rad about x); a cross member, a bent two-element bar, springs, a rotational
    spring and a bushing to the ground."""
    leg = SpaceSection(A=4e-4, Iy=2e-8, Iz=3e-8, J=4e-8, Asy=3e-4, Asz=3e-4, **STEEL)
    taper = SpaceSection(A=(5e-4, 3e-4), Iy=(3e-8, 1e-8), Iz=(2e-8, 2e-8), J=(4e-8, 2e-8), **STEEL)
    m = SpaceFrameModel()
    base = [m.add_node(*p[f"b{k}"]) for k in range(3)]
    top = [m.add_node(*p[f"t{k}"]) for k in range(3)]
    c = m.add_node(*p["c"])
    ball = m.add_node(*p["t1"])
    cross = m.add_node(*p["t2"])
    bend = m.add_node(*p["bend"])
    for k in range(3):
        m.fix(base[k], values=(0.0, 0.0, -settle if k == 0 else 0.0, 0.0, settle if k == 2 else 0.0, 0.0),
              dofs=("ux", "uy", "uz", "rx", "ry", "rz"))
        m.add_member(base[k], top[k], leg if k != 1 else taper, n_elements=n_elements, vecxz=(1.0, 0.3, 0.0))
    m.add_member(top[0], top[1], leg, n_elements=n_elements, vecxz=(0.0, 0.0, 1.0))
    m.add_beam(top[1], bend, taper, vecxz=(0.0, 0.0, 1.0))
    m.add_beam(top[2], bend, leg, vecxz=(0.0, 0.0, 1.0))
    m.rigid_link(c, top[0])
    m.rigid_link(c, ball)
    m.spherical(ball, top[1])
    m.rigid_link(c, cross)
    m.universal(cross, top[2], (1.0, 0.0, 0.0), (0.0, np.cos(turn), np.sin(turn)))
    m.add_spring(c, None, 3e5, direction=(0.2, 0.1, 1.0))
    m.add_spring(c, bend, 2e6, direction=np.subtract(p["bend"], p["c"]))
    m.add_rotational_spring(c, None, 4e3, axis=(0.0, 0.0, 1.0))
    m.add_bushing(top[2], None, np.diag([1e5, 2e5, 3e5, 1e2, 2e2, 3e2]))
    return m


def loads_for(m: SpaceFrameModel) -> np.ndarray:
    f = np.zeros((2, m.n_nodes, 6))
    f[0, 6] = (100.0, -200.0, 300.0, 10.0, -20.0, 30.0)
    f[1, 6] = (0.0, 0.0, -1e3, 0.0, 5.0, 0.0)
    return f


@pytest.mark.parametrize("n_elements", [1, 3])
def test_batch_equals_single_model_solves_on_random_tripods(n_elements):
    """Displacements of every retained node and the base reactions of 6 random tripods of one
    topology (rigid links whose offsets all change, ball and universal joints, springs, a
    bushing, tapered and Timoshenko members; and with prescribed support values) equal
    fem.space.solve per model to 1e-12."""
    points = random_points(6, seed=7)
    models = [tripod(p, n_elements) for p in points]
    plan = plan_batch(models[0], loaded_nodes=[6])
    coords = np.array([m.nodes for m in models])
    F = loads_for(models[0])
    batch = solve_batch(plan, coords, F)
    assert np.all(batch.status == OK)
    for k, m in enumerate(models):
        sol = m.solve(loads=F.reshape(2, -1).T)
        ref = sol.u[:, plan.retained]
        assert np.abs(batch.u[k] - ref).max() <= 1e-12 * np.abs(ref).max()
        for case in range(2):
            R = sol.reactions(case)[:3]
            assert np.abs(batch.nodal_reactions[k, case, :3] - R).max() <= 1e-12 * np.abs(R).max()
    # prescribed values: a settlement of foot 0 and a rotation of foot 2
    settled = [tripod(p, n_elements, settle=1e-3) for p in points[:3]]
    out = solve_batch(plan_batch(settled[0], loaded_nodes=[6]), coords[:3], F)
    for k, m in enumerate(settled):
        ref = m.solve(loads=F.reshape(2, -1).T).u[:, plan.retained]
        assert np.abs(out.u[k] - ref).max() <= 1e-12 * np.abs(ref).max()
        R = m.solve(loads=F.reshape(2, -1).T).reactions(0)[:3]
        assert np.abs(out.nodal_reactions[k, 0, :3] - R).max() <= 1e-12 * np.abs(R).max()
    # the retained coordinates alone give the same numbers
    again = solve_batch(plan, coords[:, plan.retained], F[:, plan.retained])
    assert np.array_equal(again.u, batch.u)


def test_plans_whose_joint_axes_differ_share_one_generated_kernel():
    """Two tripods whose universal joints turn about different axes (constraint coefficients
    that are direction cosines: other values, the same structure) get one generated kernel and
    factorization (compiled once per process, fem.batch_kernel.parametrize), and each batch still
    equals fem.space.solve of its own models to 1e-12 -- the values are the plan's, not the
    first plan's."""
    points = random_points(3, seed=11)
    plans, batches = [], []
    for turn in (0.3, 0.6):  # both tilts leave z the largest component of the held normal
        models = [tripod(p, 1, turn=turn) for p in points]
        plan = plan_batch(models[0], loaded_nodes=[6])
        F = loads_for(models[0])
        batch = solve_batch(plan, np.array([m.nodes for m in models]), F)
        for k, m in enumerate(models):
            ref = m.solve(loads=F.reshape(2, -1).T).u[:, plan.retained]
            assert np.abs(batch.u[k] - ref).max() <= 1e-12 * np.abs(ref).max()
        plans.append(plan)
        batches.append(batch)
    assert plans[0].coefficients != plans[1].coefficients
    assert plans[0].kernel is plans[1].kernel and plans[0].factor is plans[1].factor
    assert np.abs(batches[0].u - batches[1].u).max() > 1e-3 * np.abs(batches[0].u).max()  # other axes, other answer


def test_straight_chains_are_condensed_whatever_their_elements():
    """A leg of 1 or 12 elements leaves the same retained nodes and the same displacements
    (to 1e-11 of the largest: the 12-element reference mesh carries its own rounding, 2.7e-12
    measured): the chains are one segment each, their interior nodes condensed.  Source: the
    single-model solve of the 12-element mesh."""
    p = random_points(2, seed=3)
    coarse, fine = (plan_batch(tripod(p[0], n), loaded_nodes=[6]) for n in (1, 12))
    assert len(fine.retained) == len(coarse.retained) and len(fine.segments) == len(coarse.segments)
    models = [tripod(q, 12) for q in p]
    u = solve_batch(fine, np.array([m.nodes for m in models]), loads_for(models[0])).u
    ref = models[1].solve(loads=loads_for(models[1]).reshape(2, -1).T).u[:, fine.retained]
    assert np.abs(u[1] - ref).max() <= 1e-11 * np.abs(ref).max()


def anchored(z: float, short: float) -> SpaceFrameModel:
    """Node P held by three springs to fixed anchors in the plane z = 0 (P at height z: coplanar,
    a mechanism, when z = 0), plus a stiff floating beam of length ``short`` on soft bushings."""
    m = SpaceFrameModel()
    s = SpaceSection(A=1e-3, Iy=1e-6, Iz=1e-6, J=2e-6, **STEEL)
    P = m.add_node(0.0, 0.0, z, name="P")
    for a in (0.0, 2.1, 4.2):
        q = m.add_node(np.cos(a), np.sin(a), 0.0)
        m.fix(q)
        m.add_spring(P, q, 1e6, direction=np.subtract(m.nodes[q], m.nodes[P]))
    m.fix(P, ["rx", "ry", "rz"])
    a, b = m.add_node(3.0, 0.0, 0.0), m.add_node(3.0 + short, 0.0, 0.0)
    m.add_beam(a, b, s)
    for node in (a, b):
        m.add_bushing(node, None, np.eye(6) * 1e-1)
    return m


def test_verdicts_per_model_mechanism_named_and_ill_conditioned():
    """Model 1 (P coplanar with its anchors) is a mechanism whose free DOF is P uz, model 2 (the
    floating beam 1 mm long: 12 EI / L^3 = 2.5e13 against 0.1 N/m bushings) ill-conditioned;
    the single-model solver raises MechanismError for model 1 and IllConditionedError for
    model 2, whose reduced stiffness (fem.space.solve, check=False) is positive definite with a
    condition number beyond 1e13 (numpy.linalg.eigvalsh of its diagonally scaled form)."""
    models = [anchored(0.5, 1.0), anchored(0.0, 1.0), anchored(0.5, 1e-3)]
    with pytest.raises(MechanismError):
        models[1].solve()
    with pytest.raises(IllConditionedError):
        models[2].solve()
    Kr = models[2].solve(check=False).reduced.toarray()
    d = 1.0 / np.sqrt(np.diag(Kr))
    lam = np.linalg.eigvalsh(Kr * d[:, None] * d[None, :])
    assert lam[0] > 0 and lam[-1] / lam[0] > 1e13
    plan = plan_batch(models[0], loaded_nodes=[0])
    F = np.zeros((1, models[0].n_nodes, 6))
    F[0, 0, 2] = 1.0
    out = solve_batch(plan, np.array([m.nodes for m in models]), F, on_failure="mask")
    assert out.status.tolist() == [OK, MECHANISM, ILL_CONDITIONED]
    assert "free: node 0 (P) uz" in out.messages[1] and "mechanism" in out.messages[1]
    assert out.messages[2].startswith("ill-conditioned: stiffness ratio")
    assert np.all(np.isnan(out.u[1:])) and np.all(np.isfinite(out.u[0]))
    ref = models[0].solve(loads=F.reshape(1, -1).T).u[:, plan.retained]
    assert np.abs(out.u[0] - ref).max() <= 1e-12 * np.abs(ref).max()
    with pytest.raises(MechanismError, match="model #1 of the batch"):
        solve_batch(plan, np.array([m.nodes for m in models]), F)


def test_bad_batch_input_is_named():
    m = anchored(0.5, 1.0)
    plan = plan_batch(m)
    with pytest.raises(ModelError, match="coords must have shape"):
        solve_batch(plan, np.zeros((2, m.n_nodes, 2)), np.zeros((1, m.n_nodes, 6)))
    with pytest.raises(ModelError, match="loads must have shape"):
        solve_batch(plan, np.array([m.nodes]), np.zeros((1, m.n_nodes, 3)))
    with pytest.raises(ModelError, match="coords must be finite"):
        solve_batch(plan, np.full((1, m.n_nodes, 3), np.nan), np.zeros((1, m.n_nodes, 6)))


def test_a_segment_collapsed_in_one_model_is_named():
    """Model #1 puts the floating beam's far node onto its first: a zero-length segment, named."""
    models = [anchored(0.5, 1.0), anchored(0.5, 1.0)]
    coords = np.array([m.nodes for m in models])
    coords[1, 5] = coords[1, 4]
    plan = plan_batch(models[0])
    with pytest.raises(ModelError, match=r"model #1 of the batch: the segment from node 4 to node 5 has zero length"):
        solve_batch(plan, coords, np.zeros((1, models[0].n_nodes, 6)))


def test_displacement_and_reaction_by_template_node():
    """SpaceBatchSolution.displacement/reaction pick a retained node's (n, c, 6); a condensed
    interior node is refused by name."""
    points = random_points(2, seed=1)
    models = [tripod(p, 3) for p in points]
    plan = plan_batch(models[0], loaded_nodes=[6])
    out = solve_batch(plan, np.array([m.nodes for m in models]), loads_for(models[0]))
    assert out.displacement(6).shape == (2, 2, 6)
    assert np.array_equal(out.reaction(0), out.nodal_reactions[:, :, int(plan.node_position[0])])
    interior = int(np.flatnonzero(plan.node_position < 0)[0])
    with pytest.raises(ModelError, match="condensed inside a chain"):
        out.displacement(interior)
