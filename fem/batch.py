"""Many models of one topology solved at once: the same frame at thousands of poses.

A :class:`BatchPlan` is made once from a template :class:`fem.FrameModel`; then
:func:`solve_batch` takes node coordinates for every model, ``(n_models, n_nodes, 2)``, and solves
all of them with array operations -- no Python loop over models.  The numbers equal the
single-model path (:func:`fem.solve`) to rounding.

How:

1. **Chains.**  Beams are grouped into chains: paths through nodes that carry exactly two beams
   and nothing else (no constraint, spring or load).  Each chain is condensed to a 6x6
   super-element between its end nodes by eliminating its interior nodes one after the other
   (block-tridiagonal elimination, O(n) per chain, vectorized over models and chains).  A beam
   between two retained nodes is a chain of one element.
2. **Constraints.**  The equations u_S = C u + g keep their structure for every model; only the
   rigid-link coefficients (the offsets) change with the coordinates.  Chains of constraints are
   resolved by substitution, level by level of the dependency graph, to u = T u_M + g.
3. **Solve.**  K_r = sum_e T_e^T K_e T_e over the retained elements, f_r = T^T (f - K g), a
   batched dense solve of the small reduced systems (a Cholesky test on the scaled K_r catches
   mechanisms and names the model, nodes and DOFs).

Condensed interior nodes get no displacement in the batch results (NaN); the end forces,
energies and strains of every chain are exact.  Element matrices of the chains' elements are
built for ``chunk`` models at a time, which bounds the memory.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .dofs import DOF_NAMES, DOFS_PER_NODE
from .elements import spring_energies, spring_forces, spring_stiffness
from .assembly import balanced_flexibility
from .checks import frame_model, node_index, whole
from .errors import IllConditionedError, MechanismError, ModelError
from .sections import unit_flexibility
from .stability import EXTENDED, MODE_WEIGHT, PIVOT_TOL, ldl, ldl_solve, pivot_ratios_dense, zero_energy_modes

@dataclass(frozen=True)
class Chain:
    """Beams in series from node ``nodes[0]`` to ``nodes[-1]``; ``flip[k]``: beam k runs j -> i."""

    nodes: tuple[int, ...]
    beams: tuple[int, ...]
    flip: tuple[bool, ...]


@dataclass(frozen=True)
class BatchPlan:
    """The topology of a template model, prepared for :func:`solve_batch`.

    Attributes
    ----------
    template : FrameModel
    chains : list of Chain
    retained : (n_r,) int ndarray            nodes kept in the reduced system
    node_position : (n_nodes,) int ndarray   position of a node among the retained (-1: condensed)
    unit_flexibility : (4, m) ndarray        per-length flexibility of every beam
    slaves, masters : int ndarrays           retained-DOF indices of slave and independent DOFs
    terms : list of lists of (column, coefficient)
                                             u[slave_e] = sum coefficient u[column] + g_e; coefficient
                                             None for a rigid-link lever, taken from the coordinates
    equation_order : list of int             equations by dependency level (masters of an
                                             equation are resolved before it)
    link_terms : (k, 6) int ndarray          rigid-link levers: (equation, column, master, slave, comp, sign)
    g : (n_eq,) ndarray                      prescribed values
    equation_owner : list of str             the constraint each equation comes from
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

    @property
    def n_retained_dof(self) -> int:
        return DOFS_PER_NODE * len(self.retained)

    def retained_dofs(self, nodes: NDArray) -> NDArray[np.int_]:
        """Retained-DOF indices (..., 3) of template nodes."""
        pos = self.node_position[np.asarray(nodes)]
        if np.any(pos < 0):
            raise ModelError(f"node(s) {np.asarray(nodes)[pos < 0].tolist()} are condensed inside a chain")
        return DOFS_PER_NODE * pos[..., None] + np.arange(DOFS_PER_NODE)


