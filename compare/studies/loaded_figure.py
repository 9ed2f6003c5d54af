"""The ``--loaded`` figures of a trajectory or a map (written by ``--out``): how far the linear
answer is from the loaded one as the load grows to 1, 2, 5 and 10 times the case's wrench.

- the loaded stiffness: the relative change of K(lambda W) from the linear K, analytic
  (:mod:`analytic.planar.loaded`, :mod:`analytic.spatial.loaded`) and the FE tangent;
- the FE's deflection under lambda W against lambda times its linear deflection: for a planar
  machine the geometrically exact one (fem's co-rotational ``solve_nonlinear``, labelled
  :data:`NONLINEAR_LABEL`; a pose where it stops short of the load -- a limit point, no
  convergence -- is a gap, named in the report's notes); for a spatial machine, whose frame's
  joints (universal, sliders on turning legs) the space co-rotational solve does not model, the second-order one (``solve(geometric=True)``: K +
  K_G(N) with N the converged axial forces, P-Delta; labelled :data:`SOLVE_LABEL`);
- the buckling load factor (analytic: the first compressed bar's Euler load; FE: the frame's
  linearized buckling): a load level above it is beyond buckling, where the FE's second-order
  solve refuses the load (a gap, never a number).

A trajectory: three panels against the path parameter.  A map: the analytic change and the
FE's deflection change at each load level (a 3D grid: its middle z-level), and a second figure
of the buckling margins.  The FE at the higher loads is one second-order solve per pose and
level, so only for studies of at most :data:`compare.studies.loaded_buckling.FE_POINTS` points.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

LOAD_FACTORS = (1.0, 2.0, 5.0, 10.0)
"""The load levels of the figure, times the case's wrench."""

SOLVE_LABEL = "FE second order (solve(geometric=True), P-Delta)"
"""What the figure's FE deflection is where the co-rotational solve was not run or does not model the frame."""

NONLINEAR_LABEL = "FE nonlinear (co-rotational)"
"""What the figure's FE deflection is with the FE (fem's ``solve_nonlinear``, planar or spatial)."""


def deflection_of(state):
    """(label, (n,) the FE deflection change drawn) of a :class:`SweepLoaded`: the co-rotational
    one where computed, else (no FE, or a spatial frame the space solve does not model at any
    point: "unsupported") the second-order one."""
    if state.nonlinear_change is not None and any(s != "unsupported" for s in state.nonlinear_status):
        return NONLINEAR_LABEL, state.nonlinear_change
    return SOLVE_LABEL, state.deflection_change


def _label(levels: dict) -> str:
    """The FE deflection's label of the figure's levels (the nonlinear one where any has it)."""
    labels = {deflection_of(s)[0] for s in levels.values() if np.any(np.isfinite(deflection_of(s)[1]))}
    return NONLINEAR_LABEL if NONLINEAR_LABEL in labels else SOLVE_LABEL


def load_levels(sweep, state) -> dict[float, object]:
    """{factor: :class:`compare.studies.loaded_sweep.SweepLoaded`} at :data:`LOAD_FACTORS`
    (``state``: the one at the case's load, reused)."""
    from compare.studies.loaded_buckling import FE_POINTS
    from compare.studies.loaded_sweep import generic, sweep_loaded

    described = generic(sweep)
    with_fem = int(sweep.valid.sum()) <= FE_POINTS
    return {f: state if f == 1.0 else sweep_loaded(sweep, f, with_fem=with_fem, described=described)
            for f in LOAD_FACTORS}


def _positive(values) -> np.ndarray:
    """Percent, NaN where not positive (a log axis)."""
    v = 100 * np.asarray(values, dtype=float)
    return np.where(v > 0, v, np.nan)


