"""Natural modes of the lower-mobility machines (compare.studies.lower_dynamics): the FE frame's
modal solve (fem.space.modal, loop MPCs in M as in K) against the rigid platform on the
virtual-joint model's C (analytic.spatial.lower, an independent code: leg chains reduced in
closed form, no FE) on random machines of each kind, compliant and with rigid parts (the modes
of the constrained system, the rigid directions reported as rigid); a hand calculation of a
symmetric 3-PRS with rigid bars; the command line (--modes on a pose case and a map)."""
from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial.kinematics import rotation_matrices
from analytic.spatial.lower import (PRSLeg, PRSMachine, delta_chains, prs_chains, reduce_machine, solve_delta,
                                    solve_prs, solve_tricept, tricept_chains)
from compare.__main__ import main
from compare.models.lower_frame import build_lower_frame
from compare.studies import lower_dynamics
from test_lower_fem_delta import random_linear_delta, random_rotary_delta
from test_lower_fem_prs import random_poses as prs_poses
from test_lower_fem_prs import random_prs
from test_lower_fem_tricept import random_poses as tricept_poses
from test_lower_fem_tricept import random_tricept
from test_lower_case_file import CASES


@dataclass(frozen=True)
class Body:
    m: float
    J: np.ndarray
    at: np.ndarray


@dataclass(frozen=True)
class Masses:
    platform: Body
    spindle: Body | None = None

    @property
    def bodies(self):
        return [b for b in (self.platform, self.spindle) if b is not None]


@dataclass(frozen=True)
class Analysis:
    """What analytic_modes reads of a LowerAnalysis: the poses, C and the rigid wrenches."""
    poses: np.ndarray
    compliance: np.ndarray
    rigid: np.ndarray


def random_body(rng, offset: float = 0.05) -> Body:
    Q = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    return Body(rng.uniform(5.0, 20.0), Q @ np.diag(rng.uniform(0.02, 0.1, 3)) @ Q.T, rng.uniform(-offset, offset, 3))


def _machine(kind: str, rng, rigid: bool):
    """(machine, configuration at one pose, chains of, P) of a random machine of ``kind``."""
    if kind == "3-PRS":
        machine = random_prs(rng, bars=not rigid)
        config = solve_prs(machine, prs_poses(rng, 1), "---")
        return machine, config, prs_chains, config.points["P"]
    if kind in ("P-Pa", "R-Pa"):
        machine = random_linear_delta(rng, bars=not rigid) if kind == "P-Pa" else random_rotary_delta(rng, not rigid,
                                                                                                     not rigid)
        config = solve_delta(machine, [[0.01, -0.02, -0.2]] if kind == "P-Pa" else [[0.02, 0.03, -0.55]], "+++")
        return machine, config, delta_chains, config.points["P"]
    machine = random_tricept(rng, bars=not rigid, tube=not rigid)
    config = solve_tricept(machine, tricept_poses(rng, 1))
    return machine, config, tricept_chains, config.legs.points["P"]


def fe_and_analytic(kind: str, seed: int, rigid: bool):
    """Both models' frequencies at a random pose of a random machine with a platform and a
    spindle off P: (analytic (6,), FE, rigid directions k)."""
    rng = np.random.default_rng(seed)
    machine, config, chains, P = _machine(kind, rng, rigid)
    reduced = reduce_machine(chains(config), P, machine.size)
    analysis = Analysis(np.asarray(config.poses, dtype=float), reduced.compliance, reduced.rigid)
    masses = Masses(random_body(rng), random_body(rng))
    f, _, _, k = lower_dynamics.analytic_modes(analysis, masses, machine.size)
    frame = build_lower_frame(machine, config, 0, elements=int(rng.integers(1, 3)))
    lower_dynamics.add_masses(frame, masses, rotation_matrices(analysis.poses[:1, 3:])[0])
    return f[0], frame.model.modal(6, clip=True), k, frame


