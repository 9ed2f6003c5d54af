"""The ``machine:`` block of a case file: any planar machine as a description (docs/machines.md,
docs/case-files.md).  Builds an :class:`analytic.planar.PlanarMachine`; every error names its key
path (``machine.legs[1].rail.direction``)."""
from __future__ import annotations

from typing import Any

import numpy as np

from analytic.planar import Bar, Crank, DescriptionError, Drive, Leg, PlanarMachine
from analytic.planar.description import ACTUATED, LEG_TYPES, POINT_PLATFORM_LEGS

from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section, check_number, check_text
from compare.casefiles.yaml12 import short
from compare.casefiles.laws import section_laws


def _pair(value: Any, path: str, what: str = "a point [y, z] in m") -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise CaseError(f"{path}: must be {what}, got {short(value)}", path)
    return (check_number(value[0], f"{path}[0]"), check_number(value[1], f"{path}[1]"))


def _direction(value: Any, path: str) -> tuple[float, float]:
    d = np.array(_pair(value, path, "a direction [dy, dz]"))
    norm = float(np.hypot(*d))
    if not norm > 0 or not np.isfinite(norm):
        raise CaseError(f"{path}: the direction [{d[0]:g}, {d[1]:g}] has zero length", path)
    return (float(d[0] / norm), float(d[1] / norm))


def _points(section: Section | None) -> dict[str, tuple[float, float]]:
    if section is None:
        return {}
    points = section.section("points")
    out = {}
    for key in list(points.data):
        if not isinstance(key, str):
            path = points.key_path(str(key))
            raise CaseError(f"{path}: a point's name must be text, got {type(key).__name__} {key!r} (quote it: "
                            f"'{key}')", path)
        check_text(key, points.key_path(key), one_line=True)
        out[key] = _pair(points.raw(key), points.key_path(key))
    points.close()
    section.close()
    return out


LINEAR_DRIVE_KEYS, ROTARY_DRIVE_KEYS = ("k", "lead", "k_tor"), ("k_rot",)
"""Keys that only a linear (P-driven) or only a rotary (R-driven) drive has (both: gear_ratio)."""


def _drive(section: Section, joint: str, kind: str = "") -> Drive:
    """Linear (P): {k} N/m or a ball screw {lead, gear_ratio, k_tor}; rotary (R): {k_rot, gear_ratio}."""
    foreign = [key for key in (LINEAR_DRIVE_KEYS if joint == "R" else ROTARY_DRIVE_KEYS) if section.has(key)]
    if foreign:
        path, leg = section.key_path(foreign[0]), f"{_article(kind)} {kind} leg's" if kind else "this leg's"
        if joint == "R":
            raise CaseError(f"{path}: {leg} drive is rotary (its actuated revolute): give k_rot (N m/rad) and "
                            f"gear_ratio; {foreign[0]} belongs to a linear drive", path)
        raise CaseError(f"{path}: {leg} drive is linear (its actuated prismatic joint): give k (N/m) or a ball screw "
                        "{lead, gear_ratio, k_tor}; k_rot (N m/rad) belongs to a rotary drive (an RRR leg)", path)
    if joint == "R":
        k = section.number("k_rot", positive=True)
        ratio = section.number("gear_ratio", 1.0, positive=True)
        section.close()
        with np.errstate(over="ignore"):
            stiffness = float(np.float64(ratio) * ratio * k)
        if not np.isfinite(stiffness):
            raise CaseError(f"{section.path}: the drive stiffness N^2 k_rot leaves double precision", section.path)
        return Drive("rotary", stiffness)
    if section.has("k"):
        k = section.number("k", positive=True)
        section.close()
        return Drive("linear", k)
    lead, ratio, k_tor = (section.number(key, positive=True) for key in ("lead", "gear_ratio", "k_tor"))
    section.close()
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        k = (2.0 * np.pi / (np.float64(ratio) * lead)) ** 2 * k_tor
    if not np.isfinite(k) or not k > 0:
        raise CaseError(f"{section.path}: the drive stiffness (2 pi / (N l_b))^2 k_tor leaves double precision",
                        section.path)
    return Drive("linear", float(k))


def _bar(section: Section) -> tuple[float, Bar]:
    length = section.number("length", positive=True)
    E = section.number("E", positive=True)
    area, inertia = section_laws(section, inertia="optional")
    count = section.number("count", 1, positive=True, integer=True)
    section.close()
    return length, Bar(E, area, inertia, count)


def _crank(section: Section) -> tuple[float, Crank | None]:
    length = section.number("length", positive=True)
    if not any(section.has(key) for key in ("E", "area", "inertia", "section")):
        section.close()
        return length, None  # a rigid crank
    E = section.number("E", positive=True)
    area, inertia = section_laws(section, inertia="required")
    section.close()
    return length, Crank(E, area, inertia)


