"""Many space frames of one topology solved at once (the space counterpart of :mod:`fem.batch`).

A :class:`SpaceBatchPlan` is made once from a template :class:`fem.SpaceFrameModel`; then
:func:`solve_batch` takes node coordinates (n_models, n_nodes, 3) for every model and solves all
of them with vector operations across the models -- no Python loop over models.  The numbers
equal :func:`fem.space.solve` one model at a time to rounding.

How (the plane batch's algorithm, with the space kernels):

1. **Segments.**  Beams are grouped into chains through nodes that carry exactly two beams and
   nothing else (:func:`fem.batch_chains.find_chains`, shared with the plane).  A *straight*
   chain -- its nodes on the line between its ends at fixed fractions, every element with the
   chain's local axes, as :meth:`SpaceFrameModel.add_member` makes them -- is one super-element:
   its flexibility as a cantilever clamped at its first node has, in its own axes, the element's
   form (axial, torsion, two 2 x 2 bending blocks, :func:`fem.space.element.cantilever_stiffness`)
   with ten constants summed once at plan time from the section laws (:func:`segment_constants`):
   per model it needs only its end points, whatever the number of its elements.  The beams of a
   chain that is not straight are segments of one element each.
2. **Constraints.**  u = T u_M + g with every entry of T a polynomial in the rigid-link levers,
   reduced at plan time by :func:`fem.batch_kernel.reduce_constraints` (shared); joint axes and
   spring directions to the ground keep their template values, rigid-link offsets and the
   directions of springs between distinct nodes follow each model's coordinates.
3. **Assembly and solve.**  K_r = sum_e G_e^T k_e G_e as straight-line code generated once per
   topology with the structural zeros folded away (:func:`fem.batch_kernel.compile_kernel`,
   shared, with the space element maps of :mod:`fem.space.batch_kernel`), one generated LDL^T
   per model (:func:`fem.batch_kernel.compile_factor`: minimum degree, the loaded DOFs last) that
   solves and judges it: a mechanism where the balanced model (every stiffness of unit scale,
   the same null space) is singular too, named by its free DOFs, else ill-conditioned with its
   stiffness ratio (the plane batch's verdicts and messages).  Models that are not OK get NaN;
   stable ones with a stiffness ratio above :data:`REFINE_RATIO` are solved again in long double
   (:func:`fem.batch.refine_in_long_double`, shared with the plane).  The DOFs of the nodes a
   plan is asked to ``condense`` are eliminated last: the factorization's trailing block is
   their stiffness with every other DOF condensed out (``condensed``, the plane's ``condense``).
4. **Forces.**  With ``forces``, every load case's nodal reactions and segment end forces from
   the element maps; :func:`segment_end_forces` gives one case's segment forces from its
   displacements alone, component by component (a caller that needs one combination).

Interior nodes of straight chains get no displacement in the batch results.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..batch import ILL_CONDITIONED, MECHANISM, OK, RetainedNodeResults, _dependency_order, refine_in_long_double
from ..batch_chains import STRAIGHT_TOL, Chain, find_chains
from ..batch_kernel import (ElementSpec, Factor, Kernel, TopologyCache, compile_factor, compile_kernel, compile_solve,
                            dense, elimination_order, parametrize, reduce_constraints)
from ..checks import node_index, space_frame_model, whole
from ..errors import IllConditionedError, MechanismError, ModelError
from ..stability import (MODE_WEIGHT, PIVOT_TOL, ldl_soa, matvec_soa, pivot_ratios_of, pivot_ratios_soa,
                         zero_energy_modes)
from .dofs import DOF_NAMES, DOFS_PER_NODE
from .assembly import balanced_joint
from .element import MIN_VECXZ_SINE, cantilever_entries, cantilever_stiffness, global_equilibrium, local_axes
from .batch_kernel import MAPS, SEGMENT_PATTERN, axial_geo, segment_geo
from .sections import _POWER, unit_flexibility

REFINE_RATIO = 1.0e4
"""Models whose stiffness ratio exceeds this are solved again in long double (the plane batch's
:func:`fem.batch.refine_in_long_double`, whose plane threshold is 100).  A space frame of
slender members has pivot ratios of 1e2-1e3 from its axial-to-bending stiffness alone (the
benchmark tripod: 45 to 717, where the double and the long-double solve agree to 1.1e-12 --
measured ~50 eps x the ratio): at the plane's 100 four in five of its models would be solved
twice, 6x the time, for no digit; at 1e4 the double solve keeps ~1e-10."""
POWER = np.array(_POWER)
BALANCED = np.array([1.0, 12.0, 12.0, 6.0, 4.0, 12.0, 6.0, 4.0, 0.0, 0.0])
BALANCED_POWER = POWER - np.array([1, 3, 3, 3, 3, 3, 3, 3, 3, 3])
"""The balanced segment of length L: a prismatic beam with EA/L = 12 EI/L^3 = 12 GJ/L^3 = 1
(flex = BALANCED * L^BALANCED_POWER), as fem.space.assembly.balanced_stiffness_matrix's; its
null space is every segment's (the rigid-body motions), so the balanced model's is the model's."""


@dataclass(frozen=True)
class Segment:
    """A straight run of beams from ``nodes[0]`` to ``nodes[-1]`` (one beam or a whole chain)."""

    nodes: tuple[int, ...]
    beams: tuple[int, ...]
    vecxz: tuple[float, float, float]
    constants: NDArray          # (10,) flexibility constants: flex = constants * L^POWER


