"""The global stiffness indices and the largest regular workspace of a spatial trajectory or map
(issue 23, "Indices"): the summaries' ``spec``, ``indices`` and ``regular_workspace``, their
text, the index figures and the files ``--out`` writes for a slice, a helix and a 3D grid."""
from __future__ import annotations

import copy
import csv
import io
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from analytic.spatial import analyze_spatial_machine
from analytic.spatial.indices import LOCAL, local_indices
from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.case import load_case, parse_case
from compare.models.spatial_fem import analyze_spatial_fem
from compare.studies import trajectory, workspace
from compare.studies.regular_workspace3d import largest_regions3
from compare.studies.spatial_points import model_summary
from compare.studies.sweep import run_sweep
from conftest import CASES, ROOT

GRID_CASE = ROOT / "tests" / "cases" / "6ups-gough_grid.yaml"


def shipped(name: str) -> dict:
    return copy.deepcopy(yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data)


def gough_slice() -> dict:
    """A 2 x 2 slice x-y of the Gough-Stewart platform at z = 0.6 m, rz = 10 deg (no symmetry:
    no ties among the extremes), with a deflection limit that crosses it."""
    data = shipped("6ups-gough_workspace")
    data["workspace"] = {"x": {"start": -0.1, "stop": 0.1, "points": 2}, "y": {"start": -0.05, "stop": 0.05,
                                                                            "points": 2},
                         "z": 0.6, "rz_deg": 10.0}
    data["fem"] = {"elements_per_bar": 2}
    data["spec"] = {"force": 800.0, "moment": 20.0, "max_deflection": 9.7e-6}
    return data


def by_hand(case, poses, length: float):
    """Both models' local indices at each pose on its own (not through the sweep): (n,) each."""
    out = {"analytic": [], "fem": []}
    for i in range(len(poses)):
        one = analyze_spatial_machine(case.machine, poses[i:i + 1], case.wrench, case.branch)
        fe = analyze_spatial_fem(case.machine, one.config, case.wrench, case.fem)
        for model, m in (("analytic", one), ("fem", fe)):
            out[model].append(local_indices(m.compliance, m.stiffness, 800.0, 20.0, length))
    return {model: {name: np.array([v[name][0] for v in values]) for name in LOCAL} for model, values in out.items()}


def test_global_indices_of_a_map_are_min_max_mean_of_the_pose_by_pose_indices():
    """Every global index of a slice map, both models: the min, max and mean (a plain sum over
    the points) of the local indices computed pose by pose, each model on its own; ``at`` the
    pose of the extreme; the fraction within the spec the share of points with worst_deflection
    <= 9.7 um; L_c the platform's largest distance between two points (0.5796 m, 6ups-gough);
    the points CSV's index columns the pose-by-pose values."""
    case = parse_case(gough_slice())
    sweep = run_sweep(case, progress=False)
    assert sweep.valid.all()
    s = model_summary(sweep)
    assert s["spec"]["length_scale"] == pytest.approx(0.579555, rel=1e-6)
    local = by_hand(case, case.study.poses, s["spec"]["length_scale"])
    for model in ("analytic", "fem"):
        for name in LOCAL:
            v = local[model][name]
            assert s["indices"][f"min_{name}"][model] == pytest.approx(min(v), rel=1e-9, abs=1e-30), name
            assert s["indices"][f"max_{name}"][model] == pytest.approx(max(v), rel=1e-9, abs=1e-30), name
            assert s["indices"][f"mean_{name}"][model] == pytest.approx(sum(v) / len(v), rel=1e-9, abs=1e-30), name
    for name in ("k_trans_min", "worst_deflection", "kh_condition"):
        v = local["analytic"][name]
        np.testing.assert_allclose(s["indices"][f"min_{name}"]["at"], case.study.poses[int(np.argmin(v))], atol=1e-12)
        np.testing.assert_allclose(s["indices"][f"max_{name}"]["at"], case.study.poses[int(np.argmax(v))], atol=1e-12)
    inside = local["analytic"]["worst_deflection"] <= 9.7e-6
    assert 0 < inside.sum() < len(inside)  # the limit crosses the map
    assert s["indices"]["fraction_within_spec"]["analytic"] == pytest.approx(inside.mean(), rel=1e-15)
    assert s["spec"]["max_deflection"] == 9.7e-6 and s["spec"]["moment"] == 20.0
    rows = list(csv.DictReader(io.StringIO(workspace.points_csv(sweep))))  # the local indices per point
    for model in ("analytic", "fem"):
        np.testing.assert_allclose([float(r[f"worst_deflection_m_{model}"]) for r in rows],
                                   local[model]["worst_deflection"], rtol=1e-9)
        np.testing.assert_allclose([float(r[f"k_rot_min_N_m_per_rad_{model}"]) for r in rows], local[model]["k_rot_min"],
                                   rtol=1e-9)


