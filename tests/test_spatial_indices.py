"""The local stiffness indices of a spatial machine (analytic/spatial/indices.py, worst_case.py)
and their dispatch in the studies: closed forms by hand, the certified worst case against an
independent multi-start optimization over the wrenches, the cubic hexapod's closed form, both
models on the shipped machines."""
from __future__ import annotations

import math

import numpy as np
import pytest

from analytic.spatial.indices import LOCAL, ellipsoids, homogenized_stiffness, local_indices
from analytic.spatial.worst_case import max_affine_norm, worst_deflection_rotation
from compare import load_case
from conftest import ROOT

SPATIAL = ["6ups-cubic.yaml", "6ups-gough.yaml", "6pus-hexaglide.yaml", "6rus.yaml"]
TT, TR, RT, RR = ((slice(0, 3), slice(0, 3)), (slice(0, 3), slice(3, 6)), (slice(3, 6), slice(0, 3)),
                  (slice(3, 6), slice(3, 6)))
"""The blocks C_tt, C_tr, C_rt, C_rr of a 6 x 6 compliance."""


def rotation(rx: float, ry: float, rz: float) -> np.ndarray:
    """Rz Ry Rx, written out."""
    cx, sx, cy, sy, cz, sz = math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry), math.cos(rz), math.sin(rz)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def test_a_diagonal_compliance_gives_its_entries_as_semi_axes_along_the_ground_axes():
    """C = diag(c): the ellipsoids' semi-axes are the entries, largest first, along the axes;
    k_trans_min = 1 / max(c_x, c_y, c_z), the held stiffness the same (nothing couples)."""
    c = np.array([2e-8, 5e-8, 1e-8, 3e-7, 1e-7, 2e-7])
    C = np.diag(c)[None]
    found = ellipsoids(C)
    axes, directions = found["translational"]
    assert np.allclose(axes[0], [5e-8, 2e-8, 1e-8], rtol=1e-15)
    assert np.allclose(directions[0], np.eye(3)[:, [1, 0, 2]])
    axes, directions = found["rotational"]
    assert np.allclose(axes[0], [3e-7, 2e-7, 1e-7], rtol=1e-15)
    assert np.allclose(directions[0], np.eye(3)[:, [0, 2, 1]])
    v = local_indices(C, np.diag(1 / c)[None], 100.0, 0.0, 0.5)
    assert v["k_trans_min"][0] == pytest.approx(2e7, rel=1e-14) and v["k_trans_max"][0] == pytest.approx(1e8, rel=1e-14)
    assert v["k_trans_held_min"][0] == pytest.approx(2e7, rel=1e-14)
    assert v["k_rot_min"][0] == pytest.approx(1 / 3e-7, rel=1e-14)
    assert v["k_rot_max"][0] == pytest.approx(1e7, rel=1e-14)
    assert v["coupled_compliance"][0] == 0.0
    assert v["worst_deflection"][0] == pytest.approx(100.0 * 5e-8, rel=1e-14)  # F times the major semi-axis


def test_rotated_blocks_turn_the_ellipsoid_axes_with_them():
    """C_tt = R diag(a) R^T, C_rr = R2 diag(b) R2^T: the semi-axes are a and b (largest first),
    the directions R's and R2's columns (each up to its sign: its largest component positive)."""
    R, R2 = rotation(0.3, -0.7, 1.1), rotation(-1.2, 0.4, 2.5)
    a, b = np.array([4e-8, 3e-8, 1e-9]), np.array([7e-7, 2e-7, 5e-8])
    C = np.zeros((1, 6, 6))
    C[0, :3, :3], C[0, 3:, 3:] = R @ np.diag(a) @ R.T, R2 @ np.diag(b) @ R2.T
    for kind, Q, s in (("translational", R, a), ("rotational", R2, b)):
        axes, directions = ellipsoids(C)[kind]
        assert np.allclose(axes[0], s, rtol=1e-12)
        for j in range(3):
            expected = Q[:, j] * np.sign(Q[np.argmax(np.abs(Q[:, j])), j])
            assert np.allclose(directions[0][:, j], expected, atol=1e-12)


