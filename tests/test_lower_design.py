"""Design studies over a machine of lower mobility (compare/studies/design/lower.py,
docs/design-studies.md): a design's row equals the same case run directly, the indices of a
compliance known by hand, the columns and their units, what is refused by key path."""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.lower import index_names, local_indices, lower_columns
from compare.studies.design.spec import parse_design
from conftest import ROOT

CASE = ROOT / "cases" / "design_delta.yaml"


def shipped() -> dict:
    return yaml12.load(CASE.read_text()).data


@pytest.fixture(scope="module")
def study():
    return parse_design(shipped(), CASE)


def test_the_shipped_delta_design_parses_with_the_lower_columns(study):
    """cases/design_delta.yaml: 2 rod tubes x 2 crank lengths, a Delta (no masses: its legs are
    massless in both models, so no mass columns), its constrained directions couples."""
    assert (study.sampled, len(study.ids), study.lower, study.masses) == (4, 4, "Delta", False)
    columns = Evaluator.of(study).columns
    assert "min_k_constrained_rot_min_fem" in columns and "min_k_constrained_min_fem" not in columns
    assert "moving_mass_kg" not in columns and "largest_parasitic_rz" in columns


def test_a_design_row_equals_the_case_run_directly(study):
    """Design 3 (rods of 20 mm, cranks of 0.28 m) against the base case edited by hand and run
    through the lower sweep (compare.studies.lower_sweep, as ``python -m compare`` runs a map):
    its FE - analytic gap; the worst deflection per pose of the pose report's own indices
    (compare.studies.lower_indices.pose_indices, one pose at a time); k_trans_min as
    1 / the largest eigenvalue of C_tt; the parallelograms' couple stiffness as 1 / the largest
    eigenvalue of [n_i^T C_rr n_j] over the three parallelograms' normals n = h x u (their
    definition, docs/lower-mobility.md)."""
    from compare.studies.lower_indices import pose_indices
    from compare.studies.lower_sweep import run_lower_sweep, summary

    k = int(np.flatnonzero((study.values[:, 0] == 0.02) & (study.values[:, 1] == 0.28))[0])
    row = Evaluator.of(study).row(int(study.ids[k]), study.values[k])
    assert row["status"] == "ok" and row["valid_poses"] == 4
    data = copy.deepcopy(shipped()["base"])
    for leg in data["machine"]["legs"]:
        leg["parallelogram"]["section"].update(d=0.02, t=0.02 * 0.09375)
        leg["crank"]["length"] = 0.28
    sweep = run_lower_sweep(parse_case(data, CASE))
    assert row["fem_vs_analytic_max"] == summary(sweep)["max_difference"]["relative"]
    C = sweep.fem.compliance
    worst = [pose_indices(c, sweep.case.wrench)["worst_deflection"] for c in C]
    assert row["min_worst_deflection_fem"] == pytest.approx(min(worst), rel=1e-12)
    assert row["max_worst_deflection_fem"] == pytest.approx(max(worst), rel=1e-12)
    k_trans = [1.0 / np.linalg.eigvalsh(0.5 * (c[:3, :3] + c[:3, :3].T))[-1] for c in C]
    assert row["mean_k_trans_min_fem"] == pytest.approx(np.mean(k_trans), rel=1e-12)
    points = sweep.analytic.config.points
    couples = []
    for i, c in enumerate(C):
        n = []
        for j, leg in enumerate(sweep.case.machine.model.legs):
            u = points[f"leg{j}.platform"][i] - points[f"leg{j}.proximal"][i]
            h = np.cross(leg.half_bar, u)
            n.append(h / np.linalg.norm(h))
        N = np.array(n).T
        couples.append(1.0 / np.linalg.eigvalsh(N.T @ (0.5 * (c[3:, 3:] + c[3:, 3:].T)) @ N)[-1])
    assert row["min_k_constrained_rot_min_fem"] == pytest.approx(min(couples), rel=1e-12)
    assert row["largest_parasitic_rx"] == pytest.approx(0.0, abs=1e-12)  # a Delta keeps its orientation


