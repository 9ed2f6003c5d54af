"""Every misuse of the space solver's API is a ModelError naming the argument and its value
(the project's rule: a clear error, never a wrong number), and a refused call leaves the model
as it was."""
from __future__ import annotations

import numpy as np
import pytest

from fem import ModelError, SpaceFrameModel, SpaceSection
from fem.errors import StiffnessScaleError

OK = dict(E=2e11, G=8e10, A=1e-3, Iy=2e-6, Iz=1e-6, J=3e-6)


@pytest.mark.parametrize("key, value, match", [
    ("E", float("nan"), "SpaceSection.E must be finite"),
    ("G", 0.0, "SpaceSection.G must be > 0"),
    ("A", -1.0, "SpaceSection.A must be > 0"),
    ("Iy", float("inf"), "SpaceSection.Iy must be > 0"),
    ("Iz", "big", "SpaceSection.Iz must be a number"),
    ("J", (1e-6, 2e-6, 3e-6), "SpaceSection.J must be a number, \\(start, end\\)"),
    ("Asy", 0.0, "SpaceSection.Asy must be > 0"),
    ("Asz", float("nan"), "SpaceSection.Asz must be > 0"),
    ("rho", -7850.0, "SpaceSection.rho must be > 0"),
    ("cy", True, "SpaceSection.cy must be a number"),
])
def test_bad_section_property_is_named(key, value, match):
    with pytest.raises(ModelError, match=match):
        SpaceSection(**{**OK, key: value})


def frame():
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(1, 0, 0)
    return m, a, b, SpaceSection(**OK)


def test_vecxz_parallel_to_the_member_zero_or_missing():
    m, a, b, s = frame()
    with pytest.raises(ModelError, match=r"beam 0: vecxz = \(2.0, 0.0, 0.0\) is parallel to the member"):
        m.add_beam(a, b, s, vecxz=(2.0, 0.0, 0.0))
    with pytest.raises(ModelError, match="beam 0: vecxz must be a non-zero"):
        m.add_beam(a, b, s, vecxz=(0.0, 0.0, 0.0))
    with pytest.raises(ModelError, match="beam 0: vecxz is needed"):
        m.add_beam(a, b, s)   # Iy != Iz: the orientation matters
    with pytest.raises(ModelError, match="beam 0: vecxz must be"):
        m.add_beam(a, b, s, vecxz=(0.0, float("nan"), 1.0))
    assert m.beams == [] and m.beam_vecxz == []


def test_zero_length_and_unknown_nodes():
    m, a, b, s = frame()
    c = m.add_node(0, 0, 0)
    with pytest.raises(ModelError, match="coincide \\(zero length\\)"):
        m.add_beam(a, c, s, vecxz=(0, 0, 1))
    with pytest.raises(ModelError, match="node 7 does not exist"):
        m.add_beam(a, 7, s, vecxz=(0, 0, 1))
    with pytest.raises(ModelError, match="section must be a fem.SpaceSection"):
        m.add_beam(a, b, object(), vecxz=(0, 0, 1))
    with pytest.raises(ModelError, match="node coordinate z must be finite"):
        m.add_node(0, 0, float("inf"))


def test_add_member_refused_leaves_no_half_built_member():
    m, a, b, s = frame()
    n_nodes = m.n_nodes
    with pytest.raises(ModelError, match="parallel to the member"):
        m.add_member(a, b, s, n_elements=4, vecxz=(1, 0, 0))
    assert m.n_nodes == n_nodes and m.beams == [] and m.n_members == 0
    with pytest.raises(ModelError, match="n_elements must be >= 1"):
        m.add_member(a, b, s, n_elements=0, vecxz=(0, 0, 1))


def test_springs_directions_and_stiffnesses():
    m, a, b, s = frame()
    with pytest.raises(ModelError, match="spring 0: direction must be a non-zero"):
        m.add_spring(a, b, 1e6, direction=(0, 0, 0))
    with pytest.raises(ModelError, match="spring 0: stiffness must be > 0"):
        m.add_spring(a, b, -1.0, direction=(1, 0, 0))
    with pytest.raises(ModelError, match="is not along the line"):
        m.add_spring(a, b, 1e6, direction=(0, 1, 0))
    with pytest.raises(ModelError, match="axis must be a non-zero"):
        m.add_rotational_spring(a, None, 1e3, axis=(0, 0, 0))
    with pytest.raises(StiffnessScaleError, match="overflows"):
        m.add_spring(a, None, 1e200, direction=(1, 0, 0))
    assert m.links == []


