"""The FE model of linear (P-Pa) and rotary (R-Pa) Deltas (compare.models.lower_frame) against
the virtual-joint model of analytic.spatial.lower (closed-form parallelograms, no FE) on random
machines in all 36 entries; rigid parallelograms (loops of rigid parts), single bars (a
mechanism), and beam cross-bars (what the analytic model's rigid ones assume)."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial.lower import DeltaLeg, DeltaMachine, delta_chains, delta_wrenches, direction_blocks, reduce_machine
from analytic.spatial.lower import MechanismError as AnalyticMechanismError
from analytic.spatial.lower import solve_delta, solve_prs
from analytic.spatial.links import uniform_bar
from compare.models.lower_frame import analyze_lower_fem, build_lower_frame
from fem.errors import MechanismError, ModelError

from test_lower_fem_prs import assert_same_compliance, random_bar, random_prs, scaled


def _frame(rng, k: int):
    al = 2 * np.pi * k / 3 + rng.uniform(-0.15, 0.15)
    return np.array([np.cos(al), np.sin(al), 0.0]), np.array([-np.sin(al), np.cos(al), 0.0])


def random_linear_delta(rng, bars: bool = True) -> DeltaMachine:
    """Rails tilted up to ~0.15 rad at about 0.3 m, tilted cross-bars, two different rods per
    leg (random sections: only their area laws enter), random drives and offsets."""
    legs = []
    for k in range(3):
        u, t = _frame(rng, k)
        e = np.array([0.0, 0.0, 1.0]) + rng.uniform(-0.15, 0.15, size=3)
        h = rng.uniform(0.03, 0.05) * (t + rng.uniform(-0.2, 0.2, size=3))
        legs.append(DeltaLeg("P-Pa", tuple(rng.uniform(0.05, 0.07) * u), tuple(h), rng.uniform(0.38, 0.42),
                             tuple(rng.uniform(0.28, 0.32) * u), rail=tuple(e / np.linalg.norm(e)),
                             offset=tuple(rng.uniform(-0.02, 0.02, size=3)), drive=Drive("linear", rng.uniform(2e7, 6e7)),
                             bars=(random_bar(rng), random_bar(rng)) if bars else None))
    return DeltaMachine(tuple(legs)).check()


def random_rotary_delta(rng, bars: bool = True, crank: bool = True) -> DeltaMachine:
    """Motors at about 0.2 m with tilted axes, cranks 0.25 m of random sections (Iy != Iz,
    tapered, shear), rods 0.6 m, cross-bars along the crank axes."""
    legs = []
    for k in range(3):
        u, t = _frame(rng, k)
        axis = t + rng.uniform(-0.15, 0.15) * np.array([0.0, 0.0, 1.0])
        axis /= np.linalg.norm(axis)
        zero = u - (u @ axis) * axis
        legs.append(DeltaLeg("R-Pa", tuple(rng.uniform(0.04, 0.06) * u), tuple(rng.uniform(0.025, 0.035) * axis),
                             rng.uniform(0.58, 0.62), tuple(rng.uniform(0.18, 0.22) * u), axis=tuple(axis),
                             crank_zero=tuple(zero / np.linalg.norm(zero)), crank_length=rng.uniform(0.23, 0.27),
                             drive=Drive("rotary", rng.uniform(1e4, 4e4)),
                             bars=(random_bar(rng), random_bar(rng)) if bars else None,
                             crank=random_bar(rng) if crank else None))
    return DeltaMachine(tuple(legs)).check()


def random_poses(rng, centre, n: int) -> np.ndarray:
    return np.asarray(centre) + rng.uniform(-0.03, 0.03, size=(n, 3))


KINDS = {"P-Pa": (random_linear_delta, (0.01, -0.02, -0.2)), "R-Pa": (random_rotary_delta, (0.02, 0.03, -0.55))}


def _machine(kind: str, seed: int, **parts):
    rng = np.random.default_rng(seed)
    make, centre = KINDS[kind]
    machine = make(rng, **parts)
    config = solve_delta(machine, random_poses(rng, centre, 2), "+++")
    assert config.reachable.all()
    return rng, machine, config


@pytest.mark.parametrize("seed", range(2))
@pytest.mark.parametrize("kind", KINDS)
def test_fe_equals_the_virtual_joint_model_of_a_random_delta_in_all_36_entries(kind, seed):
    """FE (rods as beams between a universal and a spherical joint, rigid cross-bars) =
    reduce_machine's compliance to 1e-9 of the largest entry (measured about 1e-14)."""
    rng, machine, config = _machine(kind, seed)
    reference = reduce_machine(delta_chains(config), config.points["P"], machine.size).compliance
    fe = analyze_lower_fem(machine, config, rng.normal(size=6), elements=int(rng.integers(1, 4)))
    assert fe.ok.all()
    assert_same_compliance(fe.compliance, reference, machine.size)


