"""C and K near a parallel singularity, against a 60-digit model (tests/mp_reference.py).

cond(C) ~ cond(A)^2, so K = inv(C) loses twice the digits A does: at cond(A) = 4e4 the old
K was 9 % off, at 1.5e5 430 %.  The analytic model now computes K = A S^-1 A^T and evaluates B
and C again in long double where cond(A) > 1e3; the FE model condenses its stiffness onto P.
References: mpmath at 60 digits from the same float inputs (an exact computation of the same
model), and the poses walk up to the refusal limit cond(A) = 1e6.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analytic import RobotParameters, analyze, inverse_kinematics
from analytic.geometry import LinearLaw
from analytic.precision import EXTENDED
from analytic.statics import force_matrix, pose_conditions
from compare.casefiles.case import FemOptions
from compare.models.paper_fem import analyze_fem, analyze_fem_batch
from mp_reference import analytic_reference, to_float_matrix


def singular_y(params, z: float, phi: float, branch: str, lo: float, hi: float) -> float:
    """y where det A = 0 on the line (z, phi), by bisection on the sign of det A."""
    def det(y):
        return float(np.linalg.det(force_matrix(inverse_kinematics(params, [y, z, phi], branch))[0]))
    d_lo = det(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if np.sign(det(mid)) == np.sign(d_lo):
            lo = mid
        else:
            hi = mid
    return lo


def relative_to_largest(value, reference) -> float:
    reference = np.asarray(reference)
    return float(np.max(np.abs(np.asarray(value) - reference)) / np.max(np.abs(reference)))


# (parameters, branch, z, phi, bracket of the singular y): Example 1's machine on two branches,
# and a machine with unequal chains and another platform
MACHINES = [
    (RobotParameters(), "--", 0.30, 0.0, (-0.395, -0.385)),
    (RobotParameters(), "+-", 0.10, 0.0, (0.32, 0.34)),
    (RobotParameters(b1=0.9, b2=0.75, h1=0.12, h2=0.08, area=LinearLaw(0.003, 0.002), k_tor=(2e4, 3e4, 5e4)),
     "--", 0.20, 0.2, None),
]


def _machine_singular_line(params, branch, z, phi, bracket):
    if bracket is None:  # find a sign change of det A along y first
        ys = np.linspace(-0.6, 0.6, 2401)
        config = inverse_kinematics(params, np.column_stack([ys, np.full_like(ys, z), np.full_like(ys, phi)]),
                                    branch, strict=False)
        with np.errstate(invalid="ignore"):
            d = np.linalg.det(force_matrix(config))
        k = np.flatnonzero(np.isfinite(d[:-1]) & np.isfinite(d[1:]) & (np.sign(d[:-1]) != np.sign(d[1:])))[0]
        bracket = (ys[k], ys[k + 1])
    return singular_y(params, z, phi, branch, *bracket)


@pytest.mark.skipif(not EXTENDED, reason="numpy.longdouble is plain double on this platform")
@pytest.mark.parametrize("machine", range(len(MACHINES)))
def test_analytic_C_and_K_to_1e12_walking_to_the_limit(machine):
    params, branch, z, phi, bracket = MACHINES[machine]
    y0 = _machine_singular_line(params, branch, z, phi, bracket)
    checked = []
    for offset in np.geomspace(3e-2, 1e-7, 12):
        for side in (+1, -1):
            pose = [y0 + side * offset, z, phi]
            _, cond = pose_conditions(params, [pose], branch)
            if not cond[0] <= 1e6:
                continue
            result = analyze(params, pose, [500.0, -300.0, 20.0], branch)
            _, C_ref, K_ref = analytic_reference(params, pose, branch)
            C_ref, K_ref = to_float_matrix(C_ref), to_float_matrix(K_ref)
            assert relative_to_largest(result.compliance[0], C_ref) < 1e-12, (offset, cond)
            assert relative_to_largest(result.stiffness[0], K_ref) < 1e-12, (offset, cond)
            d_ref = np.array(C_ref) @ [500.0, -300.0, 20.0]
            assert np.max(np.abs(result.displacement[0] - d_ref)) < 1e-12 * np.max(np.abs(d_ref))
            checked.append(cond[0])
    assert max(checked) > 3e5  # the walk really reached the limit


def test_K_is_exact_even_without_extended_precision():
    """K = A S^-1 A^T needs no extra digits: at cond(A) ~ 4e5 it matches 60 digits to 1e-14."""
    params = RobotParameters()
    y0 = singular_y(params, 0.30, 0.0, "--", -0.395, -0.385)
    pose = [y0 + 1e-5, 0.30, 0.0]
    result = analyze(params, pose, [500.0, 500.0, 0.0], "--")
    assert result.condition[0] > 1e5
    _, _, K_ref = analytic_reference(params, pose, "--")
    assert relative_to_largest(result.stiffness[0], to_float_matrix(K_ref)) < 1e-14


# C tolerances: the single-model solver in double precision (cond(K_r) ~ cond(A)^2), the batch
# with its long-double second pass
C_TOLERANCES = {analyze_fem: ((1e-3, 1e-8), (1e-4, 1e-6), (1e-5, 1e-4)),
                analyze_fem_batch: ((1e-3, 1e-12), (1e-4, 1e-10), (1e-5, 1e-9)) if EXTENDED
                else ((1e-3, 1e-8), (1e-4, 1e-6), (1e-5, 1e-4))}


@pytest.mark.parametrize("solver", [analyze_fem, analyze_fem_batch])
def test_fem_stiffness_at_P_is_condensed_not_inverted(solver):
    """The FE K at P is the static condensation of the reduced stiffness: 60-digit agreement
    where inv(C_FE) would carry cond(A)^2 eps.  C_FE of the batch, solved again in long double
    near the singularity, keeps ~1e-19 cond(A)^2."""
    params = RobotParameters()
    y0 = singular_y(params, 0.30, 0.0, "--", -0.395, -0.385)
    for offset, c_tol in C_TOLERANCES[solver]:
        pose = [y0 + offset, 0.30, 0.0]
        config = inverse_kinematics(params, pose, "--")
        fe = solver(params, config, [500.0, 500.0, 0.0], FemOptions())
        _, C_ref, K_ref = analytic_reference(params, pose, "--")
        assert relative_to_largest(fe.stiffness[0], to_float_matrix(K_ref)) < 1e-11, offset
        assert relative_to_largest(fe.compliance[0], to_float_matrix(C_ref)) < c_tol, offset


def test_sweep_and_analysis_judge_a_pose_alike():
    """pose_conditions (the sweep's verdict) and analyze (the report's) give the same cond(A) --
    computed once, the same way -- right at the threshold."""
    params = RobotParameters()
    y0 = singular_y(params, 0.30, 0.0, "--", -0.395, -0.385)
    poses = np.array([[y0 + d, 0.30, 0.0] for d in np.geomspace(1e-4, 1e-6, 40)])
    _, cond = pose_conditions(params, poses, "--")
    limit = float(np.median(cond))
    for pose, c in zip(poses, cond):
        if c <= limit:
            assert analyze(params, pose, [1.0, 0.0, 0.0], "--", max_condition=limit).condition[0] == c
        else:
            with pytest.raises(Exception, match="singular"):
                analyze(params, pose, [1.0, 0.0, 0.0], "--", max_condition=limit)


def test_mean_bar_model_near_the_singularity():
    """The same accuracy with one mean bar per chain (the paper's Table 3 model)."""
    params = dataclasses.replace(RobotParameters(), bar_model="mean")
    y0 = singular_y(params, 0.30, 0.0, "--", -0.395, -0.385)
    pose = [y0 + 5e-6, 0.30, 0.0]
    result = analyze(params, pose, [0.0, 500.0, 0.0], "--")
    _, C_ref, K_ref = analytic_reference(params, pose, "--")
    tol = 1e-12 if EXTENDED else 1e-9
    assert relative_to_largest(result.compliance[0], to_float_matrix(C_ref)) < tol
    assert relative_to_largest(result.stiffness[0], to_float_matrix(K_ref)) < 1e-13
