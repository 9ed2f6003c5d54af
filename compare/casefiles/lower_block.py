"""The ``machine:`` block of a spatial machine of lower mobility -- a 3-PRS head, a linear (P-Pa,
Orthoglide) or rotary (R-Pa) Delta, a Tricept -- read into the descriptions of
:mod:`analytic.spatial.lower`, wrapped in a :class:`LowerMachine`.  Every error names its key
path.  The block (lengths m, moduli Pa, stiffnesses N/m or N m/rad, angles deg in ``*_deg``)::

    machine:
      name: text
      platform: {points: {A1: [x, y, z], ...}}     # platform frame; P = [0, 0, 0] implied
      ground:   {points: {G1: [x, y, z], ...}}     # optional
      legs:
        # a 3-PRS: three of
        - type: PRS
          actuated: 1                               # the slider
          platform: A1                              # the spherical joint
          rail: {origin: G1 or [x, y, z], direction: [dx, dy, dz]}
          revolute: {axis: [dx, dy, dz]}            # fixed to the slider, normal to the rail
          bar: {length, E, G, area, Iy, Iz, J | section}   # local z = the revolute axis
          drive: {k} | {lead, gear_ratio, k_tor}
        # a Delta: three P-Pa (linear, Orthoglide) or three R-Pa (rotary) legs
        - type: P-Pa | R-Pa
          actuated: 1                               # the slider (P-Pa) or the crank's revolute (R-Pa)
          platform: A1                              # the distal cross-bar's midpoint
          rail: {origin, direction}                 # P-Pa
          offset: [x, y, z]                         # P-Pa, optional: slider -> proximal cross-bar midpoint
          base: B1 or [x, y, z]                     # R-Pa: the crank's centre
          crank: {length, axis, zero, E, G, area, Iy, Iz, J | section}    # R-Pa
          parallelogram: {length, cross_bar: [dx, dy, dz], count, E, G, area | section}
          drive: {k} | {lead, gear_ratio, k_tor} (P-Pa) | {k_rot, gear_ratio} (R-Pa)
        # a Tricept: three UPS legs (as in a 6-UPS, docs/spatial-machines.md) and the central
        - type: UP
          base: O or [x, y, z]                      # the central universal joint
          tube: {end, E, G, area, Iy, Iz, J | section}   # end: C's distance above P, m (default 0)

``cross_bar`` is the vector from one bar's joint to the other's (m, ground axes; an R-Pa's along
its crank axis); both bars of a parallelogram share its section.  A bar, crank, parallelogram or
tube with none of E, G, area, Iy, Iz, J, section, count is rigid.  The pose keys are the
machine's independent coordinates (:data:`compare.casefiles.axes.MOBILITY_POSE_NAMES`): a 3-PRS
sets z, rx, ry (x, y, rz are parasitic, solved), a Delta x, y, z (rx = ry = rz = 0), a Tricept P's
x, y, z (rx, ry, rz follow from its central leg).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product
from typing import Any

import numpy as np

from analytic.spatial.lower import DeltaLeg, DeltaMachine, PRSLeg, PRSMachine, TriceptMachine

from compare.casefiles.axes import MOBILITY_DEPENDENT_NAMES, MOBILITY_POSE_NAMES
from compare.casefiles import spatial_study
from compare.casefiles.block_parts import (actuated, direction, drive, leg_list, platform_points,
                                           point_ref, points, vector)
from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section
from compare.casefiles.spatial_block import LOWER_LEG_TYPES, _crank, _leg as ups_leg, _link, _normal
from compare.casefiles.study_values import either_angle, grid_axis, length, listed_poses

KNOWN = "a 3-PRS has three PRS legs; a Delta three P-Pa (linear, Orthoglide) or three R-Pa (rotary) legs; a " \
        "Tricept three UPS legs and one passive UP leg"
DRIVEN = {"PRS": "the slider (1)", "P-Pa": "the slider (1)", "R-Pa": "the crank's revolute (1)"}
FOREIGN = {"PRS": ("base", "crank", "parallelogram", "offset", "tube"),
           "P-Pa": ("base", "crank", "revolute", "bar", "tube"),
           "R-Pa": ("rail", "offset", "revolute", "bar", "tube"),
           "UP": ("actuated", "rail", "offset", "crank", "revolute", "bar", "parallelogram", "drive", "platform")}
WHY_FOREIGN = {"base": "its ground point is its rail's origin (rail.origin)", "crank": "only an R-Pa leg has a crank",
               "parallelogram": "only a P-Pa or R-Pa leg ends in a parallelogram",
               "offset": "only a P-Pa leg's slider carries an offset", "tube": "only the Tricept's UP leg has a tube",
               "revolute": "only a PRS leg has a revolute between its slider and its bar",
               "bar": "its rods are the parallelogram's (parallelogram:)", "rail": "only a PRS or P-Pa leg runs on a rail",
               "actuated": "the central leg is passive", "drive": "the central leg is passive",
               "platform": "its tube is fixed to the platform on P's z axis"}
PATHS = {"axis": "revolute.axis", "bar_length": "bar.length", "half_bar": "parallelogram.cross_bar",
         "parallelogram": "parallelogram", "central.tube_end": "tube.end"}
"""The case key of each path a description's check names (its last component)."""