def segment_constants(unit: NDArray, t: NDArray, flip: NDArray) -> NDArray[np.float64]:
    """The ten flexibility constants of a straight chain clamped at t = 0 and loaded at t = 1.

    Element k covers [t_k, t_(k+1)] (dt its share of the length L, rest = 1 - t_(k+1) from its
    end towards the load to the chain's last node); ``unit`` (10, k) its flexibility integrals
    per :data:`fem.space.sections.FLEXIBILITY_ROWS` (flex = unit * l^POWER for length l).  A
    flipped element (it runs towards the chain's first node) is loaded at its node i: its
    moments mirror, b1 -> b0 - b1, b2 -> b0 - 2 b1 + b2 (l = 1).  The tip load at the chain's
    end reaches an element's end with the lever r = rest L along x, so (Engesser)

        z0 = sum bz0 dt,  z1 = sum bz1 dt^2 + r bz0 dt,  z2 = sum bz2 dt^3 + 2 r bz1 dt^2 + r^2 bz0 dt

    (r = rest) and the same for y; a0, t0, sy, sz add up as sum u dt.  The chain's flexibility
    is then the element's form with these constants times L^POWER.
    """
    u = np.array(unit, dtype=float, copy=True)
    dt = np.diff(t)
    rest = 1.0 - t[1:]
    for o in (2, 5):   # bz and by rows
        b0, b1, b2 = u[o], u[o + 1], u[o + 2]
        u[o + 1], u[o + 2] = np.where(flip, b0 - b1, b1), np.where(flip, b0 - 2 * b1 + b2, b2)
    c = np.empty(10)
    for k in (0, 1, 8, 9):
        c[k] = np.sum(u[k] * dt)
    for o in (2, 5):
        b0, b1, b2 = u[o] * dt, u[o + 1] * dt**2, u[o + 2] * dt**3
        c[o], c[o + 1], c[o + 2] = np.sum(b0), np.sum(b1 + rest * b0), np.sum(b2 + 2 * rest * b1 + rest**2 * b0)
    return c


def _segments(model, chains: list[Chain], unit: NDArray) -> tuple[list[Segment], set[int]]:
    """The segments of the chains, and the interior nodes that straight chains condense."""
    xyz = np.asarray(model.nodes, dtype=float).reshape(-1, 3)
    vec = np.asarray(model.beam_vecxz, dtype=float).reshape(-1, 3)
    out, interior = [], set()
    for ch in chains:
        x = xyz[list(ch.nodes)]
        span = x[-1] - x[0]
        L = float(np.linalg.norm(span))
        t = (x - x[0]) @ span / (L * L)
        off = np.linalg.norm(x - x[0] - t[:, None] * span, axis=1) / L
        flip = np.array(ch.flip)
        straight = bool(np.all(off <= STRAIGHT_TOL) and np.all(np.diff(t) > 0))
        if straight and len(ch.beams) > 1:   # every element with the chain's local y (and z) axis line
            ey = np.cross(vec[list(ch.beams)], span / L)
            ey /= np.linalg.norm(ey, axis=1)[:, None]
            straight = bool(np.all(np.abs(ey @ ey[0] - 1.0) <= STRAIGHT_TOL))
        if straight:
            beams = list(ch.beams)
            out.append(Segment(ch.nodes, ch.beams, tuple(vec[beams[0]]), segment_constants(unit[:, beams], t, flip)))
            interior.update(ch.nodes[1:-1])
            continue
        for b in ch.beams:
            i, j = int(model.beams[b][0]), int(model.beams[b][1])
            out.append(Segment((i, j), (b,), tuple(vec[b]),
                               segment_constants(unit[:, [b]], np.array([0.0, 1.0]), np.zeros(1, bool))))
    return out, interior


@dataclass(frozen=True)
class SpaceBatchPlan:
    """The topology of a template space model, prepared for :func:`solve_batch`.

    Attributes
    ----------
    template : SpaceFrameModel
    segments : list of Segment          the assembled beam super-elements
    retained : (n_r,) int ndarray       nodes kept in the reduced system
    node_position : (n_nodes,) ints     position of a node among the retained (-1: condensed)
    masters : (m,) int ndarray          retained-DOF indices of the independent DOFs
    rows, g_rows : lists                T and g as polynomials in the levers (fem.batch_kernel)
    levers : (k, 3) int ndarray         (master node, slave node, component) of each lever
    links : list of (i, j, K6, axial)   springs and bushings; ``axial``: a spring whose direction
                                        follows its two nodes
    reference_length : float            median beam length (the balanced links' scale)
    prescribed : bool                   whether a constraint prescribes a value (g != 0)
    kernel : Kernel                     the generated assembly of K_r (fem.batch_kernel.compile_kernel
                                        with the space maps of fem.space.batch_kernel)
    factor : Factor                     its generated LDL^T (fem.batch_kernel.compile_factor: structural
                                        zeros skipped, minimum degree, the loaded nodes' DOFs last, the
                                        ``condense`` nodes' at the very end: its trailing block is their
                                        static condensation)
    condense : tuple of int             nodes whose condensed stiffness :func:`solve_batch` returns
    coefficients : tuple of float       the constraint coefficients the shared generated kernel reads
                                        (:func:`fem.batch_kernel.parametrize`, ``geo["cf"]``)
    """

    template: object
    segments: list[Segment]
    retained: NDArray[np.int_]
    node_position: NDArray[np.int_]
    masters: NDArray[np.int_]
    rows: list
    g_rows: list
    levers: NDArray[np.int_]
    links: list
    reference_length: float = 1.0
    prescribed: bool = False
    kernel: Kernel = None
    factor: Factor = None
    solvers: dict = field(default_factory=dict, repr=False, compare=False)
    condense: tuple = ()
    coefficients: tuple = ()

    @property
    def n_retained_dof(self) -> int:
        return DOFS_PER_NODE * len(self.retained)