def _assert_same(kind, seed, rigid):
    an, modal, k, frame = fe_and_analytic(kind, seed, rigid)
    r = 6 - k
    assert np.all(np.isnan(an[r:])) and np.all(np.isfinite(an[:r]))
    fe = modal.frequencies
    assert len(fe) == r      # a rigid direction carries no mass in the FE either: r modes, said in the note
    assert np.abs(fe - an[:r]).max() < 1e-9 * an[0], (fe, an)
    return k, frame


@pytest.mark.parametrize("kind, seed, rigid", [("3-PRS", 0, True), ("P-Pa", 1, False), ("R-Pa", 2, False),
                                               ("Tricept", 3, True)])
def test_fe_equals_the_rigid_platform_on_the_virtual_joint_model_of_random_machines(kind, seed, rigid):
    """FE modal solve = the constrained rigid platform on reduce_machine's C to 1e-9 of the
    lowest frequency (measured 1e-16 .. 1e-13), platform and spindle off P with full inertia
    tensors; with rigid parts (loops closed by MPCs) the k rigid directions have no frequency in
    either model (3-PRS, Tricept: k = 3)."""
    k, frame = _assert_same(kind, seed, rigid)
    assert (k > 0) == rigid
    if rigid:
        assert frame.loops > 0       # the loop MPCs carry the mass matrix as the stiffness


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["3-PRS", "P-Pa", "R-Pa", "Tricept"])
@pytest.mark.parametrize("rigid", [False, True], ids=["compliant", "rigid parts"])
def test_fe_equals_the_analytic_modes_on_more_random_machines(kind, rigid):
    """As above on more seeds, every kind compliant and with rigid parts (a linear Delta with
    rigid rods: its rotations rigid, k = 3)."""
    for seed in range(10, 13):
        _assert_same(kind, seed, rigid)


def symmetric_prs(k: float, ra: float = 0.3, rb: float = 0.12, length: float = 0.5) -> PRSMachine:
    """Vertical rails at 120 deg on radius ``ra``, revolute axes tangential, rigid bars of
    ``length`` to spherical joints at radius ``rb``, drives ``k`` N/m."""
    legs = []
    for i in range(3):
        t = 2 * np.pi * i / 3
        c, s = np.cos(t), np.sin(t)
        legs.append(PRSLeg((ra * c, ra * s, 0.0), (0.0, 0.0, 1.0), (-s, c, 0.0), (rb * c, rb * s, 0.0), length,
                           Drive("linear", k), None))
    return PRSMachine(tuple(legs)).check()


def test_a_symmetric_3prs_with_rigid_bars_has_the_hand_frequencies_and_three_rigid_directions():
    """Hand calculation: rigid bars in the radial planes, tangential revolutes -- each leg holds
    its platform joint along the revolute axis (x, y, rz rigid) and moves its slider by the
    joint's vertical motion.  At the symmetric pose a heave dz moves every slider by dz:
    K_zz = 3 k; a roll rx about P moves joint i by y_i rx: K_rx = k sum y_i^2 = 3/2 k rb^2 (and
    ry alike); so with m and J = diag(J_t, J_t, J_z) at P, f_z = sqrt(3 k / m) / 2 pi and
    f_rx = f_ry = sqrt(1.5 k rb^2 / J_t) / 2 pi (Meirovitch's one-DOF oscillator)."""
    k, rb, m, Jt = 1.5e8, 0.12, 12.0, 0.06
    machine = symmetric_prs(k, rb=rb)
    config = solve_prs(machine, [[-0.45, 0.0, 0.0]], "+++")
    reduced = reduce_machine(prs_chains(config), config.points["P"], machine.size)
    analysis = Analysis(np.asarray(config.poses, dtype=float), reduced.compliance, reduced.rigid)
    masses = Masses(Body(m, np.diag([Jt, Jt, 0.11]), np.zeros(3)))
    f, _, _, rigid = lower_dynamics.analytic_modes(analysis, masses, machine.size)
    hand = sorted([np.sqrt(3 * k / m), np.sqrt(1.5 * k * rb**2 / Jt), np.sqrt(1.5 * k * rb**2 / Jt)])
    hand = np.array(hand) / (2 * np.pi)
    assert rigid == 3 and np.all(np.isnan(f[0, 3:]))
    np.testing.assert_allclose(f[0, :3], hand, rtol=1e-12)
    frame = build_lower_frame(machine, config, 0)
    lower_dynamics.add_masses(frame, masses, np.eye(3))
    modal = frame.model.modal(6, clip=True)
    np.testing.assert_allclose(modal.frequencies, hand, rtol=1e-9)
    assert "3 of the 6 modes asked" in modal.note


