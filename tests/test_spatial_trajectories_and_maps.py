"""Trajectories and maps of a spatial machine (issue 23, "Every study, in space"): the poses of a
line, a circle in any plane, a helix and a CSV follow their closed forms; every point of a
trajectory and of a slice map equals the models analysed at that one pose; a 3D grid's VTK image
holds its fields; every bad key is refused by its key path; planar studies are unchanged."""
from __future__ import annotations

import base64
import copy
import csv
import io
import math
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from analytic.spatial import analyze_spatial_machine
from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.case import load_case, parse_case
from compare.casefiles.errors import CaseError
from compare.models.spatial_fem import analyze_spatial_fem
from compare.studies import trajectory, workspace
from compare.studies.spatial_workspace import grid_fields, write_grid_vti
from compare.studies.sweep import run_sweep
from conftest import CASES


def shipped(name: str) -> dict:
    return copy.deepcopy(yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data)


def rus(trajectory_: dict) -> dict:
    data = shipped("6rus_helix")
    data["trajectory"] = {**trajectory_, "branch": "+-+-+-"}
    data["fem"] = {"elements_per_bar": 2}  # FE = analytic at any mesh: the smallest that bends, for speed
    return data


def gough(workspace_: dict) -> dict:
    data = shipped("6ups-gough_workspace")
    data["workspace"] = workspace_
    data["fem"] = {"elements_per_bar": 2}
    return data


def single_pose(case, pose, with_fem: bool = True):
    """Both models at one pose, each built on its own (not through the sweep); the FE None
    without ``with_fem``."""
    analytic = analyze_spatial_machine(case.machine, pose[None, :], case.wrench, case.branch)
    fem = analyze_spatial_fem(case.machine, analytic.config, case.wrench, case.fem) if with_fem else None
    return analytic, fem


def _yaml(data) -> str:
    """A case file's text: JSON, which is YAML."""
    import json

    return json.dumps(data)


def csv_rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


DEFLECTION_COLUMNS = ("dx_{}_m", "dy_{}_m", "dz_{}_m", "rx_{}_rad", "ry_{}_rad", "rz_{}_rad")


