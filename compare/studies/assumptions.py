"""What each modelling assumption costs: the detailed FE model with the paper's assumptions
relaxed one at a time and cumulatively, against the paper-equivalent model.

For a single pose the report gives dy, dz, dphi of each variant; for a trajectory the largest
|dy|, |dz|, |dphi| along it.  Where the analytic model has a closed form for the relaxed parts
(offsets, columns, guide rods; see :mod:`analytic.structure`) it runs beside the FE model.
Every combination of the relaxed assumptions is also solved, to state which one comes nearest
the paper's FEA column -- with the sections as given, nothing tuned.
"""
from __future__ import annotations

import csv
import io
import itertools
import math
from typing import Any

import numpy as np

from analytic.structure import Detail

from compare.models.machine import machine_of
from compare.casefiles.case import Case, reference_mismatch
from compare.studies.difference import relative_displacement_difference
from compare.outputs.figures import pyplot, save
from compare.outputs.table import QUANTITIES, csv_number, num, render_blocks_markdown, render_blocks_text, shown
from compare.studies.variants import variants



def _measure(case: Case, config, detail: Detail) -> dict[str, Any]:
    """FE (and, where it exists, analytic) deflection of one variant: at the pose, or the largest
    magnitudes along a trajectory."""
    fem = machine_of(case).fem_batch(config, detail=detail)
    single = len(config.poses) == 1
    summary = (lambda d: d[0]) if single else (lambda d: np.abs(d).max(axis=0))
    out = {"fem": dict(zip(QUANTITIES, map(float, summary(fem.displacement)))),
           "energy_shares": dict(zip(fem.components, map(float, fem.energy_shares.mean(axis=0)))),
           "analytic": None, "fem_vs_analytic": None}
    # the closed forms of relaxed parts exist for the 2PRR-PPR's offsets, columns and guide rods;
    # for a described machine the analytic model is the generic one, as described (no relaxed part)
    machine = machine_of(case)
    if machine.closed_form(detail):
        ana = machine.analyze(config.poses, detail)
        out["analytic"] = dict(zip(QUANTITIES, map(float, summary(ana.displacement))))
        out["fem_vs_analytic"] = float(relative_displacement_difference(ana.displacement, fem.displacement,
                                                                        machine_of(case).length_scale).max())
    return out


def run_assumptions(case: Case) -> dict[str, Any]:
    """The assumption report of a case with a ``detail`` block (docs/assumptions.md; a spatial
    machine's: :mod:`compare.studies.spatial_assumptions`)."""
    if machine_of(case).n_dof == 6:
        from compare.studies.spatial_assumptions import run_spatial_assumptions

        return run_spatial_assumptions(case)
    detail = case.detail
    poses = case.study.poses
    if case.study.kind == "pose":
        machine_of(case).analyze(poses)  # names the chain (leg) or cond(A)
    config, condition, _ = machine_of(case).conditions(poses)
    config = config.take(condition <= case.max_condition)  # NaN (out of reach) compares False
    if len(config.poses) == 0:
        raise ValueError("no reachable, non-singular pose to study")
    rows = []
    baseline = None
    machine = machine_of(case)
    for v in variants(detail, machine.baseline_label):
        m = _measure(case, config, v.detail)
        if baseline is None:
            baseline = m["fem"]
        m["change_percent"] = {q: 100 * (m["fem"][q] / baseline[q] - 1) if baseline[q] else math.nan
                               for q in baseline}  # dy, dz, dphi -- dy, dz for a point platform
        rows.append({"label": v.label, "kind": v.kind, "relaxed": list(v.detail.relaxed), **m})
    report: dict[str, Any] = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": "assumptions",
        "over": "pose" if case.study.kind == "pose" else f"{case.study.kind}: {case.study.description}",
        "measure": "deflection at the pose" if case.study.kind == "pose"
        else f"largest |deflection| over the {case.study.kind} (reachable points)",
        "bar_model": machine_of(case).bar_model,
        "order": list(detail.relaxed),
        "sections": {name: {"E": s.E, "A": s.A, "I": s.I, "source": s.source}
                     for name in ("platform", "offsets", "guide_rods", "columns")
                     if (s := getattr(detail, name)) is not None},
        "joints": detail.joints,
        "joints_at": machine.joints_at,
        "machine_case": machine.description() is not None,
        "base_components": list(machine_of(case).fem_batch(config.take(slice(0, 1))).components),
        "column_base_z": machine.column_base_z(detail),
        "variants": rows,
        "reference": case.reference,
    }
    fea = case.reference.get("fea")
    if fea and case.study.kind == "pose" and not reference_mismatch(case):
        near = _nearest(case, config, detail, fea)
        if near is not None:
            report["nearest_to_paper_fea"] = near
    return report


