"""YAML case file -> :class:`Case`: checked, in SI units (degrees only in keys ending ``_deg``).

The format is documented key by key in docs/case-files.md.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.geometry import BAR_MODELS, RobotParameters
from analytic.kinematics import BRANCHES
from analytic.spatial import SpatialMachine
from analytic.statics import DEFAULT_MAX_CONDITION
from analytic.structure import DEFAULT_JOINT_STIFFNESS, DEFAULT_SECTIONS, Detail, MemberSection

from compare.casefiles import yaml12
from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, WRENCH_NAMES
from compare.casefiles.errors import CaseError
from compare.casefiles.inputs import read_text
from compare.casefiles.limits import Limits
from compare.casefiles.pose_csv import read_pose_csv
from compare.casefiles.schema import Section, check_number
from compare.casefiles.study_values import ANGLE_MAX_DEG, FAR, grid_axis  # noqa: F401 (ANGLE_MAX_DEG: re-exported)
from compare.casefiles.study_values import angle as _angle, either_angle as _either_angle, length as _length
from compare.casefiles.study_values import listed_poses
from compare.casefiles.spatial_block import check_spatial_pose, spatial_machine_size
from compare.casefiles.yaml12 import short
from compare.casefiles.laws import section_laws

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
    elements_per_member : int
        Beam elements along each member of the detailed model (platform, offsets, guide rod,
        columns); uniform members are exact with one.
    """

    elements_per_bar: int = 8
    taper: str = "exact"
    elements_per_member: int = 1


STUDIES = ("pose", "trajectory", "workspace")
ROOT_KEYS = ("name", "description", "limits", "machine", "robot", *STUDIES, "wrench", "reference", "fem", "detail",
             "masses", "spec", "indices", "analysis")
"""The top-level keys of a case: none of them is ever offered as a misspelling of another."""


@dataclass(frozen=True)
class Study:
    """The poses a case asks for.

    Attributes
    ----------
    kind : {"pose", "trajectory", "workspace"}
    poses : (n, 3) ndarray
        (y, z, phi), m, m, rad; a workspace grid is flattened with z varying fastest.  A point
        platform's poses carry phi = 0 (it has no orientation; phi moves none of its points).
        A spatial machine's: (n, 6) (x, y, z, rx, ry, rz), m and rad, its grid flattened with
        the last of ``grid_names`` varying fastest.
    parameter : (n,) ndarray
        Abscissa for plots along a trajectory (circle: angle in deg; line: arc length in m;
        a list: the point index).
    parameter_label : str
    description : str
        One line saying what the poses are, for reports.
    magnification : float or None
        Factor for the deformed path in plots; None: automatic.
    grid : tuple of (ny,) and (nz,) ndarrays, or None
        The workspace axes, m (a spatial machine's: two or three axes along ``grid_names``, m
        and rad).
    near_singular_condition : float
        cond(A) above which a workspace point is drawn as near-singular.
    """

    kind: str
    poses: NDArray[np.float64]
    parameter: NDArray[np.float64]
    parameter_label: str = "point"
    description: str = ""
    magnification: float | None = None
    grid: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    near_singular_condition: float = 100.0
    grid_names: tuple[str, ...] = ("y", "z")
    """The pose coordinates the grid's axes run along: ("y", "z") in the plane; a spatial
    machine's two (a slice, e.g. ("x", "rz")) or ("x", "y", "z") (a 3D grid), its axes in m and rad."""


@dataclass(frozen=True)
class Case:
    """One analysis: the machine, a pose, a wrench, optional paper references.

    Attributes
    ----------
    name : str
    params : RobotParameters
    pose : (3,) ndarray or None
        (y, z, phi) of the tool point P, m, m, rad, for a single-pose case; None for a
        trajectory or workspace case.  A spatial machine's: (6,) (x, y, z, rx, ry, rz), m and
        rad, R = Rz(rz) Ry(ry) Rx(rx).
    branch : str
        Inverse-kinematics branch used for the analysis.
    wrench : (3,) ndarray
        (f_y, f_z, m_x) at P, N, N, N m; (2,) of (f_y, f_z) for a point platform (a machine of
        two legs, ``machine.n_dof`` 2); (6,) of (f_x, f_y, f_z, m_x, m_y, m_z) at P in ground
        axes for a spatial machine (``machine.n_dof`` 6).
    reference : dict
        ``{"source": str, column: {"dy": m, "dz": m, "dphi": rad}}``, converted to SI; empty
        when the case gives none.
    fem : FemOptions
    detail : analytic.structure.Detail or None
        The assumptions to relax (case key ``detail``); a case with one prints the assumption
        report.
    max_condition : float
        cond(A) above which the pose is refused as singular.
    study : Study
        The poses to analyse (one for a single-pose case).
    path : Path or None
        The file the case was read from.
    raw : dict
        The parsed YAML, for reports that echo the case.
    limits : Limits
        The caps the case was checked against (docs/case-files.md, "Limits").
    inputs : tuple of Path
        Every file the case was read from (the case file, a trajectory CSV): ``--out`` never
        writes over them.
    """

    name: str
    params: RobotParameters
    pose: NDArray[np.float64] | None
    branch: str
    wrench: NDArray[np.float64]
    reference: dict[str, Any] = field(default_factory=dict)
    fem: FemOptions = FemOptions()
    detail: Detail | None = None
    max_condition: float = DEFAULT_MAX_CONDITION
    study: Study | None = None
    path: Path | None = None
    raw: dict[str, Any] = field(default_factory=dict)
    limits: Limits = Limits()
    inputs: tuple[Path, ...] = ()
    machine: Any = None
    """An analytic.planar.PlanarMachine for a case with a ``machine:`` block (``params`` is None then);
    an analytic.spatial.SpatialMachine where the block is spatial (points [x, y, z])."""
    spec: "Spec | None" = None
    """The stiffness specification (case key ``spec``) of the indices; None: the case's wrench."""
    length_scale: float | None = None
    """``indices.length_scale`` (m): L_c of the homogenized K; None: the machine's size."""
    masses: Any = None
    """compare.studies.dynamics.Masses of the ``masses`` block, or None."""
    loaded: bool = False
    """``analysis.loaded``: also the stiffness under the case's wrench (as ``--loaded``)."""

    @property
    def spatial(self) -> bool:
        """The case describes a spatial machine (pose and wrench of six components)."""
        return isinstance(self.machine, SpatialMachine)

    @property
    def force_names(self) -> tuple[str, ...]:
        """Names of the joint forces: F_A, F_B, F_Cy for the 2PRR-PPR, F_1.. per leg for a machine."""
        if self.machine is None:
            return ("F_A", "F_B", "F_Cy")
        return tuple(f"F_{k + 1}" for k in range(self.machine.n_legs))

    @property
    def actuator_names(self) -> tuple[str, ...]:
        if self.machine is None:
            return ("f_N1", "f_N2", "f_N3")
        return tuple(f"f_{k + 1}" for k in range(self.machine.n_legs))