def test_free_held_coupled_and_homogenized_stiffness_of_a_coupled_k_by_hand():
    """K couples x and ry only: [[a, b], [b, c]] in (x, ry), diagonal elsewhere.  By hand:
    C_xx = c / (ac - b^2), so the free stiffness along x is a - b^2 / c, the held one a, the
    free rotational one about y c - b^2 / a; coupled = C_xx - 1/a = b^2 / (a (ac - b^2)); K_h's
    (x, ry) block [[a, b/L], [b/L, c/L^2]] has eigenvalues m +/- sqrt(((a - c/L^2)/2)^2 + (b/L)^2)."""
    a, b, c, L = 3e7, 2e6, 1e6, 0.5
    K = np.diag([a, 5e7, 4e7, 2e6, c, 3e6])
    K[0, 4] = K[4, 0] = b
    C = np.linalg.inv(K)[None]
    v = local_indices(C, K[None], 0.0, 0.0, L)
    assert v["k_trans_min"][0] == pytest.approx(a - b * b / c, rel=1e-12)
    assert v["k_trans_max"][0] == pytest.approx(5e7, rel=1e-12)
    assert v["k_trans_held_min"][0] == pytest.approx(a, rel=1e-12)
    assert v["k_rot_min"][0] == pytest.approx(c - b * b / a, rel=1e-12)
    assert v["k_rot_held_min"][0] == pytest.approx(c, rel=1e-12) and v["k_rot_held_max"][0] == pytest.approx(3e6)
    assert v["coupled_compliance"][0] == pytest.approx(b * b / (a * (a * c - b * b)), rel=1e-9)
    mean, half = 0.5 * (a + c / L**2), math.hypot(0.5 * (a - c / L**2), b / L)
    kh_min, kh_max, kh_cond = homogenized_stiffness(K[None], L)
    assert kh_min[0] == pytest.approx(mean - half, rel=1e-12)
    assert kh_max[0] == pytest.approx(5e7, rel=1e-12)  # K_yy is the largest
    assert kh_cond[0] == pytest.approx(5e7 / (mean - half), rel=1e-12)
    assert v["kh_min"][0] == kh_min[0] and v["worst_deflection"][0] == 0.0  # a spec of no load


def random_compliance(rng, n: int) -> np.ndarray:
    """n symmetric positive definite 6 x 6 with m/N, rad/N and rad/(N m) of a machine's size."""
    s = np.array([1e-8, 1e-8, 1e-8, 1e-7, 1e-7, 1e-7]) ** 0.5
    X = rng.normal(size=(n, 6, 6))
    return s[:, None] * (X @ np.swapaxes(X, 1, 2) + 0.1 * np.eye(6)) * s[None, :]


def test_worst_case_closed_forms_are_the_largest_singular_values():
    """M = 0: F sigma_max(C_tt) and F sigma_max(C_rt); F = 0: M sigma_max(C_tr), M sigma_max(C_rr)
    (numpy's SVD), said to be closed forms."""
    C = random_compliance(np.random.default_rng(3), 4)
    for F, M in ((250.0, 0.0), (0.0, 30.0)):
        deflection, rot = worst_deflection_rotation(C, F, M)
        assert deflection.method == rot.method == "closed form"
        for i in range(4):
            tt, tr, rt, rr = (np.linalg.norm(C[i][block], 2) for block in (TT, TR, RT, RR))
            assert deflection.value[i] == pytest.approx(F * tt + M * tr, rel=1e-13)
            assert rot.value[i] == pytest.approx(F * rt + M * rr, rel=1e-13)


def test_worst_case_of_isotropic_blocks_is_f_a_plus_m_b():
    """C_tt = a I, C_tr = b R (R a rotation): |a f + b R m| is largest with R m along f,
    F a + M |b| -- by hand; the certified value meets it."""
    a, b = 2e-8, -3e-9
    A = np.eye(3)[None] * a
    B = b * rotation(0.4, 1.0, -0.2)[None]
    found = max_affine_norm(A, B, 400.0, 25.0)
    assert found.method == "certified maximum" and found.certified[0]
    assert found.value[0] == pytest.approx(400.0 * a + 25.0 * abs(b), rel=1e-12)


def symmetric_compliance() -> np.ndarray:
    """A hexapod-like C at a symmetric pose: C_tt = diag(a, a, c), C_tr couples x with ry and y
    with rx (C_x,ry = -C_y,rx), C_rr = diag(d, d, e): double eigenvalues everywhere."""
    C = np.diag([1e-8, 1e-8, 2e-9, 3e-8, 3e-8, 6e-8])
    C[0, 4] = C[4, 0] = -6e-9
    C[1, 3] = C[3, 1] = 6e-9
    return C[None]


