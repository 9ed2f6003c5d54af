"""One design -> one row: the base case with the design's values, its workspace (or trajectory)
through the models, the global indices, the regular workspace, the mass and the FE - analytic
discrepancy.

A pure function of the study and the design's values: the same design gives the same row,
bit for bit, in this process or on any worker (the distributed result equals the serial one).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.errors import CaseError
from compare.studies.design.columns import columns

STATUS_OK = "ok"
STATUS_NO_POSE = "no valid pose"


@dataclass(frozen=True)
class Evaluator:
    """What a worker needs to evaluate designs (picklable, small): the base case's mapping and
    where its files are, the parameters' key paths, the options."""

    base: dict
    base_path: Any
    limits: Any
    parameters: tuple
    models: tuple
    regular_workspace: bool
    masses: bool
    spatial: bool = False
    lower: str | None = None

    @classmethod
    def of(cls, study) -> "Evaluator":
        return cls(study.base, study.base_path, study.limits, study.parameters, study.models,
                   study.regular_workspace, study.masses, study.spatial, getattr(study, "lower", None))

    @property
    def columns(self) -> list[str]:
        return columns([p.name for p in self.parameters], self.models, self.regular_workspace, self.masses,
                       self.spatial, self.lower)

    def case(self, values: NDArray):
        """The design's :class:`compare.casefiles.case.Case`."""
        from compare.casefiles.case import parse_case
        from compare.studies.design.spec import design_case_data

        return parse_case(design_case_data(self, values), self.base_path, self.limits)

    def row(self, design: int, values: NDArray) -> dict[str, Any]:
        """The design's row (column -> number or text; NaN where a value does not exist)."""
        row: dict[str, Any] = {c: math.nan for c in self.columns}
        row["design"] = int(design)
        row.update({p.name: float(v) for p, v in zip(self.parameters, values)})
        try:
            case = self.case(values)
        except CaseError as exc:
            row.update(status=_status("invalid", exc), poses=0, valid_poses=0)
            return row
        try:
            return self._measured(row, case)
        except Exception as exc:  # noqa: BLE001 -- a design the models fail on is a row that says so
            row.update(status=_status("failed", f"{type(exc).__name__}: {exc}"))
            return row

    def _measured(self, row: dict[str, Any], case) -> dict[str, Any]:
        if self.lower is not None:  # a 3-PRS, Delta, Tricept: its own sweep and indices
            from compare.studies.design.lower import measured_row

            return measured_row(row, case, self.models, STATUS_OK, lambda why: _status(STATUS_NO_POSE, why))
        sweep = _sweep(case, "fem" in self.models)
        if not sweep.valid.any():  # the lean sweep's verdicts have no text: the first pose's reason
            sweep = _sweep(case, "fem" in self.models, lean=False)
        row.update(status=STATUS_OK if sweep.valid.any() else _status(STATUS_NO_POSE, sweep.reasons[0]),
                   poses=len(sweep.poses),
                   valid_poses=int(sweep.valid.sum()))
        if not sweep.valid.any():
            return row
        row.update(measure(sweep, self.models, self.regular_workspace, self.masses))
        return row

    def rows(self, designs: NDArray, values: NDArray) -> list[dict[str, Any]]:
        """:meth:`row` of each design of a chunk (the unit of work of one Dask task), in a process
        whose allocator keeps the arrays a design frees for the next (:mod:`.allocator`)."""
        import warnings

        from compare.studies.design.allocator import keep_freed_memory

        keep_freed_memory()

        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            return [self.row(int(d), v) for d, v in zip(designs, values)]


def _status(kind: str, what) -> str:
    return " ".join(f"{kind}: {what}".split())[:300]


def _sweep(case, with_fem: bool, lean: bool = True):
    """Both models over the design's poses; ``lean``: only what the row reads (no text for the
    invalid poses, no FE energies or nut forces: compare.studies.sweep.run_sweep)."""
    from compare.studies.sweep import run_sweep

    return run_sweep(case, with_fem=with_fem, progress=False, lean=lean)


def measure(sweep, models, regular: bool, masses: bool) -> dict[str, float]:
    """The numbers of a design's sweep with at least one valid pose."""
    from compare.studies import indices as stiffness_indices
    from compare.studies.difference import study_differences
    from compare.models.machine import machine_of
    from compare.models.mass import moving_mass

    out: dict[str, float] = {}
    local = stiffness_indices.sweep_local(sweep)
    found = stiffness_indices.global_indices(sweep, local)
    for key, entry in found.items():
        for model in models:
            value = entry.get(model)
            out[f"{key}_{model}"] = math.nan if value is None else float(value)
    if masses:
        bars, total = moving_mass(machine_of(sweep.case), sweep.analytic.config)
        out["bar_mass_kg"], out["moving_mass_kg"] = float(np.max(bars)), float(np.max(total))
    if sweep.fem is not None and len(models) == 2:
        rel = study_differences(sweep.analytic, sweep.fem, machine_of(sweep.case).length_scale)
        out["fem_vs_analytic_max"] = float(np.max(rel["worst"]))
    from compare.studies.loaded_buckling import design_values

    if "analytic" in models:
        out.update(design_values(sweep))  # the buckling margin (analysis.loaded in the base case)
    if regular:
        rw = stiffness_indices.regular_workspace(sweep, local)
        for model in models:
            for shape, key in (("circle", "radius"), ("square", "side")):
                value = rw[shape][key] if model == "analytic" else rw[shape].get("fem", math.nan)
                out[f"{shape}_{key}_m_{model}"] = float(value)
    return out
