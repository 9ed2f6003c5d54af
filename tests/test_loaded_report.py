"""``--loaded`` in the pose report (issue 25): the JSON key ``loaded`` with both models' loaded
K and C, their difference and the relative change from the linear K, and the verdict at 1 %."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from compare.__main__ import main

CASES = Path(__file__).resolve().parents[1] / "cases"


def _report(capsys, path, *flags) -> tuple[int, str]:
    code = main([str(path), *flags])
    return code, capsys.readouterr().out


@pytest.mark.parametrize("name", ["machines/3rpr.yaml", "machines/6ups-cubic.yaml", "case1.yaml"])
def test_loaded_report_gives_both_models_loaded_stiffness_beside_the_linear_one(capsys, name):
    """The loaded K of each model against its own linear K (the change, its unit-free measure
    the generalized eigenvalue of (K_L - K_0, K_0)), C = K^-1, and FE - analytic: the FE's
    second-order tangent against the analytic first-order one agree to far below the change."""
    code, out = _report(capsys, CASES / name, "--loaded", "--format", "json")
    assert code == 0
    report = json.loads(out)
    loaded = report["loaded"]
    for model in ("analytic", "fem"):
        m = loaded["models"][model]
        K, K0 = np.array(m["stiffness"]), np.array(report["models"][model]["stiffness"])
        assert np.allclose(np.array(m["stiffness_change"]), K - K0, rtol=0, atol=1e-9 * np.abs(K0).max())
        assert np.allclose(np.array(m["compliance"]) @ K, np.eye(len(K)), atol=1e-8)
        lam = np.linalg.eigvals(np.linalg.solve(K0, K - K0))
        assert m["relative_change"] == pytest.approx(np.max(np.abs(lam)), rel=1e-6)
        assert 0 < m["relative_change"] < 0.01
    assert loaded["difference"]["max_relative"] < 1e-2 * loaded["models"]["analytic"]["relative_change"]
    assert loaded["verdict"].startswith("the linear answer holds at this load")
    b = loaded["buckling"]  # each compressed bar's factor, the leg that goes first, the FE frame's
    if b["analytic"]["first_leg"] is not None:
        factors = [f for f in b["analytic"]["factors"] if f is not None]
        assert b["analytic"]["factor"] == min(factors) > 1


def test_loaded_report_says_the_linear_answer_is_off_above_one_percent(capsys, tmp_path):
    """The 3-RPR under 60 times its wrench: the loaded stiffness changes by 60 x 0.044 % > 1 %
    (the change is linear in the load to first order), and the report says so."""
    doc = yaml.safe_load((CASES / "machines/3rpr.yaml").read_text())
    doc["wrench"] = {k: 60 * v for k, v in doc["wrench"].items()}
    path = tmp_path / "heavy.yaml"
    path.write_text(yaml.safe_dump(doc))
    code, out = _report(capsys, path, "--loaded", "--format", "json")
    assert code == 0
    report = json.loads(out)
    loaded = report["loaded"]
    assert loaded["models"]["analytic"]["relative_change"] > 0.01
    assert loaded["verdict"].startswith("the linear answer is off at this load")
    from compare.studies.report import render_text

    assert "the linear answer is off at this load" in render_text(report).replace("\n  ", " ")


def test_without_loaded_the_report_has_no_loaded_key(capsys):
    code, out = _report(capsys, CASES / "machines/3rpr.yaml", "--format", "json")
    assert code == 0 and "loaded" not in json.loads(out)


def test_loaded_refuses_the_assumption_study(capsys):
    code = main([str(CASES / "assumptions.yaml"), "--loaded"])
    assert code == 2
    assert "--loaded: applies to a pose report, a trajectory or a map" in capsys.readouterr().err
