"""The case file of a spatial machine (issue 23): a ``machine:`` block with points [x, y, z] or
UPS, PUS, RUS legs parses into the SpatialMachine built by hand, its pose and wrench of six are
read in SI units, and every description that cannot be built is refused naming its key path."""
from __future__ import annotations

import copy
import dataclasses
import math
import re

import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.parts import Drive
from analytic.spatial import SpaceBar, SpatialLeg, SpatialMachine, Universal
from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.case import Spec, case_size, parse_case
from compare.casefiles.errors import CaseError
from conftest import CASES

# A hexapod: platform points on a circle of 0.1 m, ground points on one of 0.2 m (example
# values); leg 1 vertical from B1 = (0.1, 0, 0) to A1 = (0.1, 0, 0) at z = 0.
PLATFORM = {"A1": [0.1, 0.0, 0.0], "A2": [0.0, 0.1, 0.0], "A3": [-0.1, 0.0, 0.0], "A4": [0.0, -0.1, 0.0],
            "A5": [0.05, 0.05, 0.0], "A6": [-0.05, -0.05, 0.0]}
GROUND = {"B1": [0.1, 0.0, 0.0], "B2": [-0.2, 0.0, 0.0], "B3": [0.0, 0.2, 0.0], "B4": [0.0, -0.2, 0.0],
          "B5": [0.2, 0.2, 0.0], "B6": [-0.2, -0.2, 0.0]}


def hexapod() -> dict:
    legs = [{"type": "UPS", "actuated": 2, "base": f"B{k}", "platform": f"A{k}", "drive": {"k": 1.0e7}}
            for k in range(1, 7)]
    legs[1]["drive"] = {"lead": 0.005, "gear_ratio": 2.0, "k_tor": 1000.0}
    legs[2]["bar"] = {"E": 2.1e11, "G": 8.0e10, "section": {"shape": "circle", "d": 0.02}, "count": 2}
    legs[3]["universal"] = {"axis": [0, 3, 4], "normal": [1, 0, 0], "limit_deg": 45.0}
    legs[4]["base"] = [0.2, 0.2, 0.0]
    legs[5]["bar"] = {"E": 7.0e10, "area": {"start": 2.0e-4, "end": 1.0e-4}, "Iy": 1.0e-8, "J": 3.0e-8}
    legs[5]["name"] = "sixth"
    return {"name": "a hexapod", "machine": {"name": "hexapod", "platform": {"points": copy.deepcopy(PLATFORM)},
                                            "ground": {"points": copy.deepcopy(GROUND)}, "legs": legs},
            "pose": {"x": 0.0, "y": 0.0, "z": 0.3, "rx_deg": 0.0, "ry_deg": 0.0, "rz_deg": 0.0},
            "wrench": {"fx": 10.0, "fz": -100.0, "mz": 3.0}}


def mixed() -> dict:
    """Two UPS, two PUS (vertical rails), two RUS legs."""
    data = hexapod()
    legs = data["machine"]["legs"]
    legs[2:] = [
        {"type": "PUS", "actuated": 1, "platform": "A3", "rail": {"origin": "B3", "direction": [0, 0, 2]},
         "offset": [0.01, 0.0, 0.0], "bar": {"length": 0.3, "E": 2.1e11, "area": 1.0e-4}, "drive": {"k": 5.0e7}},
        {"type": "PUS", "actuated": [1], "platform": "A4", "rail": {"origin": [0.0, -0.2, 0.0], "direction": [0, 0, 1]},
         "bar": {"length": 0.3}, "drive": {"k": 5.0e7}},
        {"type": "RUS", "actuated": 1, "platform": "A5", "base": "B5",
         "crank": {"length": 0.05, "axis": [0, 3, 4], "zero": [1, 0, 0], "E": 2.1e11, "area": 1.0e-4, "Iy": 1.0e-9,
                   "Iz": 2.0e-9, "J": 3.0e-9},
         "bar": {"length": 0.3, "E": 2.1e11, "area": 1.0e-4}, "drive": {"k_rot": 1.0e4, "gear_ratio": 10.0}},
        {"type": "RUS", "actuated": 1, "platform": "A6", "base": "B6", "crank": {"length": 0.05, "axis": [2, 0, 0]},
         "bar": {"length": 0.3}, "drive": {"k_rot": 1.0e4}},
    ]
    data["pose"]["branch"] = "+-+-"
    return data