def test_global_indices_of_a_trajectory_and_the_rotation_labels():
    """A 3-point line of the 6-RUS: the global indices are the pose-by-pose ones' extremes, and
    neither the text nor the Markdown labels a rotation dphi (a planar name)."""
    data = shipped("6rus_helix")
    data["trajectory"] = {"line": {"start": [0.0, 0.0, 0.33], "end": [0.02, 0.01, 0.35], "points": 3},
                          "rz_deg": 5.0, "branch": "+-+-+-"}
    data["fem"] = {"elements_per_bar": 2}
    data["spec"] = {"force": 800.0, "moment": 20.0}
    case = parse_case(data)
    sweep = run_sweep(case, progress=False)
    s = trajectory.summary(sweep)
    an = analyze_spatial_machine(case.machine, case.study.poses, case.wrench, case.branch)
    v = local_indices(an.compliance, an.stiffness, 800.0, 20.0, s["spec"]["length_scale"])
    for name in ("k_rot_min", "worst_rotation", "ellipsoid_major"):
        assert s["indices"][f"max_{name}"]["analytic"] == pytest.approx(v[name].max(), rel=1e-12)
        assert s["indices"][f"min_{name}"]["analytic"] == pytest.approx(v[name].min(), rel=1e-12)
    assert "regular_workspace" not in s  # a path has none
    for text in (trajectory.render_text(s), trajectory.render_markdown(s)):
        assert "dphi" not in text and "worst_rotation (deg)" in text


def grid_sphere_directions(n: int) -> np.ndarray:
    """(n, 3) unit vectors spread evenly over the sphere (the Fibonacci lattice)."""
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    turn = np.pi * (1 + 5 ** 0.5) * k
    return np.column_stack([np.sqrt(1 - z * z) * np.cos(turn), np.sqrt(1 - z * z) * np.sin(turn), z])