def independent_worst(A: np.ndarray, B: np.ndarray, F: float, M: float, rng) -> float:
    """max |A f + B m| over |f| = F, |m| = M by scipy's BFGS from 24 random starts over the two
    directions' spherical angles, with the gradient by the chain rule (the wrench itself, not the
    dual form the code uses)."""
    from scipy.optimize import minimize

    scale = F * np.abs(A).max() + M * np.abs(B).max()
    a, b = F * A / scale, M * B / scale

    def unit(t, p):  # the direction and its derivatives in t and p
        st, ct, sp, cp = math.sin(t), math.cos(t), math.sin(p), math.cos(p)
        return (np.array([st * cp, st * sp, ct]), np.array([ct * cp, ct * sp, -st]), np.array([-st * sp, st * cp, 0.0]))

    def minus(x):
        (u, ut, up), (v, vt, vp) = unit(x[0], x[1]), unit(x[2], x[3])
        r = a @ u + b @ v
        size = np.linalg.norm(r)
        g = r / size
        return -size, -np.array([g @ a @ ut, g @ a @ up, g @ b @ vt, g @ b @ vp])

    best = max(-minimize(minus, x0, jac=True, method="BFGS", options={"gtol": 1e-13}).fun
               for x0 in rng.uniform(0.0, 2 * math.pi, size=(24, 4)))
    return best * scale


@pytest.mark.parametrize("which", ["random", "symmetric"])
def test_certified_worst_case_meets_an_independent_multistart_optimization(which):
    """For random C and a symmetric pose's C (double eigenvalues), the certified worst deflection
    and rotation: certified (upper bound within 1e-9), attained (the wrench rebuilt from the
    returned direction d, f = F A^T d / |A^T d|, m = M B^T d / |B^T d|, gives it), at least the
    best of 24 BFGS starts over the wrenches and within 1e-9 of it."""
    rng = np.random.default_rng(11)
    C = random_compliance(rng, 2) if which == "random" else symmetric_compliance()
    F, M = 300.0, 40.0
    blocks = ((C[:, :3, :3], C[:, :3, 3:]), (C[:, 3:, :3], C[:, 3:, 3:]))
    for worst, (A, B) in zip(worst_deflection_rotation(C, F, M), blocks):
        assert worst.method == "certified maximum" and worst.certified.all()
        assert np.all(worst.value <= worst.upper * (1 + 1e-15))
        assert np.all(worst.upper - worst.value <= 1e-9 * worst.upper)
        for i in range(len(C)):
            d = worst.direction[i]
            f, m = F * A[i].T @ d / np.linalg.norm(A[i].T @ d), M * B[i].T @ d / np.linalg.norm(B[i].T @ d)
            assert np.linalg.norm(A[i] @ f + B[i] @ m) == pytest.approx(worst.value[i], rel=1e-12)
            other = independent_worst(A[i], B[i], F, M, rng)
            assert worst.value[i] >= other * (1 - 1e-12)
            assert worst.value[i] <= other * (1 + 1e-9)


def test_the_cubic_hexapod_is_isotropic_in_translation_at_the_cube_centre():
    """cases/machines/6ups-cubic.yaml at the cube centre, K = k diag(2, 2, 2, L^2/2, L^2/2, 2 L^2)
    (Geng & Haynes 1994; k of the drive and tube in series, as in test_spatial_machines.py): both
    models give k_trans_min = k_trans_max = 2k, k_rot_min = k L^2/2, k_rot_max = 2 k L^2, no
    coupling, the worst deflection |f| / (2k) and rotation |m| / (k L^2 / 2) under the wrench's
    magnitudes (C is diagonal by blocks: the worst force and moment act apart)."""
    from compare.studies import indices as stiffness_indices
    from compare.studies.pose import run_case
    from compare.studies.report import build_report

    case = load_case(ROOT / "cases" / "machines" / "6ups-cubic.yaml")
    d, t, E, k_drive, edge, length = 0.04, 0.004, 210e9, 2e7, 0.5, 0.675
    k = 1.0 / (1.0 / k_drive + length / (E * math.pi / 4 * (d**2 - (d - 2 * t) ** 2)))
    report = build_report(run_case(case, views=False))
    F, M = np.linalg.norm(case.wrench[:3]), np.linalg.norm(case.wrench[3:])
    expected = {"k_trans_min": 2 * k, "k_trans_max": 2 * k, "k_trans_held_min": 2 * k, "k_rot_min": k * edge**2 / 2,
                "k_rot_max": 2 * k * edge**2, "worst_deflection": F / (2 * k), "worst_rotation": M / (k * edge**2 / 2)}
    for model in ("analytic", "fem"):
        for name, value in expected.items():
            assert report["indices"][name][model] == pytest.approx(value, rel=1e-9), (model, name)
        assert report["indices"]["coupled_compliance"][model] <= 1e-12 / (2 * k)
    assert set(stiffness_indices.spec_dict(case)) >= {"worst_case_method"}


