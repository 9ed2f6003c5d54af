"""The space solver against OpenSeesPy 3D on random space frames (skipped where openseespy is
absent: ``pip install openseespy``, its wheel needs the system's libblas3 and liblapack3).

OpenSees is an independent code: elasticBeamColumn (and ElasticTimoshenkoBeam for members with
shear areas) with a Linear geomTransf and the same vecxz, rigidLink beam, equalDOF for the ball
joints, zeroLength elements (Elastic materials) for the springs between coincident nodes and to
the ground, the Transformation constraint handler and a dense LAPACK solve.  Displacements,
reactions and the element end forces in local axes agree to 1e-10 of their largest value, also
with uniform member loads on every beam (eleLoad -beamUniform) and with end releases
(-releasez, -releasey).
"""
from __future__ import annotations

import numpy as np
import pytest

try:
    import openseespy.opensees as ops
except (ImportError, OSError) as exc:  # absent, or its wheel without the system BLAS/LAPACK
    pytest.skip(f"openseespy unavailable ({str(exc)[:60]})", allow_module_level=True)

from fem import SpaceFrameModel, SpaceSection  # noqa: E402


def random_frame(rng):
    """(our model, a description OpenSees builds from): a clamped tree of beams in random
    directions with random vecxz (some with shear areas), a rigid link carrying a beam, a ball
    joint carrying a beam, springs along global axes between coincident nodes and to the ground,
    and random loads on every node."""
    m = SpaceFrameModel()
    beams, links, springs, balls = [], [], [], []
    main = [m.add_node(0.0, 0.0, 0.0)]
    m.fix(0)
    n = int(rng.integers(4, 8))
    for k in range(1, n):
        main.append(m.add_node(*rng.uniform(-1.5, 1.5, 3)))
        props = dict(E=rng.uniform(1, 3) * 1e11, G=rng.uniform(0.5, 1.0) * 1e11, A=rng.uniform(1, 4) * 1e-3,
                     Iy=rng.uniform(1, 4) * 1e-6, Iz=rng.uniform(1, 4) * 1e-6, J=rng.uniform(1, 4) * 1e-6)
        if rng.random() < 0.4:
            props.update(Asy=rng.uniform(0.5, 1) * props["A"], Asz=rng.uniform(0.5, 1) * props["A"])
        vecxz = rng.normal(size=3)
        i = main[int(rng.integers(0, k))]
        m.add_beam(i, main[k], SpaceSection(**props), vecxz=vecxz)
        beams.append((i, main[k], props, vecxz))
    arm = m.add_node(*rng.uniform(-1.5, 1.5, 3))
    master = main[int(rng.integers(1, n))]   # not the support: OpenSees books a slave's force at the slave
    m.rigid_link(master, arm)
    links.append((master, arm))
    tip = m.add_node(*rng.uniform(-1.5, 1.5, 3))
    props = dict(E=2e11, G=8e10, A=2e-3, Iy=3e-6, Iz=2e-6, J=4e-6)
    m.add_beam(arm, tip, SpaceSection(**props), vecxz=(0.3, 0.2, 1.0))
    beams.append((arm, tip, props, np.array([0.3, 0.2, 1.0])))
    ball = m.add_node(*m.nodes[tip])
    m.spherical(tip, ball)
    balls.append((tip, ball))
    other = main[int(rng.integers(1, n))]
    m.add_beam(ball, other, SpaceSection(**props), vecxz=(1.0, 0.1, 0.2))
    beams.append((ball, other, props, np.array([1.0, 0.1, 0.2])))
    # springs: between the ball's two nodes (rotations, which the ball leaves free) and to the ground
    for axis in range(3):
        k = float(rng.uniform(1, 5) * 1e4)
        e = np.eye(3)[axis]
        m.add_rotational_spring(tip, ball, k, axis=e)
        springs.append((tip, ball, 3 + axis, k))
    for node in rng.choice(main[1:], 2, replace=False):
        axis = int(rng.integers(0, 6))
        k = float(rng.uniform(1, 5) * (1e6 if axis < 3 else 1e4))
        e = np.eye(3)[axis % 3]
        (m.add_spring if axis < 3 else m.add_rotational_spring)(int(node), None, k, e)
        springs.append((int(node), None, axis, k))
    for node in range(m.n_nodes):
        m.add_load(node, *(rng.normal(size=6) * [1e3, 1e3, 1e3, 1e2, 1e2, 1e2]))
    return m, beams, links, springs, balls


