"""Trajectory figures mark what they cannot draw: an invalid point is a shaded band on the
deflection plots and a cross on the path (not a silent gap), a point beyond small-displacement
theory is marked too, and the legends list both models (the FE one also when it was not run).

The trajectory: Example 3's machine along four listed poses -- two ordinary ones, one out of
reach (y = 0.9 m, beyond the rails at +/-a = 0.5 m, Table 1) and one near the parallel
singularity of cases/workspace_singular.yaml (y = -0.28 m, z = 0.3 m, phi = 75 deg)."""
from __future__ import annotations

import numpy as np
import pytest

from compare.studies import trajectory
from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.studies.sweep import run_sweep
from conftest import CASES

POSES = [(0.0, 0.3, 0.0), (0.9, 0.3, 0.0), (0.05, 0.32, 0.0), (-0.28, 0.3, 75.0)]


def _case():
    data = yaml12.load((CASES / "example3.yaml").read_text(encoding="utf-8")).data
    data["trajectory"] = {"poses": [{"y": y, "z": z, "phi_deg": phi} for y, z, phi in POSES]}
    del data["reference"]
    return parse_case(data)


@pytest.fixture(scope="module")
def sweep():
    return run_sweep(_case(), progress=False)


def _style(ax, label_start: str):
    """(face colour, hatch) of the span whose legend label starts with ``label_start``."""
    (p,) = [p for p in ax.patches if (p.get_label() or "").startswith(label_start)]
    return p.get_facecolor(), p.get_hatch()


def _spans(ax, style) -> list[tuple[float, float]]:
    """x extents (data) of the shaded spans of ``style`` on ``ax``."""
    out = []
    for p in ax.patches:
        if (p.get_facecolor(), p.get_hatch()) == style:
            x = p.get_patch_transform().transform(p.get_path().vertices)[:, 0]
            out.append((float(x.min()), float(x.max())))
    return out


def _legend(fig) -> list[str]:
    return [t.get_text() for legend in fig.legends for t in legend.get_texts()]


def test_sweep_is_what_the_test_assumes(sweep):
    assert sweep.valid.tolist() == [True, False, True, True]
    assert "unreachable" in sweep.reasons[1]


def test_deflection_figure_shades_invalid_and_large_points(sweep):
    fig = trajectory.figure_deflections(sweep)
    labels = _legend(fig)
    assert "analytic (Castigliano)" in labels and "FE" in labels
    assert "invalid (1: unreachable or singular), no value" in labels
    assert "beyond small displacements" in labels
    invalid, beyond = _style(fig.axes[0], "invalid"), _style(fig.axes[0], "beyond")
    for ax in fig.axes:  # every panel, the band around point 1 (half-way to its neighbours) and 3
        assert _spans(ax, invalid) == [(pytest.approx(0.5), pytest.approx(1.5))]
        assert _spans(ax, beyond) == [(pytest.approx(2.5), pytest.approx(3.5))]
    fig.clf()


def test_path_figure_marks_invalid_and_large_points(sweep):
    fig, _ = trajectory.figure_path(sweep)
    labels = _legend(fig)
    assert {"deformed, analytic (Castigliano)", "deformed, FE"} <= set(labels)
    ax = fig.axes[0]
    invalid = [line for line in ax.lines if line.get_label().startswith("invalid (1")]
    assert len(invalid) == 1 and np.allclose(invalid[0].get_xydata(), [[0.9, 0.3]])
    large = [line for line in ax.lines if line.get_label().startswith("beyond small displacements (1)")]
    assert len(large) == 1 and np.allclose(large[0].get_xydata(), [[-0.28, 0.3]])
    fig.clf()


def test_legends_list_the_fe_model_when_it_was_not_run():
    analytic_only = run_sweep(_case(), with_fem=False, progress=False)
    fig = trajectory.figure_deflections(analytic_only)
    assert "FE: not computed" in _legend(fig)
    fig.clf()
    fig, _ = trajectory.figure_path(analytic_only)
    assert "deformed, FE: not computed" in _legend(fig)
    fig.clf()
