"""``--convergence`` names its error metric and states its scales; ``largest %`` is the plain
per-component relative error a reader expects (Example 1, 1 stepped element: 3.88 %, where the
scaled error is 2.65e-2).  Expected values by hand from the definitions in the docstrings."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compare.studies import convergence
from compare.casefiles.case import load_case
from conftest import CASES


def test_mesh_error_by_hand():
    """ref = (3, 4, 2) um/urad, L = 1 m: s_t = 5 um, s_r = max(2 urad, 5 um / 1 m) = 5 urad;
    d = (3.3, 4, 2.2): scaled max(0.3/5, 0, 0.2/5) = 0.06, plain (0.1, 0, 0.1)."""
    error, plain = convergence.mesh_error([3e-6, 4e-6, 2e-6], [3.3e-6, 4e-6, 2.2e-6], 1.0)
    assert error == pytest.approx(0.06, rel=1e-12)
    assert plain == pytest.approx([0.1, 0.0, 0.1], rel=1e-12)


def test_mesh_error_with_a_zero_component():
    """ref = (3 um, 0, 1 urad), L = 0.5 m: s_t = 3 um, s_r = max(1, 6) urad; d.dz = 1 nm gives
    1e-9 / 3e-6 = 3.33e-4 scaled, and no plain ratio (None, not 0 or inf)."""
    error, plain = convergence.mesh_error([3e-6, 0.0, 1e-6], [3e-6, 1e-9, 1e-6], 0.5)
    assert error == pytest.approx(1e-9 / 3e-6, rel=1e-12)
    assert plain[1] is None and plain[0] == 0.0 and plain[2] == 0.0


@pytest.fixture(scope="module")
def study():
    return convergence.run_convergence(load_case(CASES / "case1.yaml"))


def test_study_states_its_scales_and_both_numbers(study):
    """Example 1 (Table 1: L = h1 + h2 = 0.2 m): the reference is the exact taper on 64 elements,
    i.e. the exact series' last row; s_t, s_r and both columns follow from it by hand."""
    stepped, exact = study["series"][0], study["series"][1]
    assert (stepped["taper"], exact["taper"]) == ("stepped", "exact")
    ref = exact["rows"][-1]
    ref_d = np.array([ref["dy"], ref["dz"], ref["dphi"]])
    s_t = math.hypot(ref["dy"], ref["dz"])
    s_r = max(abs(ref["dphi"]), s_t / 0.2)
    assert stepped["scales"] == pytest.approx({"translation_m": s_t, "rotation_rad": s_r, "length_m": 0.2})
    first = stepped["rows"][0]
    d = np.array([first["dy"], first["dz"], first["dphi"]])
    by_hand = max(abs(d[0] - ref_d[0]) / s_t, abs(d[1] - ref_d[1]) / s_t, abs(d[2] - ref_d[2]) / s_r)
    assert first["error"] == pytest.approx(by_hand, rel=1e-9)
    assert first["largest_percent"] == pytest.approx(100 * np.max(np.abs(d / ref_d - 1)), rel=1e-9)
    assert first["error"] == pytest.approx(2.65e-2, abs=5e-5)  # the audit's number ...
    assert first["largest_percent"] == pytest.approx(3.88, abs=5e-3)  # ... and the per-component one


def test_text_names_the_metric_and_the_scales(study):
    text = convergence.render_text(study)
    flat = " ".join(text.split())
    assert "largest relative difference of dy, dz, dphi" not in flat
    assert "|dphi - dphi_ref| / s_r" in flat and "s_r = max(|dphi_ref|, s_t / L)" in flat
    sc = study["series"][0]["scales"]
    assert f"s_t = {sc['translation_m']:.4e} m, s_r = {sc['rotation_rad']:.4e} rad (L = 0.2 m)" in text
    assert "largest %" in text and all(len(line) <= 100 for line in text.splitlines())
    assert study["error_metric"] == convergence.ERROR_METRIC
    header = convergence.render_csv(study).splitlines()[0].split(",")
    assert header[-3:] == ["error", "order", "largest_percent"]  # extended, not renamed
