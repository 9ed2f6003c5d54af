"""Sobol' sensitivity indices of a design study from a Saltelli design (``sampling: {method:
saltelli, samples: N}``; compare.studies.design.sobol): the estimators against the Ishigami
function's analytic indices, the design's structure, and a small study end to end."""
from __future__ import annotations

import copy

import numpy as np
import pytest
from scipy.stats import qmc

from compare.casefiles.errors import CaseError
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.execute import Execution
from compare.studies.design.sampling import _sobol
from compare.studies.design.sobol import saltelli_matrices, sobol_indices
from compare.studies.design.spec import parse_design
from compare.studies.design.study import StudyResult
from compare.studies.design.summary import render_text, summarize
from test_design_studies import design


def ishigami_indices(a: float = 7.0, b: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """The analytic first-order and total indices of f = sin x1 + a sin^2 x2 + b x3^4 sin x1,
    x_i uniform on [-pi, pi] (Ishigami & Homma 1990; Saltelli et al. 2008, "Global Sensitivity
    Analysis. The Primer", sec. 4.9): V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2,
    V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V3 = 0, V13 = 8 b^2 pi^8 / 225."""
    pi = np.pi
    v = a ** 2 / 8 + b * pi ** 4 / 5 + b ** 2 * pi ** 8 / 18 + 0.5
    v1, v2, v13 = 0.5 * (1 + b * pi ** 4 / 5) ** 2, a ** 2 / 8, 8 * b ** 2 * pi ** 8 / 225
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def test_the_closed_form_matches_the_published_values():
    """a = 7, b = 0.1: S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437) (Ishigami & Homma
    1990, as tabulated by Saltelli et al. 2010)."""
    first, total = ishigami_indices()
    assert first == pytest.approx([0.3139, 0.4424, 0.0], abs=5e-5)
    assert total == pytest.approx([0.5576, 0.4424, 0.2437], abs=5e-5)


@pytest.mark.parametrize("seed", [0, 1])
def test_the_estimators_recover_the_ishigami_indices(seed):
    """N = 2^14 base points of a scrambled Sobol' sequence (81,920 evaluations): the Saltelli
    (2010) first-order and Jansen (1999) total estimators within 0.005 of the analytic indices
    (measured over seeds 0-9: at most 0.0009 off; at N = 2^12 up to 0.027, so 0.005 is what this
    N supports, not a loose bound)."""
    u = saltelli_matrices(_sobol(qmc, 6, seed, 2 ** 14), 3)
    x = -np.pi + 2 * np.pi * u
    y = np.sin(x[:, 0]) + 7.0 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
    found = sobol_indices(y, 3)
    first, total = ishigami_indices()
    assert found["n"] == 2 ** 14
    assert np.abs(found["S1"] - first).max() < 0.005
    assert np.abs(found["ST"] - total).max() < 0.005


def test_a_point_with_no_value_is_left_out_of_every_index():
    """A NaN output (a design with no valid pose) drops its point j from A, B and every AB_i;
    an output that does not vary has no index (NaN, never 0)."""
    u = saltelli_matrices(np.random.default_rng(3).random((16, 4)), 2)
    y = u[:, 0] + 0.5 * u[:, 1]
    y[16 + 5] = np.nan  # B's point 5
    found = sobol_indices(y, 2)
    assert found["n"] == 15
    keep = np.arange(16) != 5
    again = sobol_indices(np.concatenate([block[keep] for block in y.reshape(4, 16)]), 2)
    assert np.array_equal(found["S1"], again["S1"]) and np.array_equal(found["ST"], again["ST"])
    assert np.isnan(sobol_indices(np.ones(4 * 8), 2)["S1"]).all()


def saltelli_study(samples: int = 4) -> dict:
    return design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"], "min": 0.001,
                                       "max": 0.004},
                              "E": {"key": "robot.bars.E", "min": 70.0e9, "max": 210.0e9}},
                  sampling={"method": "saltelli", "samples": samples, "seed": 5},
                  objectives={"min_k_trans_min_fem": "max", "moving_mass_kg": "min"})


