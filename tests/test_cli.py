"""The command line: ``python -m compare CASE`` as a user runs it (a subprocess)."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import CASES, ROOT
from inprocess import run_main


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """``python -m compare ARGS`` in a subprocess, as a user runs it: the tests of what the
    process shows (its stdout through the file descriptor, stderr, exit code, no traceback);
    the tests of what a run computes or writes call it in process (tests/inprocess.py)."""
    return subprocess.run([sys.executable, "-m", "compare", *args], cwd=ROOT, capture_output=True, text=True)


def test_case1_json_contract():
    """Table 2 to 1e-4 and the analytic deflection of paper.md (hand calculation) to 1e-6."""
    proc = run_cli("cases/case1.yaml", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    assert report["case"] == "Example 1 with the bars as printed (Eq. 15-17)"
    assert report["pose"] == pytest.approx({"y": 0.15, "z": 0.30, "phi": np.radians(20.0)})
    assert report["wrench"] == {"fy": 500.0, "fz": 500.0, "mx": 0.0}
    ik = report["inverse_kinematics"]
    assert ik["selected"] == "++"
    assert [s["branch"] for s in ik["solutions"]] == ["++", "--", "+-", "-+"]
    assert ik["solutions"][1]["q"] == pytest.approx([-0.4587, -0.4235, 0.3092], abs=1e-4)
    analytic = report["models"]["analytic"]
    assert analytic["displacement"] == pytest.approx([4.799392e-7, 4.157188e-7, 2.170508e-6], rel=1e-6)
    assert set(analytic) >= {"displacement", "compliance", "stiffness", "joint_forces", "energy_shares"}
    assert set(analytic["joint_forces"]) == {"F_A", "F_B", "F_Cy"}
    assert np.array(analytic["compliance"]).shape == (3, 3)
    assert report["reference"]["source"].startswith("Rezaei")


def test_case1_text_report_shows_tables():
    proc = run_cli("cases/case1.yaml")
    assert proc.returncode == 0, proc.stderr
    for text in ("Example 1 with the bars as printed", "Inverse kinematics (Table 2)", "* #1", "1.1271", "dphi (deg)",
                 "paper theoretical", "7.4000e-07"):
        assert text in proc.stdout


@pytest.mark.parametrize("fmt", ["markdown", "csv"])
def test_other_formats(fmt):
    proc = run_main("cases/case1.yaml", "--format", fmt)
    assert proc.returncode == 0, proc.stderr
    assert ("4.799392e-07" if fmt == "markdown" else "4.79939") in proc.stdout


def test_bad_case_exit_2_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((CASES / "case1.yaml").read_text().replace("E: 200.0e9", "E: -1"))
    proc = run_cli(str(bad))
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert "Traceback" not in proc.stderr
    assert proc.stderr.strip().count("\n") == 0
    assert "robot.bars.E: must be > 0" in proc.stderr


def test_unreachable_pose_exit_2(tmp_path):
    """y = -0.6, phi = 0: |y_R1 - y_A| = 0.35 + 0.5 = 0.85 m, 0.05 m beyond b1 = 0.8 m."""
    bad = tmp_path / "far.yaml"
    bad.write_text((CASES / "case1.yaml").read_text().replace("y: 0.15", "y: -0.6").replace("phi_deg: 20.0", "phi_deg: 0.0"))
    proc = run_cli(str(bad))
    assert proc.returncode == 2
    assert "chain 1" in proc.stderr and "out of reach by 0.05 m" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_case1_fem_beside_analytic_in_json():
    """models.fem has the analytic keys and agrees to 1e-6; the difference object says so."""
    report = json.loads(run_main("cases/case1.yaml", "--format", "json").stdout)
    fem, analytic = report["models"]["fem"], report["models"]["analytic"]
    assert set(fem) == set(analytic)
    assert fem["displacement"] == pytest.approx([4.799392e-7, 4.157188e-7, 2.170508e-6], rel=1e-6)
    assert fem["joint_forces"]["F_A"] == pytest.approx(-585.496, abs=1e-3)
    diff = report["difference"]
    assert set(diff) == {"absolute", "relative", "max_relative"}
    assert diff["max_relative"] < 1e-6
    assert len(diff["relative"]["displacement"]) == 3


def test_paper_table3_case_within_half_a_percent():
    """cases/paper_table3.yaml (mean-area bars) against Rezaei & Akbarzadeh 2013, Table 3, theoretical."""
    proc = run_main("cases/paper_table3.yaml", "--format", "json", "--check", "1e-6")
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    paper = report["reference"]["theoretical"]
    for model in ("analytic", "fem"):
        d = report["models"][model]["displacement"]
        assert d == pytest.approx([paper["dy"], paper["dz"], paper["dphi"]], rel=5e-3)


def test_check_fails_when_the_models_differ(tmp_path):
    """One stepped element per bar is 3-4 % off the exact bar: --check 1e-6 exits 1, --check 0.1 exits 0."""
    case = tmp_path / "coarse.yaml"
    case.write_text((CASES / "case1.yaml").read_text() + "fem: {elements_per_bar: 1, taper: stepped}\n")
    failed = run_main(str(case), "--check", "1e-6")
    assert failed.returncode == 1
    assert "check failed: FE and analytic differ by" in failed.stderr
    assert run_main(str(case), "--check", "0.1").returncode == 0


def test_out_writes_vtk_png_and_reports(tmp_path):
    import meshio

    proc = run_cli("cases/case1.yaml", "--out", str(tmp_path / "out"), "--format", "json")
    assert proc.returncode == 0, proc.stderr
    json.loads(proc.stdout)  # stdout stays pure JSON; the file list goes to stderr
    out = tmp_path / "out"
    names = {p.name for p in out.iterdir()}
    assert {"case1.vtu", "case1.pvd", "case1.png", "case1.json", "case1.txt", "case1.csv", "case1.md"} <= names
    assert not [n for n in names if n.endswith(".part")]
    mesh = meshio.read(out / "case1.vtu")
    assert mesh.point_data["displacement"].shape == (len(mesh.points), 3)
    assert np.all(mesh.points[:, 0] == 0.0)
    kinds = sorted({int(k[0]) for k in mesh.cell_data["kind"]})
    assert kinds == [0, 2, 3, 4]  # bars, motor springs, joints and rigid links, supports
    assert {"N", "V", "M"} <= set(mesh.cell_data)
    assert (out / "case1.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_vtk_outputs_of_a_pose_and_a_trajectory(tmp_path):
    """The wrench result is <case>.vtu; <case>.pvd plays the three unit load cases only, each
    file naming its load case; a trajectory's series has the path parameter as its time and the
    point, pose and wrench in every file's field data."""
    import xml.etree.ElementTree as ET

    from fem.vtk import read_field_data

    out = tmp_path / "out"
    assert run_main("cases/case1.yaml", "--out", str(out)).returncode == 0
    assert read_field_data(out / "case1.vtu")["load_case"].startswith("wrench fy = 500 N")
    steps = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(out / "case1.pvd").getroot().iter("DataSet")]
    assert steps == [(0.0, "case1_unit_fy.vtu"), (1.0, "case1_unit_fz.vtu"), (2.0, "case1_unit_mx.vtu")]
    assert read_field_data(out / "case1_unit_mx.vtu")["load_case"] == "unit moment m_x = 1 N m at P"
    assert run_main("cases/example2.yaml", "--out", str(out), "--quiet").returncode == 0
    steps = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(out / "example2.pvd").getroot().iter("DataSet")]
    assert [t for t, _ in steps][:3] == [0.0, 5.0, 10.0]  # the angle on the circle, deg
    fields = read_field_data(out / steps[2][1])
    assert fields["point_index"] == [2.0] and fields["angle on the circle (deg)"] == [10.0]
    assert fields["wrench"] == [0.0, 500.0, 0.0] and len(fields["pose_y_z_phi"]) == 3
