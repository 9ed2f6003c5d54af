"""Stiffness indices (issue "Stiffness indices a machine designer reads"): the local indices on
hand-made compliance matrices with closed-form answers, the worst-case deflection against an
independent numerical maximization, the largest regular workspace on maps with a known
answer, global indices that do not depend on the order of the points, and both models'
indices side by side on the bundled maps."""
from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from analytic.indices import compliance_ellipse, homogenized_stiffness, local_indices, worst_case
from compare.casefiles.case import Spec, load_case
from compare.studies.indices import global_indices
from compare.studies.regular_workspace import grid_of, largest_regions
from compare.studies.sweep import run_sweep
from conftest import CASES
from inprocess import run_main
from test_cli import run_cli


def rot(t: float) -> np.ndarray:
    return np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])


def hand_C(a: float, b: float, theta: float, c, C_pp: float) -> np.ndarray:
    """C with C_tt = R(theta) diag(a, b) R(theta)^T, the coupling c and C_phiphi."""
    C = np.zeros((1, 3, 3))
    C[0, :2, :2] = rot(theta) @ np.diag([a, b]) @ rot(theta).T
    C[0, :2, 2] = C[0, 2, :2] = c
    C[0, 2, 2] = C_pp
    return C


def test_ellipse_of_a_hand_made_compliance():
    """Semi-axes a, b along theta; the coupled part |c|^2 / C_pp along c; the rotation-held
    ellipse with c along the major axis: a - |c|^2 / C_pp, b."""
    a, b, theta, C_pp = 3e-9, 1e-9, 0.4, 2e-6
    c = 1e-9 * np.array([math.cos(theta), math.sin(theta)])  # along the major axis
    e = compliance_ellipse(hand_C(a, b, theta, c, C_pp))
    assert e["major"][0] == pytest.approx(a, rel=1e-12) and e["minor"][0] == pytest.approx(b, rel=1e-12)
    assert e["angle"][0] == pytest.approx(theta, abs=1e-12)
    assert e["coupled"][0] == pytest.approx(1e-18 / C_pp, rel=1e-12)
    assert e["coupled_angle"][0] == pytest.approx(theta, abs=1e-12)
    assert e["held_major"][0] == pytest.approx(a - 1e-18 / C_pp, rel=1e-12)
    assert e["held_minor"][0] == pytest.approx(b, rel=1e-12)
    # the major axis direction is reported in (-pi/2, pi/2]
    e = compliance_ellipse(hand_C(a, b, theta + math.pi, c, C_pp))
    assert e["angle"][0] == pytest.approx(theta, abs=1e-12)
    values = local_indices(hand_C(a, b, theta, c, C_pp), np.diag([4.0, 5.0, 6.0])[None], 0.0, 0.0, 0.5)
    assert values["k_trans_min"][0] == pytest.approx(1 / a) and values["k_trans_max"][0] == pytest.approx(1 / b)
    assert values["k_rot"][0] == pytest.approx(1 / C_pp)


def test_homogenized_stiffness_of_a_diagonal_K():
    """K = diag(k1, k2, k3): K_h = diag(k1, k2, k3 / L^2)."""
    lo, hi, cond = homogenized_stiffness(np.diag([4e8, 9e8, 2e6])[None], 0.1)
    assert (lo[0], hi[0]) == pytest.approx((2e8, 9e8))
    assert cond[0] == pytest.approx(4.5)


def test_worst_case_closed_forms():
    """Isotropic C_tt = a I: the worst |dP| puts the force along c, a F + |c| M; no coupling:
    F times the largest semi-axis; no force: M |c|; the rotation F |c| + M C_pp always."""
    c = np.array([3e-10, -4e-10])
    dP, dphi = worst_case(hand_C(2e-9, 2e-9, 0.0, c, 1e-6), 300.0, 20.0)
    assert dP[0] == pytest.approx(2e-9 * 300 + 5e-10 * 20, rel=1e-12)
    assert dphi[0] == pytest.approx(300 * 5e-10 + 20 * 1e-6, rel=1e-12)
    dP, _ = worst_case(hand_C(2e-9, 7e-10, 1.1, [0.0, 0.0], 1e-6), 300.0, 20.0)
    assert dP[0] == pytest.approx(2e-9 * 300, rel=1e-12)
    dP, _ = worst_case(hand_C(2e-9, 7e-10, 1.1, c, 1e-6), 0.0, 20.0)
    assert dP[0] == pytest.approx(5e-10 * 20, rel=1e-12)


