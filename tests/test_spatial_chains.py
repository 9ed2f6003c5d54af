"""Serial chains and the virtual-joint reduction (analytic.spatial.links, .chains) against closed
forms, 30-digit quadrature and arithmetic, and the full-mobility model of analytic.spatial."""
from __future__ import annotations

from dataclasses import replace

import mpmath
import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.parts import Drive
from analytic.spatial import SpaceBar, SpatialMachine, analyze_spatial_machine, solve_spatial_legs
from analytic.spatial.chains import (Bushing, Chain, DriveSpring, Joint, Link, RigidChainError, leg_stiffness,
                                     machine_stiffness, reduce_passive)
from analytic.spatial.leg_chains import chain_model_stiffness, leg_chain, spatial_chains
from analytic.spatial.links import beam_tip_compliance, inverse_law_moments, member_axes, uniform_bar
from analytic.spatial.parallelograms import Parallelogram
from analytic.spatial.screws import move_stiffness, turn
from test_spatial_analytic import random_poses, random_pus_rus, random_ups

E, G = 210e9, 81e9


def relative_error(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_a_cantilever_has_the_textbook_tip_compliance_in_both_planes():
    """Tip of a uniform cantilever (Gere & Timoshenko, Mechanics of Materials, table of beam
    deflections): P L^3 / 3EI and P L^2 / 2EI under a tip force, M L^2 / 2EI and M L / EI under
    a tip moment, in each bending plane with its own I (a tip force +Vz turns the tip by -Vz L^2 /
    2 E Iy about y); T L / GJ, N L / EA."""
    L, A, Iy, Iz, J = 0.7, 3e-4, 2e-8, 5e-8, 6e-8
    C = beam_tip_compliance(uniform_bar(E, A, Iy, Iz, J, G=G, count=1), L)[0]
    expected = np.zeros((6, 6))
    expected[0, 0], expected[3, 3] = L / (E * A), L / (G * J)
    expected[1, 1], expected[1, 5], expected[5, 5] = L**3 / (3 * E * Iz), L**2 / (2 * E * Iz), L / (E * Iz)
    expected[2, 2], expected[2, 4], expected[4, 4] = L**3 / (3 * E * Iy), -(L**2) / (2 * E * Iy), L / (E * Iy)
    expected[5, 1], expected[4, 2] = expected[1, 5], expected[2, 4]
    for i, j in zip(*np.nonzero(expected + np.eye(6))):
        assert C[i, j] == pytest.approx(expected[i, j], rel=1e-14, abs=0.0)
    assert np.count_nonzero(C) == np.count_nonzero(expected)
    # the same link laid along a random direction: a ground force along its local z gives the
    # textbook deflection along local z and rotation about local y at its tip
    rng = np.random.default_rng(1)
    start, d = rng.normal(size=3), unit(rng.normal(size=3))
    end = start + L * d
    chain = Chain((Link(uniform_bar(E, A, Iy, Iz, J, G=G), start, end, vecxz=rng.normal(size=3)),))
    axes = member_axes(start, end, chain.parts[0].vecxz)[0]
    t = chain.compliance(end[None])[0] @ np.concatenate([1e3 * axes[:, 2], np.zeros(3)])
    assert t[:3] @ axes[:, 2] == pytest.approx(1e3 * L**3 / (3 * E * Iy), rel=1e-13)
    assert t[3:] @ axes[:, 1] == pytest.approx(-1e3 * L**2 / (2 * E * Iy), rel=1e-13)


def quad_flexibility(start: float, end: float, L: float, k: int) -> mpmath.mpf:
    """int_0^L (L - x)^k / I(x) dx, I linear from start (x = 0) to end (x = L), 30 digits."""
    with mpmath.workdps(30):
        s, e = mpmath.mpf(start), mpmath.mpf(end)
        return mpmath.quad(lambda x: (L - x) ** k / (s + (e - s) * x / L), [0, L])


@pytest.mark.parametrize("law", [(1e-8, 1e-8), (1.1e-8, 1e-8), (1.49e-8, 1e-8), (1.6e-8, 1e-8), (0.6e-8, 1e-8),
                                 (0.4e-8, 1e-8), (1e-8, 6e-8), (8e-8, 1e-8)])
def test_a_tapered_link_has_the_flexibility_integrals_of_30_digit_quadrature(law):
    """Every entry of a tapered link's tip compliance equals int_0^L (L - x)^k dx / (n E I(x))
    (k = 0, 1, 2; and dx / (n E A), dx / (n G J)) by mpmath quadrature at 30 digits, on both sides
    of the series/closed-form switch of inverse_law_moments (|I0 - I1| / I1 = 1/2)."""
    L, n = 0.43, 2
    area, Iy, Iz, J = LinearLaw(4e-4, 1.5e-4), LinearLaw(*law), LinearLaw(law[1], law[0]), LinearLaw(2e-8, 3.1e-8)
    bar = SpaceBar(E=E, G=G, area=area, Iy=Iy, Iz=Iz, J=J, count=n)
    C = beam_tip_compliance(bar, L)[0]
    q = {k: (float(quad_flexibility(Iy.start, Iy.end, L, k)), float(quad_flexibility(Iz.start, Iz.end, L, k)))
         for k in range(3)}
    expected = {(0, 0): float(quad_flexibility(area.start, area.end, L, 0)) / (n * E),
                (3, 3): float(quad_flexibility(J.start, J.end, L, 0)) / (n * G),
                (1, 1): q[2][1] / (n * E), (1, 5): q[1][1] / (n * E), (5, 5): q[0][1] / (n * E),
                (2, 2): q[2][0] / (n * E), (2, 4): -q[1][0] / (n * E), (4, 4): q[0][0] / (n * E)}
    for (i, j), value in expected.items():
        assert C[i, j] == pytest.approx(value, rel=2e-15)
        assert C[j, i] == C[i, j]
    # the closed form the full-mobility model uses for a crank agrees
    assert C[1, 1] == pytest.approx(bar.bending_compliance(L, "z"), rel=1e-14)


def test_inverse_law_moments_refuse_a_law_that_vanishes():
    with pytest.raises(ValueError, match="> 0 at both ends"):
        inverse_law_moments(0.0, 1.0)


def test_a_clamped_beam_with_no_passive_joint_has_the_beam_elements_stiffness():
    """A leg of one beam clamped to the ground and no passive joint: its stiffness at the tip is
    the j-j block of the Euler-Bernoulli space frame element (Przemieniecki 1968, eq. 5.116):
    EA/L, 12 EIz/L^3, 12 EIy/L^3, GJ/L, 4 EIy/L, 4 EIz/L, -6 EIz/L^2 (v, rz), +6 EIy/L^2 (w, ry);
    laid along a random direction it is that block turned to the ground (Q K Q^T), and referred
    to another point ~2 m away it is the block moved (the same body): to 1e-12 where the chain
    is reduced at its end and moved, to 1e-10 only where its compliance is inverted there
    (cond ~1e5)."""
    L, A, Iy, Iz, J = 1.3, 5e-4, 3e-8, 7e-8, 9e-8
    K = np.zeros((6, 6))
    K[0, 0], K[3, 3] = E * A / L, G * J / L
    K[1, 1], K[1, 5], K[5, 5] = 12 * E * Iz / L**3, -6 * E * Iz / L**2, 4 * E * Iz / L
    K[2, 2], K[2, 4], K[4, 4] = 12 * E * Iy / L**3, 6 * E * Iy / L**2, 4 * E * Iy / L
    K[5, 1], K[4, 2] = K[1, 5], K[2, 4]
    rng = np.random.default_rng(3)
    start = rng.normal(size=(4, 3))
    end = start + L * unit(rng.normal(size=(4, 3)))
    vecxz = rng.normal(size=3)
    chain = Chain((Link(uniform_bar(E, A, Iy, Iz, J, G=G), start, end, vecxz),))
    expected = turn(K, member_axes(start, end, vecxz))
    assert relative_error(leg_stiffness(chain, end), expected) <= 1e-12
    P = end + rng.normal(size=(4, 3))
    assert relative_error(leg_stiffness(chain, P), move_stiffness(expected, P - end)) <= 1e-10
    at_end = Chain(chain.parts, end=end)
    assert relative_error(leg_stiffness(at_end, P), move_stiffness(expected, P - end)) <= 1e-12


def test_a_chain_that_yields_to_nothing_in_a_constrained_direction_is_refused():
    """A drive alone with no passive joint yields only along its axis: refused, not 0 or inf."""
    chain = Chain((DriveSpring(Drive("linear", 1e7), (0.0, 0.0, 1.0)),), name="leg 2")
    with pytest.raises(RigidChainError, match="leg 2: pose #0: the chain yields to no wrench") as err:
        leg_stiffness(chain, np.zeros((3, 3)))
    assert err.value.pose == 0


def test_a_ups_leg_reduces_to_the_rank_one_stiffness_of_its_drive_and_bar_in_series():
    """At its platform point A a UPS leg's stiffness is k u u^T on the force block and nothing
    else, 1/k = 1/k_drive + L ln(A1/A0) / (n E (A1 - A0)) (the drive and the tapered bar in
    series; Gosselin 1990): the bar's bending and torsion are taken by the passive joints."""
    rng = np.random.default_rng(24)
    machine = random_ups(rng)
    config = solve_spatial_legs(machine, random_poses(rng, 5, 0.5))
    for k, leg in enumerate(machine.legs):
        B, A = config.points[f"leg{k}.joint"], config.points[leg.platform_point]
        length = np.linalg.norm(A - B, axis=1)
        a0, a1 = leg.bar.area.start, leg.bar.area.end
        bar = length * np.log(a1 / a0) / (leg.bar.count * leg.bar.E * (a1 - a0))
        stiffness = 1.0 / (1.0 / leg.drive.stiffness + bar)
        u = unit(A - B)
        expected = np.zeros((len(A), 6, 6))
        expected[:, :3, :3] = stiffness[:, None, None] * u[:, :, None] * u[:, None, :]
        assert relative_error(leg_stiffness(leg_chain(config, k), A), expected) <= 1e-12


def test_a_6_ups_through_chains_has_the_stiffness_of_the_full_mobility_model():
    """Six UPS chains (universal joint, drive, bar as a beam, spherical joint) summed at P =
    analyze_spatial_machine's K (issue 23's model, Castigliano on two-force members), random
    machines at several poses, whether each leg is reduced at its platform point and moved to P
    or at P itself.  Legs without a bar (a drive alone: C_c singular, so the direct formula
    cannot even be formed) are reduced too."""
    rng = np.random.default_rng(2024)
    for _ in range(2):
        machine = random_ups(rng)
        poses = random_poses(rng, 6, 0.5)
        expected = analyze_spatial_machine(machine, poses, np.zeros(6)).stiffness
        config = solve_spatial_legs(machine, poses)
        assert relative_error(chain_model_stiffness(config), expected) <= 1e-12
        at_P = [replace(c, end=None) for c in spatial_chains(config)]
        assert relative_error(machine_stiffness(at_P, config.points["P"], length=0.25), expected) <= 1e-12
    lone = SpatialMachine(tuple(replace(leg, bar=None) for leg in machine.legs), machine.platform).check()
    expected = analyze_spatial_machine(lone, poses, np.zeros(6)).stiffness
    assert relative_error(chain_model_stiffness(solve_spatial_legs(lone, poses)), expected) <= 1e-12


def with_compliant_links(machine: SpatialMachine, rng) -> SpatialMachine:
    """The machine with tapered rods (bars) in every leg, cranks that bend (tapered, Iy != Iz)
    in RUS legs and rigid offsets in PUS legs."""
    legs = []
    for leg in machine.legs:
        rod = SpaceBar(E=70e9, area=LinearLaw(rng.uniform(1e-4, 2e-4), 1e-4))
        crank = SpaceBar(E=E, area=LinearLaw(8e-4, 5e-4), Iy=LinearLaw(rng.uniform(2e-8, 4e-8), 1e-8),
                         Iz=LinearLaw(rng.uniform(4e-8, 8e-8), 2e-8)) if leg.type == "RUS" else None
        offset = tuple(rng.uniform(-0.03, 0.03, 3)) if leg.type == "PUS" else leg.offset
        legs.append(replace(leg, bar=rod, crank=crank, offset=offset))
    return replace(machine, legs=tuple(legs)).check()


@pytest.mark.parametrize("kind", ["RUS", "PUS"])
def test_rus_with_bending_cranks_and_pus_through_chains_have_the_full_mobility_models_stiffness(kind):
    """RUS legs as chains -- the rotary drive about the crank axis at B, the crank a beam clamped
    in it (local z the crank axis, Iy != Iz, tapered), a universal joint at its end, the rod a
    beam, a spherical joint -- and PUS legs (drive along the rail, rigid offset, U, rod, S),
    summed over six legs = analyze_spatial_machine's K (its crank clamped in the drive, bending
    in and out of its plane) at several poses."""
    rng = np.random.default_rng(31)
    machine = with_compliant_links(random_pus_rus(rng, kind), rng)
    branch, z = ("-+-+-+", 0.35) if kind == "RUS" else ("+-+-+-", 0.45)
    poses = random_poses(rng, 5, z)
    expected = analyze_spatial_machine(machine, poses, np.zeros(6), branch).stiffness
    assert relative_error(chain_model_stiffness(solve_spatial_legs(machine, poses, branch)), expected) <= 1e-12


def direct_reduction_mp(C: np.ndarray, J: np.ndarray, dps: int = 40) -> np.ndarray:
    """K_c - K_c J (J^T K_c J)^-1 J^T K_c, K_c = C^-1 (Pashkevich, Chablat, Wenger 2009), in
    mpmath at ``dps`` digits from the double entries of C and J."""
    with mpmath.workdps(dps):
        Kc = mpmath.matrix(C.tolist()) ** -1
        Jm = mpmath.matrix(J.tolist())
        K = Kc - Kc * Jm * (Jm.T * Kc * Jm) ** -1 * Jm.T * Kc
        return np.array(K.tolist(), dtype=float)


def direct_reduction(C: np.ndarray, J: np.ndarray) -> np.ndarray:
    """The same formula in double precision."""
    Kc = np.linalg.inv(C)
    return Kc - Kc @ J @ np.linalg.solve(J.T @ Kc @ J, J.T @ Kc)


@pytest.mark.parametrize("m", [1, 3, 5])
def test_the_null_space_reduction_equals_the_direct_formula_in_30_digit_arithmetic(m):
    """On a well-conditioned chain (C = X X^T + I, random J of m columns) K_leg = N (N^T C N)^-1
    N^T equals K_c - K_c J (J^T K_c J)^-1 J^T K_c evaluated in mpmath at 40 digits."""
    rng = np.random.default_rng(m)
    X = rng.normal(size=(6, 6))
    C, J = X @ X.T + np.eye(6), rng.normal(size=(6, m))
    K = reduce_passive(C[None], J[None])[0]
    assert relative_error(K, direct_reduction_mp(C, J)) <= 1e-13
    assert np.abs(K @ J).max() <= 1e-13 * np.abs(K).max()  # the passive joints move freely


def stiff_where_the_joints_move(rng, eps: float):
    """C = Q [[eps S1, sqrt(eps) X], [sqrt(eps) X^T, S2]] Q^T with J = Q[:, :3] G: a chain whose
    parts are eps times as compliant in the directions its passive joints move as in the others
    (a stiff drive or bar next to a bending one), cond(C) ~ 1/eps."""
    Q = np.linalg.qr(rng.normal(size=(6, 6)))[0]
    S1, S2 = (Y @ Y.T + np.eye(3) for Y in rng.normal(size=(2, 3, 3)))
    X = 0.3 * rng.normal(size=(3, 3))
    M = np.block([[eps * S1, np.sqrt(eps) * X], [np.sqrt(eps) * X.T, S2]])
    return Q @ M @ Q.T, Q[:, :3] @ rng.normal(size=(3, 3))


def test_the_null_space_reduction_keeps_its_digits_where_the_direct_formula_loses_them():
    """cond(C) ~ 5e12: the direct formula in double keeps ~4 digits (it subtracts matrices 1e12
    times larger than K_leg), the reduction all but one against the 40-digit direct one."""
    rng = np.random.default_rng(12)
    C, J = stiff_where_the_joints_move(rng, 1e-12)
    expected = direct_reduction_mp(C, J)
    assert relative_error(reduce_passive(C[None], J[None])[0], expected) <= 1e-14
    assert relative_error(direct_reduction(C, J), expected) > 1e-6


def test_a_rod_between_two_spherical_joints_has_its_axial_stiffness_only():
    """A rod between spherical joints (a Delta's parallelogram bar): six passive twists of rank
    five (the rod's spin is in both joints), K = (E A / L) u u^T at its end (Hooke)."""
    rng = np.random.default_rng(6)
    B = rng.normal(size=(3, 3))
    A = B + 0.6 * unit(rng.normal(size=(3, 3)))
    chain = Chain((Link(uniform_bar(E, 2e-4, 1e-9, 2e-9, 3e-9), B, A, (0.0, 0.0, 1.0)),),
                  (Joint("S", B), Joint("S", A)))
    u = unit(A - B)
    expected = np.zeros((3, 6, 6))
    expected[:, :3, :3] = E * 2e-4 / 0.6 * u[:, :, None] * u[:, None, :]
    assert relative_error(leg_stiffness(chain, A), expected) <= 1e-12


def test_a_bushing_alone_is_its_stiffness_turned_and_moved_and_a_rigid_entry_adds_nothing():
    """A bushing of diagonal stiffness k in axes R at a point Q: K = turn(diag(k), R) at Q, moved
    to any point; in series with a link, an infinite entry (rigid) leaves the link's stiffness
    in that direction (1/k + c = c)."""
    rng = np.random.default_rng(9)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    k = np.array([1e8, 2e8, 3e8, 1e5, 2e5, 3e5])
    Q, at = rng.normal(size=3), rng.normal(size=(2, 3))
    K = leg_stiffness(Chain((Bushing.from_stiffness(k, Q, R),), end=Q), at)
    assert relative_error(K, move_stiffness(turn(np.diag(k), R), at - Q)) <= 1e-12
    end = np.array([[0.5, 0.0, 0.0]])
    link = Link(uniform_bar(E, 2e-4, 1e-8, 2e-8, 3e-8, G=G), np.zeros(3), end[0], (0.0, 0.0, 1.0))
    rigid_axially = Bushing.from_stiffness([np.inf, 1e9, 1e9, 1e9, 1e9, 1e9], np.zeros(3))
    K = leg_stiffness(Chain((link, rigid_axially)), end)
    assert K[0, 0, 0] == pytest.approx(E * 2e-4 / 0.5, rel=1e-12)
    with pytest.raises(ValueError, match="6 values > 0"):
        Bushing.from_stiffness([1.0, 2.0, 0.0, 1.0, 1.0, 1.0], Q)


def random_parallelogram(rng, n: int):
    """Two tapered bars of different areas, proximal joints A1, A2 = A1 + d (n, 3) and a common
    rod vector of ~0.5 m (n, 3): a parallelogram at n poses."""
    bars = tuple(SpaceBar(E=70e9, area=LinearLaw(rng.uniform(1e-4, 3e-4), rng.uniform(1e-4, 3e-4)))
                 for _ in range(2))
    A1 = rng.normal(size=(n, 3)) * 0.1
    A2 = A1 + rng.normal(size=(n, 3)) * 0.1
    rod = 0.5 * unit(rng.normal(size=(n, 3)))
    return Parallelogram(bars, A1, A2, rod)


def rod_chain(bar, A, B) -> Chain:
    """A bar between two spherical joints, as a chain of its parts."""
    return Chain((Link(bar, A, B, unit(np.cross(B - A, [0.3, 0.5, 0.7]))),), (Joint("S", A), Joint("S", B)), end=B)


def test_a_parallelogram_in_closed_form_equals_its_two_bars_in_parallel():
    """The closed-form parallelogram (a pull along u and a couple about its normal, four free
    twists) reduced as one chain part = its two S-S bars as two chains from the same body,
    summed (each its own rank-one E A / l stiffness), at random points and poses."""
    rng = np.random.default_rng(41)
    pa = random_parallelogram(rng, 5)
    at = rng.normal(size=(5, 3))
    A1, A2 = np.asarray(pa.first), np.asarray(pa.second)
    expected = machine_stiffness([rod_chain(pa.bars[0], A1, A1 + pa.rod), rod_chain(pa.bars[1], A2, A2 + pa.rod)], at)
    K = leg_stiffness(Chain((pa,), end=A1 + pa.rod), at)
    assert relative_error(K, expected) <= 1e-12
    assert np.linalg.matrix_rank(K[0], tol=1e-9 * np.abs(K[0]).max()) == 2


def test_a_drive_in_series_with_a_parallelogram_has_the_condensed_two_body_stiffness():
    """P-Pa leg (linear Delta, Orthoglide): a slider on a rail e held by its drive k_d, then a
    parallelogram.  Independently: the energy k_d s^2 / 2 + (t - s e6)^T K_pa (t - s e6) / 2 of
    the slider's travel s and the platform's twist t, K_pa = sum_i k_i zeta_i zeta_i^T (the bars'
    line wrenches, k_i = 1 / (l ln(A1/A0) / (E (A1 - A0)))), minimized over s:
    K = K_pa - K_pa e6 e6^T K_pa / (k_d + e6^T K_pa e6), e6 = (e, 0)."""
    rng = np.random.default_rng(42)
    pa = random_parallelogram(rng, 4)
    e = unit(rng.normal(size=3))
    k_d = 3e7
    A1, A2, rod = np.asarray(pa.first), np.asarray(pa.second), np.asarray(pa.rod)
    at = A1 + rod
    l = np.linalg.norm(rod, axis=1)
    u = rod / l[:, None]
    K_pa = np.zeros((4, 6, 6))
    for bar, B in zip(pa.bars, (A1 + rod, A2 + rod)):
        a0, a1 = bar.area.start, bar.area.end
        k = 1.0 / (l * np.log(a1 / a0) / (bar.E * (a1 - a0)))
        zeta = np.concatenate([u, np.cross(B - at, u)], axis=1)
        K_pa += k[:, None, None] * zeta[:, :, None] * zeta[:, None, :]
    e6 = np.concatenate([e, np.zeros(3)])
    Ke = K_pa @ e6
    expected = K_pa - Ke[:, :, None] * Ke[:, None, :] / (k_d + Ke @ e6)[:, None, None]
    K = leg_stiffness(Chain((DriveSpring(Drive("linear", k_d), e), pa), end=at), at)
    assert relative_error(K, expected) <= 1e-12


def test_a_parallelogram_whose_bars_share_a_line_is_refused():
    bar = uniform_bar(E, 1e-4, 1e-9, 1e-9, 1e-9)
    pa = Parallelogram((bar, bar), np.zeros(3), np.array([0.0, 0.0, 0.2]), np.array([0.0, 0.0, 0.5]))
    with pytest.raises(ValueError, match="lie on one line"):
        leg_stiffness(Chain((pa,)), np.zeros((1, 3)))


def test_bad_joints_and_links_are_refused_with_their_cause():
    at = np.zeros((1, 3))
    with pytest.raises(ValueError, match="unknown passive joint 'X'"):
        Joint("X", at, np.eye(3)[:1]).twists(at)
    with pytest.raises(ValueError, match="a joint U has 2 axis"):
        Joint("U", at, np.eye(3)).twists(at)
    with pytest.raises(ValueError, match="vecxz lies along the link"):
        member_axes(np.zeros(3), np.array([0.0, 0.0, 1.0]), (0.0, 0.0, 2.0))


def test_a_prs_leg_holds_the_force_along_its_revolute_axis_by_its_bars_bending():
    """A PRS leg (the 3-PRS head's): a slider on a rail e held by its drive k_d, a revolute of
    axis r on it, a uniform bar of length L normal to r, a spherical joint at A.  It holds the
    forces through A along the bar b and along r (the wrenches R and S cannot move): along b the
    drive (b . e)^2 / k_d and the bar L / EA in series, along r the bar as a cantilever bent out
    of the revolute's plane, L^3 / (3 E I) (Gere & Timoshenko), uncoupled:
    K = N diag(1 / c) N^T, N = [(b, 0), (r, 0)] at A; the whole leg turned at random."""
    L, A_, Iy, Iz, J, k_d = 0.6, 4e-4, 2e-8, 9e-8, 5e-8, 4e7
    rng = np.random.default_rng(77)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    e, r = R @ [0.0, 0.0, 1.0], R @ [1.0, 0.0, 0.0]
    slider = rng.normal(size=3)
    b = R @ unit([0.0, 0.6, 0.8])
    A = slider + L * b
    chain = Chain((DriveSpring(Drive("linear", k_d), e), Link(uniform_bar(E, A_, Iy, Iz, J, G=G), slider, A, r)),
                  (Joint("R", slider, r[None]), Joint("S", A)), end=A)
    c = np.array([(b @ e) ** 2 / k_d + L / (E * A_), L**3 / (3 * E * Iy)])
    N = np.zeros((6, 2))
    N[:3, 0], N[:3, 1] = b, r
    expected = N @ np.diag(1.0 / c) @ N.T
    assert relative_error(leg_stiffness(chain, A[None])[0], expected) <= 1e-12


def linear_delta_legs(rng, P: np.ndarray, single: bool):
    """Three P-Pa legs (a linear Delta / Orthoglide at one pose): rails e_i, the platform's
    distal joints P + p_i -+ d_i / 2, rods of 0.5 m along random u_i, equal tapered bars; with
    ``single`` each parallelogram is one bar on its centre line (two bars' area, count 2) with
    spherical ends."""
    chains, couples = [], []
    bar = SpaceBar(E=70e9, area=LinearLaw(2e-4, 1.2e-4), count=1)
    for i in range(3):
        e, u = unit(rng.normal(size=3)), unit(np.eye(3)[i] + 0.3 * rng.normal(size=3))
        p, d = 0.1 * rng.normal(size=3), 0.12 * unit(np.cross(u, rng.normal(size=3)))
        B1, B2 = P + p - d / 2, P + p + d / 2
        drive = DriveSpring(Drive("linear", rng.uniform(1e7, 1e8)), e)
        if single:
            centre = P + p
            chains.append(Chain((drive, Link(replace(bar, count=2), centre - 0.5 * u, centre, d)),
                                (Joint("S", centre - 0.5 * u), Joint("S", centre)), end=centre))
        else:
            chains.append(Chain((drive, Parallelogram((bar, bar), B1 - 0.5 * u, B2 - 0.5 * u, 0.5 * u)), end=P + p))
        k = 1.0 / bar.axial_compliance(0.5)
        couples.append((k * np.linalg.norm(d) ** 2 / 2, np.cross(d, u) / np.linalg.norm(d)))
    return chains, couples


def test_a_linear_delta_whose_parallelograms_become_single_bars_loses_exactly_their_couples():
    """A 3-P-Pa machine minus the same machine with each parallelogram one bar on its centre line
    = sum_i k_n,i (0, n_i)(0, n_i)^T: the couples about the parallelograms' normals n_i, of
    stiffness k1 k2 D^2 / (k1 + k2) (two equal bars: k D^2 / 2), the pulls along the bars (in
    series with the drives) being equal; the single-bar machine is a mechanism of three free
    DOF, the parallelogram one holds all six (issue 24's Delta test)."""
    rng = np.random.default_rng(3)
    P = np.array([[0.05, -0.02, 0.4]])
    pa, couples = linear_delta_legs(rng, P[0], single=False)
    bars, _ = linear_delta_legs(np.random.default_rng(3), P[0], single=True)
    K_pa, K_bar = machine_stiffness(pa, P)[0], machine_stiffness(bars, P)[0]
    expected = np.zeros((6, 6))
    for k_n, n in couples:
        expected[3:, 3:] += k_n * np.outer(n, n)
    assert relative_error(K_pa - K_bar, expected) <= 1e-12 * np.abs(K_pa).max() / np.abs(expected).max()
    w = np.linalg.eigvalsh(K_bar)
    assert np.sum(np.abs(w) <= 1e-12 * w.max()) == 3
    assert np.linalg.eigvalsh(K_pa).min() > 0
