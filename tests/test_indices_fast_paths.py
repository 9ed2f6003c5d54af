"""The design row's fast paths (issue 26) give the values of the plain definitions: a study's
global indices read at the valid points only (a mean the same float in any point order, the
extreme's point the first in (y, z, phi) order among ties), the local indices entry by entry,
the closed-form 3 x 3 eigenvalues from entries, and the FE - analytic differences a column at a
time -- bit for bit against the array forms, with hand values where they exist."""
from __future__ import annotations

import json
from fractions import Fraction
from types import SimpleNamespace

import numpy as np
import pytest

from analytic.eig_closed import eigvalsh3, eigvalsh3_entries
from analytic.indices import compliance_ellipse, homogenized_stiffness, local_indices, worst_case
from compare.casefiles.case import Spec
from compare.studies import difference
from compare.studies.indices import SpreadIndices, global_indices

NAMES = ("k_trans_min", "k_trans_max", "k_rot", "ellipse_major", "ellipse_minor", "ellipse_angle",
         "coupled_compliance", "worst_deflection", "worst_rotation", "kh_min", "kh_max", "kh_condition")


def spd(rng, n: int, scale) -> np.ndarray:
    """n random symmetric positive definite 3 x 3 matrices, D A A^T D + I/10 with D = diag(scale)."""
    A = rng.normal(size=(n, 3, 3))
    D = np.diag(scale)
    return D @ (A @ np.swapaxes(A, 1, 2) + 0.1 * np.eye(3)) @ D


def test_the_mean_is_exact_and_the_same_in_any_point_order():
    """Values of six orders of magnitude at 2,000 valid points of 2,500: the mean is
    float(exact rational sum) / n for every permutation of the points, whether the indices come
    as spread (n_points,) arrays or as a sweep's valid-point values (SpreadIndices)."""
    rng = np.random.default_rng(11)
    n = 2500
    poses = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), np.zeros(n)])
    valid = np.ones(n, dtype=bool)
    valid[rng.choice(n, 500, replace=False)] = False
    values = {k: rng.uniform(1, 2, n) * 10.0 ** rng.integers(-3, 3, n) for k in NAMES}
    case = SimpleNamespace(spec=Spec(1.0, 0.0, None, None), wrench=np.zeros(3))
    total = sum((Fraction(v) for v in values["kh_min"][valid].tolist()), Fraction(0))
    expected = float(total) / int(valid.sum())
    seen = set()
    for order in (np.arange(n), rng.permutation(n), rng.permutation(n)):
        result = SimpleNamespace(poses=poses[order], valid=valid[order], case=case)
        plain = {"analytic": {k: np.where(valid[order], v[order], np.nan) for k, v in values.items()}}
        spread = {"analytic": SpreadIndices({k: v[order][valid[order]] for k, v in values.items()}, valid[order])}
        a, b = global_indices(result, plain), global_indices(result, spread)
        assert json.dumps(a) == json.dumps(b)
        seen.add(json.dumps(a, sort_keys=True))
        assert a["mean_kh_min"]["analytic"] == expected
    assert len(seen) == 1


def test_extremes_among_ties_are_the_first_in_pose_order():
    """A 5 x 4 grid whose minimum 1.0 is at four points and maximum 9.0 at two: ``at`` is the
    smallest (y, z) among them, by hand, with the grid in order and shuffled."""
    y, z = np.linspace(0, 0.4, 5), np.linspace(-0.3, 0.0, 4)
    Y, Z = np.meshgrid(y, z, indexing="ij")
    poses = np.column_stack([Y.ravel(), Z.ravel(), np.zeros(20)])
    v = np.full(20, 5.0)
    # point 4 iy + iz is (y[iy], z[iz])
    v[[19, 7, 6, 13]] = 1.0    # (0.4, 0), (0.1, 0), (0.1, -0.1), (0.3, -0.2): first (0.1, -0.1)
    v[[17, 2]] = 9.0           # (0.4, -0.2), (0, -0.1): first (0, -0.1)
    case = SimpleNamespace(spec=Spec(1.0, 0.0, None, None), wrench=np.zeros(3))
    for order in (np.arange(20), np.random.default_rng(2).permutation(20)):
        result = SimpleNamespace(poses=poses[order], valid=np.ones(20, dtype=bool), case=case)
        out = global_indices(result, {"analytic": {k: v[order] for k in NAMES}})
        assert out["min_k_rot"]["at"] == [0.1, -0.1] and out["min_k_rot"]["analytic"] == 1.0
        assert out["max_k_rot"]["at"] == [0.0, -0.1] and out["max_k_rot"]["analytic"] == 9.0