def poseless() -> dict:
    """The hexapod without its pose (for a trajectory or a map instead)."""
    data = hexapod()
    del data["pose"]
    return data


def tangent(b) -> tuple:
    """z x b / |z x b|: the documented default first axis of a UPS or PUS leg's universal joint."""
    t = np.array([-b[1], b[0], 0.0])
    return tuple(t / np.linalg.norm(t))


def same(a, b, path="") -> None:
    """a == b, floats to 1e-14 relative, naming where they differ."""
    if dataclasses.is_dataclass(a):
        assert type(a) is type(b), path
        for f in dataclasses.fields(a):
            same(getattr(a, f.name), getattr(b, f.name), f"{path}.{f.name}")
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            same(a[k], b[k], f"{path}[{k}]")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-14, abs_tol=1e-300), (path, a, b)
    else:
        assert a == b, (path, a, b)


def uniform(v: float) -> LinearLaw:
    return LinearLaw(v, v)


def test_parsed_hexapod_equals_the_hand_built_machine():
    """Hand values: ball screw k = (2 pi / (N l_b))^2 k_tor (docs/case-files.md); a solid
    circle A = pi d^2 / 4, I = pi d^4 / 64, J = pi d^4 / 32, shear area 6 (1 + nu) / (7 + 6 nu) A at
    nu = 0.3 (Cowper 1966); (0, 3, 4) / 5 = (0, 0.6, 0.8); the default universal axis z x b / |z x b|."""
    d = 0.02
    A, I = math.pi * d**2 / 4, math.pi * d**4 / 64
    k_shear = 6 * 1.3 / (7 + 6 * 0.3)
    points = {name: tuple(v) for name, v in PLATFORM.items()}
    ground = {name: tuple(v) for name, v in GROUND.items()}
    legs = [SpatialLeg("UPS", f"A{k}", ground[f"B{k}"], Universal(tangent(ground[f"B{k}"])), drive=Drive("linear", 1.0e7))
            for k in range(1, 7)]
    legs[1] = dataclasses.replace(legs[1], drive=Drive("linear", (2 * math.pi / (2.0 * 0.005)) ** 2 * 1000.0))
    legs[2] = dataclasses.replace(legs[2], bar=SpaceBar(2.1e11, uniform(A), 8.0e10, uniform(I), uniform(I),
                                                        uniform(2 * I), 2, (k_shear * A, k_shear * A)))
    legs[3] = dataclasses.replace(legs[3], universal=Universal((0.0, 0.6, 0.8), (1.0, 0.0, 0.0), math.pi / 4))
    legs[5] = dataclasses.replace(legs[5], name="sixth",
                                  bar=SpaceBar(7.0e10, LinearLaw(2.0e-4, 1.0e-4), None, uniform(1.0e-8), None,
                                               uniform(3.0e-8)))
    expected = SpatialMachine(tuple(legs), {"P": (0.0, 0.0, 0.0), **points}, ground, "hexapod")
    case = parse_case(hexapod())
    same(case.machine, expected)
    assert case.spatial and case.params is None and case.branch == ""
    assert case.force_names == tuple(f"F_{k}" for k in range(1, 7))


