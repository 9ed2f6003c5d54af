"""The loaded-mode (tangent) stiffness of spatial machines of full mobility (issue 25, "The
machines"): :mod:`analytic.spatial.loaded` against the Hessian of the legs' potential energy in
the rotation-vector coordinates of the platform, by central differences (the virtual-work
derivative, each leg's potential written here from its springs, a PUS slider minimized by Newton,
the prestress set so the legs carry the linear model's forces), and at zero load against the
linear model's K = A diag(1/d) A^T (:mod:`analytic.spatial.model`)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from analytic.spatial import analyze_spatial_machine
from analytic.spatial.loaded import loaded_stiffness
from analytic.spatial.model import leg_compliances
from slider_legs import prestress, slider_position
from test_spatial_fem import random_machine, reachable_config, wrench


def relative(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b)))


def _leg_energies(machine, config, F0, d):
    """Per leg a function A -> U(A), prestressed to carry F0[k] at the reference pose."""
    out = []
    for k, leg in enumerate(machine.legs):
        A0 = config.points[leg.platform_point][0].astype(float)
        J0 = config.points[f"leg{k}.joint"][0].astype(float)
        if leg.type == "UPS":
            L0 = np.linalg.norm(A0 - J0) - F0[k] * d[k]
            out.append(lambda A, J0=J0, L0=L0, dk=d[k]: 0.5 * (np.linalg.norm(A - J0) - L0) ** 2 / dk)
            continue
        rail = np.array(leg.rail)
        s_drive = 1.0 / leg.drive.stiffness if leg.drive is not None else 0.0
        s_bar = leg.bar.axial_compliance(leg.rod_length)
        L0, s_rest = prestress(A0, J0, rail, leg.rod_length, F0[k], s_bar, s_drive)
        out.append(lambda A, J0=J0, rail=rail, L0=L0, s_rest=s_rest, sb=s_bar, sd=s_drive: _pus_energy(
            A, J0, rail, L0, s_rest, sb, sd))
    return out


def _pus_energy(A, J0, rail, L0, s_rest, s_bar, s_drive):
    s = slider_position(A, J0, rail, L0, s_rest, s_bar, s_drive)
    drive = 0.0 if s_drive == 0 else 0.5 * (s - s_rest) ** 2 / s_drive
    return drive + 0.5 * (np.linalg.norm(A - J0 - s * rail) - L0) ** 2 / s_bar


def _energy(machine, config, energies, W, X):
    """The total potential at the deflection X = (dp, theta) of the reference pose: the legs'
    energies minus the work of the wrench (conservative in these coordinates)."""
    P0 = config.points["P"][0].astype(float)
    R = Rotation.from_rotvec(X[3:]).as_matrix()
    total = -W @ X
    for leg, U in zip(machine.legs, energies):
        r = config.points[leg.platform_point][0].astype(float) - P0
        total += U(P0 + X[:3] + R @ r)
    return total


@pytest.mark.parametrize("kind", ["UPS", "PUS"])
def test_spatial_loaded_stiffness_is_the_hessian_of_the_potential_under_the_fixed_wrench(kind):
    """Source: the virtual-work derivative (Chen & Kao 2000) as the Hessian of the total potential
    in the rotation-vector coordinates, by central second differences of energies written here;
    the equilibrium holds (the gradient vanishes) and the linear K misses the Hessian by far more."""
    rng = np.random.default_rng(7 if kind == "UPS" else 8)
    machine = random_machine(rng, kind)
    config = reachable_config(rng, machine, kind, machine.branches[0], 1)
    W = 20 * wrench(rng)
    an = analyze_spatial_machine(machine, config.poses, W, machine.branches[0])
    energies = _leg_energies(machine, an.config, an.joint_forces[0], leg_compliances(an.config)[0])
    h = np.array([1e-5] * 3 + [4e-5] * 3)
    f = lambda X: _energy(machine, an.config, energies, W, X)  # noqa: E731
    eye = np.eye(6)
    grad = np.array([(f(h[i] * eye[i]) - f(-h[i] * eye[i])) / (2 * h[i]) for i in range(6)])
    K = loaded_stiffness(an.config, an.joint_forces)[0]
    assert np.max(np.abs(grad)) < 1e-6 * np.max(np.abs(K)) * 1e-3
    H = np.empty((6, 6))
    for i in range(6):
        for j in range(6):
            a, b = h[i] * eye[i], h[j] * eye[j]
            H[i, j] = (f(a + b) - f(a - b) - f(b - a) + f(-a - b)) / (4 * h[i] * h[j])
    assert relative(K, H) < 1e-6
    assert relative(an.stiffness[0], H) > 1e-5


@pytest.mark.parametrize("kind", ["UPS", "PUS", "RUS"])
def test_spatial_loaded_stiffness_at_zero_load_is_the_linear_stiffness(kind):
    """Source: the linear model K = A diag(1/d) A^T (analytic.spatial.model, its own code)."""
    rng = np.random.default_rng(11)
    machine = random_machine(rng, kind)
    config = reachable_config(rng, machine, kind, machine.branches[0], 3)
    an = analyze_spatial_machine(machine, config.poses, wrench(rng), machine.branches[0])
    assert relative(loaded_stiffness(an.config, np.zeros_like(an.joint_forces)), an.stiffness) < 1e-11


def _rigid_cranks(machine):
    """The RUS machine with rigid cranks on every leg (a rod on each): the FE's crank beams carry
    their own P-delta, which the analytic model leaves out."""
    from dataclasses import replace

    from analytic.spatial import SpatialMachine

    bar = next(leg.bar for leg in machine.legs if leg.bar is not None)
    legs = tuple(replace(leg, crank=None, bar=leg.bar or bar) for leg in machine.legs)
    return SpatialMachine(legs, machine.platform).check()


@pytest.mark.parametrize("kind", ["UPS", "PUS", "RUS"])
def test_spatial_fe_tangent_at_the_loaded_state_equals_the_analytic_loaded_stiffness(kind):
    """Two independent codes (the space frame's consistent K_G of its bars, rods and drive beams,
    with the rigid links' term from its link forces; analytic.spatial.loaded) with the same
    assumptions: 1e-9 relative on the first-order tangent K + K_G(N(W)) for random machines (rigid
    and compliant drives, bars, offsets), poses and loads; the second-order state with each its
    own leg forces to 1e-4 (the links carry K_G u across the legs there; measured 1e-8 to 2e-6)."""
    from compare.casefiles.case import FemOptions
    from compare.models.loaded_fem import loaded_spatial_fem_stiffness

    rng = np.random.default_rng(31)
    machine = random_machine(rng, kind)
    if kind == "RUS":
        machine = _rigid_cranks(machine)
    config = reachable_config(rng, machine, kind, machine.branches[0], 2)
    W = 5 * wrench(rng)
    an = analyze_spatial_machine(machine, config.poses, W, machine.branches[0])
    options = FemOptions(2, "exact", int(rng.integers(1, 4)))
    fe = loaded_spatial_fem_stiffness(machine, an.config, W, options, second_order=False)
    K = loaded_stiffness(an.config, an.joint_forces)
    assert relative(fe["stiffness"], K) < 1e-9
    assert relative(K, an.stiffness) > 1e-6
    second = loaded_spatial_fem_stiffness(machine, an.config, W, options, second_order=True)
    assert relative(second["stiffness"], loaded_stiffness(an.config, second["joint_forces"])) < 1e-4
