"""Buckling over a trajectory or a map (``--loaded``): per pose the load factor at which the
machine buckles under the case's wrench, the leg that goes first, and the smallest factor over
the study as a global index.

- analytic: each compressed two-force bar's Euler load, pinned at both ends, with its taper
  (:func:`analytic.euler.euler_load`), over its force: P_cr / |F_k|
  (:func:`compare.studies.loaded.bar_factors`, all poses at once); the machine's factor is the
  smallest over its compressed bars, and that bar's leg goes first;
- FE: the lowest positive load factor of the whole frame's linearized buckling under the wrench
  (:func:`compare.models.loaded_fem.machine_buckling_factor`: one eigenproblem per pose, so
  only for studies of at most :data:`FE_POINTS` valid points).

The buckling margin is that factor: above 1 the machine stands the case's wrench, and it
buckles at the factor times it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

DESIGN_COLUMNS = ("buckling_factor_min_analytic",)
"""The design study's buckling column (:mod:`compare.studies.design.columns`): the smallest
analytic buckling load factor over a design's poses (:func:`design_values`)."""

FE_POINTS = 500
"""The most valid points of a study whose FE extras (the frame's buckling, the figure's higher
loads) are computed: each is one eigenproblem or second-order solve per pose."""


@dataclass(frozen=True)
class SweepBuckling:
    """Buckling at the n valid poses of a sweep (in order).

    Attributes
    ----------
    euler_loads : (n, n_legs)   each leg bar's Euler load, N (NaN: no bar)
    factors : (n, n_legs)       P_cr / -F_k of each compressed bar (NaN: in tension or no bar)
    first_leg : (n,) int        the leg that goes first, from 1 (0: none compressed)
    factor : (n,)               its factor, the analytic buckling margin (NaN: none compressed)
    fem_factor : (n,)           the frame's lowest positive factor (NaN: none, or not computed)
    fem_note : str or None      why the FE factors were not computed
    """

    euler_loads: NDArray[np.float64]
    factors: NDArray[np.float64]
    first_leg: NDArray[np.int64]
    factor: NDArray[np.float64]
    fem_factor: NDArray[np.float64]
    fem_note: str | None


def sweep_buckling(sweep, described=None, with_fem: bool = True, advance=None) -> SweepBuckling:
    """:class:`SweepBuckling` of ``sweep`` under the case's wrench (``described``:
    :func:`compare.studies.loaded_sweep.generic` of the sweep; ``advance()``: called after each
    pose's FE eigenproblem)."""
    from compare.studies.loaded import bar_factors
    from compare.studies.loaded_sweep import generic

    machine, an, model = described or generic(sweep)
    loads, factors, first, factor = bar_factors(machine, an.config, an.joint_forces, model)
    n = len(factor)
    fem = np.full(n, np.nan)
    note = None
    if not with_fem or sweep.fem is None:
        note = "FE not computed (the study has no FE model)"
    elif n > FE_POINTS:
        note = (f"FE not computed: {n} valid points > {FE_POINTS} (the frame's buckling is one eigenproblem per "
                "pose)")
    else:
        fem = fem_factors(machine, an.config, sweep.case.wrench, sweep.case.fem, advance)
    return SweepBuckling(np.array(loads), factors, first + 1, factor, fem, note)


def fem_factors(machine, config, wrench, options, advance=None) -> NDArray[np.float64]:
    """(n,) the whole frame's lowest positive linearized buckling factor at each pose of
    ``config`` (NaN where nothing compressed buckles): one eigenproblem per pose."""
    from compare.models.loaded_fem import machine_buckling_factor

    out = np.full(len(config.poses), np.nan)
    for i in range(len(out)):  # one frame and one eigenproblem per pose
        value = machine_buckling_factor(machine, config.take(slice(i, i + 1)), wrench, options)
        out[i] = np.nan if value is None else value
        if advance is not None:
            advance()
    return out


def design_values(sweep) -> dict[str, float]:
    """The design study's buckling column (:data:`DESIGN_COLUMNS`) of a design's sweep: the smallest analytic factor over its valid poses, where its case says
    ``analysis: {loaded: true}`` (the Euler load of a tapered bar is a shooting solve per bar:
    asked for, not paid by every study); NaN otherwise, or where no bar is compressed."""
    value = np.nan
    if sweep.case.loaded and sweep.valid.any():
        factor = sweep_buckling(sweep, with_fem=False).factor
        value = float(np.nanmin(factor)) if np.any(np.isfinite(factor)) else np.nan
    return dict(zip(DESIGN_COLUMNS, [value]))
