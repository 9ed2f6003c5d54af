"""Mesh convergence of a lower-mobility machine's FE model (compare.studies.lower_convergence):
its elements are exact (the force-method beam, uniform and tapered), so every mesh meets the
virtual-joint model of analytic.spatial.lower (an independent code: leg chains reduced in
closed form) at the rounding floor, and the study says so instead of printing an order."""
from __future__ import annotations

import json

import pytest

from compare.__main__ import main
from compare.casefiles.case import load_case
from compare.studies import lower_convergence
from test_lower_case_file import CASES


def test_every_mesh_is_at_the_rounding_floor_and_the_study_says_so():
    """The shipped Tricept (tubes and bars as beams) at 1, 2 and 3 elements per member: deflection
    and C within 1e-12 of the analytic model (measured ~1e-14), no observed order, the plateau
    verdict in the text and a compliance_error column in the CSV."""
    study = lower_convergence.run_lower_convergence(load_case(CASES / "machines" / "tricept.yaml"), meshes=(1, 2, 3))
    rows = study["series"][0]["rows"]
    assert [r["elements"] for r in rows] == [1, 2, 3]
    assert all(r["error"] < 1e-12 and r["compliance_error"] < 1e-12 for r in rows)
    assert study["plateau"] and study["series"][0]["observed_order"] is None
    assert "no order of convergence to observe" in lower_convergence.render_text(study)
    assert lower_convergence.render_csv(study).splitlines()[0].endswith(",compliance_error")


def test_an_error_above_the_floor_is_not_called_a_plateau(monkeypatch):
    """A floor below the rounding the study measures: the verdict says the models differ."""
    monkeypatch.setattr(lower_convergence, "ROUNDING_FLOOR", 1e-30)
    study = lower_convergence.run_lower_convergence(load_case(CASES / "machines" / "3prs.yaml"), meshes=(1, 2))
    assert not study["plateau"] and "differ beyond rounding" in study["verdict"]


@pytest.mark.slow
def test_cli_convergence_on_a_lower_mobility_case(tmp_path, capsys):
    """--convergence on the shipped 3-PRS: the default meshes (1 .. 64), every one at the floor
    (< 1e-9), and its files under --out."""
    out = tmp_path / "out"
    assert main([str(CASES / "machines" / "3prs.yaml"), "--convergence", "--format", "json", "--out", str(out)]) == 0
    study = json.loads(capsys.readouterr().out)
    assert study["plateau"] and study["worst_error"] < 1e-9
    assert {p.name for p in out.iterdir()} >= {"3prs_convergence.json", "3prs_convergence.csv",
                                                  "3prs_convergence.txt", "3prs_convergence.png"}
