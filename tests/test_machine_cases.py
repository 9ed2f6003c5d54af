"""Machines described in case files (``machine:``, cases/machines/): the CLI contract of case1
holds for each, the 2PRR-PPR as a description gives case1's numbers, the studies run, and bad
descriptions are refused naming the key (issue "Any planar parallel machine")."""
from __future__ import annotations

import copy
import json
import subprocess
import sys

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from conftest import CASES, ROOT
from inprocess import run_main

MACHINES = ["2prr-ppr", "3rpr", "3prr", "3rrr"]


def run_process(*args: str) -> subprocess.CompletedProcess:
    """``python -m compare ARGS`` in a subprocess: for the refusals (exit 2, one line, no traceback)."""
    return subprocess.run([sys.executable, "-m", "compare", *args], cwd=ROOT, capture_output=True, text=True)


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """The same run in process (tests/inprocess.py): the reports and files, without the interpreter's start."""
    return run_main(*args)


def machine_data(name: str) -> dict:
    return copy.deepcopy(yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data)


def keys(tree, prefix=""):
    """Every key path of a JSON tree (dict keys; lists by their first element)."""
    out = set()
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.add(prefix + k)
            out |= keys(v, prefix + k + ".")
    return out


@pytest.fixture(scope="module")
def case1_report() -> dict:
    proc = run_cli("cases/case1.yaml", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.mark.parametrize("name", MACHINES)
def test_shipped_machine_checks_and_keeps_the_json_keys(name, case1_report):
    """--check 1e-9 passes and the JSON carries case1's keys (force names per leg aside)."""
    proc = run_cli(f"cases/machines/{name}.yaml", "--format", "json", "--check", "1e-9")
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    ours, theirs = keys(report), keys(case1_report)
    named = lambda ks: {k for k in ks if not any(f in k for f in (".F_", ".f_N", "energy_shares.", "energies.", "reference."))}
    assert named(theirs) <= named(ours), sorted(named(theirs) - named(ours))
    assert report["machine"]["legs"] == [leg["type"] for leg in machine_data(name)["machine"]["legs"]]
    assert report["difference"]["max_relative"] < 1e-9


def test_2prr_ppr_description_gives_case1s_numbers(case1_report):
    """cases/machines/2prr-ppr.yaml is Example 1 as a machine: the same deflection, joint
    forces, C and K as cases/case1.yaml (the paper-specific models) to 1e-12, both models."""
    proc = run_cli("cases/machines/2prr-ppr.yaml", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    ours = json.loads(proc.stdout)
    for model in ("analytic", "fem"):
        a, b = ours["models"][model], case1_report["models"][model]
        for key in ("displacement", "compliance", "stiffness"):
            x, y = np.array(a[key]), np.array(b[key])
            assert np.max(np.abs(x - y)) <= 1e-12 * np.max(np.abs(y)), (model, key)
        forces = [a["joint_forces"][f"F_{k}"] for k in (1, 2, 3)]
        assert forces == pytest.approx([b["joint_forces"][k] for k in ("F_A", "F_B", "F_Cy")], rel=1e-12)
    q = {s["branch"]: s["q"] for s in ours["inverse_kinematics"]["solutions"]}
    for s in case1_report["inverse_kinematics"]["solutions"]:
        assert q[s["branch"]] == pytest.approx(s["q"], rel=1e-12)


@pytest.mark.parametrize("name", MACHINES)
def test_out_writes_vtk_and_figure(name, tmp_path):
    proc = run_cli(f"cases/machines/{name}.yaml", "--out", str(tmp_path), "--quiet")
    assert proc.returncode == 0, proc.stderr
    written = {p.name for p in tmp_path.iterdir()}
    for suffix in (".vtu", ".pvd", ".png", ".json", "_unit_mx.vtu"):
        assert f"{name}{suffix}" in written
    import meshio

    mesh = meshio.read(tmp_path / f"{name}.vtu")
    assert mesh.field_data or mesh.cell_data  # a real model, not an empty file
    assert np.abs(mesh.point_data["displacement"]).max() > 0


def test_workspace_map_of_a_machine(tmp_path):
    """cases/machines/3rrr_workspace.yaml: both models over the grid, the out-of-reach points
    named by their leg, the maps written."""
    proc = run_cli("cases/machines/3rrr_workspace.yaml", "--format", "json", "--check", "1e-9", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert 0 < summary["valid"] < summary["points"]
    assert (tmp_path / "3rrr_workspace_maps.png").exists()
    rows = (tmp_path / "3rrr_workspace_points.csv").read_text().splitlines()
    reasons = {line.split(",")[4] for line in rows[1:]}
    assert any(r.startswith("unreachable: leg ") and "out of reach by" in r for r in reasons), list(reasons)[:5]


def test_trajectory_of_a_machine(tmp_path):
    """A circle on the 3-PRR that leaves the workspace: valid points agree, the others name the leg."""
    data = machine_data("3prr")
    del data["pose"]
    data["trajectory"] = {"circle": {"centre": [0.0, 0.0], "radius": 0.2, "points": 36}, "phi_deg": 0.0,
                          "branch": "+++"}
    path = tmp_path / "circle.yaml"
    path.write_text(json.dumps(data))  # JSON is YAML 1.2
    proc = run_cli(str(path), "--format", "json", "--check", "1e-9", "--out", str(tmp_path / "out"))
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert 0 < summary["valid"] < summary["points"]
    assert all(bad["reason"].startswith("unreachable: leg ") for bad in summary["invalid"])
    header = (tmp_path / "out" / "circle_points.csv").read_text().splitlines()[0]
    assert "F_1_N,F_2_N,F_3_N" in header
    assert len(list((tmp_path / "out" / "circle_series").iterdir())) == summary["valid"]


def test_convergence_and_assumptions_of_a_machine(tmp_path):
    proc = run_cli("cases/machines/3rrr.yaml", "--convergence", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    study = json.loads(proc.stdout)
    assert {s["taper"] for s in study["series"]} == {"stepped", "exact"}
    data = machine_data("3rrr")
    data["detail"] = {"platform": True, "joints": "clamped"}
    path = tmp_path / "detail.yaml"
    path.write_text(json.dumps(data))
    proc = run_cli(str(path), "--format", "json")
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    labels = [v["label"] for v in report["variants"]]
    assert labels == ["as described", "platform", "joints", "platform + joints"]
    base, clamped = report["variants"][0]["fem"], report["variants"][2]["fem"]
    assert report["variants"][0]["fem_vs_analytic"] < 1e-9
    assert abs(clamped["dphi"]) < abs(base["dphi"])  # bars that also bend make the machine stiffer


def _set(data: dict, path: str, value, delete: bool = False) -> dict:
    node = data
    parts = path.replace("]", "").replace("[", ".").split(".")
    for part in parts[:-1]:
        node = node[int(part)] if part.isdigit() else node[part]
    last = parts[-1]
    if delete:
        del node[int(last) if last.isdigit() else last]
    else:
        node[int(last) if last.isdigit() else last] = value
    return data


@pytest.mark.parametrize(
    "name, path, value, message",
    [
        ("3prr", "machine.legs[1].actuated", [1, 2], r"machine\.legs\[1\]\.actuated: exactly one actuated joint per leg, got 2"),
        ("3prr", "machine.legs[0].actuated", [], r"machine\.legs\[0\]\.actuated: exactly one actuated joint per leg, got 0"),
        ("3rpr", "machine.legs[2].actuated", 1, r"machine\.legs\[2\]\.actuated: an RPR leg actuated at joint 1 is not covered"),
        ("3prr", "machine.legs[2].rail.direction", [0.0, 0.0], r"machine\.legs\[2\]\.rail\.direction: .* zero length"),
        ("3rrr", "machine.legs[1].platform", "A7", r"machine\.legs\[1\]\.platform: unknown platform point 'A7'"),
        ("3rpr", "machine.legs[0].base", "B9", r"machine\.legs\[0\]\.base: unknown ground point 'B9'"),
        ("3rpr", "machine.legs", None,
         r"machine\.legs\[0\]\.type: a machine of two legs \(a point platform\) takes PRR or RRR"),
        ("2prr-ppr", "machine.legs[2].slide", [-1.0, 0.0], r"machine\.legs\[2\]\.slide: is parallel to the rail"),
        ("3prr", "machine.legs[0].type", "RPP", r"machine\.legs\[0\]\.type: 'RPP' is not one of"),
        ("3rrr", "pose.branch", "++", r"pose\.branch: '\+\+' is not one of '\+\+\+'"),
        ("3rpr", "machine.legs[1].drive", None, r"machine\.legs\[1\]\.drive: missing"),
        ("3prr", "machine.legs[0].bar.length", 1e308, r"machine\.legs\[0\]\.bar: its compliance .* leaves double"),
        ("3prr", "machine.legs[1].drive.lead", 1e-300, r"machine\.legs\[1\]\.drive: the drive stiffness .* leaves"),
        ("3rrr", "machine.legs[2].drive", {"k_rot": 1e300, "gear_ratio": 1e10},
         r"machine\.legs\[2\]\.drive: the drive stiffness N\^2 k_rot leaves double precision"),
        ("3prr", "machine.legs[0].actuated", 2, r"machine\.legs\[0\]\.actuated: a PRR leg actuated at joint 2"),
    ],
)
def test_bad_description_names_the_key(name, path, value, message):
    data = machine_data(name)
    if path == "machine.legs" and value is None:
        data["machine"]["legs"] = data["machine"]["legs"][:2]
    elif value is None:
        _set(data, path, None, delete=True)
    else:
        _set(data, path, value)
    with pytest.raises(CaseError, match=message):
        parse_case(data)


def test_bad_description_exits_2_without_traceback(tmp_path):
    data = machine_data("3prr")
    data["machine"]["legs"][0]["actuated"] = [1, 3]
    path = tmp_path / "bad.yaml"
    path.write_text(json.dumps(data))
    proc = run_process(str(path))
    assert proc.returncode == 2
    assert "machine.legs[0].actuated" in proc.stderr and "Traceback" not in proc.stderr


def test_robot_and_machine_together_refused():
    data = machine_data("3rpr")
    data["robot"] = {"a": 0.5}
    with pytest.raises(CaseError, match="give robot .* or machine .*, not both"):
        parse_case(data)


def test_unreachable_pose_names_the_leg():
    data = machine_data("3rrr")
    data["pose"] = {"y": 0.3, "z": 0.3, "phi_deg": 0.0, "branch": "+++"}
    from compare.studies.pose import run_case
    from analytic import PoseError

    with pytest.raises(PoseError, match=r"leg \d .* out of reach by"):
        run_case(parse_case(data))


def test_numeric_point_names_are_refused_with_the_key():
    data = machine_data("3rpr")
    data["machine"]["platform"]["points"][1] = data["machine"]["platform"]["points"].pop("A1")
    with pytest.raises(CaseError, match=r"machine\.platform\.points\.1: a point's name must be text"):
        parse_case(data)


def test_bar_model_flag_refused_for_a_machine():
    proc = run_process("cases/machines/3prr.yaml", "--bar-model", "mean")
    assert proc.returncode == 2 and "--bar-model: applies to the 2PRR-PPR" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_parallel_singularity_of_a_machine_is_named():
    """A 3-RPR whose legs all point at P (radial) cannot resist a moment at phi = 0."""
    data = machine_data("3rpr")
    for k, name in enumerate(("B1", "B2", "B3")):
        a_p = np.array(data["machine"]["platform"]["points"][f"A{k + 1}"])
        data["machine"]["ground"]["points"][name] = (a_p / np.hypot(*a_p) * 0.5).tolist()
    data["pose"] = {"y": 0.0, "z": 0.0, "phi_deg": 0.0}
    from analytic import SingularPoseError
    from compare.studies.pose import run_case

    with pytest.raises(SingularPoseError, match=r"the force matrix A \(W = A F\) has .*parallel singularity of the legs"):
        run_case(parse_case(data))