def test_helix_poses_follow_the_closed_form():
    """A helix about the vertical: (r cos t, r sin t, z0 + p t / 360 deg) at t = 360 turns k / (n - 1);
    about the x axis (u = y, v = z by the in-plane rule): (x0 + p t / 360, r cos t, r sin t)."""
    t = np.radians(np.arange(9) * 720.0 / 8)
    case = parse_case(rus({"helix": {"centre": [0.01, -0.02, 0.33], "radius": 0.03, "pitch": 0.01, "turns": 2,
                                     "points": 9}, "rz_deg": 5.0}))
    expected = np.column_stack([0.01 + 0.03 * np.cos(t), -0.02 + 0.03 * np.sin(t), 0.33 + 0.01 * t / (2 * np.pi),
                                np.zeros(9), np.zeros(9), np.full(9, np.radians(5.0))])
    np.testing.assert_allclose(case.study.poses, expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(case.study.parameter, np.degrees(t), rtol=1e-15)
    case = parse_case(rus({"helix": {"centre": [0.0, 0.0, 0.35], "radius": 0.02, "normal": [2, 0, 0],
                                     "pitch": -0.004, "turns": 1, "points": 5, "start_deg": 90}}))
    t = np.radians(90.0 + np.arange(5) * 90.0)
    expected = np.column_stack([-0.004 * (t - t[0]) / (2 * np.pi), 0.02 * np.cos(t), 0.35 + 0.02 * np.sin(t)])
    np.testing.assert_allclose(case.study.poses[:, :3], expected, rtol=0, atol=1e-15)


def test_circle_in_a_tilted_plane_and_a_line():
    """A circle of normal n = (1, 1, 1)/sqrt 3: every point at the radius from the centre, in the plane
    normal to n, n points 360/n deg apart (chords 2 r sin(180/n)); a line: evenly from start to end."""
    centre, r, n = np.array([0.0, 0.01, 0.34]), 0.025, 12
    case = parse_case(rus({"circle": {"centre": centre.tolist(), "radius": r, "normal": [1, 1, 1], "points": n},
                           "rx_deg": 1.0, "ry_deg": -2.0}))
    xyz = case.study.poses[:, :3] - centre
    np.testing.assert_allclose(np.linalg.norm(xyz, axis=1), r, rtol=1e-14)
    np.testing.assert_allclose(xyz @ (np.ones(3) / math.sqrt(3)), 0.0, atol=1e-16)
    chords = np.linalg.norm(np.diff(np.vstack([xyz, xyz[:1]]), axis=0), axis=1)
    np.testing.assert_allclose(chords, 2 * r * math.sin(math.pi / n), rtol=1e-13)
    np.testing.assert_allclose(case.study.poses[:, 3:], np.radians([1.0, -2.0, 0.0]) * np.ones((n, 1)), rtol=1e-15)
    case = parse_case(rus({"line": {"start": [0.0, 0.0, 0.33], "end": [0.02, -0.01, 0.36], "points": 3}}))
    np.testing.assert_allclose(case.study.poses[:, :3], [[0, 0, 0.33], [0.01, -0.005, 0.345], [0.02, -0.01, 0.36]],
                               rtol=1e-15)
    np.testing.assert_allclose(case.study.parameter, [0.0, 0.5 * math.sqrt(0.0014), math.sqrt(0.0014)], rtol=1e-15)


def test_csv_poses_of_six_columns(tmp_path):
    """x, y, z in m, rx in rad, rz_deg in deg (ry absent: 0), any column order."""
    (tmp_path / "path.csv").write_text("rz_deg,x,z,rx,y\n5,0.01,0.34,0.02,-0.01\n-5,0,0.35,0,0\n")
    data = rus({"csv": "path.csv"})
    (tmp_path / "case.yaml").write_text(_yaml(data))
    case = load_case(tmp_path / "case.yaml")
    np.testing.assert_allclose(case.study.poses, [[0.01, -0.01, 0.34, 0.02, 0.0, math.radians(5.0)],
                                                  [0.0, 0.0, 0.35, 0.0, 0.0, math.radians(-5.0)]], rtol=1e-15)


def test_trajectory_points_equal_the_single_pose_models():
    """Every point of a helix (six deflections of both models, their difference, the leg forces,
    cond(A)) equals the analytic model and the FE model each run at that pose alone."""
    case = parse_case(rus({"helix": {"centre": [0.0, 0.0, 0.33], "radius": 0.03, "pitch": 0.01, "turns": 1,
                                     "points": 5}, "rz_deg": 5.0}))
    sweep = run_sweep(case, progress=False)
    rows = csv_rows(trajectory.points_csv(sweep))
    assert sweep.valid.all() and len(rows) == 5
    for i, row in enumerate(rows):
        analytic, fem = single_pose(case, case.study.poses[i], with_fem=i == 3)  # an FE solve of its own: slow
        d_an = analytic.displacement[0]
        np.testing.assert_allclose([float(row[c.format("analytic")]) for c in DEFLECTION_COLUMNS], d_an, rtol=1e-12)
        if fem is not None:
            np.testing.assert_allclose([float(row[c.format("fem")]) for c in DEFLECTION_COLUMNS], fem.displacement[0],
                                       rtol=1e-10)
        gap = [float(row[c.format("fem_minus_analytic")]) for c in DEFLECTION_COLUMNS]
        np.testing.assert_allclose(gap, [float(row[c.format("fem")]) - float(row[c.format("analytic")])
                                         for c in DEFLECTION_COLUMNS], rtol=0, atol=1e-20)
        assert np.all(np.abs(gap) <= 1e-9 * np.abs(d_an).max())
        np.testing.assert_allclose([float(row[f"F_{k}_N"]) for k in range(1, 7)], analytic.joint_forces[0], rtol=1e-12)
        assert float(row["cond_A"]) > 1 and row["status"] == "ok" and row["reachable"] == "1.0"
        assert float(row["rz_deg"]) == pytest.approx(5.0, rel=1e-15)
    summary = trajectory.summary(sweep)
    assert summary["dof"] == 6 and summary["max_difference"]["relative"] < 1e-9
    assert set(summary["maxima"]["analytic"]) == {"dx", "dy", "dz", "rx", "ry", "rz"}


def test_slice_map_points_equal_the_pose_by_pose_models():
    """A slice x-rz of the Gough-Stewart platform: the grid is the product of its axes (rz fastest),
    its valid points equal the models at each pose, and at rz = 90 deg (Fichter's quarter-turn
    singularity of the 6-6 platform) the points are refused as singular, no value given."""
    case = parse_case(gough({"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": 0.6,
                             "rz_deg": {"start": 0.0, "stop": 90.0, "points": 3}}))
    X, RZ = np.meshgrid([-0.1, 0.0, 0.1], np.radians([0.0, 45.0, 90.0]), indexing="ij")
    np.testing.assert_allclose(case.study.poses[:, [0, 5]], np.column_stack([X.ravel(), RZ.ravel()]), rtol=1e-15)
    np.testing.assert_array_equal(case.study.poses[:, 2], 0.6)
    sweep = run_sweep(case, progress=False)
    assert sweep.valid.tolist() == [True, True, False] * 3
    assert all(sweep.reasons[i].startswith("singular") for i in (2, 5, 8))
    fields = grid_fields(sweep)
    for i in np.flatnonzero(sweep.valid):
        analytic, fem = single_pose(case, case.study.poses[i], with_fem=i in (1, 6))
        got = [fields[c.format("analytic")][i] for c in DEFLECTION_COLUMNS]
        np.testing.assert_allclose(got, analytic.displacement[0], rtol=1e-12)
        if fem is not None:
            np.testing.assert_allclose([fields[c.format("fem")][i] for c in DEFLECTION_COLUMNS], fem.displacement[0],
                                       rtol=1e-10)
        assert fields["translation_m"][i] == pytest.approx(np.linalg.norm(analytic.displacement[0, :3]), rel=1e-12)
    assert np.isnan(fields["dx_analytic_m"][2]) and np.isnan(fields["translation_m"][8])
    rows = csv_rows(workspace.points_csv(sweep))
    assert [r["status"] for r in rows][:2] == ["ok", "ok"] and rows[2]["status"].startswith("singular")
    assert rows[2]["dx_analytic_m"] == ""  # unknown: left empty, never 0
    summary = workspace.summary(sweep)
    assert summary["grid"]["kind"] == "slice" and summary["grid"]["fixed"] == {"y": 0.0, "z": 0.6, "rx": 0.0,
                                                                             "ry": 0.0}
    assert summary["singular"] == 3 and summary["valid"] == 6


def test_3d_grid_and_its_vtk_image(tmp_path):
    """A 3D grid of positions at one orientation: its poses are the product of x, y, z; the VTK
    image's arrays, decoded (UInt64 byte count, then little-endian Float64, x fastest), hold the
    grid fields point by point, its origin and spacing the axes'."""
    case = parse_case(gough({"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": {"start": 0.0, "stop": 0.1,
                                                                                  "points": 2},
                             "z": {"start": 0.5, "stop": 0.7, "points": 2}, "rx_deg": 2.0}))
    assert case.study.grid_names == ("x", "y", "z") and len(case.study.poses) == 12
    np.testing.assert_allclose(case.study.poses[1], [-0.1, 0.0, 0.7, math.radians(2.0), 0.0, 0.0], rtol=1e-15)
    sweep = run_sweep(case, progress=False)
    path = write_grid_vti(tmp_path / "grid.vti", sweep)
    image = ET.parse(path).getroot().find("ImageData")
    assert image.get("Origin") == "-0.1 0.0 0.5" and image.get("WholeExtent") == "0 2 0 1 0 1"
    np.testing.assert_allclose([float(v) for v in image.get("Spacing").split()], [0.1, 0.1, 0.2], rtol=1e-12)
    fields = grid_fields(sweep)
    for array in image.iter("DataArray"):
        if array.get("format") != "binary":
            continue
        raw = base64.b64decode(array.text)
        assert int(np.frombuffer(raw[:8], "<u8")[0]) == 12 * 8
        values = np.frombuffer(raw[8:], "<f8")
        name = array.get("Name")
        expected = sweep.valid.astype(float) if name == "valid" else fields[name]
        for i, j, k in np.ndindex(3, 2, 2):  # the grid's point (i, j, k): index (i * 2 + j) * 2 + k
            np.testing.assert_equal(values[i + 3 * (j + 2 * k)], expected[(i * 2 + j) * 2 + k])


def test_the_figures_label_every_axis_with_its_unit():
    """The 3D path (x, y, z in m), the six deflection panels (um, deg), cond(A) and the serial
    margin; a slice's maps name its axes (x in m, rz in deg)."""
    case = parse_case(rus({"line": {"start": [0.0, 0.0, 0.33], "end": [0.02, 0.0, 0.35], "points": 3}}))
    sweep = run_sweep(case, with_fem=False, progress=False)
    fig, _ = trajectory.figure_path(sweep)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x (m)", "y (m)", "z (m)")
    labels = [a.get_ylabel() for a in trajectory.figure_deflections(sweep).axes]
    assert labels == ["dx (um)", "rx (deg)", "dy (um)", "ry (deg)", "dz (um)", "rz (deg)", "cond(A)",
                      "smallest serial margin (deg)"]
    case = parse_case(gough({"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": 0.6,
                             "rz_deg": {"start": -10.0, "stop": 10.0, "points": 3}}))
    fig = workspace.figure_maps(run_sweep(case, with_fem=False, progress=False))
    maps = [a for a in fig.axes if a.get_title()]
    assert len(maps) == 5  # without the FE: no FE - analytic map
    assert {(a.get_xlabel(), a.get_ylabel()) for a in maps} == {("x (m)", "rz (deg)")}


REFUSALS = [
    (rus, {"helix": {"centre": [0, 0, 0.33], "radius": 0.03, "pitch": 0.0, "turns": 1, "points": 5}},
     "trajectory.helix.pitch", r"a helix of pitch 0 is a circle"),
    (rus, {"helix": {"centre": [0, 0, 0.33], "radius": 0.03, "pitch": 0.01, "points": 5}},
     "trajectory.helix", r"trajectory\.helix\.turns: missing"),
    (rus, {"circle": {"centre": [0, 0, 0.33], "radius": 0.03, "normal": [0, 0, 0], "points": 5}},
     "trajectory.circle.normal", r"has zero length"),
    (rus, {"circle": {"centre": [0, 0.33], "radius": 0.03, "points": 5}},
     "trajectory.circle.centre", r"must be a point \[x, y, z\] in m"),
    (rus, {"line": {"start": [0, 0, 0.33], "end": [0, 0, 0.34], "points": 1}},
     "trajectory.line.points", r"a line needs at least 2 points"),
    (rus, {"line": {"start": [0, 0, 0.33], "end": [0, 0, 0.34], "points": 3}, "phi_deg": 5.0},
     "trajectory.phi_deg", r"a spatial machine's orientation is rx, ry, rz"),
    (rus, {"poses": [{"x": 0, "y": 0, "z": 0.33}], "rz_deg": 5.0},
     "trajectory.rz_deg", r"the listed poses carry their own orientation"),
    (rus, {"line": {"start": [0, 0, 0.33], "end": [0, 0, 0.34], "points": 3}, "rz_deg": 4000.0},
     "trajectory.rz_deg", r"beyond \+-3600 deg"),
    (rus, {"helix": {}, "line": {}}, "trajectory", r"give exactly one of circle, line, helix, poses or csv"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": 0.6},
     "workspace", r"give two of x, y, z, rx_deg, ry_deg, rz_deg as ranges .* found 1 ranges \(x\)"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": {"start": -0.1, "stop": 0.1, "points": 3},
             "z": 0.6, "rz_deg": {"start": 0, "stop": 10, "points": 3}},
     "workspace.rz_deg", r"a map of three ranges is a 3D grid of positions x, y, z at one orientation"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "rz_deg": {"start": 0, "stop": 10, "points": 3}},
     "workspace", r"workspace\.z: missing"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": 0.6,
             "rz_deg": {"start": 10, "stop": 0, "points": 3}}, "workspace.rz_deg", r"needs stop > start"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": 0.6,
             "rz_deg": {"start": -4000, "stop": 0, "points": 3}}, "workspace.rz_deg.start", r"beyond \+-3600 deg"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": 0.6, "rz": 0.1,
             "rz_deg": {"start": 0, "stop": 10, "points": 3}}, "workspace.rz", r"give rz \(rad\) or rz_deg, not both"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": {"start": -0.1, "stop": 0.1, "points": 3},
             "z": 0.6, "phi_deg": 3.0}, "workspace.phi_deg", r"a spatial machine's orientation is rx, ry, rz"),
    (gough, {"x": {"start": -0.1, "stop": 0.1, "points": 3000}, "y": {"start": -0.1, "stop": 0.1, "points": 3000},
             "z": 0.6}, "workspace", r"the grid's 3,000 x 3,000 points"),
]


