"""``--loaded`` on a lower-mobility machine's trajectory or slice map: per point both models'
loaded stiffness (:func:`compare.studies.lower_loaded.lower_loaded_state`), the verdict and
the buckling factors, under the JSON keys, text blocks and CSV columns of the full-mobility
studies (:mod:`compare.studies.loaded_maps`: ``loaded.points``, ``largest_change``,
``fem_vs_analytic_max``, ``buckling.smallest`` -- the global buckling index, the smallest factor
over the points).  One FE frame per point (two solves: the tangent and the buckling), so keep
such maps small (0.05 - 0.3 s a point on this project's 2-core VM)."""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import DEFLECTION_NAMES
from compare.studies.loaded import TOLERANCE
from compare.studies.loaded_maps import MODELS, _list, _verdict
from compare.studies.lower_loaded import NOTE, lower_loaded_state


def _full(sweep, values) -> NDArray:
    """Per-valid-point ``values`` (k, ...) spread over every point, NaN where invalid."""
    values = np.asarray(values, dtype=float)
    out = np.full((len(sweep.valid),) + values.shape[1:], np.nan)
    out[sweep.valid] = values
    return out


def _where(sweep, names, values, pick) -> dict[str, Any] | None:
    full = _full(sweep, values)
    if not np.any(np.isfinite(full)):
        return None
    i = int(pick(full))
    return {"value": float(full[i]), "index": i, "pose": dict(zip(names, map(float, sweep.poses[i])))}


def study_lower_loaded(sweep, tolerance: float = TOLERANCE, progress: bool | None = False):
    """(JSON ``loaded`` of a lower-mobility trajectory or map summary (module docstring), the
    :class:`~compare.studies.lower_loaded.LowerLoaded` of the valid points)."""
    from compare.models.lower import LowerMobilityModel
    from compare.outputs.progress import Progress

    names = LowerMobilityModel(sweep.case).pose_names
    n = int(sweep.valid.sum())
    with Progress(n, "FE loaded state and buckling", enabled=progress) as bar:
        s = lower_loaded_state(sweep.case, sweep.analytic, sweep.fem, advance=bar.advance)
    ok = s.ok(tolerance)
    index = np.flatnonzero(sweep.valid)
    buckled = (s.factor <= 1.0) | (s.fem_factor <= 1.0)
    varying = [k for k, spread in zip(names, np.ptp(sweep.poses, axis=0)) if spread > 0] or list(names)
    first = _full(sweep, s.first_leg.astype(float))
    smallest = _where(sweep, names, s.factor, np.nanargmin)
    if smallest is not None:
        smallest["leg"] = int(first[smallest["index"]])
    out: dict[str, Any] = {
        "tolerance": tolerance, "quantities": list(DEFLECTION_NAMES[6]), "axes_shown": varying,
        "checked": int(len(ok)), "failing": int(np.sum(ok == 0.0)), "unknown": int(np.sum(np.isnan(ok))),
        "buckled": int(np.sum(buckled)),
        "largest_change": {**{m: _where(sweep, names, s.change[m], np.nanargmax) for m in MODELS},
                           "deflection_fem": _where(sweep, names, s.deflection_change, np.nanargmax)},
        "fem_vs_analytic_max": _where(sweep, names, s.fem_vs_analytic, np.nanargmax),
        "notes": [f"point {int(index[k])}: {text}" for k, text in sorted(s.notes.items())],
        "points": {
            "relative_change": {m: _list(_full(sweep, s.change[m])) for m in MODELS},
            "deflection_change_fem": _list(_full(sweep, s.deflection_change)),
            "fem_vs_analytic": _list(_full(sweep, s.fem_vs_analytic)),
            "ok": [None if not np.isfinite(v) else int(v) for v in _full(sweep, ok)],
            "stiffness": {m: {"linear": _list(_full(sweep, s.linear[m])), "loaded": _list(_full(sweep, s.loaded[m]))}
                          for m in MODELS},
            "joint_forces": {m: _list(_full(sweep, s.forces[m])) for m in MODELS},
        },
    }
    out["verdict"] = _verdict(out)
    out["buckling"] = {"points": {"factor": {"analytic": _list(_full(sweep, s.factor)),
                                             "fem": _list(_full(sweep, s.fem_factor))},
                                  "first_leg": [None if not np.isfinite(v) or v == 0 else int(v) for v in first]},
                       "smallest": {"analytic": smallest, "fem": _where(sweep, names, s.fem_factor, np.nanargmin)},
                       "fem_note": None, "note": NOTE}
    return out, s


