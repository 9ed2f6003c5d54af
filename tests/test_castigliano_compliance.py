"""Force analysis and Castigliano compliance against hand calculations and the paper."""
from __future__ import annotations

import numpy as np
import pytest

from analytic import LinearLaw, RobotParameters, SingularPoseError, analyze, bar_compliance
from analytic.compliance import mean_inverse_area
from conftest import random_reachable_poses

POSE = (0.15, 0.30, np.radians(20.0))
WRENCH = (500.0, 500.0, 0.0)


def test_example1_deflection_hand_calculation(table1):
    """Example 1 with the corrected equations (shared/notes/paper.md, recomputed from Table 1 by
    three independent pin-jointed frame solvers): dy = 4.799392e-7 m, dz = 4.157188e-7 m,
    dphi = 2.170508e-6 rad."""
    d = analyze(table1, POSE, WRENCH).displacement[0]
    assert d == pytest.approx([4.799392e-7, 4.157188e-7, 2.170508e-6], rel=1e-6)


def test_example1_joint_forces_hand_calculation(table1):
    """paper.md: F_A = -585.496 N (compression), F_B = +93.231 N, F_Cy = -375.081 N."""
    F = analyze(table1, POSE, WRENCH).joint_forces[0]
    assert F == pytest.approx([-585.496, 93.231, -375.081], abs=1.5e-3)


def test_mean_bar_model_reproduces_paper_table3_theoretical(table1):
    """Rezaei & Akbarzadeh 2013, Table 3, theoretical column: 0.740e-6 m, 0.672e-6 m,
    216.05e-6 deg -- reproduced within 0.5 % with each double bar as one bar of the mean area."""
    params = RobotParameters(bar_model="mean")
    d = analyze(params, POSE, WRENCH).displacement[0]
    assert d[:2] == pytest.approx([0.740e-6, 0.672e-6], rel=5e-3)
    assert np.degrees(d[2]) == pytest.approx(216.05e-6, rel=5e-3)


def test_bar_integral_is_the_papers_constant(table1):
    """Eq. 23: integral_0^0.8 dx / (2 A(x) E) = 161.816 / E for A(x) = 0.00356 - 0.00241 x."""
    assert bar_compliance(table1, 1) * table1.E == pytest.approx(161.816, abs=5e-4)


def test_bar_integral_closed_form_equals_quadrature():
    """ln-law of a linear taper (closed form) against Gauss-Legendre on the same law as a callable."""
    law = LinearLaw(0.00356, 0.001632)
    assert mean_inverse_area(lambda xi: law(xi)) == pytest.approx(law.mean_inverse(), rel=1e-12)


def test_quadrature_of_a_parabolic_area_law():
    """A(xi) = A0 (1 + xi)^2: mean of 1/A = (1/A0) integral_0^1 (1+xi)^-2 dxi = 1 / (2 A0)."""
    params = RobotParameters(area=lambda xi: 0.002 * (1.0 + xi) ** 2, bar_count=1)
    assert bar_compliance(params, 1) == pytest.approx(0.8 / (params.E * 2 * 0.002), rel=1e-12)


def test_symmetric_pose_vertical_load_hand_calculation(table1):
    """y = 0, phi = 0, f_z only: by symmetry F_A = F_B = -f_z / (2 sin(theta)), with
    sin(theta) = sqrt(b^2 - (a - d - h)^2) / b, and F_Cy = 0.  Each motor carries F sin(theta),
    so U = 2 (s_bar + sin^2(theta) / K_m) F^2 / 2 and Castigliano gives
    dz = dU/df_z = f_z (s_bar + sin^2(theta) / K_m) / (2 sin^2(theta)), dy = 0."""
    r = analyze(table1, (0.0, 0.3, 0.0), (0.0, 1000.0, 0.0))
    run = table1.a - table1.d1 - table1.h1
    sin_t = np.sqrt(table1.b1**2 - run**2) / table1.b1
    F = -1000.0 / (2 * sin_t)
    assert r.joint_forces[0] == pytest.approx([F, F, 0.0], abs=1e-9)
    s_bar, k_m = bar_compliance(table1, 1), table1.motor_stiffness[0]
    assert r.displacement[0, 1] == pytest.approx(1000.0 * (s_bar + sin_t**2 / k_m) / (2 * sin_t**2), rel=1e-12)
    assert r.displacement[0, 0] == pytest.approx(0.0, abs=1e-18)


def test_compliance_symmetric_positive_definite(table1):
    poses = random_reachable_poses(table1, 200, seed=3)
    C = analyze(table1, poses, WRENCH).compliance
    np.testing.assert_allclose(C, np.swapaxes(C, 1, 2), rtol=1e-12, atol=0)
    assert np.all(np.linalg.eigvalsh(C) > 0)


def test_castigliano_displacement_is_energy_gradient(table1):
    """dS = dU/dW: the deflection equals the central-difference gradient of the total energy."""
    poses = random_reachable_poses(table1, 5, seed=4)
    W = np.array([300.0, -200.0, 40.0])
    for pose in poses:
        ref = analyze(table1, pose, W)

        def U(w):
            return analyze(table1, pose, w).energies.sum()

        h = 1e-3
        grad = [(U(W + h * e) - U(W - h * e)) / (2 * h) for e in np.eye(3)]
        assert grad == pytest.approx(ref.displacement[0], rel=1e-7)
        assert 0.5 * W @ ref.displacement[0] == pytest.approx(ref.energies.sum(), rel=1e-12)


def test_energy_shares_sum_to_one(table1):
    r = analyze(table1, random_reachable_poses(table1, 50, seed=5), WRENCH)
    assert r.energy_shares.sum(axis=1) == pytest.approx(np.ones(50), rel=1e-12)


def test_stiffness_inverts_compliance(table1):
    r = analyze(table1, POSE, WRENCH)
    np.testing.assert_allclose(r.stiffness[0] @ r.compliance[0], np.eye(3), atol=1e-9)


def test_motor_spring_eq27(table1):
    """K_m = (2 pi / (N l_b))^2 k_tor = (2 pi / 0.02)^2 3e4 = 2.96088e9 N/m (paper.md)."""
    assert table1.motor_stiffness == pytest.approx(np.full(3, 2.96088e9), rel=1e-5)


def test_vectorized_equals_pose_by_pose(table1):
    poses = random_reachable_poses(table1, 10, seed=6)
    batch = analyze(table1, poses, WRENCH, "-+").displacement
    single = np.vstack([analyze(table1, p, WRENCH, "-+").displacement for p in poses])
    np.testing.assert_allclose(batch, single, rtol=1e-13)


def test_singular_pose_gives_condition_number():
    """A parallel singularity built by hand: phi = 0, P = (0, 0.3), h1 = h2 = 0.1, h3 = 0.2 sin 60 deg,
    d1 = d2 = 0.8 puts R1 = (-0.3, q1) and R2 = (0.3, q2), so both bars (length 0.8, direction
    (-/+0.1, 0.1732) / 0.2) pass through X = (0, 0.3 + 0.1732) on the horizontal line of action of
    chain 3 at C.  Three concurrent lines of action cannot resist a moment about X: A is singular."""
    params = RobotParameters(d1=0.8, d2=0.8, h3=0.2 * np.sin(np.radians(60.0)))
    with pytest.raises(SingularPoseError, match=r"cond\(A\) = .* > 1.0e\+06") as info:
        analyze(params, (0.0, 0.3, 0.0), WRENCH)
    assert info.value.condition_number > 1e6