def test_worst_case_deflection_against_a_numerical_maximum():
    """Random positive definite C: the closed form (quartic roots) against a dense sweep of the
    force direction at both extreme moments, refined by golden-section search -- independent
    numerics; the maximum over the whole set |f| <= F, |m| <= M is on its boundary (convexity),
    checked against random interior wrenches."""
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(3)
    L = rng.normal(size=(40, 3, 3))
    C = (L @ np.swapaxes(L, 1, 2) + 0.05 * np.eye(3)) * 1e-8
    F, M = 400.0, 30.0
    dP, _ = worst_case(C, F, M)
    for k in range(len(C)):
        A, c = C[k, :2, :2], C[k, :2, 2]

        def minus(t, m):
            return -np.hypot(*(A @ (F * np.array([math.cos(t), math.sin(t)])) + c * m))

        best = 0.0
        t = np.linspace(0, 2 * math.pi, 721)
        for m in (-M, M):
            i = int(np.argmin([minus(v, m) for v in t]))
            res = minimize_scalar(minus, bracket=(t[i - 1], t[i], t[(i + 1) % len(t)]), args=(m,), tol=1e-12)
            best = max(best, -res.fun)
        assert dP[k] == pytest.approx(best, rel=1e-9)
        f = rng.uniform(-1, 1, (200, 2))
        f = F * f / np.maximum(np.hypot(*f.T), 1.0)[:, None]
        m = rng.uniform(-M, M, 200)
        inner = np.hypot(*(f @ A.T + m[:, None] * c).T)
        assert inner.max() <= dP[k] * (1 + 1e-12)


def test_largest_disc_and_square_of_a_disc_shaped_map():
    """A valid disc of radius R: the largest circle is it, the largest square is inscribed in it
    (side R sqrt 2), to the reported tolerance; the grid alone is within a grid step."""
    y, z = np.linspace(-1.0, 1.0, 61), np.linspace(-0.9, 1.1, 61)
    centre, R = np.array([0.07, 0.23]), 0.61
    inside = lambda p: np.hypot(p[:, 0] - centre[0], p[:, 1] - centre[1]) <= R
    Y, Z = np.meshgrid(y, z, indexing="ij")
    valid = inside(np.column_stack([Y.ravel(), Z.ravel()])).reshape(Y.shape)
    out = largest_regions(y, z, valid, inside)
    tol = out["resolution"]["size_tolerance"]
    assert out["circle"].size == pytest.approx(R, abs=2 * tol)
    assert out["circle"].size <= R
    assert out["square"].size == pytest.approx(R * math.sqrt(2), abs=4 * tol)
    assert np.hypot(*(np.array(out["circle"].centre) - centre)) < 2 * tol + 1e-3
    step = y[1] - y[0]
    grid = largest_regions(y, z, valid)
    assert R - 2 * step <= grid["circle"].size <= R


def test_largest_square_and_disc_of_a_rectangular_map():
    """A valid rectangle w x h (w < h): the largest square has side w, the largest circle radius w / 2."""
    y, z = np.linspace(-1.0, 1.0, 51), np.linspace(-1.0, 1.0, 41)
    lo, hi = np.array([-0.33, -0.52]), np.array([0.41, 0.71])
    inside = lambda p: np.all((p >= lo) & (p <= hi), axis=1)
    Y, Z = np.meshgrid(y, z, indexing="ij")
    valid = inside(np.column_stack([Y.ravel(), Z.ravel()])).reshape(Y.shape)
    out = largest_regions(y, z, valid, inside)
    tol = out["resolution"]["size_tolerance"]
    w = hi[0] - lo[0]
    assert out["square"].size == pytest.approx(w, abs=3 * tol)
    assert out["circle"].size == pytest.approx(w / 2, abs=2 * tol)
    # the square found lies inside the region
    c, s = np.array(out["square"].centre), out["square"].size
    assert np.all(c - s / 2 >= lo - 1e-12) and np.all(c + s / 2 <= hi + 1e-12)


