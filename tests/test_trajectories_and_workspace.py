"""Trajectories and workspace maps (the paper's Examples 2-4, Section 6.2-6.4) and every case file."""
from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from analytic import analyze
from compare.casefiles import yaml12
from compare.casefiles.case import load_case, parse_case
from compare.casefiles.errors import CaseError
from compare.studies.sweep import run_sweep
from conftest import CASES
from inprocess import run_main

CASE_FILES = sorted(p.relative_to(CASES).as_posix() for p in CASES.rglob("*.yaml")
                    if not p.name.startswith("design_"))  # a design study: tests/test_design_studies.py


@pytest.mark.parametrize("name", CASE_FILES)
def test_every_case_file_runs_and_the_models_agree(name):
    """Each shipped case as shipped (its full map), ``--check 1e-9``: in process (the command
    line's own start and exit are tests/test_cli.py's and tests/test_hostile_inputs.py's)."""
    proc = run_main(f"cases/{name}", "--format", "json", "--quiet", "--check", "1e-9")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["case"]


def example2_data() -> dict:
    return yaml12.load((CASES / "example2.yaml").read_text()).data


def test_trajectory_points_equal_single_pose_results():
    case = load_case(CASES / "example4.yaml")
    sweep = run_sweep(case, progress=False)
    for i in (0, 17, 50):
        single = analyze(case.params, case.study.poses[i], case.wrench, case.branch)
        np.testing.assert_allclose(sweep.analytic.displacement[i], single.displacement[0], rtol=1e-13)
        np.testing.assert_allclose(sweep.fem.displacement[i], single.displacement[0], rtol=1e-9)


def test_symmetric_circle_and_vertical_load_give_a_symmetric_deflection():
    """Section 6.2: circle symmetric about the z axis, f_z only, symmetric machine (Table 1): the
    mirror point y -> -y (angle -> 180 deg - angle) has dz equal, dy and dphi opposite."""
    case = load_case(CASES / "example2.yaml")
    sweep = run_sweep(case, progress=False)
    angle = case.study.parameter
    d = sweep.analytic.displacement
    mirror = np.array([int(np.argmin(np.abs((180.0 - a) % 360.0 - angle))) for a in angle])
    np.testing.assert_allclose(d[mirror, 1], d[:, 1], rtol=1e-10)
    np.testing.assert_allclose(d[mirror, 0], -d[:, 0], rtol=1e-8, atol=1e-12 * np.abs(d).max())
    np.testing.assert_allclose(d[mirror, 2], -d[:, 2], rtol=1e-8, atol=1e-12 * np.abs(d[:, 2]).max())


def test_unreachable_points_are_reported_not_dropped():
    """A line from y = -0.7 to 0.7 at z = 0.3, phi = 0 leaves the reach of the carriage (|y_C| > a)."""
    data = example2_data()
    data["trajectory"] = {"line": {"start": [-0.7, 0.3], "end": [0.7, 0.3], "points": 15}, "phi_deg": 0.0}
    sweep = run_sweep(parse_case(data), progress=False)
    y = sweep.poses[:, 0]
    assert sweep.valid.tolist() == (np.abs(y) < 0.5).tolist()
    assert all("unreachable" in r and ("out of reach by" in r or "exactly at its reach limit" in r)
               for r, ok in zip(sweep.reasons, sweep.valid) if not ok)
    at_limit = [r for r, yy in zip(sweep.reasons, y) if abs(abs(yy) - 0.5) < 1e-12]
    assert at_limit and all("chain 3 (carriage at C) is exactly at its reach limit 0.5 m" in r for r in at_limit)
    assert np.isnan(sweep.full(sweep.analytic.displacement)[~sweep.valid]).all()
    from compare.studies.trajectory import summary

    s = summary(sweep)
    assert s["points"] == 15 and s["valid"] == int(sweep.valid.sum()) and len(s["invalid"]) == 15 - s["valid"]


def test_poses_from_csv_and_inline(tmp_path):
    data = example2_data()
    (tmp_path / "path.csv").write_text("y,z,phi_deg\n0.0,0.3,0.0\n0.1,0.25,10.0\n")
    data["trajectory"] = {"csv": "path.csv"}
    case = parse_case(data, tmp_path / "case.yaml")
    np.testing.assert_allclose(case.study.poses, [[0.0, 0.3, 0.0], [0.1, 0.25, np.radians(10.0)]])
    data["trajectory"] = {"poses": [{"y": 0.0, "z": 0.3, "phi_deg": 0.0}, {"y": 0.1, "z": 0.25, "phi_deg": 10.0}]}
    np.testing.assert_allclose(parse_case(data).study.poses, case.study.poses)


@pytest.mark.parametrize(
    "trajectory, message",
    [
        ({"circle": {"centre": [0, 0.3], "radius": 0.1, "points": 10}}, r"trajectory\.phi_deg: missing"),
        ({"circle": {"centre": [0, 0.3], "radius": -0.1, "points": 10}, "phi_deg": 0}, r"radius: must be > 0"),
        ({"circle": {"centre": [0, 0.3], "radius": 0.1, "points": 1}, "phi_deg": 0}, r"at least 2 points"),
        ({"circle": {"centre": 0.3, "radius": 0.1, "points": 9}, "phi_deg": 0}, r"centre: must be a point \[y, z\]"),
        ({"phi_deg": 0}, r"give exactly one of circle, line, poses or csv"),
        ({"csv": "missing.csv"}, r"trajectory\.csv: .*missing\.csv: no such trajectory CSV file"),
    ],
)
def test_bad_trajectory_is_refused(trajectory, message):
    data = example2_data()
    data["trajectory"] = trajectory
    with pytest.raises(CaseError, match=message):
        parse_case(data)