def test_a_saltelli_sample_is_a_b_and_the_mixed_matrices():
    """N (d + 2) designs in the order A, B, AB_area, AB_E: AB_i is A with column i from B."""
    study = parse_design(saltelli_study(), None)
    v = study.values
    assert v.shape == (4 * 4, 2) and study.sampled == 16
    a, b, ab_area, ab_e = v.reshape(4, 4, 2)
    assert np.array_equal(ab_area[:, 0], b[:, 0]) and np.array_equal(ab_area[:, 1], a[:, 1])
    assert np.array_equal(ab_e[:, 0], a[:, 0]) and np.array_equal(ab_e[:, 1], b[:, 1])


def test_a_small_saltelli_study_end_to_end():
    """16 designs of the Table 1 machine through both models.  The moving mass depends on the
    bar area alone (by hand: 7850 * 2 * 2 * 0.8 * area + 32 kg), so E's indices of the mass are
    0 exactly and the area's equal the estimators applied to the hand masses; the stiffness
    depends on both (its indices of E > 0).  The text report prints the Sobol' table beside the
    rank correlations."""
    study = parse_design(saltelli_study(), None)
    rows = Evaluator.of(study).rows(study.ids, study.values)
    s = summarize(StudyResult(study, rows, Execution(), None))
    sobol = s["sobol"]
    assert sobol["base_samples"] == 4 and sobol["points_used"]["moving_mass_kg"] == 4
    mass = sobol["values"]["moving_mass_kg"]
    assert mass["E"] == {"S1": 0.0, "ST": 0.0}
    by_hand = sobol_indices(7850 * 2 * 2 * 0.8 * study.values[:, 0] + 32.0, 2)
    assert mass["area"]["S1"] == pytest.approx(by_hand["S1"][0], rel=1e-9)
    assert mass["area"]["ST"] == pytest.approx(by_hand["ST"][0], rel=1e-9)
    stiffness = sobol["values"]["min_k_trans_min_fem"]
    assert stiffness["E"]["ST"] > 0.05 and stiffness["area"]["ST"] > 0.05
    text = render_text(s)
    assert "Sobol' indices S1 / ST" in text and "Spearman rank correlation" in text
    # an index outside [0, 1] (impossible: estimation noise at a small N) is said; an objective that
    # is itself a parameter gets no sensitivity row (its correlation with itself is 1 by definition)
    import copy

    noisy = copy.deepcopy(s)
    noisy["sobol"]["values"]["moving_mass_kg"]["area"]["S1"] = 1.19
    assert "note: Sobol' indices from 4 base points: some fall outside [0, 1]" in render_text(noisy)
    assert "outside [0, 1]" not in text or any(not -1e-9 <= v[k] <= 1 + 1e-9 for c in s["objectives"]
                                                for v in sobol["values"][c].values() for k in ("S1", "ST"))
    itself = copy.deepcopy(s)
    itself["objectives"]["area"] = "min"
    itself["sensitivity"]["values"]["area"] = {"area": 1.0, "E": 0.0}
    shown = render_text(itself)
    assert "note: the objective area is a parameter: no sensitivity row" in shown
    assert not [line for line in shown.splitlines() if line.split()[:2] == ["area", "+1.00"]]


def test_a_parameter_constraint_is_refused_with_saltelli():
    with pytest.raises(CaseError, match=r"constraints\[0\]: a saltelli sample keeps every design") as info:
        parse_design(copy.deepcopy(saltelli_study()) | {"constraints": ["area <= 0.003"]}, None)
    assert info.value.path == "constraints[0]"


def test_a_saltelli_study_counts_its_designs_against_the_limit():
    """N (d + 2) designs are what the designs limit weighs: 8 x 4 = 32 > 30."""
    with pytest.raises(CaseError, match="32"):
        parse_design(saltelli_study(8) | {"limits": {"designs": 30}}, None)
