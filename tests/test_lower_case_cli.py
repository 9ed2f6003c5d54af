"""The command line on the shipped machines of lower mobility (issue 24): each runs with
``--check 1e-9`` (FE = analytic in all six directions), its JSON report carries the 6x6 C and K
of both models, the blocks in the actuated and constrained directions and the parasitic
coordinates, the blocks equal the hand calculations of each leg, and rigid parts are reported
as rigid directions (K absent), not as a number."""
from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from compare.__main__ import main
from conftest import CASES
from test_spatial_indices import rotation  # R = Rz Ry Rx written out (docs/spatial-machines.md)

MACHINES = ("3prs", "delta", "orthoglide", "tricept")


def run_json(path, *flags: str) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main([str(path), "--format", "json", "--quiet", *flags]) == 0
    return json.loads(out.getvalue())


@pytest.fixture(scope="module")
def reports() -> dict:
    """Each shipped machine's JSON report, run once for the tests of this file."""
    return {name: run_json(CASES / "machines" / f"{name}.yaml") for name in MACHINES}


@pytest.mark.parametrize("name", MACHINES)
def test_every_shipped_machine_has_fe_equal_to_analytic_to_1e_9_in_all_six_directions(name, reports):
    difference = reports[name]["difference"]
    assert difference["max_relative"] < 1e-9 and max(difference["relative"]["displacement"]) < 1e-9
    assert difference["relative"]["compliance"] < 1e-9 and difference["relative"]["stiffness"] < 1e-9


def test_check_passes_at_1e_9_and_fails_below_rounding(capsys):
    """--check 1e-9: exit 0; --check 1e-20 (below any rounding): exit 1, said on stderr."""
    path = str(CASES / "machines" / "orthoglide.yaml")
    assert main([path, "--check", "1e-9", "--quiet"]) == 0
    assert "FE = analytic to" in capsys.readouterr().out
    assert main([path, "--check", "1e-20", "--quiet"]) == 1
    assert "check failed: FE and analytic differ by" in capsys.readouterr().err


def test_the_json_report_has_both_models_six_by_six_and_their_blocks(reports):
    r = reports["tricept"]
    assert list(r["pose"]) == ["x", "y", "z"] and list(r["parasitic"]) == ["rx", "ry", "rz"]
    assert list(r["pose_solved"]) == ["x", "y", "z", "rx", "ry", "rz"]
    assert list(r["wrench"]) == ["fx", "fy", "fz", "mx", "my", "mz"]
    for model in ("analytic", "fem"):
        m = r["models"][model]
        assert np.shape(m["compliance"]) == (6, 6) and np.shape(m["stiffness"]) == (6, 6)
        assert len(m["displacement"]) == 6 and m["rigid_wrenches"] == []
        assert set(m["blocks"]) == {"C_s", "C_actuated", "C_constrained", "K_actuated", "K_constrained"}
        assert len(m["leg_deflection"]["actuated"]) == 3 and len(m["leg_deflection"]["constrained"]) == 3
    assert r["difference"]["max_relative"] < 1e-9
    assert r["machine"]["kind"] == "Tricept" and r["machine"]["legs"] == ["UPS", "UPS", "UPS", "UP"]
    assert r["self_weight"]["analytic"] == pytest.approx(r["self_weight"]["fem"], rel=1e-9, abs=1e-15)


def test_3prs_blocks_are_its_legs_drive_bar_and_bending_by_hand(reports):
    """Leg k of the shipped 3-PRS under its unit wrenches (hand calculation): along its bar
    (u . e)^2 / k + L / (E A); along its revolute axis the cantilever L^3 / (3 E Iy) +
    L / (kappa G A), kappa = 10 (1 + nu) / (12 + 11 nu) of a rectangle (Cowper, J. Appl. Mech.
    33 (1966) 335) at the section's nu = 0.3 (a shape's default); the blocks diagonal (the legs
    do not couple)."""
    r = reports["3prs"]
    E, G, k, L, b, h = 210e9, 81e9, 1.5e8, 0.5, 0.04, 0.06
    A, Iy, nu = b * h, b * h**3 / 12, 0.3
    p = r["pose_solved"]
    R = rotation(p["rx"], p["ry"], p["rz"])
    P = np.array([p["x"], p["y"], p["z"]])
    actuated = []
    for j, q in enumerate(r["inverse_kinematics"]["q"]):
        angle = 2 * np.pi * j / 3
        G_k, b_k = 0.3 * np.array([np.cos(angle), np.sin(angle), 0.0]), 0.12 * np.array([np.cos(angle), np.sin(angle), 0])
        u = (P + R @ b_k - (G_k + q * np.array([0.0, 0.0, 1.0]))) / L
        actuated.append(u[2] ** 2 / k + L / (E * A))
    constrained = L**3 / (3 * E * Iy) + L / (10 * (1 + nu) / (12 + 11 * nu) * G * A)
    for model in ("analytic", "fem"):
        blocks = r["models"][model]["blocks"]
        np.testing.assert_allclose(blocks["C_actuated"], np.diag(actuated), rtol=0, atol=1e-9 * max(actuated))
        np.testing.assert_allclose(blocks["C_constrained"], constrained * np.eye(3), rtol=0, atol=1e-9 * constrained)
    assert set(r["parasitic"]) == {"x", "y", "rz"} and abs(r["parasitic"]["rz"]) > 1e-4


