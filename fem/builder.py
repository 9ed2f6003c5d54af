"""What the plane and the space model builders share: nodes by index and label, sections by
identity, named constraints (supports and general MPCs) and load cases.

A builder subclass sets :attr:`Builder.dof_names` (the DOF names of a node) and keeps
``nodes``, ``node_names``, ``sections`` and ``constraints`` lists.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from . import constraints as cons
from .checks import real, whole
from .dofs import DOF_NAMES, dof_index
from .errors import ModelError

MAX_LOAD_CASES = 100_000


@dataclass(frozen=True)
class Constraint:
    """A named joint or support and its equations (see :mod:`fem.constraints`)."""

    name: str
    kind: str
    nodes: tuple[int, ...]
    equations: tuple[cons.Equation, ...]


def _dof_pair(value, what: str) -> tuple:
    if not (isinstance(value, (tuple, list)) and len(value) == 2):
        raise ModelError(f"{what} must be a (node, dof) pair such as (3, 'uz'), got {str(value)[:40]!r}")
    return tuple(value)


class Builder:
    """Node, section, constraint and load-case bookkeeping of a model builder."""

    dof_names: tuple[str, ...] = DOF_NAMES
    """The DOF names of a node, in their order."""

    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_dof(self) -> int:
        return len(self.dof_names) * self.n_nodes

    def node_label(self, node: int) -> str:
        name = self.node_names[node]
        return name if name == f"node {node}" else f"node {node} ({name})"

    def _check_node(self, node: int) -> int:
        if isinstance(node, (bool, np.bool_)) or not (isinstance(node, (int, np.integer)) and 0 <= node < self.n_nodes):
            raise ModelError(f"node {str(node)[:40]} does not exist (the model has {self.n_nodes} nodes, "
                             "numbered from 0)")
        return int(node)

    def _section_index(self, section) -> int:
        for k, s in enumerate(self.sections):
            if s is section:
                return k
        self.sections.append(section)
        return len(self.sections) - 1

    def _add(self, name: str, kind: str, nodes: Sequence[int], equations: Iterable[cons.Equation]) -> str:
        if any(c.name == name for c in self.constraints):
            raise ModelError(f"a constraint named {name!r} exists already")
        self.constraints.append(Constraint(name, kind, tuple(nodes), tuple(equations)))
        return name

    def fix(self, node: int, dofs: Sequence[str] | None = None, values: Sequence[float] | None = None,
            name: str | None = None) -> str:
        """Prescribe DOFs of ``node`` (names of :attr:`dof_names`; all by default) to ``values`` (0)."""
        node = self._check_node(node)
        dofs = self.dof_names if dofs is None else (dofs,) if isinstance(dofs, str) else tuple(dofs)
        values = [0.0] * len(dofs) if values is None else list(values)
        if len(values) != len(dofs):
            raise ModelError(f"fix {self.node_label(node)}: {len(dofs)} DOF(s) {dofs} but {len(values)} value(s)")
        if len(set(dofs)) != len(dofs):
            raise ModelError(f"fix {self.node_label(node)}: a DOF is named twice in {dofs}")
        eqs = [cons.Equation(dof_index(node, d, self.dof_names), (), real(v, f"fix {self.node_label(node)}: value of {d}"))
               for d, v in zip(dofs, values)]
        return self._add(name or f"support {len(self.constraints)}", "support", [node], eqs)

    def _pair(self, master: int, slave: int, label: str) -> tuple[int, int]:
        master, slave = self._check_node(master), self._check_node(slave)
        if master == slave:
            raise ModelError(f"{label}: master and slave are the same node ({self.node_label(master)})")
        return master, slave

    def mpc(self, slave: tuple[int, str], masters: Sequence[tuple[tuple[int, str], float]] = (),
            g: float = 0.0, name: str | None = None) -> str:
        """General linear constraint u[slave] = sum c_k u[master_k] + g, DOFs as (node, name), the
        names those of :attr:`dof_names` (the plane's "uy", "uz", "rx")."""
        label = name or f"mpc {len(self.constraints)}"
        slave = _dof_pair(slave, f"{label}: slave")
        pairs = []
        for k, item in enumerate(masters):
            if not (isinstance(item, (tuple, list)) and len(item) == 2):
                raise ModelError(f"{label}: master {k} must be ((node, dof), coefficient), got {str(item)[:40]!r}")
            pairs.append((_dof_pair(item[0], f"{label}: master {k}"), item[1]))
        masters = pairs
        names = self.dof_names
        s = dof_index(self._check_node(slave[0]), slave[1], names)
        ms = tuple((dof_index(self._check_node(n), d, names), real(c, f"{label}: coefficient")) for (n, d), c in masters)
        if any(m == s for m, _ in ms):
            raise ModelError(f"{label}: the slave DOF {slave} appears among its own masters")
        nodes = [slave[0]] + [n for (n, _), _ in masters]
        g = real(g, f"{label}: g")
        return self._add(label, "mpc", nodes, [cons.Equation(s, ms, g)])

    def solve(self, loads: np.ndarray | None = None, check: bool = True, geometric: bool = False,
              tol: float | None = None, rigid_links: bool = True):
        """Assemble and solve all load cases on one factorization (:func:`fem.solve.solve`; in space
        :func:`fem.space.solution.solve`).  ``geometric=True``: the second-order solve
        (K + K_G(N)) u = f with each case's converged axial forces N, its end forces including
        K_G u (:mod:`fem.second_order`; ``tol``: the relative change of N at which it stops;
        ``rigid_links=False``: without the rigid links' geometric stiffness)."""
        if geometric:
            from .second_order import second_order_solve

            return second_order_solve(self, loads, tol, self.dimension(), rigid_links=rigid_links)
        return self._solve(loads, check)

    def buckling(self, n_modes: int = 6, load_case: int = 0, rigid_links: bool = True):
        """The lowest ``n_modes`` linearized buckling load factors and mode shapes of load case
        ``load_case``, a :class:`fem.buckling.BucklingSolution`; see :mod:`fem.buckling`
        (``rigid_links=False``: without the rigid links' geometric stiffness)."""
        from .buckling import buckling

        return buckling(self, n_modes, load_case, self.dimension(), rigid_links=rigid_links)

    def load_matrix(self) -> np.ndarray:
        """(n_dof, n_cases) nodal loads; cases 0..max of the subclass's ``n_cases()`` (a missing
        case is all zero).  Span loads and gravity are not in it: the solve adds their equivalent
        nodal loads."""
        per_node = len(self.dof_names)
        F = np.zeros((self.n_dof, self.n_cases()))
        for case, loads in self.loads.items():
            for node, f in loads.items():
                F[per_node * node: per_node * node + per_node, case] += f
        return F

    def _check_member(self, member, what: str) -> int:
        if isinstance(member, (bool, np.bool_)) or not (isinstance(member, (int, np.integer)) and
                                                          0 <= member < self._members):
            raise ModelError(f"{what}: member {str(member)[:40]} does not exist (the model has {self._members} "
                             "members, numbered from 0: each add_beam and add_member call makes one)")
        return int(member)

    def _member_load(self, member, q, direction: str, case, directions: tuple[str, ...]) -> None:
        """Check and store a member load (member, q start, q end, direction, case)."""
        member = self._check_member(member, "add_member_load")
        if direction not in directions:
            raise ModelError(f"add_member_load: direction must be one of {', '.join(directions)}, got {str(direction)[:40]!r}")
        if isinstance(q, (tuple, list, np.ndarray)):
            if len(q) != 2:
                raise ModelError(f"add_member_load: q must be a number or (start, end), got {str(q)[:40]!r}")
            q0, q1 = real(q[0], "add_member_load: q start"), real(q[1], "add_member_load: q end")
        else:
            q0 = q1 = real(q, "add_member_load: q")
        self.member_loads.append((member, q0, q1, direction, self._case(case)))

    def _case(self, case) -> int:
        case = whole(case, "load case", minimum=0)
        if case >= MAX_LOAD_CASES:
            raise ModelError(f"load case {case:,}: load cases are numbered 0..{MAX_LOAD_CASES - 1:,} (each one is a "
                             "column of the load matrix)")
        return case
