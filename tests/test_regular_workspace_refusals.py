"""The largest regular workspace holds no pose the tool refuses (issue 20): a parallel
singularity passing between the samples, the isolated refused points of RPR and RRR legs, the
spec's margins (``min_serial_margin_deg``, ``max_condition``) and which limit bounds the region.

Every check is independent of the refinement: ``n`` points drawn uniformly in the reported
circle or square, judged by the tool's own pose refusal (out of reach, cond(A) above
``analysis.max_condition``, :func:`compare.models.machine.conditions`) and by the sign of det(A) -- a
region holding both signs holds the singular curve between them, where cond(A) is infinite
(intermediate values), however few samples land on it."""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml

from compare.models.machine import machine_of
from compare.casefiles import yaml12
from compare.casefiles.case import load_case, parse_case
from compare.casefiles.errors import CaseError
from compare.studies.indices import regular_workspace
from compare.studies.regular_workspace import Hole, Verdict, largest_regions
from compare.studies.sweep import run_sweep
from conftest import CASES

N_DENSE = 100_000


def _read(text: str) -> dict:
    return yaml12.load(text).data


def inside(region: dict, key: str, n: int = N_DENSE, seed: int = 0) -> np.ndarray:
    """(n, 2) points uniform in the reported circle (``radius``) or square (``side``)."""
    rng = np.random.default_rng(seed)
    c = np.asarray(region["centre"])
    if key == "radius":
        t, rho = rng.uniform(0, 2 * np.pi, n), region["radius"] * np.sqrt(rng.uniform(0, 1, n))
        return c + np.column_stack([rho * np.cos(t), rho * np.sin(t)])
    return c + rng.uniform(-0.5, 0.5, (n, 2)) * region["side"]


