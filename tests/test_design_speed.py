"""The design study's fast path (issue 26, speed) gives the rows of the unoptimized path.

Each optimization is checked against the path it replaced, run in the same test: the full FE
results and sweep (``lean=False``), numpy's LAPACK ``eigvalsh``, a freshly compiled batch plan,
the inverse kinematics solved again by :func:`analytic.compliance.analyze`, all eight bands of a
search step judged at once -- and, where one exists, an independent closed form (a disc's
largest inscribed circle).
"""
import copy

import numpy as np
import pytest

from compare.casefiles.case import load_case
from compare.models.machine import machine_of
from compare.studies import region_refiner
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.spec import parse_design

BASE = {"name": "small map", "robot": {"a": 0.5, "platform": {"h1": 0.1, "h2": 0.1, "h3": 0.1732},
                                       "offsets": {"d1": 0.15, "d2": 0.15, "d3": 0.1},
                                       "bars": {"length": 0.8, "count": 2, "E": 200.0e9,
                                                "area": {"start": 0.00356, "end": 0.001632}, "model": "tapered"},
                                       "drives": {"lead": 0.01, "gear_ratio": 2, "k_tor": 3.0e4}},
        "workspace": {"y": {"start": -0.7, "stop": 0.7, "points": 9}, "z": {"start": -0.5, "stop": 1.1, "points": 5},
                      "phi_deg": 0.0},
        "wrench": {"fy": 0.0, "fz": 500.0, "mx": 0.0},
        "spec": {"force": 500.0, "moment": 0.0, "max_deflection": 0.5e-6},
        "masses": {"platform": {"m": 20.0, "J": 0.15}, "carriages": 4.0, "bar_density": 7850.0}}
DESIGNS = np.array([[0.003, 0.8, 0.5], [0.006, 1.0, 0.6]])


def _evaluator(regular: bool = True) -> Evaluator:
    data = {"name": "speed", "study": "design", "base": copy.deepcopy(BASE),
            "parameters": {"bar_area": {"keys": ["robot.bars.area.start",
                                                 {"key": "robot.bars.area.end", "times": 0.45842696629213485}],
                                        "min": 0.0015, "max": 0.006},
                           "bar_length": {"key": "robot.bars.length", "min": 0.7, "max": 1.0},
                           "rail_distance": {"key": "robot.a", "min": 0.4, "max": 0.6}},
            "sampling": {"method": "latin", "samples": 2, "seed": 0}, "regular_workspace": regular}
    return Evaluator.of(parse_design(data, None))


def _unoptimized(monkeypatch) -> None:
    """The code as it was before the fast path: full sweep, LAPACK, fresh plans, two IKs per
    predicate call, every band of a search step in one call."""
    import analytic.indices
    import fem.batch
    from compare.models.paper import PaperMachine
    from compare.studies.design import evaluate
    from compare.studies.sweep import run_sweep

    monkeypatch.setattr(evaluate, "_sweep", lambda case, with_fem, lean=True: run_sweep(case, with_fem, False))
    monkeypatch.setattr(analytic.indices, "eigvalsh3", np.linalg.eigvalsh)
    monkeypatch.setattr(fem.batch, "compiled_kernels", lambda *args: (fem.batch.compile_kernel(*args), {}))
    monkeypatch.delattr(PaperMachine, "fused_conditions")
    monkeypatch.setattr(region_refiner, "band_groups", lambda ways: [list(range(ways))])


def _assert_rows_equal(fast: list[dict], slow: list[dict]) -> None:
    for a, b in zip(fast, slow, strict=True):
        assert a.keys() == b.keys()
        for key, x in a.items():
            y = b[key]
            if isinstance(x, str) or isinstance(y, str):
                assert x == y, key
            elif np.isnan(x):
                assert np.isnan(y), key
            else:
                assert x == pytest.approx(y, rel=1e-12, abs=1e-300), key


