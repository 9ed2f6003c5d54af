"""fem's own buckling and second-order solve count the rigid links' geometric stiffness (and the
chord springs'), plane and space, by default; ``rigid_links=False`` gives the solver's factors
without them.  Every expected value is a closed form named in its test."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from compare.models.loaded_fem import frame_buckling_factor, tangent_solution
from fem import FrameModel, Section, SpaceFrameModel, SpaceSection

L, A_EXT, E, I, P = 1.0, 0.5, 2.0e11, 1.0e-6, 1000.0
K_THETA, ARM, SPRING_LENGTH, K_AXIAL = 3.0e4, 0.4, 0.6, 1.0e8


def extension_factor() -> float:
    """Timoshenko & Gere, Theory of Elastic Stability, sec. 2.3 (a cantilever with a rigid bar of
    length a on its free end, the load at the bar's tip keeping its direction): tan(k L) = 1 / (k a)."""
    k = brentq(lambda k: math.tan(k * L) - 1.0 / (k * A_EXT), 1e-6, math.pi / (2 * L) - 1e-9)
    return k * k * E * I / P


def extension_column(space: bool, n_elements: int = 16):
    """(model, tip): the cantilever (EI = E I in the buckling plane) with its rigid extension."""
    if space:
        model = SpaceFrameModel()
        base, top, tip = (model.add_node(0.0, 0.0, z) for z in (0.0, L, L + A_EXT))
        model.add_member(base, top, SpaceSection(E=E, G=8e10, A=1e-2, Iy=I, Iz=2 * I, J=1e-6),
                         n_elements=n_elements, vecxz=(1.0, 0.0, 0.0))
    else:
        model = FrameModel()
        base, top, tip = (model.add_node(0.0, z) for z in (0.0, L, L + A_EXT))
        model.add_member(base, top, Section(E=E, A=1e-2, I=I), n_elements=n_elements)
    model.fix(base)
    model.rigid_link(top, tip)
    return model, tip


def load(model, node: int, space: bool, axial: float, lateral: float = 0.0) -> None:
    """``axial`` downwards and ``lateral`` along the weak axis (y in the plane, x in space)."""
    if space:
        model.add_load(node, lateral, 0.0, -axial, 0.0, 0.0, 0.0)
    else:
        model.add_load(node, lateral, -axial)


@pytest.mark.parametrize("space", [False, True], ids=["plane", "space"])
def test_model_buckling_of_a_column_with_a_rigid_extension_is_the_closed_form(space):
    """Timoshenko & Gere sec. 2.3 (above) through fem's own ``model.buckling``; without the links'
    term (``rigid_links=False``) the bare cantilever's pi^2 EI / (4 L^2) (Euler), 2.1x higher;
    the machines' ``frame_buckling_factor`` gives fem's factor, not a doubled link term (which
    would put it 1.6x below the closed form)."""
    model, tip = extension_column(space)
    load(model, tip, space, P)
    factor = model.buckling(2).load_factors[0]
    assert factor == pytest.approx(extension_factor(), rel=1e-5)
    bare = model.buckling(1, rigid_links=False).load_factors[0]
    assert bare == pytest.approx(math.pi**2 * E * I / (4 * L * L) / P, rel=1e-5)
    again, tip = extension_column(space)
    assert frame_buckling_factor(again, tip, np.r_[0.0, 0.0, -P, 0.0, 0.0, 0.0] if space
                                 else np.array([0.0, -P, 0.0])) == pytest.approx(factor, rel=1e-12)


def lever(space: bool, spring: str | None, flip: bool = False):
    """A rigid bar of length ``ARM`` pinned at the origin O, held by a rotational spring K_THETA
    at O, its tip T loaded downwards by P: directly (``spring`` None), or through an axial spring
    K_AXIAL of length SPRING_LENGTH from T up to a node Q ("compression", Q above T, P down at Q)
    or down to a node Q ("tension", Q below O, P down at Q), Q held laterally by a roller; the
    spring's direction +z, or -z with ``flip``.  Returns (model, loaded node)."""
    model = SpaceFrameModel() if space else FrameModel()
    at = (lambda z: model.add_node(0.0, 0.0, z)) if space else (lambda z: model.add_node(0.0, z))
    O, T = at(0.0), at(ARM)
    translations = ("ux", "uy", "uz") if space else ("uy", "uz")
    model.fix(O, translations)
    if space:
        model.fix(O, ("rz",))
        for axis in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)):
            model.add_rotational_spring(O, None, K_THETA, axis)
    else:
        model.add_ground_spring(O, K_THETA)
    model.rigid_link(O, T)
    if spring is None:
        return model, T
    Q = at(ARM + SPRING_LENGTH if spring == "compression" else -SPRING_LENGTH)
    model.fix(Q, ("ux", "uy", "rx", "ry", "rz") if space else ("uy", "rx"))
    up = -1.0 if flip else 1.0
    if space:
        model.add_spring(T, Q, K_AXIAL, (0.0, 0.0, up))
    else:
        model.add_spring(T, Q, K_AXIAL, (0.0, up))
    return model, Q


