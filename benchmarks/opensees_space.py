"""The benchmark's space tripod (benchmarks.space.space_frame) in OpenSeesPy 3D, built once and
moved model by model: ``elasticBeamColumn`` with a ``Linear`` transformation per vecxz,
``rigidLink beam`` for the rigid links (made again per model: an MP constraint keeps the lever
it was made with; so are the beam elements: a moved node does not reach a 3D elasticBeamColumn's
axes and length -- measured, 3 % off without), ``equalDOF`` for the ball (1-3) and universal (1-3 and 6: the rotation about
axis1 x axis2 = z) joints, ``zeroLength`` springs to fixed ground nodes, ``Transformation``
constraints, ``ProfileSPD`` and ``Linear -factorOnce``: one factorization per model for its
load cases.
"""
from __future__ import annotations

import numpy as np

from .opensees_model import linear_static_analysis


class TunedOpenSees3D:
    """A :class:`fem.SpaceFrameModel` of Euler-Bernoulli prismatic beams, rigid links, spherical
    and universal (axes x, y) joints, springs and diagonal bushings to the ground in OpenSees."""

    def __init__(self, ops, model):
        self.ops, self.model = ops, model
        ops.wipe()
        ops.model("basic", "-ndm", 3, "-ndf", 6)
        for k, xyz in enumerate(model.nodes):
            ops.node(k + 1, *xyz)
        transforms: dict = {}
        self.beams = []
        for e, (i, j, sec, *_r) in enumerate(model.beams):
            v = tuple(model.beam_vecxz[e])
            if v not in transforms:
                transforms[v] = len(transforms) + 1
                ops.geomTransf("Linear", transforms[v], *v)
            s = model.sections[sec]
            self.beams.append((e + 1, i + 1, j + 1, float(s.A), s.E, s.G, float(s.J), float(s.Iy), float(s.Iz),
                               transforms[v]))
            ops.element("elasticBeamColumn", *self.beams[-1])
        self.links = []
        for c in model.constraints:
            a, b = (n + 1 for n in (c.nodes + c.nodes)[:2])
            if c.kind == "support":
                ops.fix(a, *[1] * 6)
            elif c.kind == "rigid_link":
                ops.rigidLink("beam", a, b)
                self.links.append((a, b))
            elif c.kind == "spherical":
                ops.equalDOF(a, b, 1, 2, 3)
            elif c.kind == "universal":
                ops.equalDOF(a, b, 1, 2, 3, 6)
            else:
                raise ValueError(f"TunedOpenSees3D: no {c.kind} joint")
        tag = model.n_nodes + 1
        self.ground = []
        for (i, j, K6), kind in zip(model.links, model.link_kinds):
            if j >= 0:
                raise ValueError("TunedOpenSees3D: springs to the ground only")
            ops.node(tag, *model.nodes[i])
            ops.fix(tag, *[1] * 6)
            dirs = [d for d in range(6) if K6[d, d] > 0]
            if np.count_nonzero(K6 - np.diag(np.diag(K6))) or (kind[0] == "spring" and len(dirs) != 1):
                raise ValueError("TunedOpenSees3D: springs along a global axis and diagonal bushings only")
            for d in dirs:
                ops.uniaxialMaterial("Elastic", 100 * tag + d, float(K6[d, d]))
            ops.element("zeroLength", tag, tag, i + 1, "-mat", *[100 * tag + d for d in dirs],
                        "-dir", *[d + 1 for d in dirs])
            self.ground.append((tag, i))
            tag += 1
        linear_static_analysis(ops)

    def solve(self, coords: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """(c, n_nodes, 6) displacements at node coordinates ``coords`` (n_nodes, 3) under
        ``loads`` (c, n_loaded, 6) on the template's first nodes (one factorization)."""
        ops = self.ops
        ops.reset()
        for k in range(self.model.n_nodes):
            for d in range(3):
                ops.setNodeCoord(k + 1, d + 1, float(coords[k, d]))
        for tag, node in self.ground:
            for d in range(3):
                ops.setNodeCoord(tag, d + 1, float(coords[node, d]))
        ops.updateElementDomain()
        for beam in self.beams:   # a 3D Linear transformation keeps the axes it was made with: made again
            ops.remove("element", beam[0])
            ops.element("elasticBeamColumn", *beam)
        for master, slave in self.links:
            ops.remove("mp", slave)
            ops.rigidLink("beam", master, slave)
        ops.algorithm("Linear", "-factorOnce")
        ops.analysis("Static")
        out = np.empty((loads.shape[0], self.model.n_nodes, 6))
        for case in range(loads.shape[0]):
            ops.pattern("Plain", case + 1, 1)
            for node in np.flatnonzero(np.any(loads[case], axis=1)):
                ops.load(int(node) + 1, *loads[case, node].tolist())
            ops.reset()
            if ops.analyze(1) != 0:
                raise RuntimeError("OpenSees analysis failed")
            out[case] = [ops.nodeDisp(k + 1) for k in range(self.model.n_nodes)]
            ops.remove("loadPattern", case + 1)
        return out
