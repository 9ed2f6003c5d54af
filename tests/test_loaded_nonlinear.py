"""The FE's nonlinear (co-rotational, ``solve_nonlinear``) deflection of a planar machine's
frame beside the second-order one in ``--loaded`` (issue 25): at a small load it is the linear
one, at a larger load it is the exact equilibrium of the machine's springs (a hand calculation
independent of fem), and a limit point is reported per pose, never a last iterate."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.optimize import fsolve

from compare.__main__ import main
from compare.casefiles.case import load_case
from compare.models.loaded_fem import nonlinear_fem_deflection

CASES = Path(__file__).resolve().parents[1] / "cases"
RPR = CASES / "machines/3rpr.yaml"


def _scaled(tmp_path, factor: float, source: Path = RPR, name: str = "scaled.yaml") -> Path:
    doc = yaml.safe_load(source.read_text())
    doc["wrench"] = {k: factor * v for k, v in doc["wrench"].items()}
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc))
    return path


def _deflection(capsys, path) -> dict:
    assert main([str(path), "--loaded", "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    return report["loaded"]["models"]["fem"]["deflection"], report["loaded"]["verdict"]


def _springs_equilibrium(case, pose) -> np.ndarray:
    """The exact equilibrium (dy, dz, dphi) of a 3-RPR with rigid legs and actuator springs k
    under the case's wrench at P, by hand: the platform's points A_i(x) = P + R(phi) a_i, each
    spring's tension T_i = k (|A_i - B_i| - l_i0) along its current line, sum of forces and of
    moments about P (with the wrench) zero -- solved by scipy's fsolve, nothing of fem."""
    m = case.machine
    a = np.array([m.platform[leg.platform_point] for leg in m.legs], dtype=float)
    B = np.array([leg.base for leg in m.legs], dtype=float)
    k = np.array([leg.drive.stiffness for leg in m.legs], dtype=float)
    W = np.asarray(case.wrench, dtype=float)
    p0 = np.asarray(pose, dtype=float)

    def points(x):
        c, s = np.cos(x[2]), np.sin(x[2])
        r = a @ np.array([[c, s], [-s, c]])
        return x[:2] + r, r

    A0, _ = points(p0)
    l0 = np.linalg.norm(A0 - B, axis=1)

    def residual(d):
        A, r = points(p0 + d)
        v = A - B
        l = np.linalg.norm(v, axis=1)
        f = -(k * (l - l0) / l)[:, None] * v  # each spring's force on the platform
        return [f[:, 0].sum() + W[0], f[:, 1].sum() + W[1], float(np.sum(r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0])) + W[2]]

    return fsolve(residual, np.zeros(3), xtol=1e-14)


def test_nonlinear_deflection_at_a_small_load_is_the_linear_one(capsys, tmp_path):
    """The 3-RPR under 1e-6 times its wrench: the co-rotational deflection is the linear one to
    1e-9 relative (the nonlinear terms are O(load^2): ~1e-6 x the 0.06 % change at 1x)."""
    d, verdict = _deflection(capsys, _scaled(tmp_path, 1e-6))
    linear, nonlinear = np.array(d["linear"]), np.array(d["nonlinear"])
    assert d["nonlinear_status"] == "converged" and d["nonlinear_load_factor"] == 1.0
    assert np.max(np.abs(nonlinear - linear)) <= 1e-9 * np.max(np.abs(linear))
    assert d["nonlinear_relative_change"] < 1e-9
    assert "nonlinear (co-rotational) deflection" in verdict


