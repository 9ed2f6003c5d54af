"""Per-point stiffness indices and the regular workspace of a lower-mobility machine's maps
(issue 24): the indices at the Orthoglide's isotropic point against its closed form C =
diag(c_t I, c_r I) (tests/test_lower_reference_spec.py: Pashkevich, Chablat, Wenger, Mech. Mach.
Theory 44 (2009) 966-982), the notes where a slice has no regular workspace, and the largest
circle and square of a slice where the spec holds against a brute-force scan of the same slice
(every point inside valid; no circle or square centred on a scan point larger)."""
from __future__ import annotations

import csv
import dataclasses
import io
import math

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.models.lower import LowerMobilityModel
from compare.studies.lower_sweep import points_csv, run_lower_sweep, summary
from conftest import CASES
from test_lower_reference_spec import C_T, WRENCH

F = float(np.linalg.norm(WRENCH[:3]))


def orthoglide_map(workspace: dict, **extra) -> dict:
    data = yaml12.load((CASES / "machines" / "orthoglide.yaml").read_text()).data
    data.pop("pose")
    data.pop("masses")
    data["workspace"] = {"y": 0.0, "branch": "---", **workspace}
    data["fem"] = {"elements_per_bar": 1}
    return {**data, **extra}


@pytest.fixture(scope="module")
def small():
    """A 2 x 2 Orthoglide slice over x, z in {0, 0.02} m (point 0: the isotropic P = 0)."""
    sweep = run_lower_sweep(parse_case(orthoglide_map({"x": {"start": 0.0, "stop": 0.02, "points": 2},
                                                       "z": {"start": 0.0, "stop": 0.02, "points": 2}})))
    return sweep, summary(sweep)


def test_each_points_indices_are_columns_and_the_isotropic_point_meets_the_closed_form(small):
    """Point 0 (P = 0): k_trans_min = k_trans_max = 1 / c_t and worst_deflection = F c_t in both
    models' columns (``<index>_<unit>_<model>``, the spatial maps' names); the global minimum of
    the worst deflection is there, ``at`` the full pose x .. rz."""
    sweep, s = small
    rows = list(csv.DictReader(io.StringIO(points_csv(sweep))))
    for model in ("analytic", "fem"):
        assert float(rows[0][f"k_trans_min_N_per_m_{model}"]) == pytest.approx(1 / C_T, rel=1e-9)
        assert float(rows[0][f"k_trans_max_N_per_m_{model}"]) == pytest.approx(1 / C_T, rel=1e-9)
        assert float(rows[0][f"worst_deflection_m_{model}"]) == pytest.approx(F * C_T, rel=1e-8)
    entry = s["indices"]["min_worst_deflection"]
    assert entry["analytic"] == pytest.approx(F * C_T, rel=1e-8) and entry["at"] == [0.0] * 6
    assert s["indices"]["fraction_within_spec"]["analytic"] == 1.0 and s["spec"]["force"] == pytest.approx(F)
    assert s["regular_workspace"] is None and "give spec:" in s["regular_workspace_note"]


def test_a_slice_over_tilts_has_no_regular_workspace_and_says_why():
    """A 3-PRS slice over rx, ry: a circle over rotations would mix m and rad."""
    data = yaml12.load((CASES / "machines" / "3prs.yaml").read_text()).data
    data.pop("pose")
    data.pop("masses")
    data["workspace"] = {"z": -0.45, "rx_deg": {"start": -2.0, "stop": 2.0, "points": 2},
                         "ry_deg": {"start": -2.0, "stop": 2.0, "points": 2}}
    data["spec"] = {"max_deflection": 1e-3}
    sweep = run_lower_sweep(parse_case(data))
    sweep = dataclasses.replace(sweep, fem=None)
    s = summary(sweep)
    assert s["regular_workspace"] is None
    assert s["regular_workspace_note"].startswith("no regular workspace: the slice is over rx and ry")


LIMIT = 20e-6
"""m: the spec's max_deflection, between the slice's smallest (11 um at P = 0) and largest worst deflection."""


def brute_force(case, values, step: float = 0.005):
    """The scan: (points (m, 2) over x, z, valid (m,)) -- reached, and the certified worst-case
    deflection under the spec within ``LIMIT`` (analytic.spatial.worst_case through the pose's
    own C), each point on its own."""
    from compare.studies.lower_spec import of_case

    x = np.arange(values[0][0], values[0][-1] + step / 2, step)
    z = np.arange(values[1][0], values[1][-1] + step / 2, step)
    points = np.stack(np.meshgrid(x, z, indexing="ij"), axis=-1).reshape(-1, 2)
    poses = np.column_stack([points[:, 0], np.zeros(len(points)), points[:, 1]])
    machine = LowerMobilityModel(case)
    ok = np.array([not r for r in machine.reasons(machine.solve(poses))])
    valid = np.zeros(len(points), dtype=bool)
    worst = of_case(case, machine.analyze(poses[ok]).compliance)["worst_deflection"]
    valid[ok] = worst <= LIMIT
    return points, valid, (x[0], x[-1], z[0], z[-1])


