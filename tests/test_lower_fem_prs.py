"""The FE model of a 3-PRS (compare.models.lower_frame) against the virtual-joint model of
analytic.spatial.lower (an independent code: leg chains reduced in closed form, no FE) on random
machines, in all 36 entries of the compliance at P; and against the hand calculation of the
legs' own compliances under their actuation and constraint wrenches (the rigid-link limit)."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.spatial.description import SpaceBar
from analytic.spatial.links import uniform_bar
from analytic.spatial.lower import PRSLeg, PRSMachine, direction_blocks, prs_chains, prs_wrenches, reduce_machine, solve_prs
from compare.models.lower_frame import analyze_lower_fem, build_lower_frame

from test_lower_mobility_prs import random_prs as tilted_prs

E, G = 210e9, 80e9


def scaled(C: np.ndarray, length: float) -> np.ndarray:
    """D C D, D = diag(1, 1, 1, L, L, L): every entry in m/N, so that "relative to the largest"
    does not let the rotations' larger numbers hide the translations'."""
    D = np.array([1.0] * 3 + [length] * 3)
    return D[:, None] * C * D[None, :]


def assert_same_compliance(fe: np.ndarray, reference: np.ndarray, length: float, rtol: float = 1e-9) -> float:
    """All 36 entries of every pose to ``rtol`` of the pose's largest (scaled); returns the gap."""
    a, b = scaled(fe, length), scaled(reference, length)
    gap = float(np.max(np.abs(a - b).max(axis=(1, 2)) / np.abs(b).max(axis=(1, 2))))
    assert gap < rtol, gap
    return gap


def random_bar(rng, count: int | None = None, shear: bool | None = None) -> SpaceBar:
    """A steel bar with linear laws of A, Iy != Iz and J (tapered up to 40 %), G given or from
    Poisson's ratio, one or two bars, shear areas or none."""
    A0, Iy0, Iz0, J0 = rng.uniform(2e-4, 6e-4), rng.uniform(5e-9, 3e-8), rng.uniform(5e-9, 3e-8), rng.uniform(1e-8, 5e-8)
    taper = rng.uniform(0.6, 1.0, size=4)
    shear = bool(rng.integers(2)) if shear is None else shear
    return SpaceBar(E=E, area=LinearLaw(A0, A0 * taper[0]), G=G if rng.integers(2) else None,
                    Iy=LinearLaw(Iy0, Iy0 * taper[1]), Iz=LinearLaw(Iz0, Iz0 * taper[2]), J=LinearLaw(J0, J0 * taper[3]),
                    count=int(rng.integers(1, 3)) if count is None else count,
                    shear_areas=(0.85 * A0, 0.8 * A0) if shear else None)


def random_prs(rng, bars: bool = True) -> PRSMachine:
    """test_lower_mobility_prs's random 3-PRS (tilted rails at about 0.25 m, uneven legs, random
    drives) with random sections (rigid bars where ``bars`` is False)."""
    machine = tilted_prs(rng, bar=False)
    return PRSMachine(tuple(replace(leg, bar=random_bar(rng) if bars else None) for leg in machine.legs)).check()


def random_poses(rng, n: int) -> np.ndarray:
    return np.column_stack([rng.uniform(-0.33, -0.27, n), rng.uniform(-0.06, 0.06, n), rng.uniform(-0.06, 0.06, n)])


@pytest.mark.parametrize("seed", range(4))
def test_fe_equals_the_virtual_joint_model_of_a_random_3prs_in_all_36_entries(seed):
    """FE (beam members, exact joints) = reduce_machine's compliance to 1e-9 of the largest
    entry (measured about 1e-13), any number of elements per bar."""
    rng = np.random.default_rng(seed)
    machine = random_prs(rng)
    config = solve_prs(machine, random_poses(rng, 2), "---")
    assert config.reachable.all()
    reference = reduce_machine(prs_chains(config), config.points["P"], machine.size).compliance
    fe = analyze_lower_fem(machine, config, rng.normal(size=6), elements=int(rng.integers(1, 4)))
    assert fe.ok.all() and not fe.loops.any()
    assert_same_compliance(fe.compliance, reference, machine.size)