def test_parsed_pus_and_rus_legs_equal_the_hand_built_legs():
    """Hand values: rails and axes normalized ((0, 0, 2) -> (0, 0, 1), (0, 3, 4) -> (0, 0.6, 0.8)),
    the default crank zero of axis x is y and an RUS leg's default universal axis its crank axis
    (analytic.spatial.description), a rotary drive N^2 k_rot; rods and cranks without E rigid."""
    case = parse_case(mixed())
    legs = case.machine.legs
    rail3 = SpatialLeg("PUS", "A3", (0.0, 0.2, 0.0), Universal(tangent((0.0, 0.2, 0.0))), rail=(0.0, 0.0, 1.0),
                       offset=(0.01, 0.0, 0.0), rod_length=0.3, drive=Drive("linear", 5.0e7),
                       bar=SpaceBar(2.1e11, uniform(1.0e-4)))
    rail4 = SpatialLeg("PUS", "A4", (0.0, -0.2, 0.0), Universal(tangent((0.0, -0.2, 0.0))), rail=(0.0, 0.0, 1.0),
                       rod_length=0.3, drive=Drive("linear", 5.0e7))
    crank5 = SpatialLeg("RUS", "A5", (0.2, 0.2, 0.0), Universal((0.0, 0.6, 0.8)), axis=(0.0, 0.6, 0.8),
                        crank_zero=(1.0, 0.0, 0.0), crank_length=0.05, rod_length=0.3,
                        drive=Drive("rotary", 100.0 * 1.0e4), bar=SpaceBar(2.1e11, uniform(1.0e-4)),
                        crank=SpaceBar(2.1e11, uniform(1.0e-4), None, uniform(1.0e-9), uniform(2.0e-9), uniform(3.0e-9)))
    crank6 = SpatialLeg("RUS", "A6", (-0.2, -0.2, 0.0), Universal((1.0, 0.0, 0.0)), axis=(1.0, 0.0, 0.0),
                        crank_zero=(0.0, 1.0, 0.0), crank_length=0.05, rod_length=0.3, drive=Drive("rotary", 1.0e4))
    same(legs[2:], (rail3, rail4, crank5, crank6))
    assert case.branch == "+-+-" and case.machine.branches[0] == "++++"


def test_spatial_pose_and_wrench_in_si_units():
    """rx_deg 30 = pi / 6 rad; rx, ry, rz in rad read as given; an absent angle or wrench
    component is 0; the wrench in the order (fx, fy, fz, mx, my, mz)."""
    data = hexapod()
    data["pose"] = {"x": 0.01, "y": -0.02, "z": 0.3, "rx_deg": 30.0, "ry": 0.1}
    case = parse_case(data)
    assert case.pose.shape == (6,) and case.study.poses.shape == (1, 6)
    np.testing.assert_allclose(case.pose, [0.01, -0.02, 0.3, math.pi / 6, 0.1, 0.0], rtol=1e-15)
    np.testing.assert_array_equal(case.wrench, [10.0, 0.0, -100.0, 0.0, 0.0, 3.0])


def test_spatial_spec_defaults_are_the_wrench_magnitudes():
    """|f| = |(3, 0, 4)| = 5 N and |m| = |(0, 12, 5)| = 13 N m of a spatial wrench (not its third
    component as the moment)."""
    data = hexapod()
    data["wrench"] = {"fx": 3.0, "fz": 4.0, "my": 12.0, "mz": 5.0}
    data["spec"] = {"max_deflection": 1e-4}
    case = parse_case(data)
    assert (case.spec.force, case.spec.moment) == (5.0, 13.0)
    default = Spec.from_wrench(case.wrench)
    assert (default.force, default.moment) == (5.0, 13.0)


def test_spatial_machine_size_is_the_farthest_point():
    """The farthest ground point of the hexapod is B5 = (0.2, 0.2, 0): 0.2 sqrt 2 m."""
    case = parse_case(hexapod())
    assert case_size(None, case.machine) == pytest.approx(0.2 * math.sqrt(2), rel=1e-15)


def test_directions_normalize_tiny_and_huge_components():
    """(0, 1e-300, 0) and (1e308, 0, 1e308) normalize to (0, 1, 0) and (1, 1, 0)/sqrt 2 -- no
    underflow or overflow to a zero length."""
    data = mixed()
    data["machine"]["legs"][2]["rail"]["direction"] = [0.0, 1e-300, 0.0]
    data["machine"]["legs"][3]["rail"]["direction"] = [1e308, 0.0, 1e308]
    legs = parse_case(data).machine.legs
    assert legs[2].rail == (0.0, 1.0, 0.0)
    np.testing.assert_allclose(legs[3].rail, [math.sqrt(0.5), 0.0, math.sqrt(0.5)], rtol=1e-15)