def plan_batch(model, loaded_nodes=(), condense=()) -> SpaceBatchPlan:
    """Prepare a template space model for batched solves; ``loaded_nodes`` stay retained.
    ``condense``: nodes (loaded or not, every DOF independent) whose stiffness with every other
    DOF condensed out the solve returns as ``condensed`` -- the factorization's trailing block,
    at no cost beyond copying it (the plane batch's ``condense``)."""
    space_frame_model(model, "plan_batch: model")
    unsupported = [what for what, present in (("end releases", model.releases), ("member loads", model.member_loads),
                                              ("gravity", model.gravity)) if present]
    if unsupported:
        raise ModelError(f"plan_batch: the batched solver takes nodal loads on models without {' or '.join(unsupported)}; "
                         "solve such a model with SpaceFrameModel.solve")
    if not model.beams:
        raise ModelError("plan_batch: the model has no beams")
    keep = {node_index(n, model.n_nodes, "plan_batch: loaded node") for n in loaded_nodes}
    condense = tuple(dict.fromkeys(node_index(n, model.n_nodes, "plan_batch: condense: node") for n in condense))
    keep.update(condense)
    loaded = set(keep) - set(condense)
    for c in model.constraints:
        keep.update(c.nodes)
    for i, j, _ in model.links:
        keep.update((i, j) if j >= 0 else (i,))
    table = np.array([b[2:5] for b in model.beams], dtype=float)
    unit = np.empty((10, len(table)))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(table[:, 0].astype(int) == k)
        if rows.size:
            unit[:, rows] = unit_flexibility(section, table[rows, 1], table[rows, 2])
    segments, interior = _segments(model, find_chains(model, keep), unit)
    retained = np.array([n for n in range(model.n_nodes) if n not in interior], dtype=int)
    position = np.full(model.n_nodes, -1)
    position[retained] = np.arange(len(retained))
    slaves, terms, levers, g = _constraint_terms(model, position)
    n_dof = DOFS_PER_NODE * len(retained)
    free = np.ones(n_dof, dtype=bool)
    free[slaves] = False
    masters = np.flatnonzero(free)
    order = _dependency_order(slaves, terms)
    lever_of = {(int(eq), int(col)): k for k, (eq, col) in enumerate(levers[1])}
    rows, g_rows = reduce_constraints(n_dof, masters, slaves, terms, order, lever_of, g)
    size = model._size()
    links = [(i, j, np.asarray(K6), kind[0] == "spring" and j >= 0 and model._gap(i, j) > 1e-12 * size)
             for (i, j, K6), kind in zip(model.links, model.link_kinds)]
    lengths = sorted(model._gap(int(b[0]), int(b[1])) for b in model.beams)
    reference = lengths[len(lengths) // 2]
    specs = [ElementSpec("segment", c, tuple(int(d) for d in _dofs(position, seg.nodes[0], seg.nodes[-1])),
                         geo=segment_geo(c), pattern=SEGMENT_PATTERN) for c, seg in enumerate(segments)]
    for s, (i, j, K6, axial) in enumerate(links):
        dofs = tuple(int(d) for d in (_dofs(position, i, j) if j >= 0 else _dofs(position, i)))
        if axial:
            specs.append(ElementSpec("axial3", s, dofs, geo=axial_geo(s)))
        else:
            live = (K6 != 0) | (balanced_joint(K6, reference) != 0)
            specs.append(ElementSpec("link6", s, dofs, pattern=tuple((r, q) for r in range(6) for q in range(r, 6)
                                                                     if live[r, q])))
    where = {int(d): k for k, d in enumerate(masters)}
    last = tuple(where[int(d)] for n in sorted(loaded) for d in _dofs(position, n) if int(d) in where)
    tail = [int(d) for n in condense for d in _dofs(position, n)]
    if any(d not in where for d in tail):
        bad = [model.node_label(n) for n in condense if any(int(d) not in where for d in _dofs(position, n))]
        raise ModelError(f"plan_batch: condense: {', '.join(bad)} must have all six DOFs independent (not slaves of "
                         "a constraint)")
    last += tuple(where[d] for d in tail)
    shape, coefficients = parametrize(rows)
    kernel, factor, solvers = compiled_topology(shape, specs, len(masters), len(levers[0]), last, len(tail))
    return SpaceBatchPlan(model, segments, retained, position, masters, rows, g_rows,
                          np.array(levers[0], dtype=int).reshape(-1, 3), links, reference, bool(np.any(g)), kernel,
                          factor, solvers, condense=condense, coefficients=coefficients)


COMPILED_TOPOLOGIES = 32
"""How many topologies' generated code a process keeps (:func:`compiled_topology`)."""
_COMPILED = TopologyCache(COMPILED_TOPOLOGIES)


def compiled_topology(shape: list, specs: list, n_master: int, n_levers: int, last: tuple, n_tail: int):
    """The generated assembly, factorization and (compiled on demand) substitutions of a space
    topology, made once per process and shared by every plan of that topology: the key is all the
    generated code reads -- the constraints' structure (``shape``, their values parametrized,
    :func:`fem.batch_kernel.parametrize`), the element specs, the counts, the DOFs eliminated last
    -- so a design study whose designs move the joints and change the sections compiles it once.
    The :data:`COMPILED_TOPOLOGIES` most recent are kept (as fem.batch.compiled_kernels)."""
    def make():
        kernel = compile_kernel(shape, specs, n_master, n_levers, (), maps=MAPS)
        order = elimination_order(set(kernel.pattern), n_master, last)
        return kernel, compile_factor(set(kernel.pattern), order, n_master - n_tail if n_tail else None), {}

    return _COMPILED.get(repr((shape, specs, n_master, n_levers, last, n_tail)), make)


def _constraint_terms(model, position: NDArray):
    """Constraint equations over retained DOFs: slaves, terms (column, coefficient or None for a
    lever), the levers ((master, slave, component) and (equation, column)) and g.  A rigid
    link's equations are written out whole here (the template's omit the zero offsets, which a
    batch may move)."""
    def rdof(dof: int) -> int:
        node, k = divmod(dof, DOFS_PER_NODE)
        return DOFS_PER_NODE * int(position[node]) + k

    slaves, terms, lever_nodes, lever_at, g = [], [], [], [], []
    for c in model.constraints:
        if c.kind == "rigid_link":
            m, s = c.nodes
            for k in range(6):
                index = len(slaves)
                slaves.append(rdof(DOFS_PER_NODE * s + k))
                g.append(0.0)
                terms.append([(rdof(DOFS_PER_NODE * m + k), 1.0)])
                if k < 3:   # u_s = u_m + theta_m x r: component k gets +theta_a r_b - theta_b r_a
                    for a in (3 + (k + 1) % 3, 3 + (k + 2) % 3):
                        comp = 3 - k - (a - 3)
                        sign = 1.0 if a - 3 == (k + 1) % 3 else -1.0
                        col = rdof(DOFS_PER_NODE * m + a)
                        lever_nodes.append((m, s, comp) if sign > 0 else (s, m, comp))
                        lever_at.append((index, col))
                        terms[index].append((col, None))
            continue
        for e in c.equations:
            slaves.append(rdof(e.slave))
            g.append(e.g)
            terms.append([(rdof(dof), coeff) for dof, coeff in e.masters])
    if len(set(slaves)) != len(slaves):
        raise ModelError("plan_batch: a DOF is constrained twice")
    return np.array(slaves, dtype=int), terms, (lever_nodes, lever_at), np.array(g, dtype=float)


# ------------------------------------------------------------------------------ per model
def _poly(poly: dict, lev: list[NDArray], n: int, dtype=np.float64) -> NDArray:
    out = np.zeros(n, dtype=dtype)
    for mono, c in poly.items():
        term = np.full(n, c, dtype=dtype)
        for lever in mono:
            term = term * lev[lever]
        out = out + term
    return out


def _reduction(plan: SpaceBatchPlan, X: NDArray) -> tuple[NDArray, NDArray]:
    """T (n, N, m) and g (n, N) of every model from its retained coordinates X (n, n_r, 3)."""
    n, pos = X.shape[0], plan.node_position
    lev = [X[:, pos[s], c] - X[:, pos[m], c] for m, s, c in plan.levers]
    T = np.zeros((n, plan.n_retained_dof, len(plan.masters)), dtype=X.dtype)
    g = np.zeros((n, plan.n_retained_dof), dtype=X.dtype)
    for dof, row in enumerate(plan.rows):
        for col, poly in row.items():
            T[:, dof, col] = _poly(poly, lev, n, X.dtype)
    for dof, poly in enumerate(plan.g_rows):
        if poly:
            g[:, dof] = _poly(poly, lev, n, X.dtype)
    return T, g


def _element_maps(plan: SpaceBatchPlan, X: NDArray, balanced: bool):
    """[(dofs (12,) or (6,), B (n, 12 or 6, 6), k (n, 6, 6))] of the segments, then the links, of
    every model: the element's stiffness is K = B k B^T (global axes).  A segment's k is its 6 x 6
    cantilever stiffness in its own axes (:func:`fem.space.element.cantilever_stiffness`) and B =
    R^T D (D the equilibrium of :func:`fem.space.element.equilibrium`, R its rotation); a link's
    k is its K6 on u_j - u_i (B = [-I; I]) or on u_i (B = I)."""
    pos, n = plan.node_position, X.shape[0]
    out = []
    for seg in plan.segments:
        xi, xj = X[:, pos[seg.nodes[0]]], X[:, pos[seg.nodes[-1]]]
        L, axes = local_axes(xi, xj, np.broadcast_to(seg.vecxz, (n, 3)))
        flex = (BALANCED[:, None] * L ** BALANCED_POWER[:, None] if balanced
                else seg.constants[:, None] * L ** POWER[:, None])
        B = global_equilibrium(L, axes)                                      # (n, 12, 6) = R^T D
        out.append((_dofs(pos, seg.nodes[0], seg.nodes[-1]), B, cantilever_stiffness(flex)))
    for i, j, K6, axial in plan.links:
        if axial:
            d = X[:, pos[j]] - X[:, pos[i]]
            d = d / np.linalg.norm(d, axis=1)[:, None]
            k = 1.0 if balanced else float(np.trace(K6[:3, :3]))
            K6 = np.zeros((n, 6, 6))
            K6[:, :3, :3] = k * d[:, :, None] * d[:, None, :]
        elif balanced:
            K6 = balanced_joint(K6, plan.reference_length)
        K6 = np.broadcast_to(K6, (n, 6, 6))
        B = np.vstack([-np.eye(6), np.eye(6)]) if j >= 0 else np.eye(6)
        out.append((_dofs(pos, i, j) if j >= 0 else _dofs(pos, i), np.broadcast_to(B, (n,) + B.shape), K6))
    return out


def _dofs(pos: NDArray, *nodes) -> NDArray[np.int_]:
    return np.concatenate([DOFS_PER_NODE * pos[nd] + np.arange(DOFS_PER_NODE) for nd in nodes])


def _kernel_inputs(plan: SpaceBatchPlan, X: NDArray, balanced: bool):
    """Levers, geometry and stiffnesses of every model for the plan's generated kernel, all
    segments at once ((n_seg, n) arrays, one contiguous row per segment)."""
    pos, n = plan.node_position, X.shape[0]
    lev = [X[:, pos[s], c] - X[:, pos[m], c] for m, s, c in plan.levers]
    geo, stiff = {"cf": plan.coefficients}, {}
    if plan.segments:
        L, axes = segment_axes(plan, X)
        if balanced:
            flex = BALANCED[:, None, None] * _powers(L, BALANCED_POWER)
        else:
            flex = np.array([seg.constants for seg in plan.segments]).T[:, :, None] * _powers(L, POWER)
        k = cantilever_entries(flex)
        for c in range(len(plan.segments)):
            geo[f"L_{c}"] = L[c]
            for a in range(3):
                for b in range(3):
                    geo[f"r{c}_{a}{b}"] = axes[a][b][c]
            for r, q in SEGMENT_PATTERN:
                stiff[f"k{c}_{r}{q}"] = k[(r, q)][c]
    for s, (i, j, K6, axial) in enumerate(plan.links):
        if axial:
            d = X[:, pos[j]] - X[:, pos[i]]
            d = d / np.linalg.norm(d, axis=1)[:, None]
            for b in range(3):
                geo[f"d{s}_{b}"] = d[:, b]
            stiff[f"s{s}"] = np.full(n, 1.0 if balanced else float(np.trace(K6[:3, :3])))
            continue
        K = balanced_joint(K6, plan.reference_length) if balanced else K6
        for r in range(6):
            for q in range(r, 6):
                stiff[f"l{s}_{r}{q}"] = np.full(n, float(K[r, q]))
    return lev, geo, stiff


def _powers(L: NDArray, power: NDArray) -> NDArray:
    """(len(power), *L.shape): L ** power[k] per row, each distinct power computed once."""
    out = np.empty((len(power),) + L.shape, dtype=L.dtype)
    for p in np.unique(power):
        out[power == p] = L ** p
    return out


def segment_axes(plan: SpaceBatchPlan, X: NDArray) -> tuple[NDArray, list]:
    """Lengths (n_seg, n) and local axes (rows x, y, z; each a list of 3 (n_seg, n) components)
    of every segment in every model, as :func:`fem.space.element.local_axes` (its vecxz the
    template's), component by component; a zero length or a vecxz along a segment is an error
    naming the first such segment and model."""
    pos = plan.node_position
    first = pos[[seg.nodes[0] for seg in plan.segments]]
    last = pos[[seg.nodes[-1] for seg in plan.segments]]
    d = np.ascontiguousarray((X[:, last] - X[:, first]).transpose(2, 1, 0))      # (3, n_seg, n)
    L = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    V = np.array([seg.vecxz for seg in plan.segments], dtype=float)
    v = [V[:, b, None] for b in range(3)]
    with np.errstate(divide="ignore", invalid="ignore"):
        ex = [d[b] / L for b in range(3)]
        ey = [v[1] * ex[2] - v[2] * ex[1], v[2] * ex[0] - v[0] * ex[2], v[0] * ex[1] - v[1] * ex[0]]
        norm = np.sqrt(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2])
    bad = ~(norm > MIN_VECXZ_SINE * np.linalg.norm(V, axis=1)[:, None])
    if np.any(bad):
        c = int(np.flatnonzero(bad.any(axis=1))[0])
        k = int(np.flatnonzero(bad[c])[0])
        seg, model = plan.segments[c], plan.template
        what = "has zero length" if not L[c, k] > 0 else f"lies along its vecxz {tuple(float(x) for x in seg.vecxz)}"
        raise ModelError(f"model #{k} of the batch: the segment from {model.node_label(seg.nodes[0])} to "
                         f"{model.node_label(seg.nodes[-1])} {what}")
    ey = [e / norm for e in ey]
    ez = [ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]]
    return L, [ex, ey, ez]