def test_pose_and_trajectory_together_are_refused():
    data = example2_data()
    data["pose"] = {"y": 0.0, "z": 0.3, "phi_deg": 0.0}
    with pytest.raises(CaseError, match="give exactly one of pose, trajectory or workspace"):
        parse_case(data)


def test_trajectory_outputs_plots_csv_and_vtk_series(tmp_path):
    out = tmp_path / "out"
    proc = run_main("cases/example2.yaml", "--out", str(out), "--quiet", "--plot-format", "svg")
    assert proc.returncode == 0, proc.stderr
    assert (out / "example2_path.svg").read_text().lstrip().startswith("<?xml")
    assert (out / "example2_deflections.svg").exists()
    rows = list(csv.DictReader(io.StringIO((out / "example2_points.csv").read_text())))
    assert len(rows) == 72 and rows[0]["status"] == "ok"
    summary = json.loads((out / "example2.json").read_text())
    assert summary["maxima"]["fem"]["dz"] == pytest.approx(summary["maxima"]["analytic"]["dz"], rel=1e-9)
    assert summary["reference"]["maxima"]["dz"] == 5.157e-7
    files = [d.get("file") for d in ET.parse(out / "example2.pvd").getroot().iter("DataSet")]
    assert len(files) == 72 and files[0] == "example2_series/example2_00000.vtu"
    mesh = meshio.read(out / files[5])
    assert mesh.point_data["displacement"].shape[1] == 3
    assert not [p for p in out.rglob("*") if ".part" in p.name or p.name.startswith(".")]


def test_workspace_map_fields_and_outputs(tmp_path):
    out = tmp_path / "ws"
    proc = run_main("cases/workspace_singular.yaml", "--out", str(out), "--quiet", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    s = json.loads(proc.stdout)
    assert s["points"] == 61 * 7 and 0 < s["reachable"] < s["points"]
    assert s["near_singular"] > 0
    assert s["largest_condition"]["value"] > 100
    assert (out / "workspace_singular_maps.png").exists()
    rows = list(csv.DictReader(io.StringIO((out / "workspace_singular_points.csv").read_text())))
    assert {r["status"].split(":")[0] for r in rows} >= {"ok", "unreachable"}


def test_workspace_is_invariant_in_z():
    """With rigid endless rails (the paper's model) a shift in z only moves the nuts: every
    column of the grid has the same compliance."""
    case = load_case(CASES / "workspace.yaml")
    sweep = run_sweep(case, with_fem=False)
    y, z = case.study.grid
    C = sweep.full(sweep.analytic.compliance.reshape(-1, 9)).reshape(len(y), len(z), 9)
    ok = np.isfinite(C[:, 0, 0])
    np.testing.assert_allclose(C[ok], np.broadcast_to(C[ok][:, :1], C[ok].shape), rtol=1e-10)


def test_mean_bar_model_reproduces_example3_maxima():
    """Section 6.3 prints max dy = 6.9223e-7 m and |dphi| = 1.9336e-4 deg for f_y = 500 N.  On our
    circle (centre (0, 0.30) m, radius 0.15 m -- the paper gives none) the mean-area bar model
    (--bar-model mean) comes within 1 % of both; the bars as printed (tapered) give 36-42 % less."""
    proc = run_main("cases/example3.yaml", "--bar-model", "mean", "--format", "json", "--quiet")
    s = json.loads(proc.stdout)
    paper = s["reference"]["maxima"]
    assert s["bar_model"] == "mean"
    assert s["maxima"]["analytic"]["dy"] == pytest.approx(paper["dy"], rel=0.01)
    assert s["maxima"]["analytic"]["dphi"] == pytest.approx(abs(paper["dphi"]), rel=0.01)


def test_grid_coordinates_are_the_decimals_written():
    """The JSON grid held -0.5499999999999999 (linspace); now each point is the double nearest the
    exact decimal start + k (stop - start) / (n - 1)."""
    from decimal import Decimal

    s = summary_of("workspace.yaml")
    y = s["grid"]["y"]
    assert -0.55 in y and all(len(repr(v)) <= 7 for v in y)
    start, stop = Decimal("-0.6"), Decimal("0.6")
    assert y == [float(start + (stop - start) * k / (len(y) - 1)) for k in range(len(y))]


def summary_of(name: str) -> dict:
    from compare.studies import workspace

    return workspace.summary(run_sweep(load_case(CASES / name), progress=False))


def test_near_singular_points_have_their_status():
    """A valid point whose cond(A) exceeds the near-singular threshold is 'near_singular' in the
    CSV (it was 'ok')."""
    from compare.studies import workspace

    sweep = run_sweep(load_case(CASES / "workspace_singular.yaml"), progress=False)
    rows = list(csv.DictReader(io.StringIO(workspace.points_csv(sweep))))
    near = [r for r in rows if r["status"] == "near_singular"]
    assert near and all(float(r["cond_A"]) > 100 for r in near)
    assert all(float(r["cond_A"]) <= 100 for r in rows if r["status"] == "ok")
    assert {r["reachable"] for r in rows} <= {"0", "1"}
