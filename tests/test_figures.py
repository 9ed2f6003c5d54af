"""Every figure is produced with the axes, labels and statements a reader needs (matplotlib
objects, not pixels; the PNGs themselves were looked at when the figures were designed)."""
from __future__ import annotations

import numpy as np
import pytest

from compare.studies import assumptions
from compare.studies import convergence
from compare.studies import trajectory
from compare.studies import workspace
from compare.casefiles.case import load_case
from compare.outputs.machine_figure import auto_scale, figure_machine
from compare.studies.pose import run_case
from compare.studies.sweep import run_sweep
from conftest import CASES


def texts(fig) -> str:
    """Every piece of text on a figure: titles, labels, legends, annotations."""
    out = [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text"))]
    return "\n".join(t for t in out if t)


def test_machine_figure():
    fig, scale = figure_machine(run_case(load_case(CASES / "case1.yaml")))
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("y (m)", "z (m)")
    words = texts(fig)
    for text in ("x 10^5", "bars: tapered", "bar 1: -585.5 N (compression)", "bar 2: +93.2 N (tension)", "undeformed",
                 "W = (500 N, 500 N, 0 N m)"):
        assert text in words, text
    assert scale == 1e5


def test_one_magnification_rule():
    """Two cases of similar stiffness get the same factor (case1 x1e5 and paper_table3 x6.31e4 before)."""
    assert auto_scale(np.array([4.8e-7]), 1.0) == auto_scale(np.array([7.4e-7]), 1.0) == 1e5
    fig, scale = figure_machine(run_case(load_case(CASES / "paper_table3.yaml")))
    assert scale == 1e5


@pytest.fixture(scope="module")
def example3():
    return run_sweep(load_case(CASES / "example3.yaml"), progress=False)


def test_path_figure(example3):
    fig, scale = trajectory.figure_path(example3)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("y (m)", "z (m)")
    words = texts(fig)
    assert "bars: tapered" in words and "W = (500 N, 0 N, 0 N m)" in words and "% of the path" in words
    peak = np.nanmax(np.hypot(*example3.analytic.displacement[:, :2].T))
    drawn = peak * scale / 0.3
    assert 0.025 < drawn < 0.25  # the deformation is visible


def test_deflection_figure(example3):
    fig = trajectory.figure_deflections(example3)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["dy (um)", "dz (um)", "dphi (urad)"]
    assert len(fig.legends) == 1 and not any(ax.get_legend() for ax in fig.axes)
    words = texts(fig)
    assert "bars: tapered" in words and "the paper's printed maximum" in words
    assert "opposite sign" in words  # Example 3 prints dphi's maximum as -1.9336e-4 deg
    paper_line = [line for line in fig.axes[2].lines if line.get_linestyle() == "--"][0]
    assert paper_line.get_ydata()[0] == pytest.approx(np.radians(-1.9336e-4) * 1e6)


def test_workspace_maps():
    sweep = run_sweep(load_case(CASES / "workspace_singular.yaml"), progress=False)
    fig = workspace.figure_maps(sweep)
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert any("rotation free: eig. of inv(C_yz) (N/m)" in t for t in titles)
    assert any("(um)" in t for t in titles) and not any("log10" in t for t in titles)
    words = texts(fig)
    assert "near-singular: cond(A) > 100" in words
    assert words.count("phi = 75 deg") == 2  # the name and the description; W stated once
    assert words.count("W = (") == 1


def test_cell_edges_are_on_the_cell_edges():
    """A 2 x 2 block in a 4 x 3 grid of unit spacing: its outline is 8 unit edges on the half-integers."""
    mask = np.zeros((4, 3), dtype=bool)
    mask[1:3, 0:2] = True
    segments = workspace.cell_edges(mask, np.arange(4.0), np.arange(3.0))
    assert len(segments) == 8
    assert {float(v) % 1 for seg in segments for v in seg.ravel()} == {0.5}


def test_tornado_figure():
    report = assumptions.run_assumptions(load_case(CASES / "assumptions.yaml"))
    fig = assumptions.figure_tornado(report)
    ax = fig.axes[0]
    assert ax.get_xlabel().startswith("change of the deflection")
    words = texts(fig)
    assert "assumed" in words and "not from the paper" in words
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["dy", "dz", "dphi"]
    assert any(t.get_text().startswith(("+", "-")) for t in ax.texts)  # values on the bars


def test_convergence_figure():
    study = convergence.run_convergence(load_case(CASES / "case1.yaml"))
    fig = convergence.figure_convergence(study)
    ax = fig.axes[0]
    assert ax.get_title().startswith("Mesh convergence")
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert "stops" in texts(fig)
