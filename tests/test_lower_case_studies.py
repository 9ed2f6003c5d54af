"""Trajectories and slice maps of the machines of lower mobility (issue 24): their poses in the
machine's own coordinates, both models at every reached point (FE = analytic to 1e-9), every
other point named with its reason, the dependent coordinates per point, and the refusals of
what these machines cannot run, by key path."""
from __future__ import annotations

import contextlib
import csv
import io
import json
import re

import numpy as np
import pytest

from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from conftest import CASES


def shipped(name: str) -> dict:
    return yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data


def with_study(name: str, key: str, study: dict) -> dict:
    data = shipped(name)
    data.pop("pose")
    data[key] = study
    return data


def run(tmp_path, data: dict, *flags: str) -> tuple[int, str]:
    path = tmp_path / "case.yaml"
    path.write_text(json.dumps(data))  # JSON is YAML 1.2
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main([str(path), "--quiet", *flags])
    return code, out.getvalue()


def test_the_3prs_map_is_a_grid_of_its_tilts_at_its_height():
    """cases/machines/3prs_workspace.yaml: 5 x 5 tilts rx_deg, ry_deg in -12 .. 12 deg (rad inside)
    at z = -0.45 m, ry varying fastest."""
    case = parse_case(shipped("3prs_workspace"))
    assert case.study.kind == "workspace" and case.study.grid_names == ("rx", "ry")
    assert case.study.poses.shape == (25, 3) and np.all(case.study.poses[:, 0] == -0.45)
    np.testing.assert_allclose(np.degrees(case.study.poses[:5, 2]), [-12.0, -6.0, 0.0, 6.0, 12.0], rtol=1e-14)
    np.testing.assert_allclose(np.degrees(case.study.poses[::5, 1]), [-12.0, -6.0, 0.0, 6.0, 12.0], rtol=1e-14)


def test_a_map_reports_both_models_and_names_the_points_out_of_reach(tmp_path):
    """A rotary Delta slice reaching below its rods and cranks (0.6 + 0.25 m): the points at
    z = -1.3 m named "out of reach" by leg, the others with FE = analytic to 1e-9."""
    data = with_study("delta", "workspace", {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0,
                                             "z": {"start": -1.3, "stop": -0.55, "points": 2}, "branch": "---"})
    data["fem"] = {"elements_per_bar": 1}
    code, text = run(tmp_path, data, "--format", "json", "--check", "1e-9")
    s = json.loads(text)
    assert code == 0 and s["points"] == 6 and s["valid"] == 3
    assert {bad["index"] for bad in s["invalid"]} == {0, 2, 4}  # z varies fastest
    assert all(re.fullmatch(r"leg \d: out of reach", bad["reason"]) for bad in s["invalid"])
    assert s["max_difference"]["relative"] < 1e-9
    _, table = run(tmp_path, data, "--format", "csv")
    rows = list(csv.DictReader(io.StringIO(table)))
    assert rows[0]["valid"] == "0" and "out of reach" in rows[0]["reason"] and rows[0]["analytic_dx"] == ""
    assert rows[1]["valid"] == "1" and float(rows[1]["rx"]) == 0.0 and rows[1]["fem_rz"] != ""


def test_a_3prs_map_gives_each_points_parasitic_motion(tmp_path):
    """The CSV's parasitic x, y per tilt against the symmetric 3-PRS's closed form |(x, y)| =
    r (1 - cos theta) / 2, theta the tilt (cos theta = cos rx cos ry), r = 0.12 m (its zero
    torsion; Carretero et al. 2000): 1e-12 m (the case's coordinates are written to 12 digits);
    the columns the pose keys, then the solved ones."""
    data = with_study("3prs", "workspace", {"z": -0.45, "rx_deg": {"start": -4.0, "stop": 4.0, "points": 3},
                                            "ry_deg": {"start": -4.0, "stop": 4.0, "points": 3}})
    data.pop("masses")
    data["fem"] = {"elements_per_bar": 1}
    code, table = run(tmp_path, data, "--format", "csv", "--check", "1e-9")
    rows = list(csv.DictReader(io.StringIO(table)))
    assert code == 0 and list(rows[0])[:8] == ["index", "parameter", "z", "rx", "ry", "x", "y", "rz"]
    for row in rows:
        h = 0.12 * (1 - np.cos(float(row["rx"])) * np.cos(float(row["ry"]))) / 2
        assert abs(np.hypot(float(row["x"]), float(row["y"])) - h) < 1e-12
    assert np.hypot(float(rows[1]["x"]), float(rows[1]["y"])) > 1e-4  # a tilt of 4 deg moves P by 0.15 mm