def _reduced_fast(plan: SpaceBatchPlan, X: NDArray, balanced: bool = False):
    """K_r (m, m, n) and T ({(dof, column): value}) from the generated kernel."""
    Kr, T, _ = plan.kernel.function(*_kernel_inputs(plan, X, balanced), X.shape[0], X.dtype)
    return dense(Kr, len(plan.masters), X.shape[0], X.dtype), T


def _apply(elements, U: NDArray, N: int, end_forces: list | None = None) -> NDArray:
    """K U (n, c, N) from the element maps, U (n, c, N) (or (n, 1, N)); ``end_forces``: the
    elements' B k B^T u, if already computed."""
    out = np.zeros(U.shape[:2] + (N,), dtype=U.dtype)
    for e, (dofs, B, k) in enumerate(elements):
        out[:, :, dofs] += _end_forces(B, k, U[:, :, dofs]) if end_forces is None else end_forces[e]
    return out


def _end_forces(B: NDArray, k: NDArray, u: NDArray) -> NDArray:
    """B k B^T u per load case: u (n, c, 12) -> (n, c, 12)."""
    return ((u @ B) @ k.transpose(0, 2, 1)) @ B.transpose(0, 2, 1)


@dataclass(frozen=True)
class SpaceBatchSolution(RetainedNodeResults):
    """Results of :func:`solve_batch` for n models and c load cases.

    Attributes
    ----------
    plan : SpaceBatchPlan
    u : (n, c, n_r, 6) ndarray          displacements of the retained nodes (plan.retained order)
    nodal_reactions : (n, c, n_r, 6)    (None with forces=False) K u - f at the retained nodes: the forces all constraints
                                        exert on each node (N, N m)
    segment_end_forces : (n, c, n_seg, 12)
                                        forces of the end nodes on each segment, global axes
    status : (n,) int ndarray           OK, MECHANISM or ILL_CONDITIONED; NaN results where not OK
    messages : dict of int to str       why each model that is not OK failed
    stiffness_ratio : (n,) ndarray      1 / (smallest pivot over its own diagonal) per model
    condensed : (n, 6 k, 6 k) or None   the stiffness at the plan's ``condense`` nodes (their DOFs in
                                        node order, ux .. rz each) with every other DOF condensed out;
                                        NaN where not OK
    """

    plan: SpaceBatchPlan
    u: NDArray[np.float64]
    nodal_reactions: NDArray[np.float64]
    segment_end_forces: NDArray[np.float64]
    status: NDArray[np.int_]
    messages: dict
    stiffness_ratio: NDArray[np.float64]
    condensed: NDArray[np.float64] | None = None



