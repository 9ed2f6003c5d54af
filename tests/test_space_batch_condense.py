"""The space batch's static condensation (plan_batch's ``condense``): the stiffness at chosen
nodes from the factorization's trailing block, refined in long double with the displacements.

Source (exact by construction): the soft-spring beam of tests/test_space_batch_long_double.py --
a beam A-B along x, A held in every DOF but u_x and tied to the ground along x by a very soft
spring k: at B the axial stiffness is the spring and the beam in series, 1 / (L / (E A) + 1 / k),
and the bending block the cantilever's 12 E Iz / L^3, -6 E Iz / L^2, 4 E Iz / L (Euler-Bernoulli).
"""
from __future__ import annotations

import numpy as np
import pytest
from test_space_batch_long_double import A, E, IZ, K_SOFT, batch, soft_spring_beam

import fem.space.batch
from fem import SpaceFrameModel, SpaceSection
from fem.errors import ModelError
from fem.space.batch import plan_batch, solve_batch
from fem.stability import EXTENDED


@pytest.mark.skipif(not EXTENDED, reason="numpy.longdouble is plain double on this platform")
def test_the_condensed_stiffness_of_an_ill_conditioned_model_is_refined_in_long_double(monkeypatch):
    """Stiffness ratio ~1e10: the axial entry, the Schur complement E A / L - (E A / L)^2 /
    (E A / L + k) ~ k, matches the series form to 1e-8 (double alone cancels it to ~1e-6: the
    same batch with REFINE_RATIO lifted misses it); the bending block to 1e-9."""
    lengths = np.array([0.7, 1.21, 1.7])
    _, coords, loads, _ = batch(lengths)
    plan = plan_batch(soft_spring_beam(), loaded_nodes=[1], condense=[1])
    K = solve_batch(plan, coords, loads).condensed
    L = lengths
    assert K[:, 0, 0] == pytest.approx(1.0 / (L / (E * A) + 1.0 / K_SOFT), rel=1e-8)
    for (r, q), value in {(1, 1): 12 * E * IZ / L**3, (1, 5): -6 * E * IZ / L**2, (5, 5): 4 * E * IZ / L}.items():
        assert K[:, r, q] == pytest.approx(value, rel=1e-9)
    monkeypatch.setattr(fem.space.batch, "REFINE_RATIO", np.inf)
    plain = solve_batch(plan, coords, loads).condensed
    assert np.abs(plain[:, 0, 0] * (L / (E * A) + 1.0 / K_SOFT) - 1.0).max() > 1e-8


def test_a_condensed_node_must_have_every_dof_independent():
    """condense names a node with a support (slave DOFs): refused, naming the node."""
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0, name="root"), m.add_node(1.0, 0, 0)
    m.add_beam(a, b, SpaceSection(E=2e11, G=8e10, A=1e-3, Iy=2e-6, Iz=3e-6, J=4e-6), vecxz=(0, 0, 1))
    m.fix(a)
    with pytest.raises(ModelError, match="condense: .*root.* all six DOFs independent"):
        plan_batch(m, loaded_nodes=[b], condense=[a])
