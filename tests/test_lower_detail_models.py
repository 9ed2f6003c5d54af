"""The relaxed assumptions of the lower-mobility machines (analytic.spatial.lower.detail against the
FE frames of compare.models.lower_frame with the same detail): joint bushings in series with the
ideal joints of a 3-PRS, a linear and a rotary Delta and a Tricept, a Delta's beam cross-bars, in
all 36 entries on random machines; and the hand forms of what a bushing and a beam cross-bar cost
in the legs' own directions (the blocks of test_lower_mobility_prs and test_lower_mobility_delta)."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from analytic.spatial.links import uniform_bar
from analytic.spatial.lower import delta_wrenches, direction_blocks, prs_wrenches, reduce_machine, solve_delta
from analytic.spatial.lower import solve_prs, solve_tricept
from analytic.spatial.lower.detail import DETAILED
from compare.models.lower_frame import analyze_lower_fem

from test_lower_fem_delta import random_linear_delta, random_poses, random_rotary_delta
from test_lower_fem_prs import random_bar, random_prs
from test_lower_fem_prs import random_poses as prs_poses
from test_lower_fem_tricept import random_poses as tricept_poses
from test_lower_fem_tricept import random_tricept
from test_lower_mobility_delta import BAR, linear_delta
from test_lower_mobility_prs import AREA, E, IY, symmetric_prs


def coupled_bushing(rng) -> np.ndarray:
    """A symmetric positive definite 6x6 with every entry coupled: translations ~1e7-1e8 N/m,
    rotations ~1e3-1e5 N m/rad."""
    A = rng.normal(size=(6, 6))
    D = np.diag(np.sqrt([rng.uniform(1e7, 1e8)] * 3 + [rng.uniform(1e3, 1e5)] * 3))
    return D @ (A @ A.T / 6 + np.eye(6)) @ D


def detail(**parts) -> SimpleNamespace:
    values = {"revolute": None, "universal": None, "spherical": None, "cross_bars": None, "platform": None}
    values.update(parts)
    return SimpleNamespace(**values)


def compliances(kind, machine, config, d):
    """(analytic, FE) (n, 6, 6) compliances at P of the detailed machine."""
    C = reduce_machine(DETAILED[kind](config, d), np.asarray(config.poses)[:, :3], machine.size).compliance
    bushings = {k: getattr(d, k) for k in ("revolute", "universal", "spherical") if getattr(d, k) is not None}
    beam = d.cross_bars is not None
    F = analyze_lower_fem(machine, config, np.zeros(6), bushings=bushings or None,
                          cross_bars="beam" if beam else "rigid", cross_section=d.cross_bars,
                          platform=d.platform).compliance
    return C, F


def assert_equal_and_changed(C, F, ideal):
    """FE = analytic to 1e-9 of the largest entry per pose (measured 1e-14 .. 5e-11), and the
    detail changed the compliance (so the test can fail)."""
    top = np.abs(F).max(axis=(1, 2))
    assert (np.abs(C - F).max(axis=(1, 2)) / top).max() < 1e-9
    assert (np.abs(F - ideal).max(axis=(1, 2)) / top).min() > 1e-3


def assert_diagonal_blocks(kind, machine, config, d, wrenches, tail, per_leg):
    """Both models' C_s (direction_blocks of the leg wrenches) at each of the two points is
    diag(drive compliances, constraint compliances), leg k's pair from ``per_leg(p, k, leg, u)``
    with u the unit vector from the leg's ``tail`` point to its platform point (to 1e-9 of the
    largest)."""
    for C in compliances(kind, machine, config, d):
        Cs = direction_blocks(C, *wrenches)["C_s"]
        for p in range(2):
            expected = np.zeros(6)
            for k, leg in enumerate(machine.legs):
                u = config.points[f"leg{k}.platform"][p] - config.points[f"leg{k}.{tail}"][p]
                expected[k], expected[3 + k] = per_leg(p, k, leg, u / np.linalg.norm(u))
            np.testing.assert_allclose(Cs[p], np.diag(expected), rtol=0, atol=1e-9 * expected.max())


@pytest.mark.parametrize("seed", [0, pytest.param(1, marks=pytest.mark.slow)])
def test_bushings_on_a_random_3prs_fe_equals_the_detailed_chains(seed):
    rng = np.random.default_rng(40 + seed)
    machine = random_prs(rng, bars=bool(seed))   # rigid bars: the bushings alone yield across the legs
    config = solve_prs(machine, prs_poses(rng, 2), "---")
    ideal = analyze_lower_fem(machine, config, np.zeros(6)).compliance if seed else None
    d = detail(revolute=coupled_bushing(rng), spherical=coupled_bushing(rng), platform=random_bar(rng) if seed else None)
    C, F = compliances("3-PRS", machine, config, d)
    if ideal is None:  # rigid bars: the ideal machine holds its constraint directions rigidly (C = 0 there)
        ideal = np.zeros_like(F)
    assert_equal_and_changed(C, F, ideal)


DELTAS = {"P-Pa": (random_linear_delta, (0.01, -0.02, -0.2)), "R-Pa": (random_rotary_delta, (0.02, 0.03, -0.55))}


def test_bushings_with_beam_cross_bars_on_a_random_linear_delta_fe_equals_the_detailed_parallelograms():
    """Both switches at once (random coupled bushings, a random tapered, shear-flexible section)."""
    rng = np.random.default_rng(7)
    machine = random_linear_delta(rng)
    config = solve_delta(machine, random_poses(rng, DELTAS["P-Pa"][1], 2), "+++")
    ideal = analyze_lower_fem(machine, config, np.zeros(6)).compliance
    d = detail(universal=coupled_bushing(rng), spherical=coupled_bushing(rng), cross_bars=random_bar(rng))
    assert_equal_and_changed(*compliances("Delta", machine, config, d), ideal)


@pytest.mark.slow
@pytest.mark.parametrize("kind", DELTAS)
def test_bushings_and_beam_cross_bars_on_a_random_delta_fe_equals_the_detailed_parallelograms(kind):
    """Bushings alone, beam cross-bars alone (random tapered, shear-flexible sections), both, the
    platform's spokes with them; and rigid rods with bushings (the joints alone yield along the rods)."""
    make, centre = DELTAS[kind]
    rng = np.random.default_rng(8)
    machine = make(rng)
    config = solve_delta(machine, random_poses(rng, centre, 2), "+++")
    ideal = analyze_lower_fem(machine, config, np.zeros(6)).compliance
    U, S, section = coupled_bushing(rng), coupled_bushing(rng), random_bar(rng)
    for d in (detail(universal=U, spherical=S), detail(cross_bars=section), detail(universal=U, cross_bars=section),
              detail(platform=random_bar(rng), spherical=S, cross_bars=section)):
        assert_equal_and_changed(*compliances("Delta", machine, config, d), ideal)
    rigid = make(np.random.default_rng(7), bars=False)
    config = solve_delta(rigid, random_poses(rng, centre, 2), "+++")
    C, F = compliances("Delta", rigid, config, detail(universal=U, spherical=S))
    assert_equal_and_changed(C, F, np.zeros_like(F))


