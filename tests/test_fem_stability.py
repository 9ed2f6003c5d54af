"""Mechanism, ill-conditioned or fine: the verdict of fem.stability is scale-free.

The old test compared eigenvalues of the diagonally scaled stiffness with 1e-11 of the largest,
so stable machines with 2000 elements per bar, I <= 1e-14 m^4, k_tor >= 1e15 or <= 1e-5 N m/rad
or E >= 1e21 Pa were called mechanisms.  A mechanism depends on geometry and joints, not on the
stiffness values, so these models must be solved (agreeing with the closed forms) or, where
double precision cannot resolve them, refused as ill-conditioned -- never called mechanisms.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analytic import RobotParameters, analyze, inverse_kinematics
from analytic.geometry import LinearLaw
from compare.casefiles.case import FemOptions
from compare.models.paper_fem import analyze_fem, analyze_fem_batch
from fem import FrameModel, IllConditionedError, MechanismError, Section
from fem.batch import ILL_CONDITIONED, MECHANISM, OK, plan_batch, solve_batch

POSE = [0.15, 0.30, np.radians(20.0)]
BASE = RobotParameters()
# the families of the audit, with other values than it tried
STABLE = {
    "elements_per_bar 2500": (BASE, FemOptions(elements_per_bar=2500)),
    "inertia 3e-15": (dataclasses.replace(BASE, bar_inertia=LinearLaw(3e-15, 3e-15)), FemOptions()),
    "inertia 1e-26, one element": (dataclasses.replace(BASE, bar_inertia=LinearLaw(1e-26, 1e-26)),
                                   FemOptions(elements_per_bar=1)),
    "inertia 1e-22": (dataclasses.replace(BASE, bar_inertia=LinearLaw(1e-22, 1e-22)), FemOptions(elements_per_bar=6)),
    "k_tor 4e15": (dataclasses.replace(BASE, k_tor=(4e15, 4e15, 4e15)), FemOptions()),
    "k_tor 3e17": (dataclasses.replace(BASE, k_tor=(3e17, 3e17, 3e17)), FemOptions()),
    "k_tor 2e-6": (dataclasses.replace(BASE, k_tor=(2e-6, 2e-6, 2e-6)), FemOptions()),
    "k_tor 1e-10": (dataclasses.replace(BASE, k_tor=(1e-10, 1e-10, 1e-10)), FemOptions()),
    "E 3e22": (dataclasses.replace(BASE, E=3e22), FemOptions()),
    "E 1e-3": (dataclasses.replace(BASE, E=1e-3), FemOptions()),
}


@pytest.mark.parametrize("name", STABLE)
@pytest.mark.parametrize("solver", [analyze_fem, analyze_fem_batch])
def test_stable_machines_are_never_called_mechanisms(name, solver):
    """Solved, with C within 1e-16 x stiffness ratio x 1e4 of the Castigliano C -- or refused as
    ill-conditioned with the stiffness ratio named."""
    params, options = STABLE[name]
    config = inverse_kinematics(params, POSE)
    reference = analyze(params, POSE, [500.0, 500.0, 0.0]).compliance[0]
    try:
        fe = solver(params, config, [500.0, 500.0, 0.0], options)
    except IllConditionedError as exc:
        assert "ill-conditioned: stiffness ratio" in str(exc)
        return
    except MechanismError as exc:  # the false verdict this test is about
        pytest.fail(f"{name}: a stable machine was called a mechanism: {exc}")
    ratio = float(fe.stiffness_ratio[0])
    error = np.max(np.abs(fe.compliance[0] - reference)) / np.max(np.abs(reference))
    assert error < max(1e-12, 1e-16 * ratio * 1e4), (name, error, ratio)


def test_the_batch_solves_what_it_can_resolve():
    """Condensing each bar in its own axes keeps EA/L and EI/L^3 apart: the batch solves bars
    with I = 1e-26 m^4 exactly (the single-model solver, with interior nodes, cannot)."""
    params = dataclasses.replace(BASE, bar_inertia=LinearLaw(1e-26, 1e-26))
    config = inverse_kinematics(params, POSE)
    fe = analyze_fem_batch(params, config, [500.0, 500.0, 0.0], FemOptions(elements_per_bar=8))
    reference = analyze(params, POSE, [500.0, 500.0, 0.0]).compliance[0]
    assert np.max(np.abs(fe.compliance[0] - reference)) < 1e-13 * np.max(np.abs(reference))
    with pytest.raises(IllConditionedError, match=r"ill-conditioned: stiffness ratio .*\(bar \d node"):
        analyze_fem(params, config, [500.0, 500.0, 0.0], FemOptions(elements_per_bar=8))


def inclined_cantilever(E: float, A: float, I: float, angle: float = 0.5, n: int = 4):
    """A cantilever of length 2 m along (cos angle, sin angle), clamped at the root, a transverse
    tip load P = 10 N: tip deflection P L^3 / (3 E I) across the axis (Gere & Goodno, Table G-1)."""
    m = FrameModel()
    d = np.array([np.cos(angle), np.sin(angle)])
    root, tip = m.add_node(0.0, 0.0, "root"), m.add_node(*(2.0 * d), "tip")
    m.add_member(root, tip, Section(E=E, A=A, I=I), n_elements=n)
    m.fix(root, name="clamp")
    normal = np.array([-d[1], d[0]])
    m.add_load(tip, *(10.0 * normal), 0.0)
    return m, tip, normal


@pytest.mark.parametrize("E", [1e-100, 2e11, 1e100])
def test_verdict_and_result_are_scale_free(E):
    """Scaling every stiffness by 1e+-100 changes neither the verdict nor the (scaled) result."""
    m, tip, normal = inclined_cantilever(E, A=1e-2, I=1e-5)
    sol = m.solve()
    assert sol.displacement(tip)[:2] @ normal == pytest.approx(10.0 * 8.0 / (3 * E * 1e-5), rel=1e-12)


def test_disparate_axial_and_bending_stiffness():
    """EA L^2 / EI = 4e26.  Along an axis the two do not mix and both solvers give the closed form;
    inclined, the free tip's global DOFs mix them beyond double precision: both solvers refuse
    the model as ill-conditioned -- not as a mechanism."""
    for angle, solvable in ((0.0, True), (np.pi / 2, True), (0.5, False)):
        m, tip, normal = inclined_cantilever(2e11, A=1.0, I=1e-26, angle=angle)
        plan = plan_batch(m, loaded_nodes=[tip])
        loads = m.load_matrix().reshape(-1, 3, 1).transpose(2, 0, 1)
        if solvable:
            exact = 10.0 * 8.0 / (3 * 2e11 * 1e-26)
            assert m.solve().displacement(tip)[:2] @ normal == pytest.approx(exact, rel=1e-10)
            batch = solve_batch(plan, np.asarray(m.nodes)[None], loads)
            assert batch.displacement(tip)[0, 0, :2] @ normal == pytest.approx(exact, rel=1e-10)
        else:
            with pytest.raises(IllConditionedError, match="ill-conditioned: stiffness ratio"):
                m.solve()
            with pytest.raises(IllConditionedError, match="ill-conditioned: stiffness ratio"):
                solve_batch(plan, np.asarray(m.nodes)[None], loads)


def three_hinges(sag: float) -> FrameModel:
    """Two bars pinned at the ends and hinged together in the middle: with the hinge on the line
    of the supports (sag = 0) the hinge can move across that line (an infinitesimal mechanism);
    with a sag it is a stable three-hinged arch."""
    m = FrameModel()
    left, mid, right = m.add_node(-1.0, 0.0, "left"), m.add_node(0.0, sag, "hinge"), m.add_node(1.0, 0.0, "right")
    mid2 = m.add_node(0.0, sag, "hinge, right bar")
    steel = Section(2e11, 1e-3, 1e-7)
    m.add_beam(left, mid, steel)
    m.add_beam(mid2, right, steel)
    m.revolute(mid, mid2, name="hinge")
    m.fix(left, ("uy", "uz"), name="left pin")
    m.fix(right, ("uy", "uz"), name="right pin")
    m.add_load(mid, fz=-100.0)
    return m


def test_collinear_three_hinges_are_a_mechanism_whatever_the_stiffness():
    for E in (1e-50, 2e11, 1e50):
        m = three_hinges(0.0)
        m.sections[0] = Section(E, 1e-3, 1e-7)
        with pytest.raises(MechanismError, match=r"mechanism: 1 zero-energy mode.*hinge.* uz"):
            m.solve()


def test_three_hinged_arch_is_stable():
    """Thrust of a three-hinged arch under a crown load P: H = P L / (4 h) (L span 2 m, h = 0.5 m)."""
    m = three_hinges(0.5)
    sol = m.solve()
    assert sol.constraint_force("left pin")[0] == pytest.approx(100.0 * 2.0 / (4 * 0.5), rel=1e-9)


def test_batch_masks_failures_per_model():
    """on_failure="mask": a batch of good models and one mechanism gives NaN and a verdict for
    that model only (the others are solved as if alone)."""
    good = three_hinges(0.5)
    plan = plan_batch(good, loaded_nodes=[1])
    coords = np.stack([np.asarray(good.nodes), np.asarray(good.nodes), np.asarray(good.nodes)])
    coords[1, [1, 3], 1] = 0.0  # model 1: the hinge on the line of the supports
    loads = good.load_matrix().reshape(-1, 3, 1).transpose(2, 0, 1)
    sol = solve_batch(plan, coords, loads, on_failure="mask")
    assert sol.status.tolist() == [OK, MECHANISM, OK]
    assert "mechanism" in sol.messages[1] and set(sol.messages) == {1}
    assert np.all(np.isnan(sol.u[1])) and np.all(np.isfinite(sol.u[[0, 2]]))
    single = good.solve()
    assert sol.displacement(1)[0, 0] == pytest.approx(single.displacement(1), rel=1e-12)
    with pytest.raises(MechanismError, match="model #1 of the batch is a mechanism"):
        solve_batch(plan, coords, loads)
    assert ILL_CONDITIONED == 2