def _chains(model, keep: set[int]) -> list[Chain]:
    beams = [(int(b[0]), int(b[1])) for b in model.beams]
    incident: dict[int, list[int]] = {}
    for k, (i, j) in enumerate(beams):
        incident.setdefault(i, []).append(k)
        incident.setdefault(j, []).append(k)
    interior = {n for n, ks in incident.items() if len(ks) == 2 and n not in keep}
    used: set[int] = set()
    chains = []
    for start_beam in range(len(beams)):
        if start_beam in used:
            continue
        # walk back from start_beam to the chain's first node
        k, node = start_beam, beams[start_beam][0]
        while node in interior:
            other = [b for b in incident[node] if b != k][0]
            if other == start_beam:
                break  # a closed ring of interior nodes: start anywhere
            k = other
            node = beams[k][0] if beams[k][1] == node else beams[k][1]
        nodes, members, flips = [node], [], []
        while True:
            i, j = beams[k]
            flip = i != node
            node = i if flip else j
            nodes.append(node)
            members.append(k)
            flips.append(flip)
            used.add(k)
            if node not in interior:
                break
            k = [b for b in incident[node] if b != k][0]
            if k in used:
                raise ModelError(f"beams form a closed ring through node {node} with nothing else attached: "
                                 "a ring of beams needs a support, spring or constraint on one of its nodes")
        chains.append(Chain(tuple(nodes), tuple(members), tuple(flips)))
    return chains


def plan_batch(model, loaded_nodes=()) -> BatchPlan:
    """Prepare a template model for batched solves; ``loaded_nodes`` must stay retained."""
    frame_model(model, "plan_batch: model")
    keep = {node_index(n, model.n_nodes, "plan_batch: loaded node") for n in loaded_nodes}
    for c in model.constraints:
        keep.update(c.nodes)
    for i, j, _, _ in model.springs:
        keep.update((i, j) if j >= 0 else (i,))
    chains = _chains(model, keep)
    interior = {n for ch in chains for n in ch.nodes[1:-1]}
    retained = np.array([n for n in range(model.n_nodes) if n not in interior], dtype=int)
    position = np.full(model.n_nodes, -1)
    position[retained] = np.arange(len(retained))
    slaves, terms, link_terms, owners, g = _constraint_terms(model, position)
    masters = np.setdiff1d(np.arange(DOFS_PER_NODE * len(retained)), slaves)
    return BatchPlan(
        template=model, chains=chains, retained=retained, node_position=position,
        unit_flexibility=_unit_flexibilities(model), slaves=slaves, masters=masters, terms=terms,
        equation_order=_dependency_order(slaves, terms), link_terms=link_terms, g=g, equation_owner=owners,
    )


def _unit_flexibilities(model) -> NDArray[np.float64]:
    """(4, m) per-length flexibility integrals of every beam (they do not change with the pose)."""
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    unit = np.empty((4, len(table)))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(table[:, 2].astype(int) == k)
        if rows.size:
            unit[:, rows] = unit_flexibility(section, table[rows, 3], table[rows, 4], model.taper)
    return unit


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


def _chain_groups(chains: list[Chain]) -> list[tuple[list[int], NDArray, NDArray, NDArray]]:
    """Chains grouped by length: (chain indices, beams (k, length), flips (k, length), nodes (k, length + 1))."""
    groups: dict[int, list[int]] = {}
    for c, chain in enumerate(chains):
        groups.setdefault(len(chain.beams), []).append(c)
    return [(members, np.array([chains[c].beams for c in members]), np.array([chains[c].flip for c in members]),
             np.array([chains[c].nodes for c in members])) for members in groups.values()]


