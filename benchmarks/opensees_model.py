"""The paper-equivalent machine model in OpenSeesPy -- the FE code a user would otherwise
script.  Same nodes, same (uniform, mid-element) bar sections, same springs:

- bars: ``elasticBeamColumn`` elements with moment releases at the pins (R_i and A/B);
- platform and nut offsets: ``rigidLink beam`` from P to A, B, C and from N_i to R_i;
- nuts: fixed in y and rotation, on ``zeroLength`` motor springs along z to fixed ground nodes;
- chain 3: the carriage shares C's translations and only adds the motor-3 spring along y, so
  the spring goes on C itself (a ``zeroLength`` to ground along y);
- ``Transformation`` constraint handler.

Two variants.  :class:`TunedOpenSees` (the reference of the benchmark) builds the model once and
per pose only moves it: ``setNodeCoord`` for every node, ``updateElementDomain``, the five rigid
links removed and made again (an MP constraint keeps the lever it was made with), and one
factorization (``algorithm Linear -factorOnce``, ``system ProfileSPD``) for the three unit
cases, whose loads switch on one after the other (each pattern's ``Path`` series is 1 at its own
time step only; the linear algorithm solves K u = F(t) at every step).  :func:`compliance_opensees`
(the naive variant) wipes and builds the model at every pose and runs three analyses.
"""
from __future__ import annotations

import atexit
import functools
import importlib.util
import os
import sys
from pathlib import Path

import numpy as np


OPENSEES_ADVICE = ("the openseespy wheel needs the system BLAS/LAPACK (Debian/Ubuntu: apt-get install libblas3 "
                   "liblapack3)")


class OpenSeesUnavailable(RuntimeError):
    """openseespy cannot be used here; the message says why and what to do."""


def import_opensees():
    """Import openseespy; if its bundled shared libraries are not found, re-run this process
    with their folder on LD_LIBRARY_PATH (the Linux wheel needs it on some machines).

    Raises :class:`OpenSeesUnavailable` saying why: not installed, or its shared library failed
    to load (with the system packages it needs).
    """
    try:
        import openseespy.opensees as ops  # noqa: F401

        quiet_exit()
        return ops
    except ImportError as exc:
        spec = importlib.util.find_spec("openseespy")
        if spec is None or not spec.submodule_search_locations:
            raise OpenSeesUnavailable("openseespy is not installed (pip install -e '.[bench]')") from None
        if os.environ.get("_PKM_OPENSEES_RETRY"):
            raise OpenSeesUnavailable(f"openseespy's shared library failed to load ({str(exc)[:120]}); "
                                      f"{OPENSEES_ADVICE}") from None
        root = Path(next(iter(spec.submodule_search_locations)))
        libs = sorted({str(p.parent) for p in root.rglob("*.so*")})
        env = dict(os.environ, _PKM_OPENSEES_RETRY="1",
                   LD_LIBRARY_PATH=os.pathsep.join(libs + [os.environ.get("LD_LIBRARY_PATH", "")]))
        os.execve(sys.executable, [sys.executable, "-m", "benchmarks", *sys.argv[1:]], env)
    except OSError as exc:  # a library found but unusable
        raise OpenSeesUnavailable(f"openseespy's shared library failed to load ({str(exc)[:120]}); "
                                  f"{OPENSEES_ADVICE}") from None


@functools.cache  # once per process
def quiet_exit() -> None:
    """Keep OpenSees' "Process 0 Terminating" out of the output: the line its library writes to
    standard error (file descriptor 2) when the process ends, after the interpreter has finished --
    past the last line of Python, so no Python code can catch or filter it.  At the interpreter's
    exit (an atexit handler) standard error is flushed and descriptor 2 pointed at the null device.

    Call it once OpenSees is loaded (:func:`import_opensees` does, and so do the tests that load
    it); later calls add nothing.  Everything written before the handler runs arrives as before
    (reports, warnings, an uncaught exception's traceback: printed before atexit); dropped with the
    line is only what comes later in that process: the exit handlers registered before this one
    (atexit runs the last registered first) and the interpreter's own last words at shutdown.
    """
    atexit.register(_null_stderr)