def test_indices_of_a_compliance_known_by_hand():
    """C = R diag(c) R^T (translations and rotations turned by the same R): the ellipsoids are c,
    k_trans_min = 1 / max c_t; with the drives' wrenches the forces R e_i and the constraints
    the couples R e_i (a Delta's kind), k_actuated = 1 / c_t and k_constrained_rot = 1 / c_r; as
    a Tricept's (two forces, one couple), its force block's 1 / c and its couple's."""
    c = np.array([1e-6, 2e-6, 4e-6, 1e-4, 3e-4, 5e-4])
    a, b = 0.3, -0.7
    Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    Rx = np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
    R = Rz @ Rx
    T = np.zeros((6, 6))
    T[:3, :3] = T[3:, 3:] = R
    C = (T @ np.diag(c) @ T.T)[None]
    forces, couples = T[:, :3][None], T[:, 3:][None]
    wrench = np.array([10.0, 0, 0, 0, 0, 0])
    out = local_indices(C, forces, couples, wrench, "Delta")
    assert out["k_trans_min"][0] == pytest.approx(1 / 4e-6) and out["k_trans_max"][0] == pytest.approx(1 / 1e-6)
    assert out["ellipsoid_major"][0] == pytest.approx(4e-6) and out["rot_ellipsoid_minor"][0] == pytest.approx(1e-4)
    assert (out["k_actuated_min"][0], out["k_actuated_max"][0]) == pytest.approx((1 / 4e-6, 1 / 1e-6))
    assert (out["k_constrained_rot_min"][0], out["k_constrained_rot_max"][0]) == pytest.approx((1 / 5e-4, 1 / 1e-4))
    assert out["worst_deflection"][0] == pytest.approx(10.0 * 4e-6)  # F sigma_max(C_tt): a closed form, M = 0
    mixed = np.concatenate([T[:, :2], T[:, 3:4]], axis=1)[None]  # forces R e_x, R e_y and the couple R e_x
    out = local_indices(C, forces, mixed, wrench, "Tricept")
    assert (out["k_constrained_min"][0], out["k_constrained_max"][0]) == pytest.approx((1 / 2e-6, 1 / 1e-6))
    assert out["k_constrained_rot_min"][0] == pytest.approx(1 / 1e-4)
    assert set(out) == set(index_names("Tricept"))


def test_every_lower_column_has_a_unit_and_no_parameter_may_take_its_name():
    from compare.studies.design.units import column_unit

    for kind in ("3-PRS", "Delta", "Tricept"):
        for column in lower_columns(kind, ("analytic", "fem")):
            assert column_unit(column) is not None, column
    assert column_unit("min_k_constrained_rot_min_fem") == "N m/rad"
    assert column_unit("max_k_actuated_max_analytic") == "N/m" and column_unit("largest_parasitic_rz") == "rad"
    data = shipped()
    data["parameters"]["k_constrained_rot_min_fem"] = data["parameters"].pop("crank_length")
    data["parameters"]["min_k_constrained_rot_min_fem"] = data["parameters"].pop("k_constrained_rot_min_fem")
    with pytest.raises(CaseError, match=r"^parameters.min_k_constrained_rot_min_fem: .* is a column the study"):
        parse_design(data, CASE)


def test_a_regular_workspace_per_design_is_refused_by_key_path_for_a_lower_base():
    data = shipped()
    data["regular_workspace"] = True
    with pytest.raises(CaseError, match=r"^regular_workspace: .* not built for a machine of lower mobility \(a Delta\)"):
        parse_design(data, CASE)


@pytest.mark.slow
def test_the_shipped_delta_design_runs_end_to_end_with_its_data_files(tmp_path):
    """``python -m compare cases/design_delta.yaml --out``: every design on a one-worker Dask
    cluster, the Parquet rows equal to the design evaluated here (the distributed row is the
    serial one), each column's unit in its metadata, the best design's map in NetCDF over the
    slice's x and z with the lower indices, and the best design's lower-sweep files."""
    pytest.importorskip("distributed")
    pq = pytest.importorskip("pyarrow.parquet")
    xr = pytest.importorskip("xarray")
    from compare.__main__ import main

    out = tmp_path / "out"
    assert main([str(CASE), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    table = pq.read_table(out / "design_delta.parquet")
    assert table.schema.field("min_k_constrained_rot_min_fem").metadata[b"unit"] == b"N m/rad"
    rows = table.to_pylist()
    study = parse_design(shipped(), CASE)
    evaluator = Evaluator.of(study)
    for k in (0, 3):
        mine = evaluator.row(int(study.ids[k]), study.values[k])
        theirs = next(r for r in rows if r["design"] == int(study.ids[k]))
        for column in evaluator.columns:
            if isinstance(mine[column], float) and math.isnan(mine[column]):
                assert theirs[column] is None, column
            else:
                assert theirs[column] == mine[column], column
    with xr.open_dataset(out / "design_delta_best.nc", engine="scipy") as ds:
        assert ds.k_constrained_rot_min_fem.dims == ("x", "z") and ds.k_constrained_rot_min_fem.units == "N m/rad"
        assert int(ds.valid.sum()) == 4 and float(ds.fem_vs_analytic.max()) < 1e-9
    best = out / "design_delta_best"
    assert {"design_delta_best.json", "design_delta_best.csv", "design_delta_best_map.png"} <= \
        {p.name for p in best.iterdir()}


def test_a_design_that_reaches_no_pose_is_a_row_that_says_why(study):
    """Cranks of 2 mm reach no pose of the map: the crank's end M_k is within 2 mm of B_k, so
    the rod's |A_k - M_k| is within 2 mm of |A_k - B_k| (the triangle inequality), and at each of
    the four poses some leg has | |A_k - B_k| - 0.6 m | >= 4.2 mm (by hand from the case's points).
    The row names the first pose's reason, its counts are 0 and every number is NaN (never 0)."""
    row = Evaluator.of(study).row(99, np.array([0.02, 0.002]))
    assert row["status"].startswith("no valid pose: ") and (row["poses"], row["valid_poses"]) == (4, 0)
    assert "reach" in row["status"]
    assert all(math.isnan(row[c]) for c in lower_columns("Delta", ("analytic", "fem")))
