"""The --out figure of a machine of lower mobility (compare/outputs/lower_figure.py) shows what a
designer reads it by, as the spatial machines' figures do: the rigid platform, the legs' ground
nodes numbered (the Tricept's central leg as C), the sliders, the tool point P (at its deformed
place) and the force's direction."""
from pathlib import Path

import numpy as np
import pytest

from compare.casefiles.case import load_case
from compare.outputs import lower_figure
from compare.studies.lower_report import run_lower

ROOT = Path(__file__).resolve().parents[1]


def drawn(name, monkeypatch, tmp_path):
    """The figure of cases/machines/<name>.yaml, kept open (save replaced), and its FE frame."""
    kept = {}
    monkeypatch.setattr(lower_figure, "save", lambda fig, path, fmt: kept.setdefault("fig", fig) and Path(path))
    case = load_case(ROOT / "cases" / "machines" / f"{name}.yaml")
    result = run_lower(case, views=True)
    frame, solution = result.fem.frames[0], result.fem.solutions[0]
    _, scale = lower_figure.plot_lower_frame(tmp_path / "f.png", case, frame, solution, result.fem.displacement[0])
    return kept["fig"], frame, solution, scale


@pytest.mark.parametrize("name, legs, sliders", [("3prs", "leg 1-3", True), ("tricept", "leg 1-3, C central", False)])
def test_the_figure_marks_platform_ground_nodes_sliders_p_and_the_force(name, legs, sliders, monkeypatch, tmp_path):
    fig, frame, solution, scale = drawn(name, monkeypatch, tmp_path)
    labels = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"platform (rigid), deformed", f"legs' ground nodes (fixed), {legs}", "tool point P, deformed",
            "force of the wrench at P (direction)"} <= labels
    assert ("sliders on their drive springs, deformed" in labels) == sliders
    ax = fig.axes[0]
    numbers = sorted(t.get_text() for t in ax.texts)
    assert numbers == (["1", "2", "3", "C"] if name == "tricept" else ["1", "2", "3"])
    # P drawn where the FE moved it: its node plus scale times its displacement under the wrench
    # (the last load case), read back from the star's 3D offsets
    star = [c for c in ax.collections if getattr(c, "get_label", lambda: "")() == "tool point P, deformed"][0]
    P = frame.nodes["P"]
    expected = np.asarray(frame.model.nodes, dtype=float).reshape(-1, 3)[P] + scale * solution.u[-1].reshape(-1, 6)[P, :3]
    assert np.allclose(np.array(star._offsets3d, dtype=float).ravel(), expected, rtol=0, atol=1e-12)
