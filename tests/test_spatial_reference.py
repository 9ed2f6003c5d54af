"""Reference values for a spatial machine (``reference:`` beside a pose): the columns are read in
six components (dx, dy, dz in m; rx, ry, rz in rad or rx_deg ... in deg), compared in the pose
report in every format, checked against the case's own pose and wrench, refused by key path
where they cannot belong."""
from __future__ import annotations

import csv
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from compare.casefiles import yaml12

from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from compare.studies.pose import run_case
from compare.studies.report import build_report, render_csv, render_text
from conftest import ROOT

CUBIC = ROOT / "cases" / "machines" / "6ups-cubic.yaml"


def _cubic() -> dict:
    return yaml12.load(CUBIC.read_text()).data


def _closed_form_deflection(wrench) -> np.ndarray:
    """The cubic hexapod at the cube centre: C = K^-1, K = k diag(2, 2, 2, L^2/2, L^2/2, 2 L^2)
    (Geng & Haynes 1994; the ground z axis is the cube's diagonal in this file), k of the leg's
    drive and tube in series: 1/k = 1/k_d + l/(E A), l = 0.675 m, the 40 x 4 mm tube."""
    d, t, E, k_drive, edge, length = 0.04, 0.004, 210e9, 2e7, 0.5, 0.675
    k = 1.0 / (1.0 / k_drive + length / (E * math.pi / 4 * (d**2 - (d - 2 * t) ** 2)))
    return np.asarray(wrench) / (k * np.array([2.0, 2.0, 2.0, edge**2 / 2, edge**2 / 2, 2 * edge**2]))


def _report(case):
    return build_report(run_case(case, views=False))


def test_a_closed_form_reference_column_is_met_by_both_models_of_the_cubic_hexapod():
    """The reference column is the cubic closed form, computed here; both models meet it to
    1e-9 (the report's relative differences), rotations given in degrees."""
    data = _cubic()
    W = [data["wrench"][k] for k in ("fx", "fy", "fz", "mx", "my", "mz")]
    ref = _closed_form_deflection(W)
    data["reference"] = {"source": "Geng & Haynes 1994 closed form",
                         "pose": dict(data["pose"]), "wrench": dict(data["wrench"]),
                         "closed_form": {"dx": float(ref[0]), "dy": float(ref[1]), "dz": float(ref[2]),
                                         "rx_deg": math.degrees(ref[3]), "ry": float(ref[4]),
                                         "rz_deg": math.degrees(ref[5])}}
    case = parse_case(data, CUBIC)
    assert case.reference["closed_form"]["rx"] == pytest.approx(ref[3], rel=1e-12)
    report = _report(case)
    assert report["reference_mismatch"] == ""
    for name in ("analytic", "fem"):
        d = np.array(report["models"][name]["displacement"])
        assert np.abs(d - ref).max() <= 1e-9 * np.abs(ref).max()
    text = render_text(report)
    assert "Against the reference (Geng & Haynes 1994 closed form)" in text
    assert "reference closed_form" in text and "paper" not in text.split("Against the reference")[1].split("\n\n")[0]
    rows = [r for r in csv.reader(render_csv(report).splitlines()) if r[1] == "reference_closed_form"]
    assert [r[2] for r in rows] == ["dx", "dy", "dz", "rx", "ry", "rz"]
    assert float(rows[3][3]) == pytest.approx(ref[3], rel=1e-12) and rows[3][4] == "rad"


def test_a_reference_for_another_wrench_is_shown_and_not_compared():
    data = _cubic()
    data["reference"] = {"wrench": {**data["wrench"], "fz": 0.0}, "other": {"dz": 1e-5}}
    report = _report(parse_case(data, CUBIC))
    assert report["reference_mismatch"].startswith("wrench fx = 100 N, fy = -50 N, fz = 0 N, mx = 5 N m")
    assert "not compared" in render_text(report)


@pytest.mark.parametrize("edit, path", [
    (lambda d: d["reference"].update(col={"dphi_deg": 1.0}), "reference.col.dphi_deg"),
    (lambda d: d["reference"].update(col={"rx": 1e-4, "rx_deg": 1e-2}), "reference.col"),
    (lambda d: d["reference"].update(col={"dw": 1.0}), "reference.col.dw"),
    (lambda d: d["reference"].update(pose={"y": 0.0, "z": 0.0, "phi_deg": 0.0}), "reference.pose.phi_deg"),
])
def test_a_spatial_reference_is_refused_by_key_path(edit, path):
    data = _cubic()
    data["reference"] = {}
    edit(data)
    with pytest.raises(CaseError) as err:
        parse_case(data, CUBIC)
    assert err.value.path == path or str(err.value).startswith(path)


def test_a_spatial_reference_beside_a_trajectory_is_refused_exit_2(tmp_path):
    data = _cubic()
    data.pop("pose")
    data["trajectory"] = {"line": {"start": {"x": 0, "y": 0, "z": 0}, "end": {"x": 0.01, "y": 0, "z": 0},
                                   "points": 3}}
    data["reference"] = {"col": {"dz": 1e-5}}
    case = tmp_path / "c.yaml"
    case.write_text(yaml.safe_dump(data))
    run = subprocess.run([sys.executable, "-m", "compare", str(case)], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 2 and "reference: a spatial machine's reference values are compared in a pose" \
        in run.stderr and "Traceback" not in run.stderr
