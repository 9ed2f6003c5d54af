"""Values a machine cannot have: the likely unit mistakes of a case file, as warnings.

A case that parses may still hold ``phi: 20.0`` meant as degrees (1146 deg), an area typed in
mm^2 as m^2 (a bar 17 m wide and 0.35 m long) or E in GPa.  None of them is an error -- the
tool computes what was written -- but each is a value no machine has, so the CLI prints one
warning line per value (``warning: case.yaml:12:7: pose.phi: ...``) and goes on.
"""
from __future__ import annotations

import math
from typing import Any, Iterator

RADIAN_KEYS = ("phi", "dphi", "max_rotation", "rx", "ry", "rz")
"""The keys in radians (their ``_deg`` twins take degrees)."""
YOUNGS_MODULUS_PA = (1e8, 1e13)
"""Young's moduli of engineering materials, with an order of magnitude to spare each side
(polymers ~1e9 Pa, steel 2.1e11, diamond 1.2e12): E in MPa or GPa falls below."""
DENSITY_KG_M3 = (100.0, 3e4)
"""Densities of solids (balsa ~150 kg/m^3, steel 7850, osmium 22,600): g/cm^3 falls below."""
GRAVITY_MAX = 100.0
"""|g| (m/s^2) beyond which gravity is not the Earth's 9.81 (mm/s^2?)."""
_DENSITIES = ("bar_density", "crank_density")
_LENGTHS = ("length", "b1", "b2")


def unit_warnings(data: Any) -> list[tuple[str, str]]:
    """(key path, message) of each value of the parsed case ``data`` that no machine can have.

    >>> unit_warnings({"pose": {"y": 0.1, "z": 0.3, "phi": 20.0}})
    [('pose.phi', '20 rad is 1146 deg, more than a full turn: an angle in degrees? (phi_deg takes degrees)')]
    """
    return list(_walk(data, ""))


def _walk(value: Any, path: str) -> Iterator[tuple[str, str]]:
    if isinstance(value, list):
        for i, item in enumerate(value):
            yield from _walk(item, f"{path}[{i}]")
        return
    if not isinstance(value, dict):
        return
    yield from _section_size(value, path)
    for key, item in value.items():
        here = f"{path}.{key}" if path else str(key)
        if _number(item):
            text = _plain_value(str(key), float(item))
            if text:
                yield here, text
        elif key == "gravity" and isinstance(item, list) and len(item) == 2 and all(map(_number, item)):
            g = math.hypot(*item)
            if g > GRAVITY_MAX:
                yield here, f"|g| = {g:g} m/s^2 is more than {GRAVITY_MAX:g}: gravity in mm/s^2? (SI: m/s^2, 9.81)"
        else:
            yield from _walk(item, here)


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _plain_value(key: str, value: float) -> str:
    """Why one number under ``key`` is implausible ("" when it is not)."""
    if key in RADIAN_KEYS and abs(value) > 2 * math.pi:
        return (f"{value:g} rad is {math.degrees(value):.0f} deg, more than a full turn: an angle in degrees? "
                f"({key}_deg takes degrees)")
    if key == "E" and not YOUNGS_MODULUS_PA[0] <= value <= YOUNGS_MODULUS_PA[1]:
        return (f"Young's modulus {value:g} Pa is outside {YOUNGS_MODULUS_PA[0]:g}..{YOUNGS_MODULUS_PA[1]:g} Pa, "
                "the range of engineering materials: E in MPa or GPa? (SI: Pa, steel 2.1e11)")
    if key in _DENSITIES and not DENSITY_KG_M3[0] <= value <= DENSITY_KG_M3[1]:
        return (f"{value:g} kg/m^3 is outside {DENSITY_KG_M3[0]:g}..{DENSITY_KG_M3[1]:g} kg/m^3, the densities of "
                "solids: a density in g/cm^3? (SI: kg/m^3, steel 7850)")
    return ""


def _largest(law: Any) -> float | None:
    """The largest value of a section law (a number or {start, end}); None if not numbers."""
    values = [law] if not isinstance(law, dict) else [law.get("start"), law.get("end")]
    return max(values) if all(map(_number, values)) else None


def _section_size(section: dict, path: str) -> Iterator[tuple[str, str]]:
    """A bar or crank (a mapping with a length and a section) whose section is wider than it is
    long: sqrt(A), or the side (12 I)^(1/4) of the square of second moment I, beyond the length."""
    lengths = [section[k] for k in _LENGTHS if _number(section.get(k))]
    if not lengths:
        return
    length = max(lengths)
    at = (lambda key: f"{path}.{key}" if path else key)
    area = _largest(section.get("area"))
    if area is not None and area > 0 and math.sqrt(area) > length:
        yield at("area"), (f"a section of {area:g} m^2 is {math.sqrt(area):.3g} m across, more than the bar's length "
                           f"{length:g} m: an area in mm^2? (SI: m^2)")
    for key in ("inertia", "Iy", "Iz", "J"):  # J: a solid square's is 0.1406 a^4, near I = a^4 / 12
        inertia = _largest(section.get(key))
        if inertia is not None and inertia > 0 and (12 * inertia) ** 0.25 > length:
            yield at(key), (f"a second moment of {inertia:g} m^4 is that of a square {(12 * inertia) ** 0.25:.3g} m "
                            f"across, more than the bar's length {length:g} m: a second moment in mm^4? (SI: m^4)")
