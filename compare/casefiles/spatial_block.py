"""The ``machine:`` block of a spatial machine: a rigid 6-DOF platform on six UPS, PUS or RUS
legs (points [x, y, z]), read into an :class:`analytic.spatial.SpatialMachine`.  Every error
names its key path (``machine.legs[3].crank.zero``).

The block (lengths m, moduli Pa, stiffnesses N/m or N m/rad, angles deg in ``*_deg`` keys)::

    machine:
      name: text
      platform: {points: {A1: [x, y, z], ...}}    # platform frame; P = [0, 0, 0] implied
      ground:   {points: {B1: [x, y, z], ...}}    # optional
      legs:                                      # exactly 6
        - type: UPS | PUS | RUS
          actuated: 2 (UPS) | 1 (PUS, RUS)
          name: text                             # optional
          platform: A1
          base: B1 or [x, y, z]                  # UPS: the universal joint; RUS: the crank's centre
          rail: {origin: G1 or [x, y, z], direction: [dx, dy, dz]}   # PUS
          offset: [x, y, z]                      # PUS, optional: slider -> universal joint
          universal: {axis: [..], normal: [..], limit_deg: 40}       # optional, all three
          crank: {length, axis: [..], zero: [..], E, G, area, Iy, Iz, J | section}   # RUS
          bar: {length, count, E, G, area, Iy, Iz, J | section}      # UPS: no length
          drive: {k} | {lead, gear_ratio, k_tor} (UPS, PUS) | {k_rot, gear_ratio} (RUS)

Defaults: the universal joint's first axis
:func:`analytic.spatial.description.default_universal_axis`, no joint limit, the crank's zero
direction :func:`analytic.spatial.description.default_crank_zero`, no offset, ``count`` 1,
``gear_ratio`` 1 (rotary), ``Iy``, ``Iz``, ``J`` a solid square's of the area law, ``G`` none.
A bar or crank with none of E, G, area, Iy, Iz, J, section, count is rigid (a PUS or RUS rod
still gives its length); a leg needs at least one compliant part.  Directions are normalized.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from analytic.planar.description import LEG_TYPES as PLANAR_LEG_TYPES
from analytic.spatial import LEG_TYPES, SpaceBar, SpatialLeg, SpatialMachine, Universal, solve_spatial_legs
from analytic.spatial.description import ACTUATED, N_DOF, default_crank_zero, default_universal_axis
from analytic.spatial.kinematics import SINGULAR_LENGTH, UNIVERSAL, spatial_pose_text

from compare.casefiles.block_parts import (actuated, article, checked, direction, drive, leg_list, platform_points,
                                           point_ref, points, vector)
from compare.casefiles.errors import CaseError
from compare.casefiles.laws import space_section_laws
from compare.casefiles.schema import Section

DRIVEN = {"UPS": "the prismatic (2)", "PUS": "the slider (1)", "RUS": "the crank's revolute (1)"}
FOREIGN = {"UPS": ("rail", "offset", "crank"), "PUS": ("base", "crank"), "RUS": ("rail", "offset")}
"""Keys of a leg that other leg types have and this one has not."""
WHY_FOREIGN = {"rail": "only a PUS leg runs on a rail", "offset": "only a PUS leg's slider carries an offset",
               "crank": "only an RUS leg has a crank", "base": "a PUS leg's base is its rail's origin (rail.origin)"}
LINK_KEYS = ("E", "G", "area", "Iy", "Iz", "J", "section", "count")
LOWER_LEG_TYPES = ("PRS", "P-Pa", "R-Pa", "UP")
"""Leg types only a spatial machine of lower mobility has (:mod:`compare.casefiles.lower_block`;
its Tricept's UPS legs are a hexapod's)."""
NORMAL_TOLERANCE = 1e-9
"""|cos| between two unit vectors that must be normal (a crank's zero and its axis, a universal
joint's neutral direction and its first axis) above which they are refused: the model's check."""


def machine_dimension(section: Section) -> int:
    """3 where the block describes a spatial machine, 2 for a planar one, read from the leg types
    and the points' coordinates before any key is parsed: the first leg type the tool knows
    decides, else the first point of two or three coordinates; a leg type or point of the other
    dimension is refused, naming it and what decided."""
    evidence = [(path, kind in LEG_TYPES or kind in LOWER_LEG_TYPES, f"{kind}") for path, kind in _leg_types(section)]
    evidence += [(path, n == 3, f"[{', '.join('xyz'[3 - n:])}]") for path, n in _point_sizes(section)]
    if not evidence:
        return 2
    first_path, spatial, first_what = evidence[0]
    dimension = "spatial" if spatial else "planar"
    for path, this, what in evidence[1:]:
        if this == spatial:
            continue
        wanted = "UPS, PUS or RUS legs and points [x, y, z]" if spatial else \
            f"{', '.join(PLANAR_LEG_TYPES)} legs and points [y, z]"
        thing = f"the leg type {what}" if path.endswith(".type") else f"a point {what}"
        raise CaseError(f"{path}: {thing} in a {dimension} machine ({first_path} is {first_what}): a machine is "
                        f"planar or spatial throughout -- a {dimension} one takes {wanted}", path)
    return 3 if spatial else 2


def _leg_types(section: Section):
    """(key path, type) of every leg whose type is a known leg type, planar or spatial."""
    legs = section.data.get("legs")
    for k, leg in enumerate(legs if isinstance(legs, list) else []):
        kind = leg.get("type") if isinstance(leg, dict) else None
        if isinstance(kind, str) and (kind in LEG_TYPES or kind in PLANAR_LEG_TYPES or kind in LOWER_LEG_TYPES):
            yield f"{section.key_path('legs')}[{k}].type", kind


def _point_sizes(section: Section):
    """(key path, 2 or 3) of every platform or ground point given as a list of 2 or 3 values."""
    for block in ("platform", "ground"):
        value = section.data.get(block)
        named = value.get("points") if isinstance(value, dict) else None
        for name, point in (named.items() if isinstance(named, dict) else ()):
            if isinstance(point, (list, tuple)) and len(point) in (2, 3):
                yield section.key_path(f"{block}.points.{name}"), len(point)


def parse_spatial_machine(section: Section) -> SpatialMachine:
    """The spatial machine of a ``machine:`` block (see the module docstring)."""
    name = section.name("name", "")
    legs_value, path = leg_list(section)
    if len(legs_value) != N_DOF:
        raise CaseError(f"{path}: a rigid platform with 6 DOF (x, y, z, rx, ry, rz) needs 6 legs of one actuated "
                        f"joint each; got {len(legs_value)}", path)
    platform = platform_points(section, 3)
    ground = points(section.section("ground", required=False), 3)
    legs = tuple(_leg(Section(leg, f"{path}[{k}]"), ground) for k, leg in enumerate(legs_value))
    section.close()
    return checked(SpatialMachine(legs, platform, ground, name), section)


def _leg(section: Section, ground: dict) -> SpatialLeg:
    kind = section.string("type", choices=LEG_TYPES)
    actuated(section, kind, ACTUATED, DRIVEN)
    for key in FOREIGN[kind]:
        if section.has(key):
            path = section.key_path(key)
            raise CaseError(f"{path}: {article(kind)} {kind} leg has no {key} ({WHY_FOREIGN[key]})", path)
    fields: dict[str, Any] = {"type": kind, "platform_point": section.string("platform"),
                              "name": section.name("name", "")}
    if kind == "PUS":
        rail = section.section("rail")
        fields["base"] = point_ref(rail.raw("origin"), rail.key_path("origin"), ground, 3)
        fields["rail"] = direction(rail.raw("direction"), rail.key_path("direction"), 3)
        rail.close()
        fields["offset"] = vector(section.raw("offset", [0.0, 0.0, 0.0]), section.key_path("offset"), 3,
                                  "an offset [x, y, z] in m (ground axes, slider to universal joint)")
    else:
        fields["base"] = point_ref(section.raw("base"), section.key_path("base"), ground, 3)
    if kind == "RUS":
        fields.update(_crank(section.section("crank")))
    fields["universal"] = _universal(section.section("universal", required=False), kind, fields["base"],
                                     fields.get("axis"))
    bar = section.section("bar", required=kind != "UPS")
    if bar is not None:
        fields["rod_length"], fields["bar"] = _link(bar, ("universal-joint", "platform"), kind != "UPS")
    drive_block = section.section("drive", required=False)
    if drive_block is not None:
        fields["drive"] = drive(drive_block, "R" if kind == "RUS" else "P", kind, "an RUS leg")
    section.close()
    return SpatialLeg(**fields)


def _link(block: Section, ends: tuple[str, str], has_length: bool) -> tuple[float | None, SpaceBar | None]:
    """A bar, rod or crank: its length (where it has one of its own) and its :class:`SpaceBar`,
    None where it gives no compliant property (rigid)."""
    if has_length:
        length = block.number("length", positive=True)
    elif block.has("length"):
        path = block.key_path("length")
        raise CaseError(f"{path}: a UPS leg's bar is as long as the leg (universal to spherical joint, set by the "
                        "pose): leave length out", path)
    else:
        length = None
    if not any(block.has(key) for key in LINK_KEYS):
        block.close()
        return length, None
    E = block.number("E", positive=True)
    G = block.number("G", positive=True) if block.has("G") else None
    (area, Iy, Iz, J), shear_areas = space_section_laws(block, ends)
    count = block.number("count", 1, positive=True, integer=True)
    block.close()
    return length, SpaceBar(E, area, G, Iy, Iz, J, count, shear_areas)


def _crank(block: Section, ends: tuple[str, str] = ("crank-axis", "universal-joint")) -> dict[str, Any]:
    """An RUS (or R-Pa) leg's crank: length, axis, zero direction (normal to the axis) and its
    section, its laws from ``ends[0]`` to ``ends[1]``."""
    axis = direction(block.raw("axis"), block.key_path("axis"), 3)
    if block.has("zero"):
        zero = direction(block.raw("zero"), block.key_path("zero"), 3)
        _normal(zero, axis, block.key_path("zero"), "the crank axis (crank.axis)")
    else:
        zero = default_crank_zero(axis)
    if block.has("count"):
        path = block.key_path("count")
        raise CaseError(f"{path}: a crank is one link clamped in its drive: give its section, not a count", path)
    length, crank = _link(block, ends, True)
    return {"axis": axis, "crank_zero": zero, "crank_length": length, "crank": crank}


def _universal(block: Section | None, kind: str, base, axis) -> Universal:
    """The universal joint: its first axis (default :func:`default_universal_axis`), and its
    neutral direction with the limit (both or neither; the description checks the pair)."""
    if block is None:
        return Universal(default_universal_axis(kind, base, axis))
    first = (direction(block.raw("axis"), block.key_path("axis"), 3) if block.has("axis")
             else default_universal_axis(kind, base, axis))
    normal = direction(block.raw("normal"), block.key_path("normal"), 3) if block.has("normal") else None
    if normal is not None:
        _normal(normal, first, block.key_path("normal"), "the joint's first axis (universal.axis or its default)")
    limit = float(np.radians(block.number("limit_deg", positive=True))) if block.has("limit_deg") else None
    block.close()
    return Universal(first, normal, limit)


def _normal(v, axis, path: str, what: str) -> None:
    """Refuse a unit ``v`` not normal to the unit ``axis`` (to :data:`NORMAL_TOLERANCE`)."""
    cos = float(np.dot(v, axis))
    if abs(cos) > NORMAL_TOLERANCE:
        angle = float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
        raise CaseError(f"{path}: must be normal to {what}; the two make {angle:.9g} deg (|cos| {abs(cos):.3g} > "
                        f"{NORMAL_TOLERANCE:g})", path)


def check_spatial_pose(machine: SpatialMachine, pose, branch: str, where: str = "machine") -> None:
    """Refuse a pose at which a leg cannot close, naming the leg's key path: a UPS leg whose base
    and platform point coincide (no length, no direction), a leg along its universal joint's
    first axis (the joint's two axes parallel: the leg spins freely).  Other reasons a pose is
    out of reach or singular are the models' to report."""
    config = solve_spatial_legs(machine, np.asarray(pose, dtype=float), branch, strict=False)
    for k, leg in enumerate(machine.legs):
        if config.shortfall[0, k] < 0:
            continue
        at = spatial_pose_text(config.poses[0])
        if config.why[0, k] == SINGULAR_LENGTH:
            path = f"{where}.legs[{k}].base"
            raise CaseError(f"{path}: the base and the platform point {leg.platform_point} coincide at the {at}: the "
                            "leg has no length and no direction", path)
        if config.why[0, k] == UNIVERSAL:
            path = f"{where}.legs[{k}].universal.axis"
            raise CaseError(f"{path}: the leg lies along its universal joint's first axis "
                            f"[{', '.join(f'{v:.6g}' for v in leg.universal.axis)}] at the {at}: the joint's two axes "
                            "are parallel and the leg spins freely; give another universal.axis", path)


def spatial_machine_size(machine: SpatialMachine) -> float:
    """The largest distance of a platform or ground point or a leg base from the origin, or of a
    rod or crank length, m."""
    values = [float(np.linalg.norm(p)) for p in list(machine.platform.values()) + list(machine.ground.values())]
    for leg in machine.legs:
        values += [float(np.linalg.norm(leg.base)), leg.rod_length or 0.0, leg.crank_length or 0.0]
    return max(values + [1e-300])