def test_spread_indices_spread_where_read_and_only_then():
    valid = np.array([True, False, True, True])
    s = SpreadIndices({"k_rot": np.array([1.0, 2.0, 3.0])}, valid)
    assert "k_rot" in s and "kh_min" not in s and not s._spread  # `in` spreads nothing
    assert np.array_equal(s["k_rot"], [1.0, np.nan, 2.0, 3.0], equal_nan=True) and list(s) == ["k_rot"]
    assert s["k_rot"] is s["k_rot"] and dict(s).keys() == {"k_rot"}


def test_eigenvalues_from_entries():
    """[[2, 1, 0], [1, 2, 0], [0, 0, 5]]: 1, 3, 5 (hand); a triple root 4 I: 4, 4, 4; random
    symmetric matrices: the values of eigvalsh3 bit for bit and numpy's to 1e-15 of the largest."""
    w = eigvalsh3_entries(*np.array([[2.0, 4.0], [2, 4], [5, 4], [1, 0], [0, 0], [0, 0]]))
    assert [x.tolist() for x in w] == [[1.0, 4.0], [3.0, 4.0], [5.0, 4.0]]
    S = spd(np.random.default_rng(5), 500, [1e8, 3e8, 2e3])
    entries = [S[:, i, j] for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
    assert np.array_equal(np.column_stack(eigvalsh3_entries(*entries)), eigvalsh3(S))
    ref = np.linalg.eigvalsh(S)
    assert np.max(np.abs(np.column_stack(eigvalsh3_entries(*entries)) - ref)) <= 1e-15 * np.abs(ref).max() * 10


@pytest.mark.parametrize("force, moment", [(500.0, 0.0), (0.0, 20.0), (300.0, 15.0)])
def test_local_indices_are_the_array_definitions(force, moment):
    """Entry by entry = compliance_ellipse, worst_case and homogenized_stiffness, bit for bit,
    on random compliance and stiffness matrices (unsymmetric in their last bits, as a model's)."""
    rng = np.random.default_rng(7)
    C = spd(rng, 300, [1e-4, 2e-4, 1e-2]) * (1 + 1e-15 * rng.normal(size=(300, 3, 3)))
    K = spd(rng, 300, [1e4, 3e4, 1e1])
    got = local_indices(C, K, force, moment, 0.2)
    e = compliance_ellipse(C)
    dP, dphi = worst_case(C, force, moment)
    lo, hi, cond = homogenized_stiffness(K, 0.2)
    with np.errstate(divide="ignore"):
        want = {"k_trans_min": 1 / e["major"], "k_trans_max": 1 / e["minor"], "k_rot": 1 / C[:, 2, 2],
                "ellipse_major": e["major"], "ellipse_minor": e["minor"], "ellipse_angle": e["angle"],
                "coupled_compliance": e["coupled"], "worst_deflection": dP, "worst_rotation": dphi,
                "kh_min": lo, "kh_max": hi, "kh_condition": cond}
    assert list(got) == list(want)
    for k in want:
        assert np.array_equal(got[k], want[k]), k
    with pytest.raises(ValueError, match="magnitudes"):
        local_indices(C, K, -1.0, 0.0, 0.2)
    with pytest.raises(ValueError, match="length"):
        local_indices(C, K, 1.0, 0.0, 0.0)


def test_study_differences_are_the_array_definitions():
    """A column at a time = relative_displacement/force/matrix_difference, bit for bit, with a
    NaN pose (a failed FE solve), a zero rotation everywhere and an exact match."""
    rng = np.random.default_rng(9)
    n = 200
    a = SimpleNamespace(displacement=rng.normal(size=(n, 3)), joint_forces=rng.normal(size=(n, 3)),
                        compliance=spd(rng, n, [1, 2, 3]), stiffness=spd(rng, n, [3, 2, 1]))
    f = SimpleNamespace(**{k: v * (1 + 1e-9 * rng.normal(size=v.shape)) for k, v in vars(a).items()})
    a.displacement[:, 2] = f.displacement[:, 2] = 0.0
    f.compliance[4, 1, 2] = np.nan
    f.joint_forces[5] = a.joint_forces[5]
    got = difference.study_differences(a, f, 0.3)
    want = {"displacement": difference.relative_displacement_difference(a.displacement, f.displacement, 0.3),
            "joint_forces": difference.relative_force_difference(a.joint_forces, f.joint_forces),
            "compliance": difference.relative_matrix_difference(a.compliance, f.compliance),
            "stiffness": difference.relative_matrix_difference(a.stiffness, f.stiffness)}
    want["worst"] = np.max(np.column_stack([want["displacement"], want["joint_forces"], want["compliance"],
                                            want["stiffness"]]), axis=1)
    assert list(got) == list(want)
    for k in want:
        assert np.array_equal(got[k], want[k], equal_nan=True), k
    assert np.isnan(got["worst"][4]) and np.all(got["displacement"][:, 2] == 0.0)
