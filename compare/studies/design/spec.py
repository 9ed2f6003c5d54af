"""The ``study: design`` case file (docs/design-studies.md): a base case, the parameters that
change it, how they are sampled, the constraints between them, the objectives.

The base case is any case with a workspace, a trajectory or a pose (a file, relative to the
design file, or an inline mapping); a design is the base case with each parameter's keys set.
Everything is checked here, before a design runs: each key path exists in the base case and
holds a number, the ranges are not empty, the base case and every parameter at both ends of its
range parse as cases, the sample is not emptied by the constraints.
"""
from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.errors import CaseError
from compare.casefiles.limits import Limits
from compare.casefiles.schema import Section, check_number
from compare.studies.design import keypaths
from compare.studies.design.constraints import Constraint, parse_constraint
from compare.studies.design.sampling import METHODS, Parameter, sample

MODELS = ("analytic", "fem")
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")


@dataclass(frozen=True)
class DesignStudy:
    """A parsed design study.

    Attributes
    ----------
    name : str
    path : Path or None           the design file
    base : dict                   the base case's mapping (a design is a deep copy with its keys set)
    base_path : Path or None      where the base case's relative files are found from
    base_kind : str               "workspace", "trajectory" or "pose"
    parameters : tuple of Parameter
    method : str                  "grid", "latin", "sobol" or "saltelli"
    samples : int or None         a saltelli design's base sample N (it runs N (n_parameters + 2) designs)
    seed : int
    constraints : tuple of Constraint   on the parameters: applied to the sample
    result_constraints : tuple of Constraint   naming a result column: applied to the rows (a
                                  design that breaks one is kept, marked, and left out of the best
                                  and the Pareto front; compare.studies.design.constraints)
    models : tuple of str         ("analytic", "fem") or one of them
    regular_workspace : bool      the largest regular workspace per design (a workspace base)
    masses : bool                 the base case gives masses (a moving mass per design)
    objectives : dict             column -> "min" or "max", in the file's order
    pareto : (str, str)           the front's x and y columns (x: the mass, y: a stiffness index)
    target_task_s : float         the seconds one Dask task aims at
    no_workers_s : float          how long a study waits with no Dask worker before it stops
    spatial : bool                the base case's machine is spatial (6 DOF): its global indices are the
                                  spatial ones (compare.studies.indices.SPATIAL_GLOBAL)
    lower : str or None           the base case's machine is of lower mobility: its kind ("3-PRS", "Delta",
                                  "Tricept"; its columns: compare.studies.design.lower); None otherwise
    outputs : dict                "parquet", "netcdf" -> True (asked for), False (not wanted) or None (the
                                  default: where installed; compare.studies.design.datafiles)
    limits : Limits
    values : (n_designs, n_parameters) ndarray   the sampled designs that meet the constraints
    ids : (n_designs,) int ndarray               their numbers in the full sample
    sampled : int                 the sample's size before the constraints
    """

    name: str
    path: Path | None
    base: dict
    base_path: Path | None
    base_kind: str
    parameters: tuple
    method: str
    samples: int | None
    seed: int
    constraints: tuple
    models: tuple
    regular_workspace: bool
    masses: bool
    objectives: dict
    pareto: tuple
    target_task_s: float
    limits: Limits
    values: NDArray[np.float64] = field(repr=False)
    ids: NDArray[np.int64] = field(repr=False)
    sampled: int = 0
    no_workers_s: float = 60.0
    spatial: bool = False
    result_constraints: tuple = ()
    outputs: dict = field(default_factory=dict)
    lower: str | None = None

    @property
    def saltelli(self) -> bool:
        """The sample is a Saltelli design (Sobol' indices in the summary)."""
        return self.method == "saltelli"

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.parameters]

    def fingerprint(self, typed: bool = False) -> str:
        """sha256 of everything that decides the rows: the base case, the parameters, the
        sample's values (so a changed seed, method or scipy sequence is a different study) and
        the per-design options.  The base case's file by its real path (the folder its relative
        files are read from), not as it was typed: ``cases/x.yaml``, ``./cases/x.yaml``, its
        absolute path or the bundled name are one study.  ``typed``: the fingerprint as it was
        made before 2026-12-18, from the path as given (a journal written then still continues,
        from the same spelling: :attr:`fingerprints`)."""
        path = None if not self.base_path else str(self.base_path) if typed else os.path.realpath(self.base_path)
        text = json.dumps({"base": self.base, "base_path": path,
                           "parameters": [[p.name, [t[1:] for t in p.targets]] for p in self.parameters],
                           "models": self.models, "regular_workspace": self.regular_workspace},
                          sort_keys=True, default=str)
        digest = hashlib.sha256(text.encode())
        digest.update(np.ascontiguousarray(self.values, dtype="<f8").tobytes())
        digest.update(np.ascontiguousarray(self.ids, dtype="<i8").tobytes())
        return digest.hexdigest()

    @property
    def fingerprints(self) -> tuple[str, ...]:
        """The fingerprint, then the one an older journal of this study may hold (the path as
        typed, :meth:`fingerprint`) where it differs."""
        now, typed = self.fingerprint(), self.fingerprint(typed=True)
        return (now,) if typed == now else (now, typed)