def test_regions_stay_inside_the_map_and_vanish_without_valid_points():
    y = z = np.linspace(0.0, 1.0, 21)
    everywhere = lambda p: np.ones(len(p), dtype=bool)
    out = largest_regions(y, z, np.ones((21, 21), dtype=bool), everywhere)
    assert out["square"].size == pytest.approx(1.0, abs=3 * out["resolution"]["size_tolerance"])
    assert out["circle"].size == pytest.approx(0.5, abs=2 * out["resolution"]["size_tolerance"])
    none = largest_regions(y, z, np.zeros((21, 21), dtype=bool), lambda p: np.zeros(len(p), dtype=bool))
    assert none["circle"].size == 0.0 and none["square"].size == 0.0


def test_regions_and_global_indices_do_not_depend_on_the_point_order():
    rng = np.random.default_rng(8)
    y, z = np.linspace(-1, 1, 31), np.linspace(-1, 1, 25)
    Y, Z = np.meshgrid(y, z, indexing="ij")
    points = np.column_stack([Y.ravel(), Z.ravel()])
    valid = np.hypot(points[:, 0] - 0.1, points[:, 1]) < 0.7
    perm = rng.permutation(len(points))
    a = largest_regions(*grid_of(points, valid))
    b = largest_regions(*grid_of(points[perm], valid[perm]))
    assert a["circle"] == b["circle"] and a["square"] == b["square"]

    values = {name: rng.uniform(1, 2, len(points)) for name in ("k_trans_min", "k_trans_max", "k_rot",
              "ellipse_major", "ellipse_minor", "coupled_compliance", "worst_deflection", "worst_rotation",
              "kh_min", "kh_max", "kh_condition", "ellipse_angle")}
    values["k_trans_min"][:5] = 0.5  # ties at the minimum: the first in (y, z) order is reported
    case = SimpleNamespace(spec=Spec(1.0, 0.0, 1.5, None), wrench=np.zeros(3))
    poses = np.column_stack([points, np.zeros(len(points))])

    def study(order):
        result = SimpleNamespace(poses=poses[order], valid=valid[order], case=case)
        local = {"analytic": {k: v[order] for k, v in values.items()}, "fem": {k: v[order] * (1 + 1e-12) for k, v in
                                                                           values.items()}}
        return global_indices(result, local)

    first, second = study(np.arange(len(points))), study(perm)
    assert json.dumps(first, sort_keys=True) == json.dumps(second, sort_keys=True)
    assert first["fraction_within_spec"]["analytic"] == pytest.approx(
        np.mean(values["worst_deflection"][valid] <= 1.5))


@pytest.mark.slow  # three workspace maps through the CLI, ~10 s: CI runs it with the slow tests
def test_fem_and_analytic_indices_agree_on_the_bundled_maps():
    """Both models' global indices on the paper-equivalent maps: 1e-9 relative (to the index's
    scale over the map); the regular workspace the same for both."""
    for name in ("workspace.yaml", "machines/3rrr_workspace.yaml", "machines/3prr_workspace.yaml"):
        proc = run_cli(f"cases/{name}", "--format", "json")
        assert proc.returncode == 0, proc.stderr
        s = json.loads(proc.stdout)
        rel = [e["relative_difference"] for e in s["indices"].values() if e.get("relative_difference") is not None]
        assert rel and max(rel) < 1e-9, name
        rw = s["regular_workspace"]
        tol = rw["resolution"]["size_tolerance"]
        assert rw["circle"]["fem"] == pytest.approx(rw["circle"]["radius"], abs=tol)
        assert rw["square"]["fem"] == pytest.approx(rw["square"]["side"], abs=tol)


