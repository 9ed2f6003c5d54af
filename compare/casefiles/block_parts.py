"""The pieces a ``machine:`` block is read from, planar or spatial: points and directions of two
or three coordinates, references to named ground points, the actuated joint, the drive.  Every
error names its key path (``machine.legs[1].rail.direction``)."""
from __future__ import annotations

from typing import Any

import numpy as np

from analytic.parts import DescriptionError, Drive

from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section, check_number, check_text
from compare.casefiles.yaml12 import short

COORDINATES = {2: "[y, z]", 3: "[x, y, z]"}
"""How a point of a planar (2) or spatial (3) machine is written."""
DIRECTIONS = {2: "[dy, dz]", 3: "[dx, dy, dz]"}


def vector(value: Any, path: str, n: int = 2, what: str | None = None) -> tuple[float, ...]:
    """A list of ``n`` finite numbers (a point in m unless ``what`` says otherwise)."""
    if not isinstance(value, (list, tuple)) or len(value) != n:
        what = what or f"a point {COORDINATES[n]} in m"
        raise CaseError(f"{path}: must be {what}, got {short(value)}", path)
    return tuple(check_number(v, f"{path}[{i}]") for i, v in enumerate(value))


def direction(value: Any, path: str, n: int = 2) -> tuple[float, ...]:
    """A direction of ``n`` components, normalized; zero length refused.  In space the vector is
    scaled by its largest component first, so that tiny or huge components normalize exactly."""
    d = np.array(vector(value, path, n, f"a direction {DIRECTIONS[n]}"))
    if n == 2:  # the planar arithmetic, unchanged
        norm = float(np.hypot(*d))
        if not norm > 0 or not np.isfinite(norm):
            raise CaseError(f"{path}: the direction [{d[0]:g}, {d[1]:g}] has zero length", path)
        return (float(d[0] / norm), float(d[1] / norm))
    largest = float(np.abs(d).max())
    if not largest > 0:
        raise CaseError(f"{path}: the direction [{', '.join(f'{v:g}' for v in d)}] has zero length", path)
    d = d / largest
    return tuple(float(v) for v in d / np.linalg.norm(d))


def points(section: Section | None, n: int = 2) -> dict[str, tuple[float, ...]]:
    """The named points of a ``platform`` or ``ground`` block (``{points: {name: [..]}}``)."""
    if section is None:
        return {}
    block = section.section("points")
    out = {}
    for key in list(block.data):
        if not isinstance(key, str):
            path = block.key_path(str(key))
            raise CaseError(f"{path}: a point's name must be text, got {type(key).__name__} {key!r} (quote it: "
                            f"'{key}')", path)
        check_text(key, block.key_path(key), one_line=True)
        out[key] = vector(block.raw(key), block.key_path(key), n)
    block.close()
    section.close()
    return out


def point_ref(value: Any, path: str, ground: dict, n: int = 2) -> tuple[float, ...]:
    """A ground point by name, or its ``n`` coordinates."""
    if isinstance(value, str):
        if value not in ground:
            known = ", ".join(sorted(ground)) or "none"
            raise CaseError(f"{path}: unknown ground point {short(value)} (the ground has {known})", path)
        return ground[value]
    return vector(value, path, n)


def article(kind: str) -> str:
    """'an RPR', 'a PRR', 'a UPS': the article as the leg type is read aloud (R: 'ar')."""
    return "an" if kind.startswith("R") else "a"


def actuated(section: Section, kind: str, covered: dict[str, int], names: dict[str, str]) -> int:
    """The leg's ``actuated`` joint: exactly one, numbered 1, 2, 3 from the ground, the one the
    generic model drives (``covered[kind]``, named ``names[kind]``)."""
    value = section.raw("actuated")
    path = section.key_path("actuated")
    marked = value if isinstance(value, list) else [value]
    marked = [check_number(v, f"{path}[{i}]" if isinstance(value, list) else path, integer=True)
              for i, v in enumerate(marked)]
    if len(marked) != 1:
        raise CaseError(f"{path}: exactly one actuated joint per leg, got {len(marked)} ({marked})", path)
    if marked[0] not in (1, 2, 3):
        raise CaseError(f"{path}: joints are numbered 1, 2, 3 from the ground, got {marked[0]}", path)
    if marked[0] != covered[kind]:
        raise CaseError(f"{path}: {article(kind)} {kind} leg actuated at joint {marked[0]} is not covered; the "
                        f"generic model drives {names[kind]}", path)
    return marked[0]


LINEAR_DRIVE_KEYS, ROTARY_DRIVE_KEYS = ("k", "lead", "k_tor"), ("k_rot",)
"""Keys that only a linear (P-driven) or only a rotary (R-driven) drive has (both: gear_ratio)."""


def drive(section: Section, joint: str, kind: str = "", rotary_leg: str = "an RRR leg") -> Drive:
    """Linear (P): {k} N/m or a ball screw {lead, gear_ratio, k_tor}; rotary (R): {k_rot, gear_ratio}.
    ``rotary_leg`` names the leg type a rotary drive belongs to, in the message refusing one."""
    foreign = [key for key in (LINEAR_DRIVE_KEYS if joint == "R" else ROTARY_DRIVE_KEYS) if section.has(key)]
    if foreign:
        path, leg = section.key_path(foreign[0]), f"{article(kind)} {kind} leg's" if kind else "this leg's"
        if joint == "R":
            raise CaseError(f"{path}: {leg} drive is rotary (its actuated revolute): give k_rot (N m/rad) and "
                            f"gear_ratio; {foreign[0]} belongs to a linear drive", path)
        raise CaseError(f"{path}: {leg} drive is linear (its actuated prismatic joint): give k (N/m) or a ball screw "
                        f"{{lead, gear_ratio, k_tor}}; k_rot (N m/rad) belongs to a rotary drive ({rotary_leg})", path)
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


def checked(machine, section: Section):
    """``machine.check()``, its :class:`DescriptionError` a :class:`CaseError` under the block's
    key path (``legs[1].rail`` -> ``machine.legs[1].rail``)."""
    try:
        return machine.check()
    except DescriptionError as exc:
        key = f"{section.path}.{exc.path}" if exc.path else section.path
        raise CaseError(f"{key}: {str(exc).split(': ', 1)[-1]}", key) from None


def leg_list(section: Section) -> tuple[list, str]:
    """The block's ``legs`` (a list) and its key path."""
    value, path = section.raw("legs"), section.key_path("legs")
    if not isinstance(value, list):
        raise CaseError(f"{path}: must be a list of legs, got {short(value)}", path)
    return value, path


def platform_points(section: Section, n: int, required: bool = True) -> dict[str, tuple[float, ...]]:
    """The platform's named points with the tool point P at the frame's origin (implied, or
    given there)."""
    origin = (0.0,) * n
    out = {"P": origin}
    out.update(points(section.section("platform", required=required), n))
    if out["P"] != origin:
        path = section.key_path("platform.points.P")
        raise CaseError(f"{path}: the tool point P is the platform frame's origin; give [{', '.join('0' * n)}] or "
                        "leave it out", path)
    return out