CHUNK_ENTRIES = 1 << 23
"""Default chunk: about this many stored entries (the kernel's K_r pattern and the factor's
multipliers, one value per model each: 64 MB in double) at once."""


def default_chunk(plan: SpaceBatchPlan) -> int:
    """Models per chunk when none is given.  The generated kernel, factor and solve are a few
    thousand numpy statements, each with ~1 us of fixed cost per chunk: the chunk is as large as
    the memory budget :data:`CHUNK_ENTRIES` allows (up to 8192), not cache-sized -- the benchmark
    tripod (794 stored entries): 8192 models a chunk, 8.5 us/model against 10.8 at 2493."""
    entries = len(plan.kernel.pattern) + len(plan.factor.lower)
    return int(np.clip(CHUNK_ENTRIES // max(entries, 1), 64, 8192))


def solve_batch(plan: SpaceBatchPlan, coords: NDArray, loads: NDArray, on_failure: str = "raise",
                chunk: int | None = None, forces: bool = True) -> SpaceBatchSolution:
    """Solve every model of a batch for every load case.

    Parameters
    ----------
    plan : SpaceBatchPlan
    coords : (n, n_nodes, 3) or (n, n_retained, 3) ndarray
        Node coordinates of each model, m: of every node (the interior nodes of straight chains
        are not read: a chain stays straight) or of the retained nodes (``plan.retained`` order).
    loads : (c, n_nodes, 6) or (c, n_retained, 6) ndarray
        Nodal loads (fx, fy, fz, mx, my, mz) per load case, the same for all models; only
        retained nodes may be loaded.
    on_failure : {"raise", "mask"}
        A mechanism or ill-conditioned model: raise for the first one, or give it NaN results
        and record its verdict in ``status`` and ``messages``.
    chunk : int, optional
        Models solved together (bounds the memory); default :func:`default_chunk`.
    forces : bool
        Also compute the nodal reactions and the segment end forces (else they are None).

    Raises
    ------
    MechanismError, IllConditionedError
        With ``on_failure="raise"``, for the first such model, naming it and its free DOFs.
    """
    if on_failure not in ("raise", "mask"):
        raise ModelError(f"on_failure must be 'raise' or 'mask', got {on_failure!r}")
    if not isinstance(plan, SpaceBatchPlan):
        raise ModelError(f"plan must come from fem.space.batch.plan_batch, got {type(plan).__name__}")
    even = chunk is None
    chunk = default_chunk(plan) if chunk is None else whole(chunk, "chunk", minimum=1)
    n_nodes, n_kept = plan.template.n_nodes, len(plan.retained)
    coords = _array(coords, "coords")
    if coords.ndim != 3 or coords.shape[0] == 0 or coords.shape[2] != 3 or coords.shape[1] not in (n_nodes, n_kept):
        raise ModelError(f"coords must have shape (n_models >= 1, {n_nodes}, 3) or (n_models >= 1, {n_kept}, 3), "
                         f"got {coords.shape}")
    if not np.all(np.isfinite(coords)):
        raise ModelError("coords must be finite")
    loads = _array(loads, "loads")
    if loads.ndim != 3 or loads.shape[0] == 0 or loads.shape[1] not in (n_nodes, n_kept) or loads.shape[2] != 6:
        raise ModelError(f"loads must have shape (n_cases, {n_nodes}, 6), got {loads.shape}")
    if not np.all(np.isfinite(loads)):
        raise ModelError("loads must be finite")
    if loads.shape[1] == n_nodes and n_nodes != n_kept:
        if np.any(loads[:, plan.node_position < 0]):
            raise ModelError("loads on nodes inside a chain: name them in plan_batch(loaded_nodes=...)")
        loads = loads[:, plan.retained]
    X = coords[:, plan.retained] if coords.shape[1] == n_nodes and n_nodes != n_kept else coords
    F = loads.reshape(loads.shape[0], -1)                               # (c, N)
    if even:   # the default: equal chunks (10000 models as 2 x 5000, not 8192 + 1808)
        chunk = -(-X.shape[0] // -(-X.shape[0] // chunk))
    parts = [_solve_chunk(plan, X[k:k + chunk], F, forces) for k in range(0, X.shape[0], chunk)]
    status = np.concatenate([p[3] for p in parts])
    messages = {k + i: text for k, p in zip(range(0, X.shape[0], chunk), parts) for i, text in p[4].items()}
    if on_failure == "raise" and np.any(status != OK):
        i = int(np.flatnonzero(status != OK)[0])
        text = f"model #{i} of the batch is {messages[i]}"
        if status[i] == MECHANISM:
            raise MechanismError(text, [], np.inf)
        raise IllConditionedError(text, np.inf)
    u = _joined([p[0] for p in parts])
    r, q, cond = ((np.concatenate([p[k] for p in parts]) if len(parts) > 1 else parts[0][k])
                  if parts[0][k] is not None else None for k in (1, 2, 6))
    return SpaceBatchSolution(plan, u, r, q, status, messages, np.concatenate([p[5] for p in parts]), cond)


def _joined(parts: list[NDArray]) -> NDArray:
    """The chunks' displacements (n_k, c, n_r, 6), each a view of a (n_r, 6, c, n_k) array
    (:func:`_expand`'s layout), joined along the models in that layout: no transposing copy."""
    if len(parts) == 1:
        return parts[0]
    return np.concatenate([p.transpose(2, 3, 1, 0) for p in parts], axis=3).transpose(3, 2, 0, 1)


def _solve_chunk(plan: SpaceBatchPlan, X: NDArray, F: NDArray, forces: bool, extended: bool = False):
    """A chunk of models solved with the generated code: kernel, factorization (fem.batch_kernel's,
    shared with the plane) and substitutions that skip the unloaded rows; prescribed values g
    enter as f_r = T^T (f - K g) and u = T u_M + g.  Models with a stiffness ratio above
    :data:`REFINE_RATIO` are solved again in long double (``extended``: no verdict,
    which the double pass made, and one step of iterative refinement), as in the plane batch
    (:func:`fem.batch.refine_in_long_double`)."""
    n, c, n_r, N, m = X.shape[0], F.shape[0], len(plan.retained), plan.n_retained_dof, len(plan.masters)
    dtype = X.dtype
    Kr, Tk, _ = plan.kernel.function(*_kernel_inputs(plan, X, False), n, dtype)
    factor = plan.factor
    order = np.array(factor.order, dtype=int)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        Lf, D, schur = factor.function(Kr, PIVOT_TOL)
    ratio = np.empty((m, n))
    ratio[order] = pivot_ratios_of(np.stack([Kr[(q, q)] for q in order]), D)      # master positions
    status, messages = (np.zeros(n, dtype=int), {}) if extended else _verdicts(plan, X, ratio)
    bad = status != OK
    fr = np.zeros((m, c, n), dtype=dtype)
    touched, live = set(), set(np.flatnonzero(np.any(F, axis=0)).tolist())
    for (dof, col), t in Tk.items():
        if dof in live:
            fr[col] += F[:, dof, None] * t
            touched.add(col)
    if plan.prescribed:
        T, g = _reduction(plan, X)
        fr -= (_apply(_element_maps(plan, X, False), g[:, None], N) @ T).transpose(2, 1, 0)
        touched = set(range(m))
    loaded = tuple(int(q) in touched for q in order)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x = _solver(plan, loaded)(Lf, D, [fr[q] if on else None for q, on in zip(order, loaded)])
    uM = np.empty((m, c, n), dtype=dtype)
    for q, v in zip(order, x):
        uM[q] = v
    if extended:   # the few models near a singularity: one step of iterative refinement
        r = fr - matvec_soa(dense(Kr, m, n, dtype), uM)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            dx = _solver(plan, (True,) * m)(Lf, D, [r[q] for q in order])
        for q, v in zip(order, dx):
            uM[q] += v
    uM[..., bad] = 0.0
    U = _expand(Tk, uM, N)
    if plan.prescribed:
        U += g.T[:, None, :]
    U = U.transpose(2, 1, 0)                                            # (n, c, N), a view
    U[bad] = np.nan
    ratios = stiffness_ratio(ratio)
    results = [U.reshape(n, c, n_r, 6), None, None]
    if forces:
        elements = _element_maps(plan, X, False)
        q = [_end_forces(B, k, U[:, :, dofs]) for dofs, B, k in elements]
        results[1] = (_apply(elements, U, N, q) - F[None]).reshape(n, c, n_r, 6)
        results[2] = np.stack(q[:len(plan.segments)], axis=2)
    cond = None
    if schur is not None:   # the trailing block of the factorization: the condense nodes' stiffness
        cond = np.moveaxis(schur, 2, 0).copy()
        cond[bad] = np.nan
    if not extended:
        present = lambda out: [a for a in (*out[:3], out[6]) if a is not None]  # noqa: E731
        refine_in_long_double(status, ratios, present((*results, None, None, None, cond)), lambda rows: present(
            _solve_chunk(plan, X[rows].astype(np.longdouble), F.astype(np.longdouble), forces, extended=True)),
            REFINE_RATIO)
    return (*results, status, messages, ratios, cond)


def _expand(Tk: dict, uM: NDArray, N: int) -> NDArray:
    """U = T u_M, (N, c, n), from the kernel's entries of T ({(dof, column): value}: 1.0, a
    constant or one value per model) and u_M (m, c, n), row by row: a DOF's first term written
    in place, the others added (the sums of ``U[dof] += t * u_M[col]`` from zero, exactly).  The
    caller transposes the result to (n, c, N) as a view: a transposing copy of every
    displacement costs as much as the expansion itself."""
    U = np.zeros((N,) + uM.shape[1:], dtype=uM.dtype)
    seen, term = set(), np.empty(uM.shape[1:], dtype=uM.dtype)
    for (dof, col), t in Tk.items():
        if dof not in seen:
            seen.add(dof)
            np.multiply(uM[col], t, out=U[dof])
        else:
            np.multiply(uM[col], t, out=term)
            U[dof] += term
    return U


def _solver(plan: SpaceBatchPlan, loaded: tuple[bool, ...]):
    """The generated substitutions for the loaded pattern ``loaded`` (compiled once per plan)."""
    if loaded not in plan.solvers:
        plan.solvers[loaded] = compile_solve(plan.factor, loaded)
    return plan.solvers[loaded]


def stiffness_ratio(ratio: NDArray) -> NDArray[np.float64]:
    """1 / the smallest pivot ratio per model, (m, n) -> (n,)."""
    with np.errstate(divide="ignore"):
        return 1.0 / ratio.min(axis=0)


def _verdicts(plan: SpaceBatchPlan, X: NDArray, ratio: NDArray):
    """Status and message of every model whose smallest pivot ratio is below PIVOT_TOL: a
    mechanism where the balanced model is singular too (named by its free DOFs), else
    ill-conditioned (by its stiffness ratio) -- the verdicts of :mod:`fem.batch`."""
    status = np.zeros(X.shape[0], dtype=int)
    messages: dict[int, str] = {}
    bad = np.flatnonzero(~(ratio.min(axis=0) >= PIVOT_TOL))
    if bad.size == 0:
        return status, messages
    Kb, _ = _reduced_fast(plan, X[bad], balanced=True)
    _, Db, _ = ldl_soa(Kb)
    ratio_b = pivot_ratios_soa(Kb, Db)
    model = plan.template

    def where(dof: int) -> str:
        return f"{model.node_label(int(plan.retained[dof // DOFS_PER_NODE]))} {DOF_NAMES[dof % DOFS_PER_NODE]}"

    for k, i in enumerate(bad):
        if ratio_b[:, k].min() < PIVOT_TOL:
            status[i] = MECHANISM
            weight = zero_energy_modes(Kb[:, :, k], ratio_b[:, k])
            free = [where(int(d)) for d in plan.masters[np.flatnonzero(weight > MODE_WEIGHT)]]
            more = f" and {len(free) - 12} more" if len(free) > 12 else ""
            messages[int(i)] = (f"a mechanism ({int(np.sum(ratio_b[:, k] < PIVOT_TOL))} zero-energy mode(s)); "
                                f"free: {', '.join(free[:12])}{more}")
        else:
            status[i] = ILL_CONDITIONED
            worst = int(np.argmin(ratio[:, i]))
            value = f"{1.0 / ratio[worst, i]:.3g}" if ratio[worst, i] > 0 else "beyond 1e16"
            messages[int(i)] = (f"ill-conditioned: stiffness ratio {value} at {where(int(plan.masters[worst]))}: stable "
                                "(no mechanism), but its stiffnesses span more than double precision resolves")
    return status, messages


def _array(values, what: str) -> NDArray[np.float64]:
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be an array of numbers") from None


def segment_end_forces(plan: SpaceBatchPlan, X: NDArray, U: NDArray) -> NDArray[np.float64]:
    """(n, n_seg, 12) forces and moments of the end nodes on every segment (global axes, the
    first node then the last, as :attr:`SpaceBatchSolution.segment_end_forces`) for one load
    case's displacements ``U`` (n, n_r, 6) of the retained nodes at coordinates ``X`` (n, n_r, 3).

    All segments at once, component by component: the tip's deformation relative to the clamped
    first node, delta = R (u_j - u_i - theta_i x (x_j - x_i), theta_j - theta_i), the tip forces
    q_j = k delta (the cantilever's six stiffness entries of :data:`SEGMENT_PATTERN`) back in
    global axes, and by equilibrium f_i = -f_j, m_i = -m_j - (x_j - x_i) x f_j -- the numbers of
    :func:`solve_batch`'s B k B^T u to rounding, without its (n, 12, 6) maps: for a caller that
    needs the forces of one combination of load cases, not of every case.
    """
    pos = plan.node_position
    first = pos[[seg.nodes[0] for seg in plan.segments]]
    last = pos[[seg.nodes[-1] for seg in plan.segments]]
    L, (ex, ey, ez) = segment_axes(plan, X)
    flex = np.array([seg.constants for seg in plan.segments]).T[:, :, None] * _powers(L, POWER)
    k = cantilever_entries(flex)
    Ut = np.ascontiguousarray(U.transpose(1, 2, 0))                             # (n_r, 6, n)
    ui, uj = Ut[first].transpose(1, 0, 2), Ut[last].transpose(1, 0, 2)           # (6, n_seg, n)
    d = np.ascontiguousarray((X[:, last] - X[:, first]).transpose(2, 1, 0))
    t = uj[:3] - ui[:3] - _cross(ui[3:], d)
    r = uj[3:] - ui[3:]
    dot = lambda e, v: e[0] * v[0] + e[1] * v[1] + e[2] * v[2]  # noqa: E731
    delta = [dot(ex, t), dot(ey, t), dot(ez, t), dot(ex, r), dot(ey, r), dot(ez, r)]
    q = [k[(0, 0)] * delta[0], k[(1, 1)] * delta[1] + k[(1, 5)] * delta[5],
         k[(2, 2)] * delta[2] + k[(2, 4)] * delta[4], k[(3, 3)] * delta[3],
         k[(2, 4)] * delta[2] + k[(4, 4)] * delta[4], k[(1, 5)] * delta[1] + k[(5, 5)] * delta[5]]
    f = [ex[b] * q[0] + ey[b] * q[1] + ez[b] * q[2] for b in range(3)]
    m = [ex[b] * q[3] + ey[b] * q[4] + ez[b] * q[5] for b in range(3)]
    dxf = _cross(d, f)
    out = np.empty((12, len(plan.segments), X.shape[0]), dtype=np.result_type(X, U))
    for b in range(3):
        out[b], out[3 + b], out[6 + b], out[9 + b] = -f[b], -m[b] - dxf[b], f[b], m[b]
    return out.transpose(2, 1, 0)


def _cross(a, b) -> list:
    """a x b of two 3-vectors given component by component."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