def tool_verdict(case, points: np.ndarray, phi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(refused (n,), sign of det(A) (n,), cond(A) (n,)) as the tool judges a pose."""
    poses = np.column_stack([points, np.full(len(points), phi)])
    config, condition, _ = machine_of(case).conditions(poses, reasons=False)
    refused = ~(config.reachable & (condition <= case.max_condition))
    sign = np.zeros(len(points))
    ok = config.reachable
    sign[ok] = np.sign(np.linalg.det(np.asarray(machine_of(case).force_matrix(config.take(ok)), dtype=float)))
    return refused, sign, condition


def assert_no_refused_pose(case, rw: dict) -> None:
    for shape, key in (("circle", "radius"), ("square", "side")):
        region = rw[shape]
        assert region[key] > 0
        refused, sign, _ = tool_verdict(case, inside(region, key), rw["phi"])
        assert not refused.any(), f"{shape}: {refused.sum()} refused poses inside"
        assert len(np.unique(sign)) == 1, f"{shape}: both signs of det(A) inside: a parallel singularity"


def singular_robot_map() -> dict:
    """cases/workspace_singular.yaml (phi = 75 deg; det(A) changes sign at y ~ -0.28 m, for
    every z) on a 31 x 21 grid: the singular line passes between grid points; before the fix the
    circle about (-0.01, 0.3) of r = 0.3 m crossed it (3 refused poses in 1e5)."""
    data = _read((CASES / "workspace_singular.yaml").read_text())
    data["workspace"]["y"]["points"], data["workspace"]["z"]["points"] = 31, 21
    return data


def test_regular_workspace_of_the_paper_machine_at_phi_75_holds_no_refused_pose():
    case = parse_case(singular_robot_map())
    rw = regular_workspace(run_sweep(case, with_fem=False, progress=False))
    assert_no_refused_pose(case, rw)


def test_regular_workspace_of_a_3rpr_across_its_singular_curve_holds_no_refused_pose():
    """cases/machines/3rpr_workspace.yaml at phi = 40 deg, no spec (the default), 17 x 17 grid:
    a singular curve crosses the map corner between the grid points (before the fix the square
    covered the whole map, cond(A) up to 5.5e5 in 1e5 samples and both signs of det(A))."""
    data = _read((CASES / "machines" / "3rpr_workspace.yaml").read_text())
    data.pop("spec")
    data["workspace"]["phi_deg"] = 40.0
    data["workspace"]["y"]["points"] = data["workspace"]["z"]["points"] = 17
    case = parse_case(data)
    rw = regular_workspace(run_sweep(case, with_fem=False, progress=False))
    assert_no_refused_pose(case, rw)
    assert rw["square"]["bounded_by"] == "parallel singularity"


def _line_predicate(normal: np.ndarray, offset: float, width: float):
    """Valid except the strip |n.x - offset| < width (a parallel singularity, reason 1); the side
    is the sign of n.x - offset."""
    def predicate(points: np.ndarray) -> Verdict:
        d = points @ normal - offset
        return Verdict(np.where(np.abs(d) < width, 1, 0), np.sign(d).astype(int))
    return predicate


@pytest.mark.parametrize("seed", range(4))
def test_a_singular_line_at_an_irrational_offset_between_grid_points_bounds_the_regions(seed):
    """Random maps with a singular line n.x = c (c irrational: sqrt(2) / 4 + a random shift) and a
    refused strip 1e-9 wide that no grid point or sample lands on: 1e5 points in each region all
    lie on one side and outside the strip.  For a line parallel to the z axis (seed 0) the
    answer is known in closed form: the larger part y > c of the unit square (width 1 - c) holds
    a square of side min(1 - c, 1) and a circle of radius (1 - c) / 2."""
    rng = np.random.default_rng(seed)
    angle = 0.0 if seed == 0 else rng.uniform(0, np.pi)
    normal = np.array([math.cos(angle), math.sin(angle)])
    offset = math.sqrt(2) / 4 + (0.0 if seed == 0 else rng.uniform(-0.2, 0.2))
    n = int(rng.integers(15, 30))
    y = z = np.linspace(0.0, 1.0, n)
    Y, Z = np.meshgrid(y, z, indexing="ij")
    predicate = _line_predicate(normal, offset, 1e-9)
    grid = predicate(np.column_stack([Y.ravel(), Z.ravel()]))
    out = largest_regions(y, z, grid.reason.reshape(Y.shape) == 0, predicate, side=grid.side.reshape(Y.shape),
                          names=("parallel singularity",))
    for shape, key in (("circle", "radius"), ("square", "side")):
        region = out[shape]
        points = inside({"centre": region.centre, key: region.size}, key)
        d = points @ normal - offset
        assert region.size > 0.1
        assert np.all(np.abs(d) >= 1e-9) and len(np.unique(np.sign(d))) == 1, shape
    if seed == 0:
        tol = out["resolution"]["size_tolerance"]
        assert out["circle"].size == pytest.approx((1 - offset) / 2, abs=2 * tol)
        assert out["square"].size == pytest.approx(1 - offset, abs=4 * tol)


def test_a_refused_point_between_the_samples_is_never_inside():
    """A hole of radius 0 (an RPR leg on its base) at an irrational point of an otherwise valid
    map: the regions keep it outside (exact: its distance to the circle's centre is at least
    the radius; it is not strictly inside the square)."""
    y = z = np.linspace(0.0, 1.0, 21)
    everywhere = lambda p: np.ones(len(p), dtype=bool)
    point = (1 / math.pi + 0.2, math.sqrt(2) / 3)
    out = largest_regions(y, z, np.ones((21, 21), dtype=bool), everywhere, holes=(Hole(point, 0.0, "serial singularity"),))
    circle, square = out["circle"], out["square"]
    assert math.dist(circle.centre, point) >= circle.size
    assert np.max(np.abs(np.subtract(point, square.centre))) >= square.size / 2
    assert circle.size > 0.2 and circle.bounded_by in ("serial singularity", "map edge")


def test_the_rpr_and_rrr_holes_are_where_the_inverse_kinematics_refuses():
    """Machine.serial_holes: at the hole's centre an RPR leg's length is zero and an RRR leg's
    base-to-platform distance is |l1 - l2| (both refused by solve_legs: shortfall 0)."""
    from analytic.planar import solve_legs

    for name in ("3rpr.yaml", "3rrr.yaml"):
        case = load_case(CASES / "machines" / name)
        phi = 0.3
        holes = machine_of(case).serial_holes(phi)
        assert len(holes) == 3
        for k, (centre, radius) in enumerate(holes):
            leg = case.machine.legs[k]
            A = np.asarray(leg.base) + np.array([radius, 0.0])  # a point on the hole's edge, as the platform point
            c, s = math.cos(phi), math.sin(phi)
            ry, rz = case.machine.platform[leg.platform_point]
            P = A - np.array([c * ry - s * rz, s * ry + c * rz])
            on_edge = np.asarray(centre) + np.array([radius, 0.0])
            assert P == pytest.approx(on_edge, abs=1e-12)
            config = solve_legs(case.machine, np.array([[*P, phi]]), case.branch, strict=False)
            assert config.shortfall[0, k] == pytest.approx(0.0, abs=1e-12)


def _margins_map(spec: dict) -> dict:
    """cases/indices.yaml (Example 1's machine, phi = 0) on a 25 x 25 grid, spec limits replaced."""
    data = _read((CASES / "indices.yaml").read_text())
    data["workspace"]["y"]["points"] = data["workspace"]["z"]["points"] = 25
    data["spec"] = spec
    return data


def test_min_serial_margin_keeps_every_bar_that_far_from_fully_stretched():
    """spec.min_serial_margin_deg = 40: at 1e5 points of each region, both bars are at least 40
    deg from the rail's normal (the angle from the configuration's points, arccos(|y_A - y_R1|
    / b1)); without the margin the regions reach closer, and the margin bounds them."""
    case = parse_case(_margins_map({"min_serial_margin_deg": 40.0}))
    plain = parse_case(_margins_map({"force": 500.0}))
    rw = regular_workspace(run_sweep(case, with_fem=False, progress=False))
    free = regular_workspace(run_sweep(plain, with_fem=False, progress=False))
    for shape, key in (("circle", "radius"), ("square", "side")):
        points = inside(rw[shape], key)
        from analytic.kinematics import inverse_kinematics

        config = inverse_kinematics(case.params, np.column_stack([points, np.zeros(len(points))]), case.branch)
        for corner, joint, b in (("A", "R1", case.params.b1), ("B", "R2", case.params.b2)):
            bar = config.points[corner] - config.points[joint]
            angle = np.degrees(np.arccos(np.abs(bar[:, 0]) / b))
            assert angle.min() >= 40.0 - 1e-9
        assert rw[shape]["bounded_by"] == "serial singularity"
        assert rw[shape][key] < free[shape][key]


def test_max_condition_margin_bounds_the_regions():
    """spec.max_condition = 1.8: cond(A) <= 1.8 at 1e5 points of each region, and the regions are
    bounded by "condition"."""
    case = parse_case(_margins_map({"max_condition": 1.8}))
    rw = regular_workspace(run_sweep(case, with_fem=False, progress=False))
    for shape, key in (("circle", "radius"), ("square", "side")):
        _, _, condition = tool_verdict(case, inside(rw[shape], key), 0.0)
        assert np.nanmax(condition) <= 1.8
        assert rw[shape]["bounded_by"] == "condition"


@pytest.mark.parametrize("spec, message", [
    ({"min_serial_margin_deg": 0.0}, "spec.min_serial_margin_deg: must be > 0"),
    ({"min_serial_margin_deg": 90.0}, "spec.min_serial_margin_deg: 90 deg leaves no pose"),
    ({"min_serial_margin_deg": float("nan")}, "spec.min_serial_margin_deg: must be a finite number"),
    ({"max_condition": 0.5}, "spec.max_condition: 0.5 leaves no pose"),
    ({"max_condition": float("inf")}, "spec.max_condition: must be a finite number"),
    ({"max_condition": 1e7}, "spec.max_condition: 1e+07 is beyond analysis.max_condition"),
    ({"max_condition": "big"}, "spec.max_condition: must be a number"),
])
def test_bad_margins_are_refused_with_their_key_path(spec, message):
    with pytest.raises(CaseError, match=message.replace("(", r"\(").replace("+", r"\+")):
        parse_case(_margins_map(spec))


def test_bounded_by_reaches_the_json_text_and_markdown_reports():
    """The JSON regular_workspace gains bounded_by (no key renamed); the text and Markdown
    tables name it (a 9 x 9 map with the condition margin, analytic sweep)."""
    import json

    from compare.studies import workspace

    data = _margins_map({"max_condition": 1.8})
    data["workspace"]["y"]["points"] = data["workspace"]["z"]["points"] = 9
    summary = workspace.summary(run_sweep(parse_case(data), with_fem=False, progress=False))
    rw = json.loads(json.dumps(summary))["regular_workspace"]
    assert {"centre", "radius", "grid_estimate", "bounded_by"} <= set(rw["circle"])
    assert {"centre", "side", "grid_estimate", "bounded_by"} <= set(rw["square"])
    assert rw["circle"]["bounded_by"] == "condition"
    for text in (workspace.render_text(summary), workspace.render_markdown(summary)):
        row = next(line for line in text.splitlines() if "circle (radius)" in line)
        assert "condition" in row
        assert "bounded by" in text