@pytest.mark.parametrize("regular", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_design_rows_equal_the_unoptimized_path(monkeypatch, regular):
    """Designs of a spec-limited study (two without the regular workspace, one with it: ~1.5 s,
    slow; its parts are checked fast below): every column of the fast path equals the
    unoptimized path's to 1e-12 (status and text exactly)."""
    designs = DESIGNS[:1] if regular else DESIGNS
    fast = _evaluator(regular).rows(np.arange(len(designs)), designs)
    assert all(row["status"] == "ok" for row in fast)
    assert not regular or fast[0]["circle_radius_m_analytic"] > 0
    _unoptimized(monkeypatch)
    _assert_rows_equal(fast, _evaluator(regular).rows(np.arange(len(designs)), designs))


def test_design_without_a_valid_pose_keeps_its_reason():
    """The lean sweep has no text per pose: a design whose every pose is out of reach still
    names the first pose's reason (from the full sweep), as before."""
    from compare.studies.sweep import run_sweep

    ev = _evaluator(regular=False)
    far = copy.deepcopy(BASE)
    far["workspace"]["y"] = {"start": 3.0, "stop": 4.0, "points": 3}  # beyond the bars' reach
    ev_far = Evaluator(far, None, ev.limits, ev.parameters, ev.models, False, ev.masses)
    values = np.array([0.003, 0.7, 0.6])
    row = ev_far.row(0, values)
    assert row["valid_poses"] == 0
    assert row["status"] == " ".join(f"no valid pose: {run_sweep(ev_far.case(values)).reasons[0]}".split())[:300]


def _paper_case():
    """The paper's machine (a ``robot:`` case: the first design) and reachable poses of it."""
    case = _evaluator(regular=False).case(DESIGNS[0])
    y, z = np.meshgrid(np.linspace(-0.3, 0.3, 7), np.linspace(0.1, 0.7, 5))
    poses = np.column_stack([y.ravel(), z.ravel(), np.full(y.size, 0.05)])
    machine = machine_of(case)
    config, _, _ = machine.conditions(poses, reasons=False)
    return machine, poses[config.reachable]


@pytest.mark.parametrize("path", ["cases/machines/3rpr_workspace.yaml", "cases/machines/five-bar_workspace.yaml",
                                  "cases/machines/3rrr_workspace.yaml"])
def test_lean_fem_batch_equals_the_full_results(path):
    """The lean FE path (a design study's) gives the displacement, compliance, stiffness and
    joint forces of the full one and leaves nut forces and energies out (None): described
    machines (RPR, PRR/RRR legs, a point platform) here, the paper's machine in
    test_design_rows_equal_the_unoptimized_path.  The compliance, stiffness and verdicts bit for
    bit (the same solve of the unit cases); the deflection and joint forces to rounding (1e-13 of
    each quantity's largest value): the lean path has them from the unit cases by linearity, the
    full one from a fourth load case, the wrench."""
    case = load_case(path)
    machine = machine_of(case)
    config, condition, _ = machine.conditions(case.study.poses, reasons=False)
    poses = case.study.poses[config.reachable & (condition <= case.max_condition)]  # all: the refined ones too
    analysis = machine.analyze(poses)
    full = machine.fem_batch(analysis.config, on_failure="mask")
    lean = machine.fem_batch(analysis.config, on_failure="mask", lean=True)
    for name in ("compliance", "stiffness", "stiffness_ratio", "status"):
        np.testing.assert_array_equal(getattr(lean, name), getattr(full, name), err_msg=name)
    for name in ("displacement", "joint_forces"):
        expected = getattr(full, name)
        np.testing.assert_allclose(getattr(lean, name), expected, rtol=0, atol=1e-13 * np.abs(expected).max(),
                                   err_msg=name)
    assert lean.energies is None and lean.nut_forces is None
    assert lean.take(np.ones(len(poses), dtype=bool)).energies is None


def test_forces_of_one_load_case_equal_that_case_of_all():
    """solve_batch(forces=(3,)): the element results of load case 3 alone equal case 3 of
    forces=True; a load case beyond those given is refused."""
    from fem.batch import solve_batch
    from fem.errors import ModelError

    from compare.models.paper_fem import FemBatchTemplate, batch_loads

    machine, poses = _paper_case()
    config = machine.analyze(poses).config
    case = machine.case
    template = FemBatchTemplate.build(case.params, config, case.fem)
    plan, P = template.plan, template.frame.nodes["P"]
    loads = batch_loads(int(plan.node_position[P]), len(plan.retained), np.tile(case.wrench, (len(poses), 1)))
    coords = template.coordinates(config)
    all_cases = solve_batch(plan, coords, loads)
    one = solve_batch(plan, coords, loads, forces=(3,))
    for c in range(len(plan.chains)):
        np.testing.assert_array_equal(one.chain_end_forces[c][:, 0], all_cases.chain_end_forces[c][:, 3])
    np.testing.assert_array_equal(one.nodal_reactions[:, 0], all_cases.nodal_reactions[:, 3])
    np.testing.assert_array_equal(one.spring_energy[:, 0], all_cases.spring_energy[:, 3])
    np.testing.assert_array_equal(one.u, all_cases.u)
    with pytest.raises(ModelError, match=r"forces: load case\(s\) \[4\] beyond the 4 given"):
        solve_batch(plan, coords, loads, forces=(4,))


def test_batch_loads_shared_by_the_models_where_the_wrench_is_one():
    """One wrench for every pose: one (4, n_r, 3) load set for all models; wrenches that differ:
    one per model -- the same numbers."""
    from compare.models.paper_fem import batch_loads

    same = batch_loads(1, 3, np.tile([1.0, 2.0, 3.0], (5, 1)))
    assert same.shape == (4, 3, 3)
    np.testing.assert_array_equal(same[:3, 1], np.eye(3))
    np.testing.assert_array_equal(same[3, 1], [1.0, 2.0, 3.0])
    W = np.arange(15.0).reshape(5, 3)
    each = batch_loads(1, 3, W)
    assert each.shape == (5, 4, 3, 3)
    np.testing.assert_array_equal(each[:, 3, 1], W)
    np.testing.assert_array_equal(each[2, :3, 1], np.eye(3))


def test_compiled_code_is_shared_by_one_topology_and_only_by_it():
    """Two designs of one topology (another bar area and length) share the generated code; a
    frame of another topology (compliant joints: springs at the revolutes) gets its own; the
    results with the shared code equal those of code compiled afresh."""
    import fem.batch
    from analytic.structure import Detail

    from compare.models.paper_fem import FemBatchTemplate

    ev = _evaluator(regular=False)
    designs = [ev.case(v) for v in DESIGNS]
    machine, poses = _paper_case()
    case = designs[0]
    config = machine_of(case).analyze(poses).config
    first = FemBatchTemplate.build(case.params, config, case.fem)
    second = FemBatchTemplate.build(designs[1].params, machine_of(designs[1]).analyze(poses).config, case.fem)
    assert designs[1].params.area != case.params.area
    assert second.plan.kernel is first.plan.kernel and second.plan.kernels is first.plan.kernels
    jointed = FemBatchTemplate.build(case.params, config, case.fem, Detail(joints=1.0e4))
    assert jointed.plan.kernel is not first.plan.kernel
    assert jointed.plan.kernel.source != first.plan.kernel.source
    shared = first.compliance(config)
    fem.batch._COMPILED.clear()
    fresh = FemBatchTemplate.build(case.params, config, case.fem)
    assert fresh.plan.kernel is not first.plan.kernel
    np.testing.assert_array_equal(fresh.compliance(config), shared)


def test_fused_conditions_equal_analyze_of_the_poses():
    """PaperMachine.fused_conditions: one IK and force analysis for the verdict and the model;
    the model at a subset equals analytic.analyze of those poses solved again (every field)."""
    machine, poses = _paper_case()
    config, condition, analyze = machine.fused_conditions(poses)
    index = np.flatnonzero(np.arange(len(poses)) % 3 != 1)
    fused, again = analyze(index), machine.analyze(poses[index])
    np.testing.assert_array_equal(condition, machine.conditions(poses, reasons=False)[1])
    for name in ("compliance", "stiffness", "displacement", "joint_forces", "energies", "condition"):
        np.testing.assert_array_equal(getattr(fused, name), getattr(again, name), err_msg=name)


def test_force_analysis_take_renumbers_the_extended_poses():
    """ForceAnalysis.take keeps the extended-precision poses of the subset, renumbered to it."""
    from analytic.kinematics import inverse_kinematics
    from analytic.statics import ForceAnalysis

    A = np.arange(5 * 9.0).reshape(5, 3, 3)
    machine, poses = _paper_case()
    config_x = inverse_kinematics(machine.case.params, poses[:3].astype(np.longdouble), "++", strict=False)
    statics = ForceAnalysis(A, A + 1, np.arange(5.0), (np.array([0, 2, 4]), config_x, A[:3], A[:3] + 1))
    sub = statics.take(np.array([1, 2, 4]))
    near, cx, A_x, _ = sub.extended
    np.testing.assert_array_equal(near, [1, 2])
    np.testing.assert_array_equal(A_x, A[1:3])
    assert len(cx.poses) == 2
    assert statics.take(np.array([1, 3])).extended is None


def test_narrow_in_groups_finds_the_size_of_all_bands_at_once(monkeypatch):
    """The valid set a disc of radius 0.37 m about (0.1, 0.2): the largest circle about
    (0.05, 0.15) is 0.37 - |(0.05, 0.05)| (closed form) to the tolerance, and the grouped search
    finds the very size of the all-at-once search with fewer samples."""
    def predicate(points):
        return np.hypot(points[:, 0] - 0.1, points[:, 1] - 0.2) <= 0.37

    bounds = (np.array([-1.0, -1.0]), np.array([1.0, 1.0]))
    centre = np.array([0.05, 0.15])

    def size(groups):
        monkeypatch.setattr(region_refiner, "band_groups", groups)
        refiner = region_refiner.Refiner("circle", predicate, bounds, 0.01, 1e-4)
        return refiner.size_at(centre, 0.1), refiner.evaluations

    grouped, n_grouped = size(region_refiner.band_groups)
    at_once, n_at_once = size(lambda ways: [list(range(ways))])
    assert grouped == at_once
    assert n_grouped < n_at_once
    assert abs(grouped - (0.37 - np.hypot(0.05, 0.05))) < 0.01  # the sampling's resolution


def test_shared_code_keeps_a_condensing_factor_apart_from_a_plain_one():
    """The compliance path (no condensation) and the study's path (P condensed) of one topology
    share the generated code but not the factorization: the stiffness after the compliance has
    run equals the stiffness computed first (K = C^-1, both)."""
    import fem.batch

    from compare.models.paper_fem import FemBatchTemplate, analyze_fem_batch

    machine, poses = _paper_case()
    case = machine.case
    config = machine.analyze(poses).config
    fem.batch._COMPILED.clear()
    first = analyze_fem_batch(case.params, config, case.wrench, case.fem).stiffness
    fem.batch._COMPILED.clear()
    compliance = FemBatchTemplate.build(case.params, config, case.fem).compliance(config)
    after = analyze_fem_batch(case.params, config, case.wrench, case.fem).stiffness
    np.testing.assert_array_equal(after, first)
    np.testing.assert_allclose(after @ compliance, np.broadcast_to(np.eye(3), after.shape), atol=1e-9)