@pytest.mark.parametrize("kind", KINDS)
def test_rigid_parallelograms_and_cranks_are_closed_loops_with_rigid_rotations(kind):
    """Rigid rods (and rigid cranks): each parallelogram a loop of rigid parts, closed exactly;
    FE = reduce_machine to 1e-9 and the constrained block (the couples about the
    parallelograms' normals) 0 to 1e-12 of the actuated one -- the platform's rotations rigid."""
    parts = {"bars": False} if kind == "P-Pa" else {"bars": False, "crank": False}
    _, machine, config = _machine(kind, 7, **parts)
    reference = reduce_machine(delta_chains(config), config.points["P"], machine.size).compliance
    fe = analyze_lower_fem(machine, config, np.zeros(6))
    assert (fe.loops > 0).all()
    assert_same_compliance(fe.compliance, reference, machine.size)
    blocks = direction_blocks(fe.compliance, *delta_wrenches(config))
    assert np.abs(blocks["C_constrained"]).max() < 1e-12 * np.abs(blocks["C_actuated"]).max()


@pytest.mark.parametrize("kind", KINDS)
def test_single_bars_in_place_of_the_parallelograms_are_a_mechanism_in_the_platforms_rotations(kind):
    """Each parallelogram one bar between a universal and a spherical joint: the legs only pull,
    and the platform turns freely -- the FE refuses it as a mechanism with three zero-energy
    modes, its free DOFs the platform's rotations (the analytic model says the same: rx, ry, rz)."""
    rng = np.random.default_rng(2)
    make, centre = KINDS[kind]
    bar = uniform_bar(210e9, 3e-4, 1e-8, 1e-8, 2e-8)
    machine = make(rng)
    machine = DeltaMachine(tuple(DeltaLeg(**{**leg.__dict__, "bars": (bar, bar)}) for leg in machine.legs)).check()
    config = solve_delta(machine, [centre], "+++")
    with pytest.raises(AnalyticMechanismError) as analytic:
        reduce_machine(delta_chains(config, single_bars=True), config.points["P"], machine.size)
    assert analytic.value.free == ("rx", "ry", "rz")
    with pytest.raises(MechanismError, match=r"3 zero-energy mode.*platform P\) rx.*platform P\) ry.*platform P\) rz"):
        analyze_lower_fem(machine, config, np.ones(6), single_bars=True)
    assert np.isfinite(analyze_lower_fem(machine, config, np.ones(6)).compliance).all()   # the parallelograms hold


def test_beam_cross_bars_cost_stiffness_and_tend_to_the_rigid_ones():
    """What the analytic model's rigid cross-bars assume: beam cross-bars make the machine softer
    (C_beam - C_rigid positive semi-definite, every direction) and, as their E grows, the
    compliance tends to the rigid cross-bars' one at first order in 1 / E (the gap times E the
    same at 10 E and 100 E to 1e-6: it vanishes in the limit)."""
    rng, machine, config = _machine("P-Pa", 4)
    rigid = analyze_lower_fem(machine, config, np.zeros(6)).compliance
    gaps = []
    for factor in (1.0, 10.0, 100.0):
        section = uniform_bar(210e9 * factor, 4e-4, 2e-9, 5e-9, 4e-9)
        beam = analyze_lower_fem(machine, config, np.zeros(6), cross_bars="beam", cross_section=section).compliance
        for p in range(2):
            w = np.linalg.eigvalsh(beam[p] - rigid[p])
            assert w.min() > -1e-12 * w.max() and w.max() > 1e-3 * np.abs(rigid[p]).max() / factor
        gaps.append(factor * np.abs(scaled(beam - rigid, machine.size)).max())
    assert abs(gaps[2] / gaps[1] - 1.0) < 1e-6


def test_unknown_or_misplaced_parallelogram_options_are_refused_by_name():
    """Bad input: an unknown cross_bars value, beam cross-bars without their section, and a
    Delta option given for another machine are each a one-line error naming the option."""
    _, machine, config = _machine("P-Pa", 0)
    with pytest.raises(ModelError, match="cross_bars: unknown 'bent'"):
        build_lower_frame(machine, config, cross_bars="bent")
    with pytest.raises(ModelError, match="cross_bars: 'beam' needs the cross-bars' section"):
        build_lower_frame(machine, config, cross_bars="beam")
    prs = random_prs(np.random.default_rng(1))
    with pytest.raises(ValueError, match="single_bars are a Delta's parallelograms' options, not a PRSMachine's"):
        build_lower_frame(prs, solve_prs(prs, [[-0.3, 0.0, 0.0]], "---"), single_bars=True)
