"""``--loaded`` in a trajectory's or a map's report: the JSON key ``loaded`` of the summary,
its text and Markdown blocks, and the columns it adds to the points CSV.

Per point (JSON ``loaded.points``, every point of the study, null where invalid or unknown):
both models' loaded stiffness beside the linear one (``stiffness``: model -> ``linear``,
``loaded``), the relative change of each (``relative_change``), the FE's second-order
deflection against its linear one (``deflection_change_fem``), FE - analytic of the loaded K
(``fem_vs_analytic``) and the verdict (``ok``: 1 where every change is within the tolerance, 0
where one passes it or the machine buckles at or below the case's load, null where the FE
refused the load and the analytic change holds); with the FE also its nonlinear
(co-rotational, ``solve_nonlinear``, planar or spatial) deflection against its linear one
(``deflection_change_fem_nonlinear``, null where that solve stopped short of the load or does
not model the frame) and its status per point (``nonlinear_status``: fem's "converged", "limit
point", "not converged", or "refused"; "unsupported": a spatial frame's joint the space solve
does not model), which the verdict then uses in place of the second-order one (a solve stopped
short fails it; an "unsupported" point keeps the second-order one); the
buckling margin (``loaded.buckling``: :mod:`compare.studies.loaded_buckling`).  The summary
counts the points that fail the verdict and names the largest changes and the smallest margin
with where they lie.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, ROTATIONS
from compare.studies.loaded import TOLERANCE

MODELS = ("analytic", "fem")


def _list(values) -> list:
    """A JSON list of ``values`` (any shape), None for NaN."""
    values = np.asarray(values, dtype=float)
    if values.ndim > 1:
        return [_list(v) for v in values]
    return [float(v) if np.isfinite(v) else None for v in values]


def _where(sweep, values, pick) -> dict[str, Any] | None:
    """{value, index, pose} of ``pick`` (np.nanargmax / nanargmin) of per-valid-point ``values``."""
    full = sweep.full(values)
    if not np.any(np.isfinite(full)):
        return None
    i = int(pick(full))
    names = POSE_NAMES[sweep.poses.shape[1]]
    return {"value": float(full[i]), "index": i, "pose": dict(zip(names, map(float, sweep.poses[i])))}


def _varying(sweep) -> list[str]:
    """The pose coordinates that vary over the study's points (the text report's pose column)."""
    names = POSE_NAMES[sweep.poses.shape[1]]
    varying = [n for n, spread in zip(names, np.ptp(sweep.poses, axis=0)) if spread > 0]
    return varying or list(names)


def study_loaded(sweep, tolerance: float = TOLERANCE, progress: bool | None = False) -> tuple[dict[str, Any], Any, Any]:
    """(JSON ``loaded`` of a trajectory or map summary, the :class:`SweepLoaded`, the
    :class:`SweepBuckling`) of ``sweep`` under the case's wrench (``progress``: a progress bar
    of the FE's poses, None: on a terminal)."""
    from compare.outputs.progress import Progress
    from compare.studies.loaded_buckling import FE_POINTS, sweep_buckling
    from compare.studies.loaded_sweep import generic, sweep_loaded

    described = generic(sweep)
    n = int(sweep.valid.sum())
    with Progress(n if n > FE_POINTS else 2 * n, "FE loaded state and buckling", enabled=progress) as bar:
        state = sweep_loaded(sweep, described=described, advance=bar.advance)
        buckling = sweep_buckling(sweep, described=described, advance=bar.advance)
    buckled = (buckling.factor <= 1.0) | (buckling.fem_factor <= 1.0)  # at or beyond buckling: off
    ok = np.where(buckled, 0.0, state.ok(tolerance))
    index = np.flatnonzero(sweep.valid)
    out: dict[str, Any] = {
        "tolerance": tolerance,
        "quantities": list(DEFLECTION_NAMES[state.linear["analytic"].shape[1]]),
        "axes_shown": _varying(sweep),
        "checked": int(len(ok)),
        "failing": int(np.sum(ok == 0.0)),
        "unknown": int(np.sum(np.isnan(ok))),
        "buckled": int(np.sum(buckled)),
        "largest_change": {**{m: _where(sweep, state.change[m], np.nanargmax) for m in MODELS},
                           "deflection_fem": _where(sweep, state.deflection_change, np.nanargmax)},
        "fem_vs_analytic_max": _where(sweep, state.fem_vs_analytic, np.nanargmax),
        "notes": [f"point {int(index[k])}: {text}" for k, text in sorted({**state.nonlinear_notes,
                                                                          **state.notes}.items())],
        "points": {
            "relative_change": {m: _list(sweep.full(state.change[m])) for m in MODELS},
            "deflection_change_fem": _list(sweep.full(state.deflection_change)),
            "fem_vs_analytic": _list(sweep.full(state.fem_vs_analytic)),
            "ok": [None if not np.isfinite(v) else int(v) for v in sweep.full(ok)],
            "stiffness": {m: {"linear": _list(sweep.full(state.linear[m])),
                              "loaded": _list(sweep.full(state.loaded[m]))} for m in MODELS},
            "joint_forces": {m: _list(sweep.full(state.forces[m])) for m in MODELS},
        },
    }
    if state.nonlinear_change is not None:  # with the FE: the co-rotational solve's, per point
        out["largest_change"]["deflection_fem_nonlinear"] = _where(sweep, state.nonlinear_change, np.nanargmax)
        out["points"]["deflection_change_fem_nonlinear"] = _list(sweep.full(state.nonlinear_change))
        status = np.full(len(sweep.valid), None, dtype=object)
        status[index] = state.nonlinear_status
        out["points"]["nonlinear_status"] = list(status)
    out["verdict"] = _verdict(out)
    out["buckling"] = buckling_entry(sweep, buckling)
    return out, state, buckling