@dataclass(frozen=True)
class LowerMachine:
    """A machine of lower mobility as a case holds it: ``kind`` "3-PRS", "Delta" or "Tricept",
    ``model`` its description (:class:`PRSMachine`, :class:`DeltaMachine`,
    :class:`TriceptMachine`), ``leg_types`` in leg order, the ``platform`` and ``ground`` points."""

    kind: str
    model: Any
    leg_types: tuple[str, ...]
    platform: dict = field(default_factory=dict)
    ground: dict = field(default_factory=dict)
    name: str = ""

    n_dof = 6
    """The wrench (fx .. mz) and deflection (dx .. rz) components: always six."""
    mobility = 3

    @property
    def pose_names(self) -> tuple[str, ...]:
        """The independent coordinates (m, rad) a pose sets."""
        return MOBILITY_POSE_NAMES[self.kind]

    @property
    def dependent_names(self) -> tuple[str, ...]:
        """The pose coordinates the machine's legs set (solved, reported)."""
        return MOBILITY_DEPENDENT_NAMES[self.kind]

    @property
    def actuated_legs(self) -> tuple[int, ...]:
        return tuple(k for k, t in enumerate(self.leg_types) if t != "UP")

    @property
    def n_legs(self) -> int:
        """The actuated legs (a drive each)."""
        return len(self.actuated_legs)

    @property
    def branches(self) -> tuple[str, ...]:
        """"+"/"-" per leg (the slider or crank's root); the Tricept's UPS legs have one mode."""
        if self.kind == "Tricept":
            return ("",)
        return tuple("".join(p) for p in product("+-", repeat=3))

    @property
    def beam_count(self) -> int:
        """Beam members of one pose's FE frame (bars, rods, cranks, the tube)."""
        counts = {"PRS": 1, "P-Pa": 2, "R-Pa": 3, "UPS": 1, "UP": 1}
        return sum(counts[t] for t in self.leg_types)

    @property
    def size(self) -> float:
        """m: the largest distance of a platform or ground point or a leg's base from the origin,
        or of a bar, rod or crank length."""
        values = [float(np.linalg.norm(p)) for p in list(self.platform.values()) + list(self.ground.values())]
        for leg in self.model.legs:
            for key in ("rail_origin", "base"):
                values.append(float(np.linalg.norm(getattr(leg, key, (0.0, 0.0, 0.0)))))
            values += [getattr(leg, key, None) or 0.0 for key in ("bar_length", "rod_length", "crank_length")]
        if self.kind == "Tricept":
            values.append(float(np.linalg.norm(self.model.centre)))
        return max(values + [1e-300])


def is_lower(section: Section) -> bool:
    """Whether a ``machine:`` block has a leg only a machine of lower mobility has."""
    legs = section.data.get("legs")
    return any(isinstance(leg, dict) and leg.get("type") in LOWER_LEG_TYPES for leg in
               (legs if isinstance(legs, list) else []))