@pytest.mark.slow
def test_the_regular_workspace_meets_a_brute_force_scan_and_the_fe_model_agrees():
    """An Orthoglide slice x, z in [-0.1, 0.1] m (5 x 5) with spec max_deflection 20 um: every
    scan point (5 mm apart, 1681 points) inside the circle and the square is valid; no circle or
    square centred on a scan point, reaching no invalid scan point nor the map's edge, is larger
    than the found one by more than a scan step; the FE size at the same centre is the analytic
    one (FE = analytic to 1e-9)."""
    from compare.studies.lower_regular import regular_workspace_of_map

    case = parse_case(orthoglide_map({"x": {"start": -0.1, "stop": 0.1, "points": 5},
                                      "z": {"start": -0.1, "stop": 0.1, "points": 5}}, spec={"max_deflection": LIMIT}))
    sweep = run_lower_sweep(case)
    rw = regular_workspace_of_map(sweep, tolerance=0.01)
    points, valid, (x0, x1, z0, z1) = brute_force(case, case.study.grid)
    circle, square = rw["circle"], rw["square"]
    assert circle["bounded_by"] == "spec deflection" and square["bounded_by"] == "spec deflection"
    d = np.linalg.norm(points - circle["centre"], axis=1)
    assert valid[d <= circle["radius"]].all()
    half = np.max(np.abs(points - square["centre"]), axis=1)
    assert valid[half <= square["side"] / 2].all()
    bad = points[~valid]
    edge = np.minimum.reduce([points[:, 0] - x0, x1 - points[:, 0], points[:, 1] - z0, z1 - points[:, 1]])
    best_circle = max(min(np.min(np.linalg.norm(bad - p, axis=1)), e) for p, e in zip(points[valid], edge[valid]))
    best_square = max(min(np.min(np.max(np.abs(bad - p), axis=1)), e) for p, e in zip(points[valid], edge[valid]))
    assert circle["radius"] >= best_circle - 0.005 * math.sqrt(2)
    assert square["side"] / 2 >= best_square - 0.005
    assert circle["fem"] == pytest.approx(circle["radius"], rel=1e-6)
    assert square["fem"] == pytest.approx(square["side"], rel=1e-6)


def test_a_trajectory_beyond_the_vtk_frames_limit_is_refused_before_it_runs(tmp_path):
    """--out with more points than limits.vtk_frames: exit 2 naming the limit (case.limits.refuse)."""
    import contextlib
    import json

    from compare.__main__ import main

    data = yaml12.load((CASES / "machines" / "delta.yaml").read_text()).data
    data.pop("pose")
    data["trajectory"] = {"poses": [{"x": 0.0, "y": 0.0, "z": -0.55}, {"x": 0.01, "y": 0.0, "z": -0.55},
                                    {"x": 0.02, "y": 0.0, "z": -0.55}], "branch": "---"}
    data["limits"] = {"vtk_frames": 2}
    path = tmp_path / "case.yaml"
    path.write_text(json.dumps(data))
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main([str(path), "--quiet", "--out", str(tmp_path / "out")])
    assert code == 2 and "above the limit of 2 (vtk_frames)" in err.getvalue()
    assert not (tmp_path / "out").exists()


def test_a_frame_that_fails_to_solve_fails_its_point_not_the_search(monkeypatch):
    """The FE predicate of the regular workspace: where a pose's frame is a mechanism (here made
    one for x > 0 by a stand-in FE model), that point fails as "fem" and the others keep the FE
    model's verdict (a pose the analytic model refuses keeps its own reason)."""
    from fem.errors import MechanismError

    from compare.studies import lower_regular

    case = parse_case(orthoglide_map({"x": {"start": -0.02, "stop": 0.02, "points": 2},
                                      "z": {"start": 0.0, "stop": 0.02, "points": 2}}, spec={"max_deflection": 1.0}))
    real = LowerMobilityModel.fem

    def fem(self, config, options=None, keep=False):
        if np.any(np.asarray(config.poses)[:, 0] > 0):
            raise MechanismError("a stand-in mechanism", [], 0.0)
        return real(self, config, options, keep)

    monkeypatch.setattr(LowerMobilityModel, "fem", fem)
    poses = np.array([[-0.01, 0.0, 0.0], [0.01, 0.0, 0.0], [-0.01, 0.0, 5.0]])
    verdict = lower_regular.pose_verdict(case, poses, "fem")
    names = [None if r == 0 else lower_regular.LIMITS[r - 1] for r in verdict.reason]
    assert names == [None, "fem", "reach"]
