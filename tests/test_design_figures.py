"""What the design study's figures draw: numbers on every axis (a log-scaled parameter within
one decade included, where matplotlib's default log ticks draw none) and a unit in every axis
label, the parameters' units read off their key paths (docs/case-files.md)."""
from __future__ import annotations

import re

from compare.studies.design.execute import Execution
from compare.studies.design.study import StudyResult
from compare.studies.design.summary import summarize
from test_design_input_checks import _rows
from test_design_studies import design, study_of


def _study_result():
    """Four parameters: a log area within one decade (the shipped study's), a log E under a
    factor of 2.5 (no 1-2-5 tick inside), a log drive stiffness over two decades, an angle."""
    study = study_of(design(parameters={
        "area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"], "min": 0.0015, "max": 0.006, "log": True,
                 "points": 2},
        "E": {"key": "robot.bars.E", "min": 1.9e11, "max": 2.1e11, "log": True, "points": 2},
        "k_tor": {"key": "robot.drives.k_tor", "min": 1e3, "max": 1e5, "log": True, "points": 2},
        "phi": {"key": "workspace.phi_deg", "values": [0.0, 5.0]}},
        objectives={"min_k_trans_min_fem": "max", "moving_mass_kg": "min"}))
    rows = _rows(study, [("ok", 40.0 + 3 * k, 1.0e9 + 1.0e7 * k * k) for k in range(len(study.ids))])
    result = StudyResult(study, rows, Execution(), None)
    return result, summarize(result)


def test_every_axis_of_the_scatter_matrix_has_numbers_and_a_unit():
    from compare.studies.design.plots import figure_pareto, figure_scatter

    result, summary = _study_result()
    assert [p["unit"] for p in summary["parameters"]] == ["m^2", "Pa", "N m/rad", "deg"]
    fig = figure_scatter(result, summary)
    fig.canvas.draw()
    axes = fig.axes
    assert len(axes) == 2 * 4
    for ax in axes:
        for ticks, (low, high) in ((ax.xaxis.get_major_ticks(), ax.get_xlim()),
                                   (ax.yaxis.get_major_ticks(), ax.get_ylim())):
            texts = [t.label1.get_text() for t in ticks if low <= t.get_loc() <= high]
            assert len(texts) >= 2 and all(texts), (ax.get_xlabel(), texts)
    bottom = [ax.get_xlabel() for ax in axes[-4:]]
    assert bottom == ["area (m^2)", "E (Pa)", "k_tor (N m/rad)", "phi (deg)"]
    left = [axes[0].get_ylabel(), axes[4].get_ylabel()]
    assert left == ["min_k_trans_min_fem (N/m)", "moving_mass_kg (kg)"]
    pareto = figure_pareto(result, summary)
    (ax,) = pareto.axes
    assert re.fullmatch(r"moving_mass_kg \(kg\) -- min", ax.get_xlabel())
    assert re.fullmatch(r"min_k_trans_min_fem \(N/m\) -- max", ax.get_ylabel())