def test_orthoglide_blocks_are_its_parallelograms_by_hand(reports):
    """Each P-Pa leg (hand calculation, two bars of k_b = E A / L): along its bars
    (u . e)^2 / k + 1 / (2 k_b); about its parallelogram's normal the couple 2 / (k_b D^2),
    D = |d x u| the distance between the bars' lines (Pashkevich, Chablat, Wenger, Mech. Mach.
    Theory 44 (2009) 966-982, the Orthoglide's parallelograms); rx = ry = rz = 0."""
    r = reports["orthoglide"]
    E, L, d, t = 70e9, 0.31, 0.025, 0.002
    kb = E * np.pi * (d**2 - (d - 2 * t) ** 2) / 4 / L
    k = (2 * np.pi / 0.02) ** 2 * 2.0e3
    P = np.array([r["pose_solved"][c] for c in "xyz"])
    actuated, constrained = [], []
    for j, q in enumerate(r["inverse_kinematics"]["q"]):
        e, cross = np.eye(3)[j], 0.08 * np.eye(3)[(j + 1) % 3]
        u = (P + 0.04 * e - (-0.5 * e + q * e)) / L
        actuated.append((u @ e) ** 2 / k + 1 / (2 * kb))
        constrained.append(2 / (kb * np.linalg.norm(np.cross(cross, u)) ** 2))
    for model in ("analytic", "fem"):
        blocks = r["models"][model]["blocks"]
        np.testing.assert_allclose(blocks["C_actuated"], np.diag(actuated), rtol=0, atol=1e-9 * max(actuated))
        np.testing.assert_allclose(blocks["C_constrained"], np.diag(constrained), rtol=0,
                                   atol=1e-9 * max(constrained))
    assert r["parasitic"] == {"rx": 0.0, "ry": 0.0, "rz": 0.0}


def test_rigid_bars_are_reported_as_rigid_directions_not_a_stiffness(tmp_path):
    """The rigid-link limit of the 3-PRS (bars without a section): the constraint forces along
    the revolute axes are carried rigidly -- three rigid wrenches, K not reported (null), the
    constrained block 0 -- and the actuated block is the drives' alone, (u . e)^2 / k
    (Gosselin's K = J^T diag(k) J in the leg coordinates)."""
    text = (CASES / "machines" / "3prs.yaml").read_text()
    path = tmp_path / "rigid.yaml"
    path.write_text(text.replace("bar: {length: 0.5, E: 210.0e9, G: 81.0e9, section: {shape: rectangle, b: 0.04, "
                                 "h: 0.06}}", "bar: {length: 0.5}"))
    r = run_json(path, "--check", "1e-9")
    an = r["models"]["analytic"]
    assert an["stiffness"] is None and len(an["rigid_wrenches"]) == 3
    assert r["models"]["fem"]["stiffness"] is None and len(r["models"]["fem"]["rigid_wrenches"]) == 3
    assert np.abs(an["blocks"]["C_constrained"]).max() < 1e-12 * np.abs(an["blocks"]["C_actuated"]).max()
    p = r["pose_solved"]
    R, P = rotation(p["rx"], p["ry"], p["rz"]), np.array([p["x"], p["y"], p["z"]])
    expected = []
    for j, q in enumerate(r["inverse_kinematics"]["q"]):
        c, s = np.cos(2 * np.pi * j / 3), np.sin(2 * np.pi * j / 3)
        u = (P + R @ (0.12 * np.array([c, s, 0.0])) - (0.3 * np.array([c, s, 0.0]) + [0.0, 0.0, q])) / 0.5
        expected.append(u[2] ** 2 / 1.5e8)
    np.testing.assert_allclose(an["blocks"]["C_actuated"], np.diag(expected), rtol=0, atol=1e-12 * max(expected))
    assert r["difference"]["relative"]["stiffness"] is None


@pytest.mark.parametrize("render, needle", [("render_text", "Blocks in the leg coordinates"),
                                             ("render_markdown", "**C at P, fem"),
                                             ("render_csv", "Orthoglide,fem,C_rz_mz,")])
def test_every_format_renders_the_report(reports, render, needle):
    """Text, Markdown and CSV from the JSON dict (every rendering is made from it)."""
    from compare.studies import lower_report

    assert needle in getattr(lower_report, render)(reports["orthoglide"])


def test_out_writes_the_reports_and_the_fe_frames_vtk(capsys, tmp_path):
    """--out: the four report files, the wrench's .vtu, one per unit wrench, the .pvd and the figure."""
    assert main([str(CASES / "machines" / "orthoglide.yaml"), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert {f"orthoglide.{s}" for s in ("txt", "json", "csv", "md", "vtu", "pvd", "png")} <= names
    assert {f"orthoglide_unit_{c}.vtu" for c in ("fx", "fy", "fz", "mx", "my", "mz")} <= names