def is_design(data: Any) -> bool:
    return isinstance(data, dict) and "study" in data


def parse_design(data: Any, path: Path | None, limits: Limits | None = None) -> DesignStudy:
    """Build a :class:`DesignStudy` from a parsed YAML mapping; :class:`CaseError` naming the key path."""
    from compare.casefiles.case import _limits

    root = Section(data, "")
    root.string("study", choices=("design",))
    name = root.string("name").strip()
    if not name or "\n" in name:
        raise CaseError("name: must be one line of text (it heads every report)", "name")
    root.string("description", default="")
    case_limits = _limits(root.section("limits", required=False), limits)
    base, base_path = _base(root, path, case_limits)
    base_case = _check_case(base, base_path, case_limits, "base")
    lower = _lower_kind(base_case)
    parameters = _parameters(root.section("parameters"), base)
    _refuse_result_names(parameters)
    method, samples, seed = _sampling(root.section("sampling", required=False), parameters)
    models = _models(root.raw("models", list(MODELS)))
    masses = base_case.masses is not None and lower is None  # a lower machine's legs are massless: no mass per design
    spatial = bool(base_case.spatial)
    regular = root.raw("regular_workspace", base_case.study.kind == "workspace" and not spatial and lower is None)
    if not isinstance(regular, bool):
        raise CaseError("regular_workspace: must be true or false", "regular_workspace")
    if regular and lower is not None:
        raise CaseError(f"regular_workspace: the largest regular workspace per design is not built for a machine of "
                        f"lower mobility (a {lower}) yet (leave it out or set it false)", "regular_workspace")
    if regular and spatial:
        raise CaseError("regular_workspace: the largest regular workspace per design is not built for a spatial "
                        "machine yet (leave it out or set it false)", "regular_workspace")
    if regular and base_case.study.kind != "workspace":
        raise CaseError(f"regular_workspace: needs a workspace base case (the base is a {base_case.study.kind})",
                        "regular_workspace")
    execution = root.section("execution", required=False)
    target, no_workers = 2.0, 60.0
    if execution is not None:
        target = execution.number("target_task_s", 2.0, positive=True)
        if not 0.01 <= target <= 3600:
            raise CaseError("execution.target_task_s: between 0.01 and 3600 s", "execution.target_task_s")
        no_workers = execution.number("no_workers_timeout_s", 60.0, positive=True)
        if not 1 <= no_workers <= 86400:
            raise CaseError("execution.no_workers_timeout_s: between 1 and 86400 s", "execution.no_workers_timeout_s")
        execution.close()
    from compare.studies.design.columns import columns

    result_columns = columns([p.name for p in parameters], models, regular, masses, spatial, lower)
    every = _constraints(root.raw("constraints", []), [p.name for p in parameters], result_columns, masses)
    constraints = [c for c in every if not c.on_results]
    on_results = tuple(c for c in every if c.on_results)
    if method == "saltelli" and constraints:
        k = every.index(constraints[0])
        raise CaseError(f"constraints[{k}]: a saltelli sample keeps every design (its estimators pair the rows of "
                        f"its matrices): a constraint on the parameters ({constraints[0].text!r}) would take designs "
                        "out; use latin or sobol sampling, or constrain results only", f"constraints[{k}]")
    objectives, pareto = _objectives(root, result_columns, models, masses)
    outputs = _outputs(root.section("outputs", required=False), base_case.study.kind)
    root.close()

    count = _count(parameters, method, samples)
    case_limits.refuse("designs", count, "the designs of the sample", "sampling")
    values = sample(parameters, method, samples, seed)
    keep = np.ones(len(values), dtype=bool)
    columns_by_name = {p.name: values[:, k] for k, p in enumerate(parameters)}
    for c in constraints:
        keep &= c.holds(columns_by_name)
        if not keep.any():
            k = every.index(c)
            raise CaseError(f"constraints[{k}]: no design of the sample meets {c.text!r} (with the constraints "
                            "before it)", f"constraints[{k}]")
    study = DesignStudy(name=name, path=path, base=base, base_path=base_path, base_kind=base_case.study.kind,
                        parameters=tuple(parameters), method=method, samples=samples, seed=seed,
                        constraints=tuple(constraints), models=models, regular_workspace=regular, masses=masses,
                        objectives=objectives, pareto=pareto, target_task_s=target, limits=case_limits,
                        values=values[keep], ids=np.flatnonzero(keep).astype(np.int64), sampled=len(values),
                        no_workers_s=no_workers, spatial=spatial, result_constraints=on_results,
                        outputs=outputs, lower=lower)
    _check_ends(study)
    return study