@pytest.mark.parametrize("build, block, key, pattern", REFUSALS, ids=[f"{r[2]}-{i}" for i, r in enumerate(REFUSALS)])
def test_spatial_study_refusals_name_their_key_path(build, block, key, pattern):
    data = build(block)
    if build is gough:
        data["workspace"] = block
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert info.value.path == key
    assert re.search(pattern, str(info.value)), str(info.value)


def test_spatial_csv_refusals_name_the_file_row_and_column(tmp_path):
    for header, pattern in (("x,y,phi_deg", r"row 1: column 3 \(phi_deg\): a spatial machine's orientation"),
                            ("x,y,rz_deg", r"row 1: the header has no column z"),
                            ("x,y,z,rz,rz_deg", r"give rz \(rad\) or rz_deg, not both")):
        (tmp_path / "p.csv").write_text(header + "\n" + ",".join("0" for _ in header.split(",")) + "\n")
        (tmp_path / "case.yaml").write_text(_yaml(rus({"csv": "p.csv"})))
        with pytest.raises(CaseError, match=pattern) as info:
            load_case(tmp_path / "case.yaml")
        assert "trajectory.csv" in str(info.value)


def test_a_bad_spatial_study_key_is_one_line_and_exit_2(tmp_path, capsys):
    data = rus({"helix": {"centre": [0, 0, 0.33], "radius": 0.03, "pitch": 0.0, "turns": 1, "points": 5}})
    (tmp_path / "case.yaml").write_text(_yaml(data))
    assert main([str(tmp_path / "case.yaml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "trajectory.helix.pitch" in err[0] and not (tmp_path / "out").exists()


def test_planar_studies_keep_their_keys_and_columns():
    """A planar case refuses a helix by key path; a planar trajectory's and map's CSV headers and
    summary keys are those of before the spatial studies (the contract)."""
    data = copy.deepcopy(yaml12.load((CASES / "example2.yaml").read_text()).data)
    data["trajectory"] = {"helix": {}, "phi_deg": 0.0}
    with pytest.raises(CaseError, match=r"trajectory\.helix: a helix leaves the plane") as info:
        parse_case(data)
    assert info.value.path == "trajectory.helix"
    data = copy.deepcopy(yaml12.load((CASES / "machines" / "3rrr_workspace.yaml").read_text()).data)
    for axis in ("y", "z"):
        data["workspace"][axis]["points"] = 3
    case = parse_case(data)
    assert case.study.grid_names == ("y", "z") and case.study.poses.shape == (9, 3)
    head = workspace.points_csv(run_sweep(case, with_fem=False, progress=False)).splitlines()[0].split(",")
    assert head[:5] == ["index", "y_m", "z_m", "phi_rad", "status"] and "dx_analytic_m" not in head

