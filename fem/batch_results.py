"""The results of chosen elements of a batch, from its displacements: the end forces of a few
chains, the force of a spring, the reaction at a node -- what a study reads, without the element
results of every element and load case (:func:`fem.batch.solve_batch` with ``forces=False``).

The numbers are those of ``solve_batch(..., forces=True)`` (the same element stiffnesses and
deformations, :mod:`fem.batch`), for the elements asked for only; the cost is per element asked
for, not per element of the frame.  The models the batch solved again in long double (a
stiffness ratio above :data:`fem.batch.REFINE_RATIO`) are solved again here with their element
results (``forces=True``, refined as there): their forces from the double displacements would
lose ~1e-16 x their stiffness ratio.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .batch import (OK, REFINE_RATIO, BatchPlan, BatchSolution, _Chunk, _chain_directions, _element_stiffness,
                    _geometry, _times, chain_end_force, element_deformation, solve_batch, spring_row, unit_loads)
from .errors import ModelError
from .stability import EXTENDED


class ElementResults:
    """Element results of a solved batch, computed on demand for the elements asked for (with
    the solve's own chain geometry and element stiffnesses where it kept them, a batch of one
    chunk: :attr:`fem.batch.BatchSolution.geometry`).

    Parameters
    ----------
    solution : BatchSolution
        From :func:`fem.batch.solve_batch` (any ``forces``): its displacements ``u`` are read.
    coords : (n, n_nodes, 2) or (n, n_retained, 2) ndarray
        The node coordinates the batch was solved at (the same array), m.
    loads : (c, n_nodes or n_r, 3) or (n, c, n_nodes or n_r, 3) ndarray
        The loads of the solve (the same array): for :meth:`reaction`, and to solve the refined
        models again.
    """

    def __init__(self, solution: BatchSolution, coords: NDArray, loads: NDArray):
        plan: BatchPlan = solution.plan
        coords = np.asarray(coords, dtype=float)
        n_nodes, n_kept = plan.template.n_nodes, len(plan.retained)
        n = solution.u.shape[0]
        if coords.ndim != 3 or coords.shape[0] != n or coords.shape[1] not in (n_nodes, n_kept):
            raise ModelError(f"coords must have shape ({n}, {n_nodes} or {n_kept}, 2), got {coords.shape}")
        loads = np.asarray(loads, dtype=float)
        if loads.ndim not in (3, 4) or loads.shape[-2] not in (n_nodes, n_kept) or loads.shape[-1] != 3 \
                or (loads.ndim == 4 and loads.shape[0] != n):
            raise ModelError(f"loads must be the solve's, (c, {n_nodes} or {n_kept}, 3) or ({n}, c, ..., 3), "
                             f"got {loads.shape}")
        full = coords.shape[1] == n_nodes and n_nodes != n_kept
        kept = coords[:, plan.retained] if full else coords
        self.plan, self.solution = plan, solution
        self.loads = loads[..., plan.retained, :] if loads.shape[-2] == n_nodes and n_nodes != n_kept else loads
        self._chunk = _Chunk(np.moveaxis(kept, 0, -1), coords if full else None, np.zeros((0, 1, 1)))
        if solution.geometry is not None and solution.geometry[3] == full:  # the solve's own, of these coordinates
            self._lev, self._geo, self._stiff = solution.geometry[:3]
        else:
            self._lev, self._geo, self._stiff, _ = _geometry(plan, self._chunk)
        self._q: dict[int, NDArray] = {}
        # the models the batch refined in long double: their element results from a refined solve
        self._rows = np.flatnonzero((solution.status == OK) & (solution.stiffness_ratio > REFINE_RATIO)) \
            if EXTENDED and solution.status is not None and solution.stiffness_ratio is not None else np.zeros(0, int)
        self._refined = None
        if self._rows.size:
            self._refined = solve_batch(plan, coords[self._rows], loads if loads.ndim == 3 else loads[self._rows],
                                        chunk=max(len(self._rows), 1), on_failure="mask")

    def _patch(self, values: NDArray, refined) -> NDArray:
        """``values`` (n, ...) with the refined models' rows from ``refined(solution)``."""
        if self._refined is not None:
            values[self._rows] = refined(self._refined)
        return values

    def _value(self, dof: int) -> NDArray:
        """(c, n) displacement of retained DOF ``dof`` over the load cases and models."""
        node, k = divmod(dof, 3)
        return self.solution.u[:, :, node, k].T

    def _element_force(self, e: int) -> NDArray:
        """(3 or 1, c, n) force of element ``e`` of plan.elements in its own axes."""
        if e not in self._q:
            el = self.plan.elements[e]
            delta = element_deformation(el, self._geo, self._value)
            self._q[e] = _times(_element_stiffness(self.plan, self._stiff, e), delta)
        return self._q[e]

    def _axial_end_force(self, e: int) -> NDArray:
        """(c, n) the axial component of chain element ``e``'s force: k00 times the axial
        deformation where the axial part is uncoupled (a straight chain, k01 = k02 = 0), without
        the shear and rotation rows; else the first row of :meth:`_element_force`."""
        k = _element_stiffness(self.plan, self._stiff, e)[0]
        if e in self._q or np.any(k[1]) or np.any(k[2]):
            return self._element_force(e)[0]
        el, geo = self.plan.elements[e], self._geo
        v = [self._value(el.dofs[i]) for i in (0, 1, 3, 4)]
        return k[0] * (geo[f"e0_{el.index}"] * (v[2] - v[0]) + geo[f"e1_{el.index}"] * (v[3] - v[1]))

    def _chain_element(self, chain: int) -> int:
        if not 0 <= int(chain) < len(self.plan.chains):
            raise ModelError(f"chain {chain} is not one of the plan's {len(self.plan.chains)} chains")
        return int(chain)  # the chains come first in plan.elements, in chain order

    def chain_end_forces(self, chain: int) -> NDArray[np.float64]:
        """(n, c, 6) forces of the end nodes on ``chain`` (global axes, first node then last),
        as :attr:`fem.batch.BatchSolution.chain_end_forces`."""
        return self._patch(self._end_forces(chain), lambda sol: sol.chain_end_forces[chain])

    def _end_forces(self, chain: int) -> NDArray:
        """(n, c, 6) :meth:`chain_end_forces` from the displacements, the refined models not patched."""
        e = self._chain_element(chain)
        return np.moveaxis(chain_end_force(self._geo, chain, self._element_force(e)), (0, 1, 2), (2, 1, 0)).copy()

    def chain_axial_force(self, chain: int, end: int = -1) -> NDArray[np.float64]:
        """(n, c) axial force (tension positive) at the first (0) or last (-1) end of ``chain``,
        as :meth:`fem.batch.BatchSolution.chain_axial_force`."""
        e = self._chain_element(chain)
        if self._chunk.x_full is None or len(self.plan.chains[chain].nodes) == 2:
            # a straight chain's end elements run along its chord: the axial force is the chord's
            out = self._axial_end_force(e).T.copy()
        else:
            geo = self._geo
            d = _chain_directions(self.plan, self.plan.chains[chain], self._chunk, geo[f"e0_{chain}"],
                                  geo[f"e1_{chain}"])
            f = self._end_forces(e)  # the refined models' rows are patched once, below
            out = -np.einsum("ncj,nj->nc", f[..., :2], d[:, 0]) if end == 0 else np.einsum("ncj,nj->nc", f[..., 3:5],
                                                                                             d[:, 1])
        return self._patch(out, lambda sol: sol.chain_axial_force(chain, end))

    def spring_force(self, spring: int) -> NDArray[np.float64]:
        """(n, c) force of spring ``spring`` (model.springs index), as
        :attr:`fem.batch.BatchSolution.spring_forces`."""
        e = self._spring_element(spring)
        return self._patch(self._element_force(e)[0].T.copy(), lambda sol: sol.spring_forces[:, :, spring])

    def _spring_element(self, spring: int) -> int:
        for e, el in enumerate(self.plan.elements):
            if el.kind != "chain" and el.index == spring:
                return e
        raise ModelError(f"spring {spring} is not one of the model's {len(self.plan.template.springs)} springs")

    def reaction(self, node: int) -> NDArray[np.float64]:
        """(n, c, 3) K u - f at retained template node ``node``: the force of all constraints on
        it, as :meth:`fem.batch.BatchSolution.reaction` -- from the elements at the node only."""
        position = int(self.plan.node_position[node])
        if position < 0:
            raise ModelError(f"{self.plan.template.node_label(node)} is condensed inside a chain")
        dofs = range(3 * position, 3 * position + 3)
        n, c = self.solution.u.shape[:2]
        total = [np.zeros((c, n)) for _ in range(3)]
        for e, el in enumerate(self.plan.elements):
            hits = [(i, dof - 3 * position) for i, dof in enumerate(el.dofs) if dof in dofs]
            if not hits:
                continue
            q = self._element_force(e)
            if el.kind == "chain":
                fe = chain_end_force(self._geo, el.index, q)
                for i, k in hits:
                    total[k] = total[k] + fe[i]
            else:
                row = spring_row(el, self._geo)
                for i, k in hits:
                    if np.any(row[i]):
                        total[k] = total[k] + row[i] * q[0]
        f = self.loads[..., position, :]                                  # (c, 3) or (n, c, 3)
        return self._patch(np.stack(total, axis=-1).transpose(1, 0, 2) - f, lambda sol: sol.reaction(node))


def solve_unit_cases(plan: BatchPlan, coords: NDArray, node: int, chunk: int | None = None,
                     ) -> tuple[BatchSolution, NDArray[np.float64], ElementResults]:
    """The three unit loads f_y, f_z, m_x at retained node ``node`` (:func:`fem.batch.unit_loads`),
    that node condensed, no element results in the solve: the solution (its ``condensed``: the
    stiffness at the node), the compliance there (n, 3, 3), column k the displacement under unit
    load k, and the :class:`ElementResults` of the chosen elements a caller reads then -- what a
    linear study needs for any wrench at the node (the results times the wrench)."""
    loads = unit_loads(plan, node)
    sol = solve_batch(plan, coords, loads, chunk=chunk, on_failure="mask", condense=[node], forces=False)
    return sol, np.swapaxes(sol.displacement(node), 1, 2), ElementResults(sol, coords, loads)