def test_bushing_must_be_symmetric_positive_semi_definite_between_coincident_nodes():
    m, a, b, s = frame()
    K = np.diag([1e6, 1e6, 1e6, 1e3, 1e3, 1e3])
    with pytest.raises(ModelError, match="bushing 0: K6 must be a finite 6x6 array, got shape \\(3, 3\\)"):
        m.add_bushing(a, None, np.eye(3))
    bad = K.copy()
    bad[0, 1] = 1e5
    with pytest.raises(ModelError, match="K6 is not symmetric"):
        m.add_bushing(a, None, bad)
    indefinite = K.copy()
    indefinite[0, 1] = indefinite[1, 0] = 2e6
    with pytest.raises(ModelError, match="K6 is not positive semi-definite"):
        m.add_bushing(a, None, indefinite)
    with pytest.raises(ModelError, match="must coincide \\(they are 1 m apart\\)"):
        m.add_bushing(a, b, K)
    with pytest.raises(ModelError, match="K6 is all zero"):
        m.add_bushing(a, None, np.zeros((6, 6)))
    assert m.links == []


def test_joints_fix_loads_and_mpc():
    m, a, b, s = frame()
    c = m.add_node(1, 0, 0)
    with pytest.raises(ModelError, match="spherical 0: node 0 and node 1 must coincide"):
        m.spherical(a, b)
    with pytest.raises(ModelError, match="revolute 0: axis must be a non-zero"):
        m.revolute(b, c, axis=(0, 0, 0))
    with pytest.raises(ModelError, match="master and slave are the same node"):
        m.rigid_link(a, a)
    with pytest.raises(ModelError, match="a DOF is one of ux, uy, uz, rx, ry, rz \\(or 0-5\\), got 'theta'"):
        m.fix(a, dofs=("theta",))
    with pytest.raises(ModelError, match="fy must be finite"):
        m.add_load(a, fy=float("nan"))
    with pytest.raises(ModelError, match="mpc 0: the slave DOF \\(1, 'uz'\\) appears among its own masters"):
        m.mpc((b, "uz"), [((b, "uz"), 1.0)])
    m.fix(a)
    with pytest.raises(ModelError, match="node 0 DOF ry is constrained twice"):
        m.add_beam(a, b, s, vecxz=(0, 0, 1))
        m.fix(a, dofs=("ry",))
        m.solve()


def test_a_stiffness_beyond_double_precision_is_refused_by_name():
    """E A / L = 1e200 N/m cannot be multiplied by another stiffness in double precision
    (fem.scale): refused naming the beam and the quantity, not solved."""
    m, a, b, _ = frame()
    m.add_beam(a, b, SpaceSection(**{**OK, "E": 1e203}), vecxz=(0, 0, 1))
    m.fix(a)
    m.add_load(b, fx=1.0)
    with pytest.raises(StiffnessScaleError, match="beam 0: its stiffness overflows double precision: E A / L"):
        m.solve()


def test_stable_but_ill_conditioned_is_its_own_verdict():
    """A stiff beam (E A / L ~ 1e8 N/m) held to the ground only by a bushing of 1e-9 in every
    direction: stable (no mechanism: the balanced model is regular), but the stiffness ratio is
    beyond double precision -- IllConditionedError with that ratio, not a mechanism and not a
    number."""
    from fem import IllConditionedError

    m, a, b, s = frame()
    m.add_beam(a, b, s, vecxz=(0, 0, 1))
    m.add_bushing(a, None, 1e-9 * np.eye(6))
    m.add_load(b, fy=1.0)
    with pytest.raises(IllConditionedError, match="ill-conditioned: stiffness ratio") as info:
        m.solve()
    assert info.value.stiffness_ratio > 1e13


def test_each_solver_refuses_the_other_dimensions_model():
    """fem.solve takes plane models only, fem.space.solve space models only: named, not a crash."""
    import fem
    import fem.space

    m, a, b, s = frame()
    with pytest.raises(ModelError, match="model must be a fem.FrameModel, got SpaceFrameModel"):
        fem.solve(m)
    with pytest.raises(ModelError, match="model must be a fem.SpaceFrameModel, got FrameModel"):
        fem.space.solve(fem.FrameModel())
