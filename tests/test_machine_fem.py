"""The FE model generated from a machine description against the generic closed-form model of
the same description (issue "Any planar parallel machine").

The two are independent codes -- a frame of exact tapered beams, rigid links, revolutes,
rollers and springs solved by :mod:`fem`, against the Castigliano sum over compliant parts of
:mod:`analytic.planar` -- that make the same assumptions (rigid platform and offsets, ideal
joints, bars pinned at both ends, a crank clamped in its drive), so they must agree to rounding:
1e-9 relative is asked, for random machines of every leg type (random geometry, sections,
drives, poses and branches) and meshes of 1 to 9 elements per bar.

A second check needs no analytic model at all: the 2PRR-PPR written as a description, with
its platform, offsets and joints relaxed, against the paper-specific detailed FE model of
compare.models.paper_fem (built by other code from the robot's parameters).
"""
from __future__ import annotations

import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.planar import analyze_machine, solve_legs
from analytic.planar.paper import machine_from_robot
from analytic.structure import DEFAULT_JOINT_STIFFNESS, DEFAULT_SECTIONS, Detail
from compare.casefiles.case import FemOptions
from compare.models.described_fem import analyze_machine_fem, analyze_machine_fem_batch
from planar_machines import random_machine, random_poses

TYPES = [("RPR",) * 3, ("PRR",) * 3, ("RRR",) * 3, ("PPR", "PRR", "RRR"), ("RPR", "PPR", "PRR"),
         ("RRR", "RPR", "PPR")]


def relative(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| over max |b|, per pose, the largest over poses."""
    a, b = np.asarray(a), np.asarray(b)
    axes = tuple(range(1, a.ndim))
    return float(np.max(np.max(np.abs(a - b), axis=axes) / np.max(np.abs(b), axis=axes)))


def _branches(machine, assembled: str, rng) -> list[str]:
    """The assembled branch and one other (each leg with two modes flips with probability 1/2)."""
    other = "".join(c if rng.random() < 0.5 else ("-" if c == "+" else "+") for c in assembled)
    return [assembled] + ([other] if other != assembled else [])


@pytest.mark.parametrize("types", TYPES, ids=["-".join(t) for t in TYPES])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fem_equals_the_generic_analytic_model(types, seed):
    rng = np.random.default_rng(100 * seed + len(set(types)))
    machine, assembled = random_machine(types, rng)
    for branch in _branches(machine, assembled, rng):
        poses = random_poses(machine, branch, 5, rng)
        W = rng.uniform(-500, 500, 3)
        ref = analyze_machine(machine, poses, W, branch)
        n = int(rng.integers(1, 10))
        options = FemOptions(elements_per_bar=n, taper="exact", elements_per_member=int(rng.integers(1, 6)))
        batch = analyze_machine_fem_batch(machine, ref.config, W, options)
        single = analyze_machine_fem(machine, ref.config.take(slice(0, 2)), W, options)
        # the batched path (the numbers every report prints) re-solves stiff-ratio models in long
        # double: 1e-9.  The single-model path (VTK files, figures) solves in double and loses
        # about log10(stiffness ratio) digits (fem.Solution.condition): 1e-9 plus that.
        eps = np.finfo(float).eps
        for fem, k, tol in ((batch, slice(None), 1e-9),
                            (single, slice(0, 2), 1e-9 + 50 * eps * float(np.max(single.stiffness_ratio)))):
            assert relative(fem.compliance, ref.compliance[k]) < tol
            assert relative(fem.stiffness, ref.stiffness[k]) < tol
            assert relative(fem.displacement[:, :, None], ref.displacement[k][:, :, None]) < tol
            assert relative(fem.joint_forces, ref.joint_forces[k]) < tol
            assert relative(fem.energies, ref.energies[k]) < tol
        assert fem.components == ref.components


def test_rigid_crank_and_rigid_drive():
    """An RRR leg whose crank does not bend (a rigid link) and a PRR leg without a drive (its
    slider fixed): the compliances left are the bars and the other drives."""
    rng = np.random.default_rng(7)
    machine, branch = random_machine(("RRR", "PRR", "RRR"), rng, cranks=False)
    legs = list(machine.legs)
    from dataclasses import replace

    legs[1] = replace(legs[1], drive=None)
    machine = replace(machine, legs=tuple(legs)).check()
    poses = random_poses(machine, branch, 4, rng)
    ref = analyze_machine(machine, poses, [100.0, -50.0, 5.0], branch)
    assert "drive_2" not in ref.components and not any(c.startswith("crank") for c in ref.components)
    fem = analyze_machine_fem_batch(machine, ref.config, [100.0, -50.0, 5.0], FemOptions(3, "exact", 2))
    assert relative(fem.compliance, ref.compliance) < 1e-9


def test_tapered_bars_and_squared_inertia():
    """Bars with linear area laws and I = A^2/12 (no inertia given), two parallel bars: the exact
    tapered element and the closed-form integral int dx / (E A(x)) agree on one element."""
    rng = np.random.default_rng(11)
    machine, branch = random_machine(("PRR", "PRR", "PPR"), rng)
    from dataclasses import replace

    legs = [replace(leg, bar=replace(leg.bar, area=LinearLaw(4e-4, 1.5e-4), inertia=None, count=2))
            if leg.bar is not None else leg for leg in machine.legs]
    machine = replace(machine, legs=tuple(legs)).check()
    poses = random_poses(machine, branch, 3, rng)
    ref = analyze_machine(machine, poses, [0.0, 300.0, 0.0], branch)
    fem = analyze_machine_fem_batch(machine, ref.config, [0.0, 300.0, 0.0], FemOptions(1, "exact", 1))
    assert relative(fem.compliance, ref.compliance) < 1e-9


@pytest.mark.parametrize("relaxed", [("platform",), ("offsets",), ("joints",), ("platform", "offsets", "joints")])
def test_relaxed_2prr_ppr_description_equals_the_robots_detailed_fe(relaxed):
    """The assumption study on a described machine: the 2PRR-PPR as a description with a
    flexible platform, bending offsets and compliant joints, built by compare.models.described_fem,
    against compare.models.paper_fem's detailed frame of the same machine (other code)."""
    from analytic.geometry import RobotParameters
    from analytic.kinematics import inverse_kinematics
    from compare.models.paper_fem import analyze_fem_batch

    params = RobotParameters()
    machine = machine_from_robot(params)
    detail = Detail(platform=DEFAULT_SECTIONS["platform"], offsets=DEFAULT_SECTIONS["offsets"],
                    joints=DEFAULT_JOINT_STIFFNESS).only(relaxed)
    poses = np.array([[0.15, 0.30, np.radians(20.0)], [-0.1, 0.2, np.radians(-10.0)]])
    W = [500.0, 500.0, 20.0]
    options = FemOptions(4, "exact", 3)
    robot = analyze_fem_batch(params, inverse_kinematics(params, poses, "+-"), W, options, detail=detail)
    described = analyze_machine_fem_batch(machine, solve_legs(machine, poses, "+-"), W, options, detail=detail)
    assert relative(described.compliance, robot.compliance) < 1e-10
    assert relative(described.displacement[:, :, None], robot.displacement[:, :, None]) < 1e-10
    # and the relaxed model really is another model
    baseline = analyze_machine_fem_batch(machine, solve_legs(machine, poses, "+-"), W, options)
    assert relative(described.compliance, baseline.compliance) > 1e-4