@pytest.mark.parametrize("name", SPATIAL)
def test_both_models_give_the_same_indices_on_the_shipped_machines(name):
    """Each shipped spatial machine's pose report: every index of analytic.spatial.indices.LOCAL,
    finite, FE = analytic to 1e-9, and the compliance ellipsoids of both models (unit axes)."""
    from compare.studies.pose import run_case
    from compare.studies.report import build_report

    report = build_report(run_case(load_case(ROOT / "cases" / "machines" / name), views=False))
    assert list(report["indices"]) == list(LOCAL)
    for entry in report["indices"].values():
        assert math.isfinite(entry["analytic"]) and math.isfinite(entry["fem"])
        assert entry["relative_difference"] <= 1e-9
    for model in ("analytic", "fem"):
        for kind in ("translational", "rotational"):
            axes = np.array(report["compliance_ellipsoids"][model][kind]["axes"])
            assert np.allclose(axes @ axes.T, np.eye(3), atol=1e-12)


def test_planar_indices_refuse_a_six_by_six():
    """analytic.indices.local_indices read a (1, 6, 6) C as four 3 x 3 poses; it now refuses it."""
    from analytic.indices import local_indices as planar

    C = random_compliance(np.random.default_rng(0), 1)
    with pytest.raises(ValueError, match="spatial"):
        planar(C, np.linalg.inv(C), 1.0, 1.0, 0.5)


def test_a_spatial_path_gets_spatial_indices_at_each_point(tmp_path):
    """A trajectory of listed poses of the Gough-Stewart platform: the indices per point are
    analytic.spatial.indices' (the planar formula gave 4 values per point and failed), the
    global extremes sit at a whole pose of six, the spec's moment and max_rotation_deg and
    indices.length_scale (0.3 m) are read in SI, the spec line says |m| and |(rx, ry, rz)|."""
    import yaml

    from compare.studies import indices as stiffness_indices
    from compare.studies.sweep import run_sweep

    data = yaml.safe_load((ROOT / "cases" / "machines" / "6ups-gough.yaml").read_text())
    del data["pose"]
    data["trajectory"] = {"poses": [{"x": 0.0, "y": 0.0, "z": z, "rx_deg": 0.0, "ry_deg": r, "rz_deg": 0.0}
                                    for z, r in ((0.6, 0.0), (0.62, 2.0), (0.64, -1.0))]}
    data["spec"] = {"force": 500.0, "moment": 20.0, "max_rotation_deg": 2.0e-4}
    data["indices"] = {"length_scale": 0.3}
    path = tmp_path / "path.yaml"
    path.write_text(yaml.safe_dump(data))
    case = load_case(path)
    result = run_sweep(case, progress=False)
    local = stiffness_indices.sweep_local(result)
    expected = local_indices(result.analytic.compliance, result.analytic.stiffness, 500.0, 20.0, 0.3)
    for name in LOCAL:
        assert local["analytic"][name].shape == (3,)
        assert np.array_equal(local["analytic"][name], expected[name])
    found = stiffness_indices.global_indices(result, local)
    assert len(found["min_k_trans_min"]["at"]) == 6
    spec = stiffness_indices.spec_dict(case)
    assert spec["max_rotation"] == pytest.approx(math.radians(2.0e-4), rel=1e-15) and spec["moment"] == 20.0
    assert spec["length_scale"] == 0.3 and spec["length_scale_source"] == "indices.length_scale"
    line = stiffness_indices.spec_line(spec)
    assert "|m| <= 20 N m" in line and "|(rx, ry, rz)| <= 0.0002 deg" in line and "certified" in line
    within = stiffness_indices.within_spec(case, local["analytic"])
    assert np.array_equal(within, local["analytic"]["worst_rotation"] <= math.radians(2.0e-4))


def test_a_worst_case_whose_bounds_do_not_meet_is_left_unknown(monkeypatch):
    """With the bisection and the ascent cut to one step the bounds stay apart: the worst cases
    are NaN in local_indices (never the attained value passed off as the maximum), the rest kept."""
    import analytic.spatial.worst_case as worst_case

    monkeypatch.setattr(worst_case, "STEPS", 1)
    monkeypatch.setattr(worst_case, "ASCENT", 0)
    C = random_compliance(np.random.default_rng(5), 3)
    found = worst_case.worst_deflection_rotation(C, 300.0, 40.0)[0]
    assert not found.certified.any() and np.all(found.upper > found.value)
    v = local_indices(C, np.linalg.inv(C), 300.0, 40.0, 0.5)
    assert np.isnan(v["worst_deflection"]).all() and np.isnan(v["worst_rotation"]).all()
    assert np.isfinite(v["k_trans_min"]).all()