def check_regular_workspace_point_by_point(case, rw: dict, text: str) -> None:
    """The map's largest sphere and cube (tests/cases/6ups-gough_grid.yaml: |dP| <= 12 um under
    800 N, 20 N m), both bounded by the spec's deflection, hold only poses within the limit -- a
    lattice of the solid and 300 points of the sphere's surface, evaluated pose by pose (the
    certified worst case of each pose's own compliance) --, while a little beyond (2 size
    tolerances, plus the sphere's surface sag R (1 - cos(s / R)), s the sampling) some pose is
    not; the FE sizes at the same centres are the analytic ones to the tolerance (the map ran the
    FE model, whose assumptions are the analytic model's)."""
    limit, orientation = 1.2e-5, np.radians([0.0, 0.0, 10.0])
    tol, spacing = rw["resolution"]["size_tolerance"], rw["resolution"]["sampling"]

    def worst(points):
        poses = np.column_stack([points, np.tile(orientation, (len(points), 1))])
        an = analyze_spatial_machine(case.machine, poses, case.wrench, case.branch)
        assert an.config.reachable.all()
        return local_indices(an.compliance, an.stiffness, 800.0, 20.0, 1.0)["worst_deflection"]

    u = grid_sphere_directions(300)
    lattice = np.stack(np.meshgrid(*[np.linspace(-1, 1, 7)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    sphere, cube = rw["sphere"], rw["cube"]
    assert sphere["bounded_by"] == cube["bounded_by"] == "spec deflection"
    c, R = np.array(sphere["centre"]), sphere["radius"]
    solid = c + R * lattice[np.linalg.norm(lattice, axis=1) <= 1]
    assert np.all(worst(np.vstack([solid, c + R * u])) <= limit)
    assert np.any(worst(c + (R + 2 * tol + R * (1 - math.cos(spacing / R))) * u) > limit)
    c, a = np.array(cube["centre"]), cube["side"]
    assert np.all(worst(c + 0.5 * a * lattice) <= limit)
    assert np.any(worst(c + (0.5 * a + 2 * tol) * lattice[np.abs(lattice).max(axis=1) == 1]) > limit)
    # the FE sizes at the same centres: the FE model makes the analytic model's assumptions
    assert abs(sphere["fem"] - sphere["radius"]) <= tol and abs(cube["fem"] - cube["side"]) <= tol
    assert rw["fem_note"].startswith("the FE model's size")
    assert "sphere (radius)" in text and "cube (side)" in text and "not computed" not in text
    assert "centre (x, y, z) m" in text


def test_a_grid_whose_valid_points_all_lie_on_its_edge_has_no_regular_workspace():
    """A 3 x 3 x 2 grid, every point valid: each lies on a face of the grid (z has two points),
    so no sphere or cube of size > 0 fits -- size 0, bounded by the map's edge (it raised
    IndexError)."""
    axes = (np.linspace(0, 1, 3), np.linspace(0, 1, 3), np.linspace(0, 1, 2))
    found = largest_regions3(axes, np.ones((3, 3, 2), dtype=bool))
    for shape in ("sphere", "cube"):
        assert found[shape].size == 0.0 and found[shape].bounded_by == "map edge" and found["grid"][shape] == 0.0


def test_ellipsoid_sections_by_a_coordinate_plane():
    """The section of {C f : |f| = 1} by the plane z = 0 for C = diag(a, b, c) (axes along x, y):
    semi-axes a and b; for C rotated by 30 deg about z, the same semi-axes at 30 deg; a C coupling
    z with x cuts a smaller ellipse than the 2 x 2 block's (the section, not the projection)."""
    from compare.studies.spatial_indices_figures import ellipsoid_sections

    def six(C3):
        C = np.eye(6)
        C[:3, :3] = C3
        return C[None]

    major, minor, angle = ellipsoid_sections(six(np.diag([3.0, 2.0, 1.0])), (0, 1))
    assert (major[0], minor[0]) == pytest.approx((3.0, 2.0), rel=1e-14) and math.sin(angle[0]) == pytest.approx(0, abs=1e-14)
    t = math.radians(30.0)
    Rz = np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])
    major, minor, angle = ellipsoid_sections(six(Rz @ np.diag([3.0, 2.0, 1.0]) @ Rz.T), (0, 1))
    assert (major[0], minor[0]) == pytest.approx((3.0, 2.0), rel=1e-13)
    assert math.tan(angle[0]) == pytest.approx(math.tan(t), rel=1e-12)
    # C = Ry(45) diag(2, 1, 1) Ry(45)^T: the ellipsoid's axis 2 along (1, 0, 1)/sqrt 2 meets z = 0
    # where x^2 (cos^2 / 4 + sin^2) = 1, i.e. at x = 1 / sqrt(1/8 + 1/2) = sqrt(8/5)
    s = math.sqrt(0.5)
    Ry = np.array([[s, 0, s], [0, 1, 0], [-s, 0, s]])
    major, minor, _ = ellipsoid_sections(six(Ry @ np.diag([2.0, 1.0, 1.0]) @ Ry.T), (0, 1))
    assert (major[0], minor[0]) == pytest.approx((math.sqrt(8 / 5), 1.0), rel=1e-13)


def _study_file(name: str, folder, study: dict) -> str:
    """A shipped spatial case (or tests/cases/6ups-gough_grid.yaml, "grid") with ``study``'s
    blocks, 2 elements per bar (FE = analytic at any mesh), written to ``folder``."""
    source = GRID_CASE if name == "6ups-gough_grid" else CASES / "machines" / f"{name}.yaml"
    data = yaml12.load(source.read_text()).data
    data.update(study)
    data["fem"] = {"elements_per_bar": 2}
    path = folder / f"{name}.yaml"
    path.write_text(json.dumps(data), encoding="utf-8")
    return str(path)


OUT_CASES = [
    ("6ups-gough_workspace", {"workspace": {"x": {"start": -0.3, "stop": 0.3, "points": 3}, "y": 0.0, "z": 0.6,
                                            "rz_deg": {"start": -90.0, "stop": 90.0, "points": 3}}},
     ["_maps.png", "_indices.png", "_indices.vtu"]),
    ("6rus_helix", {"trajectory": {"helix": {"centre": [0.0, 0.0, 0.33], "radius": 0.03, "pitch": 0.01,
                                             "turns": 1, "points": 3}, "rz_deg": 5.0, "branch": "+-+-+-"},
                    "masses": {"platform": {"m": 10.0, "J": [0.1, 0.1, 0.2]}}},
     ["_path.png", "_deflections.png", "_indices.png", "_indices.vtu", "_modes.png", ".pvd", "_series"]),
    ("6ups-gough_grid", {}, ["_maps.png", "_indices.png", "_indices.vtu", "_grid.vti"]),
]


@pytest.mark.parametrize("name, study, extra", OUT_CASES, ids=[c[0] for c in OUT_CASES])
def test_out_writes_every_file_of_a_spatial_study(name, study, extra, tmp_path, monkeypatch, capsys):
    """--out (--modes 1 on the helix) writes the JSON, the text, the points' CSV and the study's
    figures and VTK, a 3D grid its VTK image too; the JSON has spec and indices, a map its
    regular_workspace -- the slice x-rz None with a note saying why (no circle mixes m and
    rad), the 3D grid's sphere and cube checked point by point
    (:func:`check_regular_workspace_point_by_point`); the indices VTU's points are P's
    positions at the valid poses; the slice's index figure names its axes with their units
    (x in m, rz in deg) and draws no ellipsoid sections (not a plane in space); no figure and no
    text labels a rotation dphi.  (The figures are built and their text collected, not
    rasterized: the drawing is what costs.)"""
    import matplotlib.figure
    import meshio

    figures = []

    def record(fig, path, **kwargs):
        figures.append(fig)
        Path(path).write_bytes(b"figure")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", record)
    path = _study_file(name, tmp_path, study)
    out = tmp_path / "out"
    modes = ["--modes", "1"] if "masses" in study else []
    assert main([path, "--quiet", "--out", str(out), *modes]) == 0
    text = capsys.readouterr().out
    assert {p.name for p in out.iterdir()} == {f"{name}{suffix}" for suffix in [".json", ".txt", "_points.csv", *extra]}
    s = json.loads((out / f"{name}.json").read_text())
    assert s["spec"]["force"] > 0 and s["indices"]["min_k_trans_min"]["analytic"] > 0
    assert ("regular_workspace" in s) == (name != "6rus_helix")
    case = load_case(path)
    mesh = meshio.read(out / f"{name}_indices.vtu")
    valid = np.array([i not in {b["index"] for b in s["invalid"]} for i in range(len(case.study.poses))])
    np.testing.assert_allclose(mesh.points, case.study.poses[valid, :3], rtol=0, atol=1e-15)
    assert mesh.point_data["compliance_ellipsoid_analytic"].shape == (valid.sum(), 9)
    if name == "6ups-gough_grid":
        image = ET.parse(out / f"{name}_grid.vti").getroot().find("ImageData")
        assert image.get("WholeExtent") == "0 2 0 2 0 2" and "valid" in {a.get("Name") for a in image.iter("DataArray")}
        check_regular_workspace_point_by_point(case, s["regular_workspace"], text)
    if name == "6ups-gough_workspace":
        assert s["regular_workspace"] is None and "mix m and rad" in s["regular_workspace_note"]
        assert "no regular workspace: the slice is over x and rz" in text
        fig = [f for f in figures if "stiffness indices" in f._suptitle.get_text()][0]
        maps = [ax for ax in fig.axes if ax.get_xlabel()]
        assert len(maps) == 6 and {(ax.get_xlabel(), ax.get_ylabel()) for ax in maps} == {("x (m)", "rz (deg)")}
        assert "no ellipsoid sections" in fig._supxlabel.get_text()
    if modes:
        assert "lowest natural frequency" in text
    texts = [t.get_text() for f in figures for t in f.findobj(matplotlib.text.Text)]
    assert texts and not [t for t in texts + [text, (out / f"{name}.txt").read_text()] if "dphi" in t]
