"""The batched FE of a spatial machine made fast without changing its numbers: the template
planned once (compare.models.spatial_fem.SpatialFemTemplate), the bars' end rotations tied to
their starts (two_force_bars), the wrench case's segment forces alone
(fem.space.batch.segment_end_forces), the retained nodes' coordinates alone.

Sources: the closed-form end forces of a cantilever under a tip load (statics of a free body);
the frame without the tied rotations (the spherical joint's free bar end, a model with three
more DOFs per leg); the single-model solver (SpaceFrameModel.solve) pose by pose; the batch's
own element-map forces path (B k B^T u of fem.space.element's functions).
"""
from __future__ import annotations

import numpy as np
import pytest
from test_spatial_fem import random_machine, reachable_config, relative, wrench

from fem import SpaceFrameModel, SpaceSection
from fem.space.batch import plan_batch, segment_end_forces, solve_batch

from benchmarks.hexapod import gough_case, gough_poses, hexapod_rows
from compare import machine_of
from compare.casefiles.case import FemOptions
from compare.models.spatial_fem import (N_UNIT, SpatialFemTemplate, _loads, analyze_spatial_fem,
                                        analyze_spatial_fem_batch, build_spatial_frame)
from analytic.spatial import solve_spatial_legs

BRANCH = {"UPS": "", "PUS": "++++++", "RUS": "------"}


def test_segment_end_forces_of_a_cantilever_are_the_tip_load_and_its_moment():
    """A cantilever clamped at node 0 and loaded at node 1 by (F, M), in two orientations: node 1
    exerts (F, M) on the element, node 0 (-F, -M - (x1 - x0) x F) -- the free body's statics,
    whatever the section."""
    rng = np.random.default_rng(3)
    ends = [rng.normal(size=3) for _ in range(2)]
    models = []
    for end in ends:
        m = SpaceFrameModel()
        m.add_node(0.0, 0.0, 0.0)
        m.add_node(*end)
        m.fix(0)
        m.add_member(0, 1, SpaceSection(E=2e11, G=8e10, A=1e-3, Iy=2e-6, Iz=3e-6, J=4e-6), 3,
                     vecxz=np.cross(end, [0.3, -0.2, 1.0]))
        models.append(m)
    plan = plan_batch(models[0], loaded_nodes=[1])
    load = np.array([120.0, -80.0, 45.0, 7.0, -3.0, 11.0])
    loads = np.zeros((1, len(plan.retained), 6))
    loads[0, plan.node_position[1]] = load
    X = np.array([[[0.0, 0.0, 0.0], end] for end in ends])
    sol = solve_batch(plan, X, loads, forces=False)
    Q = segment_end_forces(plan, X, sol.u[:, 0])
    for k, end in enumerate(ends):
        expected = np.concatenate([-load[:3], -load[3:] - np.cross(end, load[:3]), load])
        assert np.abs(Q[k, 0] - expected).max() <= 1e-10 * np.abs(expected).max()


def test_segment_end_forces_equal_the_batch_element_map_forces():
    """For every unit case of the Gough-Stewart frame (10 elements per bar) the forces from the
    displacements alone equal solve_batch's B k B^T u per segment to 1e-13."""
    case = gough_case(10)
    machine = machine_of(case).machine
    config = solve_spatial_legs(machine, gough_poses(16), case.branch)
    template = SpatialFemTemplate.build(machine, config, case.fem)
    X = template.coordinates(config)
    sol = solve_batch(template.plan, X, template.loads, chunk=16)
    for c in range(N_UNIT):
        Q = segment_end_forces(template.plan, X, sol.u[:, c])
        assert relative(Q, sol.segment_end_forces[:, c]) <= 1e-13


@pytest.mark.parametrize("kind", ["UPS", "PUS", "RUS"])
def test_tying_the_bar_ends_changes_no_result_and_removes_three_dofs_per_bar(kind):
    """A random machine of each leg type at two poses: the frame with each bar's (rod's) end
    rotations tied to its start gives the compliance and every load case's displacements of
    the frame whose spherical joint leaves the bar's end free, to 1e-10 (rounding: measured up to
    1.1e-11, on the 6-RUS); its batch plan has
    three masters fewer per leg with a bar beam."""
    rng = np.random.default_rng({"UPS": 5, "PUS": 6, "RUS": 7}[kind])
    machine = random_machine(rng, kind)
    config = reachable_config(rng, machine, kind, BRANCH[kind], 2)
    options, W = FemOptions(3, "exact", 2), wrench(rng)
    for index in range(len(config.poses)):
        free, tied = (build_spatial_frame(machine, config, options, index, two_force_bars=t) for t in (False, True))
        u_free = free.model.solve(_loads(free, W)).u[:, free.nodes["P"]]
        u_tied = tied.model.solve(_loads(tied, W)).u[:, tied.nodes["P"]]
        assert relative(u_tied, u_free) <= 1e-10
    beams = sum(leg.bar is not None for leg in machine.legs)
    plans = [plan_batch(f.model, loaded_nodes=[f.nodes["P"]]) for f in (free, tied)]
    assert len(plans[0].masters) - len(plans[1].masters) == 3 * beams