def machine_kind(types: list, path: str) -> str:
    """"3-PRS", "Delta" or "Tricept" from the legs' types; a mix no known machine has, or the
    wrong count, refused naming the first leg that does not fit."""
    first = next(t for t in types if t in LOWER_LEG_TYPES)
    if first == "PRS":
        kind, fits, count = "3-PRS", ("PRS",), {"PRS": 3}
    elif first in ("P-Pa", "R-Pa"):
        kind, fits, count = "Delta", (first,), {first: 3}
    else:
        kind, fits, count = "Tricept", ("UPS", "UP"), {"UPS": 3, "UP": 1}
    for k, t in enumerate(types):
        if t not in fits:
            where = f"{path}[{k}].type"
            raise CaseError(f"{where}: {t!r} with {first!r} legs makes no machine the tool knows ({KNOWN})", where)
    for t, n in count.items():
        got = types.count(t)
        if got != n:
            raise CaseError(f"{path}: a {kind} has {n} {t} leg{'s' if n > 1 else ''}, got {got} ({KNOWN})", path)
    return kind


def parse_lower_machine(section: Section) -> LowerMachine:
    """The machine of a ``machine:`` block with lower-mobility legs (the module docstring)."""
    name = section.name("name", "")
    legs_value, path = leg_list(section)
    types = [leg.get("type") if isinstance(leg, dict) else None for leg in legs_value]
    kind = machine_kind(types, path)
    platform = platform_points(section, 3)
    ground = points(section.section("ground", required=False), 3)
    blocks = [Section(leg, f"{path}[{k}]") for k, leg in enumerate(legs_value)]
    for block in blocks:
        _refuse_foreign(block)
        if block.data.get("platform") is not None and block.data.get("type") != "UP":
            _platform_point(block, platform)
    if kind == "3-PRS":
        model = PRSMachine(tuple(_prs_leg(b, ground, platform) for b in blocks), name)
    elif kind == "Delta":
        model = DeltaMachine(tuple(_delta_leg(b, ground, platform) for b in blocks), name)
    else:
        ups = tuple(ups_leg(b, ground) for b, t in zip(blocks, types) if t == "UPS")
        centre, tube, end = _central(blocks[types.index("UP")], ground)
        model = TriceptMachine(ups, dict(platform), centre, tube, end, name)
    section.close()
    return LowerMachine(kind, _checked(model, section, types), tuple(types), platform, ground, name)


def _checked(model, section: Section, types: list):
    """``model.check()``, its :class:`DescriptionError` a :class:`CaseError` under the case's key
    path (``legs[1].half_bar`` -> ``machine.legs[1].parallelogram.cross_bar``; the Tricept's
    ``central.tube_end`` -> ``machine.legs[3].tube.end``)."""
    from analytic.parts import DescriptionError

    try:
        return model.check()
    except DescriptionError as exc:
        path = exc.path
        if path == "central.tube_end":
            path = f"legs[{types.index('UP')}].central.tube_end"
        head, _, last = path.partition("].")
        path = f"{head}].{PATHS.get(last, last)}" if last else path
        key = f"{section.path}.{path}" if path else section.path
        raise CaseError(f"{key}: {str(exc).split(': ', 1)[-1]}", key) from None


def _refuse_foreign(block: Section) -> None:
    kind = block.data.get("type")
    for key in FOREIGN.get(kind, ()):
        if key in block.data:
            where = block.key_path(key)
            article = "an" if kind in ("R-Pa", "UP") else "a"
            raise CaseError(f"{where}: {article} {kind} leg has no {key} ({WHY_FOREIGN[key]})", where)


def _platform_point(block: Section, platform: dict) -> tuple[float, float, float]:
    name = block.string("platform")
    if name not in platform:
        where = block.key_path("platform")
        raise CaseError(f"{where}: unknown platform point {name!r} (the platform has {', '.join(sorted(platform))})",
                        where)
    return platform[name]