def chain_flexibility(flex: NDArray, direction: NDArray, lever: NDArray) -> NDArray[np.float64]:
    """Flexibility (3x3, global axes) of chains of beams clamped at their first node and loaded
    at their last, by the force method; entries as an array (3, 3, ...).

    For an end load Q = (F_y, F_z, M) at the last node, element k carries at its end towards
    the load q_k = H_k Q in its local axes, with rows h0 = (c, s, 0), h1 = (-s, c, 0),
    h2 = (-r_z, r_y, 1) (c, s: the element's direction; r: from the element's end to the last
    node).  The complementary energy is Q^T (sum_k H_k^T F_k H_k) Q / 2, so (Engesser) the chain
    flexibility is sum_k H_k^T F_k H_k with F_k = [[a0, 0, 0], [0, b2, b1], [0, b1, b0]].

    Parameters
    ----------
    flex : (4, ..., length)         (a0, b0, b1, b2) of each element, clamped at its end away from the load
    direction : (2, ..., length)    (c, s) of each element, pointing towards the load
    lever : (2, ..., length)        r = x_last - x_(element end towards the load)
    """
    a0, b0, b1, b2 = flex
    c, s = direction
    h0 = (c, s, 0.0)
    h1 = (-s, c, 0.0)
    h2 = (-lever[1], lever[0], 1.0)
    F = np.empty((3, 3) + np.shape(c)[:-1], dtype=np.result_type(a0, c))
    for i in range(3):
        for j in range(i, 3):
            term = (a0 * h0[i] * h0[j] + b2 * h1[i] * h1[j] + b1 * (h1[i] * h2[j] + h2[i] * h1[j])
                    + b0 * h2[i] * h2[j])
            F[i, j] = F[j, i] = np.sum(term, axis=-1)
    return F


def _inverse_sym3(F: NDArray) -> NDArray[np.float64]:
    """Inverse of symmetric 3x3 matrices given as entries (3, 3, ...)."""
    a, b, c, d, e, f = F[0, 0], F[0, 1], F[0, 2], F[1, 1], F[1, 2], F[2, 2]
    A, B, C = d * f - e * e, c * e - b * f, b * e - c * d
    D, E, G = a * f - c * c, b * c - a * e, a * d - b * b
    det = a * A + b * B + c * C
    K = np.empty_like(F)
    K[0, 0], K[0, 1], K[0, 2] = A, B, C
    K[1, 0], K[1, 1], K[1, 2] = B, D, E
    K[2, 0], K[2, 1], K[2, 2] = C, E, G
    return K / det


STRAIGHT_TOL = 1.0e-12
"""A chain whose elements all deviate from its end-to-end line by less than this (sine of the
angle) is straight: its axial and bending flexibilities are then kept apart exactly."""


