"""A spherical joint on a rigid link's slave in the space co-rotational solve
(:mod:`fem.space.nonlinear`): a rigid platform on three cantilever columns, each column's top
held by a spherical joint whose other node is a slave of the platform's rigid links (the
Gough-Stewart frame's platform joints).

Sources: statics of the whole structure in the deformed configuration (the supports'
reactions balance the applied forces and their moments about the origin, each taken at its
node's displaced position); a joint shares its translations exactly (its nodes coincide); the
tangent against central differences of the solver's own residual."""
from __future__ import annotations

import numpy as np

from fem import SpaceFrameModel, SpaceSection

COLUMN = SpaceSection(E=70e9, G=26e9, A=1e-4, Iy=2e-9, Iz=3e-9, J=4e-9)
LOAD = (300.0, -200.0, -500.0, 40.0, -30.0, 60.0)


def platform_on_columns():
    """(model, centre node, the three spherical joints' (master, slave) nodes)."""
    m = SpaceFrameModel()
    C = m.add_node(0.0, 0.0, 1.0)
    joints = []
    for k in range(3):
        a = 2 * np.pi * k / 3
        x, y = 0.4 * np.cos(a), 0.4 * np.sin(a)
        base, top = m.add_node(x, y, 0.0), m.add_node(x, y, 1.0)
        on_platform = m.add_node(x, y, 1.0)
        m.add_beam(base, top, COLUMN, vecxz=(1.0, 0.0, 0.0))
        m.fix(base)
        m.rigid_link(C, on_platform)
        m.spherical(on_platform, top)
        joints.append((on_platform, top))
    m.add_load(C, *LOAD)
    return m, C, joints


def test_the_joints_stay_closed_and_the_reactions_balance_the_load():
    """At a load turning the platform by 0.08-0.4 rad: every joint closed to rounding, and the
    supports' reactions (the residual pulled back through the constraint equations) balance
    the load's forces to 1e-12 and its moments (about the origin, deformed positions) to 1e-11
    of them (measured 6e-14 and 1.1e-12, the solve's tolerance; before the joints' slaves were
    set from their masters the joints opened by 6-9 mm here and the moments were off by 1.3 N m)."""
    from fem.space.nonlinear import SpaceInternal, SpaceNewton
    from fem.space.nonlinear_joints import pulled_back

    m, C, joints = platform_on_columns()
    sol = m.solve_nonlinear(steps=4, tol=1e-13)
    assert sol.converged and np.abs(sol.u[C, 3:]).min() > 0.05
    u, A = sol.u[:, :3], sol.rotations - np.eye(3)
    x = np.asarray(m.nodes, dtype=float) + u
    for master, slave in joints:
        assert np.abs(x[slave] - x[master]).max() < 1e-15
    newton = SpaceNewton(m, m.load_matrix()[:, 0], SpaceInternal(m), 1e-10, 20)
    rho = pulled_back(m.n_dof, newton.linearized(u, A, 0.0), sol.internal - sol.loads).reshape(-1, 6)
    supports = sorted({c.nodes[0] for c in m.constraints if c.kind == "support"})
    W = np.asarray(LOAD)
    force = rho[supports, :3].sum(axis=0) + W[:3]
    moment = (np.cross(x[supports], rho[supports, :3]) + rho[supports, 3:]).sum(axis=0) + np.cross(x[C], W[:3]) + W[3:]
    assert np.abs(force).max() < 1e-12 * np.abs(W[:3]).max()
    assert np.abs(moment).max() < 1e-11 * np.abs(W[3:]).max()


def test_tangent_is_the_derivative_of_the_residual():
    """K_T against central differences (h = 1e-6) of the reduced residual at the loaded state
    moved off equilibrium, corrections applied as the solver applies them (T du)."""
    from fem.space.nonlinear import SpaceInternal, SpaceNewton

    m, C, _ = platform_on_columns()
    sol = m.solve_nonlinear(steps=4)
    newton = SpaceNewton(m, m.load_matrix()[:, 0], SpaceInternal(m), 1e-10, 20)
    u, A = sol.u[:, :3].copy(), sol.rotations - np.eye(3)
    T = newton.evaluate(u, A, 1.0)[5]
    u, A = newton.update(u, A, T @ (0.01 * np.random.default_rng(2).standard_normal(T.shape[1])))
    _, _, _, R0, K, T = newton.evaluate(u, A, 1.0)
    K = K.toarray()
    h = 1e-6
    for j in range(T.shape[1]):
        plus = newton.evaluate(*newton.update(u, A, T @ (h * np.eye(T.shape[1])[j])), 1.0)[3]
        minus = newton.evaluate(*newton.update(u, A, T @ (-h * np.eye(T.shape[1])[j])), 1.0)[3]
        assert np.abs(K[:, j] - (plus - minus) / (2 * h)).max() < 1e-6 * np.abs(K).max()
