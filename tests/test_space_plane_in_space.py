"""The plane solver's models built in space, in the plane x = 0, give the plane solver's numbers.

The plane solver (fem.FrameModel, verified on its own against closed forms and OpenSees) is the
reference: a plane frame in (y, z) is the space frame with nodes (0, y, z), every beam's
vecxz = (1, 0, 0) (so its local z is the plane's normal x and its local y the plane's y'), plane
springs as space springs in the plane and rotational springs about x, a plane rigid link as a
space rigid link, a plane revolute as a space revolute about x, and the out-of-plane DOFs
(ux, ry, rz) held at every node that is no joint's slave.  The element matrices agree to a few
eps (4e-15 of their largest entry: the tapered closed forms and the axes are computed another
way), the reduced systems have the same DOFs in the same order, so the solutions differ by those
roundings times the frames' stiffness ratio (400 to 3100 here): displacements, reactions and end
forces agree to 1e-12 of their largest value (measured: at most 8.2e-13), energies, which
cancel in u^T K u, to 5e-12 (measured 2.3e-12).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, Section, SpaceFrameModel, SpaceSection

PLANE = ("uy", "uz", "rx")
PLANE_LOCAL = [0, 1, 5, 6, 7, 11]   # the space element's local Fx, Fy, Mz at i and j


def random_plane_frame(rng) -> FrameModel:
    """A clamped tree of beams (some tapered) with extra beams, springs of every kind, a rigid
    link carrying a beam, a revolute and loads in two cases."""
    m = FrameModel()
    n = int(rng.integers(4, 8))
    main = [m.add_node(0.0, 0.0)]
    m.fix(0)
    for k in range(1, n):
        main.append(m.add_node(*rng.uniform(-2, 2, 2)))
        taper = rng.random() < 0.5
        s = Section(E=rng.uniform(1, 3) * 1e11, A=tuple(rng.uniform(1, 4, 2) * 1e-3) if taper else rng.uniform(1, 4) * 1e-3,
                    I=tuple(rng.uniform(1, 4, 2) * 1e-6) if taper else rng.uniform(1, 4) * 1e-6)
        m.add_member(main[int(rng.integers(0, k))], main[k], s, n_elements=int(rng.integers(1, 3)))
    n = m.n_nodes
    i, j = rng.choice(n, 2, replace=False)
    m.add_beam(int(i), int(j), Section(E=2e11, A=1e-3, I=1e-6))
    a, b = rng.choice(n, 2, replace=False)
    m.add_spring(int(a), int(b), 1e6, direction=np.subtract(m.nodes[b], m.nodes[a]))
    m.add_spring(int(a), int(b), 1e4)   # rotational
    m.add_ground_spring(int(rng.integers(1, n)), 2e6, direction=rng.normal(size=2))
    m.add_ground_spring(int(rng.integers(1, n)), 3e4)
    arm = m.add_node(*rng.uniform(-2, 2, 2))
    m.rigid_link(int(rng.integers(0, n)), arm)
    end = m.add_node(*rng.uniform(-2, 2, 2))
    m.add_beam(arm, end, Section(E=1e11, A=2e-3, I=3e-6))
    pin = m.add_node(*m.nodes[int(rng.integers(1, n))])
    m.revolute(int(np.argmin([np.hypot(*np.subtract(p, m.nodes[pin])) if k != pin else np.inf
                               for k, p in enumerate(m.nodes)])), pin)
    m.add_beam(pin, end, Section(E=1.5e11, A=1e-3, I=2e-6))
    for case in range(2):
        for node in range(m.n_nodes):
            m.add_load(node, *rng.normal(size=3) * 1e3, case=case)
    return m


def in_space(plane: FrameModel) -> SpaceFrameModel:
    """The same model in the plane x = 0 (see the module docstring)."""
    m = SpaceFrameModel()
    for (y, z), name in zip(plane.nodes, plane.node_names):
        m.add_node(0.0, y, z, name)
    sections = {}
    for i, j, k, xi0, xi1, member in plane.beams:
        s = plane.sections[k]
        space = sections.setdefault(k, SpaceSection(E=s.E, G=0.4 * s.E, A=s.A, Iy=1e-5, Iz=s.I, J=1e-5))
        m.add_beam(i, j, space, vecxz=(1.0, 0.0, 0.0), xi=(xi0, xi1), member=member)
    for (i, j, k, d), name in zip(plane.springs, plane.spring_names):
        other = None if j < 0 else j
        if d is None:
            m.add_rotational_spring(i, other, k, axis=(1.0, 0.0, 0.0), name=name)
        else:
            m.add_spring(i, other, k, direction=(0.0, *d), name=name)
    slaves = set()
    for c in plane.constraints:
        if c.kind == "support":
            dofs = [PLANE[e.slave % 3] for e in c.equations]
            m.fix(c.nodes[0], dofs=dofs, values=[e.g for e in c.equations], name=c.name)
        elif c.kind == "rigid_link":
            m.rigid_link(c.nodes[0], c.nodes[1], name=c.name)
            slaves.add(c.nodes[1])
        elif c.kind == "revolute":
            m.revolute(c.nodes[0], c.nodes[1], axis=(1.0, 0.0, 0.0), name=c.name)
            slaves.add(c.nodes[1])
        else:
            raise AssertionError(c.kind)
    for node in range(m.n_nodes):
        if node not in slaves:
            m.fix(node, dofs=("ux", "ry", "rz"), name=f"out of plane {node}")
    for case, loads in plane.loads.items():
        for node, (fy, fz, mx) in loads.items():
            m.add_load(node, fy=fy, fz=fz, mx=mx, case=case)
    return m


def close(a, b, tol=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    return np.abs(a - b).max() <= tol * max(np.abs(b).max(), 1e-300)


@pytest.mark.parametrize("seed", range(8))
def test_random_plane_frame_built_in_space_gives_the_plane_numbers(seed):
    plane = random_plane_frame(np.random.default_rng(seed))
    space = in_space(plane)
    p, s = plane.solve(), space.solve()
    assert close(s.u[:, :, 1:4], p.u)
    assert np.abs(s.u[:, :, [0, 4, 5]]).max() <= 1e-13 * np.abs(p.u).max()
    for case in range(p.n_cases):
        reactions = s.reactions(case)
        # the plane reactions at the in-plane DOFs; the out-of-plane holds carry nothing
        assert close(reactions[:, 1:4], p.reactions(case))
        assert np.abs(reactions[:, [0, 4, 5]]).max() <= 1e-12 * np.abs(p.reactions(case)).max()
    assert close(s.end_forces[:, :, PLANE_LOCAL], p.end_forces)
    assert close(s.beam_energy, p.beam_energy, 5e-12)
    assert close(s.link_energy, p.spring_energy, 5e-12)
    assert close(s.spring_forces, p.spring_forces)
    for c in plane.constraints:
        if c.kind == "rigid_link":
            assert close(s.constraint_force(c.name)[1:4], p.constraint_force(c.name))
