"""The large-displacement solve in the small: at a tiny load it is the linear solve, at zero load
its tangent is the linear stiffness, at a finite load its tangent is the derivative of its own
equilibrium, and what it does not model is refused by name (``FrameModel.solve_nonlinear``,
:mod:`fem.nonlinear`).

Sources: the co-rotational formulation linearizes to the linear frame element (Crisfield,
*Non-linear Finite Element Analysis of Solids and Structures*, vol. 1, 1991, sec. 7.3: B at
u = 0 is the linear strain-displacement map, the geometric terms vanish with the forces); the
tangent is checked against central differences of the solution itself (no value of the code
under test is an expected value).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, MechanismError, ModelError, Section


def machine_like_frame(scale: float = 1.0) -> tuple[FrameModel, dict[str, int]]:
    """A frame with every joint and spring kind the linear solve takes: two columns (one on a
    roller), a beam with a released end, a rigid link to an offset tool point, a revolute to a
    hanging link, a chord spring between distinct nodes, a spring to the ground, a rotational
    spring, a general MPC; loads times ``scale``."""
    m = FrameModel()
    s = Section(E=210e9, A=4e-4, I=3e-7, As=3e-4, G=80e9)
    a, b = m.add_node(0.0, 0.0), m.add_node(1.2, 0.0)
    c, d = m.add_node(0.0, 1.0), m.add_node(1.2, 1.1)
    m.add_member(a, c, s, n_elements=3)
    m.add_member(b, d, s, n_elements=3)
    beam = m.add_member(c, d, s, n_elements=4)
    m.release(m.member_beams(2)[-1], "j")
    m.fix(a)
    m.fix(b, ["uz", "rx"])
    m.add_ground_spring(b, 5e6, direction=(1.0, 0.0))
    tool = m.add_node(0.7, 1.45)
    m.rigid_link(beam[2], tool)
    pin = m.add_node(0.0, 1.0)
    m.revolute(c, pin)
    hang = m.add_node(-0.4, 0.6)
    m.add_beam(pin, hang, s)
    m.add_spring(hang, a, 2e6, direction=np.subtract(m.nodes[a], m.nodes[hang]))
    m.add_spring(pin, c, 3e3)                         # rotational, between the coincident nodes
    far = m.add_node(1.6, 1.1)
    m.add_beam(d, far, s)
    m.mpc((far, "rx"), [((d, "rx"), 1.0)])
    m.add_load(tool, fy=300.0 * scale, fz=-500.0 * scale, mx=40.0 * scale)
    m.add_load(hang, fz=-200.0 * scale)
    m.add_load(far, fy=-150.0 * scale)
    return m, {"tool": tool, "hang": hang, "far": far}


def test_a_tiny_load_gives_the_linear_solution():
    """Loads that move the frame by ~3e-11 of its size: the nonlinear solution equals the linear
    one to 1e-9 relative (measured 1.2e-10; the difference is second order in u / L: 1.2e-9 at
    ten times the load, 1.2e-11 at a tenth)."""
    m, _ = machine_like_frame(scale=1e-7)
    linear = m.solve().u[0]
    r = m.solve_nonlinear(steps=1, tol=1e-13)
    assert r.converged
    assert np.max(np.abs(r.u - linear)) <= 1e-9 * np.max(np.abs(linear))


def test_the_tangent_at_zero_load_is_the_linear_stiffness():
    """No load: the state is u = 0 and the tangent is the linear reduced stiffness T^T K T of the
    linear solve, on the same independent DOFs, to rounding."""
    m, _ = machine_like_frame(scale=0.0)
    linear = m.solve()
    r = m.solve_nonlinear(steps=1)
    assert np.array_equal(r.masters, linear.masters)
    K, K_T = linear.reduced.toarray(), r.reduced.toarray()
    assert np.max(np.abs(K_T - K)) <= 1e-12 * np.max(np.abs(K))
    assert np.all(r.u == 0.0)


def test_the_loaded_tangent_is_the_derivative_of_the_equilibrium():
    """At a finite load (tip of a cantilever, deflection ~0.3 L, a rigid link turning with it):
    the inverse of the condensed tangent at the tool point equals the central difference
    du / df of the solutions at f +- eps (eps = 1e-4 of f): the tangent is consistent, rigid
    link's second derivative included."""
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(1.0, 0.0)
    m.add_member(a, b, Section(E=1.0, A=1e4, I=1.0), n_elements=4)
    m.fix(a)
    tool = m.add_node(1.2, 0.3)
    m.rigid_link(tool, b)                 # the tool point is the master: its DOFs are independent
    base = np.array([0.4, -1.5, 0.2])

    def solve(f):
        m.loads.clear()
        m.add_load(tool, *f)
        return m.solve_nonlinear(steps=2, tol=1e-13)

    r = solve(base)
    C = np.linalg.inv(r.condensed_stiffness(tool))
    eps = 1e-4 * np.abs(base).max()
    D = np.empty((3, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = eps
        D[:, k] = (solve(base + e).displacement(tool) - solve(base - e).displacement(tool)) / (2 * eps)
    assert abs(r.displacement(tool)[1]) > 0.25          # a large deflection
    np.testing.assert_allclose(C, D, atol=1e-6 * np.abs(D).max())


def test_convergence_is_reported_per_step_and_the_state_is_in_equilibrium():
    """Each increment reports its load factor and its residual history, falling to tol; at the
    deformed state the supports' and the ground spring's forces balance the loads (sum of the
    forces on the free body; the joints' pairs cancel)."""
    m, _ = machine_like_frame(scale=1.0)
    r = m.solve_nonlinear(steps=3, tol=1e-11)
    assert r.steps[-1].load_factor == 1.0 and r.load_factor == 1.0
    assert all(s.iterations >= 1 and s.residuals[0] > s.residuals[-1] for s in r.steps)
    assert r.status == "converged" and "converged in" in r.message
    b = 1
    spring = np.array([5e6 * r.u[b, 0], 0.0])           # the ground spring's pull, inside f_int
    total = r.constraint_forces[:, :2].sum(axis=0) - spring
    np.testing.assert_allclose(total, -np.array([300.0 - 150.0, -500.0 - 200.0]), rtol=1e-8, atol=1e-6)


@pytest.mark.parametrize("setup, words", [
    (lambda m: m.add_member_load(0, 10.0), "load case 0 has member loads, which are not supported"),
    (lambda m: m.add_gravity(case=0), "load case 0 has gravity, which is not supported"),
])
def test_what_it_does_not_model_is_refused_by_name(setup, words):
    """Member loads and gravity in the case solved are refused (their direction at large rotations
    is a choice); in another case they do not stand in the way."""
    m, _ = machine_like_frame(scale=1e-3)
    setup(m)
    with pytest.raises(ModelError, match=words):
        m.solve_nonlinear()
    other, _ = machine_like_frame(scale=1e-3)
    other.add_member_load(0, 10.0, case=1)
    other.add_gravity(case=2)
    assert other.solve_nonlinear(case=0, steps=1).converged


@pytest.mark.parametrize("options, words", [
    ({"steps": 0}, "steps must be >= 1"), ({"steps": 2.5}, "steps must be a whole number"),
    ({"tol": 0.0}, "tol must be a number in"), ({"tol": "x"}, "tol must be a number in"),
    ({"on_failure": "ignore"}, "on_failure must be"), ({"local": "cubic"}, "local must be"),
    ({"case": 3}, "load case 3 does not exist"),
])
def test_bad_options_are_refused(options, words):
    m, _ = machine_like_frame()
    with pytest.raises(ModelError, match=words):
        m.solve_nonlinear(**options)


def test_a_mechanism_is_refused_as_in_the_linear_solve():
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(1.0, 0.0)
    m.add_beam(a, b, Section(E=1.0, A=1.0, I=1.0))
    m.fix(a, ["uy", "uz"])
    m.add_load(b, fz=-1.0)
    with pytest.raises(MechanismError):
        m.solve_nonlinear()


def test_the_space_solver_refuses_a_joint_it_does_not_model_by_name():
    """The space solver has its own co-rotational solve (tests/test_space_nonlinear_*.py); a joint
    it does not model at large rotations is refused by name."""
    from fem import SpaceFrameModel, SpaceSection

    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(1.0, 0.0, 0.0)
    m.add_beam(a, b, SpaceSection(E=1.0, G=0.4, A=1.0, Iy=1.0, Iz=1.0, J=1.0))
    c = m.add_node(2.0, 0.0, 0.0)
    m.add_beam(b, c, SpaceSection(E=1.0, G=0.4, A=1.0, Iy=1.0, Iz=1.0, J=1.0))
    m.mpc((c, "rx"), [((b, "rx"), 1.0)], name="the hinge")    # one rotation of three: not exact
    m.fix(a)
    m.add_load(b, fy=1.0)
    with pytest.raises(ModelError, match="the hinge is a mpc joint"):
        m.solve_nonlinear()
