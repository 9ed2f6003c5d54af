"""YAML case file -> :class:`Case`: checked, in SI units (degrees only in keys ending ``_deg``).

The format is documented key by key in README.md ("Case files").
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.geometry import BAR_MODELS, LinearLaw, RobotParameters
from analytic.kinematics import BRANCHES
from analytic.statics import DEFAULT_MAX_CONDITION

from . import yaml12
from .errors import CaseError
from .schema import Section, check_number

QUANTITIES = ("dy", "dz", "dphi")
TAPERS = ("exact", "stepped")


@dataclass(frozen=True)
class FemOptions:
    """Finite-element model options (case key ``fem``).

    Attributes
    ----------
    elements_per_bar : int
        Beam elements along each double bar.
    taper : {"exact", "stepped"}
        ``exact``: the force-method tapered element; ``stepped``: uniform elements with the
        section at mid-element, as an ANSYS user would mesh a tapered bar.
    """

    elements_per_bar: int = 8
    taper: str = "exact"


@dataclass(frozen=True)
class Case:
    """One analysis: the machine, a pose, a wrench, optional paper references.

    Attributes
    ----------
    name : str
    params : RobotParameters
    pose : (3,) ndarray
        (y, z, phi) of the tool point P, m, m, rad.
    branch : str
        Inverse-kinematics branch used for the analysis.
    wrench : (3,) ndarray
        (f_y, f_z, m_x) at P, N, N, N m.
    reference : dict
        ``{"source": str, column: {"dy": m, "dz": m, "dphi": rad}}``, converted to SI; empty
        when the case gives none.
    fem : FemOptions
    max_condition : float
        cond(A) above which the pose is refused as singular.
    path : Path or None
        The file the case was read from.
    raw : dict
        The parsed YAML, for reports that echo the case.
    """

    name: str
    params: RobotParameters
    pose: NDArray[np.float64]
    branch: str
    wrench: NDArray[np.float64]
    reference: dict[str, Any] = field(default_factory=dict)
    fem: FemOptions = FemOptions()
    max_condition: float = DEFAULT_MAX_CONDITION
    path: Path | None = None
    raw: dict[str, Any] = field(default_factory=dict)


def load_case(path: str | Path) -> Case:
    """Read and check a case file; raise :class:`CaseError` naming the file and key path."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(f"{path}: no such case file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{path}: cannot read the case file ({exc})") from None
    try:
        data = yaml12.load(text)
    except Exception as exc:  # yaml.YAMLError and its marks
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise CaseError(f"{path}: not valid YAML{where}: {problem}") from None
    try:
        return parse_case(data, path)
    except CaseError as exc:
        raise CaseError(f"{path}: {exc}") from None


def parse_case(data: Any, path: Path | None = None) -> Case:
    """Build a :class:`Case` from parsed YAML; raise :class:`CaseError` naming the key path."""
    root = Section(data, "")
    name = root.string("name")
    root.string("description", default="")
    params = _robot(root.section("robot"))
    pose, branch = _pose(root.section("pose"))
    wrench = _wrench(root.section("wrench"))
    reference = _reference(root.section("reference", required=False))
    fem = _fem(root.section("fem", required=False))
    analysis = root.section("analysis", required=False)
    max_condition = DEFAULT_MAX_CONDITION
    if analysis is not None:
        max_condition = analysis.number("max_condition", DEFAULT_MAX_CONDITION, positive=True)
        analysis.close()
    root.close()
    return Case(name=name, params=params, pose=pose, branch=branch, wrench=wrench,
                reference=reference, fem=fem, max_condition=max_condition, path=path, raw=data)