@dataclass(frozen=True)
class Spec:
    """A stiffness specification: every wrench with |f| <= force (N) and |m_x| <= moment (N m)
    -- for a spatial machine |(fx, fy, fz)| <= force and |(mx, my, mz)| <= moment -- must
    deflect P by at most max_deflection (m, |(dx, dy, dz)| in space) and turn the platform by at
    most max_rotation (rad, |(rx, ry, rz)| in space); None: no limit on that quantity.  The margins of the regular workspace: every leg at
    least min_serial_margin (rad) from its serial singularity, cond(A) at most max_condition
    (below the tool's own refusal, ``analysis.max_condition``); None: no margin."""

    force: float
    moment: float
    max_deflection: float | None = None
    max_rotation: float | None = None
    source: str = "case"
    min_serial_margin: float | None = None
    max_condition: float | None = None

    @staticmethod
    def from_wrench(wrench) -> "Spec":
        """The default: the case's wrench magnitudes, no limits (a point platform's wrench has no
        moment: its spec's moment is 0 and not shown; a spatial wrench's (6,): |f| and |m| of its
        force and moment vectors)."""
        if len(wrench) == 6:
            return Spec(float(np.linalg.norm(wrench[:3])), float(np.linalg.norm(wrench[3:])), None, None,
                        "the case's wrench")
        moment = float(abs(wrench[2])) if len(wrench) > 2 else 0.0
        return Spec(float(np.hypot(wrench[0], wrench[1])), moment, None, None, "the case's wrench")


SPEC_MAX = 1e150
"""Largest spec force (N) and moment (N m): the models are linear, so beyond any machine's loads
a spec only risks leaving double precision."""


def _spec(spec: Section | None, wrench) -> Spec | None:
    if spec is None:
        return None
    if len(wrench) == 2:  # a point platform: no moment loads it, no rotation to limit
        for key in ("moment", "max_rotation", "max_rotation_deg"):
            if spec.has(key):
                raise CaseError(f"{spec.key_path(key)}: a machine of two legs has a point platform (y, z): no moment "
                                "loads it and it has no rotation; give force and max_deflection", spec.key_path(key))
    # a spec that gives only limits takes its force and moment from the case's wrench (a
    # spatial one's: the magnitudes of its force and moment vectors)
    default = Spec.from_wrench(wrench)
    force = spec.number("force", default.force, nonnegative=True)
    moment = spec.number("moment", default.moment, nonnegative=True) if len(wrench) > 2 else 0.0
    for key, value in (("force", force), ("moment", moment)):
        if value > SPEC_MAX:
            raise CaseError(f"{spec.key_path(key)}: {value:g} is beyond {SPEC_MAX:g}: the models are linear, so scale "
                            "the spec down (the deflections scale with it)", spec.key_path(key))
    deflection = spec.number("max_deflection", None, positive=True) if spec.has("max_deflection") else None
    rotation = None
    if spec.has("max_rotation_deg") and spec.has("max_rotation"):
        raise CaseError(f"{spec.path}: give max_rotation (rad) or max_rotation_deg, not both", spec.path)
    if spec.has("max_rotation_deg"):
        rotation = float(np.radians(spec.number("max_rotation_deg", positive=True)))
    elif spec.has("max_rotation"):
        rotation = spec.number("max_rotation", positive=True)
    margin = None
    if spec.has("min_serial_margin_deg"):
        degrees = spec.number("min_serial_margin_deg", positive=True)
        if not degrees < 90.0:
            raise CaseError(f"{spec.key_path('min_serial_margin_deg')}: {degrees:g} deg leaves no pose (a leg is at "
                            "most 90 deg from its serial singularity): give 0 < value < 90",
                            spec.key_path("min_serial_margin_deg"))
        margin = float(np.radians(degrees))
    condition = spec.number("max_condition", None, positive=True) if spec.has("max_condition") else None
    if condition is not None and not condition >= 1.0:
        raise CaseError(f"{spec.key_path('max_condition')}: {condition:g} leaves no pose (cond(A) >= 1 at every pose): "
                        "give a value >= 1", spec.key_path("max_condition"))
    spec.close()
    return Spec(force, moment, deflection, rotation, min_serial_margin=margin, max_condition=condition)