def test_spatial_trajectory_of_listed_poses():
    """trajectory.poses: each {x, y, z, rx_deg ...} read as a pose, in order; 90 deg = pi / 2 rad."""
    data = poseless()
    data["trajectory"] = {"poses": [{"x": 0.0, "y": 0.0, "z": 0.3}, {"x": 0.01, "y": 0.0, "z": 0.3, "rz_deg": 90.0}]}
    case = parse_case(data)
    assert case.pose is None and case.study.kind == "trajectory"
    np.testing.assert_array_equal(case.study.poses, [[0, 0, 0.3, 0, 0, 0], [0.01, 0, 0.3, 0, 0, math.pi / 2]])


def _set(data: dict, path: str, value) -> dict:
    """data with the value at a dotted key path (``machine.legs.0.base``); ``DELETE`` removes it."""
    data = copy.deepcopy(data)
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    if value is DELETE:
        del node[int(last) if isinstance(node, list) else last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return data


DELETE = object()
LEG0, PUS, RUS = "machine.legs.0", "machine.legs.2", "machine.legs.4"

REFUSALS = [
    # (base, change path, value, key path named, message pattern)
    (hexapod, "machine.legs", [hexapod()["machine"]["legs"][0]] * 5, "machine.legs", r"needs 6 legs .* got 5"),
    (hexapod, "machine.legs", [hexapod()["machine"]["legs"][0]] * 7, "machine.legs", r"needs 6 legs .* got 7"),
    (hexapod, f"{LEG0}.actuated", [1, 2], "machine.legs[0].actuated", r"exactly one actuated joint per leg, got 2"),
    (hexapod, f"{LEG0}.actuated", 1, "machine.legs[0].actuated", r"a UPS leg actuated at joint 1 is not covered"),
    (mixed, f"{RUS}.actuated", 2, "machine.legs[4].actuated", r"an RUS leg .* drives the crank's revolute \(1\)"),
    (hexapod, f"{LEG0}.type", "UPU", "machine.legs[0].type", r"'UPU' is not one of 'UPS', 'PUS', 'RUS'"),
    (hexapod, f"{LEG0}.base", "B9", "machine.legs[0].base", r"unknown ground point 'B9'"),
    (hexapod, f"{LEG0}.base", [0.1, 0.2], "machine.legs[0].base", r"must be a point \[x, y, z\] in m"),
    (hexapod, f"{LEG0}.platform", "A9", "machine.legs[0].platform", r"unknown platform point 'A9'"),
    (mixed, f"{PUS}.rail.origin", "G1", "machine.legs[2].rail.origin", r"unknown ground point 'G1'"),
    (mixed, f"{PUS}.rail.direction", [0, 0, 0], "machine.legs[2].rail.direction",
     r"the direction \[0, 0, 0\] has zero length"),
    (mixed, f"{PUS}.rail.direction", [0, 1], "machine.legs[2].rail.direction", r"a direction \[dx, dy, dz\]"),
    (mixed, f"{PUS}.offset", [0, 1], "machine.legs[2].offset", r"an offset \[x, y, z\] in m"),
    (mixed, f"{RUS}.crank.axis", [0.0, 0.0, 0.0], "machine.legs[4].crank.axis", r"has zero length"),
    (mixed, f"{RUS}.crank.zero", [0, 0, 1], "machine.legs[4].crank.zero",
     r"must be normal to the crank axis .*make 36\.8698\d* deg"),
    (mixed, f"{RUS}.crank.count", 2, "machine.legs[4].crank.count", r"a crank is one link"),
    (mixed, f"{RUS}.crank.length", -0.05, "machine.legs[4].crank.length", r"must be > 0"),
    (mixed, f"{RUS}.offset", [0, 0, 0], "machine.legs[4].offset", r"an RUS leg has no offset"),
    (mixed, f"{RUS}.drive", {"k": 1e6}, "machine.legs[4].drive.k", r"an RUS leg's drive is rotary"),
    (mixed, f"{PUS}.base", "B3", "machine.legs[2].base", r"a PUS leg has no base .*rail\.origin"),
    (mixed, f"{PUS}.bar", {"length": 0.3, "E": 1e-300, "area": 1e-300}, "machine.legs[2].bar",
     r"its compliance \(inf\) leaves double precision"),
    (mixed, f"{PUS}.bar", DELETE, "machine.legs[2]", r"machine\.legs\[2\]\.bar: missing"),
    (hexapod, f"{LEG0}.rail", {"origin": "B1", "direction": [0, 0, 1]}, "machine.legs[0].rail",
     r"a UPS leg has no rail"),
    (hexapod, f"{LEG0}.crank", {"length": 0.1}, "machine.legs[0].crank", r"only an RUS leg has a crank"),
    (hexapod, f"{LEG0}.drive", {"k_rot": 1e4}, "machine.legs[0].drive.k_rot",
     r"a UPS leg's drive is linear .* rotary drive \(an RUS leg\)"),
    (hexapod, f"{LEG0}.bar", {"length": 0.3, "E": 1e11, "area": 1e-4}, "machine.legs[0].bar.length",
     r"as long as the leg"),
    (hexapod, f"{LEG0}.bar", {"E": 1e11, "area": 1e-4, "section": {"shape": "circle", "d": 0.01}},
     "machine.legs[0].bar.area", r"give either section \(a shape\) or area, Iy, Iz and J, not both"),
    (hexapod, f"{LEG0}.bar", {"E": 1e11, "area": {"start": 1e-4, "end": -1e-4}}, "machine.legs[0].bar.area.end",
     r"> 0 along the whole bar, got -0\.0001 m\^2 at the platform end"),
    (hexapod, f"{LEG0}.bar", {"E": 1e11, "section": {"shape": "hexagon"}}, "machine.legs[0].bar.section.shape",
     r"must be one of"),
    (hexapod, f"{LEG0}.bar", {"E": 1e11, "Iy": 1e-8}, "machine.legs[0].bar", r"bar\.area: missing"),
    (hexapod, f"{LEG0}.drive", DELETE, "machine.legs[0]", r"no compliant part"),
    (hexapod, f"{LEG0}.universal", {"axis": [0, 0, 0]}, "machine.legs[0].universal.axis", r"has zero length"),
    (hexapod, f"{LEG0}.universal", {"axis": [1, 0, 0], "normal": [1, 1, 0], "limit_deg": 30},
     "machine.legs[0].universal.normal", r"must be normal to the joint's first axis .*make 45 deg"),
    (hexapod, f"{LEG0}.universal", {"axis": [1, 0, 0], "normal": [-2, 0, 0], "limit_deg": 30},
     "machine.legs[0].universal.normal", r"make 180 deg"),
    (hexapod, f"{LEG0}.universal", {"axis": [1, 0, 0], "limit_deg": 30}, "machine.legs[0].universal",
     r"a limit needs the neutral direction"),
    (hexapod, f"{LEG0}.universal", {"axis": [1, 0, 0], "normal": [0, 0, 1], "limit_deg": 95},
     "machine.legs[0].universal.limit_deg", r"between 0 and 90 deg"),
    (hexapod, "machine.platform.points.P", [0, 0, 0.1], "machine.platform.points.P", r"give \[0, 0, 0\]"),
    (hexapod, "machine.platform.points.A2", [0.0, 0.1], "machine.platform.points.A2",
     r"a point \[y, z\] in a spatial machine \(machine\.legs\[0\]\.type is UPS\)"),
    (hexapod, "machine.legs.1.type", "RPR", "machine.legs[1].type",
     r"the leg type RPR in a spatial machine \(machine\.legs\[0\]\.type is UPS\)"),
    # at the pose: leg 1 has no length (z = 0), lies along its universal axis (vertical)
    (hexapod, "pose.z", 0.0, "machine.legs[0].base", r"the base and the platform point A1 coincide at the pose x = 0 m"),
    (hexapod, f"{LEG0}.universal", {"axis": [0, 0, 1]}, "machine.legs[0].universal.axis",
     r"lies along its universal joint's first axis \[0, 0, 1\] at the pose .* parallel"),
    # pose and wrench keys
    (hexapod, "pose.phi_deg", 5.0, "pose.phi_deg", r"a spatial machine's orientation is rx, ry, rz"),
    (hexapod, "pose.rx", 0.1, "pose.rx", r"pose: give rx \(rad\) or rx_deg, not both"),
    (hexapod, "pose.rz_deg", 4000.0, "pose.rz_deg", r"beyond \+-3600 deg"),
    (hexapod, "pose.x", DELETE, "pose", r"pose\.x: missing"),
    (hexapod, "pose.x", 1.0e6, "pose", r"pose: the pose x = 1e\+06 m, y = 0 m, z = 0\.3 m is more than"),
    (mixed, "pose.branch", "++", "pose.branch", r"'\+\+' is not one of '\+\+\+\+'"),
    (hexapod, "wrench.fw", 1.0, "wrench.fw", r"unknown key"),
    # what a spatial case cannot give yet
    (poseless, "trajectory", {"line": {}}, "trajectory.line", r"trajectory\.line\.points: missing"),
    (poseless, "trajectory", {"poses": [{"x": 0, "y": 0, "z": 0.3, "phi": 0}]}, "trajectory.poses[0].phi",
     r"a spatial machine's orientation is rx, ry, rz"),
    (poseless, "trajectory", {"poses": []}, "trajectory.poses", r"non-empty list of \{x, y, z, rx_deg, ry_deg, rz_deg\}"),
    (poseless, "workspace", {"y": {}}, "workspace", r"workspace\.x: missing"),
    (hexapod, "masses", {"platform": {"m": 1.0}}, "masses", r"the platform's mass matrix is singular"),
    (poseless, "reference", {"source": "x"}, "reference", r"reference values are compared in a pose report"),
    (hexapod, "detail", {"joints": True}, "detail.joints", r"expected a mapping of keys"),  # tests/test_spatial_detail.py
]


@pytest.mark.parametrize("base, change, value, key, pattern", REFUSALS,
                         ids=[f"{r[1]}={'(deleted)' if r[2] is DELETE else str(r[2])[:30]}" for r in REFUSALS])
def test_spatial_refusals_name_their_key_path(base, change, value, key, pattern):
    with pytest.raises(CaseError) as info:
        parse_case(_set(base(), change, value))
    assert info.value.path == key
    text = str(info.value)
    assert text.startswith(key) or text.startswith(f"{key.rsplit('.', 1)[0]}:"), text  # rx and rx_deg: "pose:"
    assert re.search(pattern, str(info.value)), str(info.value)


def planar() -> dict:
    return yaml12.load((CASES / "machines" / "3rpr.yaml").read_text()).data


@pytest.mark.parametrize("change, value, key, pattern", [
    ("machine.platform.points.A2", [0.0, 0.1, 0.0], "machine.platform.points.A2",
     r"a point \[x, y, z\] in a planar machine \(machine\.legs\[0\]\.type is RPR\)"),
    ("machine.legs.2.type", "UPS", "machine.legs[2].type", r"the leg type UPS in a planar machine"),
    ("pose.rx_deg", 3.0, "pose.rx_deg", r"a planar machine's pose is y, z and phi .*spatial machine"),
    ("pose.x", 0.0, "pose.x", r"a planar machine's pose is y, z and phi"),
    ("wrench.fx", 1.0, "wrench.fx", r"a planar machine's wrench is fy, fz and mx"),
    ("wrench.my", 1.0, "wrench.my", r"fx, my, mz belong to a spatial machine"),
    ("pose", DELETE, "trajectory.poses[0].rz_deg", r"a planar machine's pose is y, z and phi"),
])
def test_planar_cases_refuse_spatial_keys_by_key_path(change, value, key, pattern):
    data = _set(planar(), change, value)
    if value is DELETE:  # a trajectory of listed poses instead of the pose
        data["trajectory"] = {"poses": [{"y": 0.0, "z": 0.0, "phi_deg": 0.0, "rz_deg": 1.0}]}
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert info.value.path == key and str(info.value).startswith(key), str(info.value)
    assert re.search(pattern, str(info.value)), str(info.value)


def test_a_block_of_spatial_points_and_no_known_leg_type_is_spatial():
    """The points decide where no leg type is known: the type is then refused among UPS, PUS, RUS."""
    with pytest.raises(CaseError, match=r"machine\.legs\[0\]\.type: 'UPX' is not one of 'UPS', 'PUS', 'RUS'"):
        parse_case(_set(_set(hexapod(), f"{LEG0}.type", "UPX"), "machine.legs.1.type", "UPY"))


def test_cli_refuses_a_bad_spatial_case_with_exit_2_and_its_line(tmp_path, capsys):
    """The one-line error names file:line:column of the key and the key path; exit 2."""
    data = _set(mixed(), f"{RUS}.crank.zero", [0, 0, 1])
    path = tmp_path / "rus.yaml"
    path.write_text(_yaml(data), encoding="utf-8")
    assert main([str(path)]) == 2
    err = capsys.readouterr().err
    assert re.search(r"rus\.yaml:\d+:\d+: machine\.legs\[4\]\.crank\.zero: must be normal to the crank axis", err), err
    assert "Traceback" not in err


def _yaml(value, indent: int = 0) -> str:
    """A small YAML writer (flow lists, block mappings) for the test's case file."""
    pad = " " * indent
    if isinstance(value, dict):
        out = []
        for k, v in value.items():
            if isinstance(v, dict):
                out.append(f"{pad}{k}:\n{_yaml(v, indent + 2)}")
            elif isinstance(v, list) and v and isinstance(v[0], dict):
                items = "".join(f"{pad}  -\n{_yaml(item, indent + 4)}" for item in v)
                out.append(f"{pad}{k}:\n{items}")
            else:
                out.append(f"{pad}{k}: {_flow(v)}\n")
        return "".join(out)
    raise TypeError(value)


def _flow(v) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_flow(x) for x in v) + "]"
    if isinstance(v, str):
        return f"'{v}'"
    return repr(v)