def _lower_kind(case) -> str | None:
    """The kind of the case's machine where it is of lower mobility (compare.models.lower), else None."""
    from compare.models.machine import machine_of

    model = machine_of(case)
    return model.description()["kind"] if getattr(model, "mobility", 6) < 6 else None


def _base(root: Section, path: Path | None, limits: Limits) -> tuple[dict, Path | None]:
    raw = root.raw("base")
    folder = path.parent if path is not None else Path(".")
    if isinstance(raw, dict):
        return copy.deepcopy(raw), path
    if not isinstance(raw, str) or not raw.strip():
        raise CaseError("base: give the base case's file (relative to this file) or the case itself as a mapping",
                        "base")
    from compare.casefiles import yaml12
    from compare.casefiles.inputs import read_text

    file = folder / raw.strip()
    if path is not None and file.resolve() == path.resolve():
        raise CaseError("base: names this design file itself", "base")
    text = read_text(file, limits.case_bytes, "base case", "case_bytes")
    try:
        doc = yaml12.load(text)
    except yaml12.YamlError as exc:
        raise CaseError(f"base: {file}: {exc}", "base") from None
    if not isinstance(doc.data, dict):
        raise CaseError(f"base: {file}: is not a case (a mapping of keys)", "base")
    if "study" in doc.data:
        raise CaseError(f"base: {file} is itself a design study; the base is a pose, trajectory or workspace case",
                        "base")
    return doc.data, file


def _check_case(data: dict, base_path: Path | None, limits: Limits, where: str):
    from compare.casefiles.case import parse_case

    try:
        return parse_case(copy.deepcopy(data), base_path, limits)
    except CaseError as exc:
        raise CaseError(f"{where}: {exc}", where) from None