def _nearest(case: Case, config, detail: Detail, fea: dict[str, float]) -> dict[str, Any] | None:
    """The combination of relaxed assumptions whose FE deflection is nearest the paper's FEA
    column (smallest largest |relative difference| over the quantities the column gives, zero
    values excluded: a difference against 0 is undefined).  None where no quantity is usable."""
    usable = {q: v for q, v in fea.items() if q in QUANTITIES and v != 0}
    if not usable:
        return None
    best = None
    on = detail.relaxed
    for k in range(len(on) + 1):
        for names in itertools.combinations(on, k):
            fem = machine_of(case).fem_batch(config, detail=detail.only(names))
            d = fem.displacement[0]
            diff = {q: 100 * (d[i] / usable[q] - 1) for i, q in enumerate(QUANTITIES) if q in usable}
            worst = max(abs(v) for v in diff.values())
            if best is None or worst < best["max_abs_percent"]:
                best = {"relaxed": list(names), "fem": dict(zip(QUANTITIES, map(float, d))),
                        "paper": fea, "difference_percent": diff, "max_abs_percent": worst}
    best["combinations_tried"] = 2 ** len(on)
    best["ignored"] = sorted(q for q in fea if q not in usable)
    return best


def _qs(report: dict[str, Any]) -> tuple[str, ...]:
    """The deflection's components of the report: dy, dz, dphi -- dy, dz for a point platform."""
    return tuple(report["variants"][0]["fem"])


def _label(variant: dict[str, Any]) -> str:
    """A variant's label in the tables: a cumulative one as '+ <the part it adds>'."""
    return "+ " + variant["label"].split(" + ")[-1] if variant["kind"] == "cumulative" else variant["label"]


def _show(q: str, value: float | None) -> str:
    return num(None if value is None else shown(q, value), ".4e")


