"""The figures of a design study: the Pareto front, the parameter-against-objective scatter
matrix, and (through compare.cli.writes) the best design's own maps."""
from __future__ import annotations

import math

import numpy as np

from compare.outputs.figures import pyplot
from compare.studies.design.summary import _ok, broken


def _label(column: str, parameters: dict | None = None) -> str:
    """``column (unit)`` for a result column or a parameter (``parameters``: name -> unit)."""
    from compare.studies.design.units import column_unit

    return f"{column} ({column_unit(column, parameters) or '?'})"


def _short(value: float, _pos=None) -> str:
    """A tick label of 2 significant digits, exponents without '+' and leading zeros: 2e-3, 1e5.

    >>> _short(0.002), _short(1.0e5), _short(0.0015), _short(2.1e11)
    ('0.002', '1e5', '0.0015', '2.1e11')
    """
    text = f"{value:.2g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return text


def _log_ticks(axis, low: float, high: float) -> None:
    """Labelled ticks on a log axis of any span: decades where there are two or more inside,
    else 1, 2, 5 per decade where those give two to four, else (a span under a factor of 2.5)
    three values spread in log, to 2 digits."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter

    def inside(subs) -> int:
        decades = range(math.floor(math.log10(low)) - 1, math.ceil(math.log10(high)) + 1)
        return sum(low <= m * 10.0 ** e <= high for e in decades for m in subs)

    if inside((1.0,)) >= 2:
        axis.set_major_locator(LogLocator(base=10, subs=(1.0,), numticks=6))
    elif inside((1.0, 2.0, 5.0)) >= 2:
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    else:
        axis.set_major_locator(FixedLocator([float(_short(v)) for v in np.geomspace(low, high, 3)]))
    axis.set_major_formatter(FuncFormatter(_short))
    axis.set_minor_formatter(NullFormatter())  # the minor labels overlap


def figure_pareto(result, summary: dict):
    """All designs with a valid pose in the plane of the two Pareto objectives (those that break a
    constraint on the results drawn apart, as crosses), the front drawn through its designs, the
    best of each objective marked."""
    plt = pyplot()
    p = summary["pareto"]
    xc, yc = p["x"], p["y"]
    ok = [r for r in _ok(result.rows) if math.isfinite(r[xc]) and math.isfinite(r[yc])]
    breaking = broken(result.study, result.rows)
    meeting = [r for r in ok if r["design"] not in breaking]
    fig, ax = plt.subplots(figsize=(7.5, 5.2), constrained_layout=True)
    ax.scatter([r[xc] for r in meeting], [r[yc] for r in meeting], s=14, color="0.65",
               label=f"{len(meeting)} designs")
    if len(meeting) < len(ok):
        out = [r for r in ok if r["design"] in breaking]
        ax.scatter([r[xc] for r in out], [r[yc] for r in out], s=16, marker="x", color="0.35", lw=0.8,
                   label=f"{len(out)} breaking a constraint on the results")
    front = p["front"]
    ax.plot([e[xc] for e in front], [e[yc] for e in front], "o-", color="tab:red", ms=5, lw=1.2,
            label=f"Pareto front ({len(front)} designs)", drawstyle="steps-post" if len(front) > 1 else "default")
    for e in front[:12]:
        ax.annotate(str(e["design"]), (e[xc], e[yc]), textcoords="offset points", xytext=(4, -10), fontsize=7,
                    color="tab:red")
    units = {e["name"]: e.get("unit") for e in summary["parameters"]}
    ax.set_xlabel(f"{_label(xc, units)} -- {p['goals'][0]}")
    ax.set_ylabel(f"{_label(yc, units)} -- {p['goals'][1]}")
    if ok and min(r[yc] for r in ok) > 0 and max(r[yc] for r in ok) / min(r[yc] for r in ok) > 20:
        ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"{summary['case']}\nPareto front (design numbers in red)", fontsize=9)
    return fig


def figure_scatter(result, summary: dict):
    """One panel per (objective, parameter): how each objective moves with each parameter, with
    Spearman's rank correlation in the corner."""
    plt = pyplot()
    names = [p["name"] for p in summary["parameters"]]
    objectives = list(summary["objectives"])
    ok = _ok(result.rows)
    sens = summary["sensitivity"]["values"]
    fig, axes = plt.subplots(len(objectives), len(names), squeeze=False, constrained_layout=True,
                             figsize=(2.6 * len(names) + 0.8, 2.2 * len(objectives) + 0.6))
    logs = {p["name"]: p.get("log", False) for p in summary["parameters"]}
    units = {p["name"]: p.get("unit") for p in summary["parameters"]}
    for i, column in enumerate(objectives):
        values = np.array([r[column] for r in ok], dtype=float)
        for j, name in enumerate(names):
            ax = axes[i, j]
            ax.scatter([r[name] for r in ok], values, s=8, color="tab:blue", alpha=0.6)
            rho = sens[column][name]
            ax.text(0.03, 0.93, f"rho = {rho:+.2f}" if rho is not None else "rho: -", transform=ax.transAxes,
                    fontsize=7, va="top")
            if logs.get(name):
                ax.set_xscale("log")
                spread = [r[name] for r in ok] or [1.0]
                low, high = min(spread), max(spread)
                ax.set_xlim(low / 1.08, high * 1.08)
                _log_ticks(ax.xaxis, low, high)
            if i == len(objectives) - 1:
                ax.set_xlabel(_label(name, units), fontsize=8)
            if j == 0:
                ax.set_ylabel(_label(column, units), fontsize=7)
            ax.tick_params(which="both", labelsize=7)
            ax.yaxis.get_offset_text().set_fontsize(7)
            ax.grid(alpha=0.3)
    fig.suptitle(f"{summary['case']}: objectives against parameters ({len(ok)} designs)", fontsize=9)
    return fig