def _parameters(section: Section, base: dict) -> list[Parameter]:
    if not section.data:
        raise CaseError("parameters: give at least one parameter (name: {key: <key path>, min, max})", "parameters")
    out, seen = [], {}
    for name in list(section.data):
        path = section.key_path(str(name))
        if not isinstance(name, str) or not NAME.fullmatch(name):
            raise CaseError(f"{path}: a parameter's name is a word of letters, digits and _ (it is a column and a "
                            "name in the constraints)", path)
        spec = section.section(name)
        targets = _targets(spec, base, path)
        for t in targets:
            if t[1] in seen:
                raise CaseError(f"{path}: {t[1]} is set by {seen[t[1]]} already", path)
            seen[t[1]] = name
        low = high = values = points = None
        log = bool(spec.raw("log", False))
        if spec.has("values"):
            if spec.has("min") or spec.has("max"):
                raise CaseError(f"{path}: give values or min/max, not both", path)
            raw = spec.raw("values")
            if not isinstance(raw, list) or not raw:
                raise CaseError(f"{path}.values: must be a non-empty list of numbers (an empty range)", f"{path}.values")
            values = tuple(check_number(v, f"{path}.values[{i}]") for i, v in enumerate(raw))
        else:
            low, high = spec.number("min"), spec.number("max")
            if not low < high:
                raise CaseError(f"{path}: an empty range: min {low:g} must be below max {high:g} (one value: "
                                "values: [x])", path)
            if log and not low > 0:
                raise CaseError(f"{path}: log: true needs min > 0, got {low:g}", path)
            if not math.isfinite(high - low):  # the sampler's high - low (and its steps) would overflow
                raise CaseError(f"{path}: the range {low:g}..{high:g} is wider than double precision holds "
                                f"(max - min overflows)", path)
        if spec.has("points"):
            points = spec.number("points", integer=True, positive=True)
            if values is not None:
                raise CaseError(f"{path}.points: a list gives its values itself", f"{path}.points")
            if points < 2:
                raise CaseError(f"{path}.points: at least 2 over a range", f"{path}.points")
        spec.close()
        out.append(Parameter(name, tuple(targets), low, high, log, values, points))
    section.close()
    return out


def _refuse_result_names(parameters: list[Parameter]) -> None:
    """A parameter is a column of the results: its name may not be one of the columns a study
    computes (any model, mass, regular workspace), or the row's value would be overwritten."""
    from compare.studies.design.columns import result_columns

    reserved = set(result_columns())
    for p in parameters:
        if p.name in reserved:
            where = f"parameters.{p.name}"
            raise CaseError(f"{where}: {p.name!r} is a column the study computes (a parameter's name is a column "
                            "of the results too): choose another name", where, at_key=True)


def _targets(spec: Section, base: dict, path: str) -> list[tuple]:
    if spec.has("key") == spec.has("keys"):
        raise CaseError(f"{path}: give key (one key path of the base case) or keys (a list of them)", path)
    raw = [spec.raw("key")] if spec.has("key") else spec.raw("keys")
    where = spec.key_path("key" if spec.has("key") else "keys")
    if not isinstance(raw, list) or not raw:
        raise CaseError(f"{where}: a non-empty list of key paths", where)
    targets = []
    for i, item in enumerate(raw):
        here = where if spec.has("key") else f"{where}[{i}]"
        times, plus, radius = 1.0, 0.0, False
        if isinstance(item, dict):
            entry = Section(item, here)
            if entry.has("key") == entry.has("radius_of"):
                raise CaseError(f"{here}: give key (a number's key path) or radius_of (the key path of a point "
                                "[x, y, z] or of a mapping of points)", here)
            radius = entry.has("radius_of")
            text = entry.string("radius_of" if radius else "key")
            times = entry.number("times", 1.0)
            plus = entry.number("plus", 0.0)
            entry.close()
        elif isinstance(item, str):
            text = item
        else:
            raise CaseError(f"{here}: a key path (text), {{key, times, plus}} or {{radius_of, times, plus}}", here)
        for one in keypaths.expand(base, text, here):
            parts = keypaths.parse_or_raise(one, here)
            if parts[0] in ("name", "description", "limits"):
                raise CaseError(f"{here}: {one} is not a quantity of the machine or the study", here)
            if radius:
                targets += radial_targets(base, parts, times, plus, here)
                continue
            keypaths.lookup(base, one, here)
            targets.append((parts, keypaths.spell(parts), times, plus))
    return targets


