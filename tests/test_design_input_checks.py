"""A design study's input refused before a design runs, and its results file and summary read
as they are: parameter names that are result columns, objectives that are not quantities,
constraints without a parameter or dividing by zero, --workers beyond memory or cores, long
scheduler addresses, empty cells for missing values, edited results files named by file and
line, the best design's ties broken by the other objectives, constraints that couple parameters.
(docs/design-studies.md; issue 20.)"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest

from compare.studies.design.evaluate import Evaluator
from compare.studies.design.journal import Journal, encode, parse_value
from compare.studies.design.spec import parse_design
from compare.casefiles.errors import CaseError
from test_design_studies import design, study_of


@pytest.mark.parametrize("name", ["moving_mass_kg", "status", "design", "circle_radius_m_fem", "poses"])
def test_a_parameter_named_like_a_result_column_is_refused_naming_it(name):
    """A parameter is a column of the results file: one named like a column the study computes
    would be overwritten by the result (moving_mass_kg) or break the file (status)."""
    data = design()
    data["parameters"] = {name: {"key": "robot.bars.E", "values": [70.0e9, 200.0e9]}}
    with pytest.raises(CaseError, match=rf"^parameters\.{name}: '{name}' is a column the study computes") as info:
        study_of(data)
    assert info.value.path == f"parameters.{name}"


@pytest.mark.parametrize("column", ["status", "design"])
def test_an_objective_that_is_not_a_quantity_is_refused_naming_it(column):
    with pytest.raises(CaseError, match=rf"^objectives\.{column}: .*not a quantity to maximize or minimize"):
        study_of(design(objectives={column: "max"}))


@pytest.mark.parametrize("text, pattern", [
    ("1 >= 0", r"constraints\[0\]: names no parameter \('1 >= 0'"),
    ("2 * 3 < 7", r"constraints\[0\]: names no parameter"),
    ("0 / 0 >= area", r"constraints\[0\]: divides by zero"),
    ("area / (1 - 1) > 0", r"constraints\[0\]: divides by zero"),
    ("E / 0 > area", r"constraints\[0\]: divides by zero"),
])
def test_constraints_without_a_parameter_or_dividing_by_a_constant_zero_are_refused(text, pattern):
    with pytest.raises(CaseError, match=pattern) as info:
        study_of(design(constraints=[text]))
    assert info.value.path == "constraints[0]"


def test_constant_sub_expressions_are_folded_not_refused():
    """``area * (2 - 1) / 2 <= 0.001`` keeps the areas up to 0.002 (by hand: 0.002 / 2 = 0.001)."""
    study = study_of(design(constraints=["area * (2 - 1) / 2 <= 0.001"]))
    assert sorted(set(study.values[:, 0].tolist())) == [0.001, 0.002]


def test_workers_beyond_the_cores_or_the_memory_are_refused_naming_the_flag(monkeypatch):
    """4 processes per core at most; and n x (75 MB + a design's peak) within the machine's
    memory (a pretended 1 GB machine of 64 cores holds 13 workers of 75 MB: 1024 / 75 = 13.6)."""
    from compare.studies.design import execute

    monkeypatch.setattr(execute.os, "cpu_count", lambda: 64)
    monkeypatch.setattr(execute, "memory_mb", lambda: 1024.0)
    execute.check_workers(13)
    with pytest.raises(CaseError, match=r"^--workers: 14 processes need ~1\.0 GB .* at most 13 here"):
        execute.check_workers(14)
    with pytest.raises(CaseError, match=r"^--workers: 4 processes need .* at most 3 here"):
        execute.check_workers(4, per_design_mb=225.0)  # 1024 / 300 = 3.4
    with pytest.raises(CaseError, match=r"^--workers: 1024 processes on 64 cores \(at most 4 per core, 256"):
        execute.check_workers(1024)
    # no --workers: the cores, or fewer where the memory holds fewer (1024 / (75 + 25) = 10.2)
    assert execute.local_workers(None, per_design_mb=25.0) == 10
    monkeypatch.setattr(execute, "memory_mb", lambda: 1.0e6)
    assert execute.local_workers(None) == 64


def test_a_long_scheduler_address_is_shortened_in_messages():
    from compare.studies.design.cluster import shown

    address = "tcp://" + "h" * 5000 + ":8786"
    text = shown(address)
    assert len(text) < 100 and text.endswith(f"({len(address)} characters)")


def test_missing_values_are_empty_cells_and_read_back_as_nan():
    """The docs: a value that does not exist is an empty cell (not ``nan``); files of earlier
    versions (``nan``) still read."""
    assert encode(["a", "b"], [{"a": math.nan, "b": 1.5}]) == ",1.5\n"
    assert math.isnan(parse_value("a", "")) and math.isnan(parse_value("a", "nan"))


def _journal_with_rows(tmp_path: Path):
    study = study_of(design())
    columns = Evaluator.of(study).columns
    journal = Journal(tmp_path, "j", columns, study.fingerprint(), len(study.ids))
    row = {c: math.nan for c in columns} | {"design": 0, "area": 0.001, "E": 70e9, "status": "ok", "poses": 21,
                                            "valid_poses": 21}
    journal.append([row, row | {"design": 1, "status": "no valid pose: unreachable"}])
    journal.close()
    return study, columns


def test_an_edited_results_file_is_refused_naming_the_file_and_line(tmp_path):
    """A line that is not UTF-8, a status this tool never writes: file:line in the message."""
    study, columns = _journal_with_rows(tmp_path)
    path = tmp_path / "j_designs.csv"
    good = path.read_bytes()
    assert b",nan" not in good  # missing values are empty cells in the file too

    def read():
        return Journal(tmp_path, "j", columns, study.fingerprint(), len(study.ids))

    assert sorted(read().done) == [0, 1]
    path.write_bytes(good.replace(b"no valid pose: unreachable", b"no valid pose: \xff\xfe"))
    with pytest.raises(CaseError, match=rf"^{path}:3: not UTF-8 text"):
        read()
    path.write_bytes(good.replace(b"no valid pose: unreachable", b"done"))
    with pytest.raises(CaseError, match=rf"^{path}:3: status 'done' is not one this tool writes"):
        read()


def test_the_summary_counts_add_up_to_the_designs():
    from compare.studies.design.execute import Execution
    from compare.studies.design.study import StudyResult
    from compare.studies.design.summary import summarize

    study = study_of(design())
    rows = _rows(study, [("ok", 1.0, 5.0), ("no valid pose: y", 1.0, 5.0), ("invalid: x", 1.0, 5.0),
                         ("failed: z", 1.0, 5.0), ("ok", 2.0, 6.0), ("ok", 3.0, 7.0)])
    d = summarize(StudyResult(study, rows, Execution(), None))["designs"]
    assert d["ok"] + d["no_valid_pose"] + d["invalid"] + d["failed"] == d["after_constraints"] == 6
    assert (d["ok"], d["no_valid_pose"], d["invalid"], d["failed"]) == (3, 1, 1, 1)


def _rows(study, entries):
    """Rows of ``study``'s designs with (status, moving_mass_kg, min_k_trans_min_fem)."""
    columns = Evaluator.of(study).columns
    out = []
    for k, (status, mass, k_min) in enumerate(entries):
        row = {c: math.nan for c in columns} | {"design": int(study.ids[k]), "status": status, "poses": 1,
                                                "valid_poses": 1, "moving_mass_kg": mass, "min_k_trans_min_fem": k_min}
        row.update({n: float(v) for n, v in zip(study.names, study.values[k])})
        out.append(row)
    return out


def test_the_best_of_an_objective_breaks_ties_by_the_other_objectives():
    """Designs 0 and 1 weigh the same, design 1 is stiffer: design 1 dominates design 0, so it is
    the lightest design reported, and the front's first point (by hand from the values)."""
    from compare.studies.design.execute import Execution
    from compare.studies.design.study import StudyResult
    from compare.studies.design.summary import summarize

    study = study_of(design(objectives={"moving_mass_kg": "min", "min_k_trans_min_fem": "max"}))
    rows = _rows(study, [("ok", 50.0, 1.0e8), ("ok", 50.0, 2.0e8), ("ok", 60.0, 3.0e8), ("ok", 60.0, 3.0e8),
                         ("ok", 70.0, 2.5e8), ("ok", 80.0, 3.0e8)])
    s = summarize(StudyResult(study, rows, Execution(), None))
    assert s["best"]["moving_mass_kg"]["design"] == 1
    assert s["best"]["min_k_trans_min_fem"]["design"] == 2  # 2 and 3 equal in both: the first; 5 is heavier
    assert [e["design"] for e in s["pareto"]["front"]] == [1, 2]


def test_the_summary_says_when_a_constraint_couples_parameters():
    from compare.studies.design.execute import Execution
    from compare.studies.design.study import StudyResult
    from compare.studies.design.summary import render_text, summarize

    study = study_of(design(constraints=["E * area >= 1e8", "area <= 0.004"]))
    rows = _rows(study, [("ok", 1.0 + k, 5.0 + k) for k in range(len(study.ids))])
    s = summarize(StudyResult(study, rows, Execution(), None))
    assert s["sensitivity"]["coupled_by_constraints"] == [{"constraint": "E * area >= 1e8",
                                                           "parameters": ["area", "E"]}]
    text = render_text(s)
    assert "the constraint 'E * area >= 1e8' couples area and E" in text
    assert "'area <= 0.004' couples" not in text
