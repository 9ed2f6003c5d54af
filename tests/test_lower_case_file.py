"""The case file of a spatial machine of lower mobility (issue 24): a ``machine:`` block of PRS,
P-Pa, R-Pa or UPS + UP legs parses into the description of analytic.spatial.lower built by
hand, its pose keys are the machine's independent coordinates, and every description or pose
that cannot be built is refused naming its key path (exit 2 on the command line)."""
from __future__ import annotations

import copy

import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial.lower import DeltaMachine, PRSMachine, TriceptMachine
from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.axes import MOBILITY_DEPENDENT_NAMES, MOBILITY_POSE_NAMES, POSE_NAMES
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from conftest import CASES


def shipped(name: str) -> dict:
    return yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data


def refused(data: dict) -> str:
    with pytest.raises(CaseError) as info:
        parse_case(data)
    return str(info.value)


def test_a_3prs_block_parses_into_the_prs_machine_of_its_values():
    """The shipped 3-PRS: each leg's rail, revolute axis, bar length and drive as written; the
    pose (z, rx_deg, ry_deg) in m and rad; the wrench's six components."""
    case = parse_case(shipped("3prs"))
    machine = case.machine.model
    assert isinstance(machine, PRSMachine) and case.machine.kind == "3-PRS"
    leg = machine.legs[1]
    assert leg.rail_origin == (-0.15, 0.259807621135, 0.0) and leg.rail == (0.0, 0.0, 1.0)
    np.testing.assert_allclose(leg.axis, (-0.866025403784, -0.5, 0.0), rtol=1e-12)
    assert leg.platform_point == (-0.06, 0.103923048454, 0.0) and leg.bar_length == 0.5
    assert leg.drive == Drive("linear", 1.5e8)
    # the bar: a 40 x 60 mm rectangle, b along local y, h along local z (the revolute axis)
    assert leg.bar.area.start == pytest.approx(0.04 * 0.06, rel=1e-15)
    assert leg.bar.Iy.start == pytest.approx(0.04 * 0.06**3 / 12, rel=1e-12)
    np.testing.assert_allclose(case.pose, [-0.45, np.radians(3.0), np.radians(-2.0)], rtol=1e-15)
    assert case.branch == "+++"
    np.testing.assert_array_equal(case.wrench, [400.0, -300.0, -1500.0, 20.0, -30.0, 15.0])


def test_delta_blocks_give_half_the_cross_bar_and_both_bars_one_section():
    """A P-Pa leg's cross_bar d is stored as the half bar h = d / 2 (the description's); both
    bars of a parallelogram carry the block's section; an R-Pa's crank keeps its axis and zero;
    a ball-screw drive is k = (2 pi / (N lead))^2 k_tor (hand calculation: 1.97392e8 N/m)."""
    ortho = parse_case(shipped("orthoglide")).machine.model
    assert isinstance(ortho, DeltaMachine) and all(leg.kind == "P-Pa" for leg in ortho.legs)
    assert ortho.legs[0].half_bar == (0.0, 0.04, 0.0) and ortho.legs[0].rod_length == 0.31
    assert ortho.legs[0].bars[0] is ortho.legs[0].bars[1]
    assert ortho.legs[2].drive.stiffness == pytest.approx((2 * np.pi / 0.02) ** 2 * 2.0e3, rel=1e-15)
    rotary = parse_case(shipped("delta")).machine.model
    leg = rotary.legs[0]
    assert leg.kind == "R-Pa" and leg.crank_length == 0.25 and leg.axis == (0.0, 1.0, 0.0)
    assert leg.crank_zero == (1.0, 0.0, 0.0) and leg.drive == Drive("rotary", 100 * 2.0e4)


def test_a_tricept_block_gives_three_ups_legs_and_the_central_tube():
    """Three UPS legs (read as a hexapod's), the UP leg's base the central joint O and its
    tube fixed ``end`` = 0.1 m above P; the pose (x, y, z) of P, no branch."""
    case = parse_case(shipped("tricept"))
    machine = case.machine.model
    assert isinstance(machine, TriceptMachine) and [leg.type for leg in machine.legs] == ["UPS"] * 3
    assert machine.centre == (0.0, 0.0, 0.0) and machine.tube_end == 0.1
    assert machine.tube.area.start == pytest.approx(np.pi * (0.12**2 - 0.1**2) / 4, rel=1e-12)
    assert case.branch == "" and case.machine.leg_types == ("UPS", "UPS", "UPS", "UP")
    np.testing.assert_array_equal(case.pose, [0.05, -0.08, -0.8])


