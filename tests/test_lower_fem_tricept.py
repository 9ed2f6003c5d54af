"""The FE model of a Tricept (compare.models.lower_frame: three UPS legs of the full-mobility
builder and the passive central leg) against the virtual-joint model of analytic.spatial.lower
on random machines in all 36 entries, and against the hand calculation of the legs' and the
tube's own compliances (a Timoshenko cantilever), rigid parts included."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial import SpatialLeg, Universal
from analytic.spatial.description import SpaceBar, default_universal_axis
from analytic.spatial.links import uniform_bar
from analytic.spatial.lower import TriceptMachine, direction_blocks, reduce_machine, solve_tricept, tricept_chains
from analytic.spatial.lower import tricept_wrenches
from compare.models.lower_frame import analyze_lower_fem

from test_lower_fem_prs import assert_same_compliance, random_bar

E, G = 210e9, 81e9


def random_tricept(rng, bars: bool = True, tube: bool = True) -> TriceptMachine:
    """UPS legs from about 0.4 m on the ground to about 0.15 m on the platform, uneven; random
    drives, bars, tube (tapered, Iy != Iz, shear or not), tube attachment and central joint."""
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    for k in range(3):
        al = 2 * np.pi * k / 3 + rng.uniform(-0.2, 0.2)
        base = tuple(np.array([0.4 * np.cos(al), 0.4 * np.sin(al), 0.0]) + rng.uniform(-0.03, 0.03, size=3))
        be = al + rng.uniform(-0.2, 0.2)
        platform[f"A{k}"] = (0.15 * np.cos(be), 0.15 * np.sin(be), rng.uniform(0.0, 0.03))
        legs.append(SpatialLeg("UPS", f"A{k}", base, Universal(default_universal_axis("UPS", base)),
                               drive=Drive("linear", rng.uniform(2e7, 8e7)), bar=random_bar(rng) if bars else None))
    return TriceptMachine(tuple(legs), platform, tuple(rng.uniform(-0.02, 0.02, size=3)),
                          random_bar(rng) if tube else None, rng.uniform(0.0, 0.15)).check()


def random_poses(rng, n: int) -> np.ndarray:
    return np.array([0.0, 0.0, -0.8]) + rng.uniform(-0.08, 0.08, size=(n, 3))


@pytest.mark.parametrize("seed", range(3))
def test_fe_equals_the_virtual_joint_model_of_a_random_tricept_in_all_36_entries(seed):
    """FE = reduce_machine's compliance to 1e-9 of the largest entry (measured about 1e-14)."""
    rng = np.random.default_rng(seed)
    machine = random_tricept(rng)
    config = solve_tricept(machine, random_poses(rng, 2))
    assert config.legs.reachable.all()
    reference = reduce_machine(tricept_chains(config), config.legs.points["P"], machine.size).compliance
    fe = analyze_lower_fem(machine, config, rng.normal(size=6), elements=int(rng.integers(1, 4)))
    assert fe.ok.all()
    assert_same_compliance(fe.compliance, reference, machine.size)


@pytest.mark.parametrize("rigid", [False, True], ids=["compliant", "rigid bars and tube"])
def test_fe_blocks_are_the_legs_and_the_tubes_own_compliances(rigid):
    """Hand calculation at poses with x = 0 (the joint's cross axis along the tube): W^T C W =
    diag of the UPS legs' line forces 1/k + q / (E A) and the tube's cantilever of length
    L = |C - O| clamped at O under a force through its clamp, L^3 / (3 E I) + L / (G As) (Gere &
    Timoshenko, Timoshenko's shear term) both ways, and under the couple about its axis L / (G J).
    Rigid bars and tube (the rigid-link limit): the actuated block diag(1/k), the constrained
    one 0 to 1e-12 of it."""
    rng = np.random.default_rng(21)
    machine = random_tricept(rng)
    bar, tube = uniform_bar(E, 3e-4, 1e-8, 1e-8, 2e-8, G=G), uniform_bar(E, 2e-3, 3e-6, 3e-6, 6e-6, G=G)
    tube = SpaceBar(E, tube.area, G, tube.Iy, tube.Iz, tube.J, shear_areas=(1.1e-3, 1.1e-3))
    legs = tuple(SpatialLeg("UPS", leg.platform_point, leg.base, leg.universal, drive=leg.drive,
                            bar=None if rigid else bar) for leg in machine.legs)
    machine = TriceptMachine(legs, machine.platform, (0.0, 0.0, 0.0), None if rigid else tube, 0.1).check()
    config = solve_tricept(machine, [[0.0, 0.1, -0.8], [0.0, -0.05, -0.75]])
    fe = analyze_lower_fem(machine, config, np.zeros(6), elements=2)
    Cs = direction_blocks(fe.compliance, *tricept_wrenches(config))["C_s"]
    for p in range(2):
        L = config.tube[p] - 0.1
        expected = [1 / leg.drive.stiffness for leg in machine.legs]
        if not rigid:
            expected = [c + config.legs.q[p, k] / (E * 3e-4) for k, c in enumerate(expected)]
            expected += [L**3 / (3 * E * 3e-6) + L / (G * 1.1e-3)] * 2 + [L / (G * 6e-6)]
        expected = np.diag(np.concatenate([expected, np.zeros(6 - len(expected))]))
        np.testing.assert_allclose(Cs[p], expected, rtol=0, atol=1e-9 * np.abs(expected).max())
        if rigid:
            assert np.abs(Cs[p, 3:, 3:]).max() < 1e-12 * np.abs(Cs[p, :3, :3]).max()
    assert (fe.loops > 0).all() == rigid
