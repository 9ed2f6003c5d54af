"""Reference values, ``spec:`` and ``indices:`` beside the pose report of a machine of lower
mobility (issue 24), against closed forms, never the code: the Orthoglide at its isotropic pose
P = 0, where every parallelogram's bars lie along its rail, has C = diag(c_t I, c_r I) with
c_t = 1 / k + 1 / (2 k_b) (the drive k = (2 pi / lead)^2 k_tor in series with two bars of
k_b = E A / L) and c_r = 2 / (k_b D^2) (the couple about the parallelogram's normal, D = 0.08 m
between the bars; Pashkevich, Chablat, Wenger, Mech. Mach. Theory 44 (2009) 966-982); with rigid
parallelograms c_t = 1 / k and the rotations are rigid."""
from __future__ import annotations

import csv
import io
import math

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from compare.studies import lower_report
from conftest import CASES

E, L, D_OUT, T_WALL, DISTANCE = 70e9, 0.31, 0.025, 0.002, 0.08
K_B = E * math.pi * (D_OUT**2 - (D_OUT - 2 * T_WALL) ** 2) / 4 / L
K_DRIVE = (2 * math.pi / 0.02) ** 2 * 2.0e3
C_T, C_R = 1 / K_DRIVE + 1 / (2 * K_B), 2 / (K_B * DISTANCE**2)
WRENCH = np.array([300.0, -200.0, -400.0, 10.0, -8.0, 5.0])


def isotropic(rigid: bool = False) -> dict:
    """cases/machines/orthoglide.yaml at P = 0 (rigid: parallelograms without a section)."""
    data = yaml12.load((CASES / "machines" / "orthoglide.yaml").read_text()).data
    data["pose"] = {"x": 0.0, "y": 0.0, "z": 0.0, "branch": "---"}
    if rigid:
        for leg in data["machine"]["legs"]:
            leg["parallelogram"] = {k: leg["parallelogram"][k] for k in ("length", "cross_bar")}
    data.pop("masses")
    return data


def closed_form(rigid: bool = False) -> dict:
    """The column {dx .. rz} = C w of the closed form (rotations in deg, as a user writes them)."""
    c_t, c_r = (1 / K_DRIVE, 0.0) if rigid else (C_T, C_R)
    d = np.concatenate([c_t * WRENCH[:3], c_r * WRENCH[3:]])
    return {"dx": d[0], "dy": d[1], "dz": d[2], "rx_deg": math.degrees(d[3]), "ry_deg": math.degrees(d[4]),
            "rz_deg": math.degrees(d[5])}


def report_of(data: dict) -> dict:
    return lower_report.build_lower_report(lower_report.run_lower(parse_case(data)))


F_SPEC, M_SPEC, L_C = 1000.0, 20.0, 0.1


def specified(factor: float) -> dict:
    """The spec {F, M, max_deflection = factor F c_t, max_rotation_deg = factor M c_r}."""
    return {"force": F_SPEC, "moment": M_SPEC, "max_deflection": factor * F_SPEC * C_T,
            "max_rotation_deg": math.degrees(factor * M_SPEC * C_R)}


@pytest.fixture(scope="module")
def iso() -> dict:
    """The isotropic Orthoglide's report with the closed-form reference column, a spec just
    above its worst cases and indices.length_scale L_c (one FE run for the tests below)."""
    data = isotropic()
    data["reference"] = {"source": "Orthoglide closed form", "closed_form": closed_form()}
    data["spec"], data["indices"] = specified(1.001), {"length_scale": L_C}
    return report_of(data)


def test_both_models_meet_the_isotropic_closed_form_column_in_every_format(iso):
    """The reference column of the closed form (module docstring), rotations given in deg and
    stored in rad: both models within 1e-9 of it in all six components (the summary says so, the
    table differences it, the CSV carries it, SI)."""
    ref = iso["reference"]["closed_form"]
    assert ref["rx"] == pytest.approx(C_R * 10.0, rel=1e-15)
    for model in ("analytic", "fem"):
        d = np.array(iso["models"][model]["displacement"])
        expected = np.array([ref[q] for q in ("dx", "dy", "dz", "rx", "ry", "rz")])
        np.testing.assert_allclose(d, expected, rtol=1e-9, atol=0)
    assert iso["reference_mismatch"] == ""
    summary = " ".join(iso["summary"])
    assert "the reference's closed_form column (Orthoglide closed form)" in summary
    text = lower_report.render_text(iso)
    assert "Against the reference (Orthoglide closed form)" in text and "analytic - closed_form" in text
    rows = list(csv.reader(io.StringIO(lower_report.render_csv(iso))))
    row = next(r for r in rows if r[1] == "reference_closed_form" and r[2] == "rz")
    assert float(row[3]) == pytest.approx(C_R * 5.0, rel=1e-15) and row[4] == "rad"


def test_a_reference_of_another_pose_or_wrench_is_shown_not_compared(iso):
    """A reference pose in the machine's own keys (x, y, z) other than the case's, or a reference
    wrench other than its wrench: shown, not compared (the spatial report's words)."""
    from compare.casefiles.case import reference_mismatch
    from compare.studies import lower_reference

    data = isotropic()
    data["reference"] = {"pose": {"x": 0.01, "y": 0.0, "z": 0.0}, "a": {"dx": 1e-6}}
    mismatch = reference_mismatch(parse_case(data))
    assert mismatch == "pose x = 0.01 m, y = 0 m, z = 0 m"
    other = {**iso, "reference_mismatch": mismatch}
    assert any("shown, not compared" in line for line in lower_reference.summary_lines(other))
    assert "not compared" in lower_report.render_text(other)
    data["reference"] = {"pose": {"x": 0.0, "y": 0.0, "z": 0.0}, "a": {"dx": 1e-6}}
    assert reference_mismatch(parse_case(data)) == ""
    data["reference"]["wrench"] = {"fx": 1.0}
    assert reference_mismatch(parse_case(data)).startswith("wrench fx = 1 N")


