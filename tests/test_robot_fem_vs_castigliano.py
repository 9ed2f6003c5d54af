"""The paper-equivalent FE model of the 2PRR-PPR machine equals the Castigliano model.

Both models share the assumptions of Rezaei & Akbarzadeh (2013), Sect. 4 (rigid platform,
offsets, rails and guide rod; pin-ended bars; motor springs of Eq. 27), so their deflections,
joint forces and compliance matrices must agree to rounding -- for any reachable pose, branch,
parameter set and mesh, because the tapered element is exact.
"""
from __future__ import annotations

import numpy as np
import pytest

from analytic import BRANCHES, LinearLaw, RobotParameters, analyze, inverse_kinematics
from compare.casefiles.case import FemOptions
from compare.models.paper_fem import analyze_fem
from conftest import random_reachable_poses

TOL = 1e-6
W = np.array([500.0, 500.0, 0.0])


def relative_gap(fem, ana) -> dict[str, float]:
    d = np.max(np.abs(fem.displacement - ana.displacement) / np.abs(ana.displacement))
    F = np.max(np.abs(fem.joint_forces - ana.joint_forces) / np.abs(ana.joint_forces))
    C = np.max(np.abs(fem.compliance - ana.compliance)) / np.max(np.abs(ana.compliance))
    return {"displacement": d, "joint_forces": F, "compliance": C}


def random_parameters(rng: np.random.Generator) -> RobotParameters:
    """Unequal chains, per-motor stiffness, per-bar area laws of random taper."""
    A0 = rng.uniform(1e-3, 4e-3)
    return RobotParameters(
        a=0.5, h1=rng.uniform(0.06, 0.14), h2=rng.uniform(0.06, 0.14), h3=rng.uniform(0.1, 0.25),
        d1=rng.uniform(0.1, 0.2), d2=rng.uniform(0.1, 0.2), d3=0.1,
        b1=rng.uniform(0.7, 0.9), b2=rng.uniform(0.7, 0.9), E=rng.uniform(70e9, 210e9),
        area=LinearLaw(A0, A0 * rng.uniform(0.3, 1.0)), bar_count=int(rng.integers(1, 4)),
        bar_model=str(rng.choice(["tapered", "mean"])), lead=0.01, gear_ratio=2.0,
        k_tor=tuple(rng.uniform(1e4, 5e4, 3)),
    )


@pytest.mark.parametrize("branch", BRANCHES)
def test_table1_machine_random_poses_all_branches(table1, branch):
    poses = random_reachable_poses(table1, 12, seed=10)
    ana = analyze(table1, poses, W, branch)
    for n in (1, 7, 20):
        gap = relative_gap(analyze_fem(table1, ana.config, W, FemOptions(n, "exact")), ana)
        assert max(gap.values()) < TOL, (n, gap)


@pytest.mark.parametrize("seed", range(6))
def test_random_parameters_and_meshes(seed):
    rng = np.random.default_rng(100 + seed)
    params = random_parameters(rng)
    poses = random_reachable_poses(params, 5, seed=seed)
    branch = str(rng.choice(BRANCHES))
    wrench = rng.uniform(-800, 800, 3) * [1, 1, 0.1]
    ana = analyze(params, poses, wrench, branch)
    fem = analyze_fem(params, ana.config, wrench, FemOptions(int(rng.integers(1, 21)), "exact"))
    gap = relative_gap(fem, ana)
    assert max(gap.values()) < TOL, gap
    np.testing.assert_allclose(fem.energies, ana.energies, rtol=TOL)
    np.testing.assert_allclose(fem.nut_forces, ana.nut_forces, rtol=TOL, atol=TOL * np.abs(ana.nut_forces).max())


def test_general_area_law_by_quadrature_in_both_models():
    """A parabolic area law: Gauss-Legendre in the analytic bar integral and in the FE element."""
    params = RobotParameters(area=lambda xi: 0.00356 * (1 - 0.4 * xi) ** 2)
    ana = analyze(params, (0.15, 0.30, np.radians(20.0)), W)
    fem = analyze_fem(params, ana.config, W, FemOptions(3, "exact"))
    assert max(relative_gap(fem, ana).values()) < TOL


def test_stepped_taper_converges_to_the_exact_result(table1):
    """Uniform elements (mid-element area) converge to the exact tapered bar at O(h^2)."""
    conf = inverse_kinematics(table1, (0.15, 0.30, np.radians(20.0)))
    exact = analyze_fem(table1, conf, W, FemOptions(1, "exact")).displacement[0]
    errors = [np.linalg.norm(analyze_fem(table1, conf, W, FemOptions(n, "stepped")).displacement[0][:2] - exact[:2])
              for n in (4, 8, 16, 32)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.diff(errors) < 0)
    assert orders == pytest.approx([2.0, 2.0, 2.0], abs=0.05)
    assert errors[-1] / np.linalg.norm(exact[:2]) < 1e-3


def test_bar_inertia_does_not_change_the_pin_ended_result(table1):
    conf = inverse_kinematics(table1, (0.0, 0.2, 0.1))
    base = analyze_fem(table1, conf, W, FemOptions(4)).displacement
    stiff = RobotParameters(bar_inertia=LinearLaw(1e-4, 1e-4))
    np.testing.assert_allclose(analyze_fem(stiff, conf, W, FemOptions(4)).displacement, base, rtol=1e-9)