def _chain_matrices(plan: BatchPlan, coords: NDArray, balanced: bool = False) -> list[tuple[int, NDArray]]:
    """Condensed 6x6 global stiffness of every chain, (n_models, 6, 6), with the chain index.

    The chain is a cantilever from its first node: K_nn = F_chain^-1 at the last node, and
    equilibrium gives the rest, K = D K_nn D^T with D = [Gamma; I],
    Gamma = [[-1, 0, 0], [0, -1, 0], [r_z, -r_y, -1]], r = x_last - x_first.  This equals
    eliminating the interior nodes, exactly, in O(length) per chain.  F_chain is summed in the
    chain's own axes (x' from its first node to its last), where a straight chain's axial and
    bending parts do not mix: a bar whose EA / L and EI / L^3 are 25 orders apart keeps both.

    ``balanced``: every element with EA / L = 12 EI / L^3 = 1 (:func:`fem.assembly.balanced_flexibility`).
    """
    unit = plan.unit_flexibility
    out = []
    for members, beams, flips, nodes in _chain_groups(plan.chains):
        x = coords[:, nodes]                                   # (n, k, length + 1, 2)
        span = x[:, :, -1] - x[:, :, 0]                        # (n, k, 2)
        e = span / np.hypot(span[..., 0], span[..., 1])[..., None]
        e0, e1 = e[..., 0, None], e[..., 1, None]              # the chain's axis, (n, k, 1)
        delta = x[:, :, 1:] - x[:, :, :-1]                     # element vectors towards the load
        L = np.hypot(delta[..., 0], delta[..., 1])
        d = delta / L[..., None]
        lever = x[:, :, -1:] - x[:, :, 1:]                     # to the last node, (n, k, length, 2)
        sine = e0 * d[..., 1] - e1 * d[..., 0]                 # element directions in the chain's axes
        straight = np.all(np.abs(sine) < STRAIGHT_TOL, axis=-1, keepdims=True)
        direction = np.stack([e0 * d[..., 0] + e1 * d[..., 1], np.where(straight, 0.0, sine)])
        across = np.where(straight, 0.0, e0 * lever[..., 1] - e1 * lever[..., 0])
        lever_local = np.stack([e0 * lever[..., 0] + e1 * lever[..., 1], across])
        if balanced:
            a0, b0, b1, b2 = balanced_flexibility(L)
        else:
            u = unit[:, beams]                                 # (4, k, length), element i -> j
            a0, b0, b1, b2 = u[0] * L, u[1] * L, u[2] * L**2, u[3] * L**3
        # a flipped element is loaded at its i end: (L - s)^k integrals become s^k integrals
        b1, b2 = np.where(flips, L * b0 - b1, b1), np.where(flips, L * L * b0 - 2 * L * b1 + b2, b2)
        K_nn = _inverse_sym3(chain_flexibility(np.stack([a0, b0, b1, b2]), direction, lever_local))
        gamma = np.zeros((3, 3) + span.shape[:2], dtype=x.dtype)  # in the chain's axes: r = (|span|, 0)
        gamma[0, 0] = gamma[1, 1] = gamma[2, 2] = -1.0
        gamma[2, 1] = -np.hypot(span[..., 0], span[..., 1])
        K_local = np.empty((6, 6) + span.shape[:2], dtype=x.dtype)
        GK = np.einsum("ia...,ab...->ib...", gamma, K_nn)
        K_local[:3, :3] = np.einsum("ia...,ja...->ij...", GK, gamma)
        K_local[:3, 3:] = GK
        K_local[3:, :3] = np.swapaxes(GK, 0, 1)
        K_local[3:, 3:] = K_nn
        # to global axes: translations rotate, rotations stay (so no rounding of the axial
        # stiffness reaches a rotational entry)
        R = np.zeros((6, 6) + span.shape[:2], dtype=x.dtype)
        for o in (0, 3):
            R[o, o] = R[o + 1, o + 1] = e[..., 0]
            R[o, o + 1], R[o + 1, o] = e[..., 1], -e[..., 1]
            R[o + 2, o + 2] = 1.0
        K = np.einsum("ai...,ab...,bj...->...ij", R, K_local, R)   # (n, k, 6, 6)
        out += [(c, K[:, m]) for m, c in enumerate(members)]
    return sorted(out, key=lambda item: item[0])


def _constraint_matrices(plan: BatchPlan, coords: NDArray) -> tuple[NDArray, NDArray]:
    """T (n, n_r, n_m) and g (n, n_r) with u = T u_M + g, for every model.

    Slave rows are filled in the order of the dependency levels: each is a combination of rows
    already known (masters are unit rows), so the substitution is exact and costs one
    (n, n_m) update per equation term.
    """
    n = coords.shape[0]
    n_r, n_m = plan.n_retained_dof, len(plan.masters)
    T = np.zeros((n, n_r, n_m), dtype=coords.dtype)
    T[:, plan.masters, np.arange(n_m)] = 1.0
    g = np.zeros((n, n_r), dtype=coords.dtype)
    lever = {}
    for eq, col, master, slave, comp, sign in plan.link_terms:
        lever[(eq, col)] = sign * (coords[:, slave, comp] - coords[:, master, comp])
    for eq in plan.equation_order:
        s = plan.slaves[eq]
        g[:, s] = plan.g[eq]
        for col, coeff in plan.terms[eq]:
            c = lever[(eq, col)] if coeff is None else coeff
            if np.ndim(c):
                T[:, s] += c[:, None] * T[:, col]
                g[:, s] += c * g[:, col]
            else:
                T[:, s] += c * T[:, col]
                g[:, s] += c * g[:, col]
    return T, g