def blocks(report: dict[str, Any]) -> list:
    """The assumption report as text and table blocks (compare.outputs.table)."""
    head = [report["case"] + (f"  ({report['file']})" if report.get("file") else ""),
            f"assumption report over the {report['over']}; bars: {report['bar_model']}",
            f"{report['measure']}{' (dphi in deg)' if 'dphi' in _qs(report) else ''}; change against the "
            + ("machine as described (the closed form's assumptions)" if report.get("machine_case")
               else "paper-equivalent model"),
            "a row without + relaxes one part alone; a row '+ part' adds that part to the rows above it, in "
            "this order: " + " + ".join(report["order"])]
    qs = _qs(report)
    units = {"dy": "(m)", "dz": "(m)", "dphi": "(deg)"}
    header = ["variant", *(f"{q} {units[q]}" for q in qs), *(f"{q} %" for q in qs), "closed f.", "FE-an."]
    rows = []
    for v in report["variants"]:
        ana = v["analytic"]
        rows.append([_label(v), *(_show(q, v["fem"][q]) for q in qs),
                     *(num(v["change_percent"][q], "+.1f") for q in qs),
                     "yes" if ana else "-", num(v["fem_vs_analytic"], ".1e")])
    names = []
    for v in report["variants"]:
        names += [n for n in v["energy_shares"] if n not in names]
    share_tables = []
    base = report.get("base_components") or names[:5]  # the closed form's parts, then the detailed model's
    groups = ([n for n in names if n in base], [n for n in names if n not in base])
    for part in groups:
        if part:
            share_tables.append([[_label(v)] + [num(100 * v["energy_shares"][n], ".1f") if n in v["energy_shares"]
                                               else "-" for n in part] for v in report["variants"]])
    sections = ["Sections used (SI):"]
    for name, s in report["sections"].items():
        sections.append(f"  {name}: E = {s['E']:.3g} Pa, A = {s['A']:.4g} m^2, I = {s['I']:.4g} m^4 -- {s['source']}")
    if report["joints"] is not None:
        joints = report["joints"]
        sections.append(f"  joints: {'clamped' if joints == 'clamped' else f'{joints:.3g} N m/rad at ' + report.get('joints_at', 'R1, A, R2, B')}")
    if "columns" in report["sections"]:
        sections.append(f"  columns clamped at z = {report['column_base_z']:g} m")
    out = [("text", head), ("table", "", header, rows)]
    machine = report.get("machine_case", False)
    for k, (part, share_rows) in enumerate(zip([g for g in groups if g], share_tables)):
        title = "Strain-energy shares (%) per variant" + (
            (": the closed form's parts" if machine else ": the paper's components") if k == 0 else
            (": the parts the closed form takes as rigid" if machine else ": the parts the paper takes as rigid"))
        out.append(("table", title, ["variant", *part], share_rows))
    out.append(("text", sections))
    near = report.get("nearest_to_paper_fea")
    if near:
        which = " + ".join(near["relaxed"]) or "paper-equivalent (nothing relaxed)"
        diffs = ", ".join(f"{q} {num(v, '+.1f', ' %')}" for q, v in near["difference_percent"].items())
        ignored = f"; {', '.join(near['ignored'])} not compared (zero in the paper's column)" if near["ignored"] else ""
        out.append(("text", [f"Nearest the paper's FEA column of the {near['combinations_tried']} combinations: {which}",
                             f"  {diffs} (largest {num(near['max_abs_percent'], '.1f')} %; sections as given, "
                             f"nothing tuned{ignored})"]))
    return out


def _spatial(report: dict[str, Any]):
    """The spatial report's module where ``report`` is one (its own tables), else None."""
    from compare.studies import lower_assumptions, spatial_assumptions

    if lower_assumptions.is_lower(report):  # a 3-PRS, Delta, Tricept: its own tables and parts
        return lower_assumptions
    return spatial_assumptions if spatial_assumptions.is_spatial(report) else None


def render_text(report: dict[str, Any]) -> str:
    if _spatial(report):
        return _spatial(report).render_text(report)
    return render_blocks_text(blocks(report))


def render_markdown(report: dict[str, Any]) -> str:
    if _spatial(report):
        return _spatial(report).render_markdown(report)
    return render_blocks_markdown(blocks(report), report["case"])


def render_csv(report: dict[str, Any]) -> str:
    if _spatial(report):
        return _spatial(report).render_csv(report)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    qs = _qs(report)
    units = {"dy": "m", "dz": "m", "dphi": "rad"}
    writer.writerow(["variant", "kind", "relaxed", "model", *(f"{q}_{units[q]}" for q in qs),
                     *(f"{q}_change_percent" for q in qs)])
    for v in report["variants"]:
        for model in ("fem", "analytic"):
            if v[model] is None:
                continue
            change = [csv_number(v["change_percent"][q]) if model == "fem" else "" for q in qs]
            writer.writerow([v["label"], v["kind"], "+".join(v["relaxed"]), model,
                             *(csv_number(v[model][q]) for q in qs), *change])
    return buffer.getvalue()


