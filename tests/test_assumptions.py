"""The detailed FE model and the assumption report: each relaxed part against hand calculations,
its limits (switched off, or made very stiff), and mesh convergence."""
from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from analytic import RobotParameters, analyze, inverse_kinematics
from analytic.structure import DEFAULT_JOINT_STIFFNESS, DEFAULT_SECTIONS, SWITCHES, Detail
from compare.studies.assumptions import run_assumptions, variants
from compare.casefiles.case import FemOptions, load_case
from compare.studies.convergence import run_convergence
from compare.models.paper_fem import analyze_fem, analyze_fem_batch
from conftest import CASES, random_reachable_poses
from inprocess import run_main

P1 = RobotParameters()
POSE = (0.15, 0.30, np.radians(20.0))
W = np.array([500.0, 500.0, 0.0])
FULL = Detail(**DEFAULT_SECTIONS, joints=DEFAULT_JOINT_STIFFNESS)
OPT = FemOptions(4)


def fem(detail, pose=POSE, wrench=W, params=P1):
    config = inverse_kinematics(params, pose)
    return analyze_fem(params, config, wrench, OPT, detail=detail).displacement[0]


def test_every_switch_off_is_the_paper_equivalent_model_exactly():
    np.testing.assert_array_equal(fem(Detail()), fem(None))
    np.testing.assert_array_equal(fem(FULL.only(())), fem(None))


@pytest.mark.parametrize("name", ["platform", "offsets", "guide_rods", "columns"])
def test_a_very_stiff_part_tends_to_the_rigid_result(name):
    """E x 1e6: the relaxed part adds ~1e-6 of its own compliance; the rigid model is the limit."""
    stiff = replace(DEFAULT_SECTIONS[name], E=DEFAULT_SECTIONS[name].E * 1e6)
    d = fem(Detail(**{name: stiff}))
    np.testing.assert_allclose(d, fem(None), rtol=1e-5)
    assert not np.allclose(fem(Detail(**{name: DEFAULT_SECTIONS[name]})), fem(None), rtol=1e-3)


def test_joint_stiffness_between_pin_and_clamp():
    """k -> 0 gives the ideal pins; k -> infinity gives clamped joints."""
    np.testing.assert_allclose(fem(Detail(joints=1e-6)), fem(None), rtol=1e-9)
    np.testing.assert_allclose(fem(Detail(joints=1e15)), fem(Detail(joints="clamped")), rtol=1e-6)


def symmetric_vertical_load(detail):
    """y = 0, phi = 0, f_z = 1000 N: F_A = F_B = -f_z / (2 sin(theta)) (by symmetry), F_Cy = 0."""
    pose = (0.0, 0.3, 0.0)
    conf = inverse_kinematics(P1, pose)
    q1 = conf.q[0, 0]
    sin_t = (q1 - 0.3) / P1.b1
    e = np.array([-(P1.a - P1.d1 - P1.h1), 0.3 - q1]) / P1.b1  # (A - R1) / b1
    base = fem(None, pose, np.array([0.0, 1000.0, 0.0]))
    return pose, q1, sin_t, e, base, fem(detail, pose, np.array([0.0, 1000.0, 0.0]))


def test_columns_hand_calculation():
    """Each column is a cantilever of height h = q1 clamped at z = 0, loaded at the nut by the bar
    force F e and the moment M = -d1 F e_z of the offset: U = F^2 s / 2 with
    s = h^3 e_y^2 / 3EI - h^2 e_y m / EI + h m^2 / EI + h e_z^2 / EA (m = -d1 e_z).  Castigliano:
    the two columns add dz = s f_z / (2 sin^2 theta)."""
    col = DEFAULT_SECTIONS["columns"]
    pose, h, sin_t, e, base, d = symmetric_vertical_load(Detail(columns=col))
    EI, EA, m = col.E * col.I, col.E * col.A, -P1.d1 * e[1]
    s = h**3 * e[0] ** 2 / (3 * EI) - h**2 * e[0] * m / EI + h * m**2 / EI + h * e[1] ** 2 / EA
    assert d[1] - base[1] == pytest.approx(s * 1000.0 / (2 * sin_t**2), rel=1e-9)
    assert d[0] == pytest.approx(0.0, abs=1e-15)


def test_offsets_hand_calculation():
    """Each nut block is a horizontal cantilever of length d loaded at R by F e:
    s = d e_y^2 / EA + d^3 e_z^2 / 3EI; both add dz = s f_z / (2 sin^2 theta)."""
    off = DEFAULT_SECTIONS["offsets"]
    pose, h, sin_t, e, base, d = symmetric_vertical_load(Detail(offsets=off))
    s = P1.d1 * e[0] ** 2 / (off.E * off.A) + P1.d1**3 * e[1] ** 2 / (3 * off.E * off.I)
    assert d[1] - base[1] == pytest.approx(s * 1000.0 / (2 * sin_t**2), rel=1e-9)


