"""The stiffness indices of the lower-mobility pose report (compare/studies/lower_indices.py):
principal compliances, their directions and the worst cases, against hand values on a block-
diagonal C, and in the report of a shipped machine (text, JSON, CSV, Markdown)."""
import csv
import io
import math
from pathlib import Path

import numpy as np
import pytest

from compare.casefiles.case import load_case
from compare.studies import lower_report
from compare.studies.lower_indices import pose_indices, spec_of

ROOT = Path(__file__).resolve().parents[1]

C_TT = 1e-6 * np.array([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 0.5]])
"""Eigenvalues 3e-6 along (1, 1, 0)/sqrt 2, 1e-6 along (1, -1, 0)/sqrt 2, 0.5e-6 along z (by hand)."""
C_RR = 1e-5 * np.diag([4.0, 1.0, 2.0])


def block_diagonal(C_rr=C_RR):
    C = np.zeros((6, 6))
    C[:3, :3], C[3:, 3:] = C_TT, C_rr
    return C


def test_spec_is_the_force_and_moment_magnitudes_of_the_wrench():
    """|(3, 4, 0)| = 5 N and |(0, 0, 12)| = 12 N m, by hand."""
    assert spec_of([3.0, 4.0, 0.0, 0.0, 0.0, 12.0]) == (5.0, 12.0)


def test_block_diagonal_principal_compliances_and_directions_are_the_hand_eigenpairs():
    """Hand eigen-decomposition of C_tt = 1e-6 [[2, 1, 0], [1, 2, 0], [0, 0, 0.5]] and of the
    diagonal C_rr = 1e-5 diag(4, 1, 2): largest first, directions with their largest component
    positive."""
    out = pose_indices(block_diagonal(), [3.0, 4.0, 0.0, 0.0, 0.0, 12.0])
    t, r = out["principal_compliances"]["translational"], out["principal_compliances"]["rotational"]
    s = 1 / math.sqrt(2)
    assert t["values"] == pytest.approx([3e-6, 1e-6, 0.5e-6], rel=1e-12)
    assert np.allclose(t["directions"], [[s, s, 0], [s, -s, 0], [0, 0, 1]], atol=1e-12)
    assert r["values"] == pytest.approx([4e-5, 2e-5, 1e-5], rel=1e-12)
    assert np.allclose(r["directions"], [[1, 0, 0], [0, 0, 1], [0, 1, 0]], atol=1e-12)
    assert (t["unit"], r["unit"]) == ("m/N", "rad/(N m)")
    assert np.array_equal(out["C_translational"], C_TT) and np.array_equal(out["C_rotational"], C_RR)


def test_block_diagonal_worst_cases_are_force_times_largest_translational_and_moment_times_rotational():
    """With C_tr = 0 the deflection is C_tt f alone: max |dP| = F lambda_max(C_tt) = 5 * 3e-6 m
    along (1, 1, 0)/sqrt 2, max |rot| = M lambda_max(C_rr) = 12 * 4e-5 rad about x (by hand)."""
    out = pose_indices(block_diagonal(), [3.0, 4.0, 0.0, 0.0, 0.0, 12.0])
    assert out["spec"]["force"] == 5.0 and out["spec"]["moment"] == 12.0
    assert "certified maximum" in out["spec"]["worst_case_method"]
    assert out["worst_deflection"] == pytest.approx(15e-6, rel=1e-8)
    assert np.allclose(np.abs(out["worst_deflection_direction"]), [1 / math.sqrt(2)] * 2 + [0], atol=1e-6)
    assert out["worst_rotation"] == pytest.approx(48e-5, rel=1e-8)
    assert np.allclose(np.abs(out["worst_rotation_direction"]), [1, 0, 0], atol=1e-6)


def test_no_moment_in_the_spec_gives_the_closed_form_and_no_rotation_of_a_block_diagonal_c():
    """M = 0: max |rot| = F sigma_max(C_rt) = 0 for C_rt = 0; max |dP| = F sigma_max(C_tt) = 5 * 3e-6."""
    out = pose_indices(block_diagonal(), [3.0, 0.0, 4.0, 0.0, 0.0, 0.0])
    assert out["spec"]["worst_case_method"].startswith("closed form")
    assert out["worst_deflection"] == pytest.approx(15e-6, rel=1e-12)
    assert out["worst_rotation"] == 0.0


def test_rigid_rotations_give_zero_rotational_compliance_and_worst_rotation_never_missing():
    """A machine that carries every moment rigidly (C_rr = 0, K undefined): C is still defined,
    its rotational principal compliances are 0 and the worst rotation is 0 rad."""
    out = pose_indices(block_diagonal(np.zeros((3, 3))), [3.0, 4.0, 0.0, 0.0, 0.0, 12.0])
    assert out["principal_compliances"]["rotational"]["values"] == [0.0, 0.0, 0.0]
    assert out["worst_rotation"] == 0.0
    assert out["worst_deflection"] == pytest.approx(15e-6, rel=1e-8)