@pytest.mark.slow
def test_cli_modes_on_a_lower_mobility_pose_case(tmp_path, capsys):
    """--modes 6 on the shipped 3-PRS: the full-mobility report's keys, FE = analytic to 1e-9,
    the rigid directions 0 (its bars bend), the text table and the mode-shape VTK series."""
    out = tmp_path / "out"
    assert main([str(CASES / "machines" / "3prs.yaml"), "--modes", "6", "--format", "json", "--out", str(out),
                 "--check", "1e-9"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    for key in ("analytic", "fem", "relative_difference", "requested", "fem_note", "fem_effective_mass", "masses",
                "legs_massless", "note", "paired", "rigid_directions"):
        assert key in modes
    assert modes["rigid_directions"] == 0 and len(modes["fem"]) == 6 and max(modes["relative_difference"]) < 1e-9
    assert (out / "3prs_modes.pvd").exists() and (out / "3prs_modes_mode_06.vtu").exists()
    assert "Natural frequencies (Hz)" in (out / "3prs.txt").read_text()
    assert ",fem,f6," in (out / "3prs.csv").read_text()


@pytest.mark.slow
def test_cli_modes_on_a_rigid_3prs_prints_rigid_not_a_number(tmp_path, capsys):
    """The shipped 3-PRS with rigid bars (its bars without a section): three modes in both models,
    the rigid directions null in the JSON and "rigid" in the text, never inf or 0."""
    from compare.casefiles import yaml12

    data = yaml12.load((CASES / "machines" / "3prs.yaml").read_text()).data
    for leg in data["machine"]["legs"]:
        leg["bar"] = {"length": leg["bar"]["length"]}    # no section: a rigid bar
    path = tmp_path / "rigid.yaml"
    path.write_text(json.dumps(data))
    assert main([str(path), "--modes", "6", "--format", "json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert modes["rigid_directions"] == 3 and modes["analytic"][3:] == [None] * 3 and len(modes["fem"]) == 3
    assert len(modes["rigid_wrenches"]) == 3
    assert main([str(path), "--modes", "6"]) == 0
    text = capsys.readouterr().out
    section = text[text.index("Natural frequencies (Hz)"):]
    rows = [line.split() for line in section.splitlines() if line.strip().startswith(("4 ", "5 ", "6 "))]
    assert [r[1:3] for r in rows] == [["rigid", "rigid"]] * 3
    assert "inf" not in section.lower() and "nan" not in section.lower()


def test_cli_modes_without_masses_is_refused_by_key(tmp_path, capsys):
    source = (CASES / "machines" / "3prs.yaml").read_text()
    path = tmp_path / "bare.yaml"
    path.write_text(source[:source.index("masses:")])
    assert main([str(path), "--modes", "3"]) == 2
    err = capsys.readouterr().err
    assert "masses" in err and "Traceback" not in err


@pytest.mark.slow
def test_cli_modes_on_a_lower_mobility_map(tmp_path, capsys):
    """--modes 1 on the shipped Orthoglide map: per point f1 of both models (FE = analytic to
    1e-9), the CSV columns and the figure."""
    out = tmp_path / "out"
    assert main([str(CASES / "machines" / "orthoglide_workspace.yaml"), "--modes", "1", "--format", "json",
                 "--out", str(out), "--quiet"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert modes["max_relative_difference"] < 1e-9 and modes["lowest"]["analytic"] > 0
    assert "f1_analytic_Hz,f1_fem_Hz" in (out / "orthoglide_workspace.csv").read_text().splitlines()[0]
    assert (out / "orthoglide_workspace_modes.png").exists()
