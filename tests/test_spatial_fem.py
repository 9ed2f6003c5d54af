"""The FE model of a described spatial machine (compare.models.spatial_fem) against hand
calculations, Gosselin's stiffness, the generic analytic model and itself (batched = single)."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.parts import Drive
from analytic.spatial import (SpaceBar, SpatialLeg, SpatialMachine, Universal, analyze_spatial_machine,
                              rotation_matrices, solve_spatial_legs)
from analytic.spatial.description import default_crank_zero, default_universal_axis
from fem.errors import ModelError

from compare.casefiles.case import FemOptions
from compare.models.spatial_fem import (LOAD_CASES, analyze_spatial_fem, analyze_spatial_fem_batch, build_spatial_frame,
                                        iter_spatial_solutions)


def relative(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def random_bar(rng, length_scale: float = 1.0, full: bool = False) -> SpaceBar:
    """A tapered bar of random material and section; ``full``: Iy, Iz, J and G given (else the
    solid square's)."""
    area = LinearLaw(rng.uniform(2e-4, 6e-4), rng.uniform(1e-4, 3e-4))
    if not full:
        return SpaceBar(E=rng.uniform(70e9, 210e9), area=area, count=int(rng.integers(1, 3)))
    inertia = [LinearLaw(*(rng.uniform(0.5, 2.0, 2) * 1e-8 * length_scale)) for _ in range(3)]
    return SpaceBar(E=rng.uniform(70e9, 210e9), G=rng.uniform(25e9, 80e9), area=area, Iy=inertia[0], Iz=inertia[1],
                    J=inertia[2], count=int(rng.integers(1, 3)))


def random_machine(rng, kind: str) -> SpatialMachine:
    """Six legs of one type on random geometry: base points near a circle, platform points near a
    smaller one; random drives (a rigid one on leg 2), bars or rods (tapered, some with their own
    Iy, Iz, J), PUS offsets, RUS cranks (one rigid where its rod is compliant)."""
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    for k in range(6):
        angle = np.pi / 3 * k + rng.uniform(-0.2, 0.2)
        radial = np.array([np.cos(angle), np.sin(angle), 0.0])
        top = angle + (0.4 if k % 2 else -0.4) + rng.uniform(-0.1, 0.1)
        platform[f"A{k}"] = (0.25 * np.cos(top), 0.25 * np.sin(top), rng.uniform(-0.03, 0.03))
        drive = None if k == 2 else Drive("rotary" if kind == "RUS" else "linear",
                                          rng.uniform(1e4, 1e6) if kind == "RUS" else rng.uniform(1e6, 1e8))
        bar = random_bar(rng, full=bool(k % 2))
        if kind == "UPS":
            base = tuple(0.6 * radial + rng.uniform(-0.05, 0.05, 3))
            legs.append(SpatialLeg("UPS", f"A{k}", base, Universal(default_universal_axis("UPS", base)), drive=drive,
                                   bar=None if k == 4 else bar))
        elif kind == "PUS":
            rail = np.array([0.0, 0.0, 1.0]) + rng.uniform(-0.2, 0.2, 3) * [1, 1, 0]
            rail /= np.linalg.norm(rail)
            base = tuple(0.55 * radial)
            offset = tuple(rng.uniform(-0.03, 0.03, 3)) if k % 3 else (0.0, 0.0, 0.0)
            legs.append(SpatialLeg("PUS", f"A{k}", base, Universal(default_universal_axis("PUS", base)),
                                   rail=tuple(rail), offset=offset, rod_length=0.5 + rng.uniform(-0.05, 0.05),
                                   drive=drive, bar=bar))
        else:
            axis = np.cross([0.0, 0.0, 1.0], radial) + rng.uniform(-0.1, 0.1, 3)
            axis /= np.linalg.norm(axis)
            base = tuple(0.45 * radial)
            crank = None if k == 3 else random_bar(rng, 1e2, full=True)
            legs.append(SpatialLeg("RUS", f"A{k}", base, Universal(tuple(axis)), axis=tuple(axis),
                                   crank_zero=default_crank_zero(axis), crank_length=0.2 + rng.uniform(-0.02, 0.02),
                                   rod_length=0.45 + rng.uniform(-0.03, 0.03), drive=drive,
                                   bar=None if k == 5 else bar, crank=crank))
    return SpatialMachine(tuple(legs), platform).check()


def random_poses(rng, n: int, z: float) -> np.ndarray:
    return np.column_stack([rng.uniform(-0.04, 0.04, (n, 2)), z + rng.uniform(-0.04, 0.04, n),
                            rng.uniform(-0.1, 0.1, (n, 3))])


HEIGHT = {"UPS": 0.5, "PUS": 0.42, "RUS": 0.33}


def reachable_config(rng, machine: SpatialMachine, kind: str, branch: str, n: int = 4):
    for _ in range(20):
        config = solve_spatial_legs(machine, random_poses(rng, 3 * n, HEIGHT[kind]), branch, strict=False)
        keep = np.flatnonzero(config.reachable)
        if keep.size >= n:
            return config.take(keep[:n])
    raise AssertionError(f"no reachable poses on branch {branch!r}")


def series_compliance(leg, L: float) -> float:
    """1/k_leg of a UPS leg of length L by hand: 1/k + L ln(A1/A0) / (count E (A1 - A0)) (the
    tapered bar's int dx / (count E A)); a missing part adds nothing."""
    c = 0.0 if leg.drive is None else 1.0 / leg.drive.stiffness
    if leg.bar is not None:
        a0, a1, bar = leg.bar.area.start, leg.bar.area.end, leg.bar
        c += L * np.log(a1 / a0) / (bar.count * bar.E * (a1 - a0))
    return c


def wrench(rng) -> np.ndarray:
    return rng.normal(size=6) * np.array([1e3, 1e3, 1e3, 1e2, 1e2, 1e2])


def test_each_ups_leg_is_its_drive_and_bar_in_series():
    """The hand calculation of a leg in series: the FE platform point's motion along the leg is
    its FE force over k_leg, 1/k_leg = 1/k + L ln(A1/A0) / (count E (A1 - A0)) (the tapered bar's
    int dx/(E A); L/(E A) where uniform), 1/k alone for a rigid bar, L/(EA) alone for a rigid
    drive (legs 2 and 4 of random_machine)."""
    rng = np.random.default_rng(41)
    machine = random_machine(rng, "UPS")
    config = reachable_config(rng, machine, "UPS", "")
    fe = analyze_spatial_fem(machine, config, wrench(rng), FemOptions(3, "exact", 3))
    d = fe.displacement
    for i in range(len(config.poses)):
        for k, leg in enumerate(machine.legs):
            A, B = config.points[leg.platform_point][i], np.array(leg.base)
            L = np.linalg.norm(A - B)
            w = (A - B) / L
            stretch = (d[i, :3] + np.cross(d[i, 3:], A - config.points["P"][i])) @ w
            assert stretch == pytest.approx(fe.joint_forces[i, k] * series_compliance(leg, L), rel=1e-9)


def test_rigid_ups_legs_on_drives_give_gosselins_stiffness():
    """K = J^T diag(k_i) J (Gosselin 1990, 'Stiffness mapping for parallel manipulators'), J the
    inverse Jacobian with rows [u_i, (R p_i) x u_i] computed here from the geometry (not from
    analytic.spatial), k_i the drive and bar in series, 1/k_i = 1/k + L_i ln(A1/A0) / (count E
    (A1 - A0)); to 1e-9 relative."""
    rng = np.random.default_rng(23)
    machine = random_machine(rng, "UPS")
    config = reachable_config(rng, machine, "UPS", "")
    K = analyze_spatial_fem(machine, config, np.zeros(6), FemOptions(2, "exact", 1)).stiffness
    for pose, K_pose in zip(config.poses, K):
        R = rotation_matrices(pose[None, 3:])[0]
        J, k = [], []
        for leg in machine.legs:
            p = R @ np.array(machine.platform[leg.platform_point])
            v = pose[:3] + p - np.array(leg.base)
            L = np.linalg.norm(v)
            J.append(np.concatenate([v / L, np.cross(p, v / L)]))
            k.append(1.0 / series_compliance(leg, L))
        J = np.array(J)
        assert relative(K_pose, J.T @ np.diag(k) @ J) <= 1e-9


def _compare(a, b, tol: float) -> dict[str, float]:
    out = {}
    for name in ("compliance", "stiffness", "displacement", "joint_forces", "energies"):
        out[name] = relative(getattr(a, name), getattr(b, name))
    drives = ~np.isnan(b.nut_forces)
    assert np.array_equal(np.isnan(a.nut_forces), ~drives)
    out["nut_forces"] = relative(a.nut_forces[drives], b.nut_forces[drives])
    assert max(out.values()) <= tol, out
    return out


@pytest.mark.parametrize("kind", ["UPS", "PUS", "RUS"])
@pytest.mark.parametrize("elements", [1, 3])
def test_fe_equals_the_generic_analytic_model_single_and_batched(kind, elements):
    """FE = analytic.spatial.model to 1e-9 relative (compliance, stiffness, deflection, leg
    forces, drive forces, energies of every part) for random machines of each leg type, random
    poses, on the branch of every leg's + mode and of every leg's - mode (PUS, RUS), meshed by
    1 and 3 elements per bar, rod and crank -- the single and the batched FE path.  The two
    models share only the description: the analytic one is Castigliano over A f = W (issue
    23), the FE one a frame of beams, joints and springs."""
    rng = np.random.default_rng({"UPS": 1, "PUS": 2, "RUS": 3}[kind] + 10 * elements)
    machine = random_machine(rng, kind)
    for branch in ([""] if kind == "UPS" else ["++++++", "------"]):
        config = reachable_config(rng, machine, kind, branch, n=3)
        W = wrench(rng)
        analytic = analyze_spatial_machine(machine, config.poses, W, branch)
        options = FemOptions(elements, "exact", elements)
        _compare(analyze_spatial_fem(machine, config, W, options), analytic, 1e-9)
        _compare(analyze_spatial_fem_batch(machine, config, W, options), analytic, 1e-9)


@pytest.mark.parametrize("kind", ["UPS", "PUS", "RUS"])
def test_batched_fe_equals_single_fe(kind):
    """The batched path (one plan, the first pose's joint axes kept) gives the single path's
    numbers -- every field, the ground reactions too -- to 1e-12 of each field's largest value."""
    rng = np.random.default_rng({"UPS": 4, "PUS": 5, "RUS": 6}[kind])
    machine = random_machine(rng, kind)
    config = reachable_config(rng, machine, kind, "" if kind == "UPS" else "+-+-+-", n=5)
    W, options = wrench(rng), FemOptions(2, "exact", 2)
    single = analyze_spatial_fem(machine, config, W, options)
    batch = analyze_spatial_fem_batch(machine, config, W, options, chunk=2)
    _compare(batch, single, 1e-12)
    assert relative(batch.reactions, single.reactions) <= 1e-12
    assert np.all(batch.status == 0) and batch.components == single.components
    keep = np.arange(5) % 2 == 0
    assert np.array_equal(batch.take(keep).reactions, batch.reactions[keep])


@pytest.mark.parametrize("kind", ["UPS", "PUS", "RUS"])
def test_ground_reactions_balance_the_wrench(kind):
    """Equilibrium of the whole machine: the wrench at P and the ground's wrenches on the legs
    (each about its ground node, moved to P) sum to zero; every leg's reaction force is its
    two-force member's F along the leg."""
    rng = np.random.default_rng({"UPS": 7, "PUS": 8, "RUS": 9}[kind])
    machine = random_machine(rng, kind)
    config = reachable_config(rng, machine, kind, "" if kind == "UPS" else "-+-+-+", n=2)
    W = wrench(rng)
    fe = analyze_spatial_fem(machine, config, W, FemOptions(1, "exact", 1))
    frame = fe.frames[0]
    for i in range(len(config.poses)):
        total = W.copy()
        for k in range(6):
            g = fe.frames[i].model.nodes[fe.frames[i].nodes[f"leg{k}.ground"]]
            f, m = fe.reactions[i, k, :3], fe.reactions[i, k, 3:]
            total += np.concatenate([f, m + np.cross(np.subtract(g, config.points["P"][i]), f)])
            w = config.points[machine.legs[k].platform_point][i] - config.points[f"leg{k}.joint"][i]
            assert np.abs(f + fe.joint_forces[i, k] * w / np.linalg.norm(w)).max() <= 1e-9 * np.abs(W).max()
        assert np.abs(total).max() <= 1e-9 * np.abs(W).max()
    assert frame.nodes["P"] == 0
    for i, sol in enumerate(iter_spatial_solutions(machine, config, W, FemOptions(1, "exact", 1))):
        assert sol.u.shape[0] == len(LOAD_CASES)
        assert np.array_equal(sol.u[:6, frame.nodes["P"]].T, fe.compliance[i])
        assert np.array_equal(sol.u[LOAD_CASES.index("wrench"), frame.nodes["P"]], fe.displacement[i])


def test_a_stepped_mesh_is_exact_on_uniform_bars_only():
    """taper: stepped takes each element's section at its middle: on uniform bars that is the
    exact section, so the two meshes give one compliance (to rounding); on tapered bars it is
    not (the rods' int dx / (E A) differ), and the batched stepped mesh is the single one."""
    rng = np.random.default_rng(12)
    machine = random_machine(rng, "PUS")
    config = reachable_config(rng, machine, "PUS", "++++++", n=2)
    stepped = FemOptions(3, "stepped", 3)
    tapered = analyze_spatial_fem(machine, config, np.zeros(6), stepped).compliance
    assert relative(analyze_spatial_fem_batch(machine, config, np.zeros(6), stepped).compliance, tapered) <= 1e-12
    exact = analyze_spatial_fem(machine, config, np.zeros(6), FemOptions(3, "exact", 3)).compliance
    assert relative(tapered, exact) > 1e-6
    legs = tuple(SpatialLeg(**{**leg.__dict__, "bar": SpaceBar(E=leg.bar.E, area=LinearLaw(3e-4, 3e-4))})
                 for leg in machine.legs)
    machine = SpatialMachine(legs, machine.platform).check()
    config = reachable_config(rng, machine, "PUS", "++++++", n=2)
    exact = analyze_spatial_fem(machine, config, np.zeros(6), FemOptions(3, "exact", 3)).compliance
    assert relative(analyze_spatial_fem_batch(machine, config, np.zeros(6), stepped).compliance, exact) <= 1e-12


@pytest.mark.parametrize("kind", ["PUS", "RUS"])
def test_a_leg_without_a_beam_is_refused_by_key_path(kind):
    """A PUS leg without its rod's section (an RUS leg without crank and rod) is a chain of rigid
    joints from the ground to the platform: refused, naming legs[k].bar."""
    rng = np.random.default_rng(13)
    machine = random_machine(rng, kind)
    legs = list(machine.legs)
    legs[1] = SpatialLeg(**{**legs[1].__dict__, "bar": None, "crank": None})
    machine = SpatialMachine(tuple(legs), machine.platform).check()
    config = reachable_config(rng, machine, kind, "++++++", n=1)
    with pytest.raises(ModelError, match=r"legs\[1\]\.bar: the FE model needs"):
        build_spatial_frame(machine, config, FemOptions(1, "exact", 1))


def test_the_cubic_hexapod_at_the_cube_centre_has_the_closed_form_stiffness():
    """K = k diag(2, 2, 2, L^2/2, L^2/2, 2 L^2) at the cube's centre, z along the cube's
    diagonal (the cubic configuration; Geng & Haynes 1994, Jafari & McInroy 2003; issue 23), from
    the FE model of six drives on rigid bars -- single and batched."""
    from test_spatial_analytic import cubic_hexapod

    for edge, k in ((1.0, 1e7), (0.37, 2.5e8)):
        machine = cubic_hexapod(edge, k)
        config = solve_spatial_legs(machine, np.zeros(6))
        expected = k * np.diag([2.0, 2.0, 2.0, edge**2 / 2, edge**2 / 2, 2 * edge**2])
        for analyze in (analyze_spatial_fem, analyze_spatial_fem_batch):
            K = analyze(machine, config, np.zeros(6), FemOptions(1, "exact", 1)).stiffness[0]
            assert relative(K, expected) <= 1e-12