def test_pose_names_split_the_six_coordinates_into_set_and_solved():
    """Each kind's independent and dependent coordinates are the six pose names, once each."""
    for kind in MOBILITY_POSE_NAMES:
        assert sorted(MOBILITY_POSE_NAMES[kind] + MOBILITY_DEPENDENT_NAMES[kind]) == sorted(POSE_NAMES[6])


@pytest.mark.parametrize("name, key, text", [
    ("3prs", "x", "pose.x: a 3-PRS sets z, rx, ry; x is parasitic"),
    ("3prs", "rz_deg", "pose.rz_deg: a 3-PRS sets z, rx, ry; rz is parasitic"),
    ("delta", "rx_deg", "pose.rx_deg: a Delta sets x, y, z; rx is held at 0 by the parallelograms"),
    ("tricept", "ry", "pose.ry: a Tricept sets x, y, z; ry follows from the central leg"),
    ("3prs", "phi", "pose.phi: a 3-PRS sets z, rx, ry; phi"),
])
def test_a_pose_key_the_machine_cannot_set_is_refused_naming_what_it_sets(name, key, text):
    data = shipped(name)
    data["pose"][key] = 0.01
    assert text in refused(data)


def _legs(data):
    return data["machine"]["legs"]


REFUSALS = {
    "unknown platform point": ("3prs", lambda d: _legs(d)[0].update(platform="A9"),
                               "machine.legs[0].platform: unknown platform point 'A9'"),
    "unknown ground point": ("3prs", lambda d: _legs(d)[1]["rail"].update(origin="G7"),
                             "machine.legs[1].rail.origin: unknown ground point"),
    "zero rail": ("orthoglide", lambda d: _legs(d)[2]["rail"].update(direction=[0, 0, 0]),
                  "machine.legs[2].rail.direction: the direction [0, 0, 0] has zero length"),
    "revolute along the rail": ("3prs", lambda d: _legs(d)[0]["revolute"].update(axis=[0, 1, 1]),
                                "machine.legs[0].revolute.axis: must be normal to the rail"),
    "mixed kinds": ("3prs", lambda d: _legs(d)[2].update(type="P-Pa"),
                    "machine.legs[2].type: 'P-Pa' with 'PRS' legs makes no machine the tool knows"),
    "P-Pa with R-Pa": ("delta", lambda d: _legs(d)[1].update(type="P-Pa"),
                       "machine.legs[1].type: 'P-Pa' with 'R-Pa' legs makes no machine"),
    "four PRS legs": ("3prs", lambda d: _legs(d).append(copy.deepcopy(_legs(d)[0])),
                      "machine.legs: a 3-PRS has 3 PRS legs, got 4"),
    "two central legs": ("tricept", lambda d: _legs(d).append(copy.deepcopy(_legs(d)[3])),
                         "machine.legs: a Tricept has 1 UP leg, got 2"),
    "a driven central leg": ("tricept", lambda d: _legs(d)[3].update(actuated=1),
                             "machine.legs[3].actuated: an UP leg has no actuated (the central leg is passive)"),
    "a parallelogram on a PRS": ("3prs", lambda d: _legs(d)[0].update(parallelogram={"length": 0.3}),
                                 "machine.legs[0].parallelogram: a PRS leg has no parallelogram"),
    "an R-Pa cross-bar across its crank": ("delta", lambda d: _legs(d)[0]["parallelogram"].update(
        cross_bar=[0.06, 0.0, 0.0]), "machine.legs[0].parallelogram.cross_bar: an R-Pa's cross-bar turns with"),
    "a zero cross-bar": ("orthoglide", lambda d: _legs(d)[0]["parallelogram"].update(cross_bar=[0, 0, 0]),
                         "machine.legs[0].parallelogram.cross_bar: the cross-bar has zero length"),
    "a rotary drive on a slider": ("orthoglide", lambda d: _legs(d)[0].update(drive={"k_rot": 1.0e4}),
                                   "machine.legs[0].drive.k_rot: a P-Pa leg's drive is linear"),
    "a slider's actuated revolute": ("3prs", lambda d: _legs(d)[0].update(actuated=2),
                                     "machine.legs[0].actuated: a PRS leg actuated at joint 2 is not covered"),
    "a branch of the Tricept": ("tricept", lambda d: d["pose"].update(branch="+"),
                                "pose.branch: a Tricept's UPS legs have one assembly mode each"),
    "an unknown branch": ("delta", lambda d: d["pose"].update(branch="++"), "pose.branch: '++' is not one of"),
    "reference values of a map": ("delta", lambda d: d.update(reference={"source": "a paper"},
                                                               workspace=d.pop("pose") and {}),
                                  "reference: reference values are compared in a pose report"),
    "a spec's cond(A) margin": ("tricept", lambda d: d.update(spec={"force": 100.0, "max_condition": 50.0}),
                                "spec.max_condition: not a margin of a machine of lower mobility"),
    "a cond(A) limit": ("3prs", lambda d: d.update(analysis={"max_condition": 1e4}),
                        "analysis.max_condition: not used by a machine of lower mobility"),
    "the legs' masses": ("3prs", lambda d: d["masses"].update(bar_density=7850.0),
                         "masses.bar_density: the legs of a 3-PRS are massless in both models yet"),
    "a negative tube end": ("tricept", lambda d: _legs(d)[3]["tube"].update(end=-0.1),
                            "machine.legs[3].tube.end: must be >= 0"),
}