def test_a_delta_helix_is_its_pose_path_and_writes_its_files(tmp_path):
    """A rotary Delta along a helix of P: its points on the helix (radius 0.04 m about the axis,
    rising 0.01 m per turn), FE = analytic; --out writes the summary, the CSV and the FE frame's
    VTK series (one .vtu per point in case_series/, played by case.pvd, as a spatial trajectory's)."""
    data = with_study("delta", "trajectory", {"helix": {"centre": [0.0, 0.0, -0.55], "radius": 0.04,
                                                        "pitch": 0.01, "turns": 1, "points": 4}, "branch": "---"})
    case = parse_case(data)
    P = case.study.poses
    np.testing.assert_allclose(np.hypot(P[:, 0], P[:, 1]), 0.04, rtol=1e-14)
    np.testing.assert_allclose(P[:, 2], -0.55 + 0.01 * np.arange(4) / 3, rtol=1e-14)
    code, text = run(tmp_path, data, "--check", "1e-9", "--out", str(tmp_path / "out"))
    assert code == 0 and "FE = analytic to" in text and "4 of 4 points valid" in text
    assert {p.suffix for p in (tmp_path / "out").iterdir()} == {".txt", ".json", ".csv", ".md", ".pvd", ""}
    assert sorted(p.name for p in (tmp_path / "out" / "case_series").iterdir()) == [
        f"case_{k:05d}.vtu" for k in range(4)]
    assert (tmp_path / "out" / "case.pvd").read_text().count("case_series/case_") == 4
    vtu = (tmp_path / "out" / "case_series" / "case_00002.vtu").read_text()
    pose = re.search(r'Name="pose_x_y_z_rx_ry_rz"[^>]*>([^<]*)<', vtu).group(1).split()
    np.testing.assert_allclose([float(v) for v in pose], [*P[2], 0.0, 0.0, 0.0], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("name, key, study, text", [
    ("3prs", "trajectory", {"line": {"start": [0, 0, -0.5], "end": [0, 0, -0.4], "points": 3}},
     "trajectory.line: a 3-PRS's trajectory is a list of its poses ({z, rx, ry}: trajectory.poses)"),
    ("3prs", "trajectory", {"poses": [{"z": -0.45, "x": 0.01}]},
     "trajectory.poses[0].x: a 3-PRS sets z, rx, ry; x is parasitic"),
    ("delta", "trajectory", {"csv": "poses.csv"}, "trajectory.csv: a Delta's trajectory is a list of its poses"),
    ("tricept", "trajectory", {"line": {"start": [0, 0, -0.8], "end": [0, 0.1, -0.8], "points": 3},
                               "rz_deg": 5.0}, "trajectory.rz_deg: a Tricept sets x, y, z; rz follows"),
    ("delta", "workspace", {"x": {"start": -0.1, "stop": 0.1, "points": 3}, "y": 0.0, "z": -0.5},
     "workspace: a Delta's map is a slice: exactly two of x, y, z are ranges {start, stop, points}, got 1"),
    ("3prs", "workspace", {"z": -0.45, "rx_deg": 0.0, "ry_deg": 0.0, "rz_deg": {"start": 0, "stop": 1, "points": 2}},
     "workspace.rz_deg: a 3-PRS sets z, rx, ry; rz is parasitic"),
])
def test_a_study_the_machine_cannot_run_is_refused_by_key_path(name, key, study, text):
    with pytest.raises(CaseError) as info:
        parse_case(with_study(name, key, study))
    assert text in str(info.value)


def test_the_map_figure_is_written_with_out(tmp_path):
    data = with_study("orthoglide", "workspace", {"x": {"start": -0.02, "stop": 0.02, "points": 2}, "y": 0.0,
                                                  "z": {"start": -0.02, "stop": 0.02, "points": 2},
                                                  "branch": "---"})
    data["fem"] = {"elements_per_bar": 1}
    code, _ = run(tmp_path, data, "--out", str(tmp_path / "out"))
    assert code == 0 and (tmp_path / "out" / "case_map.png").stat().st_size > 1000
    assert (tmp_path / "out" / "case_indices.png").stat().st_size > 1000  # the stiffness indices over the slice
    assert re.search(r"slice over x \(2 points\) and z \(2 points\) at y = 0 m",
                     (tmp_path / "out" / "case.txt").read_text())