@pytest.mark.parametrize("reference, text", [
    ({"pose": {"x": 0, "y": 0, "z": 0, "rx_deg": 1.0}, "a": {"dx": 1e-6}},
     "reference.pose.rx_deg: a Delta sets x, y, z; rx is held at 0"),
    ({"a": {"dphi_deg": 1.0}}, "reference.a.dphi_deg"),
])
def test_a_reference_the_machine_cannot_have_is_refused_by_key_path(reference, text):
    data = isotropic()
    data["reference"] = reference
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert text in str(info.value)


def test_spec_sets_the_worst_cases_and_within_spec_against_the_closed_form(iso):
    """spec {force F, moment M, max_deflection, max_rotation_deg} with C = diag(c_t I, c_r I):
    worst deflection F c_t, worst rotation M c_r (the isotropic blocks), k_trans_min = k_trans_max
    = 1 / c_t, k_rot = 1 / c_r, kh_min = min(1 / c_t, 1 / (c_r L_c^2)) with indices.length_scale
    L_c; within the spec just above the worst cases, not just below; the report's spec is the
    spatial one's."""
    from compare.studies.lower_spec import within_spec

    assert iso["spec"]["force"] == F_SPEC and iso["spec"]["length_scale"] == L_C
    ix = iso["indices"]
    assert ix["within_spec"] == {"analytic": True, "fem": True, "unit": "-"}
    for model in ("analytic", "fem"):
        assert ix["worst_deflection"][model] == pytest.approx(F_SPEC * C_T, rel=1e-8)
        assert ix["worst_rotation"][model] == pytest.approx(M_SPEC * C_R, rel=1e-8)
        assert ix["k_trans_min"][model] == pytest.approx(1 / C_T, rel=1e-9)
        assert ix["k_trans_max"][model] == pytest.approx(1 / C_T, rel=1e-9)
        assert ix["k_rot_min"][model] == pytest.approx(1 / C_R, rel=1e-9)
        assert ix["kh_min"][model] == pytest.approx(min(1 / C_T, 1 / (C_R * L_C**2)), rel=1e-9)
        assert iso["models"][model]["indices"]["spec"]["force"] == F_SPEC
    assert ix["rigid"] is None and ix["undefined"] is None
    data = isotropic()
    data["spec"] = specified(0.999)
    below = parse_case(data)
    for model in ("analytic", "fem"):
        assert not within_spec(below, np.array([iso["models"][model]["compliance"]]))[0]
    rows = {(row[1], row[2]): row for row in csv.reader(io.StringIO(lower_report.render_csv(iso)))}
    assert rows[("fem", "within_spec")][3] == "1" and rows[("analytic", "kh_min")][4] == "N/m"


def test_rigid_parallelograms_keep_the_compliance_indices_and_name_the_rest():
    """Rigid parallelograms: C = diag(I / k, 0) (the drives alone, rotations rigid): k_trans_min =
    k_trans_max = k and the worst deflection F / k in both models; the rotational stiffnesses are
    infinite (null, named rigid), the indices of K and the coupled compliance not defined (null,
    named), never a number; the closed-form reference column is met to 1e-9."""
    data = isotropic(rigid=True)
    data["reference"] = {"closed_form": closed_form(rigid=True)}
    r = report_of(data)
    ix = r["indices"]
    F = float(np.linalg.norm(WRENCH[:3]))
    for model in ("analytic", "fem"):
        assert ix["k_trans_min"][model] == pytest.approx(K_DRIVE, rel=1e-9)
        assert ix["k_trans_max"][model] == pytest.approx(K_DRIVE, rel=1e-9)
        assert ix["worst_deflection"][model] == pytest.approx(F / K_DRIVE, rel=1e-8)
        for name in ("k_rot_min", "k_rot_max", "kh_min", "k_trans_held_min", "coupled_compliance"):
            assert ix[name][model] is None
        np.testing.assert_allclose(r["models"][model]["displacement"][:3], WRENCH[:3] / K_DRIVE, rtol=1e-9)
    assert ix["rigid"]["indices"] == ["k_rot_max", "k_rot_min"]
    assert {"kh_min", "kh_condition", "k_rot_held_min", "coupled_compliance"} <= set(ix["undefined"]["indices"])
    assert "rigid" in lower_report.render_text(r)


@pytest.mark.parametrize("change, text", [
    (lambda d: d.update(spec={"max_condition": 10.0}), "spec.max_condition: not a margin of a machine of lower"),
    (lambda d: d.update(spec={"min_serial_margin_deg": 5.0}), "spec.min_serial_margin_deg: not a margin"),
    (lambda d: d.update(spec={"force": -1.0}), "spec.force"),
    (lambda d: d.update(indices={"length_scale": 1e9}), "indices.length_scale"),
])
def test_a_spec_or_scale_the_machine_cannot_take_is_refused_by_key_path(change, text):
    data = isotropic()
    change(data)
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert text in str(info.value)
