"""What a design study found: the best design per objective, the Pareto front of two objectives
(stiffness against mass), the parameters' sensitivities, the FE - analytic gap over all
designs -- as JSON, text, Markdown; the rows themselves as CSV."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from compare.outputs.table import num, render_blocks_markdown, render_blocks_text
from compare.studies.design.evaluate import STATUS_OK
from compare.studies.design.journal import encode, status_kind


def _ok(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r is not None and r["status"] == STATUS_OK]


def broken(study, rows: list[dict]) -> dict[int, list[str]]:
    """design -> the texts of the result constraints its row breaks, for the rows with a valid
    pose that break one (compare.studies.design.constraints.breaches)."""
    from compare.studies.design.constraints import breaches

    ok = _ok(rows)
    return {r["design"]: texts for r, texts in zip(ok, breaches(study.result_constraints, ok)) if texts}


def pareto_front(x: np.ndarray, y: np.ndarray, goals: tuple[str, str]) -> np.ndarray:
    """Indices of the non-dominated points of (x, y) under ``goals`` ("min"/"max" each), in
    increasing x.  A point is dominated when another is at least as good in both and better in
    one; of equal points the first is kept.

    >>> pareto_front(np.array([1., 2., 3., 2.]), np.array([1., 3., 2., 1.]), ("min", "max")).tolist()
    [0, 1]
    """
    sx = np.where(np.asarray(goals[0]) == "max", -1.0, 1.0) * x
    sy = np.where(np.asarray(goals[1]) == "max", -1.0, 1.0) * y
    order = np.lexsort((np.arange(len(x)), sy, sx))  # by x, then y, then first
    front, best = [], math.inf
    for i in order:
        if sy[i] < best:
            front.append(int(i))
            best = sy[i]
    return np.array(sorted(front, key=lambda i: (x[i], i)), dtype=int)


def tie_break(column: str, objectives: dict, pareto: tuple):
    """The sort key among designs equally good in ``column``: the other objectives in turn (the
    Pareto partner of ``column`` first, then the file's order; a missing value last), then the
    design number.  A tie is so never won by a design another tie dominates: the best of the
    front's x is the front's first design.

    >>> key = tie_break("m", {"m": "min", "k": "max"}, ("m", "k"))
    >>> min([{"design": 0, "m": 1.0, "k": 5.0}, {"design": 1, "m": 1.0, "k": 7.0}], key=key)["design"]
    1
    """
    others = [c for c in objectives if c != column]
    if column in pareto:
        partner = pareto[1 - pareto.index(column)]
        others = [partner] + [c for c in others if c != partner]
    signs = [1.0 if objectives[c] == "min" else -1.0 for c in others]

    def key(row: dict) -> tuple:
        values = (s * row[c] for s, c in zip(signs, others))
        return (*(v if math.isfinite(v) else math.inf for v in values), row["design"])

    return key


def spearman(a: np.ndarray, b: np.ndarray) -> float | None:
    """Spearman's rank correlation of two samples (None where one is constant or < 3 points)."""
    from scipy.stats import spearmanr

    finite = np.isfinite(a) & np.isfinite(b)
    a, b = a[finite], b[finite]
    if len(a) < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return None
    return float(spearmanr(a, b).statistic)


def summarize(result) -> dict[str, Any]:
    study, rows = result.study, result.rows
    ok = _ok(rows)
    breaking = broken(study, rows)
    meeting = [r for r in ok if r["design"] not in breaking]
    names = study.names
    kinds = [status_kind(r["status"]) for r in rows if r is not None]  # the journal refuses any other
    counts = {"sampled": study.sampled, "after_constraints": len(study.ids), "ok": len(ok),
              "no_valid_pose": kinds.count("no valid pose"), "invalid": kinds.count("invalid"),
              "failed": kinds.count("failed")}
    if study.result_constraints:
        counts["breaking_result_constraints"] = len(breaking)

    def design(r: dict) -> dict:
        return {"design": r["design"], "parameters": {n: r[n] for n in names},
                "objectives": {c: _clean(r[c]) for c in study.objectives}}

    best = {}
    for column, goal in study.objectives.items():
        finite = [r for r in meeting if math.isfinite(r[column])]
        if not finite:
            best[column] = None
            continue
        target = (min if goal == "min" else max)(r[column] for r in finite)
        pick = min((r for r in finite if r[column] == target), key=tie_break(column, study.objectives, study.pareto))
        best[column] = {"goal": goal, "value": _clean(target), **design(pick)}
    out: dict[str, Any] = {
        "case": study.name, "file": str(study.path) if study.path else None, "study": "design",
        "base": {"kind": study.base_kind, "name": study.base.get("name"),
                 "file": str(study.base_path) if study.base_path and study.base_path != study.path else None,
                 "poses": int(max((r["poses"] for r in rows if r is not None), default=0))},
        "parameters": [_parameter(p) for p in study.parameters],
        "sampling": {"method": study.method, "samples": study.samples, "seed": study.seed,
                     "constraints": [c.text for c in study.constraints]},
        "models": list(study.models), "regular_workspace": study.regular_workspace,
        "designs": counts, "objectives": dict(study.objectives), "best": best,
    }
    if study.result_constraints:
        out["result_constraints"] = [{"constraint": c.text, "broken_by": sum(c.text in t for t in breaking.values())}
                                     for c in study.result_constraints]
    if study.pareto:
        xc, yc = study.pareto
        pts = [r for r in meeting if math.isfinite(r[xc]) and math.isfinite(r[yc])]
        x = np.array([r[xc] for r in pts])
        y = np.array([r[yc] for r in pts])
        front = pareto_front(x, y, (study.objectives[xc], study.objectives[yc])) if pts else np.zeros(0, int)
        out["pareto"] = {"x": xc, "y": yc, "goals": [study.objectives[xc], study.objectives[yc]],
                         "front": [{"design": pts[i]["design"], xc: _clean(x[i]), yc: _clean(y[i]),
                                    "parameters": {n: pts[i][n] for n in names}} for i in front]}
    sens: dict[str, dict[str, float | None]] = {}
    for column in study.objectives:
        b = np.array([r[column] for r in ok], dtype=float)
        sens[column] = {n: spearman(np.array([r[n] for r in ok], dtype=float), b) for n in names}
    out["sensitivity"] = {"method": "Spearman rank correlation of each parameter with each objective over the "
                                    "designs with a valid pose (+1: the objective grows with the parameter)",
                          "values": sens, "coupled_by_constraints": coupled(study.constraints)}
    if study.saltelli:
        from compare.studies.design import sobol

        valid = [r is not None and r["status"] == STATUS_OK for r in rows]
        outputs = {c: np.array([float(r[c]) if good else np.nan for r, good in zip(rows, valid)])
                   for c in numeric_columns(study)}
        out["sobol"] = sobol.summary(outputs, names)
    if "fem_vs_analytic_max" in (ok[0] if ok else {}):
        gaps = [(r["fem_vs_analytic_max"], r["design"]) for r in ok if math.isfinite(r["fem_vs_analytic_max"])]
        if gaps:
            value, which = max(gaps)
            out["fem_vs_analytic"] = {"max": value, "design": which,
                                      "median": float(np.median([g for g, _ in gaps]))}
    out["execution"] = result.execution.describe()
    out["results"] = str(result.journal) if result.journal else None
    return out


def numeric_columns(study) -> list[str]:
    """The result columns that are numbers a design computes (not its number, its parameters,
    its status or its pose counts)."""
    from compare.studies.design.evaluate import Evaluator

    skip = {"design", "status", "poses", "valid_poses", *study.names}
    return [c for c in Evaluator.of(study).columns if c not in skip]


def coupled(constraints) -> list[dict[str, Any]]:
    """The constraints that name two or more parameters: they keep only some combinations, so
    those parameters are not sampled independently and a rank correlation of one of them carries
    part of the others' effect."""
    return [{"constraint": c.text, "parameters": list(c.names)} for c in constraints if len(c.names) >= 2]


def _parameter(p) -> dict[str, Any]:
    keys = [t[1] if (t[2], t[3]) == (1.0, 0.0) else {"key": t[1], "times": t[2], "plus": t[3]} for t in p.targets]
    from compare.studies.design.units import parameter_unit

    entry: dict[str, Any] = {"name": p.name, "keys": keys, "unit": parameter_unit(p.targets)}
    if p.values is not None:
        entry["values"] = list(p.values)
    else:
        entry.update(min=p.low, max=p.high, log=p.log)
        if p.points:
            entry["points"] = p.points
    return entry


def _clean(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def blocks(s: dict[str, Any]) -> list:
    d = s["designs"]
    head = [s["case"] + (f"  ({s['file']})" if s.get("file") else ""),
            f"{d['ok']} of {d['after_constraints']} designs with a valid pose ({d['sampled']} sampled by "
            f"{s['sampling']['method']}, {d['sampled'] - d['after_constraints']} left out by the constraints; "
            f"{d['no_valid_pose']} reach no pose, {d['invalid']} invalid, {d['failed']} failed); each over "
            f"{s['base']['poses']} poses of the base {s['base']['kind']}, models: {', '.join(s['models'])}."]
    if s.get("result_constraints"):
        parts = ", ".join(f"{e['constraint']!r} ({e['broken_by']})" for e in s["result_constraints"])
        head.append(f"{d['breaking_result_constraints']} of the {d['ok']} break a constraint on the results: {parts}; "
                    "they are kept in the results, marked, and left out of the best designs and the Pareto front.")
    gap = s.get("fem_vs_analytic")
    if gap:
        head.append(f"FE = analytic to {num(gap['max'], '.1e')} over every design (largest relative difference, "
                    f"design {gap['design']}; median {num(gap['median'], '.1e')}).")
    names = [p["name"] for p in s["parameters"]]
    out = [("text", head)]
    rows = []
    for column, entry in s["best"].items():
        if entry is None:
            rows.append([f"{column} ({s['objectives'][column]})", "-", "-"] + ["-"] * len(names))
            continue
        rows.append([f"{column} ({entry['goal']})", num(entry["value"], ".4g"), str(entry["design"])] +
                    [num(entry["parameters"][n], ".4g") for n in names])
    out.append(("table", "Best design per objective", ["objective", "value", "design", *names], rows))
    if s.get("pareto"):
        p = s["pareto"]
        shown = [n for n in names if n not in (p["x"], p["y"])]  # a parameter on an axis is shown once
        front = [[str(e["design"]), num(e[p["x"]], ".4g"), num(e[p["y"]], ".4g")] +
                 [num(e["parameters"][n], ".4g") for n in shown] for e in p["front"]]
        out.append(("table", f"Pareto front: {p['x']} ({p['goals'][0]}) against {p['y']} ({p['goals'][1]}), "
                             f"{len(front)} designs", ["design", p["x"], p["y"], *shown], front))
    sens = s["sensitivity"]["values"]
    judged = [c for c in sens if c not in names]  # an objective that is a parameter has no sensitivity to it
    out.append(("table", "Sensitivity: Spearman rank correlation, parameter -> objective",
                ["objective", *names], [[c, *(num(v, "+.2f") for v in sens[c].values())] for c in judged]))
    noisy = False
    if s.get("sobol"):
        sob = s["sobol"]["values"]
        rows_sobol = [c for c in s["objectives"] if c not in names]
        out.append(("table", f"Sensitivity: Sobol' indices S1 / ST (first order / total, Saltelli design of "
                             f"{s['sobol']['base_samples']} base points), parameter -> objective",
                    ["objective", *names], [[c, *(f"{num(v['S1'], '.2f')} / {num(v['ST'], '.2f')}"
                                                  for v in sob[c].values())] for c in rows_sobol]))
        noisy = any(v[k] is not None and not -1e-9 <= v[k] <= 1.0 + 1e-9
                    for c in rows_sobol for v in sob[c].values() for k in ("S1", "ST"))
    notes = [f"note: the constraint {e['constraint']!r} couples {', '.join(e['parameters'][:-1])} and "
             f"{e['parameters'][-1]} (only some combinations are sampled): their rank correlations are not "
             "independent, each carries part of the others' effect."
             for e in s["sensitivity"].get("coupled_by_constraints", [])]
    itself = [c for c in sens if c in names]
    if itself:
        notes.append(f"note: the objective{'s' if len(itself) > 1 else ''} {', '.join(itself)} "
                     f"{'are parameters' if len(itself) > 1 else 'is a parameter'}: no sensitivity row (a parameter's "
                     "rank correlation with itself is 1).")
    if noisy:
        notes.append(f"note: Sobol' indices from {s['sobol']['base_samples']} base points: some fall outside [0, 1] "
                     "-- estimation noise at this sample size (the estimators' error shrinks as 1 / sqrt(N)); more "
                     "samples narrow them.")
    if notes:
        out.append(("text", notes))
    e = s["execution"]
    rate = f", {e['designs_per_s']:.3g} designs/s" if e.get("designs_per_s") else ""
    out.append(("text", [f"ran: {e['designs_computed']} designs computed, {e['designs_read_back']} read back from "
                         f"{s['results']}; {e['scheduler']}, {_count(e['tasks'], 'task')} of "
                         f"{'up to ' if e['tasks'] > 1 else ''}{_count(e['designs_per_task'], 'design')}, "
                         f"{e['wall_s']:.1f} s{rate}."]))
    return out


def _count(n: int, word: str) -> str:
    """``n`` and ``word``, plural but for one (1 task, 2 tasks, 0 tasks)."""
    return f"{n} {word}{'' if n == 1 else 's'}"


def render_text(s: dict[str, Any]) -> str:
    return render_blocks_text(blocks(s))


def render_markdown(s: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(s), s["case"])


def render_csv(result) -> str:
    """Every design's row, design order (the results file, sorted)."""
    from compare.studies.design.evaluate import Evaluator

    columns = Evaluator.of(result.study).columns
    rows = [r for r in result.rows if r is not None]
    if result.study.result_constraints:  # the mark: which result constraints a design breaks
        breaking = broken(result.study, rows)
        columns = columns + ["broken_constraints"]
        rows = [{**r, "broken_constraints": "; ".join(breaking.get(r["design"], []))} for r in rows]
    header = encode(columns, [dict(zip(columns, columns))])
    return header + encode(columns, rows)