def test_guide_rod_hand_calculation():
    """y = 0, phi = 0, f_y only: statics give F_Cy = -f_y / (1 + h3 u_y / (h1 u_z)) (u: the unit
    vector from A to R1); the rod, held by both blocks, has k = E A (1/a + 1/a) along its axis,
    so it adds dy = (dF_Cy/df_y)^2 f_y / k."""
    rod = DEFAULT_SECTIONS["guide_rods"]
    pose = (0.0, 0.3, 0.0)
    conf = inverse_kinematics(P1, pose)
    u = (conf.points["R1"][0] - conf.points["A"][0]) / P1.b1
    dF = -1.0 / (1.0 + P1.h3 * u[0] / (P1.h1 * u[1]))
    k = rod.E * rod.A * 2.0 / P1.a
    fy = np.array([1000.0, 0.0, 0.0])
    extra = fem(Detail(guide_rods=rod), pose, fy)[0] - fem(None, pose, fy)[0]
    assert extra == pytest.approx(dF**2 * 1000.0 / k, rel=1e-9)


@pytest.mark.parametrize("names", [("offsets",), ("columns",), ("guide_rods",), ("offsets", "columns"),
                                   ("offsets", "guide_rods")])
def test_closed_form_terms_agree_with_the_fe_model(names):
    poses = random_reachable_poses(P1, 8, seed=9)
    detail = FULL.only(names)
    ana = analyze(P1, poses, W, detail=detail)
    batch = analyze_fem_batch(P1, ana.config, W, OPT, detail=detail)
    rel = np.abs(batch.displacement - ana.displacement) / np.abs(ana.displacement).max(axis=1, keepdims=True)
    assert rel.max() < 1e-9
    for k, name in enumerate(ana.components):
        np.testing.assert_allclose(batch.energies[:, batch.components.index(name)], ana.energies[:, k], rtol=1e-8)


def test_no_closed_form_is_refused_for_the_platform():
    with pytest.raises(ValueError, match="no closed form"):
        analyze(P1, POSE, W, detail=Detail(platform=DEFAULT_SECTIONS["platform"]))


def test_detailed_batch_equals_single_path_over_a_trajectory():
    """Columns and guide rods together: the mesh of a column depends on which load is higher;
    the batched path groups the poses by that and must still equal the single path."""
    case = load_case(CASES / "assumptions_example2.yaml")
    config = inverse_kinematics(case.params, case.study.poses[::6])
    a = analyze_fem(case.params, config, case.wrench, OPT, detail=FULL)
    b = analyze_fem_batch(case.params, config, case.wrench, OPT, detail=FULL)
    np.testing.assert_allclose(b.displacement, a.displacement, rtol=1e-9, atol=1e-9 * np.abs(a.displacement).max())
    np.testing.assert_allclose(b.energies, a.energies, rtol=1e-8, atol=1e-12)


def test_variants_one_at_a_time_then_cumulative():
    v = variants(FULL)
    assert [x.kind for x in v] == ["baseline"] + ["one at a time"] * 5 + ["cumulative"] * 4
    assert v[-1].detail.relaxed == SWITCHES


def test_assumption_report_of_example1():
    report = run_assumptions(load_case(CASES / "assumptions.yaml"))
    baseline = report["variants"][0]
    assert baseline["fem"]["dy"] == pytest.approx(4.799392e-7, rel=1e-6)  # paper.md hand calculation
    assert all(v["fem_vs_analytic"] < 1e-9 for v in report["variants"] if v["fem_vs_analytic"] is not None)
    near = report["nearest_to_paper_fea"]
    assert near["combinations_tried"] == 32
    assert near["max_abs_percent"] == pytest.approx(max(abs(x) for x in near["difference_percent"].values()))


def test_assumption_cli_json_and_files(tmp_path):
    proc = run_main("cases/assumptions.yaml", "--format", "json", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    assert report["order"] == list(SWITCHES)
    assert {p.name for p in tmp_path.iterdir()} >= {"assumptions.json", "assumptions.csv", "assumptions_tornado.png",
                                                 "assumptions_detailed.vtu"}


def test_stepped_taper_converges_at_order_two_in_the_detailed_model():
    study = run_convergence(load_case(CASES / "assumptions.yaml"), meshes=(1, 2, 4, 8, 16, 32))
    orders = {(s["model"], s["taper"]): s["observed_order"] for s in study["series"]}
    for (model, taper), order in orders.items():
        if taper == "stepped":
            assert order == pytest.approx(2.0, abs=0.05)
        else:
            assert order is None  # the exact element: mesh-independent to rounding