def _point_ref(value: Any, path: str, ground: dict) -> tuple[float, float]:
    """A ground point by name, or [y, z]."""
    if isinstance(value, str):
        if value not in ground:
            known = ", ".join(sorted(ground)) or "none"
            raise CaseError(f"{path}: unknown ground point {short(value)} (the ground has {known})", path)
        return ground[value]
    return _pair(value, path)


def _article(kind: str) -> str:
    """'an RPR', 'a PRR': the article as the leg type is read aloud (R: 'ar')."""
    return "an" if kind.startswith("R") else "a"


def _leg(section: Section, ground: dict, point_platform: bool = False) -> Leg:
    """One leg; on a point platform (two legs) only PRR and RRR, ending at P by default."""
    kind = section.string("type", choices=LEG_TYPES)
    if point_platform and kind not in POINT_PLATFORM_LEGS:
        path = section.key_path("type")
        raise CaseError(f"{path}: a machine of two legs (a point platform) takes PRR or RRR legs, whose bars meet in a "
                        f"revolute at P; got {kind}", path)
    actuated = section.raw("actuated")
    path = section.key_path("actuated")
    marked = actuated if isinstance(actuated, list) else [actuated]
    marked = [check_number(v, f"{path}[{i}]" if isinstance(actuated, list) else path, integer=True)
              for i, v in enumerate(marked)]
    if len(marked) != 1:
        raise CaseError(f"{path}: exactly one actuated joint per leg, got {len(marked)} ({marked})", path)
    if marked[0] not in (1, 2, 3):
        raise CaseError(f"{path}: joints are numbered 1, 2, 3 from the ground, got {marked[0]}", path)
    if marked[0] != ACTUATED[kind]:
        names = {"RPR": "the prismatic (2)", "PRR": "the slider (1)", "RRR": "the ground revolute (1)",
                 "PPR": "the carriage (1)"}
        raise CaseError(f"{path}: {_article(kind)} {kind} leg actuated at joint {marked[0]} is not covered; the "
                        f"generic model drives {names[kind]}", path)
    platform = section.string("platform", "P") if point_platform else section.string("platform")
    fields: dict[str, Any] = {"type": kind, "platform_point": platform, "name": section.name("name", "")}
    if kind in ("RPR", "RRR"):
        fields["base"] = _point_ref(section.raw("base"), section.key_path("base"), ground)
    else:
        rail = section.section("rail")
        fields["base"] = _point_ref(rail.raw("origin"), rail.key_path("origin"), ground)
        fields["rail"] = _direction(rail.raw("direction"), rail.key_path("direction"))
        rail.close()
    if kind == "PRR":
        fields["offset"] = _pair(section.raw("offset", [0.0, 0.0]), section.key_path("offset"))
    if kind == "PPR":
        fields["slide"] = _direction(section.raw("slide"), section.key_path("slide"))
    if kind in ("PRR", "RRR"):
        fields["bar_length"], fields["bar"] = _bar(section.section("bar"))
    elif section.has("bar"):
        raise CaseError(f"{section.key_path('bar')}: {_article(kind)} {kind} leg has no bar of fixed length (its "
                        "compliance is its drive's)", section.key_path("bar"))
    if kind == "RRR":
        fields["crank_length"], fields["crank"] = _crank(section.section("crank"))
    drive = section.section("drive", required=kind in ("RPR", "PPR"))
    if drive is not None:
        fields["drive"] = _drive(drive, "R" if kind == "RRR" else "P", kind)
    section.close()
    return Leg(**fields)


def parse_machine(section: Section) -> PlanarMachine:
    """The machine of a ``machine:`` block (see the module docstring)."""
    name = section.name("name", "")
    legs_value = section.raw("legs")
    path = section.key_path("legs")
    if not isinstance(legs_value, list):
        raise CaseError(f"{path}: must be a list of legs, got {short(legs_value)}", path)
    if len(legs_value) not in (2, 3):
        raise CaseError(f"{path}: a rigid platform with 3 DOF (y, z, phi) needs 3 legs, a point platform with 2 DOF "
                        f"(y, z) 2 legs; got {len(legs_value)}", path)
    point_platform = len(legs_value) == 2
    platform_section = section.section("platform", required=not point_platform)
    platform = {"P": (0.0, 0.0)}
    platform.update(_points(platform_section))
    if platform["P"] != (0.0, 0.0):
        raise CaseError(f"{section.key_path('platform.points.P')}: the tool point P is the platform frame's origin; "
                        "give [0, 0] or leave it out", section.key_path("platform.points.P"))
    ground = _points(section.section("ground", required=False))
    legs = tuple(_leg(Section(leg, f"{path}[{k}]"), ground, point_platform) for k, leg in enumerate(legs_value))
    section.close()
    machine = PlanarMachine(legs, platform, ground, name)
    try:
        return machine.check()
    except DescriptionError as exc:
        key = f"{section.path}.{exc.path}" if exc.path else section.path
        raise CaseError(f"{key}: {str(exc).split(': ', 1)[-1]}", key) from None