def buckling_entry(sweep, b) -> dict[str, Any]:
    """JSON ``loaded.buckling`` of a sweep: per point the analytic and FE factors and the leg
    that goes first; the smallest factor (the global buckling margin) of each model."""
    first = sweep.full(b.first_leg.astype(float))
    smallest = _where(sweep, b.factor, np.nanargmin)
    if smallest is not None:
        smallest["leg"] = int(first[smallest["index"]])
    return {"points": {"factor": {"analytic": _list(sweep.full(b.factor)), "fem": _list(sweep.full(b.fem_factor))},
                       "first_leg": [None if not np.isfinite(v) or v == 0 else int(v) for v in first]},
            "smallest": {"analytic": smallest, "fem": _where(sweep, b.fem_factor, np.nanargmin)},
            "fem_note": b.fem_note,
            "note": "the load factor at which the machine buckles under the case's wrench: analytic, each "
                    "compressed bar pinned at both ends, P_cr / |F| (the smallest over the bars; null: none "
                    "compressed); FE, the lowest positive factor of the whole frame's linearized buckling"}


def _verdict(out: dict[str, Any]) -> str:
    n, bad, unknown = out["checked"], out["failing"], out["unknown"]
    tol = 100 * out["tolerance"]
    labels = {"analytic": "K analytic", "fem": "K FE", "deflection_fem": "FE deflection",
              "deflection_fem_nonlinear": "FE nonlinear deflection"}
    worst = [f"{labels[name]} {100 * e['value']:.3g} % at point {e['index']}"
             for name, e in out["largest_change"].items() if e is not None]
    tail = f"; largest changes: {', '.join(worst)}" if worst else ""
    extra = f"; {unknown} without the FE's loaded state (refused: see the notes)" if unknown else ""
    if bad:
        buckled = f", {out['buckled']} of them at or beyond buckling" if out["buckled"] else ""
        return (f"the linear answer is off at the case's load at {bad} of {n} points (a change above "
                f"{tol:g} %{buckled}){extra}{tail}")
    return f"the linear answer holds at the case's load at all {n - unknown} points checked (within {tol:g} %)" \
        f"{extra}{tail}"