def radial_targets(base: dict, parts: list, times: float, plus: float, where: str) -> list[tuple]:
    """The targets that set the radius about the z axis, sqrt(x^2 + y^2), of the point [x, y, z]
    at ``parts`` (or of every point of the mapping there) to ``times * value + plus``, keeping
    each point's angle about z and its z: x gets ``times * x0 / r0`` and ``plus * x0 / r0`` (y
    likewise), r0 the base case's radius.  A hexapod's joint circle as one dimension."""
    text = keypaths.spell(parts)
    node = keypaths.node_at(base, text, where)
    points = {"": node} if isinstance(node, list) else node
    if not isinstance(points, dict) or not points:
        raise CaseError(f"{where}: radius_of: {text}: is not a point [x, y, z] or a mapping of points in the base "
                        "case", where)
    out = []
    for name, point in points.items():
        spot = parts + ([name] if name != "" else [])
        label = keypaths.spell(spot)
        if not (isinstance(point, list) and len(point) == 3 and
                all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in point)):
            raise CaseError(f"{where}: radius_of: {label}: is not a point [x, y, z] of numbers in the base case", where)
        r0 = math.hypot(point[0], point[1])
        if not r0 > 0:
            raise CaseError(f"{where}: radius_of: {label}: lies on the z axis (radius 0): it has no angle to keep",
                            where)
        for k in (0, 1):
            c = point[k] / r0
            out.append((spot + [k], keypaths.spell(spot + [k]), times * c, plus * c))
    return out


def _sampling(section: Section | None, parameters: list[Parameter]) -> tuple[str, int | None, int]:
    method, samples, seed = "grid", None, 0
    if section is not None:
        method = section.string("method", choices=METHODS)
        if section.has("seed"):
            seed = section.number("seed", integer=True, nonnegative=True)
        if method != "grid":
            samples = section.number("samples", integer=True, positive=True)
        elif section.has("samples"):
            raise CaseError("sampling.samples: a grid's size is its points (each parameter's points or values)",
                            "sampling.samples")
        section.close()
    for p in parameters:
        if method == "grid" and p.values is None and p.points is None:
            where = f"parameters.{p.name}"
            raise CaseError(f"{where}.points: missing: a grid needs the values per range (or sampling: {{method: "
                            "latin, samples: N}})", where)
        if method != "grid" and p.points is not None:
            raise CaseError(f"parameters.{p.name}.points: applies to a grid (sampling.method: grid); a {method} "
                            "sample takes sampling.samples", f"parameters.{p.name}.points")
    return method, samples, seed


def _count(parameters: list[Parameter], method: str, samples: int | None) -> int:
    if method == "saltelli":
        return int(samples) * (len(parameters) + 2)
    if method != "grid":
        return int(samples)
    return math.prod(len(p.values) if p.values is not None else p.points for p in parameters)


def _constraints(raw: Any, names: list[str], columns: list[str], masses: bool) -> list[Constraint]:
    """The constraints, each on the parameters or on the result ``columns`` (the numeric ones)."""
    if not isinstance(raw, list):
        raise CaseError("constraints: a list of inequalities, e.g. - \"bar_length >= 1.5 * rail_distance\" or "
                        "- \"moving_mass_kg <= 80\"", "constraints")
    if len(raw) > 100:
        raise CaseError("constraints: at most 100", "constraints")
    from compare.studies.design.columns import NOT_OBJECTIVES

    results = [c for c in columns if c not in names and c not in NOT_OBJECTIVES]
    out = []
    for k, text in enumerate(raw):
        where = f"constraints[{k}]"
        try:
            out.append(parse_constraint(text, names, where, results))
        except CaseError as exc:
            if masses or "mass" not in str(text) or "is not a parameter" not in str(exc):
                raise
            raise CaseError(f"{exc} (the base case has no masses block: no mass per design)", where) from None
    return out


def _models(raw: Any) -> tuple:
    if isinstance(raw, str):
        raw = [raw]
    if not isinstance(raw, list) or not raw or any(m not in MODELS for m in raw) or len(set(raw)) != len(raw):
        raise CaseError("models: [analytic, fem], [analytic] or [fem]", "models")
    return tuple(m for m in MODELS if m in raw)