def test_a_template_serves_other_poses_as_the_single_model_solver():
    """A template built at one random pose of a 6-UPS and analysed at four others (a second call,
    nothing planned again) equals analyze_spatial_fem there -- one SpaceFrameModel per pose --
    in C, K, the deflection, leg and drive forces, energies and reactions, to 1e-10."""
    rng = np.random.default_rng(11)
    machine = random_machine(rng, "UPS")
    options, W = FemOptions(4, "exact", 2), wrench(rng)
    template = SpatialFemTemplate.build(machine, reachable_config(rng, machine, "UPS", "", 1), options)
    config = reachable_config(rng, machine, "UPS", "")
    batch, single = template.analyze(config, W), analyze_spatial_fem(machine, config, W, options)
    for field in ("compliance", "stiffness", "displacement", "joint_forces", "energies", "reactions"):
        assert relative(getattr(batch, field), getattr(single, field)) <= 1e-10, field
    drives = np.isfinite(single.nut_forces)
    assert np.array_equal(np.isfinite(batch.nut_forces), drives)
    assert relative(batch.nut_forces[drives], single.nut_forces[drives]) <= 1e-10
    # the template's pose sets only its universal joints' second axes: the same numbers to rounding
    assert relative(analyze_spatial_fem_batch(machine, config, W, options).compliance, batch.compliance) <= 1e-12


def test_the_reduced_system_and_the_nodes_read_per_pose_do_not_grow_with_the_elements_per_bar():
    """The Gough-Stewart case at 1 (exact) and 10 (stepped) elements per bar: the same retained
    nodes and masters -- 5 per leg and P's 6 -- so the cost per pose is flat in the mesh; the
    coordinates of the retained nodes alone equal those of every node, picked."""
    sizes = set()
    for n_el, taper in ((1, "exact"), (10, "stepped")):
        case = gough_case(n_el)
        machine = machine_of(case).machine
        config = solve_spatial_legs(machine, gough_poses(3), case.branch)
        template = SpatialFemTemplate.build(machine, config, FemOptions(n_el, taper, case.fem.elements_per_member))
        sizes.add((len(template.plan.retained), len(template.plan.masters)))
        every = template.frame.coordinates(config)
        assert np.array_equal(template.coordinates(config), every[:, template.plan.retained])
    assert sizes == {(37, 6 * 5 + 6)}


def test_hexapod_rows_have_the_benchmark_keys_without_opensees():
    """A smoke test of the benchmark row at three poses (no timing asserted)."""
    row = hexapod_rows([3], [2], repeat=1, sample=0, ops=None)[0]
    assert row["poses"] == 3 and row["elements_per_bar"] == 2 and row["us_per_pose"] > 0 and row["setup_s"] > 0
    assert row["opensees_us_per_pose"] is None and row["ratio"] is None and row["max_rel_diff"] is None


def test_the_condensed_stiffness_at_p_inverts_the_unit_load_compliance():
    """The Gough-Stewart frame: K at P from the factorization's trailing block (plan_batch's
    condense) times the compliance of six unit-load solves of a plan without it is I to 1e-11."""
    case = gough_case(3)
    machine = machine_of(case).machine
    config = solve_spatial_legs(machine, gough_poses(8), case.branch)
    template = SpatialFemTemplate.build(machine, config, case.fem)
    P = template.frame.nodes["P"]
    X = template.coordinates(config)
    K = solve_batch(template.plan, X, template.loads[:1]).condensed
    plain = plan_batch(template.frame.model, loaded_nodes=[P])
    assert plain.factor.stop is None
    C = np.swapaxes(solve_batch(plain, X, template.loads).u[:, :, plain.node_position[P]], 1, 2)
    assert np.abs(K @ C - np.eye(6)).max() <= 1e-11