OK, MECHANISM, ILL_CONDITIONED = 0, 1, 2
"""Verdicts of a model in a batch (:attr:`BatchSolution.status`)."""


@dataclass(frozen=True)
class BatchSolution:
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
                                         free (static condensation), without inverting a compliance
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

    def displacement(self, node: int) -> NDArray[np.float64]:
        """(n, c, 3) displacements of template node ``node`` (a retained node)."""
        return self.u[:, :, self._position(node)]

    def reaction(self, node: int) -> NDArray[np.float64]:
        """(n, c, 3) force of all constraints on template node ``node``."""
        return self.nodal_reactions[:, :, self._position(node)]

    def _position(self, node: int) -> int:
        node = node_index(node, self.plan.template.n_nodes)
        position = int(self.plan.node_position[node])
        if position < 0:
            raise ModelError(f"{self.plan.template.node_label(node)} is condensed inside a chain; "
                             "the batched solve does not return its displacement")
        return position

    def chain_axial_force(self, chain: int, end: int = -1) -> NDArray[np.float64]:
        """(n, c) axial force (tension positive) at the first (0) or last (-1) end of a chain."""
        f = self.chain_end_forces[chain]
        d = self.chain_directions[chain][:, 0 if end == 0 else 1]
        if end == 0:
            return -np.einsum("ncj,nj->nc", f[..., :2], d)
        return np.einsum("ncj,nj->nc", f[..., 3:5], d)


def _elements(plan: BatchPlan, coords: NDArray, balanced: bool = False) -> tuple[list, list]:
    """(chains, elements): the chains with their condensed 6x6 matrices, and every retained
    element as (retained DOFs, (n, p, p) stiffness) -- chains first, then the springs."""
    n = len(coords)
    chains = [(plan.chains[c], K) for c, K in _chain_matrices(plan, coords, balanced)]
    elements = [(plan.retained_dofs(np.array([ch.nodes[0], ch.nodes[-1]])).ravel(), K) for ch, K in chains]
    springs = plan.template.springs
    lengths = [np.hypot(*np.subtract(plan.template.nodes[b[1]], plan.template.nodes[b[0]])) for b in plan.template.beams]
    l_ref = float(np.median(lengths)) if lengths else 1.0
    for i, j, k, d in springs:
        if balanced:
            k = l_ref**2 / 3.0 if d is None else 1.0
        K6 = spring_stiffness(np.array([k]), None if d is None else np.array([d]))[0]
        if j < 0:
            elements.append((plan.retained_dofs(np.array([i])).ravel(), np.broadcast_to(K6[:3, :3], (n, 3, 3))))
        else:
            elements.append((plan.retained_dofs(np.array([i, j])).ravel(), np.broadcast_to(K6, (n, 6, 6))))
    return chains, elements


def _reduced_stiffness(T: NDArray, elements: list) -> NDArray[np.float64]:
    """K_r = sum_e T_e^T K_e T_e, (n, n_m, n_m)."""
    n, _, n_m = T.shape
    Kr = np.zeros((n, n_m, n_m), dtype=T.dtype)
    for dofs, Ke in elements:
        Te = T[:, dofs]
        Kr += np.matmul(np.swapaxes(Te, 1, 2), np.matmul(Ke, Te))
    return Kr