def test_a_compliance_of_the_wrong_shape_is_refused():
    with pytest.raises(ValueError, match=r"\(6, 6\)"):
        pose_indices(np.eye(3), np.zeros(6))


@pytest.fixture(scope="module")
def delta_report():
    case = load_case(ROOT / "cases" / "machines" / "delta.yaml")
    return lower_report.build_lower_report(lower_report.run_lower(case))


def test_the_report_holds_the_indices_of_both_models_bounding_the_case_own_deflection(delta_report):
    """The case's own wrench lies in its spec, so its deflection |dP| and rotation are at most the
    worst cases; C_tt's eigenpairs rebuild C_tt (V diag(w) V^T); FE = analytic (both models)."""
    models = delta_report["models"]
    assert set(models) == {"analytic", "fem"}
    for m in models.values():
        ix, d = m["indices"], np.array(m["displacement"])
        assert np.linalg.norm(d[:3]) <= ix["worst_deflection"] * (1 + 1e-9)
        assert np.linalg.norm(d[3:]) <= ix["worst_rotation"] * (1 + 1e-9)
        t = ix["principal_compliances"]["translational"]
        V = np.array(t["directions"]).T
        assert V @ np.diag(t["values"]) @ V.T == pytest.approx(np.array(m["compliance"])[:3, :3], rel=1e-9, abs=1e-18)
    a, f = models["analytic"]["indices"], models["fem"]["indices"]
    assert f["worst_deflection"] == pytest.approx(a["worst_deflection"], rel=1e-7)


def test_the_indices_appear_in_text_markdown_and_csv(delta_report):
    text = lower_report.render_text(delta_report)
    assert "Stiffness indices, analytic" in text and "worst rotation (deg)" in text
    assert "| worst deflection (m) |" in lower_report.render_markdown(delta_report)
    rows = {(r["model"], r["quantity"]): r for r in csv.DictReader(io.StringIO(lower_report.render_csv(delta_report)))}
    worst = rows[("fem", "worst_deflection")]
    assert worst["unit"] == "m"
    assert float(worst["value"]) == delta_report["models"]["fem"]["indices"]["worst_deflection"]
    assert rows[("analytic", "compliance_rotational_1")]["unit"] == "rad/(N m)"


def test_orthoglide_at_its_isotropic_pose_has_the_hand_block_diagonal_indices(tmp_path):
    """The Orthoglide at P = 0: every parallelogram's bars lie along its rail (u_j = e_j), so its
    leg carries the force along e_j through P with compliance 1 / k + 1 / (2 k_b) (drive k =
    (2 pi / lead)^2 k_tor, two bars of k_b = E A / L) and the couple about the normal of its
    parallelogram with 2 / (k_b D^2), D = 0.08 m the bars' distance (Pashkevich, Chablat, Wenger,
    Mech. Mach. Theory 44 (2009) 966-982): C = diag(c_t I, c_r I), block diagonal and isotropic,
    so max |dP| = F c_t and max |rot| = M c_r, both models (hand calculation)."""
    text = (ROOT / "cases" / "machines" / "orthoglide.yaml").read_text()
    path = tmp_path / "iso.yaml"
    path.write_text(text.replace('pose: {x: 0.03, y: -0.02, z: 0.01, branch: "---"}', 'pose: {x: 0, y: 0, z: 0, branch: "---"}'))
    case = load_case(path)
    report = lower_report.build_lower_report(lower_report.run_lower(case))
    E, L, d, t = 70e9, 0.31, 0.025, 0.002
    kb = E * math.pi * (d**2 - (d - 2 * t) ** 2) / 4 / L
    c_t, c_r = 1 / ((2 * math.pi / 0.02) ** 2 * 2.0e3) + 1 / (2 * kb), 2 / (kb * 0.08**2)
    F, M = math.hypot(300.0, 200.0, 400.0), math.hypot(10.0, 8.0, 5.0)
    for model in ("analytic", "fem"):
        ix = report["models"][model]["indices"]
        assert ix["spec"]["force"] == pytest.approx(F, rel=1e-15) and ix["spec"]["moment"] == pytest.approx(M, rel=1e-15)
        np.testing.assert_allclose(ix["C_translational"], c_t * np.eye(3), rtol=0, atol=1e-9 * c_t)
        np.testing.assert_allclose(ix["C_rotational"], c_r * np.eye(3), rtol=0, atol=1e-9 * c_r)
        assert ix["principal_compliances"]["translational"]["values"] == pytest.approx([c_t] * 3, rel=1e-9)
        assert ix["principal_compliances"]["rotational"]["values"] == pytest.approx([c_r] * 3, rel=1e-9)
        assert ix["worst_deflection"] == pytest.approx(F * c_t, rel=1e-8)
        assert ix["worst_rotation"] == pytest.approx(M * c_r, rel=1e-8)