def _objectives(root: Section, columns: list[str], models: tuple, masses: bool) -> tuple[dict, tuple]:
    model = "fem" if "fem" in models else "analytic"
    stiffness = f"min_k_trans_min_{model}"
    default = {stiffness: "max"} | ({"moving_mass_kg": "min"} if masses else {})
    raw = root.raw("objectives", default)
    if not isinstance(raw, dict) or not raw:
        raise CaseError("objectives: a mapping of result columns to max or min, e.g. {min_k_trans_min_fem: max, "
                        "moving_mass_kg: min}", "objectives")
    objectives = {}
    from compare.studies.design.columns import NOT_OBJECTIVES

    for column, goal in raw.items():
        where = f"objectives.{column}"
        if column in NOT_OBJECTIVES:
            raise CaseError(f"{where}: {NOT_OBJECTIVES[column]}, not a quantity to maximize or minimize (an "
                            "objective is a numeric result column, e.g. min_k_trans_min_fem)", where, at_key=True)
        if column not in columns:
            import difflib

            hint = difflib.get_close_matches(str(column), columns, n=1)
            extra = f" (did you mean {hint[0]!r}?)" if hint else ""
            why = " (the base case has no masses block: no mass per design)" if "mass" in str(column) and not masses \
                else ""
            raise CaseError(f"{where}: not a result column{extra}{why}", where)
        if goal not in ("max", "min"):
            raise CaseError(f"{where}: max or min, got {str(goal)[:40]!r}", where)
        objectives[column] = goal
    pareto = root.raw("pareto", None)
    if pareto is None:
        if "moving_mass_kg" in objectives and len(objectives) >= 2:
            other = next(c for c in objectives if c != "moving_mass_kg")
            pareto = ["moving_mass_kg", other]
        elif len(objectives) >= 2:
            pareto = list(objectives)[:2]
        else:
            return objectives, ()
    if not isinstance(pareto, list) or len(pareto) != 2 or any(c not in objectives for c in pareto) \
            or pareto[0] == pareto[1]:
        raise CaseError("pareto: two of the objectives, [x, y] (e.g. [moving_mass_kg, min_k_trans_min_fem])",
                        "pareto")
    return objectives, tuple(pareto)


def _outputs(section: Section | None, base_kind: str) -> dict:
    """``outputs: {parquet: true, netcdf: true}``: the data files asked for (True), refused here
    where their libraries are missing (the optional extra ``data``), or not wanted (False)."""
    from compare.studies.design import datafiles

    out: dict = {kind: None for kind in datafiles.KINDS}
    if section is None:
        return out
    for kind in datafiles.KINDS:
        if not section.has(kind):
            continue
        where = section.key_path(kind)
        value = section.raw(kind)
        if not isinstance(value, bool):
            raise CaseError(f"{where}: must be true or false", where)
        if value and kind == "netcdf" and base_kind == "pose":
            raise CaseError(f"{where}: the base case is one pose: there is no map to write (a workspace or "
                            "trajectory base has one)", where)
        gone = datafiles.missing(kind) if value else []
        if gone:
            raise CaseError(datafiles.refusal(kind, gone), where)
        out[kind] = value
    section.close()
    return out


def design_case_data(study: DesignStudy, values: NDArray) -> dict:
    """The base case's mapping with one design's parameter ``values`` (n_parameters,) set."""
    data = copy.deepcopy(study.base)
    for p, v in zip(study.parameters, values):
        for parts, _, times, plus in p.targets:
            keypaths.assign(data, parts, float(times * v + plus))
    return data


def _check_ends(study: DesignStudy) -> None:
    """Each parameter at both ends of its range (list: every value), the others at the first
    design's values, parses as a case: a bad value is refused here, naming the parameter."""
    first = study.values[0]
    for k, p in enumerate(study.parameters):
        ends = p.values if p.values is not None else (p.low, p.high)
        for v in ends:
            values = first.copy()
            values[k] = v
            try:
                _check_case(design_case_data(study, values), study.base_path, study.limits, "base")
            except CaseError as exc:
                message = str(exc).removeprefix("base: ")
                raise CaseError(f"parameters.{p.name}: at {v:g}: {message}", f"parameters.{p.name}") from None