def test_nonlinear_deflection_at_a_large_load_is_the_exact_equilibrium_of_the_springs(capsys, tmp_path):
    """The 3-RPR (rigid legs, actuator springs, rigid platform) under 300 times its wrench
    (deflections ~3 cm, ~6 deg): the FE's co-rotational deflection equals the hand-solved exact
    equilibrium of the three springs (:func:`_springs_equilibrium`) to 1e-6 of its size, and
    the second-order (P-Delta) one is farther from it than that; the verdict is the nonlinear
    solve's and says the linear answer is off."""
    path = _scaled(tmp_path, 300.0)
    d, verdict = _deflection(capsys, path)
    case = load_case(path)
    exact = _springs_equilibrium(case, np.ravel(case.pose)[:3])
    nonlinear, second = np.array(d["nonlinear"]), np.array(d["second_order"])
    size = np.max(np.abs(exact))
    assert np.max(np.abs(nonlinear - exact)) <= 1e-6 * size
    assert np.max(np.abs(second - exact)) > 1e-3 * size
    assert d["nonlinear_relative_change"] > 0.01
    assert verdict.startswith("the linear answer is off at this load") and "nonlinear (co-rotational)" in verdict


def _truss(a: float, h: float, EA: float):
    """A von Mises truss as a planar machine: a point platform P = (0, h) on two PRR legs whose
    sliders at (+-a, 0) are held rigidly (no drive), each bar pinned from its slider to P (axial
    stiffness EA, bending stiff enough that neither bar buckles first); its configuration."""
    from analytic.geometry import LinearLaw
    from analytic.planar import Bar, Leg, PlanarMachine, solve_legs

    bar = Bar(E=1.0, area=LinearLaw(EA, EA), inertia=LinearLaw(1e3 * EA, 1e3 * EA))
    machine = PlanarMachine(legs=tuple(Leg(type="PRR", platform_point="P", base=(s, 0.0), rail=(0.0, 1.0),
                                           bar_length=float(np.hypot(a, h)), bar=bar) for s in (a, -a)),
                            platform={"P": (0.0, 0.0)}).check()
    branch = next(b for b in machine.branches
                  if np.allclose(solve_legs(machine, np.array([[0.0, h]]), b, strict=False).q[0], 0.0, atol=1e-12))
    return machine, solve_legs(machine, np.array([[0.0, h]]), branch)


def test_a_limit_point_is_reported_per_pose_never_a_last_iterate():
    """A shallow von Mises truss (:func:`_truss`, bars of axial stiffness k = EA / l0)
    under a downward load F: with a bar's length l(w) = sqrt(a^2 + (h - w)^2) at the sag w, equilibrium is F(w) = 2 k (l0 - l)(h - w)
    / l (the hand calculation), whose maximum F_max (dF/dw = 0: l^3 = l0 a^2) is the limit
    load.  Under 1.5 F_max the solve stops at load factor 1 / 1.5 (no deflection written); under
    0.5 F_max it converges to the root of F(w) = F on the rising branch."""
    from scipy.optimize import brentq

    from compare.casefiles.case import FemOptions

    a, h, k = 0.3, 0.03, 1.0e5
    l0 = np.hypot(a, h)  # the bar's axial stiffness EA / l0 = k

    def F_of(w):
        l = np.hypot(a, h - w)
        return 2 * k * (l0 - l) * (h - w) / l

    w_limit = h - np.sqrt((l0 * a * a) ** (2 / 3) - a * a)  # l^3 = l0 a^2
    F_max = F_of(w_limit)
    machine, config = _truss(a, h, k * l0)
    options = FemOptions(elements_per_bar=1)  # a straight pinned bar: one element is exact
    over = nonlinear_fem_deflection(machine, config, [0.0, -1.5 * F_max], options, max_halvings=6)
    # fem stops at the limit point (its tangent singular there: Newton stalls, "not converged"
    # or, on an indefinite tangent, "limit point"): the load factor reached is F_max / F to the
    # bracket's width 2^-6 / 10
    assert over["status"][0] in ("limit point", "not converged") and np.all(np.isnan(over["displacement"]))
    assert 1 / 1.5 - 2 ** -6 / 10 <= over["load_factor"][0] <= 1 / 1.5
    under = nonlinear_fem_deflection(machine, config, [0.0, -0.5 * F_max], options)
    w = brentq(lambda x: F_of(x) - 0.5 * F_max, 0.0, w_limit)
    assert under["status"] == ["converged"]
    assert under["displacement"][0] == pytest.approx([0.0, -w], abs=1e-9 * w)