def _rail(block: Section, ground: dict) -> tuple[tuple, tuple]:
    rail = block.section("rail")
    origin = point_ref(rail.raw("origin"), rail.key_path("origin"), ground, 3)
    e = direction(rail.raw("direction"), rail.key_path("direction"), 3)
    rail.close()
    return origin, e


def _prs_leg(block: Section, ground: dict, platform: dict) -> PRSLeg:
    block.string("type")
    actuated(block, "PRS", {"PRS": 1}, DRIVEN)
    b = _platform_point(block, platform)
    origin, e = _rail(block, ground)
    revolute = block.section("revolute")
    axis = direction(revolute.raw("axis"), revolute.key_path("axis"), 3)
    _normal(axis, e, revolute.key_path("axis"), "the rail (rail.direction): the revolute is fixed to the slider")
    revolute.close()
    length, bar = _link(block.section("bar"), ("slider", "platform"), True)
    leg_drive = _drive(block, "P", "PRS")
    name = block.name("name", "")
    block.close()
    return PRSLeg(origin, e, axis, b, length, leg_drive, bar, name)


def _delta_leg(block: Section, ground: dict, platform: dict) -> DeltaLeg:
    kind = block.string("type")
    actuated(block, kind, {"P-Pa": 1, "R-Pa": 1}, DRIVEN)
    fields: dict[str, Any] = {"kind": kind, "platform_point": _platform_point(block, platform)}
    if kind == "P-Pa":
        fields["base"], fields["rail"] = _rail(block, ground)
        fields["offset"] = vector(block.raw("offset", [0.0, 0.0, 0.0]), block.key_path("offset"), 3,
                                  "an offset [x, y, z] in m (ground axes, slider to the proximal cross-bar's midpoint)")
    else:
        fields["base"] = point_ref(block.raw("base"), block.key_path("base"), ground, 3)
        fields.update(_crank(block.section("crank"), ("crank-axis", "parallelogram")))
    pa = block.section("parallelogram")
    cross = np.array(vector(pa.raw("cross_bar"), pa.key_path("cross_bar"), 3,
                            "a cross-bar [dx, dy, dz] in m (from one bar's joint to the other's)"))
    if not np.linalg.norm(cross) > 0:
        raise CaseError(f"{pa.key_path('cross_bar')}: the cross-bar has zero length: the two bars lie on one line and "
                        "hold no rotation", pa.key_path("cross_bar"))
    fields["half_bar"] = tuple(float(v) for v in cross / 2)
    fields["rod_length"], bar = _link(pa, ("proximal cross-bar", "distal cross-bar"), True)
    fields["bars"] = None if bar is None else (bar, bar)
    fields["drive"] = _drive(block, "P" if kind == "P-Pa" else "R", kind)
    fields["name"] = block.name("name", "")
    block.close()
    return DeltaLeg(**fields)


def _drive(block: Section, joint: str, kind: str):
    section = block.section("drive", required=False)
    return None if section is None else drive(section, joint, kind, "an R-Pa leg")


def _central(block: Section, ground: dict):
    """The Tricept's passive leg: (O (3,), the tube's SpaceBar or None, tube end m)."""
    block.string("type")
    centre = point_ref(block.raw("base"), block.key_path("base"), ground, 3)
    tube = block.section("tube", required=False)
    bar, end = None, 0.0
    if tube is not None:
        end = tube.number("end", 0.0, nonnegative=True)
        _, bar = _link(tube, ("central joint", "platform"), False)
    block.name("name", "")
    block.close()
    return centre, bar, end


def parse_lower_pose(pose: Section, machine: LowerMachine) -> tuple[np.ndarray, str]:
    """The independent coordinates (m, rad) of a ``pose`` section and its branch; a key the
    machine's legs set is refused, naming what the machine sets."""
    return np.array(lower_pose_values(pose, machine)), _branch(pose, machine)


def _branch(section: Section, machine: LowerMachine) -> str:
    """The section's ``branch`` (the Tricept has none); the section closed."""
    if machine.kind == "Tricept":
        if section.has("branch"):
            where = section.key_path("branch")
            raise CaseError(f"{where}: a Tricept's UPS legs have one assembly mode each: leave branch out", where)
        branch = ""
    else:
        branch = section.string("branch", "+++", choices=machine.branches)
    section.close()
    return branch


