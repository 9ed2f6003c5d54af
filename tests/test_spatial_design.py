"""Design studies over a spatial machine (docs/design-studies.md, "A spatial machine"): each
design's row equals that design written out by hand and solved pose by pose (the independent
path: the closed form and the FE model of one case, one pose at a time, not the study's batched
sweep, key-path setting or aggregation), its moving mass equals the tubes' rho A L by hand, the new columns and parameters carry their units, and key paths the
spatial block does not have are refused by key path."""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.spec import parse_design
from compare.studies.design.units import parameter_unit, unit_of
from compare.studies.indices import SPATIAL_GLOBAL
from conftest import CASES

GOUGH = yaml12.load((CASES / "machines" / "6ups-gough.yaml").read_text()).data
ANGLES_DEG = (-45.0, 45.0, 75.0, 165.0, 195.0, 285.0)
"""The angles about z of 6ups-gough.yaml's platform joints A1..A6 (radius 0.3 m, pairs 30 deg apart)."""
BASE = {"name": "Gough-Stewart, a 2 x 2 slice", "machine": GOUGH["machine"],
        "workspace": {"x": {"start": -0.05, "stop": 0.05, "points": 2}, "y": 0.0, "z": 0.6, "rx_deg": 0.0,
                      "ry_deg": 0.0, "rz_deg": {"start": -10.0, "stop": 10.0, "points": 2}},
        "wrench": GOUGH["wrench"], "masses": {"platform": {"m": 26.1, "J": [0.669, 0.669, 1.33]},
                                              "bar_density": 7850.0}}
POSES = [(x, 0.0, 0.6, 0.0, 0.0, rz) for x in (-0.05, 0.05) for rz in (-10.0, 10.0)]
D_VALUES, R_VALUES = (0.04, 0.06), (0.25, 0.35)


def design(**changes) -> dict:
    data = {"name": "tube x platform radius", "study": "design", "base": copy.deepcopy(BASE),
            "parameters": {"d": {"keys": ["machine.legs[*].bar.section.d",
                                          {"key": "machine.legs[*].bar.section.t", "times": 0.1}],
                                 "values": list(D_VALUES)},
                           "r": {"keys": [{"radius_of": "machine.platform.points"}], "values": list(R_VALUES)}},
            "sampling": {"method": "grid"}}
    data.update(changes)
    return data


def by_hand(d: float, r: float) -> dict:
    """The base case with the design written out key by key: every tube d x d/10, the platform
    joints on a circle of radius r at their angles."""
    data = copy.deepcopy(BASE)
    for leg in data["machine"]["legs"]:
        leg["bar"]["section"] = {"shape": "tube", "d": d, "t": 0.1 * d}
    data["machine"]["platform"]["points"] = {
        f"A{k + 1}": [r * math.cos(math.radians(a)), r * math.sin(math.radians(a)), 0.0]
        for k, a in enumerate(ANGLES_DEG)}
    return data


def pose_indices(data: dict, with_fem: bool) -> dict[str, dict[str, np.ndarray]]:
    """model -> index -> (4,) over the slice's poses (the FE model's where ``with_fem``), the design's own machine solved the way of
    one case and one pose at a time: the closed form (analytic.spatial.analyze_spatial_machine)
    and the FE model built and solved pose by pose (analyze_spatial_fem, not the study's batch),
    the local indices under |f| and |m| of the wrench (the default spec) with L_c the platform's
    size (analytic.spatial.platform_size)."""
    from analytic.spatial import analyze_spatial_machine, platform_size
    from analytic.spatial.indices import local_indices
    from compare.models.spatial_fem import analyze_spatial_fem

    case = parse_case({k: v for k, v in data.items() if k != "workspace"} | {"pose": {"x": 0.0, "y": 0.0, "z": 0.6}})
    poses = np.array([(x, y, z, math.radians(rx), math.radians(ry), math.radians(rz)) for x, y, z, rx, ry, rz in POSES])
    wrench = np.array([GOUGH["wrench"][k] for k in ("fx", "fy", "fz", "mx", "my", "mz")])
    analytic = analyze_spatial_machine(case.machine, poses, wrench)
    models = {"analytic": analytic}
    if with_fem:
        models["fem"] = analyze_spatial_fem(case.machine, analytic.config, wrench, case.fem)
    force, moment = np.linalg.norm(wrench[:3]), np.linalg.norm(wrench[3:])
    return {model: local_indices(a.compliance, a.stiffness, force, moment, platform_size(case.machine))
            for model, a in models.items()}