def test_bushings_on_a_random_tricept_fe_equals_the_detailed_chains():
    """The UPS legs' universal and spherical joints and the central universal joint."""
    rng = np.random.default_rng(11)
    machine = random_tricept(rng)
    config = solve_tricept(machine, tricept_poses(rng, 2))
    ideal = analyze_lower_fem(machine, config, np.zeros(6)).compliance
    C, F = compliances("Tricept", machine, config, detail(universal=coupled_bushing(rng),
                                                           spherical=coupled_bushing(rng)))
    assert_equal_and_changed(C, F, ideal)


def test_a_3prs_legs_bushings_add_their_compliance_to_its_drive_and_constraint_directions():
    """Hand calculation (the blocks of test_lower_mobility_prs, W^T C W = blockdiag(M_k)):
    isotropic bushings k_t, k_r in series with leg k's revolute (at S_k) and spherical (at A_k)
    joints.  The drive's wrench, a force along the bar u_k through A_k, passes through both
    centres: + 1/k_tS + 1/k_tR.  The constraint's, a force along the revolute axis a_k through
    A_k, is at S_k that force and the moment L u_k x a_k (|.| = L, a_k normal to u_k):
    + 1/k_tS + 1/k_tR + L^2/k_rR.  No coupling (u . a = 0, and the drive's force has no moment at
    S).  Both models."""
    machine = symmetric_prs(stiffness=(3e7, 5e7, 7e7))
    config = solve_prs(machine, [[-0.31, 0.04, -0.07], [-0.29, -0.1, 0.02]], "---")
    kt_r, kr_r, kt_s, kr_s = 4e7, 3e4, 9e7, 1e3
    d = detail(revolute=np.diag([kt_r] * 3 + [kr_r] * 3), spherical=np.diag([kt_s] * 3 + [kr_s] * 3))
    L = 0.4
    def per_leg(p, k, leg, u):
        return (u[2] ** 2 / leg.drive.stiffness + L / (E * AREA) + 1 / kt_s + 1 / kt_r,
                L**3 / (3 * E * IY) + 1 / kt_s + 1 / kt_r + L**2 / kr_r)

    assert_diagonal_blocks("3-PRS", machine, config, d, prs_wrenches(config), "slider", per_leg)