def lower_pose_values(pose: Section, machine: LowerMachine) -> list[float]:
    """The values of the machine's pose names (angles as ``rx`` rad or ``rx_deg`` deg), in order."""
    refuse_dependent(pose, machine)
    return [either_angle(pose, name) if name.startswith("r") else pose.number(name) for name in machine.pose_names]


def refuse_dependent(section: Section, machine: LowerMachine) -> None:
    """Refuse, by key, a coordinate the machine's legs set (or a planar phi) in ``section``."""
    sets = ", ".join(machine.pose_names)
    for key in machine.dependent_names + ("phi",):
        for given in (key, f"{key}_deg"):
            if given in section.data:
                where = section.key_path(given)
                why = "is parasitic (solved from the legs' constraints, reported)" if machine.kind == "3-PRS" else \
                    ("is held at 0 by the parallelograms" if machine.kind == "Delta" else
                     "follows from the central leg (solved, reported)")
                raise CaseError(f"{where}: a {machine.kind} sets {sets}; {key} {why}", where, at_key=True)


def parse_lower_trajectory(traj: Section, machine: LowerMachine, limits, reach: float):
    """(the fields of its compare.casefiles.case.Study, branch) of a lower-mobility machine's ``trajectory``: ``poses`` (a list of its
    pose keys) for every kind; a ``line``, ``circle`` or ``helix`` of P
    (:func:`compare.casefiles.spatial_study.parametric`) where the pose keys are P's x, y, z
    (Delta, Tricept); ``csv`` refused."""
    shapes = [k for k in spatial_study.SHAPES if k in traj.data]
    if len(shapes) != 1:
        raise CaseError(f"{traj.path}: give exactly one of line, circle, helix or poses (found "
                        f"{', '.join(shapes) or 'none'})", traj.path)
    shape = shapes[0]
    refuse_dependent(traj, machine)
    if shape == "csv" or (shape != "poses" and machine.pose_names != ("x", "y", "z")):
        where = traj.key_path(shape)
        raise CaseError(f"{where}: a {machine.kind}'s trajectory is a list of its poses "
                        f"({{{', '.join(machine.pose_names)}}}: trajectory.poses)"
                        + ("" if shape == "csv" else "; a line, circle or helix of P is a Delta's or a Tricept's"),
                        where, at_key=True)
    magnification = traj.number("magnification", positive=True) if traj.has("magnification") else None
    if shape == "poses":
        poses, parameter, label, text = listed_poses(traj, limits, f"{{{', '.join(machine.pose_names)}}}",
                                                     lambda pose: lower_pose_values(pose, machine))
    else:
        path3 = spatial_study.parametric(traj, shape, limits, reach)
        poses, parameter, label = path3.poses[:, :3], path3.parameter, path3.label
        text = path3.text.rsplit(", rx = ", 1)[0]
    branch = _branch(traj, machine)
    return {"kind": "trajectory", "poses": poses, "parameter": parameter, "parameter_label": label,
            "description": text, "magnification": magnification}, branch


