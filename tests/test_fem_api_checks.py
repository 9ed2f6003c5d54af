"""The public fem API refuses bad arguments with a ModelError naming the argument and value.

Before: a string or None for E or a coordinate, a bad DOF name ("tuple.index(x): x not in
tuple"), a negative load case or a bool node index gave raw TypeErrors or were accepted;
fix(dofs=("uy", "uz"), values=[1]) dropped uz; a self-referencing mpc was accepted; NaN loads
gave NaN displacements; a 1e-300 m element was called a mechanism; a spring off the line of its
nodes broke moment equilibrium (9.9 N m net in a small test).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, ModelError, Section
from fem.batch import plan_batch, solve_batch

STEEL = Section(E=2e11, A=1e-3, I=1e-6)


def two_nodes() -> tuple[FrameModel, int, int]:
    m = FrameModel()
    return m, m.add_node(0.0, 0.0, "a"), m.add_node(1.0, 0.0, "b")


@pytest.mark.parametrize("y, z, pattern", [("1", 0.0, r"node coordinate y must be a number, got '1'"),
                                           (None, 0.0, r"node coordinate y must be a number, got None"),
                                           (0.0, float("nan"), r"node coordinate z must be finite"),
                                           (True, 0.0, r"node coordinate y must be a number, got True")])
def test_node_coordinates(y, z, pattern):
    with pytest.raises(ModelError, match=pattern):
        FrameModel().add_node(y, z)


@pytest.mark.parametrize("kwargs, pattern", [
    ({"E": "steel", "A": 1e-3, "I": 1e-6}, r"Section\.E must be a number, got 'steel'"),
    ({"E": None, "A": 1e-3, "I": 1e-6}, r"Section\.E must be a number, got None"),
    ({"E": -2e11, "A": 1e-3, "I": 1e-6}, r"Section\.E must be > 0"),
    ({"E": 2e11, "A": None, "I": 1e-6}, r"Section\.A must be a number, \(start, end\) or a callable law, got 'None'"),
    ({"E": 2e11, "A": "big", "I": 1e-6}, r"Section\.A must be a number, .* got 'big'"),
    ({"E": 2e11, "A": 1e-3, "I": (1e-6, -1e-6)}, r"Section\.I must be > 0"),
])
def test_sections(kwargs, pattern):
    with pytest.raises(ModelError, match=pattern):
        Section(**kwargs)


def test_node_indices_and_dof_names():
    m, a, b = two_nodes()
    with pytest.raises(ModelError, match=r"node True does not exist"):
        m.add_beam(True, b, STEEL)
    with pytest.raises(ModelError, match=r"node 5 does not exist \(the model has 2 nodes"):
        m.fix(5)
    with pytest.raises(ModelError, match=r"a DOF is one of uy, uz, rx \(or 0-2\), got 'ux'"):
        m.fix(a, ("ux",))
    with pytest.raises(ModelError, match=r"a DOF is one of uy, uz, rx"):
        m.mpc((a, "theta"), [((b, "uy"), 1.0)])


def test_fix_values_must_match_the_dofs():
    m, a, _ = two_nodes()
    with pytest.raises(ModelError, match=r"2 DOF\(s\) \('uy', 'uz'\) but 1 value\(s\)"):
        m.fix(a, dofs=("uy", "uz"), values=[1.0])
    with pytest.raises(ModelError, match=r"a DOF is named twice"):
        m.fix(a, dofs=("uy", "uy"))
    with pytest.raises(ModelError, match=r"value of uy must be finite"):
        m.fix(a, dofs=("uy",), values=[float("inf")])


def test_self_referencing_constraints():
    m, a, b = two_nodes()
    with pytest.raises(ModelError, match=r"the slave DOF \(0, 'uy'\) appears among its own masters"):
        m.mpc((a, "uy"), [((a, "uy"), 0.5)])
    for joint in (m.rigid_link, m.revolute):
        with pytest.raises(ModelError, match=r"master and slave are the same node"):
            joint(a, a)


def test_loads_must_be_finite_and_in_a_real_case():
    m, a, b = two_nodes()
    m.add_beam(a, b, STEEL)
    m.fix(a)
    with pytest.raises(ModelError, match=r"load case must be >= 0, got -1"):
        m.add_load(b, fz=1.0, case=-1)
    with pytest.raises(ModelError, match=r"load case must be a whole number, got 1.5"):
        m.add_load(b, fz=1.0, case=1.5)
    with pytest.raises(ModelError, match=r"fz must be finite, got nan"):
        m.add_load(b, fz=float("nan"))
    loads = np.zeros((m.n_dof, 1))
    loads[4, 0] = np.inf
    with pytest.raises(ModelError, match=r"loads must be finite: load case 0 has inf at node 1 uz"):
        m.solve(loads)
    with pytest.raises(ModelError, match=r"loads must have shape \(n_dof, n_cases\) = \(6, ...\)"):
        m.solve(np.zeros(5))
    plan = plan_batch(m, loaded_nodes=[b])
    with pytest.raises(ModelError, match="loads must be finite"):
        solve_batch(plan, np.asarray(m.nodes)[None], np.full((1, 2, 3), np.nan))


def test_a_tiny_element_is_refused_not_called_a_mechanism():
    m, a, b = two_nodes()
    c = m.add_node(1.0 + 1e-12, 0.0, "c")
    with pytest.raises(ModelError, match=r"its length .* is below 1e-09 of the model's size"):
        m.add_beam(b, c, STEEL)
    tiny = FrameModel()  # a whole model of 1e-300 m: its stiffness cannot be represented
    p, q = tiny.add_node(0.0, 0.0), tiny.add_node(1e-300, 0.0)
    tiny.add_beam(p, q, STEEL)
    tiny.fix(p)
    with pytest.raises(ModelError, match=r"its stiffness overflows double precision"):
        tiny.solve(np.zeros((6, 1)))


def test_springs_act_along_the_line_of_their_nodes():
    """A spring between distinct nodes pushing off their line would make a couple nobody
    carries; along the line, or between coincident nodes, any direction is fine."""
    m, a, b = two_nodes()
    with pytest.raises(ModelError, match=r"direction \(0.0, 1.0\) is not along the line from node 0 \(a\) to "
                                         r"node 1 \(b\) \(90 deg off\)"):
        m.add_spring(a, b, 1e6, (0.0, 1.0))
    m.add_spring(a, b, 1e6, (-1.0, 0.0))
    twin = m.add_node(1.0, 0.0, "b twin")
    m.add_spring(b, twin, 1e6, (0.3, 0.7))
    with pytest.raises(ModelError, match=r"stiffness must be a number, got 'stiff'"):
        m.add_spring(a, b, "stiff", (1.0, 0.0))
    with pytest.raises(ModelError, match=r"direction must be a non-zero \(y, z\) vector"):
        m.add_ground_spring(a, 1e6, ("x", 0))


def test_member_element_count():
    m, a, b = two_nodes()
    for bad in (0, 2.5, True, "4"):
        with pytest.raises(ModelError, match=r"n_elements must be"):
            m.add_member(a, b, STEEL, n_elements=bad)


def test_batch_and_solution_arguments():
    """The audit's second round: wrong shapes, counts and indices are ModelErrors, not numpy's."""
    from fem import solve

    m, a, b = two_nodes()
    m.add_beam(a, b, STEEL)
    m.fix(a)
    m.add_load(b, fz=-1.0)
    with pytest.raises(ModelError, match=r"model must be a fem.FrameModel, got None"):
        solve(None)
    with pytest.raises(ModelError, match=r"plan_batch: model must be a fem.FrameModel"):
        plan_batch(None)
    with pytest.raises(ModelError, match=r"plan_batch: loaded node 'tip' does not exist"):
        plan_batch(m, loaded_nodes=["tip"])
    with pytest.raises(ModelError, match=r"plan_batch: loaded node 99 does not exist"):
        plan_batch(m, loaded_nodes=[99])
    plan = plan_batch(m, loaded_nodes=[b])
    coords = np.asarray(m.nodes)[None]
    good = np.zeros((1, 2, 3))
    for loads in (np.zeros((1, 1, 3)), np.zeros((2, 3)), np.zeros((0, 2, 3))):
        with pytest.raises(ModelError, match=r"loads must have shape \(n_cases, 2, 3\)"):
            solve_batch(plan, coords, loads)
    for chunk in (0, -1, 1.5):
        with pytest.raises(ModelError, match=r"chunk must be"):
            solve_batch(plan, coords, good, chunk=chunk)
    with pytest.raises(ModelError, match=r"coords must have shape \(n_models >= 1, 2, 2\)"):
        solve_batch(plan, np.zeros((0, 2, 2)), good)
    sol = m.solve()
    for node in (99, -1, "tip"):
        with pytest.raises(ModelError, match=r"node .* does not exist"):
            sol.displacement(node)
    with pytest.raises(ModelError, match=r"load case 3 does not exist"):
        sol.displacement(b, case=3)
    with pytest.raises(ModelError, match=r"node 99 does not exist"):
        solve_batch(plan, coords, good).displacement(99)


def test_sizes_and_shapes_of_the_api():
    m, a, b = two_nodes()
    with pytest.raises(ModelError, match=r"n_elements = 1,000,000,000 is above 1,000,000 per member"):
        m.add_member(a, b, STEEL, n_elements=10**9)
    with pytest.raises(ModelError, match=r"load cases are numbered 0..99,999"):
        m.add_load(b, fz=1.0, case=10**9)
    with pytest.raises(ModelError, match=r"slave must be a \(node, dof\) pair"):
        m.mpc((0,), [((1, "uy"), 1.0)])
    with pytest.raises(ModelError, match=r"Section\.A must be a number, \(start, end\) or a callable law"):
        Section(E=2e11, A=np.array([1e-3, 2e-3, 3e-3]), I=1e-6)
    bad = Section(E=2e11, A=lambda xi: "x", I=1e-6)
    m.add_beam(a, b, bad)
    m.fix(a)
    with pytest.raises(ModelError, match=r"Section\.A: the law must return numbers"):
        m.solve(np.zeros((6, 1)))
