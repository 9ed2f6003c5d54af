"""Poses beyond small-displacement theory are flagged (compare.studies.small_displacement): |(dy, dz)| >
1 % of the characteristic length L or |dphi| > 1 deg, in the pose report (a line), its JSON
(small_displacement), trajectory and map summaries, the per-point CSV and the maps.

The near-singular pose: Example 1's machine (Table 1, L = h1 + h2 = 0.2 m) at y = -0.28 m,
z = 0.3 m, phi = 75 deg under cases/workspace_singular.yaml's wrench (500 N, 500 N): cond(A) is
5.6e4 and the linear answer is metres and thousands of degrees, against limits of 2 mm and 1 deg.
"""
from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

from compare.studies import small_displacement
from compare.studies import workspace
from compare.casefiles import yaml12
from compare.__main__ import main
from compare.casefiles.case import parse_case
from compare.studies.sweep import run_sweep
from conftest import CASES


def test_limits_by_hand():
    """L = 0.2 m: 1.9 mm and 0.99 deg pass, 2.1 mm or 1.01 deg do not; NaN (no value) passes."""
    d = np.array([[1.9e-3, 0.0, 0.0], [0.0, 2.1e-3, 0.0], [1.5e-3, 1.5e-3, 0.0],  # 2.12 mm as a vector
                  [0.0, 0.0, math.radians(0.99)], [0.0, 0.0, -math.radians(1.01)], [np.nan] * 3])
    assert small_displacement.beyond(d, 0.2).tolist() == [False, True, True, False, True, False]


def _pose_doc(y=-0.28, z=0.3, phi_deg=75.0) -> dict:
    data = yaml12.load((CASES / "workspace_singular.yaml").read_text(encoding="utf-8")).data
    del data["workspace"]
    data["pose"] = {"y": y, "z": z, "phi_deg": phi_deg}
    return data


def _run(tmp_path, data, *flags) -> str:
    import yaml

    path = tmp_path / "pose.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_near_singular_pose_is_flagged_in_report_and_json(tmp_path, capsys):
    path = _run(tmp_path, _pose_doc())
    assert main([str(path), "--format", "json"]) == 0
    entry = json.loads(capsys.readouterr().out)["small_displacement"]
    assert entry["ok"] is False
    assert (entry["limit_fraction"], entry["limit_deg"]) == (0.01, 1.0)
    assert entry["length_m"] == pytest.approx(0.2) and entry["limit_m"] == pytest.approx(2e-3)
    assert min(entry["translation_m"].values()) > 1.0 and min(entry["rotation_deg"].values()) > 1000.0
    assert main([str(path)]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "Beyond small-displacement theory:" in text
    assert "> 1 % of L = 0.2 m (0.002 m) or |dphi| > 1 deg" in text


def test_ordinary_pose_is_ok_and_says_nothing(capsys):
    assert main([str(CASES / "case1.yaml"), "--format", "json"]) == 0
    entry = json.loads(capsys.readouterr().out)["small_displacement"]
    assert entry["ok"] is True and max(entry["translation_m"].values()) < 1e-6
    assert main([str(CASES / "case1.yaml")]) == 0
    assert "small-displacement" not in capsys.readouterr().out


@pytest.fixture(scope="module")
def line_map():
    """workspace_singular's rows z = 0.2, 0.3 m, y from -0.34 to -0.22 m (13 x 2 points through the singular line)."""
    data = yaml12.load((CASES / "workspace_singular.yaml").read_text(encoding="utf-8")).data
    data["workspace"]["y"] = {"start": -0.34, "stop": -0.22, "points": 13}
    data["workspace"]["z"] = {"start": 0.2, "stop": 0.3, "points": 2}
    return run_sweep(parse_case(data), progress=False)


def test_map_summary_csv_and_figure_flag_the_same_points(line_map):
    d = line_map.full(line_map.analytic.displacement)
    by_hand = (np.hypot(d[:, 0], d[:, 1]) > 2e-3) | (np.abs(d[:, 2]) > math.radians(1.0))
    assert 0 < by_hand.sum() < line_map.valid.sum()
    summary = workspace.summary(line_map)
    entry = summary["small_displacement"]
    assert entry["ok"] is False and entry["beyond"] == int(by_hand.sum())
    assert entry["beyond_points"] == np.flatnonzero(by_hand).tolist()
    rows = list(csv.DictReader(io.StringIO(workspace.points_csv(line_map))))
    column = [r["small_displacement_ok"] for r in rows]
    assert column == ["" if not v else ("0" if b else "1") for v, b in zip(line_map.valid, by_hand)]
    assert "beyond small-displacement theory" in workspace.render_text(summary)
    fig = workspace.figure_maps(line_map)
    labels = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
    assert any(t.startswith("beyond small displacements: |(dy, dz)| > 1 % of L = 0.2 m") for t in labels)
    from matplotlib.collections import PolyCollection

    marked = [c for c in fig.axes[0].collections if isinstance(c, PolyCollection) and c.get_hatch() == "xx"]
    assert len(marked) == 1 and len(marked[0].get_paths()) == int(by_hand.sum())
    fig.clf()


def test_trajectory_summary_and_csv_flag(tmp_path, capsys):
    data = _pose_doc()
    del data["pose"]
    data["trajectory"] = {"poses": [{"y": 0.0, "z": 0.3, "phi_deg": 0.0}, {"y": -0.28, "z": 0.3, "phi_deg": 75.0}]}
    path = _run(tmp_path, data)
    assert main([str(path), "--format", "json"]) == 0
    entry = json.loads(capsys.readouterr().out)["small_displacement"]
    assert entry["ok"] is False and entry["beyond"] == 1 and entry["beyond_points"] == [1]
    assert main([str(path), "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [r["small_displacement_ok"] for r in rows] == ["1", "0"]