def test_spatial_unit_mistakes_warn():
    """rx = 20 (rad) is 1146 deg, more than a turn; Iy = 0.01 m^4 is a square (0.12)^(1/4) = 0.589 m
    across, more than the rod's 0.3 m: the warnings of a planar case, for the spatial keys."""
    from compare.casefiles.plausibility import unit_warnings

    data = _set(_set(mixed(), "pose.rx", 20.0), f"{PUS}.bar", {"length": 0.3, "E": 2.1e11, "area": 1e-4, "Iy": 0.01})
    warned = dict(unit_warnings(data))
    assert warned["pose.rx"].startswith("20 rad is 1146 deg")
    assert warned["machine.legs[2].bar.Iy"].startswith("a second moment of 0.01 m^4 is that of a square 0.589 m")


def test_load_case_reads_a_spatial_case_file(tmp_path):
    """load_case returns the Case of a spatial YAML: its SpatialMachine, pose (6,) and wrench (6,)."""
    from compare.casefiles.case import load_case

    path = tmp_path / "mixed.yaml"
    path.write_text(_yaml(mixed()), encoding="utf-8")
    case = load_case(path)
    assert isinstance(case.machine, SpatialMachine) and case.spatial
    assert case.pose.shape == case.wrench.shape == (6,) and case.inputs == (path,)
    same(case.machine, parse_case(mixed()).machine)