def with_loaded_outputs(sweeps, sweep, loaded: dict[str, Any], state, args):
    """The study's renderers (:mod:`compare.studies.lower_sweep`'s render_text, render_markdown,
    points_csv, plot_map) with the ``loaded`` blocks appended to the text and Markdown, the
    ``--loaded`` columns to the points CSV (:func:`compare.studies.loaded_maps.with_loaded_columns`)
    and ``loaded_figures(folder)`` (:func:`write_lower_loaded_figures` of ``sweep`` and ``state``;
    ``args``: the command line's plot format and quiet)."""
    from types import SimpleNamespace

    from compare.outputs.table import render_blocks_markdown, render_blocks_text
    from compare.studies.loaded_maps import loaded_blocks, with_loaded_columns

    def text(s):
        return sweeps.render_text(s).rstrip("\n") + "\n\n" + render_blocks_text(loaded_blocks(s))

    def markdown(s):
        return (sweeps.render_markdown(s).rstrip("\n") + "\n\n"
                + render_blocks_markdown(loaded_blocks(s), "Stiffness under the case's wrench"))

    def figures(folder):
        return write_lower_loaded_figures(folder, sweep, state, args.plot_format, progress=False if args.quiet else None)

    return SimpleNamespace(render_text=text, render_markdown=markdown, plot_map=sweeps.plot_map,
                           points_csv=lambda swept: with_loaded_columns(sweeps.points_csv(swept), loaded),
                           loaded_figures=figures, FE_MISSING=sweeps.FE_MISSING)


class _Sweep:
    """A LowerSweep as :mod:`compare.studies.loaded_figure` reads a sweep (``full``)."""

    def __init__(self, sweep):
        self.case, self.valid, self.poses = sweep.case, sweep.valid, sweep.poses

    def full(self, values):
        return _full(self, values)


def write_lower_loaded_figures(folder, sweep, state, plot_format: str = "png", tolerance: float = TOLERANCE,
                               progress: bool | None = False):
    """``<stem>_loaded.<fmt>`` (a map's also ``<stem>_buckling.<fmt>``) of
    :mod:`compare.studies.loaded_figure`: the loaded state at 1, 2, 5, 10 times the wrench (the
    higher levels without the FE's buckling, which scales as 1 / lambda)."""
    from pathlib import Path

    from compare.outputs.figures import save
    from compare.outputs.progress import Progress
    from compare.studies.loaded_figure import LOAD_FACTORS, figure_buckling_map, figure_maps, figure_path

    levels = {1.0: state}
    with Progress(int(sweep.valid.sum()) * (len(LOAD_FACTORS) - 1), "FE loaded state, the figure's load levels",
                  enabled=progress) as bar:
        for f in LOAD_FACTORS[1:]:
            levels[f] = lower_loaded_state(sweep.case, sweep.analytic, sweep.fem, bar.advance, False, f)
    view, stem = _Sweep(sweep), sweep.case.path.stem if sweep.case.path else "study"
    out = Path(folder)
    if sweep.case.study.kind == "trajectory":
        return [save(figure_path(view, levels, state, tolerance), out / f"{stem}_loaded.{plot_format}", plot_format)]
    return [save(figure_maps(view, levels, tolerance), out / f"{stem}_loaded.{plot_format}", plot_format),
            save(figure_buckling_map(view, state), out / f"{stem}_buckling.{plot_format}", plot_format)]