def _masses(section: Section | None, machine, params):
    """The ``masses`` block (compare.studies.dynamics.Masses); every part optional, none assumed."""
    from compare.casefiles.masses import Masses, read_carriage

    if section is None:
        return None
    if getattr(machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept: the platform's bodies only
        from compare.casefiles.lower_block import parse_lower_masses

        return parse_lower_masses(section, machine)
    if machine is not None and machine.n_dof == 6:
        from compare.casefiles.spatial_masses import parse_spatial_masses

        return parse_spatial_masses(section, machine)
    values: dict[str, Any] = {}
    platform = section.section("platform", required=False)
    if machine is not None and machine.n_dof == 2:  # a point platform: a point mass at P
        for part, key in ((platform, "J"), (section, "spindle")):
            if part is not None and part.has(key):
                raise CaseError(f"{part.key_path(key)}: a machine of two legs has a point platform, a point mass at P "
                                "with no rotation: give masses.platform.m only", part.key_path(key))
    if platform is not None:
        values["platform"] = (platform.number("m", positive=True), platform.number("J", 0.0, nonnegative=True))
        platform.close()
    spindle = section.section("spindle", required=False)
    if spindle is not None:
        m, J = spindle.number("m", positive=True), spindle.number("J", 0.0, nonnegative=True)
        at = spindle.raw("at", [0.0, 0.0])
        path = spindle.key_path("at")
        if isinstance(at, str):
            points = machine.platform if machine is not None else {"P": (0.0, 0.0), "A": (params.h1, 0.0),
                                                                    "B": (-params.h2, 0.0), "C": (0.0, params.h3)}
            if at not in points:
                raise CaseError(f"{path}: unknown platform point {at!r} (the platform has {', '.join(sorted(points))})",
                                path)
            at = list(points[at])
        if not isinstance(at, (list, tuple)) or len(at) != 2:
            raise CaseError(f"{path}: must be a platform point's name or [y, z] in m (platform frame)", path)
        values["spindle"] = (m, J, (check_number(at[0], f"{path}[0]"), check_number(at[1], f"{path}[1]")))
        spindle.close()
    for key in ("carriages", "carriage"):  # "carriages" as the issue spells it; "carriage" kept
        if not section.has(key):
            continue
        if "carriage" in values:
            raise CaseError(f"{section.path}: give carriages or carriage, not both", section.path)
        if machine is not None and not any(leg.type in ("PRR", "PPR") for leg in machine.legs):
            raise CaseError(f"{section.key_path(key)}: the machine has no carriage to weigh (only PRR and PPR legs "
                            "have one; an RPR leg's actuator and an RRR leg's crank are not carriages)",
                            section.key_path(key))
        values["carriage"] = read_carriage(section, key)
    if section.has("bar_density"):
        if machine is not None and not any(leg.bar is not None for leg in machine.legs):
            raise CaseError(f"{section.key_path('bar_density')}: the machine has no bars to weigh (only PRR and RRR "
                            "legs have one; an RPR or PPR leg is its drive)", section.key_path("bar_density"))
        values["bar_density"] = section.number("bar_density", positive=True)
    if section.has("crank_density"):
        if machine is None or not any(leg.crank is not None for leg in machine.legs):
            raise CaseError(f"{section.key_path('crank_density')}: only a machine with bending cranks has cranks",
                            section.key_path("crank_density"))
        values["crank_density"] = section.number("crank_density", positive=True)
    if section.has("gravity"):
        g = section.raw("gravity")
        path = section.key_path("gravity")
        if not isinstance(g, (list, tuple)) or len(g) != 2:
            raise CaseError(f"{path}: must be [g_y, g_z] in m/s^2", path)
        values["gravity"] = (check_number(g[0], f"{path}[0]"), check_number(g[1], f"{path}[1]"))
    section.close()
    if not any(k in values for k in ("platform", "spindle")):
        raise CaseError(f"{section.path}: the machine's modes need the moving platform's mass: give "
                        f"{section.path}.platform {{m, J}} (and/or spindle)", section.path)
    return Masses(**values)


def _length_scale(indices: Section | None, size: float) -> float | None:
    if indices is None:
        return None
    value = indices.number("length_scale", None, positive=True) if indices.has("length_scale") else None
    indices.close()
    if value is not None and not 1e-6 * size <= value <= 1e6 * size:
        path = indices.key_path("length_scale")
        raise CaseError(f"{path}: {value:g} m is more than 1e6 times away from the machine's size ({size:.3g} m): the "
                        "homogenized K would mix units by factors double precision cannot hold", path)
    return value


def load_case(path: str | Path, limits: Limits | None = None) -> Case:
    """Read and check a case file; raise :class:`CaseError` naming the file, ``line:column`` and
    key path.

    ``limits`` (from ``--limit`` flags) override the defaults and the case's own ``limits`` key.
    """
    path = Path(path)
    doc = read_document(path, limits)
    return located(path, doc, lambda: parse_case(doc.data, path, limits))


def read_document(path: Path, limits: Limits | None = None):
    """The parsed YAML of a case file (:class:`compare.casefiles.yaml12` document, with its key marks)."""
    flags = limits or Limits()
    text = read_text(path, flags.case_bytes, "case file", "case_bytes")
    try:
        return yaml12.load(text)
    except yaml12.YamlError as exc:
        where = f":{exc.line}:{exc.column}" if exc.line else ""
        raise CaseError(f"{path}{where}: {exc}") from None


def located(path: Path, doc, parse):
    """``parse()``, its :class:`CaseError` prefixed with ``file:line:column`` of the key path."""
    try:
        return parse()
    except CaseError as exc:
        raise CaseError(f"{_locate(path, doc, exc)}: {exc}") from None


def _locate(path: Path, doc, exc: CaseError) -> str:
    """``file:line:column`` of the key path an error names (its key for an unknown key), or of
    the nearest enclosing section the file has."""
    return locate_key(path, doc, exc.path, exc.at_key)


def locate_key(path: Path, doc, key: str | None, at_key: bool = False) -> str:
    """``file:line:column`` of key path ``key`` (of its key with ``at_key``), or of the nearest
    enclosing section the file has; ``""`` is the document itself, None: the file alone."""
    if key is None:
        return str(path)
    while key:
        mark = (doc.key_marks if at_key else doc.marks).get(key) or doc.marks.get(key)
        if mark is not None:
            return f"{path}:{mark}"
        key = key.rsplit(".", 1)[0] if "." in key else (key.rsplit("[", 1)[0] if "[" in key else "")
    mark = doc.marks.get("")
    return f"{path}:{mark}" if mark is not None else str(path)


def parse_case(data: Any, path: Path | None = None, limits: Limits | None = None) -> Case:
    """Build a :class:`Case` from parsed YAML; raise :class:`CaseError` naming the key path.

    ``limits`` (flags) take precedence over the case's ``limits`` key, which takes precedence
    over the defaults.
    """
    root = Section(data, "", known=ROOT_KEYS)
    name = root.name("name")
    if not name:
        raise CaseError("name: must be one line of text (it heads every report)", "name")
    root.string("description", default="")
    case_limits = _limits(root.section("limits", required=False), limits)
    machine, lower = None, False
    if root.has("machine"):
        if root.has("robot"):
            raise CaseError("give robot (the 2PRR-PPR of the paper) or machine (any planar machine), not both",
                            "machine")
        from compare.casefiles import lower_block
        from compare.casefiles.machine_block import parse_machine

        params, machine = None, parse_machine(root.section("machine"))
        lower = isinstance(machine, lower_block.LowerMachine)
        branches, n_dof = machine.branches, machine.n_dof
        if lower:  # a 3-PRS, Delta, Tricept: its own pose keys
            lower_block.refuse_lower_studies(root)
        elif n_dof == 6:
            _refuse_spatial_studies(root)
    else:
        params = _robot(root.section("robot"))
        branches, n_dof = BRANCHES, 3
    given = [key for key in STUDIES if root.has(key)]
    if len(given) != 1:
        what = "none" if not given else " and ".join(given)
        typo = root.misspelling(*STUDIES) if not given else None
        extra = f"; found {short(typo, 40)} -- a misspelling?" if typo else ""
        raise CaseError(f"give exactly one of pose, trajectory or workspace (found {what}){extra}",
                        "" if typo is None else typo, at_key=typo is not None)
    base = path.parent if path is not None else Path(".")
    inputs = [path] if path is not None else []
    if given[0] == "pose":
        pose, branch = (lower_block.parse_lower_pose(root.section("pose"), machine) if lower
                        else _pose(root.section("pose"), branches, n_dof))
        study = Study("pose", pose[None, :], np.zeros(1), description="single pose")
    elif lower:  # a 3-PRS, Delta, Tricept: its trajectory or slice in its own pose keys
        parse = lower_block.parse_lower_trajectory if given[0] == "trajectory" else lower_block.parse_lower_workspace
        fields, branch = parse(root.section(given[0]), machine, case_limits, FAR * case_size(params, machine))
        pose, study = None, Study(**fields)
    elif given[0] == "trajectory":
        pose, (study, branch) = None, _trajectory(root.section("trajectory"), base, case_limits, inputs, branches,
                                                  FAR * case_size(params, machine), n_dof)
    else:
        pose, (study, branch) = None, _workspace(root.section("workspace"), case_limits, branches,
                                                 FAR * case_size(params, machine), n_dof)
    wrench = _check_wrench_scale(_wrench(root.section("wrench"), n_dof))
    reference = _reference(root.section("reference", required=False), n_dof, machine if lower else None)
    fem = _fem(root.section("fem", required=False), case_limits)
    detail_section, spatial_detail = root.section("detail", required=False), None
    if detail_section is not None and lower:  # joints and a Delta's cross-bars relax the ideal parts
        from compare.casefiles.lower_detail import parse_lower_detail

        detail_section, spatial_detail = None, parse_lower_detail(detail_section, machine)
    elif detail_section is not None and n_dof == 6:  # joints and offsets relax the two-force legs
        from compare.casefiles.spatial_detail import parse_spatial_detail

        detail_section, spatial_detail = None, parse_spatial_detail(detail_section, machine)
    if detail_section is not None and machine is not None:
        for key in ("guide_rods", "columns", "column_base_z"):
            if detail_section.has(key):
                path = detail_section.key_path(key)
                raise CaseError(f"{path}: guide rods and columns are parts of the 2PRR-PPR (robot:); for a machine: "
                                "the assumption study relaxes platform, offsets and joints", path)
    if detail_section is not None and machine is not None and machine.n_dof == 2 and detail_section.has("platform"):
        path = detail_section.key_path("platform")
        raise CaseError(f"{path}: a machine of two legs has a point platform (its bars meet in a revolute at P): there "
                        "is no platform to make flexible; offsets and joints apply", path)
    detail = _detail(detail_section) or spatial_detail
    masses = _masses(root.section("masses", required=False), machine, params)
    spec = _spec(root.section("spec", required=False), wrench)
    length_scale = _length_scale(root.section("indices", required=False),
                                 case_size(params, machine))
    analysis = root.section("analysis", required=False)
    max_condition = DEFAULT_MAX_CONDITION
    loaded = False
    if analysis is not None:
        max_condition = analysis.number("max_condition", DEFAULT_MAX_CONDITION, positive=True)
        loaded = analysis.raw("loaded", False)
        if not isinstance(loaded, bool):
            raise CaseError(f"analysis.loaded: must be true or false, got {short(loaded)}", "analysis.loaded")
        analysis.close()
    if spec is not None and spec.max_condition is not None and spec.max_condition > max_condition:
        raise CaseError(f"spec.max_condition: {spec.max_condition:g} is beyond analysis.max_condition = {max_condition:g}, "
                        "where the tool refuses a pose as singular: lower it or raise that one", "spec.max_condition")
    root.close()
    _check_coordinates(study, params, machine)
    if n_dof == 6 and pose is not None and not lower:  # a trajectory's: the models name the legs
        check_spatial_pose(machine, pose, branch)
    bars = 2 if machine is None else 3  # bars and cranks per pose
    if lower:
        bars = machine.beam_count
    elif n_dof == 6:
        bars = sum(1 + (leg.type == "RUS") for leg in machine.legs)
    elements = len(study.poses) * (bars * fem.elements_per_bar + (8 * fem.elements_per_member if detail else 0))
    case_limits.refuse("element_poses", elements, "points x beam elements per pose",
                       "fem" if study.kind == "pose" else study.kind)
    return Case(name=name, params=params, pose=pose, branch=branch, wrench=wrench, reference=reference,
                fem=fem, detail=detail, max_condition=max_condition, study=study, path=path, raw=data,
                limits=case_limits, inputs=tuple(inputs), machine=machine, spec=spec, length_scale=length_scale,
                masses=masses, loaded=loaded)


def _check_coordinates(study: Study, params: RobotParameters | None, machine=None) -> None:
    """Refuse poses so far from the origin that the differences of their coordinates (the bars'
    directions, the platform's points) lose their digits: the rails are endless in the model,
    but double precision is not."""
    size = case_size(params, machine)
    n = 3 if isinstance(machine, SpatialMachine) else 2
    names = "xyz"[3 - n:]
    if getattr(machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept: the translations it sets
        names = [k for k in machine.pose_names if not k.startswith("r")]
    columns = [i for i, k in enumerate(getattr(machine, "pose_names", names)) if k in names]
    far = np.abs(study.poses[:, columns]).max(axis=1) > FAR * size
    if far.any():
        i = int(np.flatnonzero(far)[0])
        key = "pose" if study.kind == "pose" else study.kind
        at = ", ".join(f"{name} = {v:.3g} m" for name, v in zip(names, study.poses[i, columns]))
        where = "" if study.kind == "pose" else f" (point {i})"
        raise CaseError(f"{key}: the pose {at}{where} is more than {FAR:.0e} machine sizes "
                        f"({size:g} m) from the origin, where double precision loses the geometry's digits; move the "
                        "origin nearer the machine", key)


def case_size(params: RobotParameters | None, machine=None) -> float:
    """The machine's size, m: :func:`machine_size`, or the 2PRR-PPR's largest length."""
    return machine_size(machine) if machine is not None else max(getattr(params, k) for k in params.LENGTHS)


def machine_size(machine) -> float:
    """The largest distance of a platform or ground point, a leg base or a length from the origin, m."""
    if isinstance(machine, SpatialMachine):
        return spatial_machine_size(machine)
    if getattr(machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept
        return machine.size
    values = [float(np.hypot(*p)) for p in list(machine.platform.values()) + list(machine.ground.values())]
    for leg in machine.legs:
        values += [float(np.hypot(*leg.base)), leg.bar_length or 0.0, leg.crank_length or 0.0]
    return max(values + [1e-300])


def _limits(section: Section | None, flags: Limits | None) -> Limits:
    """The case's ``limits`` key over the defaults, then the ``--limit`` flags over both."""
    limits = Limits()
    if section is not None:
        changes = {str(k): section.raw(str(k)) for k in list(section.data)}
        if "case_bytes" in changes:
            raise CaseError("limits.case_bytes: the case file is read before its keys; use --limit case_bytes=N",
                            "limits.case_bytes")
        limits = limits.replace(changes, "limits")
    if flags is not None:
        given = {f.name: getattr(flags, f.name) for f in dataclasses.fields(flags)
                 if getattr(flags, f.name) != getattr(Limits(), f.name)}
        limits = limits.replace(given, "--limit")
    return limits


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
            raise CaseError(f"{bars.path}: give either length or b1 and b2, not both", bars.path)
        b1 = b2 = bars.number("length", positive=True)
    else:
        if not (bars.has("b1") or bars.has("b2")):
            bars.raw("length", alternative="or give b1 and b2")
        b1, b2 = bars.number("b1", positive=True), bars.number("b2", positive=True)
    count = bars.number("count", 2, positive=True, integer=True)
    E = bars.number("E", positive=True)
    area, inertia = section_laws(bars, inertia="optional")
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
        part, sep, rest = str(exc).partition(": ")
        if sep and part in ("drives", "bars", "platform", "offsets"):
            raise CaseError(f"robot.{part}: {rest}", f"robot.{part}") from None
        raise CaseError(f"robot: {exc}", "robot") from None


def _k_tor(drives: Section) -> tuple[float, float, float]:
    value = drives.raw("k_tor")
    path = drives.key_path("k_tor")
    if isinstance(value, list):
        if len(value) != 3:
            raise CaseError(f"{path}: give one value or a list of 3 (motors 1, 2, 3), got {len(value)} values", path)
        return tuple(check_number(v, f"{path}[{i}]", positive=True) for i, v in enumerate(value))
    k = check_number(value, path, positive=True)
    return (k, k, k)


def _pose(pose: Section, branches=BRANCHES, n_dof: int = 3) -> tuple[NDArray[np.float64], str]:
    """The pose (:func:`_pose_values`) and the branch of a ``pose`` section."""
    values = _pose_values(pose, n_dof)
    branch = pose.string("branch", branches[0], choices=branches)
    pose.close()
    return np.array(values), branch


def _pose_values(pose: Section, n_dof: int = 3) -> list[float]:
    """(y, z, phi) of a planar pose (phi 0 for a point platform), (x, y, z, rx, ry, rz) of a
    spatial one (``n_dof`` 6: the angles rx ... in rad or rx_deg ... in deg, each 0 where absent);
    the other dimension's keys refused by name."""
    if n_dof == 6:
        _foreign_keys(pose, ("phi", "phi_deg"), "a spatial machine's orientation is rx, ry, rz (fixed-axis X-Y-Z "
                      "angles, R = Rz Ry Rx): give rx_deg, ry_deg, rz_deg (or rx, ry, rz in rad)")
        return [pose.number(key) for key in POSE_NAMES[6][:3]] + [_either_angle(pose, key, 0.0)
                                                                  for key in POSE_NAMES[6][3:]]
    planar = "y, z and phi (or phi_deg)" if n_dof == 3 else "y and z"
    _foreign_keys(pose, SPATIAL_ONLY_POSE, f"a planar machine's pose is {planar}; x, rx, ry, rz belong to a "
                  "spatial machine (points [x, y, z], UPS, PUS or RUS legs)")
    return [pose.number("y"), pose.number("z"), _phi(pose, n_dof)]


def _phi(section: Section, n_dof: int = 3) -> float:
    """phi (rad) or phi_deg (deg) of a section, in rad; one of them is required -- and neither
    given for a point platform (``n_dof`` 2), whose poses carry phi = 0 (it moves no point)."""
    if n_dof == 2:
        for key in ("phi", "phi_deg"):
            if section.has(key):
                raise CaseError(f"{section.key_path(key)}: a machine of two legs has a point platform of 2 DOF (y, z), "
                                f"which has no orientation: leave {key} out", section.key_path(key))
        return 0.0
    return _either_angle(section, "phi")


SPATIAL_ONLY_POSE = ("x", "rx", "ry", "rz", "rx_deg", "ry_deg", "rz_deg")
SPATIAL_ONLY_WRENCH = tuple(k for k in WRENCH_NAMES[6] if k not in WRENCH_NAMES[3])
"""Pose and wrench keys only a spatial machine has."""
SPATIAL_STUDIES_LATER: tuple[str, ...] = ()
"""Keys a spatial case cannot give yet: none (a pose, a trajectory, a map, masses, a detail -- the
assumption study, :mod:`compare.casefiles.spatial_detail` -- and reference values of a pose are
read)."""


def _foreign_keys(section: Section, keys, why: str) -> None:
    """Refuse the first of ``keys`` the section gives, naming it and ``why``."""
    for key in keys:
        if key in section.data:
            raise CaseError(f"{section.key_path(key)}: {why}", section.key_path(key), at_key=True)


def _refuse_spatial_studies(root: Section) -> None:
    """A spatial machine's case is read for a pose, a trajectory or a map (with masses, a detail
    and, beside a pose, reference values): the keys of :data:`SPATIAL_STUDIES_LATER` are refused,
    named, never read as planar."""
    for key in SPATIAL_STUDIES_LATER:
        if key in root.data:
            raise CaseError(f"{key}: not read for a spatial machine yet (points [x, y, z]): give a pose "
                            "{x, y, z, rx_deg, ry_deg, rz_deg} (or a trajectory or workspace of them) and a wrench "
                            "{fx, fy, fz, mx, my, mz}", key, at_key=True)
    if "reference" in root.data and "pose" not in root.data:
        raise CaseError("reference: a spatial machine's reference values are compared in a pose report: give a pose "
                        "{x, y, z, rx_deg, ry_deg, rz_deg}, or leave reference out of a trajectory or workspace",
                        "reference", at_key=True)
    if "reference" in root.data and "detail" in root.data:
        raise CaseError("reference: a spatial machine's reference values are compared in the pose report; a case with "
                        "detail prints the assumption report, which does not read them: leave one out", "reference",
                        at_key=True)


def _point(value: Any, path: str, reach: float = np.inf) -> NDArray[np.float64]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise CaseError(f"{path}: must be a point [y, z] in m, got {short(value)}", path)
    return np.array([_length(check_number(v, f"{path}[{i}]"), reach, f"{path}[{i}]") for i, v in enumerate(value)])


WRENCH_RANGE = (1e-100, 1e150)
"""Smallest and largest |component| (N, N m) of a wrench: the strain energies (|W|^2 times a
compliance) and the energy shares stay in double precision for any compliance within about 1e100
of a machine's (beyond 1e150 the squares overflow)."""


def _check_wrench_scale(wrench: NDArray[np.float64], key: str = "wrench") -> NDArray[np.float64]:
    """Refuse a non-zero wrench whose largest component is outside :data:`WRENCH_RANGE`."""
    largest = float(np.abs(wrench).max())
    low, high = WRENCH_RANGE
    if largest and not low <= largest <= high:
        side = f"below {low:g}: its strain energy underflows double precision (0 J, the energy shares lost)" \
            if largest < low else f"beyond {high:g}: its strain energy overflows double precision"
        raise CaseError(f"{key}: its largest component is {largest:g} (N or N m), {side}; the models are linear, so "
                        "scale the wrench (the deflections and forces scale with it)", key)
    return wrench


def _trajectory(traj: Section, base: Path, limits: Limits, inputs: list[Path], branches=BRANCHES,
                reach: float = np.inf, n_dof: int = 3) -> tuple[Study, str]:
    """circle | line | poses | csv, with phi, branch and the plot magnification; coordinates and
    the radius within ``reach`` (m).  A spatial machine's (``n_dof`` 6): line | circle | helix at
    the trajectory's rx_deg, ry_deg, rz_deg (:mod:`compare.casefiles.spatial_study`), poses | csv
    of six coordinates."""
    names = ("circle", "line", "helix", "poses", "csv") if n_dof == 6 else ("circle", "line", "poses", "csv")
    if n_dof != 6 and traj.has("helix"):
        raise CaseError(f"{traj.key_path('helix')}: a helix leaves the plane: it is a spatial machine's trajectory "
                        "(points [x, y, z]); a planar one is a circle, line, poses or csv", traj.key_path("helix"),
                        at_key=True)
    shapes = [k for k in names if traj.has(k)]
    if len(shapes) != 1:
        raise CaseError(f"{traj.path}: give exactly one of {', '.join(names[:-1])} or csv (found "
                        f"{', '.join(shapes) or 'none'})", traj.path)
    shape = shapes[0]
    branch = traj.string("branch", branches[0], choices=branches)
    magnification = traj.number("magnification", None, positive=True) if traj.has("magnification") else None
    if n_dof == 6:
        from compare.casefiles import spatial_study

        spatial_study.refuse_planar(traj)
        if shape in ("poses", "csv"):
            spatial_study.refuse_orientation(traj, "listed poses" if shape == "poses" else "CSV poses")
    if n_dof == 6 and shape in ("circle", "line", "helix"):
        path3 = spatial_study.parametric(traj, shape, limits, reach)
        poses, parameter, label, text = path3.poses, path3.parameter, path3.label, path3.text
    elif shape in ("circle", "line"):
        phi = _phi(traj, n_dof)
        at_phi = f", phi = {np.degrees(phi):g} deg" if n_dof == 3 else ""
        spec = traj.section(shape)
        n = spec.number("points", positive=True, integer=True)
        if n < 2:
            raise CaseError(f"{spec.key_path('points')}: a {shape} needs at least 2 points, got {n}",
                            spec.key_path("points"))
        limits.refuse("points", n, f"the number of {shape} points", spec.key_path("points"))
        if shape == "circle":
            centre = _point(spec.raw("centre"), spec.key_path("centre"), reach)
            radius = _length(spec.number("radius", positive=True), reach, spec.key_path("radius"))
            start = float(np.degrees(_angle(spec, "start_deg", 0.0)))
            angle = start + 360.0 * np.arange(n) / n
            yz = centre + radius * np.column_stack([np.cos(np.radians(angle)), np.sin(np.radians(angle))])
            parameter, label = angle, "angle on the circle (deg)"
            text = f"circle, centre ({centre[0]:g}, {centre[1]:g}) m, radius {radius:g} m, {n} points{at_phi}"
        else:
            a, b = (_point(spec.raw(k), spec.key_path(k), reach) for k in ("start", "end"))
            t = np.arange(n) / (n - 1)
            yz = a + t[:, None] * (b - a)
            parameter, label = t * np.linalg.norm(b - a), "distance along the line (m)"
            text = f"line from ({a[0]:g}, {a[1]:g}) to ({b[0]:g}, {b[1]:g}) m, {n} points{at_phi}"
        spec.close()
        poses = np.column_stack([yz, np.full(n, phi)])
        if not np.all(np.isfinite(poses)):
            raise CaseError(f"{spec.path}: the {shape} leaves the range of double precision", spec.path)
    elif shape == "poses":
        each = "{x, y, z, rx_deg, ry_deg, rz_deg}" if n_dof == 6 else "{y, z, phi_deg}"
        poses, parameter, label, text = listed_poses(traj, limits, each, lambda pose: _pose_values(pose, n_dof))
    else:
        name = traj.string("csv")
        file = Path(name) if Path(name).is_absolute() else base / name
        poses = read_pose_csv(file, traj.key_path("csv"), limits, n_dof)
        inputs.append(file)
        parameter, label = np.arange(len(poses), dtype=float), "point"
        text = f"{len(poses)} poses from {short(name, 80)}"
    traj.close()
    return Study("trajectory", poses, parameter, label, text, magnification), branch


def _axis(section: Section, key: str, reach: float = np.inf) -> tuple[float, float, int, str]:
    axis = section.section(key)
    start, stop = (_length(axis.number(k), reach, axis.key_path(k)) for k in ("start", "stop"))
    n = axis.number("points", positive=True, integer=True)
    axis.close()
    if n < 2 or not stop > start:
        raise CaseError(f"{axis.path}: needs stop > start and points >= 2, got {start!r}..{stop!r} with {n}",
                        axis.path)
    return start, stop, n, axis.path


def _workspace(ws: Section, limits: Limits, branches=BRANCHES, reach: float = np.inf,
               n_dof: int = 3) -> tuple[Study, str]:
    """A (y, z) grid at a fixed phi (none for a point platform), its bounds within ``reach`` (m);
    a spatial machine's slice or 3D grid (:func:`compare.casefiles.spatial_study.grid`)."""
    if n_dof == 6:
        from compare.casefiles.spatial_study import grid

        branch = ws.string("branch", branches[0], choices=branches)
        near = ws.number("near_singular_condition", 100.0, positive=True)
        spatial = grid(ws, limits, reach)
        ws.close()
        return Study("workspace", spatial.poses, np.arange(len(spatial.poses), dtype=float), "point", spatial.text,
                     None, spatial.axes, near, spatial.names), branch
    y_axis, z_axis = _axis(ws, "y", reach), _axis(ws, "z", reach)
    limits.refuse("points", y_axis[2] * z_axis[2], f"the grid's {y_axis[2]:,} x {z_axis[2]:,} points",
                  ws.path)
    y, z = grid_axis(*y_axis[:3]), grid_axis(*z_axis[:3])
    phi = _phi(ws, n_dof)
    branch = ws.string("branch", branches[0], choices=branches)
    near = ws.number("near_singular_condition", 100.0, positive=True)
    ws.close()
    Y, Z = np.meshgrid(y, z, indexing="ij")
    poses = np.column_stack([Y.ravel(), Z.ravel(), np.full(Y.size, phi)])
    text = f"grid y {y[0]:g}..{y[-1]:g} m ({len(y)}), z {z[0]:g}..{z[-1]:g} m ({len(z)})"
    text += f", phi = {np.degrees(phi):g} deg" if n_dof == 3 else ""
    return Study("workspace", poses, np.arange(len(poses), dtype=float), "point", text, None, (y, z), near), branch


def _wrench(wrench: Section, n_dof: int = 3) -> NDArray[np.float64]:
    """(f_y, f_z, m_x) at P, N, N, N m -- (f_y, f_z) for a point platform (``n_dof`` 2), which a
    moment cannot load (the legs meet in a revolute at P); (f_x, f_y, f_z, m_x, m_y, m_z) at P in
    ground axes for a spatial machine (``n_dof`` 6); each 0 where absent."""
    if n_dof == 2 and wrench.has("mx"):
        raise CaseError(f"{wrench.key_path('mx')}: a machine of two legs has a point platform (a revolute at P): no "
                        "moment loads it; give fy and fz", wrench.key_path("mx"))
    if n_dof == 6:
        values = np.array([wrench.number(k, 0.0) for k in WRENCH_NAMES[6]])
        wrench.close()
        return values
    planar = "fy, fz and mx" if n_dof == 3 else "fy and fz"
    _foreign_keys(wrench, SPATIAL_ONLY_WRENCH, f"a planar machine's wrench is {planar} (in its plane); fx, my, mz "
                  "belong to a spatial machine (points [x, y, z])")
    values = np.array([wrench.number(k, 0.0) for k in ("fy", "fz", "mx")[:n_dof]])
    wrench.close()
    return values


REFERENCE_META = ("source", "note", "pose", "wrench")
"""Keys of a ``reference`` block that are not columns of reference values."""


def _reference(reference: Section | None, n_dof: int = 3, lower=None) -> dict[str, Any]:
    """``reference``: ``source`` and ``note`` (text), the ``pose`` and ``wrench`` the values
    belong to (optional), and columns of reference deflections ``{dy, dz, dphi_deg or dphi}``
    (a spatial machine's: ``{dx, dy, dz, rx_deg or rx, ry_deg or ry, rz_deg or rz}``, each
    optional; rotations stored in rad).  ``lower``: a machine of lower mobility, whose ``pose``
    is its own independent coordinates (:func:`compare.casefiles.lower_block.lower_pose_values`)."""
    if reference is None:
        return {}
    out: dict[str, Any] = {}
    for key in list(reference.data):
        key = str(key)
        if key in ("source", "note"):
            out[key] = reference.string(key)
        elif key == "pose":
            pose = reference.section("pose")
            if lower is not None:
                from compare.casefiles.lower_block import lower_pose_values

                out["pose"] = dict(zip(lower.pose_names, lower_pose_values(pose, lower)))
            elif n_dof == 6:
                out["pose"] = dict(zip(POSE_NAMES[6], _pose_values(pose, 6)))
            else:
                out["pose"] = {"y": pose.number("y"), "z": pose.number("z"), "phi": _phi(pose, n_dof)}
            pose.close()
        elif key == "wrench":
            out["wrench"] = dict(zip(WRENCH_NAMES[n_dof], map(float, _wrench(reference.section("wrench"), n_dof))))
        else:
            out[key] = _reference_column(reference.section(key), n_dof)
    reference.close()
    return out


def _reference_column(column: Section, n_dof: int = 3) -> dict[str, float]:
    values: dict[str, float] = {}
    if n_dof == 6:
        _foreign_keys(column, ("dphi", "dphi_deg"), "a spatial machine's deflection is dx, dy, dz (m) and the small "
                      "rotations rx, ry, rz about the ground axes (rx_deg ... in deg)")
        for q in DEFLECTION_NAMES[6][:3]:
            if column.has(q):
                values[q] = column.number(q)
        for q in DEFLECTION_NAMES[6][3:]:
            if column.has(q) or column.has(f"{q}_deg"):
                values[q] = _either_angle(column, q)
        column.close()
        return values
    for key in ("dphi", "dphi_deg") if n_dof == 2 else ():
        if column.has(key):
            raise CaseError(f"{column.key_path(key)}: a machine of two legs has a point platform (y, z): it does not "
                            "rotate, so there is no dphi to compare", column.key_path(key))
    for q in ("dy", "dz"):
        if column.has(q):
            values[q] = column.number(q)
    if column.has("dphi") and column.has("dphi_deg"):
        raise CaseError(f"{column.path}: give dphi (rad) or dphi_deg, not both", column.path)
    if column.has("dphi"):
        values["dphi"] = column.number("dphi")
    elif column.has("dphi_deg"):
        values["dphi"] = float(np.radians(column.number("dphi_deg")))
    column.close()
    return values


def reference_columns(reference: dict[str, Any]) -> dict[str, dict[str, float]]:
    """The columns of reference values of a parsed ``reference`` block."""
    return {k: v for k, v in reference.items() if k not in REFERENCE_META}


def reference_mismatch(case: "Case") -> str:
    """Why the case's reference values do not belong to its own pose or wrench ("" where they do,
    or where the reference does not say)."""
    ref = case.reference
    out = []
    if "pose" in ref and case.pose is not None:
        p = ref["pose"]
        if getattr(case.machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept: its own pose keys
            if not np.allclose(list(p.values()), case.pose, rtol=1e-9, atol=1e-12):
                out.append("pose " + ", ".join(f"{k} = {np.degrees(v):g} deg" if k.startswith("r") else f"{k} = {v:g} m"
                                               for k, v in p.items()))
        elif len(case.pose) == 6:
            if not np.allclose([p[k] for k in POSE_NAMES[6]], case.pose, rtol=1e-9, atol=1e-12):
                out.append("pose " + ", ".join([f"{k} = {p[k]:g} m" for k in POSE_NAMES[6][:3]]
                                               + [f"{k} = {np.degrees(p[k]):g} deg" for k in POSE_NAMES[6][3:]]))
        elif not np.allclose([p["y"], p["z"], p["phi"]], case.pose, rtol=1e-9, atol=1e-12):
            out.append(f"pose y = {p['y']:g} m, z = {p['z']:g} m, phi = {np.degrees(p['phi']):g} deg")
    if "wrench" in ref:
        w = ref["wrench"]
        if len(case.wrench) == 6:
            if not np.allclose([w[k] for k in WRENCH_NAMES[6]], case.wrench, rtol=1e-9, atol=1e-12):
                out.append("wrench " + ", ".join(f"{k} = {w[k]:g} {'N' if k[0] == 'f' else 'N m'}"
                                                 for k in WRENCH_NAMES[6]))
        elif not np.allclose([w[k] for k in ("fy", "fz", "mx")[:len(case.wrench)]], case.wrench, rtol=1e-9,
                             atol=1e-12):
            moment = f", mx = {w['mx']:g} N m" if "mx" in w else ""
            out.append(f"wrench fy = {w['fy']:g} N, fz = {w['fz']:g} N{moment}")
    return " and ".join(out)


def _detail(detail: Section | None) -> Detail | None:
    """``detail``: each switch false (default), true (the documented default section) or a
    mapping {E, A, I} overriding the default's values; joints: a stiffness in N m/rad,
    "clamped", true (the default stiffness) or false."""
    if detail is None:
        return None
    values: dict[str, Any] = {}
    for name in ("platform", "offsets", "guide_rods", "columns"):
        raw = detail.raw(name, False)
        path = detail.key_path(name)
        if raw is False:
            continue
        default = DEFAULT_SECTIONS[name]
        if raw is True:
            values[name] = default
        elif isinstance(raw, dict):
            part = Section(raw, path)
            E, A, I = (part.number(k, getattr(default, k), positive=True) for k in ("E", "A", "I"))
            source = part.string("source", "given in the case")
            part.close()
            values[name] = MemberSection(E, A, I, source)
        else:
            raise CaseError(f"{path}: true, false or a mapping {{E, A, I}}, got {short(raw)}", path)
    joints = detail.raw("joints", False)
    if joints is True:
        values["joints"] = DEFAULT_JOINT_STIFFNESS
    elif joints == "clamped":
        values["joints"] = "clamped"
    elif joints is not False:
        values["joints"] = check_number(joints, detail.key_path("joints"), positive=True)
    values["column_base_z"] = detail.number("column_base_z", 0.0)
    detail.close()
    result = Detail(**values)
    if not result.relaxed:
        raise CaseError(f"{detail.path}: switches nothing on; give at least one of "
                        "platform, offsets, guide_rods, columns, joints")
    return result


def _fem(fem: Section | None, limits: Limits) -> FemOptions:
    if fem is None:
        return FemOptions()
    n = fem.number("elements_per_bar", FemOptions.elements_per_bar, positive=True, integer=True)
    limits.refuse("elements_per_bar", n, "fem.elements_per_bar", fem.key_path("elements_per_bar"))
    taper = fem.string("taper", FemOptions.taper, choices=TAPERS)
    per_member = fem.number("elements_per_member", FemOptions.elements_per_member, positive=True, integer=True)
    limits.refuse("elements_per_member", per_member, "fem.elements_per_member", fem.key_path("elements_per_member"))
    fem.close()
    return FemOptions(elements_per_bar=n, taper=taper, elements_per_member=per_member)
