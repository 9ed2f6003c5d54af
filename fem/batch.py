"""Many models of one topology solved at once: the same frame at thousands of poses.

A :class:`BatchPlan` is made once from a template :class:`fem.FrameModel`; then
:func:`solve_batch` takes node coordinates for every model and solves all of them with vector
operations across the models -- no Python loop over models.  The numbers equal the
single-model path (:func:`fem.solve`) to rounding.

How:

1. **Chains.**  Beams are grouped into chains: paths through nodes that carry exactly two beams
   and nothing else (no constraint, spring or load).  A chain is one super-element between its
   end nodes, its stiffness the inverse of its flexibility as a cantilever (force method: exact,
   it equals eliminating the interior nodes).  A *straight* chain -- its interior nodes on the
   line between its ends, at fixed fractions, as :meth:`FrameModel.add_member` makes them -- has
   the flexibility ``[[L a, 0, 0], [0, L^3 b3, L^2 b2], [0, L^2 b2, L b1]]`` in its own axes, the
   constants from the section laws summed once at plan time: per model it needs only its end
   points, whatever the number of its elements.  Other chains are summed element by element.
2. **Constraints.**  u = T u_M + g, every entry of T a polynomial in the rigid-link levers,
   resolved symbolically at plan time (:mod:`fem.batch_kernel`).
3. **Assembly.**  K_r = sum_e G_e^T k_e G_e over the chains and springs, as straight-line code
   generated at plan time with the structural zeros folded away, acting on (m, m, n) arrays.
4. **Solve.**  One LDL^T factorization per model (:func:`fem.stability.ldl_soa`) is the solve,
   the verdict (mechanism, ill-conditioned or fine, :mod:`fem.stability`) and, with the
   condensed DOFs ordered last, the static condensation; models with a stiffness ratio above
   ``REFINE_RATIO`` are assembled and solved again in long double.

Condensed interior nodes get no displacement in the batch results; the end forces, energies and
strains of every chain are exact.  Coordinates may be given for every node of the template, or
for its retained nodes only (``plan.retained``) when all chains are straight: then nothing per
interior element is computed per model.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .batch_chains import STRAIGHT_TOL  # noqa: F401  (a name of fem.batch since its first version)
from .batch_chains import (Chain, find_chains, general_stiffness, on_line, straight_stiffness, straighten,
                           unit_flexibilities)
from .batch_kernel import (ElementSpec, Factor, Kernel, TopologyCache, compile_factor, compile_kernel, compile_solve,
                           dense, elimination_order, parametrize, reduce_constraints)
from .checks import frame_model, node_index, whole
from .dofs import DOF_NAMES, DOFS_PER_NODE
from .errors import IllConditionedError, MechanismError, ModelError
from .model import MIN_RELATIVE_LENGTH
from .stability import (EXTENDED, MODE_WEIGHT, PIVOT_TOL, ldl_soa, matvec_soa, pivot_ratios_of, pivot_ratios_soa,
                        zero_energy_modes)

OK, MECHANISM, ILL_CONDITIONED = 0, 1, 2
"""Verdicts of a model in a batch (:attr:`BatchSolution.status`)."""
REFINE_RATIO = 100.0
"""Models whose stiffness ratio exceeds this are solved again in long double (fem.stability.EXTENDED)."""


@dataclass(frozen=True)
class BatchPlan:
    """The topology of a template model, prepared for :func:`solve_batch`.

    Attributes
    ----------
    template : FrameModel
    chains : list of Chain
    retained : (n_r,) int ndarray            nodes kept in the reduced system
    node_position : (n_nodes,) int ndarray   position of a node among the retained (-1: condensed)
    unit_flexibility : (5, m) ndarray        per-length flexibility of every beam (the shear row last)
    slaves, masters : int ndarrays           retained-DOF indices of slave and independent DOFs
    terms : list of lists of (column, coefficient)
                                             u[slave_e] = sum coefficient u[column] + g_e; coefficient
                                             None for a rigid-link lever, taken from the coordinates
    equation_order : list of int             equations by dependency level
    link_terms : (k, 6) int ndarray          rigid-link levers: (equation, column, master, slave, comp, sign)
    g : (n_eq,) ndarray                      prescribed values
    equation_owner : list of str             the constraint each equation comes from
    rows, g_rows : lists                     T and g as polynomials in the levers (fem.batch_kernel)
    elements : list of ElementSpec           the chains, then the springs
    kernel : Kernel                          the generated assembly
    reference_length : float                 median beam length (the balanced springs' scale)
    prescribed : bool                        whether any constraint prescribes a value (g != 0)
    loaded_masters : tuple of int            positions among the masters of the loaded nodes' DOFs
                                             (eliminated last: the forward substitution skips the rest)
    kernels : dict                           generated code compiled on demand (kernels for batches
                                             that bend straight chains, factorizations, solves)
    coefficients : tuple of float            the values of ``rows``' coefficients other than +-1,
                                             parameters of the generated code
                                             (:func:`fem.batch_kernel.parametrize`): the code is the
                                             topology's, shared by plans whose constraints differ in
                                             values only
    """

    template: object
    chains: list[Chain]
    retained: NDArray[np.int_]
    node_position: NDArray[np.int_]
    unit_flexibility: NDArray[np.float64]
    slaves: NDArray[np.int_]
    masters: NDArray[np.int_]
    terms: list[list[tuple[int, float | None]]]
    equation_order: list[int]
    link_terms: NDArray[np.int_]
    g: NDArray[np.float64]
    equation_owner: list[str]
    rows: list = None
    g_rows: list = None
    elements: list = None
    kernel: Kernel = None
    reference_length: float = 1.0
    prescribed: bool = False
    loaded_masters: tuple = ()
    kernels: dict = field(default_factory=dict, repr=False, compare=False)
    coefficients: tuple = ()

    @property
    def n_retained_dof(self) -> int:
        return DOFS_PER_NODE * len(self.retained)

    @property
    def all_straight(self) -> bool:
        return all(c.straight for c in self.chains)

    def retained_dofs(self, nodes: NDArray) -> NDArray[np.int_]:
        """Retained-DOF indices (..., 3) of template nodes."""
        pos = self.node_position[np.asarray(nodes)]
        if np.any(pos < 0):
            raise ModelError(f"node(s) {np.asarray(nodes)[pos < 0].tolist()} are condensed inside a chain")
        return DOFS_PER_NODE * pos[..., None] + np.arange(DOFS_PER_NODE)


def plan_batch(model, loaded_nodes=()) -> BatchPlan:
    """Prepare a template model for batched solves; ``loaded_nodes`` must stay retained."""
    frame_model(model, "plan_batch: model")
    unsupported = [what for what, present in (("end releases", getattr(model, "releases", None)),
                                              ("member loads", getattr(model, "member_loads", None)),
                                              ("gravity", getattr(model, "gravity", None))) if present]
    if unsupported:
        raise ModelError(f"plan_batch: the batched solver takes nodal loads on models without {' or '.join(unsupported)}; "
                         "solve such a model with FrameModel.solve")
    keep = {node_index(n, model.n_nodes, "plan_batch: loaded node") for n in loaded_nodes}
    keep_loaded = set(keep)
    for c in model.constraints:
        keep.update(c.nodes)
    for i, j, _, _ in model.springs:
        keep.update((i, j) if j >= 0 else (i,))
    unit = unit_flexibilities(model)
    _check_scales(model, unit)
    chains = [straighten(model, chain, unit) for chain in find_chains(model, keep)]
    interior = {n for ch in chains for n in ch.nodes[1:-1]}
    retained = np.array([n for n in range(model.n_nodes) if n not in interior], dtype=int)
    position = np.full(model.n_nodes, -1)
    position[retained] = np.arange(len(retained))
    slaves, terms, link_terms, owners, g = _constraint_terms(model, position)
    free = np.ones(DOFS_PER_NODE * len(retained), dtype=bool)
    free[slaves] = False
    masters = np.flatnonzero(free)  # (np.setdiff1d would import numpy.ma: 20 ms of a small case)
    order = _dependency_order(slaves, terms)
    lever_of = {(int(eq), int(col)): k for k, (eq, col, *_) in enumerate(link_terms)}
    rows, g_rows = reduce_constraints(DOFS_PER_NODE * len(retained), masters, slaves, terms, order, lever_of, g)
    elements = _element_specs(model, chains, position)
    shape, coefficients = parametrize(rows)
    kernel, kernels = compiled_kernels(shape, elements, len(masters), len(link_terms), tuple(not c.straight for c in chains))
    return BatchPlan(template=model, chains=chains, retained=retained, node_position=position, unit_flexibility=unit,
                     slaves=slaves, masters=masters, terms=terms, equation_order=order, link_terms=link_terms, g=g,
                     equation_owner=owners, rows=rows, g_rows=g_rows, elements=elements, kernel=kernel,
                     coefficients=coefficients,
                     reference_length=_reference_length(model), prescribed=bool(np.any(g)),
                     loaded_masters=_master_positions(masters, position, sorted(keep_loaded)), kernels=kernels)


COMPILED_TOPOLOGIES = 32
"""How many topologies' generated code a process keeps (:func:`compiled_kernels`)."""
_COMPILED = TopologyCache(COMPILED_TOPOLOGIES)


def compiled_kernels(rows: list, elements: list, n_master: int, n_levers: int,
                     chain_full: tuple[bool, ...]) -> tuple[Kernel, dict]:
    """The generated assembly of a topology and the dictionary of the code compiled on demand
    for it (:attr:`BatchPlan.kernels`: factorizations, substitutions, bent-chain kernels), made
    once per process and shared by every plan of that topology.

    The key is everything the generated code reads -- the constraint polynomials ``rows``, the
    element specs (kinds, DOFs, constant rows), the counts and ``chain_full`` -- and nothing it
    does not (section constants, spring stiffnesses and coordinates arrive per model as
    ``stiff``, ``geo`` and ``lev``): a plan of another topology never gets this code, and a
    design study that rebuilds its frame for every design (new sections, new lengths, the same
    topology) compiles it once.  The :data:`COMPILED_TOPOLOGIES` most recent are kept.
    """
    return _COMPILED.get(repr((rows, elements, n_master, n_levers, chain_full)),
                         lambda: (compile_kernel(rows, elements, n_master, n_levers, chain_full), {}))


def _check_scales(model, unit: NDArray) -> None:
    """The template's element stiffnesses within fem.scale.STIFFNESS_RANGE (or StiffnessScaleError)."""
    from .scale import check_beam_scales
    from .sections import scale_flexibility

    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    xy = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    L = np.hypot(*(xy[table[:, 1].astype(int)] - xy[table[:, 0].astype(int)]).T)
    check_beam_scales(model, scale_flexibility(unit, L), L, table)


def _master_positions(masters: NDArray, position: NDArray, nodes) -> tuple[int, ...]:
    dofs = [DOFS_PER_NODE * int(position[n]) + k for n in nodes for k in range(DOFS_PER_NODE)]
    where = {int(d): p for p, d in enumerate(masters)}
    return tuple(where[d] for d in dofs if d in where)


def _reference_length(model) -> float:
    lengths = sorted(float(np.hypot(*np.subtract(model.nodes[b[1]], model.nodes[b[0]]))) for b in model.beams)
    if not lengths:
        return 1.0
    k = len(lengths) // 2  # the median (np.median would import numpy.ma)
    return lengths[k] if len(lengths) % 2 else 0.5 * (lengths[k - 1] + lengths[k])


def _element_specs(model, chains: list[Chain], position: NDArray) -> list[ElementSpec]:
    """The chains (3 deformation components each) and the springs (one each) of the assembly.

    A translational spring between two distinct nodes acts along the line joining them
    (:meth:`fem.FrameModel.add_spring` checks it), so in a batch its direction follows its nodes
    ("axial": the row comes from each model's coordinates); springs to the ground, rotational
    ones and those between coincident nodes keep their direction (a constant row).
    """
    def dofs(*nodes) -> tuple[int, ...]:
        return tuple(int(DOFS_PER_NODE * position[n] + k) for n in nodes for k in range(DOFS_PER_NODE))

    out = [ElementSpec("chain", c, dofs(ch.nodes[0], ch.nodes[-1])) for c, ch in enumerate(chains)]
    size = model._size()
    for s, (i, j, _, d) in enumerate(model.springs):
        if d is not None and j >= 0 and np.hypot(*np.subtract(model.nodes[j], model.nodes[i])) > 1e-12 * size:
            out.append(ElementSpec("axial", s, dofs(i, j)))
            continue
        if d is None:
            row = (0.0, 0.0, 1.0) if j < 0 else (0.0, 0.0, -1.0, 0.0, 0.0, 1.0)
        else:
            row = (d[0], d[1], 0.0) if j < 0 else (-d[0], -d[1], 0.0, d[0], d[1], 0.0)
        out.append(ElementSpec("spring", s, dofs(i) if j < 0 else dofs(i, j), tuple(float(v) for v in row)))
    return out


def _constraint_terms(model, position: NDArray):
    """The constraint equations over retained DOFs: slaves, terms (column, coefficient or None
    for a rigid-link lever), the levers, the owning constraint of each equation, and g."""

    def rdof(dof: int) -> int:
        node, k = divmod(dof, DOFS_PER_NODE)
        return DOFS_PER_NODE * int(position[node]) + k

    slaves, terms, link_terms, owners, g = [], [], [], [], []
    for c in model.constraints:
        for e in c.equations:
            index = len(slaves)
            slaves.append(rdof(e.slave))
            owners.append(c.name)
            g.append(e.g)
            terms.append([])
            k_slave = e.slave % DOFS_PER_NODE
            for dof, coeff in e.masters:
                if c.kind == "rigid_link" and dof % DOFS_PER_NODE == 2 and k_slave < 2:
                    # u_s = u_m - r_z theta_m  or  w_s = w_m + r_y theta_m, r = x_slave - x_master
                    link_terms.append((index, rdof(dof), c.nodes[0], c.nodes[1], 1 - k_slave, 2 * k_slave - 1))
                    terms[index].append((rdof(dof), None))
                else:
                    terms[index].append((rdof(dof), coeff))
    first_owner: dict[int, str] = {}
    for dof, owner in zip(slaves, owners):
        if dof in first_owner:
            node = int(np.flatnonzero(position == dof // DOFS_PER_NODE)[0])
            raise ModelError(f"{model.node_label(node)} DOF {DOF_NAMES[dof % DOFS_PER_NODE]} is constrained twice "
                             f"(by {first_owner[dof]} and {owner})")
        first_owner[dof] = owner
    return (np.array(slaves, dtype=int), terms, np.array(link_terms, dtype=int).reshape(-1, 6), owners,
            np.array(g, dtype=float))


def _dependency_order(slaves: NDArray, terms: list) -> list[int]:
    """Equations sorted so that every slave a term refers to is resolved before it."""
    slave_index = {int(s): i for i, s in enumerate(slaves)}
    depends = [{slave_index[col] for col, _ in eq if col in slave_index} for eq in terms]
    level = [0] * len(terms)
    for _ in range(len(terms) + 1):
        changed = False
        for i, deps in enumerate(depends):
            new = 1 + max((level[d] for d in deps), default=-1)
            if new != level[i]:
                level[i], changed = new, True
        if not changed:
            return sorted(range(len(terms)), key=level.__getitem__)
    raise ModelError("the constraints are circular: some slave DOFs depend on each other")


# ------------------------------------------------------------------------------ per model
def _kernel_for(plan: BatchPlan, full: tuple[bool, ...]) -> Kernel:
    """The plan's kernel, or one (compiled once, cached) with full 3 x 3 stiffnesses for the
    chains that ``full`` marks: template-straight chains that a batch bends."""
    if full == plan.kernel.chain_full:
        return plan.kernel
    if full not in plan.kernels:
        plan.kernels[full] = compile_kernel(parametrize(plan.rows)[0], plan.elements, len(plan.masters),
                                            len(plan.link_terms), full)
    return plan.kernels[full]


def _factor_for(plan: BatchPlan, kernel: Kernel, condensed: NDArray | None) -> Factor:
    """The generated factorization for a kernel's pattern, condensed (or else loaded) DOFs last."""
    last = tuple(int(i) for i in condensed) if condensed is not None else plan.loaded_masters
    # whether it condenses is part of the key: the loaded DOFs eliminated last without
    # condensation are the same positions as those condensed, but that factor keeps no Schur block
    key = ("factor", kernel.pattern, last, condensed is not None)
    if key not in plan.kernels:
        m = len(plan.masters)
        order = elimination_order(set(kernel.pattern), m, last)
        plan.kernels[key] = compile_factor(set(kernel.pattern), order, m - len(last) if condensed is not None else None)
    return plan.kernels[key]


def _solve_for(plan: BatchPlan, factor: Factor, loaded: tuple[bool, ...]):
    key = ("solve", factor.source, loaded)
    if key not in plan.kernels:
        plan.kernels[key] = compile_solve(factor, loaded)
    return plan.kernels[key]


@dataclass
class _Chunk:
    """One chunk of models in structure-of-arrays form (models on the last axis)."""

    X: NDArray                  # (n_retained, 2, n) retained node coordinates
    x_full: NDArray | None      # (n, n_nodes, 2), or None (retained nodes only were given)
    f: NDArray                  # (n_retained_dof, c, n or 1) nodal loads

    @property
    def n(self) -> int:
        return self.X.shape[-1]

    @property
    def loaded(self) -> NDArray[np.bool_]:
        """(n_retained_dof,) whether a DOF carries a load in any case or model."""
        return np.any(self.f != 0, axis=(1, 2))


def _geometry(plan: BatchPlan, chunk: _Chunk, balanced: bool = False):
    """Levers, chain geometry and element stiffnesses of a chunk, and the kernel they need."""
    X, pos = chunk.X, plan.node_position
    lev = [sign * (X[pos[slave], comp] - X[pos[master], comp]) for _, _, master, slave, comp, sign in plan.link_terms]
    geo, stiff, full = {"cf": plan.coefficients}, {}, []
    for c, chain in enumerate(plan.chains):
        span = X[pos[chain.nodes[-1]]] - X[pos[chain.nodes[0]]]
        L = np.hypot(span[0], span[1])
        e0, e1 = span[0] / L, span[1] / L
        geo[f"e0_{c}"], geo[f"e1_{c}"], geo[f"L_{c}"] = e0, e1, L
        general = not chain.straight
        if chain.straight and chunk.x_full is not None and len(chain.nodes) > 2:
            general = not on_line(chain, chunk.x_full)
        if general:
            k = general_stiffness(plan.unit_flexibility, chain, chunk.x_full[:, list(chain.nodes)], e0, e1, balanced)
        else:
            k = straight_stiffness(chain, L, balanced)
        stiff.update({f"k{c}_{rs}": value for rs, value in k.items()})
        full.append(general)
    for s, (i, j, k, d) in enumerate(plan.template.springs):  # arrays: a model of springs alone has
        value = (plan.reference_length**2 / 3.0 if d is None else 1.0) if balanced else float(k)  # no other
        stiff[f"s{s}"] = np.full(chunk.n, value, dtype=X.dtype)                  # per-model entry in K_r
    for el in plan.elements:
        if el.kind == "axial":  # a spring along the line of its nodes, in this model's coordinates
            i, j = plan.template.springs[el.index][:2]
            span = X[pos[j]] - X[pos[i]]
            length = np.hypot(span[0], span[1])
            geo[f"e0_s{el.index}"], geo[f"e1_s{el.index}"] = span[0] / length, span[1] / length
    return lev, geo, stiff, _kernel_for(plan, tuple(full))


def _deformations(plan: BatchPlan, geo: dict, value) -> list[NDArray]:
    """M_e u_e of every element (chains: (3, ...) axial, shear, rotation in the chain's axes;
    springs: (1, ...)) from ``value(dof)``, the displacement of a retained DOF."""
    return [element_deformation(el, geo, value) for el in plan.elements]


def element_deformation(el: ElementSpec, geo: dict, value) -> NDArray:
    """M_e u_e of one element of :attr:`BatchPlan.elements` (:func:`_deformations`)."""
    v = [value(dof) for dof in el.dofs]
    if el.kind == "chain":
        e0, e1, L = geo[f"e0_{el.index}"], geo[f"e1_{el.index}"], geo[f"L_{el.index}"]
        dy, dz = v[3] - v[0], v[4] - v[1]
        return np.stack(np.broadcast_arrays(e0 * dy + e1 * dz, e0 * dz - e1 * dy - L * v[2], v[5] - v[2]))
    if el.kind == "axial":
        e0, e1 = geo[f"e0_s{el.index}"], geo[f"e1_s{el.index}"]
        return np.asarray(e0 * (v[3] - v[0]) + e1 * (v[4] - v[1]))[None]
    return np.asarray(sum(c * x for c, x in zip(el.row, v) if c))[None]


def _element_stiffness(plan: BatchPlan, stiff: dict, e: int) -> list[list]:
    el = plan.elements[e]
    if el.kind in ("spring", "axial"):
        return [[stiff[f"s{el.index}"]]]
    c = el.index
    get = lambda r, s: stiff.get(f"k{c}_{min(r, s)}{max(r, s)}", 0.0)  # noqa: E731
    return [[get(r, s) for s in range(3)] for r in range(3)]


def _times(k: list[list], delta: NDArray) -> NDArray:
    """k delta for a small stiffness given as nested lists of arrays (or zeros)."""
    return np.stack(np.broadcast_arrays(*[sum(k[r][s] * delta[s] for s in range(len(k)) if np.any(k[r][s]))
                                          for r in range(len(k))]))


def _poly_value(poly: dict, lev: list[NDArray]):
    total = 0.0
    for mono, c in poly.items():
        term = c
        for lever in mono:
            term = term * lev[lever]
        total = total + term
    return total


def _solve_chunk(plan: BatchPlan, chunk: _Chunk, forces: bool, condensed: NDArray | None,
                 extended: bool = False) -> BatchSolution:
    """Solve one chunk: assemble (the generated kernel), factor once, solve, judge; models with a
    stiffness ratio above REFINE_RATIO are solved again in long double (``extended``), which
    keeps their results to ~1e-16 x their condition number instead of (condition number)^2."""
    n, n_cases = chunk.n, chunk.f.shape[1]
    m = len(plan.masters)
    dtype = chunk.X.dtype
    lev, geo, stiff, kernel = _geometry(plan, chunk)
    Kr, T, G = kernel.function(lev, geo, stiff, n, dtype)
    g = [_poly_value(p, lev) if p else 0.0 for p in plan.g_rows] if plan.prescribed else None
    # f_r = T^T f - sum_e G_e^T k_e M_e g_e, with the master positions it touches
    fr = np.zeros((m, n_cases, n), dtype=dtype)
    touched, on = set(), chunk.loaded
    for (dof, col), t in T.items():
        if on[dof]:
            fr[col] += t * chunk.f[dof]
            touched.add(col)
    if g is not None:
        for e, delta in enumerate(_deformations(plan, geo, lambda dof: g[dof])):
            kd = _times(_element_stiffness(plan, stiff, e), delta)
            for (r, col), value in G[e].items():
                fr[col] -= value * kd[r]
                touched.add(col)
    # one factorization (structural zeros skipped, condensed DOFs last: its trailing block is the
    # static condensation) for the verdict, the solve and the condensed stiffness
    factor = _factor_for(plan, kernel, condensed)
    order = np.array(factor.order)
    L, D, schur = factor.function(Kr, PIVOT_TOL)
    ratio = pivot_ratios_of(np.stack([Kr[(q, q)] for q in order]), D)  # (m, n), factor order
    worst = ratio.min(axis=0)
    with np.errstate(divide="ignore"):
        stiffness_ratio = np.where(worst > 0, 1.0 / np.where(worst > 0, worst, 1.0), np.inf)
    if extended:  # the verdict was made in double precision
        status, messages = np.zeros(n, dtype=int), {}
    else:
        status, messages = _verdicts(plan, chunk, ratio, order)
    failed = status != OK
    loaded = tuple(int(q) in touched for q in order)
    solve = _solve_for(plan, factor, loaded)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x = solve(L, D, [fr[q] if on else None for q, on in zip(order, loaded)])
        if extended:  # the few models near a singularity: one step of iterative refinement
            xm = np.empty((m, n_cases, n), dtype=dtype)
            xm[order] = np.stack(np.broadcast_arrays(*x))
            r = fr - matvec_soa(dense(Kr, m, n, dtype), xm)
            dx = solve(L, D, [r[q] for q in order]) if all(loaded) else _solve_for(plan, factor, (True,) * m)(
                L, D, [r[q] for q in order])
            x = [a + b for a, b in zip(x, dx)]
    uM = [None] * m                                              # master positions
    for p, q in enumerate(order):
        uM[q] = x[p]
    cond = None
    if condensed is not None:
        cond = np.moveaxis(schur, 2, 0).copy()
        cond[failed] = np.nan
    # displacements of the retained DOFs: u = T u_M + g (a master's own row is a copy)
    n_r = plan.n_retained_dof
    ur = np.empty((n_r, n_cases, n), dtype=dtype)
    written = set()
    for (dof, col), t in T.items():
        term = uM[col] if (isinstance(t, float) and t == 1.0) else t * uM[col]
        if dof in written:
            ur[dof] += term
        else:
            ur[dof] = term
            written.add(dof)
    for dof in set(range(n_r)) - written:
        ur[dof] = 0.0
    if g is not None:
        for dof, value in enumerate(g):
            if np.any(value):
                ur[dof] += value
    ur[..., failed] = np.nan
    u = ur.reshape(-1, 3, n_cases, n).transpose(3, 2, 0, 1)         # (n, c, n_r, 3), a view
    verdict = {"status": status, "messages": messages, "stiffness_ratio": stiffness_ratio, "condensed": cond,
               "geometry": (lev, geo, stiff, chunk.x_full is not None)}
    if not forces:
        none = np.zeros((n, n_cases, 0), dtype=dtype)
        solution = BatchSolution(plan=plan, u=u, chain_end_forces=[], chain_energy=none, spring_forces=none,
                                 spring_energy=none, nodal_reactions=np.zeros((n, n_cases, 0, 3), dtype=dtype),
                                 chain_directions=[], **verdict)
    elif forces is True:
        solution = BatchSolution(plan=plan, u=u, **_element_results(plan, chunk, geo, stiff, ur), **verdict)
    else:  # the element results of the load cases ``forces`` only
        cases = list(forces)
        solution = BatchSolution(plan=plan, u=u, **_element_results(plan, _Chunk(chunk.X, chunk.x_full, chunk.f[:, cases]),
                                                                    geo, stiff, ur[:, cases]), **verdict)
    return solution if extended else _refined(plan, chunk, forces, condensed, solution)


def _element_results(plan: BatchPlan, chunk: _Chunk, geo: dict, stiff: dict, ur: NDArray) -> dict:
    """End forces, energies and directions of the chains, spring forces and energies, and the
    nodal reactions K u - f, from the retained displacements ur (n_r, c, n)."""
    n, n_cases = chunk.n, ur.shape[1]
    reactions = -np.broadcast_to(chunk.f, ur.shape).copy()
    end_forces, energies, directions, spring_force = [], [], [], []
    for e, (el, delta) in enumerate(zip(plan.elements, _deformations(plan, geo, lambda dof: ur[dof]))):
        q = _times(_element_stiffness(plan, stiff, e), delta)           # (3 or 1, c, n)
        if el.kind in ("spring", "axial"):
            spring_force.append(q[0])
            for dof, c in zip(el.dofs, spring_row(el, geo)):
                if np.any(c):
                    reactions[dof] += c * q[0]
            continue
        e0, e1 = geo[f"e0_{el.index}"], geo[f"e1_{el.index}"]
        fe = chain_end_force(geo, el.index, q)                         # (6, c, n)
        for dof, value in zip(el.dofs, fe):
            reactions[dof] += value
        end_forces.append(np.moveaxis(fe, (0, 1, 2), (2, 1, 0)))
        energies.append(0.5 * np.einsum("icn,icn->nc", delta, q))
        directions.append(_chain_directions(plan, plan.chains[el.index], chunk, e0, e1))
    k = np.array([s[2] for s in plan.template.springs], dtype=float)
    springs = (np.moveaxis(np.stack(spring_force), (0, 1, 2), (2, 1, 0)) if spring_force
               else np.zeros((n, n_cases, 0), dtype=ur.dtype))
    return {"chain_end_forces": end_forces,
            "chain_energy": np.stack(energies, axis=2) if energies else np.zeros((n, n_cases, 0), dtype=ur.dtype),
            "spring_forces": springs, "spring_energy": 0.5 * springs**2 / k if len(k) else springs.copy(),
            "nodal_reactions": np.moveaxis(reactions, (0, 1, 2), (2, 1, 0)).reshape(n, n_cases, -1, 3),
            "chain_directions": directions}


def spring_row(el: ElementSpec, geo: dict) -> tuple:
    """A spring's row of M_e: the force it exerts on each of its DOFs per unit spring force
    (along the line of its nodes in each model's coordinates for an "axial" spring)."""
    if el.kind == "axial":
        e0, e1 = geo[f"e0_s{el.index}"], geo[f"e1_s{el.index}"]
        return (-e0, -e1, 0.0, e0, e1, 0.0)
    return el.row


def chain_end_force(geo: dict, chain: int, q: NDArray) -> NDArray:
    """(6, ...) forces of the end nodes on chain ``chain`` in global axes (first node, then last)
    from its end forces ``q`` (3, ...) in its own axes (axial, shear, moment at the last node)."""
    e0, e1, L = geo[f"e0_{chain}"], geo[f"e1_{chain}"], geo[f"L_{chain}"]
    Fy, Fz = e0 * q[0] - e1 * q[1], e1 * q[0] + e0 * q[1]           # at the last node, global
    return np.stack([-Fy, -Fz, -q[2] - L * q[1], Fy, Fz, q[2]])


def _chain_directions(plan: BatchPlan, chain: Chain, chunk: _Chunk, e0: NDArray, e1: NDArray) -> NDArray:
    """(n, 2, 2) unit vectors of a chain's first and last element."""
    if chunk.x_full is None or len(chain.nodes) == 2:
        e = np.stack([e0, e1], axis=1)
        return np.stack([e, e], axis=1)
    x = chunk.x_full
    d0 = x[:, chain.nodes[1]] - x[:, chain.nodes[0]]
    d1 = x[:, chain.nodes[-1]] - x[:, chain.nodes[-2]]
    return np.stack([d0 / np.hypot(d0[:, 0], d0[:, 1])[:, None], d1 / np.hypot(d1[:, 0], d1[:, 1])[:, None]], axis=1)


def _verdicts(plan: BatchPlan, chunk: _Chunk, ratio: NDArray, order: NDArray):
    """Status and message of every model whose smallest pivot ratio is below PIVOT_TOL: a
    mechanism where the balanced model is singular too, else ill-conditioned."""
    n = ratio.shape[1]
    status = np.zeros(n, dtype=int)
    messages: dict[int, str] = {}
    bad = np.flatnonzero(~(ratio.min(axis=0) >= PIVOT_TOL))
    if bad.size == 0:
        return status, messages
    sub = _Chunk(chunk.X[..., bad], None if chunk.x_full is None else chunk.x_full[bad], chunk.f[..., :1])
    lev, geo, stiff, kernel = _geometry(plan, sub, balanced=True)
    Kb = dense(kernel.function(lev, geo, stiff, len(bad), sub.X.dtype)[0], len(order), len(bad), sub.X.dtype)
    Kb = Kb[order][:, order]
    _, Db, _ = ldl_soa(Kb)
    ratio_b = pivot_ratios_soa(Kb, Db)
    model = plan.template
    masters = plan.masters[order]
    for k, i in enumerate(bad):
        if ratio_b[:, k].min() < PIVOT_TOL:
            status[i] = MECHANISM
            weight = zero_energy_modes(Kb[:, :, k], ratio_b[:, k])
            free = [(int(plan.retained[dof // 3]), DOF_NAMES[dof % 3])
                    for dof in masters[np.flatnonzero(weight > MODE_WEIGHT)]]
            text = ", ".join(f"{model.node_label(nd)} {name}" for nd, name in free[:12])
            more = f" and {len(free) - 12} more" if len(free) > 12 else ""
            messages[int(i)] = (f"a mechanism ({int(np.sum(ratio_b[:, k] < PIVOT_TOL))} zero-energy mode(s)); "
                                f"free: {text}{more}")
        else:
            status[i] = ILL_CONDITIONED
            worst = int(np.argmin(ratio[:, i]))
            dof = masters[worst]
            where = f"{model.node_label(int(plan.retained[dof // 3]))} {DOF_NAMES[dof % 3]}"
            value = f"{1.0 / ratio[worst, i]:.3g}" if ratio[worst, i] > 0 else "beyond 1e16"
            messages[int(i)] = (f"ill-conditioned: stiffness ratio {value} at {where}: stable (no mechanism), "
                                "but its stiffnesses span more than double precision resolves")
    return status, messages


def refine_in_long_double(status: NDArray, stiffness_ratio: NDArray, results: list[NDArray], solve_again,
                          threshold: float | None = None) -> None:
    """Solve the ill-conditioned but stable models of a chunk again in long double, in place,
    for the plane and the space batch alike: those with status OK and a stiffness ratio above
    ``threshold`` (:data:`REFINE_RATIO` by default; none where long double is double,
    :data:`fem.stability.EXTENDED`).

    ``results`` are the chunk's arrays indexed by model first; ``solve_again(rows)`` solves
    the models ``rows`` in long double and returns their arrays in the same order, which are
    written over ours (rounded back to double: ~1e-16 x the condition number instead of
    (condition number)^2 x 1e-16 where the double solve loses the soft stiffness's digits).
    """
    limit = REFINE_RATIO if threshold is None else threshold
    refine = np.flatnonzero((status == OK) & (stiffness_ratio > limit))
    if not EXTENDED or refine.size == 0:
        return
    for ours, theirs in zip(results, solve_again(refine), strict=True):
        ours[refine] = theirs


def _refined(plan: BatchPlan, chunk: _Chunk, forces: bool, condensed, solution: BatchSolution) -> BatchSolution:
    """``solution`` with its ill-conditioned but stable models solved again in long double."""
    def again(refine):
        f = chunk.f if chunk.f.shape[-1] == 1 else chunk.f[..., refine]
        sub = _Chunk(chunk.X[..., refine].astype(np.longdouble),
                     None if chunk.x_full is None else chunk.x_full[refine].astype(np.longdouble),
                     f.astype(np.longdouble))
        return _refinable(_solve_chunk(plan, sub, forces, condensed, extended=True), forces)

    refine_in_long_double(solution.status, solution.stiffness_ratio, _refinable(solution, forces), again)
    return solution


def _refinable(solution: BatchSolution, forces: bool) -> list[NDArray]:
    """The arrays of a solution that a long-double solve replaces, indexed by model first."""
    out = [solution.u] + ([] if solution.condensed is None else [solution.condensed])
    if forces:
        out += solution.chain_end_forces + solution.chain_directions
        out += [getattr(solution, name) for name in ("chain_energy", "spring_forces", "spring_energy",
                                                     "nodal_reactions")]
    return out


class RetainedNodeResults:
    """Per-node access to a batch solution's ``u`` and ``nodal_reactions`` (n, c, n_r, DOFs per
    node) by template node, shared by the plane and the space batch."""

    def displacement(self, node: int) -> NDArray[np.float64]:
        """(n, c, DOFs per node) displacements of template node ``node`` (a retained node)."""
        return self.u[:, :, self._position(node)]

    def reaction(self, node: int) -> NDArray[np.float64]:
        """(n, c, DOFs per node) force of all constraints on template node ``node``."""
        return self.nodal_reactions[:, :, self._position(node)]

    def _position(self, node: int) -> int:
        node = node_index(node, self.plan.template.n_nodes)
        position = int(self.plan.node_position[node])
        if position < 0:
            raise ModelError(f"{self.plan.template.node_label(node)} is condensed inside a chain; "
                             "the batched solve does not return its displacement")
        return position


@dataclass(frozen=True)
class BatchSolution(RetainedNodeResults):
    """Results of :func:`solve_batch` for n models and c load cases.

    Attributes
    ----------
    plan : BatchPlan
    u : (n, c, n_r, 3) ndarray           displacements of the retained nodes (plan.retained order);
                                         :meth:`displacement` picks a node
    chain_end_forces : list of (n, c, 6) forces of the end nodes on each chain (global axes,
                                         first node then last node), plan.chains order
    chain_energy : (n, c, n_chains)      strain energy of each chain, J
    spring_forces : (n, c, n_springs)    as :attr:`fem.Solution.spring_forces`
    spring_energy : (n, c, n_springs)
    nodal_reactions : (n, c, n_r, 3)     K u - f at the retained nodes: the forces all constraints
                                         exert on each node
    chain_directions : list of (n, 2, 2) unit vectors of each chain's first and last element
    status : (n,) int ndarray            OK (0), MECHANISM (1) or ILL_CONDITIONED (2), judged once
                                         per model on the factorization that solves it
                                         (:mod:`fem.stability`); the results of a model that is not
                                         OK are NaN
    messages : dict of int to str        why each model that is not OK failed ("a mechanism ...",
                                         "ill-conditioned: ..."), by model index
    stiffness_ratio : (n,) ndarray       1 / (smallest pivot over its own diagonal) per model
    condensed : (n, 3 k, 3 k) ndarray or None
                                         the stiffness at the ``condense`` nodes with every other DOF
                                         free (static condensation: the trailing block of the
                                         factorization that solves), without inverting a compliance
    geometry : tuple or None             the levers, chain geometry and element stiffnesses of a
                                         batch solved in one chunk, and whether every node's
                                         coordinates were given (for
                                         :class:`fem.batch_results.ElementResults`); None otherwise
    """

    plan: BatchPlan
    u: NDArray[np.float64]
    chain_end_forces: list[NDArray[np.float64]]
    chain_energy: NDArray[np.float64]
    spring_forces: NDArray[np.float64]
    spring_energy: NDArray[np.float64]
    nodal_reactions: NDArray[np.float64]
    chain_directions: list[NDArray[np.float64]]
    status: NDArray[np.int_] | None = None
    messages: dict[int, str] | None = None
    stiffness_ratio: NDArray[np.float64] | None = None
    condensed: NDArray[np.float64] | None = None
    geometry: tuple | None = field(default=None, repr=False, compare=False)

    def chain_axial_force(self, chain: int, end: int = -1) -> NDArray[np.float64]:
        """(n, c) axial force (tension positive) at the first (0) or last (-1) end of a chain."""
        f = self.chain_end_forces[chain]
        d = self.chain_directions[chain][:, 0 if end == 0 else 1]
        if end == 0:
            return -np.einsum("ncj,nj->nc", f[..., :2], d)
        return np.einsum("ncj,nj->nc", f[..., 3:5], d)


def _raise_first(status: NDArray, messages: dict[int, str]) -> None:
    bad = np.flatnonzero(status != OK)
    if bad.size:
        i = int(bad[0])
        text = f"model #{i} of the batch is {messages[i]}"
        if status[i] == MECHANISM:
            raise MechanismError(text, [], np.inf)
        raise IllConditionedError(text, np.inf)


DEFAULT_CHUNK_ENTRIES = 1 << 21
"""Default chunk: about this many entries of the reduced stiffness (m x m x models) at once."""


def default_chunk(plan: BatchPlan) -> int:
    """Models per chunk when none is given: large enough that the per-operation overhead
    vanishes, small enough that the working arrays stay in cache-sized pieces."""
    m = max(len(plan.masters), 1)
    return int(np.clip(DEFAULT_CHUNK_ENTRIES // (m * m), 64, 8192))


def unit_loads(plan: BatchPlan, node: int) -> NDArray[np.float64]:
    """(3, n_retained, 3) the unit loads f_y, f_z, m_x at retained template node ``node``, one
    load case each (the columns of the compliance there)."""
    position = int(plan.retained_dofs(np.array([node]))[0, 0]) // DOFS_PER_NODE  # refuses a condensed node
    loads = np.zeros((3, len(plan.retained), 3))
    loads[:, position] = np.eye(3)
    return loads


def chunk_bounds(n: int, chunk: int) -> list[tuple[int, int]]:
    """(start, stop) of ceil(n / chunk) chunks of n models, of equal sizes (within one): no
    small last chunk paying the per-chunk overhead for a few models."""
    count = max(-(-n // max(int(chunk), 1)), 1)
    edges = [(n * k) // count for k in range(count + 1)]
    return [(a, b) for a, b in zip(edges[:-1], edges[1:]) if b > a]


def solve_batch(plan: BatchPlan, coords: NDArray, loads: NDArray, chunk: int | None = None,
                forces: bool = True, on_failure: str = "raise", condense=()) -> BatchSolution:
    """Solve every model of a batch for every load case.

    Parameters
    ----------
    plan : BatchPlan
    coords : (n, n_nodes, 2) or (n, n_retained, 2) ndarray
        Node coordinates of each model, m: of every node of the template (its order), or of its
        retained nodes only (``plan.retained`` order; every chain must then be straight in the
        template, :attr:`BatchPlan.all_straight`, and stays so).  With every node the interior
        nodes of template-straight chains are checked (O(elements) per model) and a chain the
        batch bends is solved element by element.
    loads : (c, n_nodes, 3) or (n, c, n_nodes, 3) ndarray
        Nodal loads (f_y, f_z, m_x) per load case, the same for all models or per model; only
        retained nodes may be loaded.  ``n_retained`` in place of ``n_nodes``: the retained
        nodes' loads, ``plan.retained`` order.
    chunk : int, optional
        Models solved together; bounds the memory (about 100 numbers per model and reduced
        stiffness entry).  Default :func:`default_chunk`.
    forces : bool or sequence of int
        Also compute chain end forces and energies, spring forces and energies and the nodal
        reactions; with False only ``u`` is filled (the others are empty arrays); with load-case
        indices, those of these cases only (their case axis runs over them, in that order: a
        study that reads the forces of one case does not pay for the others).
    on_failure : {"raise", "mask"}
        A model that is a mechanism or ill-conditioned (:mod:`fem.stability`): raise for the
        first one, or give it NaN results and record its verdict in ``status`` and ``messages``.
    condense : sequence of int
        Retained nodes whose DOFs are all independent: ``condensed`` holds the stiffness at
        them with every other DOF free, (n, 3 k, 3 k).

    Raises
    ------
    MechanismError, IllConditionedError
        With ``on_failure="raise"``, for the first such model, naming it and its free DOFs.
    """
    if on_failure not in ("raise", "mask"):
        raise ModelError(f"on_failure must be 'raise' or 'mask', got {on_failure!r}")
    if not isinstance(plan, BatchPlan):
        raise ModelError(f"plan must come from plan_batch, got {type(plan).__name__}")
    chunk = default_chunk(plan) if chunk is None else whole(chunk, "chunk", minimum=1)
    if not isinstance(forces, bool):
        forces = tuple(whole(c, "forces: load case", minimum=0) for c in forces)
    n_nodes, n_kept = plan.template.n_nodes, len(plan.retained)
    coords = _array(coords, "coords")
    shapes = f"(n_models >= 1, {n_nodes}, 2)" + (f" or (n_models >= 1, {n_kept}, 2)" if plan.all_straight else "")
    if (coords.ndim != 3 or coords.shape[0] == 0 or coords.shape[2] != 2
            or coords.shape[1] not in ((n_nodes, n_kept) if plan.all_straight else (n_nodes,))):
        raise ModelError(f"coords must have shape {shapes}, got {coords.shape}")
    n = coords.shape[0]
    if not np.all(np.isfinite(coords)):
        raise ModelError("coords must be finite")
    full = coords.shape[1] == n_nodes and n_nodes != n_kept
    loads = _array(loads, "loads")
    width = (n_nodes, n_kept)
    if not ((loads.ndim == 3 and loads.shape[1] in width and loads.shape[2] == 3) or
            (loads.ndim == 4 and loads.shape[0] == n and loads.shape[2] in width and loads.shape[3] == 3)) \
            or loads.shape[-3] == 0:
        raise ModelError(f"loads must have shape (n_cases, {n_nodes}, 3) or ({n}, n_cases, {n_nodes}, 3), "
                         f"got {loads.shape}")
    if not np.all(np.isfinite(loads)):
        raise ModelError("loads must be finite")
    if loads.shape[-2] == n_nodes and n_nodes != n_kept:
        if np.any(loads[..., plan.node_position < 0, :]):
            raise ModelError("loads on nodes inside a chain: name them in plan_batch(loaded_nodes=...)")
        loads = loads[..., plan.retained, :]
    condensed = _condensed_positions(plan, condense)
    kept = coords[:, plan.retained] if full else coords
    X = np.ascontiguousarray(np.moveaxis(kept, 0, -1))                 # (n_retained, 2, n)
    _check_chain_lengths(plan, X)
    n_cases = loads.shape[-3]
    if not isinstance(forces, bool) and any(c >= n_cases for c in forces):
        raise ModelError(f"forces: load case(s) {[c for c in forces if c >= n_cases]} beyond the {n_cases} given")
    if loads.ndim == 3:
        F = loads.reshape(n_cases, -1).T[:, :, None]                     # (n_r dof, c, 1)
    else:
        F = np.moveaxis(loads.reshape(n, n_cases, -1), 0, -1).transpose(1, 0, 2)
    parts, bounds = [], chunk_bounds(n, chunk)
    for k, stop in bounds:
        part = _Chunk(X[..., k:stop], coords[k:stop] if full else None,
                      F if F.shape[-1] == 1 else np.ascontiguousarray(F[..., k:stop]))
        parts.append(_solve_chunk(plan, part, forces, condensed))
    status = np.concatenate([p.status for p in parts])
    messages = {k + i: text for (k, _), p in zip(bounds, parts) for i, text in p.messages.items()}
    if on_failure == "raise":
        _raise_first(status, messages)
    if len(parts) == 1:
        return parts[0]
    cat = lambda name: np.concatenate([getattr(p, name) for p in parts])  # noqa: E731
    return BatchSolution(
        plan=plan, u=cat("u"),
        chain_end_forces=[np.concatenate([p.chain_end_forces[c] for p in parts])
                          for c in range(len(parts[0].chain_end_forces))],
        chain_energy=cat("chain_energy"), spring_forces=cat("spring_forces"), spring_energy=cat("spring_energy"),
        nodal_reactions=cat("nodal_reactions"),
        chain_directions=[np.concatenate([p.chain_directions[c] for p in parts])
                          for c in range(len(parts[0].chain_directions))],
        status=status, messages=messages, stiffness_ratio=cat("stiffness_ratio"),
        condensed=cat("condensed") if condensed is not None else None,
    )


def _check_chain_lengths(plan: BatchPlan, X: NDArray) -> None:
    """Every chain of every model must have a length (a chain shrunk to a point has no axes);
    X (n_retained, 2, n)."""
    pos = plan.node_position
    extent = np.maximum(np.abs(X).max(axis=(0, 1)), np.finfo(float).tiny)
    for chain in plan.chains:
        span = X[pos[chain.nodes[-1]]] - X[pos[chain.nodes[0]]]
        short = np.flatnonzero(~(np.hypot(span[0], span[1]) > MIN_RELATIVE_LENGTH * extent))
        if short.size:
            model = plan.template
            raise ModelError(f"model #{int(short[0])} of the batch: the chain from {model.node_label(chain.nodes[0])} "
                             f"to {model.node_label(chain.nodes[-1])} has (almost) zero length")


def _array(values, what: str) -> NDArray[np.float64]:
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be an array of numbers") from None


def _condensed_positions(plan: BatchPlan, nodes) -> NDArray[np.int_] | None:
    """Positions among the masters of the DOFs of ``nodes`` (all must be independent)."""
    nodes = [node_index(node, plan.template.n_nodes, "condense: node") for node in nodes]
    if not nodes:
        return None
    dofs = plan.retained_dofs(np.array(nodes, dtype=int)).ravel()
    where = np.searchsorted(plan.masters, dofs)
    if np.any(where >= len(plan.masters)) or np.any(plan.masters[np.minimum(where, len(plan.masters) - 1)] != dofs):
        raise ModelError(f"condense: node(s) {nodes} must have all three DOFs independent (not slaves of a constraint)")
    return where