def tube_mass(d: float, r: float) -> float:
    """rho A L of the six tubes, the largest over the slice, plus the platform's 26.1 kg: A =
    pi (d^2 - (d - 2t)^2) / 4, L = |P + Rz(rz) A_k - B_k| (the bar joins the universal joint B_k
    to the platform joint)."""
    area = math.pi / 4 * (d ** 2 - (d - 0.2 * d) ** 2)
    base = np.array([GOUGH["machine"]["ground"]["points"][f"B{k + 1}"] for k in range(6)])
    joints = np.array([[r * math.cos(math.radians(a)), r * math.sin(math.radians(a)), 0.0] for a in ANGLES_DEG])
    lengths = []
    for x, y, z, _, _, rz in POSES:
        c, s = math.cos(math.radians(rz)), math.sin(math.radians(rz))
        Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        lengths.append(np.linalg.norm(np.array([x, y, z]) + joints @ Rz.T - base, axis=1).sum())
    return 7850.0 * area * max(lengths) + 26.1


@pytest.fixture(scope="module")
def rows():
    study = parse_design(design(), None)
    return study, Evaluator.of(study).rows(study.ids, study.values)


def test_each_design_row_equals_the_design_solved_pose_by_pose_and_its_mass_by_hand(rows):
    """Every design's analytic columns, and the FE columns of the two designs at opposite corners
    of the grid (both parameters changed; the FE model pose by pose costs 0.1 s a pose), to 1e-12."""
    study, found = rows
    assert [(row["d"], row["r"]) for row in found] == [(d, r) for d in D_VALUES for r in R_VALUES]
    for row in found:
        assert row["status"] == "ok" and row["valid_poses"] == 4
        local = pose_indices(by_hand(row["d"], row["r"]), with_fem=row["design"] in (0, 3))
        for model, indices in local.items():
            for name, values in indices.items():
                for stat, value in (("min", values.min()), ("max", values.max()), ("mean", values.mean())):
                    got = row[f"{stat}_{name}_{model}"]
                    assert got == pytest.approx(value, rel=1e-12, abs=1e-300), (row["design"], stat, name, model)
        assert row["moving_mass_kg"] == pytest.approx(tube_mass(row["d"], row["r"]), rel=1e-12)
        assert row["fem_vs_analytic_max"] < 1e-9


def test_a_spatial_study_has_the_spatial_index_columns_and_units():
    """The columns are analytic.spatial.indices' (k_rot_min, ellipsoid_*, not the planar k_rot,
    ellipse_*), each labelled with its unit; the parameters' units follow their key paths (J: m^4
    in a link's section, kg m^2 in the masses)."""
    from compare.studies.design.plots import _label

    study = parse_design(design(), None)
    columns = Evaluator.of(study).columns
    assert "min_k_rot_min_fem" in columns and "max_ellipsoid_major_analytic" in columns
    assert "min_k_rot_fem" not in columns and "mean_ellipse_major_fem" not in columns
    assert not study.regular_workspace
    assert [_label(c) for c in ("min_k_rot_min_fem", "max_worst_rotation_fem", "mean_rot_ellipsoid_major_analytic",
                                "min_k_trans_held_min_fem")] == \
        ["min_k_rot_min_fem (N m/rad)", "max_worst_rotation_fem (rad)", "mean_rot_ellipsoid_major_analytic (rad/(N m))",
         "min_k_trans_held_min_fem (N/m)"]
    assert [parameter_unit(p.targets) for p in study.parameters] == ["m", "m"]
    assert len(study.parameters[0].targets) == 12 and len(study.parameters[1].targets) == 12
    leg = ["machine", "legs", 0, "bar"]
    assert [unit_of(leg + [k]) for k in ("J", "G", "Iy", "Iz", "E")] == ["m^4", "Pa", "m^4", "m^4", "Pa"]
    assert unit_of(["masses", "platform", "J", 2]) == "kg m^2" and unit_of(["pose", "rz"]) == "rad"
    assert [unit_of(["wrench", k]) for k in ("fx", "my", "mz")] == ["N", "N m", "N m"]