def test_singular_stripe_drives_the_translational_stiffness_to_zero_from_both_sides():
    """cases/workspace_singular.yaml: near y = -0.28 m the lines of action meet (cond(A) -> inf);
    the smaller translational stiffness (rotation free) falls by orders of magnitude towards
    the stripe from both sides, in both models."""
    case = load_case(CASES / "workspace_singular.yaml")
    sweep = run_sweep(case, progress=False)
    from compare.studies.indices import sweep_local

    local = sweep_local(sweep)
    y = sweep.poses[:, 0]
    row = np.isclose(sweep.poses[:, 1], 0.3)
    for model in ("analytic", "fem"):
        k = local[model]["k_trans_min"]
        left = row & (y < -0.285) & np.isfinite(k)
        right = row & (y > -0.275) & np.isfinite(k)
        far = np.nanmax(k[row])
        on = row & np.isclose(y, -0.28)
        assert k[on][0] < 1e-6 * far  # the grid point on the stripe: 2.5e2 against 1e9 N/m
        # nearest valid points on each side of the stripe, against the map's stiffest
        assert k[left][np.argmax(y[left])] < 1e-2 * far
        assert k[right][np.argmin(y[right])] < 1e-2 * far
        # and it rises away from the stripe on both sides
        assert k[left][np.argmin(y[left])] > 5 * k[left][np.argmax(y[left])]
        assert k[right][np.argmax(y[right])] > 5 * k[right][np.argmin(y[right])]


def test_deflection_within_a_limit_equals_the_closed_form():
    """The bounds that decide most poses give the closed form's verdict (random C, limits near
    the worst case so that every branch is taken)."""
    from analytic.indices import deflection_within

    rng = np.random.default_rng(9)
    L = rng.normal(size=(3000, 3, 3))
    C = (L @ np.swapaxes(L, 1, 2) + 0.02 * np.eye(3)) * 1e-8
    for F, M in ((400.0, 30.0), (400.0, 0.0), (0.0, 30.0)):
        exact = worst_case(C, F, M)[0]
        limit = float(np.median(exact))
        assert np.array_equal(deflection_within(C, F, M, limit), exact <= limit)
        assert np.array_equal(deflection_within(C, F, M, 0.5 * limit), exact <= 0.5 * limit)


def test_corner_limited_regions_and_a_reflex_corner():
    """A square valid box (both directions limit the shapes: the centre must move diagonally):
    circle 0.15, square 0.30.  An L-shaped region, [0, 0.6] x [0, 0.2] with [0, 0.2] x [0, 0.6]:
    the largest circle touches the outer edges y = 0, z = 0 and the reflex corner (0.2, 0.2), so
    r = sqrt(2) (0.2 - r); the corner pokes into the circle by no more than the fine sampling."""
    y = z = np.linspace(-0.5, 0.5, 51)
    Y, Z = np.meshgrid(y, z, indexing="ij")
    P = np.column_stack([Y.ravel(), Z.ravel()])
    lo, hi = np.array([0.007, 0.003]), np.array([0.307, 0.303])
    inside = lambda p: np.all((p >= lo) & (p <= hi), axis=1)
    out = largest_regions(y, z, inside(P).reshape(Y.shape), inside)
    tol = out["resolution"]["size_tolerance"]
    assert out["circle"].size == pytest.approx(0.15, abs=tol)
    assert out["square"].size == pytest.approx(0.30, abs=2 * tol)
    L_in = lambda p: (np.all((p >= 0.0) & (p <= [0.6, 0.2]), axis=1) | np.all((p >= 0.0) & (p <= [0.2, 0.6]), axis=1))
    y = z = np.linspace(-0.1, 0.7, 41)
    Y, Z = np.meshgrid(y, z, indexing="ij")
    P = np.column_stack([Y.ravel(), Z.ravel()])
    out = largest_regions(y, z, L_in(P).reshape(Y.shape), L_in)
    r_true = 0.2 * np.sqrt(2) / (1 + np.sqrt(2))
    tol = out["resolution"]["size_tolerance"]
    assert out["circle"].size == pytest.approx(r_true, abs=tol)
    c, r = np.array(out["circle"].centre), out["circle"].size
    assert np.hypot(*(c - 0.2)) >= r - out["resolution"]["sampling"] / 8   # the corner barely inside, if at all


def test_pose_csv_carries_the_local_indices_of_both_models():
    rows = run_main("cases/case1.yaml", "--format", "csv").stdout.splitlines()
    assert rows[0] == "case,model,quantity,value,unit"
    found = {tuple(r.split(",")[1:3]) for r in rows[1:]}
    for model in ("analytic", "fem"):
        for index in ("k_trans_min", "worst_deflection", "kh_condition"):
            assert (model, index) in found