def test_a_linear_deltas_beam_cross_bars_and_bushings_soften_each_rod_by_its_series_parts():
    """Hand calculation (the blocks of test_lower_mobility_delta): at P on the axis each rod's
    direction u is normal to its cross-bar h (tangent), so each half cross-bar (length |h|, a
    cantilever from its midpoint, local z = u) bends under the rod's force: |h|^3 / (3 E Iy)
    (Gere & Timoshenko), at both ends; the bushings add 1/k_t each.  With the rod's
    c_k = 1/k + 2 |h|^3 / (3 E Iy) + 1/k_tU + 1/k_tS per rod, the leg's pull sees
    (u . e)^2 / k_d + c_k / 2 and its couple 2 c_k / D^2.  Both models."""
    machine = linear_delta(stiffness=(3e7, 4e7, 6e7))
    config = solve_delta(machine, [[0.0, 0.0, -0.2], [0.0, 0.0, -0.25]], "+++")
    cross = uniform_bar(210e9, 2e-4, 4e-9, 9e-9, 1e-8)
    kt_u, kt_s = 5e7, 8e7
    d = detail(universal=np.diag([kt_u] * 3 + [1e3] * 3), spherical=np.diag([kt_s] * 3 + [2e2] * 3), cross_bars=cross)
    c_rod = BAR.axial_compliance(0.4) + 2 * 0.04**3 / (3 * 210e9 * 4e-9) + 1 / kt_u + 1 / kt_s
    def per_leg(p, j, leg, u):
        assert abs(u @ np.asarray(leg.half_bar)) < 1e-15
        D = np.linalg.norm(np.cross(2 * np.asarray(leg.half_bar), u))
        return u[2] ** 2 / leg.drive.stiffness + c_rod / 2, 2 * c_rod / D**2

    assert_diagonal_blocks("Delta", machine, config, d, delta_wrenches(config), "proximal", per_leg)


def test_a_3prs_platform_of_spokes_adds_each_spokes_cantilever_to_its_legs_directions():
    """Hand calculation (the blocks above): at (z, 0, 0) the symmetric 3-PRS's platform is level and
    each spoke from P to A_k (length r = 0.15 m, local z the platform's normal) is radial; the
    leg's bar force along u = cos(b) radial + sin(b) vertical stretches it by cos^2(b) r / (E A)
    and bends it out of the plane by sin^2(b) r^3 / (3 E Iy); its constraint force along the
    tangent a bends it in the plane by r^3 / (3 E Iz) (Gere & Timoshenko's cantilever); no
    coupling (principal axes).  Both models."""
    machine = symmetric_prs(stiffness=(3e7, 5e7, 7e7))
    config = solve_prs(machine, [[-0.3, 0.0, 0.0], [-0.34, 0.0, 0.0]], "+++")
    A_s, Iy_s, Iz_s, r = 6e-4, 2e-9, 5e-9, 0.15
    d = detail(platform=uniform_bar(E, A_s, Iy_s, Iz_s, 4e-9))
    L = 0.4
    def per_leg(p, k, leg, u):
        radial = np.asarray(leg.platform_point) / r
        cos_b, sin_b = u @ radial, u[2]
        assert abs(cos_b**2 + sin_b**2 - 1) < 1e-12
        return (u[2] ** 2 / leg.drive.stiffness + L / (E * AREA) + cos_b**2 * r / (E * A_s)
                + sin_b**2 * r**3 / (3 * E * Iy_s), L**3 / (3 * E * IY) + r**3 / (3 * E * Iz_s))

    assert_diagonal_blocks("3-PRS", machine, config, d, prs_wrenches(config), "slider", per_leg)