def _null_stderr() -> None:
    try:
        sys.stderr.flush()
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        os.close(null)
    except (OSError, ValueError, AttributeError):  # no stderr to silence, or it is closed already
        pass


def compliance_opensees(ops, frame, coords: np.ndarray, section_values) -> np.ndarray:
    """C (3, 3) of one pose: build the model of ``frame`` (a compare.models.paper_fem.RobotFrame, its
    topology) at node coordinates ``coords`` (n_nodes, 2) with the uniform sections
    ``section_values`` [(A, I) per beam], and solve three unit load cases at P."""
    model, nodes = frame.model, frame.nodes
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    # pins: the bar end nodes become the platform / nut-side nodes themselves, with releases
    alias = {nodes["bar1_R"]: nodes["R1"], nodes["bar1_A"]: nodes["A"],
             nodes["bar2_R"]: nodes["R2"], nodes["bar2_B"]: nodes["B"]}
    for k, (y, z) in enumerate(coords.tolist()):
        if k not in alias and k != nodes["N3"]:
            ops.node(k + 1, y, z)
    ops.geomTransf("Linear", 1)
    for e, (i, j, *_rest) in enumerate(model.beams):
        release = (1 if i in alias else 0) + (2 if j in alias else 0)
        A, I = section_values[e]
        ops.element("elasticBeamColumn", e + 1, alias.get(i, i) + 1, alias.get(j, j) + 1, A, model.sections[0].E,
                    I, 1, "-release", release)
    for name in ("A", "B", "C"):
        ops.rigidLink("beam", nodes["P"] + 1, nodes[name] + 1)
    for chain in (1, 2):
        ops.rigidLink("beam", nodes[f"N{chain}"] + 1, nodes[f"R{chain}"] + 1)
        ops.fix(nodes[f"N{chain}"] + 1, 1, 0, 1)
    tag = model.n_nodes + 1
    for (node, k, direction) in ((nodes["N1"], model.springs[frame.springs["motor_1"]][2], 2),
                                 (nodes["N2"], model.springs[frame.springs["motor_2"]][2], 2),
                                 (nodes["C"], model.springs[frame.springs["motor_3"]][2], 1)):
        ops.node(tag, *coords[node].tolist())
        ops.fix(tag, 1, 1, 1)
        ops.uniaxialMaterial("Elastic", tag, k)
        ops.element("zeroLength", tag, tag, node + 1, "-mat", tag, "-dir", direction)
        tag += 1
    P = nodes["P"] + 1
    C = np.empty((3, 3))
    ops.timeSeries("Constant", 1)
    for case in range(3):
        ops.pattern("Plain", case + 1, 1)
        ops.load(P, *np.eye(3)[case])
        ops.constraints("Transformation")
        ops.numberer("RCM")
        ops.system("BandGeneral")
        ops.algorithm("Linear")
        ops.integrator("LoadControl", 1.0)
        ops.analysis("Static")
        if ops.analyze(1) != 0:
            raise RuntimeError("OpenSees analysis failed")
        C[:, case] = ops.nodeDisp(P)
        ops.remove("loadPattern", case + 1)
        ops.wipeAnalysis()
        ops.reset()
    return C



def linear_static_analysis(ops) -> None:
    """The tuned models' analysis: one constant time series, the Transformation constraint
    handler, RCM numbering, a profile SPD system factored once, a linear load-controlled step."""
    ops.timeSeries("Constant", 1)
    ops.constraints("Transformation")
    ops.numberer("RCM")
    ops.system("ProfileSPD")
    ops.integrator("LoadControl", 1.0)
    ops.algorithm("Linear", "-factorOnce")
    ops.analysis("Static")