def opensees_solve(m, beams, links, springs, balls, uniform=None, releases=None):
    """Displacements (n, 6), reactions (n, 6) and beam local end forces (n_beams, 12);
    ``uniform`` (n_beams, 3): uniform member loads (wy, wz, wx) per beam (eleLoad -beamUniform);
    ``releases``: {beam: extra elasticBeamColumn arguments, e.g. ["-releasez", 2]}."""
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for k, p in enumerate(m.nodes):
        ops.node(k + 1, *p)
    ops.fix(1, 1, 1, 1, 1, 1, 1)
    ground = {}
    for e, (i, j, props, vecxz) in enumerate(beams):
        ops.geomTransf("Linear", e + 1, *vecxz)
        if "Asy" in props:
            ops.element("ElasticTimoshenkoBeam", e + 1, i + 1, j + 1, props["E"], props["G"], props["A"], props["J"],
                        props["Iy"], props["Iz"], props["Asy"], props["Asz"], e + 1)
        else:
            ops.element("elasticBeamColumn", e + 1, i + 1, j + 1, props["A"], props["E"], props["G"], props["J"],
                        props["Iy"], props["Iz"], e + 1, *(releases or {}).get(e, []))
    for master, slave in links:
        ops.rigidLink("beam", master + 1, slave + 1)
    for master, slave in balls:
        ops.equalDOF(master + 1, slave + 1, 1, 2, 3)
    tag = 1000
    for s, (i, j, axis, k) in enumerate(springs):
        if j is None:
            j = ground.setdefault(i, 10000 + i)
            if j not in ops.getNodeTags():
                ops.node(j, *m.nodes[i])
                ops.fix(j, 1, 1, 1, 1, 1, 1)
            a, b = j, i + 1
        else:
            a, b = i + 1, j + 1
        ops.uniaxialMaterial("Elastic", s + 1, k)
        ops.element("zeroLength", tag + s, a, b, "-mat", s + 1, "-dir", axis + 1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    F = m.load_matrix()[:, 0].reshape(-1, 6)
    for k in range(m.n_nodes):
        ops.load(k + 1, *F[k])
    for e, w in enumerate([] if uniform is None else uniform):
        ops.eleLoad("-ele", e + 1, "-type", "-beamUniform", *w)
    ops.constraints("Transformation")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    assert ops.analyze(1) == 0
    ops.reactions()
    u = np.array([ops.nodeDisp(k + 1) for k in range(m.n_nodes)])
    reactions = np.array([ops.nodeReaction(k + 1) for k in range(m.n_nodes)])
    for i, j in ground.items():   # a spring to the ground: the ground node's reaction
        reactions[i] = np.array(ops.nodeReaction(j))
    forces = np.array([ops.eleResponse(e + 1, "localForce") for e in range(len(beams))])
    ops.wipe()
    return u, reactions, forces


def scaled_gap(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max())


@pytest.mark.parametrize("seed", range(24))
def test_random_space_frame_matches_opensees(seed):
    m, beams, links, springs, balls = random_frame(np.random.default_rng(seed))
    sol = m.solve()
    u, reactions, forces = opensees_solve(m, beams, links, springs, balls)
    assert scaled_gap(sol.u[0], u) < 1e-10
    grounded = [0] + sorted({i for i, j, _, _ in springs if j is None})
    assert scaled_gap(sol.reactions(0)[grounded], reactions[grounded]) < 1e-10
    assert scaled_gap(sol.end_forces[0], forces) < 1e-10


@pytest.mark.parametrize("seed", range(12))
def test_random_space_frame_with_uniform_member_loads_matches_opensees(seed):
    """The same frames with a uniform load (wy, wz, wx) in local axes on every beam (OpenSees'
    eleLoad -beamUniform, on Euler-Bernoulli and Timoshenko elements alike)."""
    rng = np.random.default_rng(100 + seed)
    m, beams, links, springs, balls = random_frame(rng)
    uniform = rng.normal(size=(len(beams), 3)) * 1e3
    for member, (wy, wz, wx) in enumerate(uniform):
        m.add_member_load(member, wy, "local_y")
        m.add_member_load(member, wz, "local_z")
        m.add_member_load(member, wx, "local_x")
    sol = m.solve()
    u, reactions, forces = opensees_solve(m, beams, links, springs, balls, uniform)
    grounded = [0] + sorted({i for i, j, _, _ in springs if j is None})
    assert scaled_gap(sol.u[0], u) < 1e-10
    assert scaled_gap(sol.reactions(0)[grounded], reactions[grounded]) < 1e-10
    assert scaled_gap(sol.end_forces[0], forces) < 1e-10


def test_cantilever_bending_frequencies_match_opensees_consistent_mass():
    """An inclined cantilever of 10 elements, consistent mass: every frequency OpenSees finds
    (elasticBeamColumn -mass rho A -cMass, eigen -fullGenLapack) is one of ours to 1e-9.  Its
    consistent mass has no torsional inertia, so our torsional modes (rho Ip) have no
    counterpart there: they are left out of the comparison, not the other way round."""
    E, G, rho, A, Iy, Iz, J = 2e11, 8e10, 7850.0, 1e-3, 2e-7, 8e-8, 1e-9
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(1 / 3, 2 / 3, 2 / 3)
    m.add_member(root, tip, SpaceSection(E=E, G=G, A=A, Iy=Iy, Iz=Iz, J=J, rho=rho), 10, vecxz=(0.0, 0.0, 1.0))
    m.fix(root)
    ours = m.modal(12).frequencies
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for k, p in enumerate(m.nodes):
        ops.node(k + 1, *p)
    ops.fix(1, 1, 1, 1, 1, 1, 1)
    ops.geomTransf("Linear", 1, 0.0, 0.0, 1.0)
    for e, (i, j, *_) in enumerate(m.beams):
        ops.element("elasticBeamColumn", e + 1, i + 1, j + 1, A, E, G, J, Iy, Iz, 1, "-mass", rho * A, "-cMass")
    theirs = np.sqrt(np.array(ops.eigen("-fullGenLapack", 6))) / (2 * np.pi)
    ops.wipe()
    assert theirs.max() <= ours.max() * (1 + 1e-9)   # ours reach past theirs
    for f in theirs:
        assert np.min(np.abs(ours / f - 1)) < 1e-9, (f, ours)


@pytest.mark.parametrize("seed", range(8))
def test_random_space_frame_with_end_releases_matches_opensees(seed):
    """The same frames with the x-y bending released at the far end of the last beam and the x-z
    bending at the near end of the one before (OpenSees: elasticBeamColumn -releasez 2 and
    -releasey 1)."""
    m, beams, links, springs, balls = random_frame(np.random.default_rng(seed))
    last = len(beams) - 1
    m.release(last, "j", dofs=("rz",))
    m.release(last - 1, "i", dofs=("ry",))
    sol = m.solve()
    u, reactions, forces = opensees_solve(m, beams, links, springs, balls,
                                          releases={last: ["-releasez", 2], last - 1: ["-releasey", 1]})
    assert scaled_gap(sol.u[0], u) < 1e-10
    assert scaled_gap(sol.end_forces[0], forces) < 1e-10
