"""The ``machine:`` block of a case file: any planar machine as a description (docs/machines.md,
docs/case-files.md).  Builds an :class:`analytic.planar.PlanarMachine`; every error names its key
path (``machine.legs[1].rail.direction``).  A block with points [x, y, z] or UPS, PUS, RUS legs
is a spatial machine (:mod:`compare.casefiles.spatial_block`); one with PRS, P-Pa, R-Pa or UP legs a
spatial machine of lower mobility (:mod:`compare.casefiles.lower_block`)."""
from __future__ import annotations

from typing import Any

from analytic.planar import Bar, Crank, Leg, PlanarMachine
from analytic.planar.description import ACTUATED, LEG_TYPES, POINT_PLATFORM_LEGS
from analytic.spatial import SpatialMachine

from compare.casefiles.block_parts import actuated, article as _article, checked, leg_list, platform_points
from compare.casefiles.block_parts import direction as _direction, drive as _drive, point_ref as _point_ref
from compare.casefiles.block_parts import points as _points, vector as _pair
from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section
from compare.casefiles.lower_block import is_lower, parse_lower_machine
from compare.casefiles.spatial_block import machine_dimension, parse_spatial_machine
from compare.casefiles.yaml12 import short
from compare.casefiles.laws import section_laws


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


def _leg(section: Section, ground: dict, point_platform: bool = False) -> Leg:
    """One leg; on a point platform (two legs) only PRR and RRR, ending at P by default."""
    kind = section.string("type", choices=LEG_TYPES)
    if point_platform and kind not in POINT_PLATFORM_LEGS:
        path = section.key_path("type")
        raise CaseError(f"{path}: a machine of two legs (a point platform) takes PRR or RRR legs, whose bars meet in a "
                        f"revolute at P; got {kind}", path)
    actuated(section, kind, ACTUATED, {"RPR": "the prismatic (2)", "PRR": "the slider (1)",
                                       "RRR": "the ground revolute (1)", "PPR": "the carriage (1)"})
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


def parse_machine(section: Section) -> PlanarMachine | SpatialMachine:
    """The machine of a ``machine:`` block (see the module docstring): planar, or spatial where
    :func:`machine_dimension` says so."""
    if machine_dimension(section) == 3:
        return parse_lower_machine(section) if is_lower(section) else parse_spatial_machine(section)
    name = section.name("name", "")
    legs_value, path = leg_list(section)
    if len(legs_value) not in (2, 3):
        raise CaseError(f"{path}: a rigid platform with 3 DOF (y, z, phi) needs 3 legs, a point platform with 2 DOF "
                        f"(y, z) 2 legs; got {len(legs_value)}", path)
    point_platform = len(legs_value) == 2
    platform = platform_points(section, 2, required=not point_platform)
    ground = _points(section.section("ground", required=False))
    legs = tuple(_leg(Section(leg, f"{path}[{k}]"), ground, point_platform) for k, leg in enumerate(legs_value))
    section.close()
    return checked(PlanarMachine(legs, platform, ground, name), section)