class TunedOpenSees:
    """The model of a frame built once in OpenSees, moved and solved pose by pose.

    Parameters
    ----------
    ops : module                 openseespy.opensees (see :func:`import_opensees`)
    frame : RobotFrame           the topology (compare.models.paper_fem)
    section_values : list        (A, I) of every beam, uniform per element
    """

    def __init__(self, ops, frame, section_values):
        self.ops, self.frame = ops, frame
        model, nodes = frame.model, frame.nodes
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        self.alias = {nodes["bar1_R"]: nodes["R1"], nodes["bar1_A"]: nodes["A"],
                      nodes["bar2_R"]: nodes["R2"], nodes["bar2_B"]: nodes["B"]}
        self.moving = [k for k in range(model.n_nodes) if k not in self.alias and k != nodes["N3"]]
        for k in self.moving:
            ops.node(k + 1, *model.nodes[k])
        ops.geomTransf("Linear", 1)
        for e, (i, j, *_rest) in enumerate(model.beams):
            release = (1 if i in self.alias else 0) + (2 if j in self.alias else 0)
            A, I = section_values[e]
            ops.element("elasticBeamColumn", e + 1, self.alias.get(i, i) + 1, self.alias.get(j, j) + 1, A,
                        model.sections[0].E, I, 1, "-release", release)
        self.links = [(nodes["P"] + 1, nodes[name] + 1) for name in ("A", "B", "C")]
        self.links += [(nodes[f"N{c}"] + 1, nodes[f"R{c}"] + 1) for c in (1, 2)]
        for master, slave in self.links:
            ops.rigidLink("beam", master, slave)
        for chain in (1, 2):
            ops.fix(nodes[f"N{chain}"] + 1, 1, 0, 1)
        tag = model.n_nodes + 1
        self.ground = []
        for node, k, direction in ((nodes["N1"], model.springs[frame.springs["motor_1"]][2], 2),
                                   (nodes["N2"], model.springs[frame.springs["motor_2"]][2], 2),
                                   (nodes["C"], model.springs[frame.springs["motor_3"]][2], 1)):
            ops.node(tag, *model.nodes[node])
            ops.fix(tag, 1, 1, 1)
            ops.uniaxialMaterial("Elastic", tag, k)
            ops.element("zeroLength", tag, tag, node + 1, "-mat", tag, "-dir", direction)
            self.ground.append((tag, node))
            tag += 1
        self.P = nodes["P"] + 1
        linear_static_analysis(ops)

    def compliance(self, coords: np.ndarray) -> np.ndarray:
        """C (3, 3) at node coordinates ``coords`` (n_nodes, 2) of the frame's nodes."""
        ops = self.ops
        ops.reset()  # zero displacements first: a Linear transformation initialized on displaced
        #              nodes keeps those displacements as its initial state
        for k in self.moving:
            ops.setNodeCoord(k + 1, 1, float(coords[k, 0]))
            ops.setNodeCoord(k + 1, 2, float(coords[k, 1]))
        for tag, node in self.ground:
            ops.setNodeCoord(tag, 1, float(coords[node, 0]))
            ops.setNodeCoord(tag, 2, float(coords[node, 1]))
        ops.updateElementDomain()
        for master, slave in self.links:  # an MP constraint keeps the lever it was made with
            ops.remove("mp", slave)
            ops.rigidLink("beam", master, slave)
        ops.algorithm("Linear", "-factorOnce")  # a new algorithm: factor at its first step only
        ops.analysis("Static")
        C = np.empty((3, 3))
        for case in range(3):
            ops.pattern("Plain", case + 1, 1)
            ops.load(self.P, *np.eye(3)[case])
            ops.reset()
            if ops.analyze(1) != 0:
                raise RuntimeError("OpenSees analysis failed")
            C[:, case] = ops.nodeDisp(self.P)
            ops.remove("loadPattern", case + 1)
        return C
