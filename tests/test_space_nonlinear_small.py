"""The space large-displacement solve in the small: its kernels against their definitions, a
tiny load against the linear solve, its tangent against central differences of its own
residual, equilibrium at a loaded state, and what it does not model refused by name
(``SpaceFrameModel.solve_nonlinear``, :mod:`fem.space.nonlinear`, :mod:`fem.space.corotational`).

Sources: the co-rotational beam linearizes to the linear element (Battini & Pacoste, CMAME 191
(2002) 1755-1789, sec. 3: at zero displacement B is the linear strain-displacement map and the
geometric terms vanish); a rigid motion strains nothing; the internal forces are the gradient of
the element's strain energy (central differences of the energy, the rotations perturbed by
exp(skew(dw)) R); the tangent is checked against central differences of the residual (no value
of the code under test is an expected value).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import ModelError, SpaceFrameModel, SpaceSection
from fem.space import corotational as cr


def space_frame(scale: float = 1.0) -> tuple[SpaceFrameModel, dict[str, int]]:
    """A space frame with every element and joint kind the co-rotational solve takes: two
    columns (one tapered, one Timoshenko), a beam with a released end, a rigid link to an offset
    tool point, a spherical joint to a hanging link, a chord spring between distinct nodes, a
    spring and a bushing to the ground, rotational springs between coincident nodes, a general MPC
    among translations; loads
    (forces and moments) times ``scale``."""
    m = SpaceFrameModel()
    s = SpaceSection(E=210e9, G=80e9, A=4e-4, Iy=3e-7, Iz=2e-7, J=4e-7, Asy=3e-4, Asz=3e-4)
    taper = SpaceSection(E=210e9, G=80e9, A=(5e-4, 3e-4), Iy=(4e-7, 2e-7), Iz=(3e-7, 1.5e-7), J=(5e-7, 3e-7))
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(1.2, 0.3, 0.0)
    c, d = m.add_node(0.0, 0.0, 1.0), m.add_node(1.2, 0.3, 1.1)
    m.add_member(a, c, taper, n_elements=3, vecxz=(1.0, 0.0, 0.0))
    m.add_member(b, d, s, n_elements=2, vecxz=(1.0, 0.0, 0.0))
    beam = m.add_member(c, d, s, n_elements=3, vecxz=(0.0, 0.0, 1.0))
    m.release(len(m.beams) - 1, "j", ("ry",))
    m.fix(a)
    m.fix(b, ["uz", "rx", "ry", "rz"])
    m.add_spring(b, None, 5e6, direction=(1.0, 0.2, 0.0))
    m.add_bushing(b, None, np.diag([0.0, 3e6, 0.0, 0.0, 0.0, 0.0]) + 1e5 * np.ones((6, 6)) * 0.0)
    tool = m.add_node(0.7, 0.5, 1.45)
    m.rigid_link(beam[1], tool)
    pin = m.add_node(0.0, 0.0, 1.0)
    m.spherical(c, pin)
    hang = m.add_node(-0.4, 0.1, 0.6)
    m.add_beam(pin, hang, s, vecxz=(0.0, 0.0, 1.0))
    m.add_spring(hang, a, 2e6, direction=np.subtract(m.nodes[a], m.nodes[hang]))
    m.add_rotational_spring(pin, c, 3e3, axis=(0.3, 1.0, 0.2))
    m.add_rotational_spring(pin, c, 2e3, axis=(1.0, -0.3, 0.0))
    m.add_rotational_spring(pin, c, 1e3, axis=(0.0, 0.0, 1.0))
    far = m.add_node(1.6, 0.3, 1.1)
    m.add_beam(d, far, s, vecxz=(0.0, 0.0, 1.0))
    m.mpc((far, "uz"), [((d, "uz"), 1.0)], name="level tie")   # among translations: exact
    m.add_load(tool, fx=120.0 * scale, fy=300.0 * scale, fz=-500.0 * scale, mx=40.0 * scale, mz=-25.0 * scale)
    m.add_load(hang, fz=-200.0 * scale, fy=80.0 * scale)
    m.add_load(d, fx=-150.0 * scale, my=30.0 * scale)
    return m, {"tool": tool, "hang": hang, "d": d}


def _turned(R, dw):
    return cr.exp_rotation(dw) @ R


def test_a_rigid_motion_strains_nothing_and_the_forces_are_the_energy_gradient():
    """A beam turned and moved rigidly has zero natural deformations; at a random state its
    internal forces are the central differences of its strain energy
    E = k_a (u_bar + b)^2 / 2 + theta^T k_theta theta / 2 (b the bowing shortening), to 1e-7."""
    rng = np.random.default_rng(3)
    X21 = np.array([[1.0, 0.4, -0.3]])
    R0 = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    R0[:, 0] = X21[0] / np.linalg.norm(X21)
    R0 = np.linalg.qr(R0)[0] * np.sign(np.linalg.qr(R0)[0][:, 0] @ X21[0])
    R0[:, 2] = np.cross(R0[:, 0], R0[:, 1])
    R0 = R0[None]
    A = rng.normal(size=(7, 7))
    k_n = (A @ A.T)[None]
    k_n[:, 0, 1:] = k_n[:, 1:, 0] = 0.0
    Gz = np.array([[[0.13, -0.03], [-0.03, 0.13]]])
    Gy = 1.2 * Gz
    Q = cr.exp_rotation(np.array([0.4, -2.0, 1.0]))
    t = np.array([1.0, 2.0, 3.0])
    u = np.stack([t, Q @ X21[0] + t - X21[0]])[None]
    d = cr.beam_deformations(X21, R0, u, np.stack([Q, Q])[None] - np.eye(3))[0]
    assert np.max(np.abs(d)) < 1e-14

    u = 0.3 * rng.normal(size=(1, 2, 3))
    R = cr.exp_rotation(rng.normal(size=(1, 2, 3)))
    I = np.eye(3)

    def energy(u, R):
        d = cr.beam_deformations(X21, R0, u, R - I)[0][0]
        b = 0.5 * (d[[3, 6]] @ Gz[0] @ d[[3, 6]] + d[[2, 5]] @ Gy[0] @ d[[2, 5]])
        return 0.5 * k_n[0, 0, 0] * (d[0] + b) ** 2 + 0.5 * d[1:] @ k_n[0, 1:, 1:] @ d[1:]

    f = cr.beam_forces(X21, R0, k_n, Gz, Gy, u, R - I)[0][0]
    h, grad = 1e-6, np.empty(12)
    for k in range(12):
        node, c = divmod(k, 6)
        up, um, Rp, Rm = u.copy(), u.copy(), R.copy(), R.copy()
        if c < 3:
            up[0, node, c] += h
            um[0, node, c] -= h
        else:
            e = np.zeros(3)
            e[c - 3] = h
            Rp[0, node], Rm[0, node] = _turned(R[0, node], e), _turned(R[0, node], -e)
        grad[k] = (energy(up, Rp) - energy(um, Rm)) / (2 * h)
    np.testing.assert_allclose(f, grad, atol=1e-7 * np.abs(grad).max())


def test_a_tiny_load_gives_the_linear_solution():
    """Loads that move the frame by ~3e-10 of its size: the nonlinear solution equals the linear
    one to 1e-9 relative, every element and joint kind included (the difference is second order
    in u / L: 1.6e-9 at ten times the load)."""
    m, _ = space_frame(scale=1e-8)
    linear = m.solve().u[0]
    r = m.solve_nonlinear(steps=1, tol=1e-13)
    assert r.converged and r.u.shape == (m.n_nodes, 6)
    assert np.max(np.abs(r.u.ravel() - linear.ravel())) <= 1e-9 * np.max(np.abs(linear))


def _central_differences(m, r):
    """(K_T, D): the solution's reduced tangent and the central differences of the reduced
    residual over its independent DOFs, each moved by +-1e-6 (rotations by a spin)."""
    from fem.space.nonlinear import SpaceInternal, SpaceNewton

    newton = SpaceNewton(m, r.loads, SpaceInternal(m), 1e-10, 30)
    K_T = r.reduced.toarray()
    u0, A = r.u[:, :3].copy(), r.rotations - np.eye(3)
    T = newton.reduce(A, 0.0)[0]
    h, D = 1e-6, np.empty_like(K_T)
    for k in range(K_T.shape[0]):
        e = np.zeros(K_T.shape[0])
        e[k] = h
        plus = newton.evaluate(*newton.update(u0, A, T @ e), 1.0)[3]
        minus = newton.evaluate(*newton.update(u0, A, -(T @ e)), 1.0)[3]
        D[:, k] = (plus - minus) / (2 * h)
    return K_T, D


def test_the_tangent_of_a_turned_cantilever_is_the_derivative_of_its_residual():
    """A two-element cantilever with a rigid link to a tool point and a bushing, loaded by a force
    and a moment at the tool until it turns by ~0.5 rad: K_T equals the central differences of
    the reduced residual to 1e-6 of its largest entry (measured 2e-12; it is not symmetric: moments on
    nodes)."""
    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(1.0, 0.2, 0.1)
    m.add_member(a, b, SpaceSection(E=1.0, G=0.4, A=1e3, Iy=1.5, Iz=1.0, J=1.2), n_elements=2, vecxz=(0.0, 0.0, 1.0))
    m.fix(a)
    tool = m.add_node(1.2, 0.5, 0.3)
    m.rigid_link(b, tool)
    far = m.add_node(1.2, 0.5, 0.3)
    m.add_bushing(tool, far, np.diag([2.0, 3.0, 4.0, 0.5, 0.6, 0.7]))
    m.fix(far, ["ux", "uy", "uz"])
    m.add_load(tool, fy=0.3, fz=-0.5, mx=0.2)
    m.add_load(far, my=0.1)
    r = m.solve_nonlinear(steps=2)
    assert np.linalg.norm(r.displacement(tool)[3:]) > 0.3
    K_T, D = _central_differences(m, r)
    assert np.max(np.abs(K_T - K_T.T)) > 1e-5 * np.abs(K_T).max()      # measured 5.5e-5: the moments
    np.testing.assert_allclose(K_T, D, atol=1e-6 * np.abs(K_T).max())


@pytest.mark.slow
def test_the_tangent_is_the_derivative_of_the_residual():
    """At a loaded state (the tool turned by ~0.1 rad, moments on the nodes: the tangent is not
    symmetric), K_T equals the central differences of the reduced residual T^T (f_int - f) over
    the independent DOFs, each moved by +-1e-6 (rotations by a spin), to 1e-6 of its largest entry."""
    m, nodes = space_frame(scale=600.0)
    r = m.solve_nonlinear(steps=3)
    assert np.linalg.norm(r.displacement(nodes["tool"])[3:]) > 0.05
    K_T, D = _central_differences(m, r)
    assert np.max(np.abs(K_T - K_T.T)) > 1e-6 * np.abs(K_T).max()      # not symmetric: moments on nodes
    np.testing.assert_allclose(K_T, D, atol=1e-6 * np.abs(K_T).max())


@pytest.mark.slow
def test_the_loaded_state_is_in_equilibrium_and_reported_per_step():
    """Each increment reports its residuals, falling; at the deformed state the constraint
    forces (supports) and the springs to the ground balance the loads: f_int - f sums, with the
    ground links' forces, to minus the total load (forces: translations)."""
    m, _ = space_frame(scale=600.0)
    r = m.solve_nonlinear(steps=3, tol=1e-11)
    assert r.status == "converged" and r.load_factor == 1.0 and "converged in" in r.message
    assert all(s.iterations >= 1 and s.residuals[0] > s.residuals[-1] for s in r.steps)
    supports = {c.nodes[0] for c in m.constraints if c.kind == "support"}
    reaction = r.constraint_forces[sorted(supports), :3].sum(axis=0)
    b = 1
    ground = 5e6 * np.outer(*(2 * [np.array([1.0, 0.2, 0.0]) / np.linalg.norm([1.0, 0.2, 0.0])])) @ r.u[b, :3]
    ground += np.array([0.0, 3e6 * r.u[b, 1], 0.0])
    total = r.loads.reshape(-1, 6)[:, :3].sum(axis=0)
    np.testing.assert_allclose(reaction - ground, -total, atol=1e-7 * np.abs(total).max())


@pytest.mark.parametrize("setup, words", [
    (lambda m: m.mpc((3, "rx"), [((2, "rx"), 1.0)], name="twist tie"), "twist tie is a mpc joint"),
    (lambda m: m.add_member_load(0, 10.0), "load case 0 has member loads"),
    (lambda m: m.add_gravity(case=0), "load case 0 has gravity"),
])
def test_what_it_does_not_model_is_refused_by_name(setup, words):
    m, _ = space_frame(scale=1e-3)
    setup(m)
    with pytest.raises(ModelError, match=words):
        m.solve_nonlinear()


def test_a_chain_of_rigid_links_and_bad_options_are_refused():
    m, nodes = space_frame()
    far = m.add_node(1.0, 1.0, 2.0)
    m.rigid_link(nodes["tool"], far)
    with pytest.raises(ModelError, match="slave of another rigid link"):
        m.solve_nonlinear()
    m, _ = space_frame()
    for options, words in (({"steps": 0}, "steps must be >= 1"), ({"local": "cubic"}, "local must be"),
                           ({"case": 3}, "load case 3 does not exist")):
        with pytest.raises(ModelError, match=words):
            m.solve_nonlinear(**options)