@pytest.mark.parametrize("space", [False, True], ids=["plane", "space"])
@pytest.mark.parametrize("spring, flip, expected", [
    (None, False, K_THETA / ARM),
    ("compression", False, K_THETA / (ARM * (1.0 + ARM / SPRING_LENGTH))),
    ("compression", True, K_THETA / (ARM * (1.0 + ARM / SPRING_LENGTH))),
    ("tension", False, K_THETA * (ARM + SPRING_LENGTH) / (ARM * SPRING_LENGTH)),
    ("tension", True, K_THETA * (ARM + SPRING_LENGTH) / (ARM * SPRING_LENGTH)),
], ids=["lever", "compression-up", "compression-down", "tension-up", "tension-down"])
def test_rigid_lever_on_a_rotational_spring_buckles_at_the_closed_form_load(space, flip, spring, expected):
    """A rigid bar on a rotational spring (energy: K_THETA theta^2 / 2 against the load's work
    P a theta^2 / 2: P_cr = k_theta / a; Timoshenko & Gere sec. 2.1's rigid-bar model).  Loaded
    through an axial spring of length b whose far end slides on a vertical roller, the load
    drops by a theta^2 / 2 (1 + a / b) (the spring in compression, above the bar) or
    a theta^2 / 2 (1 - a / (a + b)) (in tension, hanging below the pin): P_cr = k_theta /
    (a (1 + a / b)) and k_theta (a + b) / (a b) -- the rigid link's -f . r and the chord
    spring's N / L, exact (the model has no discretization); the same whichever way the
    spring's direction points (its force is then k times the elongation along it, of either
    sign: K_G takes the chord's tension)."""
    model, node = lever(space, spring, flip)
    load(model, node, space, P)
    factor = model.buckling(1).load_factors[0]
    assert factor * P == pytest.approx(expected, rel=1e-9)


def test_without_the_links_term_a_compressed_rigid_lever_buckles_nothing():
    """``rigid_links=False``: the lever (no member, no spring in compression) is refused by name,
    the solver's behaviour before it had the links' term."""
    from fem.errors import ModelError

    model, node = lever(False, None)
    load(model, node, False, P)
    with pytest.raises(ModelError, match="no member in compression"):
        model.buckling(1, rigid_links=False)


def second_order_tip(axial: float, lateral: float) -> tuple[float, float]:
    """(tip deflection, base moment) of the rigid-extension cantilever under ``axial`` and
    ``lateral`` at the extension's tip, by the closed form of EI w'' = P (D - w) + H (L + a - x)
    (the derivation of Timoshenko & Gere sec. 2.3 with the lateral load of sec. 1.11):
    w = A cos k x + B sin k x + D + H (L + a - x) / P, w(0) = w'(0) = 0, D = w(L) + a w'(L)."""
    k = math.sqrt(axial / (E * I))
    B = lateral / (axial * k)
    A = -B * (math.sin(k * L) + A_EXT * k * math.cos(k * L)) / (math.cos(k * L) - A_EXT * k * math.sin(k * L))
    D = -A - lateral * (L + A_EXT) / axial
    return D, axial * D + lateral * (L + A_EXT)


@pytest.mark.parametrize("space", [False, True], ids=["plane", "space"])
def test_second_order_solve_of_a_column_with_a_rigid_extension_is_the_closed_form(space):
    """The closed form of :func:`second_order_tip` at half the buckling load: the tip's
    amplified deflection and the base moment P D + H (L + a) to 1e-6 (16 elements); without
    the links' term (``rigid_links=False``) the deflection is 35 % short of it."""
    axial, lateral = 0.5 * extension_factor() * P, 200.0
    D, M = second_order_tip(axial, lateral)
    model, tip = extension_column(space)
    load(model, tip, space, axial, lateral)
    sol = model.solve(geometric=True)
    assert sol.u[0, tip, 0] == pytest.approx(D, rel=1e-6)
    moment = sol.reactions(0)[0, 4] if space else sol.reactions(0)[0, 2]
    assert abs(moment) == pytest.approx(M, rel=1e-6)
    old = model.solve(geometric=True, rigid_links=False)
    assert old.u[0, tip, 0] < 0.8 * D


def test_loaded_fem_tangent_counts_the_links_term_once():
    """The machines' first-order tangent (compare.models.loaded_fem.tangent_solution) of the
    lever on its rotational spring: the rotation's stiffness k_theta - P a (hand calculation,
    the energy above; a doubled link term would give k_theta - 2 P a)."""
    model, node = lever(False, None)
    F = np.zeros(model.n_dof)
    F[3 * node + 1] = -P
    sol = tangent_solution(model, F, second_order=False)
    assert sol.masters.tolist() == [2]      # O's rotation, the only free DOF
    assert sol.reduced.toarray()[0, 0] == pytest.approx(K_THETA - P * ARM, rel=1e-12)