def figure_path(sweep, levels: dict, buckling, tolerance: float):
    """The three panels of a trajectory (the module docstring)."""
    from compare.outputs.figures import pyplot

    plt = pyplot()
    x = sweep.case.study.parameter
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), dpi=110, sharex=True, layout="constrained")
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, len(levels)))
    for c, (f, s) in zip(colours, levels.items()):
        axes[0].plot(x, _positive(sweep.full(s.change["analytic"])), "-", color=c, lw=2, label=f"{f:g} W, analytic")
        axes[0].plot(x, _positive(sweep.full(s.change["fem"])), "o", color=c, mfc="none", ms=4, label=f"{f:g} W, FE")
        axes[1].plot(x, _positive(sweep.full(deflection_of(s)[1])), "o-", color=c, ms=3, lw=1, label=f"{f:g} W")
        if s.nonlinear_change is not None:  # the second-order one beside the nonlinear (dotted)
            axes[1].plot(x, _positive(sweep.full(s.deflection_change)), ":", color=c, lw=1,
                         label=f"{f:g} W, second order")
    for ax in axes[:2]:
        ax.axhline(100 * tolerance, color="tab:red", ls="--", lw=1, label=f"tolerance {100 * tolerance:g} %")
    axes[0].set_ylabel("change of K from linear (%)")
    axes[0].set_title("loaded stiffness K(lambda W) against the linear K: analytic (lines), FE tangent (circles)",
                      fontsize=9)
    label = _label(levels)
    axes[1].set_ylabel(("|d_nl" if label == NONLINEAR_LABEL else "|d_2nd") + " - lambda d_lin| / |lambda d_lin| (%)")
    beside = " (dotted: second order)" if label == NONLINEAR_LABEL else ""
    axes[1].set_title(f"{label}{beside} against the linear deflection (gaps: the solve refused the load or "
                      "stopped short)", fontsize=9)
    axes[2].plot(x, sweep.full(buckling.factor), "-", color="tab:blue", lw=2, label="analytic (first bar's Euler load)")
    axes[2].plot(x, sweep.full(buckling.fem_factor), "o", color="tab:orange", mfc="none", ms=4,
                 label="FE frame (linearized buckling)")
    for f in levels:
        axes[2].axhline(f, color="0.5", ls=":", lw=1)
    axes[2].set_ylabel("buckling load factor")
    axes[2].set_title("buckling margin (dotted: the load levels drawn above)", fontsize=9)
    axes[2].set_xlabel(sweep.case.study.parameter_label)
    for ax in axes:
        if np.any(np.isfinite(np.concatenate([np.ravel(line.get_ydata()) for line in ax.get_lines()]))):
            ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=3)
    fig.suptitle(f"{sweep.case.name}: the linear answer under 1, 2, 5, 10 times the case's wrench", fontsize=10)
    return fig


def _map_panel(fig, ax, sweep, values, norm, title):
    from compare.studies.dynamics import _map_axes

    (a, la), (b, lb), level, shape = _map_axes(sweep.case.study)
    grid = sweep.full(values).reshape(shape)[level].T
    mesh = ax.pcolormesh(a, b, np.where(grid > 0, grid, np.nan), shading="nearest", cmap="magma_r", norm=norm)
    ax.set_title(title, fontsize=8)
    ax.set_xlabel(la)
    ax.set_ylabel(lb)
    return mesh, grid


