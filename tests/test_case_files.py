"""Case files: YAML 1.2 numbers, defaults, and one clear line for every bad input."""
from __future__ import annotations

import copy

import numpy as np
import pytest

from compare.casefiles.case import load_case, parse_case
from compare.casefiles.errors import CaseError
from compare.casefiles import yaml12
from conftest import CASES

BASE = yaml12.load((CASES / "case1.yaml").read_text()).data


def with_change(path: str, value=None, delete: bool = False) -> dict:
    """A copy of case1 with the key at dotted ``path`` set to ``value`` (or deleted)."""
    data = copy.deepcopy(BASE)
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node[key]
    if delete:
        del node[last]
    else:
        node[last] = value
    return data


def test_case1_loads_in_si_units():
    case = load_case(CASES / "case1.yaml")
    assert case.params.E == 200.0e9 and isinstance(case.params.E, float)
    assert case.params.k_tor == (3.0e4, 3.0e4, 3.0e4)
    assert case.pose == pytest.approx([0.15, 0.30, np.radians(20.0)])
    assert case.reference["theoretical"]["dphi"] == pytest.approx(np.radians(216.05e-6))
    assert case.fem.elements_per_bar == 8 and case.fem.taper == "exact"


def test_yaml12_numbers():
    """PyYAML alone reads 200.0e9 and 1e-6 as strings (YAML 1.1); ours reads them as floats."""
    assert yaml12.load("[200.0e9, 3.0e4, 1e-6, 2E+3, .5, -7, '2e3']").data == [2e11, 3e4, 1e-6, 2e3, 0.5, -7, "2e3"]


@pytest.mark.parametrize(
    "path, value, delete, message",
    [
        ("robot.bars.lenght", 0.8, False, r"robot\.bars\.lenght: unknown key \(did you mean 'length'\?\)"),
        ("robot.bars.length", None, True, r"robot\.bars\.length: missing \(required"),
        ("robot.bars.E", "steel", False, r"robot\.bars\.E: must be a number, got the string 'steel'"),
        ("robot.bars.E", -2e11, False, r"robot\.bars\.E: must be > 0, got -2"),
        ("robot.bars.length", 0.0, False, r"robot\.bars\.length: must be > 0"),
        ("robot.a", True, False, r"robot\.a: must be a number, got bool"),
        ("robot.bars.area", {"start": 0.00356, "end": -0.001}, False,
         r"robot\.bars\.area\.end: the law must stay > 0 along the whole bar"),
        ("robot.bars.area", {"start": 0.0, "end": 0.001}, False, r"robot\.bars\.area\.start: the law must stay > 0"),
        ("robot.bars.model", "tapred", False, r"robot\.bars\.model: 'tapred' is not one of .*did you mean 'tapered'"),
        ("robot.bars.count", 1.5, False, r"robot\.bars\.count: must be a whole number"),
        ("pose.branch", "+0", False, r"pose\.branch: '\+0' is not one of '\+\+', '--', '\+-', '-\+'"),
        ("pose.phi", 0.1, False, r"pose: give phi \(rad\) or phi_deg, not both"),
        ("pose.phi_deg", None, True, r"pose\.phi_deg: missing"),
        ("wrench.fzz", 1.0, False, r"wrench\.fzz: unknown key \(did you mean 'fz'\?\)"),
        ("robot.drives.k_tor", [1e4, 2e4], False, r"robot\.drives\.k_tor: give one value or a list of 3"),
        ("robot.platform", 0.1, False, r"robot\.platform: expected a mapping of keys, got float"),
        ("name", None, True, r"^name: missing"),
        ("fem", {"taper": "stepwise"}, False, r"fem\.taper: 'stepwise' is not one of 'exact', 'stepped'"),
        ("fem", {"elements_per_bar": 0}, False, r"fem\.elements_per_bar: must be > 0"),
    ],
)
def test_bad_case_names_the_key(path, value, delete, message):
    with pytest.raises(CaseError, match=message):
        parse_case(with_change(path, value, delete))


def test_misspelled_required_key_is_pointed_out():
    data = with_change("robot.bars.length", delete=True)
    data["robot"]["bars"]["lenght"] = 0.8
    with pytest.raises(CaseError, match=r"robot\.bars\.length: missing \(required.*found 'lenght'"):
        parse_case(data)


def test_file_errors_name_the_file(tmp_path):
    with pytest.raises(CaseError, match="no such case file"):
        load_case(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nrobot: [1, 2\n")
    with pytest.raises(CaseError, match=r"bad\.yaml:3:1: not valid YAML"):
        load_case(bad)


def test_unequal_chains_and_per_motor_stiffness():
    data = with_change("robot.bars.length", delete=True)
    data["robot"]["bars"].update(b1=0.8, b2=0.7)
    data["robot"]["drives"]["k_tor"] = [3e4, 2e4, 1e4]
    case = parse_case(data)
    assert (case.params.b1, case.params.b2) == (0.8, 0.7)
    assert case.params.k_tor == (3e4, 2e4, 1e4)


@pytest.mark.parametrize(
    "detail, message",
    [
        ({"colums": True}, r"detail\.colums: unknown key \(did you mean 'columns'\?\)"),
        ({"columns": {"E": -1.0}}, r"detail\.columns\.E: must be > 0"),
        ({"joints": "welded"}, r"detail\.joints: must be a number, got the string 'welded'"),
        ({"platform": 3}, r"detail\.platform: true, false or a mapping \{E, A, I\}"),
        ({"platform": False}, r"detail: switches nothing on"),
    ],
)
def test_bad_detail_block(detail, message):
    data = copy.deepcopy(BASE)
    data["detail"] = detail
    with pytest.raises(CaseError, match=message):
        parse_case(data)


def test_detail_sections_default_and_override():
    from analytic.structure import DEFAULT_SECTIONS

    data = copy.deepcopy(BASE)
    data["detail"] = {"columns": {"I": 1e-3}, "offsets": True, "joints": "clamped"}
    detail = parse_case(data).detail
    assert detail.offsets == DEFAULT_SECTIONS["offsets"]
    assert detail.columns.I == 1e-3 and detail.columns.A == DEFAULT_SECTIONS["columns"].A
    assert detail.joints == "clamped" and detail.relaxed == ("offsets", "columns", "joints")