def _robot(robot: Section) -> RobotParameters:
    a = robot.number("a", positive=True)
    platform = robot.section("platform")
    h = [platform.number(k, positive=True) for k in ("h1", "h2", "h3")]
    platform.close()
    offsets = robot.section("offsets")
    d1, d2 = (offsets.number(k, positive=True) for k in ("d1", "d2"))
    d3 = offsets.number("d3", nonnegative=True)
    offsets.close()
    bars = robot.section("bars")
    if bars.has("length"):
        if bars.has("b1") or bars.has("b2"):
            raise CaseError(f"{bars.path}: give either length or b1 and b2, not both")
        b1 = b2 = bars.number("length", positive=True)
    else:
        if not (bars.has("b1") or bars.has("b2")):
            bars.raw("length", alternative="or give b1 and b2")
        b1, b2 = bars.number("b1", positive=True), bars.number("b2", positive=True)
    count = bars.number("count", 2, positive=True, integer=True)
    E = bars.number("E", positive=True)
    area = _law(bars.raw("area"), bars.key_path("area"), "m^2")
    inertia_value = bars.raw("inertia", None)
    inertia = None if inertia_value is None else _law(inertia_value, bars.key_path("inertia"), "m^4")
    model = bars.string("model", "tapered", choices=BAR_MODELS)
    bars.close()
    drives = robot.section("drives")
    lead = drives.number("lead", positive=True)
    gear_ratio = drives.number("gear_ratio", positive=True)
    k_tor = _k_tor(drives)
    drives.close()
    robot.close()
    try:
        return RobotParameters(a=a, h1=h[0], h2=h[1], h3=h[2], d1=d1, d2=d2, d3=d3, b1=b1, b2=b2,
                               E=E, area=area, bar_count=count, bar_model=model, bar_inertia=inertia,
                               lead=lead, gear_ratio=gear_ratio, k_tor=k_tor)
    except ValueError as exc:
        raise CaseError(f"robot: {exc}") from None


def _law(value: Any, path: str, unit: str) -> LinearLaw:
    """A number (uniform) or {start, end}: linear along the bar from R (start) to A/B (end), > 0."""
    if not isinstance(value, dict):
        v = check_number(value, path)
        if v <= 0:
            raise CaseError(f"{path}: must be > 0, got {v!r} {unit}")
        return LinearLaw(v, v)
    law = Section(value, path)
    start, end = law.number("start"), law.number("end")
    law.close()
    for key, v in (("start", start), ("end", end)):
        if v <= 0:
            raise CaseError(
                f"{law.key_path(key)}: the law must stay > 0 along the whole bar, "
                f"got {v!r} {unit} at the {'R' if key == 'start' else 'platform'} end"
            )
    return LinearLaw(start, end)


def _k_tor(drives: Section) -> tuple[float, float, float]:
    value = drives.raw("k_tor")
    path = drives.key_path("k_tor")
    if isinstance(value, list):
        if len(value) != 3:
            raise CaseError(f"{path}: give one value or a list of 3 (motors 1, 2, 3), got {len(value)} values")
        return tuple(check_number(v, f"{path}[{i}]", positive=True) for i, v in enumerate(value))
    k = check_number(value, path, positive=True)
    return (k, k, k)


def _pose(pose: Section) -> tuple[NDArray[np.float64], str]:
    y = pose.number("y")
    z = pose.number("z")
    if pose.has("phi") and pose.has("phi_deg"):
        raise CaseError(f"{pose.path}: give phi (rad) or phi_deg, not both")
    phi = pose.number("phi") if pose.has("phi") else np.radians(pose.number("phi_deg"))
    branch = pose.string("branch", "++", choices=BRANCHES)
    pose.close()
    return np.array([y, z, phi]), branch


def _wrench(wrench: Section) -> NDArray[np.float64]:
    values = np.array([wrench.number(k, 0.0) for k in ("fy", "fz", "mx")])
    wrench.close()
    return values


def _reference(reference: Section | None) -> dict[str, Any]:
    if reference is None:
        return {}
    out: dict[str, Any] = {}
    for key in list(reference.data):
        if key == "source":
            out["source"] = reference.string("source")
            continue
        column = reference.section(str(key))
        values: dict[str, float] = {}
        for q in ("dy", "dz"):
            if column.has(q):
                values[q] = column.number(q)
        if column.has("dphi") and column.has("dphi_deg"):
            raise CaseError(f"{column.path}: give dphi (rad) or dphi_deg, not both")
        if column.has("dphi"):
            values["dphi"] = column.number("dphi")
        elif column.has("dphi_deg"):
            values["dphi"] = float(np.radians(column.number("dphi_deg")))
        column.close()
        out[str(key)] = values
    reference.close()
    return out


def _fem(fem: Section | None) -> FemOptions:
    if fem is None:
        return FemOptions()
    n = fem.number("elements_per_bar", FemOptions.elements_per_bar, positive=True, integer=True)
    taper = fem.string("taper", FemOptions.taper, choices=TAPERS)
    fem.close()
    return FemOptions(elements_per_bar=n, taper=taper)