def _verdicts(plan: BatchPlan, coords: NDArray, T: NDArray, ratio: NDArray):
    """Status and message of every model whose smallest pivot ratio is below PIVOT_TOL: a
    mechanism where the balanced model is singular too, else ill-conditioned."""
    status = np.zeros(len(ratio), dtype=int)
    messages: dict[int, str] = {}
    bad = np.flatnonzero(~(ratio.min(axis=1) >= PIVOT_TOL))
    if bad.size == 0:
        return status, messages
    Kb = _reduced_stiffness(T[bad], _elements(plan, coords[bad], balanced=True)[1])
    _, _, ratio_b = pivot_ratios_dense(Kb)
    model = plan.template
    for k, i in enumerate(bad):
        if ratio_b[k].min() < PIVOT_TOL:
            status[i] = MECHANISM
            weight = zero_energy_modes(Kb[k], ratio_b[k])
            free = [(int(plan.retained[dof // 3]), DOF_NAMES[dof % 3])
                    for dof in plan.masters[np.flatnonzero(weight > MODE_WEIGHT)]]
            text = ", ".join(f"{model.node_label(nd)} {name}" for nd, name in free[:12])
            more = f" and {len(free) - 12} more" if len(free) > 12 else ""
            messages[int(i)] = (f"a mechanism ({int(np.sum(ratio_b[k] < PIVOT_TOL))} zero-energy mode(s)); "
                                f"free: {text}{more}")
        else:
            status[i] = ILL_CONDITIONED
            worst = int(np.argmin(ratio[i]))
            dof = plan.masters[worst]
            where = f"{model.node_label(int(plan.retained[dof // 3]))} {DOF_NAMES[dof % 3]}"
            value = f"{1.0 / ratio[i, worst]:.3g}" if ratio[i, worst] > 0 else "beyond 1e16"
            messages[int(i)] = (f"ill-conditioned: stiffness ratio {value} at {where}: stable (no mechanism), "
                                "but its stiffnesses span more than double precision resolves")
    return status, messages


def _raise_first(status: NDArray, messages: dict[int, str]) -> None:
    bad = np.flatnonzero(status != OK)
    if bad.size:
        i = int(bad[0])
        text = f"model #{i} of the batch is {messages[i]}"
        if status[i] == MECHANISM:
            raise MechanismError(text, [], np.inf)
        raise IllConditionedError(text, np.inf)


def solve_batch(plan: BatchPlan, coords: NDArray, loads: NDArray, chunk: int = 1024,
                forces: bool = True, on_failure: str = "raise", condense=()) -> BatchSolution:
    """Solve every model of a batch for every load case.

    Parameters
    ----------
    plan : BatchPlan
    coords : (n, n_nodes, 2) ndarray
        Node coordinates of each model, m (the template's node order).
    loads : (c, n_nodes, 3) or (n, c, n_nodes, 3) ndarray
        Nodal loads (f_y, f_z, m_x) per load case, the same for all models or per model; only
        retained nodes may be loaded.
    chunk : int
        Models solved together; bounds the memory (a few kB per model).
    forces : bool
        Also compute chain end forces and energies, spring forces and energies and the nodal
        reactions; with False only ``u`` is filled (the others are empty arrays).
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
    chunk = whole(chunk, "chunk", minimum=1)
    n_nodes = plan.template.n_nodes
    coords = _array(coords, "coords")
    if coords.ndim != 3 or coords.shape[1:] != (n_nodes, 2) or coords.shape[0] == 0:
        raise ModelError(f"coords must have shape (n_models >= 1, {n_nodes}, 2), got {coords.shape}")
    n = coords.shape[0]
    if not np.all(np.isfinite(coords)):
        raise ModelError("coords must be finite")
    loads = _array(loads, "loads")
    if not ((loads.ndim == 3 and loads.shape[1:] == (n_nodes, 3)) or
            (loads.ndim == 4 and loads.shape[0] == n and loads.shape[2:] == (n_nodes, 3))) or loads.shape[-3] == 0:
        raise ModelError(f"loads must have shape (n_cases, {n_nodes}, 3) or ({n}, n_cases, {n_nodes}, 3), "
                         f"got {loads.shape}")
    loads = np.broadcast_to(loads, (n,) + loads.shape[-3:]) if loads.ndim == 3 else loads
    if not np.all(np.isfinite(loads)):
        raise ModelError("loads must be finite")
    interior = plan.node_position < 0
    if np.any(loads[:, :, interior]):
        raise ModelError("loads on nodes inside a chain: name them in plan_batch(loaded_nodes=...)")
    condensed_dofs = _condensed_positions(plan, condense)
    parts = [_solve_chunk(plan, coords[k:k + chunk], loads[k:k + chunk], k, forces, condensed_dofs)
             for k in range(0, n, chunk)]
    status = np.concatenate([p.status for p in parts]) if parts else np.zeros(0, dtype=int)
    messages = {k + i: text for k, p in zip(range(0, n, chunk), parts) for i, text in p.messages.items()}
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
        condensed=cat("condensed") if condensed_dofs is not None else None,
    )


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


REFINE_RATIO = 100.0
"""Models whose stiffness ratio exceeds this are solved again in long double (fem.stability.EXTENDED)."""


def _solve_chunk(plan: BatchPlan, coords: NDArray, loads: NDArray, offset: int, forces: bool,
                 condensed_dofs: NDArray | None = None, extended: bool = False) -> BatchSolution:
    """Solve one chunk.  The verdict comes from the double-precision factorization; a model that
    passes it with a stiffness ratio above REFINE_RATIO (near a singularity of the mechanism it
    holds, or with stiffnesses far apart) is then assembled and solved again from its
    coordinates in long double (``extended``), which keeps its results to ~1e-16 x its
    condition number instead of the double's ~1e-16 x (condition number)^2."""
    model = plan.template
    n, n_cases = coords.shape[0], loads.shape[1]
    n_r = plan.n_retained_dof
    chains, elements = _elements(plan, coords)
    T, g = _constraint_matrices(plan, coords)
    f = np.zeros((n, n_r, n_cases), dtype=coords.dtype)
    f[:] = np.moveaxis(loads[:, :, plan.retained].reshape(n, n_cases, n_r), 1, 2)
    Kr = _reduced_stiffness(T, elements)
    Kg = np.zeros((n, n_r), dtype=coords.dtype) if np.any(g) else None
    if Kg is not None:
        for dofs, Ke in elements:
            Kg[:, dofs] += np.einsum("nij,nj->ni", Ke, g[:, dofs])
    rhs = f - (Kg[:, :, None] if Kg is not None else 0.0)
    fr = np.matmul(np.swapaxes(T, 1, 2), rhs)
    # one factorization per model: the verdict and the solve
    L, D, ratio = pivot_ratios_dense(Kr)
    if extended:  # the verdict was made in double precision
        status, messages = np.zeros(n, dtype=int), {}
    else:
        status, messages = _verdicts(plan, coords, T, ratio)
    failed = status != OK
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        uM = ldl_solve(L, D, fr)
        uM += ldl_solve(L, D, fr - np.matmul(Kr, uM))  # one step of iterative refinement
    uM[failed] = np.nan
    with np.errstate(divide="ignore", invalid="ignore"):
        stiffness_ratio = np.where(ratio.min(axis=1) > 0, 1.0 / ratio.min(axis=1), np.inf)
    condensed = None if condensed_dofs is None else _condense(Kr, condensed_dofs, failed)
    ur = np.matmul(T, uM) + g[:, :, None]                      # (n, n_r, c)
    u = np.moveaxis(ur, 2, 1).reshape(n, n_cases, -1, 3)
    verdict = {"status": status, "messages": messages, "stiffness_ratio": stiffness_ratio, "condensed": condensed}
    if not forces:
        none = np.zeros((n, n_cases, 0))
        solution = BatchSolution(plan=plan, u=u, chain_end_forces=[], chain_energy=none, spring_forces=none,
                                 spring_energy=none, nodal_reactions=np.zeros((n, n_cases, 0, 3)), chain_directions=[],
                                 **verdict)
        return _refined(plan, coords, loads, offset, forces, condensed_dofs, solution, extended)
    r = -f.copy()
    for dofs, Ke in elements:
        r[:, dofs] += np.matmul(Ke, ur[:, dofs])
    reactions = np.moveaxis(r, 2, 1).reshape(n, n_cases, -1, 3)
    end_forces, energies, directions = [], [], []
    for (dofs, K), (chain, _) in zip(elements, chains):
        ue = ur[:, dofs]                                        # (n, 6, c)
        fe = np.matmul(K, ue)
        end_forces.append(np.moveaxis(fe, 2, 1))
        energies.append(0.5 * np.einsum("nic,nic->nc", ue, fe))
        d0 = coords[:, chain.nodes[1]] - coords[:, chain.nodes[0]]
        d1 = coords[:, chain.nodes[-1]] - coords[:, chain.nodes[-2]]
        directions.append(np.stack([d0 / np.linalg.norm(d0, axis=1, keepdims=True),
                                    d1 / np.linalg.norm(d1, axis=1, keepdims=True)], axis=1))
    spring_force = spring_forces(u, model.springs, plan.node_position)
    solution = BatchSolution(plan=plan, u=u, chain_end_forces=end_forces,
                             chain_energy=np.stack(energies, axis=2) if energies else np.zeros((n, n_cases, 0)),
                             spring_forces=spring_force, spring_energy=spring_energies(spring_force, model.springs),
                             nodal_reactions=reactions, chain_directions=directions, **verdict)
    return _refined(plan, coords, loads, offset, forces, condensed_dofs, solution, extended)


def _refined(plan, coords, loads, offset, forces, condensed_dofs, solution: BatchSolution, extended: bool):
    """``solution`` with its ill-conditioned but stable models solved again in long double."""
    refine = np.flatnonzero((solution.status == OK) & (solution.stiffness_ratio > REFINE_RATIO))
    if extended or not EXTENDED or refine.size == 0:
        return solution
    again = _solve_chunk(plan, coords[refine].astype(np.longdouble), loads[refine], offset, forces, condensed_dofs,
                         extended=True)
    solution.u[refine] = again.u
    if solution.condensed is not None:
        solution.condensed[refine] = again.condensed
    if forces:
        for ours, theirs in zip(solution.chain_end_forces + solution.chain_directions,
                                again.chain_end_forces + again.chain_directions):
            ours[refine] = theirs
        for name in ("chain_energy", "spring_forces", "spring_energy", "nodal_reactions"):
            getattr(solution, name)[refine] = getattr(again, name)
    return solution


def _condense(Kr: NDArray, keep: NDArray, failed: NDArray) -> NDArray[np.float64]:
    """Schur complement K_kk - K_kr K_rr^-1 K_rk of every model onto the positions ``keep``.

    K_rr (the ``keep`` DOFs held) is regular for a stable model and far better conditioned than
    K_r near a singularity of the mechanism it holds, so the result is exact to rounding of its
    largest entries -- unlike the inverse of a compliance.
    """
    rest = np.setdiff1d(np.arange(Kr.shape[1]), keep)
    K_kk = Kr[:, keep][:, :, keep]
    if rest.size == 0:
        out = K_kk.copy()
    else:
        K_rr, K_rk = Kr[:, rest][:, :, rest], Kr[:, rest][:, :, keep]
        L, D = ldl(K_rr)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            out = K_kk - np.matmul(np.swapaxes(K_rk, 1, 2), ldl_solve(L, D, K_rk))
    out[failed] = np.nan
    return 0.5 * (out + np.swapaxes(out, 1, 2))