@pytest.mark.parametrize("keys, message", [
    (["machine.legs[0].bar.section.dd"],
     "parameters.p.keys[0]: machine.legs[0].bar.section.dd: machine.legs[0].bar.section has no key 'dd' "
     "(did you mean 'd'?)"),
    (["machine.legs[6].bar.E"], "parameters.p.keys[0]: machine.legs[6].bar.E: machine.legs has no item [6] (a list "
                                "of 6)"),
    (["machine.legs[*].bar.length"], "parameters.p.keys[0]: machine.legs[0].bar.length: machine.legs[0].bar has no "
                                     "key 'length'"),
    (["robot.a"], "parameters.p.keys[0]: robot.a: the base case has no key 'robot'"),
    (["machine.platform[*].x"], "parameters.p.keys[0]: machine.platform[*].x: machine.platform is not a list in the "
                                "base case"),
    (["machine.platform.points.A7[0]"], "parameters.p.keys[0]: machine.platform.points.A7[0]: machine.platform.points "
                                        "has no key 'A7'"),
    ([{"radius_of": "machine.legs[0].bar"}], "parameters.p.keys[0]: radius_of: machine.legs[0].bar.E: is not a "
                                             "point [x, y, z] of numbers"),
    ([{"radius_of": "machine.platform.point"}], "parameters.p.keys[0]: machine.platform.point: machine.platform has "
                                                "no key 'point' (did you mean 'points'?)"),
])
def test_key_paths_the_spatial_block_lacks_are_refused_by_key_path(keys, message):
    data = design(parameters={"p": {"keys": keys, "values": [1.0, 2.0]}})
    with pytest.raises(CaseError) as info:
        parse_design(data, None)
    assert str(info.value).startswith(message), str(info.value)


def test_a_regular_workspace_is_refused_for_a_spatial_base_and_a_point_on_the_axis_has_no_radius():
    with pytest.raises(CaseError, match="^regular_workspace: the largest regular workspace per design is not built"):
        parse_design(design(regular_workspace=True), None)
    data = design(parameters={"r": {"keys": [{"radius_of": "machine.platform.points.A1"}], "values": [0.3, 0.4]}})
    data["base"]["machine"]["platform"]["points"]["A1"] = [0.0, 0.0, 0.0]
    with pytest.raises(CaseError, match=r"machine.platform.points.A1: lies on the z axis \(radius 0\)"):
        parse_design(data, None)


def test_the_shipped_spatial_design_case_parses():
    """cases/design_6ups.yaml: 3 tubes x 3 platform radii, a 5 x 5 slice."""
    path = CASES / "design_6ups.yaml"
    study = parse_design(yaml12.load(path.read_text()).data, path)
    assert (study.sampled, len(study.ids), study.spatial) == (9, 9, True)
    assert study.objectives == {"min_k_trans_min_fem": "max", "min_k_rot_min_fem": "max", "moving_mass_kg": "min"}


def test_a_spatial_map_writes_its_files_with_the_spatial_indices_figure(tmp_path, monkeypatch):
    """The best design's folder (and ``--out`` of a spatial map): the summary, points, maps, and
    the indices figure and VTK points of the spatial module (compare.studies.spatial_indices_figures:
    the planar ones, drawn over (y, z, phi), raised KeyError 'spec' on a 6-DOF sweep).  The
    figures themselves are stubbed (drawing them costs seconds; tests/test_spatial_global_indices.py
    and tests/test_spatial_trajectories_and_maps.py draw them)."""
    from compare.outputs.figures import pyplot
    from compare.studies import spatial_indices_figures
    import dataclasses

    from compare.cli.writes import write_study_outputs
    from compare.studies import workspace
    from compare.studies.sweep import run_sweep

    monkeypatch.setattr(workspace, "plot_maps", lambda path, sweep, fmt: path)
    drawn = []
    monkeypatch.setattr(spatial_indices_figures, "figure_indices",
                        lambda result, summary: drawn.append(summary) or pyplot().figure())
    case = dataclasses.replace(parse_case(copy.deepcopy(BASE)), path=tmp_path / "best.yaml")
    sweep = run_sweep(case, with_fem=False, progress=False)
    written = write_study_outputs(tmp_path, sweep, workspace.summary(sweep), None, "png")
    names = sorted(p.name for p in written)
    assert {"best.json", "best.txt", "best_maps.png", "best_points.csv"} <= set(names)
    assert "best_indices.png" in names and len(drawn) == 1  # the spatial module's figure, not the planar one