def figure_maps(sweep, levels: dict, tolerance: float):
    """The map's loaded-mode panels: per load level the analytic change of K and the FE's
    second-order deflection change (%), one log colour scale per row, the tolerance's contour."""
    from matplotlib.colors import LogNorm

    from compare.outputs.figures import pyplot

    plt = pyplot()
    label = _label(levels)
    rows = (("change of K, analytic", lambda s: 100 * s.change["analytic"]),
            ("FE nonlinear deflection change" if label == NONLINEAR_LABEL else "FE 2nd-order deflection change",
             lambda s: 100 * deflection_of(s)[1]))
    fig, axes = plt.subplots(2, len(levels), figsize=(3.4 * len(levels), 6.6), dpi=110, layout="constrained",
                             squeeze=False)
    for r, (label, of) in enumerate(rows):
        values = [of(s) for s in levels.values()]
        positive = np.concatenate([v[np.isfinite(v) & (v > 0)] for v in values])
        norm = LogNorm(positive.min(), max(positive.max(), positive.min() * 10)) if positive.size else None
        mesh = None
        for ax, f, v in zip(axes[r], levels, values):
            if not np.any(np.isfinite(v)):
                ax.set_title(f"{label} at {f:g} W: not computed", fontsize=8)
                ax.set_axis_off()
                continue
            mesh, grid = _map_panel(fig, ax, sweep, v, norm, f"{label} at {f:g} W (%)")
            if np.nanmin(grid) < 100 * tolerance < np.nanmax(grid):
                from compare.studies.dynamics import _map_axes

                (a, _), (b, _), _, _ = _map_axes(sweep.case.study)
                ax.contour(a, b, grid, levels=[100 * tolerance], colors="tab:blue", linewidths=1)
        if mesh is not None:
            fig.colorbar(mesh, ax=axes[r], shrink=0.8, label=f"% (blue: the {100 * tolerance:g} % tolerance)")
    fig.suptitle(f"{sweep.case.name}: the linear answer under 1, 2, 5, 10 times the case's wrench\n"
                 f"{label}; white: invalid, or the FE solve refused the load or stopped short", fontsize=9)
    return fig


def figure_buckling_map(sweep, buckling):
    """The buckling load factor over the map, analytic and FE (log colour), the smallest marked."""
    from matplotlib.colors import LogNorm

    from compare.outputs.figures import pyplot

    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), dpi=110, layout="constrained")
    for ax, values, label in zip(axes, (buckling.factor, buckling.fem_factor),
                                 ("analytic: the first compressed bar's Euler load", "FE: the frame's linearized "
                                                                                     "buckling")):
        if not np.any(np.isfinite(values)):
            ax.set_title(f"{label}: {'none compressed' if label.startswith('a') else buckling.fem_note or 'none'}",
                         fontsize=8)
            ax.set_axis_off()
            continue
        good = values[np.isfinite(values) & (values > 0)]
        mesh, grid = _map_panel(fig, ax, sweep, values, LogNorm(good.min(), max(good.max(), 1.01 * good.min())),
                                f"buckling load factor, {label}\n(smallest {good.min():.4g}: star)")
        from compare.studies.dynamics import _map_axes

        (a, _), (b, _), _, _ = _map_axes(sweep.case.study)
        if np.nanmin(grid) < 1.0 < np.nanmax(grid):  # where it buckles under the case's wrench itself
            ax.contour(a, b, grid, levels=[1.0], colors="tab:blue", linewidths=1.5)
        j, i = np.unravel_index(np.nanargmin(grid), grid.shape)
        ax.plot(a[i], b[j], "*", color="tab:cyan", ms=14, mec="k")
        fig.colorbar(mesh, ax=ax, shrink=0.8, label="load factor (x the case's wrench)")
    fig.suptitle(f"{sweep.case.name}: buckling margin over the map\n(blue: factor 1, the machine buckles under "
                 "the case's wrench; white: invalid or none)", fontsize=10)
    return fig


def write_loaded_figures(folder, sweep, state, buckling, plot_format: str = "png",
                         tolerance: float | None = None) -> list[Path]:
    """Write ``<stem>_loaded.<fmt>`` (and a map's ``<stem>_buckling.<fmt>``) into ``folder``."""
    from compare.outputs.figures import save
    from compare.studies.loaded import TOLERANCE

    tolerance = TOLERANCE if tolerance is None else tolerance
    stem = sweep.case.path.stem if sweep.case.path else "study"
    out = Path(folder)
    levels = load_levels(sweep, state)
    if sweep.case.study.kind == "trajectory":
        return [save(figure_path(sweep, levels, buckling, tolerance), out / f"{stem}_loaded.{plot_format}",
                     plot_format)]
    return [save(figure_maps(sweep, levels, tolerance), out / f"{stem}_loaded.{plot_format}", plot_format),
            save(figure_buckling_map(sweep, buckling), out / f"{stem}_buckling.{plot_format}", plot_format)]
