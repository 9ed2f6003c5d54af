"""The FE's co-rotational deflection of a spatial machine's frame in ``--loaded`` (issue 25):
the 6-UPS Gough-Stewart platform of cases/machines/6ups-gough.yaml, whose frame (universal
joints at the base, drive beams turning with them, spherical joints, the platform's rigid links)
the space co-rotational solve models exactly.

Sources: at 1e-6 of the case's wrench the deflection is the linear one (the nonlinear terms go
as the load squared); at 1000 times it, the exact equilibrium differs from the second-order
state (a real nonlinear effect) and the ground's reactions balance the wrench in the deformed
configuration (statics of the whole machine: forces, and moments about the origin with each
node at its displaced position)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compare.casefiles.case import load_case

GOUGH = Path(__file__).resolve().parents[1] / "cases/machines/6ups-gough.yaml"


def _gough():
    from analytic.spatial.model import analyze_spatial_machine

    case = load_case(GOUGH)
    an = analyze_spatial_machine(case.machine, case.study.poses[:1], case.wrench, case.branch)
    return case, an.config.take(slice(0, 1))


@pytest.mark.slow
def test_tiny_wrench_gives_the_linear_deflection():
    """1e-6 of the wrench: P's co-rotational deflection is the linear FE one to 1e-9 of it."""
    from compare.models.loaded_fem import loaded_spatial_fem_stiffness, nonlinear_fem_deflection

    case, config = _gough()
    W = 1e-6 * np.asarray(case.wrench)
    nl = nonlinear_fem_deflection(case.machine, config, W, case.fem, steps=1)
    linear = loaded_spatial_fem_stiffness(case.machine, config, W, case.fem, second_order=False)["displacement"][0]
    assert nl["status"] == ["converged"]
    assert np.abs(nl["displacement"][0] - linear).max() < 1e-9 * np.abs(linear).max()


@pytest.mark.slow
def test_large_wrench_is_nonlinear_and_the_machine_is_in_equilibrium():
    """1000 times the wrench: the co-rotational deflection differs from the second-order one by
    more than 1e-3 of it, and the supports' reactions (the residual pulled back through the
    constraint equations at the state, the forces the supports exert on the machine) balance the
    wrench at P: the forces and the moments about the origin to 1e-12 (measured 1.1e-16 and
    3.2e-15; the moments were off by 7.8e-8 while the spherical joints on the platform's
    rigid-link slaves opened by 5e-8 to 8e-8 m, the slaves placed exactly and the joints' other
    nodes moved by the linearized increments)."""
    from compare.models.loaded_fem import loaded_spatial_fem_stiffness
    from compare.models.spatial_frame import build_spatial_frame
    from fem.space.nonlinear import SpaceInternal, SpaceNewton
    from fem.space.nonlinear_joints import pulled_back

    case, config = _gough()
    W = 1000.0 * np.asarray(case.wrench)
    frame = build_spatial_frame(case.machine, config, case.fem, 0)
    model, P = frame.model, frame.nodes["P"]
    model.add_load(int(P), *W)
    sol = model.solve_nonlinear(steps=10, tol=1e-13)
    second = loaded_spatial_fem_stiffness(case.machine, config, W, case.fem, second_order=True)["displacement"][0]
    assert np.abs(sol.u[P] - second).max() > 1e-3 * np.abs(second).max()
    newton = SpaceNewton(model, model.load_matrix()[:, 0], SpaceInternal(model), 1e-10, 20)
    u, A = sol.u[:, :3], sol.rotations - np.eye(3)
    r = sol.internal - sol.loads
    rho = pulled_back(model.n_dof, newton.linearized(u, A, 0.0), r).reshape(-1, 6)
    supports = sorted({c.nodes[0] for c in model.constraints if c.kind == "support"})
    x = np.asarray(model.nodes, dtype=float) + u
    force = rho[supports, :3].sum(axis=0)
    moment = (np.cross(x[supports], rho[supports, :3]) + rho[supports, 3:]).sum(axis=0)
    applied_moment = np.cross(x[P], W[:3]) + W[3:]
    assert np.abs(force + W[:3]).max() < 1e-12 * np.abs(W[:3]).max()       # sum R + F = 0
    assert np.abs(moment + applied_moment).max() < 1e-12 * np.abs(applied_moment).max()
    for c in model.constraints:   # every joint closed: the spherical ones on the platform's links too
        if c.kind in ("spherical", "universal"):
            assert np.abs(x[c.nodes[1]] - x[c.nodes[0]]).max() < 1e-15


def _pus_with_a_rigid_offset():
    """(machine, analytic analysis at one pose, wrench): a random PUS machine (tests/test_spatial_fem,
    seed 31), whose slider carries a rigid offset -- a frame the space co-rotational solve refuses."""
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from test_spatial_fem import random_machine, reachable_config, wrench

    from analytic.spatial import analyze_spatial_machine

    rng = np.random.default_rng(31)
    machine = random_machine(rng, "PUS")
    config = reachable_config(rng, machine, "PUS", machine.branches[0], 1)
    W = wrench(rng)
    return machine, analyze_spatial_machine(machine, config.poses, W, machine.branches[0]), W


def test_a_frame_the_space_solve_does_not_model_is_unsupported_by_name():
    """A PUS slider with a rigid offset (a rigid link on the slider's rigid link, which the space
    co-rotational solve refuses): status "unsupported" with fem's reason, no deflection (the
    report keeps the second-order one)."""
    from compare.casefiles.case import FemOptions
    from compare.models.loaded_fem import nonlinear_fem_deflection

    machine, an, W = _pus_with_a_rigid_offset()
    nl = nonlinear_fem_deflection(machine, an.config, W, FemOptions(2, "exact", 1))
    assert nl["status"] == ["unsupported"] and "chains of rigid links" in nl["message"][0]
    assert np.all(np.isnan(nl["displacement"]))


def test_an_unsupported_point_keeps_the_second_order_deflection_for_the_verdict():
    """Per point of a sweep: a converged co-rotational change is the verdict's, a solve stopped
    short of the load fails it (infinite), a mechanism ("refused") leaves it out (NaN), and an
    "unsupported" spatial frame (the PUS slider with a rigid offset of the test above, fem's
    refusal) keeps that point's second-order change (hand-set changes: the rule of
    docs/loaded.md)."""
    from compare.casefiles.case import FemOptions
    from compare.studies.loaded_sweep import SweepLoaded, fem_nonlinear

    machine, an, W = _pus_with_a_rigid_offset()
    nl = fem_nonlinear(machine, an.config, W, FemOptions(2, "exact", 1), np.ones((1, 6)))
    assert nl["nonlinear_status"] == ["unsupported"] and np.isnan(nl["nonlinear_change"][0])
    assert "second-order" in nl["nonlinear_notes"][0]
    status = ["converged", "limit point", "refused", nl["nonlinear_status"][0]]
    state = SweepLoaded(factor=1.0, linear={}, loaded={}, change={}, forces={}, deflection={},
                        deflection_change=np.array([0.5, 0.5, 0.5, 0.02]), fem_vs_analytic=np.zeros(4), notes={},
                        nonlinear_change=np.array([0.03, np.nan, np.nan, nl["nonlinear_change"][0]]),
                        nonlinear_status=status)
    got = state.verdict_deflection_change
    assert got[0] == 0.03 and got[1] == np.inf and np.isnan(got[2]) and got[3] == 0.02
