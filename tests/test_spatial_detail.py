"""The assumption study of a spatial machine (``detail:`` of a 6-UPS, 6-PUS or 6-RUS case):
joint bushings and offset spherical joints in the FE frame equal the leg-chain model with the
same parts, an offset UPS leg bends as Castigliano's theorem says, the case keys are refused by
key path, and a shipped case prints its variants."""
from __future__ import annotations

import copy
import json
import re
from dataclasses import replace

import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.spatial import SpaceBar, solve_spatial_legs
from analytic.spatial.kinematics import rotation_matrices
from analytic.spatial.leg_detail import detailed_stiffness
from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.case import FemOptions, parse_case
from compare.casefiles.errors import CaseError
from compare.casefiles.spatial_detail import SpatialDetail
from compare.models.spatial_fem import analyze_spatial_fem_batch
from conftest import CASES
from test_spatial_analytic import random_poses, random_pus_rus, random_ups
from test_spatial_case_file import DELETE, _set

DETAIL_CASE = CASES / "machines" / "6ups-gough_assumptions.yaml"


def relative_error(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def random_bushing(rng, k_trans: float, k_rot: float) -> np.ndarray:
    """A symmetric positive definite 6x6 with translation-rotation coupling (N/m, N/rad, N m/rad)."""
    scale = np.sqrt(np.array([k_trans] * 3 + [k_rot] * 3))
    Q, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    return scale[:, None] * (Q @ np.diag(rng.uniform(0.5, 2.0, 6)) @ Q.T) * scale[None, :]


def bending_bar(rng) -> SpaceBar:
    """A tapered bar that bends (Iy != Iz) and twists: laws given, no shear areas."""
    return SpaceBar(E=rng.uniform(70e9, 210e9), area=LinearLaw(rng.uniform(2e-4, 4e-4), 2e-4),
                    Iy=LinearLaw(rng.uniform(2e-8, 4e-8), 1.5e-8), Iz=LinearLaw(rng.uniform(4e-8, 8e-8), 3e-8),
                    J=LinearLaw(6e-8, 4e-8))


def machine_of_kind(rng, kind: str):
    """A random machine of leg type ``kind`` whose bars or rods bend, its branch and poses."""
    machine = random_ups(rng) if kind == "UPS" else random_pus_rus(rng, kind)
    legs = tuple(replace(leg, bar=bending_bar(rng),
                         crank=bending_bar(rng) if kind == "RUS" else leg.crank) for leg in machine.legs)
    machine = replace(machine, legs=legs).check()
    branch, z = {"UPS": ("", 0.5), "PUS": ("+-+-+-", 0.45), "RUS": ("-+-+-+", 0.35)}[kind]
    return machine, branch, random_poses(rng, 2, z)


@pytest.mark.parametrize("kind, switches", [("UPS", ("offsets", "joints")), ("PUS", ("offsets", "joints")),
                                             ("RUS", ("offsets", "joints")), ("RUS", ("joints",))])
def test_fe_with_bushings_and_offsets_equals_the_leg_chain_model_on_random_machines(kind, switches):
    """Random geometry, tapered bars and rods with Iy != Iz, coupled 6x6 bushings at every
    universal and spherical joint, the spherical (and, UPS and PUS, the universal) joints offset
    on tapered beam levers: the FE
    frame's K at P (batched for bushings alone, pose by pose with offsets) equals the
    virtual-joint leg-chain model's (analytic.spatial.leg_detail; Pashkevich, Chablat, Wenger
    2009) to 1e-9 at two poses -- two independent codes with the same parts."""
    rng = np.random.default_rng({"UPS": 1, "PUS": 22, "RUS": 3}[kind])   # poses of cond(K) < 1e4
    machine, branch, poses = machine_of_kind(rng, kind)
    detail = SpatialDetail(universal=random_bushing(rng, 3e8, 4e4), spherical=random_bushing(rng, 2e8, 2e4),
                           offset=rng.uniform(-0.03, 0.03, 3), lever=bending_bar(rng),
                           universal_offset=None if kind == "RUS" else rng.uniform(-0.03, 0.03, 3)).only(switches)
    config = solve_spatial_legs(machine, poses, branch)
    assert config.reachable.all()
    fem = analyze_spatial_fem_batch(machine, config, np.ones(6), FemOptions(elements_per_bar=2, elements_per_member=2),
                                    detail=detail)
    expected = detailed_stiffness(config, detail)
    assert relative_error(fem.stiffness, expected) <= 1e-9
    baseline = detailed_stiffness(config, detail.only(()))
    assert relative_error(expected, baseline) > 1e-3   # the relaxed parts change K: the test can fail


def test_an_offset_ups_leg_bends_by_castiglianos_closed_form():
    """Ideal joints, a spherical joint offset by e on a rigid lever: each leg is a two-force body
    along its line U -> S, so K = sum_i w_i w_i^T / c_i (Gosselin 1990, w_i = [s_i, (S_i - P) x
    s_i]), and by Castigliano's theorem the bar pinned at U with the force F along s at S carries
    F cos(theta) axially and the moment F sin(theta) x at x from U (theta the angle between the
    bar's axis u and s), so c_i = cos^2 (L/EA + 1/k) + sin^2 L^3 / (3 E I): the cantilever's
    P L^3 / 3 E I (Timoshenko and Gere, Mechanics of Materials, the tip-loaded cantilever) for the
    force's component across the bar.  Both the FE frame and the chain model give it."""
    rng = np.random.default_rng(7)
    E, A, I = 2.1e11, 3e-4, 2e-8
    machine = random_ups(rng)
    bar = SpaceBar(E=E, area=LinearLaw(A, A), Iy=LinearLaw(I, I), Iz=LinearLaw(I, I), J=LinearLaw(2 * I, 2 * I))
    machine = replace(machine, legs=tuple(replace(leg, bar=bar) for leg in machine.legs)).check()
    e = np.array([0.02, -0.01, 0.03])
    poses = random_poses(rng, 2)
    config = solve_spatial_legs(machine, poses)
    detail = SpatialDetail(offset=e)
    fem = analyze_spatial_fem_batch(machine, config, np.ones(6), FemOptions(), detail=detail)
    for n, pose in enumerate(poses):
        R = rotation_matrices(pose[None, 3:])[0]
        K = np.zeros((6, 6))
        for leg in machine.legs:
            a = R @ np.array(machine.platform[leg.platform_point])
            U, Apt = np.array(leg.base), pose[:3] + a
            S = Apt + R @ e
            L = np.linalg.norm(Apt - U)
            s = (S - U) / np.linalg.norm(S - U)
            cos = float(s @ (Apt - U)) / L
            c = cos**2 * (L / (E * A) + leg.drive.compliance) + (1 - cos**2) * L**3 / (3 * E * I)
            w = np.concatenate([s, np.cross(S - pose[:3], s)])
            K += np.outer(w, w) / c
        assert relative_error(fem.stiffness[n], K) <= 1e-9
        assert relative_error(detailed_stiffness(config, detail)[n], K) <= 1e-9


def gough() -> dict:
    return yaml12.load(DETAIL_CASE.read_text(encoding="utf-8")).data


NOT_SYMMETRIC = (np.diag([1e8] * 3 + [1e4] * 3) + np.triu(np.ones((6, 6)), 1) * 10.0).tolist()
NOT_DEFINITE = np.diag([1e8, 1e8, 1e8, 1e4, 1e4, -1e4]).tolist()
REFUSALS = [
    ("detail.cardan", {"k_trans": 1.0}, "detail.cardan", r"unknown key"),
    ("detail.joints.cross", {"k_trans": 1.0}, "detail.joints.cross", r"unknown key"),
    ("detail.joints.universal", {"k_trans": 1e8}, "detail.joints.universal", r"k_rot: missing"),
    ("detail.joints.universal", {"k_trans": -1e8, "k_rot": 1e4}, "detail.joints.universal.k_trans", r"> 0"),
    ("detail.joints.universal", {"stiffness": [[1.0] * 6] * 5}, "detail.joints.universal.stiffness",
     r"6 rows of 6 numbers"),
    ("detail.joints.universal", {"stiffness": [[1.0] * 6] * 5 + [[1.0] * 5]},
     "detail.joints.universal.stiffness[5]", r"a row of 6 numbers"),
    ("detail.joints.spherical", {"stiffness": NOT_SYMMETRIC}, "detail.joints.spherical.stiffness",
     r"must be symmetric: \[0\]\[1\] = 10"),
    ("detail.joints.spherical", {"stiffness": NOT_DEFINITE}, "detail.joints.spherical.stiffness",
     r"positive definite \(its smallest eigenvalue is -1e\+04\)"),
    ("detail.joints.spherical", {"stiffness": NOT_DEFINITE, "k_rot": 1.0}, "detail.joints.spherical.k_rot",
     r"either stiffness .* or k_trans and k_rot"),
    ("detail.joints", {}, "detail.joints", r"give universal and/or spherical"),
    ("detail.offsets.spherical", [0.0, 0.02], "detail.offsets.spherical", r"an offset \[x, y, z\] in m"),
    ("detail.offsets.spherical", [0.0, 0.0, 0.0], "detail.offsets.spherical", r"relaxes nothing"),
    ("detail.offsets.universal", [0.0, 0.0, 0.0], "detail.offsets.universal", r"relaxes nothing"),
    ("detail.offsets.spherical", DELETE, "detail.offsets", r"give spherical .* and/or universal"),
    ("detail.offsets.lever", "bent", "detail.offsets.lever", r"expected a mapping"),
    ("detail.offsets.lever", {"E": 2e11, "area": 1e-4, "length": 0.1}, "detail.offsets.lever.length",
     r"its length is the offset's"),
    ("detail.offsets.lever", {"E": 2e11}, "detail.offsets.lever", r"lever\.area: missing"),
    ("machine.legs.2.bar", DELETE, "detail.offsets", r"bends leg 3's bar, which has no section"),
    ("detail", {}, "detail", r"switches nothing on"),
    ("reference", {"source": "x"}, "reference", r"a case with detail prints the assumption report, which does not "
     r"read them"),
]


@pytest.mark.parametrize("change, value, key, pattern", REFUSALS, ids=[f"{r[0]}:{r[2]}" for r in REFUSALS])
def test_spatial_detail_refusals_name_their_key_path(change, value, key, pattern):
    with pytest.raises(CaseError) as info:
        parse_case(_set(gough(), change, value))
    assert info.value.path == key, str(info.value)
    assert re.search(pattern, str(info.value)), str(info.value)


def test_a_beam_lever_along_its_bar_is_refused_by_key_path():
    """An offset along the leg's axis at the pose leaves a beam lever's section axes undefined:
    refused naming detail.offsets.lever, never solved with arbitrary axes."""
    from compare.models.spatial_frame import build_spatial_frame
    from fem.errors import ModelError

    case = parse_case(gough())
    config = solve_spatial_legs(case.machine, case.study.poses)
    u = config.leg_vectors()[0, 0] / np.linalg.norm(config.leg_vectors()[0, 0])
    detail = replace(case.detail, offset=0.02 * config.rotation[0].T @ u)
    with pytest.raises(ModelError, match=r"^detail\.offsets\.lever: leg 1's spherical lever lies along its bar"):
        build_spatial_frame(case.machine, config, case.fem, 0, detail=detail)


def test_an_rus_legs_universal_joint_offset_is_refused_by_key_path():
    """An RUS leg's universal joint sits on its crank's end: its offset is not read, refused."""
    data = yaml12.load((CASES / "machines" / "6rus.yaml").read_text(encoding="utf-8")).data
    data["detail"] = {"offsets": {"universal": [0.01, 0.0, 0.0]}}
    with pytest.raises(CaseError, match=r"leg 1 is an RUS leg, whose universal joint sits on its crank's end") as info:
        parse_case(data)
    assert info.value.path == "detail.offsets.universal"


def test_a_bad_detail_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    import yaml

    case = tmp_path / "bad.yaml"
    case.write_text(yaml.safe_dump(_set(gough(), "detail.joints.spherical", {"stiffness": NOT_SYMMETRIC})))
    assert main([str(case), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "detail.joints.spherical.stiffness" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_the_shipped_detail_case_writes_its_report_tornado_and_detailed_frame(tmp_path):
    """--out: the report (.txt, .json, .csv), the tornado of six components and the detailed frame
    as VTK (slow: the figure)."""
    assert main([str(DETAIL_CASE), "--quiet", "--out", str(tmp_path)]) == 0
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == [f"6ups-gough_assumptions{end}" for end in (".csv", ".json", ".txt", "_detailed.vtu", "_tornado.png")]


def test_the_shipped_detail_case_prints_its_variants_and_passes_its_check(capsys):
    """cases/machines/6ups-gough_assumptions.yaml: the four variants, six components each, both
    models within 1e-9 (--check)."""
    assert main([str(DETAIL_CASE), "--check", "1e-9"]) == 0
    text = capsys.readouterr().out
    for row in ("as described", "offsets", "joints", "+ joints"):
        assert re.search(rf"^  {re.escape(row)} ", text, re.M), row
    assert all(f"{q} (" in text for q in ("dx", "dy", "dz", "rx", "ry", "rz"))
    assert "pose by pose" in text and "batched" in text


def test_a_spatial_trajectory_reports_the_largest_deflections_of_both_models(capsys, tmp_path):
    """A three-point line (JSON): each variant's largest |component| along it, six of them, the
    analytic side named per variant and within 1e-9 of the FE; its CSV has an FE and an analytic
    row per variant."""
    import yaml

    from compare.studies.spatial_assumptions import render_csv, render_markdown

    data = _set(gough(), "pose", DELETE)
    data["trajectory"] = {"line": {"points": 3, "start": [0.0, 0.0, 0.58], "end": [0.02, -0.01, 0.62]},
                          "rz_deg": 4.0}
    data["fem"] = {"elements_per_bar": 1, "elements_per_member": 1}   # exact elements: the same numbers
    case = tmp_path / "line.yaml"
    case.write_text(yaml.safe_dump(data))
    assert main([str(case), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["measure"].startswith("largest |deflection| over the trajectory")
    assert [v["label"] for v in report["variants"]] == ["as described", "offsets", "joints", "offsets + joints"]
    assert all(list(v["fem"]) == ["dx", "dy", "dz", "rx", "ry", "rz"] and v["fem_vs_analytic"] <= 1e-9
               for v in report["variants"])
    assert [v["analytic_model"].split(" (")[0] for v in report["variants"]] == [
        "two-force legs", "leg chains with the detail", "leg chains with the detail", "leg chains with the detail"]
    markdown = render_markdown(report)
    assert "| variant | dx (m) | dy (m) | dz (m) | rx (deg) | ry (deg) | rz (deg) |" in markdown
    rows = render_csv(report).splitlines()
    assert rows[0].startswith("variant,kind,relaxed,model,dx_m,dy_m,dz_m,rx_rad,ry_rad,rz_rad,dx_change_percent")
    assert len(rows) == 1 + 4 * 2
    fem, analytic = (np.array(row.split(",")[4:10], dtype=float) for row in rows[-2:])
    assert np.all(fem > 0) and np.abs(fem - analytic).max() <= 1e-9 * np.abs(fem).max()