def _hand_blocks(machine, config, p: int) -> np.ndarray:
    """W^T C W of the hand calculation: diagonal, leg k's bar force sees its drive
    (u_k . e_k)^2 / k and its bar int dx / (n E A); its constraint force (along a_k at the tip,
    normal to the bar) the cantilever L^3 / (3 n E Iy) + L / (n G Asz) of a uniform bar
    (Gere & Timoshenko; Timoshenko's shear term); 0 for a rigid bar."""
    out = np.zeros(6)
    for k, leg in enumerate(machine.legs):
        d = config.points[f"leg{k}.platform"][p] - config.points[f"leg{k}.slider"][p]
        L, u = np.linalg.norm(d), d / np.linalg.norm(d)
        out[k] = (u @ np.asarray(leg.rail)) ** 2 / leg.drive.stiffness
        if leg.bar is not None:
            bar = leg.bar
            out[k] += float(bar.axial_compliance(L))
            out[3 + k] = L**3 / (3 * bar.count * bar.E * bar.Iy.start) + L / (bar.count * bar.G * bar.shear_areas[1])
    return np.diag(out)


@pytest.mark.parametrize("bars", [True, False], ids=["uniform bars", "rigid bars"])
def test_fe_blocks_are_each_legs_own_compliances_under_its_two_wrenches(bars):
    """Hand calculation (see _hand_blocks), independent of both models: the FE's C_s = W^T C W
    (W the actuation and constraint wrenches at P) to 1e-9 of its largest entry -- with W regular
    that fixes all 36 entries of C.  Rigid bars are the rigid-link limit: the constrained block
    is 0 (to 1e-12 of the actuated one) and the actuated one diag((u . e)^2 / k), i.e.
    K = J^T diag(k) J."""
    rng = np.random.default_rng(11)
    bar = uniform_bar(E, 3e-4, 1.2e-8, 2.5e-8, 3e-8, G=G)
    bar = SpaceBar(E, bar.area, G, bar.Iy, bar.Iz, bar.J, shear_areas=(2.5e-4, 2.4e-4))
    machine = random_prs(rng, bars=False)
    if bars:
        machine = PRSMachine(tuple(PRSLeg(leg.rail_origin, leg.rail, leg.axis, leg.platform_point, leg.bar_length,
                                          leg.drive, bar) for leg in machine.legs)).check()
    config = solve_prs(machine, random_poses(rng, 2), "---")
    fe = analyze_lower_fem(machine, config, np.zeros(6))
    Cs = direction_blocks(fe.compliance, *prs_wrenches(config))["C_s"]
    for p in range(2):
        expected = _hand_blocks(machine, config, p)
        np.testing.assert_allclose(Cs[p], expected, rtol=0, atol=1e-9 * np.abs(expected).max())
        if not bars:
            assert np.abs(Cs[p, 3:, 3:]).max() < 1e-12 * np.abs(Cs[p, :3, :3]).max()
    assert (fe.loops > 0).all() != bars   # rigid bars close loops of rigid parts


def test_a_refused_pose_is_nan_and_not_ok_and_the_frame_is_refused_by_name():
    """A pose the inverse kinematics refuses (tilted 143 deg: a leg out of reach) is NaN with ok
    False; the frame of it is refused with the reason."""
    rng = np.random.default_rng(5)
    machine = random_prs(rng)
    config = solve_prs(machine, [[-0.3, 0.0, 0.0], [-0.3, 2.5, 0.0]], "---")
    fe = analyze_lower_fem(machine, config, np.ones(6))
    assert fe.ok.tolist() == [True, False]
    assert np.isnan(fe.compliance[1]).all() and np.isnan(fe.displacement[1]).all()
    assert np.isfinite(fe.compliance[0]).all()
    with pytest.raises(ValueError, match="pose #1 was refused.*leg 3: out of reach"):
        build_lower_frame(machine, config, 1)


def test_the_wrench_gives_the_compliance_times_the_wrench():
    """Superposition: the seventh load case equals C w (the same factorization)."""
    rng = np.random.default_rng(8)
    machine = random_prs(rng)
    config = solve_prs(machine, random_poses(rng, 1), "---")
    w = np.array([120.0, -80.0, 300.0, 5.0, -7.0, 2.0])
    fe = analyze_lower_fem(machine, config, w)
    expected = fe.compliance[0] @ w
    np.testing.assert_allclose(fe.displacement[0], expected, rtol=0, atol=1e-12 * np.abs(expected).max())
