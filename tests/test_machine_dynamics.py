"""The machine's natural frequencies (``masses`` block, ``--modes``): with massless legs the FE
model has the analytic model's inertia -- the rigid platform on the stiffness at P -- so the two
agree to 1e-9 (they share no code: eig(M_p^-1 K) of the Castigliano K against fem.modal on the
frame); the rigid-body mass matrix by the parallel-axis theorem; the legs' masses lower the
lowest frequency; bad mass blocks are refused by key."""
from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.studies.dynamics import Masses, analytic_frequencies, fem_modes, rigid_body_mass
from compare.casefiles.errors import CaseError
from compare.studies.pose import run_case
from conftest import CASES
from test_cli import run_cli


def with_masses(name: str, masses: dict, pose=None) -> dict:
    data = copy.deepcopy(yaml12.load((CASES / name).read_text()).data)
    data["masses"] = masses
    if pose is not None:
        data["pose"] = pose
    return data


PLATFORM = {"platform": {"m": 20.0, "J": 0.15}, "spindle": {"m": 12.0, "J": 0.03, "at": [0.02, -0.05]}}


def test_rigid_body_mass_by_the_parallel_axis_theorem():
    """A point mass m at r (turned by phi): kinetic energy m |v_P + omega x r|^2 / 2."""
    M = rigid_body_mass(Masses(spindle=(3.0, 0.5, (0.1, 0.2))), np.radians(30.0))
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    r = np.array([c * 0.1 - s * 0.2, s * 0.1 + c * 0.2])
    G = np.array([[1, 0, -r[1]], [0, 1, r[0]]])  # velocity of the mass from (v_y, v_z, omega)
    expected = 3.0 * G.T @ G + np.diag([0, 0, 0.5])
    assert M == pytest.approx(expected, rel=1e-14, abs=1e-15)


@pytest.mark.parametrize("name, pose", [
    ("case1.yaml", None),
    ("machines/3rrr.yaml", None),
    ("machines/3prr.yaml", {"y": -0.03, "z": 0.02, "phi_deg": -4.0, "branch": "+++"}),
    ("machines/2prr-ppr.yaml", {"y": -0.1, "z": 0.45, "phi_deg": 10.0, "branch": "+-"}),
])
def test_massless_legs_fem_equals_the_rigid_platform_on_k(name, pose):
    case = parse_case(with_masses(name, PLATFORM, pose))
    result = run_case(case, views=False)
    an = analytic_frequencies(result.analytic.stiffness, case.masses, result.analytic.config.poses[:, 2])[0]
    modal, _ = fem_modes(case, result.analytic.config, case.masses, 3)
    assert modal.frequencies == pytest.approx(an, rel=1e-9)


def test_leg_masses_lower_the_lowest_frequency_and_the_report_says_so(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(json.dumps(with_masses("case1.yaml", dict(PLATFORM, carriages={"m": 4.0}, bar_density=7850.0))))
    proc = run_cli(str(path), "--modes", "4", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    modes = json.loads(proc.stdout)["modes"]
    assert len(modes["fem"]) == 4 and len(modes["analytic"]) == 3
    assert modes["fem"][0] < modes["analytic"][0]
    assert not modes["legs_massless"]
    w = modes["self_weight"]
    assert w["fem"][1] < w["analytic"][1] < 0       # heavier with the legs' weight, downwards
    text = run_cli(str(path), "--modes", "2").stdout
    assert "Natural frequencies (Hz)" in text and "own weight" in text
    assert max(len(line) for line in text.splitlines()) <= 100


def test_lowest_frequency_along_a_trajectory_and_its_csv(tmp_path):
    data = with_masses("example2.yaml", PLATFORM)
    data["trajectory"]["circle"]["points"] = 8
    path = tmp_path / "t.yaml"
    path.write_text(json.dumps(data))
    proc = run_cli(str(path), "--modes", "1", "--format", "json", "--out", str(tmp_path / "out"), "--quiet")
    assert proc.returncode == 0, proc.stderr
    modes = json.loads(proc.stdout)["modes"]
    assert np.allclose(modes["fem"], modes["analytic"], rtol=1e-9)
    header = (tmp_path / "out" / "t_points.csv").read_text().splitlines()[0]
    assert header.endswith("f1_analytic_Hz,f1_fem_Hz")
    assert (tmp_path / "out" / "t_modes.png").exists()


@pytest.mark.parametrize("masses, message", [
    ({"spindle": {"m": -1.0}}, r"masses\.spindle\.m: must be > 0"),
    ({"carriages": 2.0}, r"masses: the machine's modes need the moving platform's mass"),
    ({"platform": {"m": 10.0}, "carriages": 2.0, "carriage": 2.0}, r"masses: give carriages or carriage, not both"),
    ({"platform": {"m": 10.0}, "spindle": {"m": 1.0, "at": "Q"}}, r"masses\.spindle\.at: unknown platform point 'Q'"),
    ({"platform": {"m": 10.0}, "crank_density": 7800.0}, r"masses\.crank_density: only a machine with bending cranks"),
    ({"platform": {"m": 10.0, "mass": 3}}, r"masses\.platform\.mass: unknown key"),
    ({"platform": {"m": 10.0}, "gravity": [0.0]}, r"masses\.gravity: must be \[g_y, g_z\]"),
])
def test_bad_masses_are_refused_by_key(masses, message):
    with pytest.raises(CaseError, match=message):
        parse_case(with_masses("case1.yaml", masses))


def test_modes_need_a_masses_block():
    proc = run_cli("cases/case1.yaml", "--modes", "3")
    assert proc.returncode == 2 and "--modes: the case has no masses block" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_the_report_gives_the_self_weight_whenever_masses_are_given():
    """cases/modes.yaml without --modes: P sinks under the machine's weight, more in the FE model
    (it weighs the bars and carriages too); the analytic model's is C times the weight wrench."""
    proc = run_cli("cases/modes.yaml", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    w = report["self_weight"]
    C = np.array(report["models"]["analytic"]["compliance"])
    assert w["analytic"] == pytest.approx(C @ np.array(w["wrench_of_the_platform_weight"]), rel=1e-12)
    assert w["wrench_of_the_platform_weight"][1] == pytest.approx(-(20.0 + 12.0) * 9.81)
    assert w["fem"][1] < w["analytic"][1] < 0