def figure_tornado(report: dict[str, Any]):
    """Horizontal bars: % change of dy, dz, dphi for each assumption alone and cumulatively, the
    values on the bars, the assumed sections' caveat on the figure."""
    plt = pyplot()

    rows = [v for v in report["variants"] if v["kind"] != "baseline"]
    rows = sorted([v for v in rows if v["kind"] == "one at a time"],
                  key=lambda v: max(abs(c) for c in v["change_percent"].values())) + \
        [v for v in rows if v["kind"] == "cumulative"]
    fig, (ax, notes) = plt.subplots(1, 2, figsize=(11, 0.62 * len(rows) * 1.5 + 2.2), dpi=120,
                                    gridspec_kw={"width_ratios": [3, 1.05]}, layout="constrained")
    qs = _qs(report)
    height = 0.26 if len(qs) <= 3 else 0.8 / len(qs)
    colors = {"dy": "tab:blue", "dz": "tab:orange", "dphi": "tab:green"}
    values = np.array([[v["change_percent"][q] for q in qs] for v in rows], dtype=float)
    span = float(np.nanmax(np.abs(values))) if values.size else 1.0
    for k, q in enumerate(qs):  # dy on top in each group, as in the legend
        y = np.arange(len(rows)) + ((1 - k) if len(qs) <= 3 else (len(qs) - 1) / 2 - k) * height
        bars = ax.barh(y, values[:, k], height, color=colors[q] if len(qs) <= 3 else f"C{k}", label=q)
        for bar, value in zip(bars, values[:, k]):
            if np.isfinite(value):
                text = "0" if abs(value) < 0.5 else f"{value:+.0f}"
                ax.annotate(text, (value, bar.get_y() + height / 2), xytext=(3 if value >= 0 else -3, 0),
                            textcoords="offset points", ha="left" if value >= 0 else "right", va="center", fontsize=7)
    ax.set_yticks(np.arange(len(rows)))
    ax.set_yticklabels([("alone: " if v["kind"] == "one at a time" else "+ ") + v["label"].split(" + ")[-1]
                        for v in rows], fontsize=8)
    ax.axvline(0, color="k", lw=0.8)
    n_one = sum(v["kind"] == "one at a time" for v in rows)
    if 0 < n_one < len(rows):
        ax.axhline(n_one - 0.5, color="0.5", ls="--", lw=0.8)
        ax.annotate("cumulative, in this order (each row adds one)", (0.99, n_one - 0.45), xycoords=("axes fraction", "data"),
                    ha="right", va="bottom", fontsize=7, color="0.4")
    low = float(np.nanmin(values)) if values.size else 0.0
    high = float(np.nanmax(values)) if values.size else 1.0
    ax.set_xlim(min(1.3 * low, -0.08 * span), max(1.2 * high, 0.08 * span))
    ax.set_xlabel(f"change of the deflection against the {report['variants'][0]['label']} model (%)")
    ax.set_title(f"{report['case']}\nwhat each relaxed assumption costs, alone and cumulative (bars: {report['bar_model']})",
                 fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right", title="deflection", title_fontsize=8, reverse=False)
    notes.axis("off")
    caveat = ["measure: " + report["measure"], "", "Sections used -- assumed,", "not from the paper:"]
    if _spatial(report):
        caveat = ["measure: " + report["measure"], "", "Relaxed parts (every leg):", *_spatial(report).parts_text(report)]
    for name, s in report.get("sections", {}).items():
        caveat.append(f"  {name}: E {s['E']:.3g} Pa, A {s['A']:.3g} m^2, I {s['I']:.3g} m^4")
    if not _spatial(report) and report["joints"] is not None:
        caveat.append(f"  joints: {report['joints'] if report['joints'] == 'clamped' else format(report['joints'], '.3g') + ' N m/rad'}")
    caveat += ["", "Each comes from", "docs/assumptions.md; override", "them in the case's detail block."] \
        if not _spatial(report) else ["", "Each from the case's", "detail block",
                                      f"({getattr(_spatial(report), 'DOC', 'docs/spatial-machines.md')})."]
    import textwrap

    notes.text(0.0, 1.0, "\n".join(line if len(line) < 44 else "\n    ".join(textwrap.wrap(line, 42))
                                   for line in caveat), va="top", ha="left", fontsize=7.5, family="monospace",
               transform=notes.transAxes)
    return fig


def plot_tornado(path, report: dict[str, Any], fmt: str = "png"):
    return save(figure_tornado(report), path, fmt)