def parse_lower_workspace(ws: Section, machine: LowerMachine, limits, reach: float):
    """(the fields of its compare.casefiles.case.Study, branch) of a lower-mobility machine's ``workspace``: a slice of its pose space --
    each pose key a number or a range ``{start, stop, points}`` (angles in ``*_deg`` keys, deg),
    exactly two of them ranges -- flattened with the second range varying fastest."""
    refuse_dependent(ws, machine)
    axes, names, fixed = [], [], {}
    for name in machine.pose_names:
        key = f"{name}_deg" if name.startswith("r") and f"{name}_deg" in ws.data else name
        value = ws.raw(key)
        if isinstance(value, dict):
            spec = Section(value, ws.key_path(key))
            start, stop = spec.number("start"), spec.number("stop")
            n = spec.number("points", positive=True, integer=True)
            spec.close()
            if n < 2 or not stop > start:
                raise CaseError(f"{spec.path}: a range needs points >= 2 and stop > start", spec.path)
            limits.refuse("points", n, f"the points of {key}", spec.key_path("points"))
            axis = grid_axis(start, stop, int(n))
            axes.append(np.radians(axis) if key.endswith("_deg") else axis)
            names.append(name)
        else:
            fixed[name] = either_angle(ws, name) if name.startswith("r") else length(ws.number(key), reach,
                                                                                      ws.key_path(key))
    if len(axes) != 2:
        raise CaseError(f"{ws.path}: a {machine.kind}'s map is a slice: exactly two of {', '.join(machine.pose_names)} "
                        f"are ranges {{start, stop, points}}, got {len(axes)}", ws.path)
    limits.refuse("points", len(axes[0]) * len(axes[1]), "the points of the map", ws.path)
    near = ws.number("near_singular_condition", 100.0, positive=True)
    branch = _branch(ws, machine)
    a, b = np.meshgrid(axes[0], axes[1], indexing="ij")
    columns = {names[0]: a.ravel(), names[1]: b.ravel(), **{k: np.full(a.size, v) for k, v in fixed.items()}}
    poses = np.column_stack([columns[name] for name in machine.pose_names])
    shown = ", ".join(f"{k} = {np.degrees(v):g} deg" if k.startswith("r") else f"{k} = {v:g} m" for k, v in fixed.items())
    text = (f"slice over {names[0]} ({len(axes[0])} points) and {names[1]} ({len(axes[1])} points) at {shown}")
    return {"kind": "workspace", "poses": poses, "parameter": np.arange(len(poses), dtype=float),
            "description": text, "grid": tuple(axes), "near_singular_condition": near, "grid_names": tuple(names)}, branch


def refuse_lower_studies(root: Section) -> None:
    """What a lower-mobility machine's case cannot run yet, refused by key (never read and
    ignored): cond(A)'s limit ``analysis.max_condition`` (its singular poses are refused by the
    margins of its wrenches, 1e-9; ``analysis.loaded`` is read as for any machine); reference
    values away from a pose report (as a spatial machine's); a spec's margins the machine has no
    quantity for (cond(A), serial margins)."""
    if "reference" in root.data and "pose" not in root.data:
        raise CaseError("reference: reference values are compared in a pose report: give a pose of the machine's own "
                        "coordinates, or leave reference out of a trajectory or workspace", "reference", at_key=True)
    if "reference" in root.data and "detail" in root.data:
        raise CaseError("reference: reference values are compared in the pose report; a case with detail prints the "
                        "assumption report, which does not read them: leave one out", "reference", at_key=True)
    spec = root.data.get("spec")
    for key, why in (("max_condition", "its singular poses are refused by its wrenches' margins (s_min / s_max "
                                       "below 1e-9), not by cond(A)"),
                     ("min_serial_margin_deg", "no serial margin in degrees is defined for its legs")):
        if isinstance(spec, dict) and key in spec:
            raise CaseError(f"spec.{key}: not a margin of a machine of lower mobility (3-PRS, Delta, Tricept): {why}",
                            f"spec.{key}", at_key=True)
    analysis = root.data.get("analysis")
    if isinstance(analysis, dict) and "max_condition" in analysis:
        raise CaseError("analysis.max_condition: not used by a machine of lower mobility (3-PRS, Delta, Tricept) -- "
                        "its singular poses are refused by its wrenches' margins", "analysis.max_condition", at_key=True)


def parse_lower_masses(section: Section, machine: LowerMachine):
    """The ``masses`` block of a lower-mobility machine: the rigid bodies on the platform
    (:func:`compare.casefiles.spatial_masses.parse_spatial_masses`); the legs' masses
    (carriages, densities) refused by key -- no model of this machine weighs its legs yet."""
    from compare.casefiles.spatial_masses import parse_spatial_masses

    for key in ("carriages", "carriage", "bar_density", "crank_density"):
        if key in section.data:
            where = section.key_path(key)
            raise CaseError(f"{where}: the legs of a {machine.kind} are massless in both models yet: give the "
                            "platform's (and spindle's) mass only", where, at_key=True)
    return parse_spatial_masses(section, machine)
