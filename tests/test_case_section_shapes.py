"""Sections a designer types in a case file (``section: {shape: ..., dimensions}``, fem.shapes):
a bar or crank given by its shape gives the numbers of the same bar given by its area and
inertia computed by hand (A and I of a rectangle, tube, circle and I section from their closed
forms, e.g. Roark's Formulas for Stress and Strain, Table A.1), and a wrong shape is refused
with its key path."""
from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest

from compare import machine_of, parse_case
from compare.casefiles import yaml12
from compare.casefiles.errors import CaseError
from conftest import CASES


def data_of(name: str) -> dict:
    return yaml12.load((CASES / name).read_text()).data


def compliance(data: dict) -> np.ndarray:
    case = parse_case(data)
    machine = machine_of(case)
    analytic = machine.analyze(case.pose)
    fem = machine.fem_batch(analytic.config)
    assert np.max(np.abs(fem.compliance - analytic.compliance)) <= 1e-9 * np.max(np.abs(analytic.compliance))
    return fem.compliance[0]


def same(a, b, rel=1e-13) -> bool:
    return np.max(np.abs(a - b)) <= rel * np.max(np.abs(b))


def test_paper_bars_as_a_rectangle():
    """The 2PRR-PPR's double bars as 20 x 30 mm rectangles (b along the out-of-plane axis, h in
    the plane): A = b h = 6e-4 m^2, I = b h^3 / 12 = 4.5e-8 m^4 per bar."""
    by_shape, by_hand = data_of("case1.yaml"), data_of("case1.yaml")
    for key in ("area", "inertia"):
        by_shape["robot"]["bars"].pop(key, None)
    by_shape["robot"]["bars"]["section"] = {"shape": "rectangle", "b": 0.02, "h": 0.03}
    by_hand["robot"]["bars"].update(area=0.02 * 0.03, inertia=0.02 * 0.03**3 / 12)
    assert same(compliance(by_shape), compliance(by_hand))


@pytest.mark.parametrize("shape, dims, A, I", [
    ("tube", {"d": 0.03, "t": 0.003}, math.pi * (0.03**2 - 0.024**2) / 4, math.pi * (0.03**4 - 0.024**4) / 64),
    ("circle", {"d": 0.02}, math.pi * 0.02**2 / 4, math.pi * 0.02**4 / 64),
])
def test_machine_bars_by_shape(shape, dims, A, I):
    """The 3-PRR's bars (cases/machines/3prr.yaml) as tubes and rods."""
    by_shape, by_hand = data_of("machines/3prr.yaml"), data_of("machines/3prr.yaml")
    for leg_shape, leg_hand in zip(by_shape["machine"]["legs"], by_hand["machine"]["legs"]):
        del leg_shape["bar"]["area"], leg_shape["bar"]["inertia"]
        leg_shape["bar"]["section"] = {"shape": shape, **dims}
        leg_hand["bar"].update(area=A, inertia=I)
    assert same(compliance(by_shape), compliance(by_hand))


def test_bending_cranks_as_an_i_section():
    """The 3-RRR's cranks (cases/machines/3rrr.yaml) as I sections b = 60, h = 100, tf = 8,
    tw = 5 mm: A = 2 b tf + (h - 2 tf) tw, I = (b h^3 - (b - tw)(h - 2 tf)^3) / 12."""
    b, h, tf, tw = 0.06, 0.1, 0.008, 0.005
    A = 2 * b * tf + (h - 2 * tf) * tw
    I = (b * h**3 - (b - tw) * (h - 2 * tf) ** 3) / 12
    by_shape, by_hand = data_of("machines/3rrr.yaml"), data_of("machines/3rrr.yaml")
    for leg_shape, leg_hand in zip(by_shape["machine"]["legs"], by_hand["machine"]["legs"]):
        del leg_shape["crank"]["area"], leg_shape["crank"]["inertia"]
        leg_shape["crank"]["section"] = {"shape": "I", "b": b, "h": h, "tf": tf, "tw": tw}
        leg_hand["crank"].update(area=A, inertia=I)
    assert same(compliance(by_shape), compliance(by_hand))


def refused(data: dict, pattern: str) -> None:
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert re.search(pattern, str(info.value)), str(info.value)


def test_a_wrong_section_is_refused_by_its_key_path():
    base = data_of("machines/3prr.yaml")
    both = copy.deepcopy(base)
    both["machine"]["legs"][1]["bar"]["section"] = {"shape": "tube", "d": 0.03, "t": 0.003}
    refused(both, r"^machine\.legs\[1\]\.bar\.area: give either section \(a shape\) or area and inertia, not both$")
    thick = copy.deepcopy(base)
    del thick["machine"]["legs"][0]["bar"]["area"], thick["machine"]["legs"][0]["bar"]["inertia"]
    thick["machine"]["legs"][0]["bar"]["section"] = {"shape": "tube", "d": 0.03, "t": 0.02}
    refused(thick, r"^machine\.legs\[0\]\.bar\.section\.t: .*0\.02")
    unknown = copy.deepcopy(thick)
    unknown["machine"]["legs"][0]["bar"]["section"] = {"shape": "hexagon", "d": 0.03}
    refused(unknown, r"^machine\.legs\[0\]\.bar\.section\.shape: must be one of .*tube.*hexagon")
    missing = data_of("case1.yaml")
    missing["robot"]["bars"].pop("area")
    refused(missing, r"^robot\.bars\.area: missing \(required; or give section: \{shape: \.\.\., dimensions\}\)")