@pytest.mark.parametrize("what", REFUSALS)
def test_a_description_that_cannot_be_built_is_refused_by_key_path(what):
    name, change, text = REFUSALS[what]
    data = shipped(name)
    change(data)
    assert text in refused(data)


def test_cli_refuses_a_bad_lower_case_with_exit_2_one_line_and_nothing_written(tmp_path, capsys):
    """Exit 2, the file:line:column and key path on one line, no traceback, no --out folder."""
    text = (CASES / "machines" / "3prs.yaml").read_text().replace("platform: A2", "platform: A7")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "machine.legs[1].platform: unknown platform point 'A7'" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


@pytest.mark.parametrize("name, old, new, text", [
    ("delta", "z: -0.55", "z: -1.5", "pose #0 (x = 0.03 m, y = -0.02 m, z = -1.5 m): leg 1: out of reach"),
    # leg 1's rod (0.31 m) normal to its rail x at y = 0.31 m: the slider's two roots meet
    ("orthoglide", "pose: {x: 0.03, y: -0.02, z: 0.01", "pose: {x: 0.0, y: 0.31, z: 0.0",
     "pose #0 (x = 0 m, y = 0.31 m, z = 0 m): leg 1: serial singularity: its rod is normal to its rail"),
])
def test_cli_names_a_pose_it_cannot_evaluate_with_exit_2(tmp_path, capsys, name, old, new, text):
    """A pose out of reach or at a serial singularity: the leg and why, exit 2, no traceback."""
    source = (CASES / "machines" / f"{name}.yaml").read_text()
    assert old in source
    path = tmp_path / "bad.yaml"
    path.write_text(source.replace(old, new))
    assert main([str(path)]) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err


def test_a_design_study_of_a_lower_mobility_machine_parses_and_names_a_missing_key_path():
    """A design over the Orthoglide (tests/test_lower_design.py runs them): its rods' diameter is
    a parameter; the hexapod's tube key path, which it lacks, is refused by its key path."""
    from compare.studies.design.spec import parse_design

    design = yaml12.load((CASES / "design_6ups.yaml").read_text()).data
    design["base"] = shipped("orthoglide")
    with pytest.raises(CaseError, match=r"^parameters\.tube_d\.keys\[0\]: machine\.legs\[0\]\.bar\.section\.d: "):
        parse_design(copy.deepcopy(design), None)
    design["parameters"] = {"rod_d": {"key": "machine.legs[*].parallelogram.section.d", "values": [0.02, 0.03]}}
    design["objectives"] = {"min_k_trans_min_fem": "max"}
    design.pop("pareto")
    study = parse_design(design, None)
    assert (study.lower, len(study.ids), study.masses) == ("Delta", 2, False)