def loaded_blocks(s: dict[str, Any]) -> list:
    """Text and table blocks (compare.outputs.table) of a summary's ``loaded`` (none without it)."""
    loaded = s.get("loaded")
    if not loaded:
        return []
    from compare.outputs.table import num

    def at(e, spec=".4g", scale=1.0):
        if e is None:
            return ["-", "-", "-"]
        pose = ", ".join(f"{k} = {e['pose'][k]:.4g}" for k in loaded["axes_shown"])
        return [num(scale * e["value"], spec), str(e["index"]), pose]

    rows = [["change of K, analytic (%)", *at(loaded["largest_change"]["analytic"], scale=100)],
            ["change of K, FE (%)", *at(loaded["largest_change"]["fem"], scale=100)],
            ["FE second-order deflection vs linear (%)", *at(loaded["largest_change"]["deflection_fem"], scale=100)],
            ["loaded K, FE vs analytic (relative)", *at(loaded["fem_vs_analytic_max"], ".3e")]]
    if "deflection_fem_nonlinear" in loaded["largest_change"]:
        rows.insert(3, ["FE nonlinear (co-rotational) deflection vs linear (%)",
                        *at(loaded["largest_change"]["deflection_fem_nonlinear"], scale=100)])
    b = loaded["buckling"]
    small = b["smallest"]
    leg = "" if small["analytic"] is None else f" (leg {small['analytic']['leg']} first)"
    rows += [[f"smallest buckling factor, analytic{leg}", *at(small["analytic"])],
             ["smallest buckling factor, FE frame", *at(small["fem"])]]
    lines = [loaded["verdict"]] + loaded["notes"][:10]
    if len(loaded["notes"]) > 10:
        lines.append(f"... and {len(loaded['notes']) - 10} more points the FE refused")
    if b["fem_note"]:
        lines.append(f"buckling: {b['fem_note']}")
    return [("table", "Stiffness under the case's wrench (loaded mode, --loaded; the pose's varying coordinates, m "
                      "and rad)\n" + "\n".join(lines),
             ["quantity", "value", "at point", "pose"], rows)]


def csv_columns(loaded: dict[str, Any]) -> tuple[list[str], list[list]]:
    """(names, columns) the points CSV gains with ``--loaded``: per model the relative change of
    K and the loaded K's diagonal beside the linear one (SI), the FE's deflection change, FE vs
    analytic, the verdict, the buckling factors and the leg that goes first."""
    p = loaded["points"]
    names, columns = [], []
    for m in MODELS:
        names.append(f"loaded_change_{m}")
        columns.append(p["relative_change"][m])
    for m in MODELS:
        for state in ("linear", "loaded"):
            K = p["stiffness"][m][state]
            for k, q in enumerate(loaded["quantities"]):
                unit = "N_m_per_rad" if k in ROTATIONS[len(loaded["quantities"])] else "N_per_m"
                names.append(f"K_{q}_{q}_{unit}_{state}_{m}")
                columns.append([None if row is None else row[k][k] for row in K])
    names += ["loaded_deflection_change_fem", "loaded_fem_vs_analytic", "loaded_ok",
              "buckling_factor_analytic", "buckling_first_leg", "buckling_factor_fem"]
    b = loaded["buckling"]["points"]
    columns += [p["deflection_change_fem"], p["fem_vs_analytic"], p["ok"], b["factor"]["analytic"], b["first_leg"],
                b["factor"]["fem"]]
    if "deflection_change_fem_nonlinear" in p:  # the FE's co-rotational solve (new columns, last)
        names += ["loaded_deflection_change_fem_nonlinear", "loaded_nonlinear_status"]
        columns += [p["deflection_change_fem_nonlinear"], p["nonlinear_status"]]
    return names, columns


def with_loaded_columns(csv_text: str, loaded: dict[str, Any] | None) -> str:
    """The points CSV with the ``--loaded`` columns appended (:func:`csv_columns`), or unchanged
    without them."""
    if not loaded:
        return csv_text
    from compare.outputs.table import csv_number

    names, columns = csv_columns(loaded)
    lines = csv_text.rstrip("\n").split("\n")
    out = [lines[0] + "," + ",".join(names)]
    for i, line in enumerate(lines[1:]):
        out.append(line + "," + ",".join(c[i] if isinstance(c[i], str) else csv_number(c[i]) for c in columns))
    return "\n".join(out) + "\n"