def test_second_order_solve_stops_at_its_rounding_floor_not_at_the_iteration_limit():
    """The 6-RUS helix (cases/machines/6rus_helix.yaml) at point 40 under 2 times its wrench:
    the second-order fixed point contracts to the solve's rounding floor (changes of the axial
    forces ~7e-9 N in ~900 N, above the 1e-12 tolerance) and stalls there; it used to run to 100
    iterations and be refused as "close to its buckling load" (its buckling factor is ~18).  Now
    it stops, and its u is the fixed point: (K + K_G(N(u))) u = f solved once more from its own
    axial forces gives u back to 1e-8 (fem's own pieces, but no stopping rule).  The stall is
    rounding, so the point is taken as the study takes it (its analysis over all 49 points).
    Solved without the rigid links' geometric stiffness (``rigid_links=False``, the solve this
    was measured on): with the platform's lever term the frame buckles at 5.0 times the wrench,
    not 18, and at 2 times it the second-order solve refuses the point (its iterates turn K + K_G
    indefinite, under-relaxed ones too)."""
    from analytic.spatial.model import analyze_spatial_machine
    from compare.models.spatial_frame import build_spatial_frame

    case = load_case(CASES / "machines/6rus_helix.yaml")
    an = analyze_spatial_machine(case.machine, case.study.poses, case.wrench, case.branch)  # as the study
    frame = build_spatial_frame(case.machine, an.config.take(slice(40, 41)), case.fem, 0)
    model, P = frame.model, frame.nodes["P"]
    F = np.zeros((model.n_dof, 1))
    F[6 * P: 6 * P + 6, 0] = 2 * np.asarray(case.wrench)
    sol = model.solve(F, geometric=True, rigid_links=False)
    assert sol.iterations[0] < 30
    dim = model.dimension()
    K, _, _ = dim.stiffness(model)
    K_G, _ = dim.geometric_matrix(model, sol.beams, *dim.axial_forces(sol, 0))
    from fem.solve import constrained_solve

    equations, owners = dim.equations(model, sol)
    u, *_ = constrained_solve(model, K + K_G, F, equations, owners, False, dim.names, dim.balanced)
    assert np.max(np.abs(u[:, 0] - sol.u[0].ravel())) <= 1e-8 * np.max(np.abs(sol.u[0]))


def _state(second, nonlinear=None, status=None):
    from compare.studies.loaded_sweep import SweepLoaded

    n = len(second)
    zero = {"analytic": np.zeros(n), "fem": np.zeros(n)}
    return SweepLoaded(factor=1.0, linear={}, loaded={}, change=zero, forces={}, deflection={},
                       deflection_change=np.asarray(second, dtype=float), fem_vs_analytic=np.zeros(n), notes={},
                       nonlinear_change=None if nonlinear is None else np.asarray(nonlinear, dtype=float),
                       nonlinear_status=status)


def test_sweep_verdict_and_figure_use_the_nonlinear_deflection_where_it_exists():
    """Per point: a nonlinear change above 1 % fails the verdict even where the second-order one
    holds, a solve stopped short of the load (a limit point) fails it, a spatial machine's
    (no nonlinear solve) keeps the second-order one; the figure labels which it drew."""
    from compare.studies.loaded_figure import NONLINEAR_LABEL, SOLVE_LABEL, deflection_of

    planar = _state([0.001, 0.001, 0.001], [0.02, 0.001, np.nan], ["converged", "converged", "limit point"])
    assert list(planar.ok(0.01)) == [0.0, 1.0, 0.0]
    assert deflection_of(planar)[0] == NONLINEAR_LABEL
    spatial = _state([0.02, 0.001])
    assert list(spatial.ok(0.01)) == [0.0, 1.0]
    assert deflection_of(spatial)[0] == SOLVE_LABEL
