"""Constraints on a design study's results (``moving_mass_kg <= 80``): applied to the rows, a
design that breaks one kept and marked, left out of the best designs and the Pareto front; an
unknown column refused by key path (docs/design-studies.md, "Constraints on results")."""
from __future__ import annotations

import copy

import pytest

from compare.casefiles.errors import CaseError
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.execute import Execution
from compare.studies.design.spec import parse_design
from compare.studies.design.study import StudyResult
from compare.studies.design.summary import render_csv, render_text, summarize
from test_design_studies import BASE, design

MASS_KG = {a: 7850 * 2 * 2 * 0.8 * a + 20 + 3 * 4.0 for a in (0.001, 0.002, 0.004)}
"""The moving mass by hand (Table 1 machine, test_design_studies): two chains of two bars of
0.8 m and area a at 7850 kg/m^3, the 20 kg platform, three 4 kg carriages: 57.12, 82.24 and
132.48 kg."""


def finished(data: dict) -> StudyResult:
    """The study's rows computed here, one by one (what run_study gathers from the cluster)."""
    study = parse_design(copy.deepcopy(data), None)
    rows = Evaluator.of(study).rows(study.ids, study.values)
    return StudyResult(study, rows, Execution(), None)


@pytest.fixture(scope="module")
def constrained() -> StudyResult:
    return finished(design(objectives={"min_k_trans_min_fem": "max", "moving_mass_kg": "min"},
                           constraints=["moving_mass_kg <= 80"]))


def test_a_result_constraint_keeps_the_sample_and_goes_to_the_rows():
    """A constraint naming a result column takes no design out of the sample (the results are
    not known before the designs run): all 3 x 2 grid designs are run."""
    study = parse_design(design(constraints=["moving_mass_kg <= 80", "area >= 0.001"]), None)
    assert len(study.ids) == 6
    assert [c.text for c in study.result_constraints] == ["moving_mass_kg <= 80"]
    assert [c.text for c in study.constraints] == ["area >= 0.001"]


def test_designs_breaking_it_are_left_out_of_the_best_and_the_front(constrained):
    """Only the area 0.001 m^2 designs weigh <= 80 kg (57.12 kg by hand; 0.002 m^2: 82.24 kg):
    the stiffest of them is area 0.001, E 200 GPa (the compliance is a sum of 1/(E A) terms), not
    the stiffest of all (area 0.004); the front holds that design only."""
    assert MASS_KG[0.001] < 80 < MASS_KG[0.002]
    s = summarize(constrained)
    assert s["best"]["min_k_trans_min_fem"]["parameters"] == {"area": 0.001, "E": 200.0e9}
    assert [e["parameters"] for e in s["pareto"]["front"]] == [{"area": 0.001, "E": 200.0e9}]
    assert s["designs"]["breaking_result_constraints"] == 4
    assert s["designs"]["ok"] == 6  # kept: every design is still a row with a valid pose
    assert s["result_constraints"] == [{"constraint": "moving_mass_kg <= 80", "broken_by": 4}]
    assert "4 of the 6 break a constraint on the results" in render_text(s)


def test_the_rows_are_kept_and_marked(constrained):
    """The CSV of the finished study has every design, and a broken_constraints column naming the
    constraint on the four heavier designs (empty on the two that meet it)."""
    lines = render_csv(constrained).splitlines()
    header = lines[0].split(",")
    assert header[-1] == "broken_constraints" and len(lines) == 7
    marks = {int(line.split(",")[0]): line.rsplit(",", 1)[1] for line in lines[1:]}
    light = {r["design"] for r in constrained.rows if r["area"] == 0.001}
    assert {d for d, m in marks.items() if m == ""} == light
    assert all(m == "moving_mass_kg <= 80" for d, m in marks.items() if d not in light)


def test_without_result_constraints_the_outputs_have_no_mark():
    """No result constraint: the CSV's columns are the results file's, unchanged."""
    result = finished(design(parameters={"E": {"key": "robot.bars.E", "values": [70.0e9, 200.0e9]}}))
    assert render_csv(result).splitlines()[0].split(",") == Evaluator.of(result.study).columns
    assert "result_constraints" not in summarize(result)


@pytest.mark.parametrize("text, pattern", [
    ("moving_mass_kgg <= 80", r"constraints\[0\]: 'moving_mass_kgg' is not a parameter or a result column.*"
                              r"did you mean 'moving_mass_kg'"),
    ("status <= 1", r"constraints\[0\]: 'status' is a result column of text, not a number to constrain"),
    ("min_k_trans_min_fem >= 1e6 +", r"constraints\[0\]: expected a name, a number"),
])
def test_an_unknown_or_bad_result_column_is_refused_by_key_path(text, pattern):
    with pytest.raises(CaseError, match=pattern) as info:
        parse_design(design(constraints=[text]), None)
    assert info.value.path == "constraints[0]"


def test_a_mass_constraint_without_masses_says_why():
    base = copy.deepcopy(BASE)
    del base["masses"]
    with pytest.raises(CaseError, match=r"constraints\[0\]: .*no masses block"):
        parse_design(design(base=base, constraints=["moving_mass_kg <= 80"]), None)
