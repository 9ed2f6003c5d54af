"""The frame model: a thin builder over plain arrays.

>>> from fem import FrameModel, Section
>>> m = FrameModel()
>>> a, b = m.add_node(0.0, 0.0), m.add_node(2.0, 0.0)
>>> _ = m.add_beam(a, b, Section(E=200e9, A=1e-3, I=1e-6))
>>> _ = m.fix(a)
>>> m.add_load(b, fz=-1000.0)
>>> round(float(m.solve().displacement(b)[1]) * 1e3, 4)   # -P L^3 / (3 E I), mm
-13.3333
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import constraints as cons
from .builder import MAX_LOAD_CASES, Builder, Constraint  # noqa: F401 (Constraint, MAX_LOAD_CASES: names of fem.model)
from .checks import real, vector2, whole
from .errors import ModelError
from .scale import check_spring_scale
from .sections import Section, Taper

MAX_ELEMENTS_PER_MEMBER = 1_000_000


MIN_RELATIVE_LENGTH = 1.0e-9
"""A beam shorter than this fraction of the model's extent is refused (its stiffness would
swamp the model's in double precision)."""


@dataclass
class FrameModel(Builder):
    """A 2D frame: nodes, beams, springs, constraints and load cases.

    Build it with the ``add_*`` methods and the joint/support methods, then :meth:`solve`.
    Node coordinates are (y, z) in m; loads (f_y, f_z, m_x) in N, N, N m.

    Parameters
    ----------
    taper : {"exact", "stepped"}
        Element formulation for non-uniform sections: ``exact`` integrates the section laws
        (force method); ``stepped`` uses each element's mid-element section (uniform element).
    """

    frame_model = True
    """The mark :func:`fem.checks.frame_model` knows a frame model by."""

    taper: Taper = "exact"
    nodes: list[tuple[float, float]] = field(default_factory=list)
    node_names: list[str] = field(default_factory=list)
    sections: list[Section] = field(default_factory=list)
    beams: list[tuple[int, int, int, float, float, int]] = field(default_factory=list)
    beam_names: list[str] = field(default_factory=list)
    springs: list[tuple[int, int, float, tuple[float, float] | None]] = field(default_factory=list)
    spring_names: list[str] = field(default_factory=list)
    constraints: list[Constraint] = field(default_factory=list)
    loads: dict[int, dict[int, NDArray[np.float64]]] = field(default_factory=dict)
    member_loads: list[tuple[int, float, float, str, int]] = field(default_factory=list)
    gravity: list[tuple[tuple[float, float], int]] = field(default_factory=list)
    releases: dict[int, int] = field(default_factory=dict)
    masses: dict[int, list[tuple[float, float, tuple[float, float] | None]]] = field(default_factory=dict)
    _members: int = 0
    _box: list = field(default_factory=lambda: [0, np.inf, -np.inf, np.inf, -np.inf], repr=False)

    # ----------------------------------------------------------------- nodes and elements
    def add_node(self, y: float, z: float, name: str | None = None) -> int:
        """Add a node at (y, z), m; returns its index."""
        y, z = real(y, "node coordinate y"), real(z, "node coordinate z")
        self.nodes.append((y, z))
        self.node_names.append(name or f"node {len(self.nodes) - 1}")
        return len(self.nodes) - 1

    def _size(self) -> float:
        """The extent of the model's nodes, m (1 for a model of one point); kept up to date as
        nodes are added, so building a model stays linear in its size."""
        box = self._box
        if box[0] != len(self.nodes):  # nodes added another way: scan the new ones
            for y, z in self.nodes[box[0]:]:
                box[1:] = [min(box[1], y), max(box[2], y), min(box[3], z), max(box[4], z)]
            box[0] = len(self.nodes)
        extent = max(box[2] - box[1], box[4] - box[3])
        return extent if extent > 0 else 1.0

    def add_beam(self, i: int, j: int, section: Section, name: str | None = None,
                 xi: tuple[float, float] = (0.0, 1.0), member: int | None = None) -> int:
        """Add one beam element i -> j.

        ``xi`` is the range of the section laws the element covers and ``member`` the member
        it belongs to (a new one by default); :meth:`add_member` sets both.
        """
        i, j = self._check_node(i), self._check_node(j)
        if not isinstance(section, Section):
            raise ModelError(f"beam {name or len(self.beams)}: section must be a fem.Section, got {str(section)[:40]!r}")
        length = float(np.hypot(*np.subtract(self.nodes[j], self.nodes[i])))
        if length <= 0:
            raise ModelError(f"beam {name or len(self.beams)}: {self.node_label(i)} and {self.node_label(j)} coincide")
        if length < MIN_RELATIVE_LENGTH * self._size():
            raise ModelError(f"beam {name or len(self.beams)}: its length {length:.3g} m is below {MIN_RELATIVE_LENGTH:g} "
                             f"of the model's size ({self._size():.3g} m): merge the nodes, or join them by a "
                             "rigid link or a revolute")
        for law in ("A", "I"):  # a law that vanishes on the element: its flexibility integral diverges
            values = np.atleast_1d(np.asarray(getattr(section, law), dtype=float)) if not callable(getattr(section, law)) \
                else None
            if values is not None and values.size == 2 and np.any(values <= 0):
                at = (1.0 - np.array(xi, dtype=float)) * values[0] + np.array(xi, dtype=float) * values[-1]
                if np.any(at <= 0):
                    where = "first" if at[0] <= 0 else "last"
                    raise ModelError(f"beam {name or len(self.beams)}: its section's {law} law reaches zero at the member's "
                                     f"{where} end, so int ds / (E {law}) diverges there; give that end a small positive "
                                     f"value (1e-6 of the other: the exact element integrates it in closed form)")
        if member is None:
            member, self._members = self._members, self._members + 1
        self.beams.append((i, j, self._section_index(section), float(xi[0]), float(xi[1]), member))
        self.beam_names.append(name or f"beam {len(self.beams) - 1}")
        return len(self.beams) - 1

    def add_member(self, i: int, j: int, section: Section, n_elements: int = 1,
                   name: str | None = None) -> list[int]:
        """A straight member i -> j meshed into ``n_elements`` beams; the section laws run over
        the whole member (xi = 0 at i, 1 at j).  Returns the member's node indices, i to j."""
        i, j = self._check_node(i), self._check_node(j)
        n = whole(n_elements, "n_elements", minimum=1)
        if n > MAX_ELEMENTS_PER_MEMBER:
            raise ModelError(f"n_elements = {n:,} is above {MAX_ELEMENTS_PER_MEMBER:,} per member (each element is "
                             "a Python object: mesh what the accuracy needs; the exact element needs one)")
        p0, p1 = np.array(self.nodes[i]), np.array(self.nodes[j])
        label = name or f"member {self._members}"
        chain = [i] + [self.add_node(*(p0 + (p1 - p0) * k / n), name=f"{label} node {k}") for k in range(1, n)] + [j]
        member, self._members = self._members, self._members + 1
        for k in range(n):
            self.add_beam(chain[k], chain[k + 1], section, name=f"{label} element {k}",
                          xi=(k / n, (k + 1) / n), member=member)
        return chain

    def add_spring(self, i: int, j: int, k: float, direction: ArrayLike | None = None,
                   name: str | None = None) -> int:
        """A two-node spring of stiffness ``k`` (N/m along unit ``direction``; N m/rad if None)."""
        i, j = self._check_node(i), self._check_node(j)
        return self._spring(i, j, k, direction, name)

    def add_ground_spring(self, node: int, k: float, direction: ArrayLike | None = None,
                          name: str | None = None) -> int:
        """A spring from ``node`` to the ground, along ``direction`` (translation) or rotational."""
        return self._spring(self._check_node(node), -1, k, direction, name)

    def _spring(self, i: int, j: int, k: float, direction, name) -> int:
        label = name or f"spring {len(self.springs)}"
        k = real(k, f"{label}: stiffness", positive=True)
        check_spring_scale(k, label)
        d = None
        if direction is not None:
            d = vector2(direction, f"{label}: direction")
            d = d / np.linalg.norm(d)
            if j >= 0:
                self._check_spring_line(i, j, d, label)
            d = tuple(d)
        self.springs.append((i, j, float(k), d))
        self.spring_names.append(label)
        return len(self.springs) - 1

    def _check_spring_line(self, i: int, j: int, d: NDArray, label: str) -> None:
        """A two-node spring between distinct nodes acts along the line joining them: a force
        off that line would be a couple nobody carries (moment equilibrium would break)."""
        gap = np.subtract(self.nodes[j], self.nodes[i])
        length = float(np.hypot(*gap))
        if length <= 1e-12 * self._size():
            return  # coincident nodes: any direction
        sine = abs(float(d[0] * gap[1] - d[1] * gap[0])) / length
        if sine > 1e-9:
            raise ModelError(f"{label}: direction {tuple(round(float(v), 6) for v in d)} is not along the line from "
                             f"{self.node_label(i)} to {self.node_label(j)} ({np.degrees(np.arcsin(min(sine, 1.0))):.3g} "
                             "deg off): a spring between distinct nodes acts along the line that joins them")

    # ---------------------------------------------------------------------- constraints
    def roller(self, node: int, direction: ArrayLike, name: str | None = None) -> str:
        """Support free to slide along ``direction`` (held along its normal), rotation free."""
        node = self._check_node(node)
        return self._add(name or f"roller {len(self.constraints)}", "roller", [node],
                         cons.roller_equations(node, self._direction(direction, name)))

    def rigid_link(self, master: int, slave: int, name: str | None = None) -> str:
        """``slave`` follows the rigid-body motion of ``master`` (offset from the coordinates)."""
        master, slave = self._pair(master, slave, name or f"rigid link {len(self.constraints)}")
        offset = np.subtract(self.nodes[slave], self.nodes[master])
        return self._add(name or f"rigid link {len(self.constraints)}", "rigid_link", [master, slave],
                         cons.rigid_link_equations(master, slave, offset))

    def revolute(self, master: int, slave: int, name: str | None = None) -> str:
        """A pin between two coincident nodes: translations shared, rotations free."""
        label = name or f"revolute {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        return self._add(label, "revolute", [master, slave], cons.revolute_equations(master, slave))

    def prismatic(self, master: int, slave: int, direction: ArrayLike, name: str | None = None) -> str:
        """A slider between two coincident nodes: free along ``direction``, the rest shared."""
        label = name or f"prismatic {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        return self._add(label, "prismatic", [master, slave],
                         cons.prismatic_equations(master, slave, self._direction(direction, label)))

    def _direction(self, direction: ArrayLike, label) -> NDArray:
        d = vector2(direction, f"{label}: direction")
        return d / np.linalg.norm(d)

    def _check_coincident(self, a: int, b: int, label: str) -> None:
        gap = float(np.hypot(*np.subtract(self.nodes[a], self.nodes[b])))
        scale = max(1.0, float(np.max(np.abs(self.nodes))))
        if gap > 1e-9 * scale:
            raise ModelError(f"{label}: {self.node_label(a)} and {self.node_label(b)} must coincide (they are {gap:.3g} m apart)")

    # --------------------------------------------------------------------------- loads
    def add_load(self, node: int, fy: float = 0.0, fz: float = 0.0, mx: float = 0.0, case: int = 0) -> None:
        """Add a nodal force (N) and moment (N m) to load case ``case``."""
        node = self._check_node(node)
        case = self._case(case)
        f = np.array([real(fy, "fy"), real(fz, "fz"), real(mx, "mx")])
        loads = self.loads.setdefault(case, {})
        loads[node] = loads.get(node, np.zeros(3)) + f

    # ------------------------------------------------------------- span loads, releases, mass
    @property
    def n_members(self) -> int:
        """Members so far: each :meth:`add_beam` and :meth:`add_member` call makes one, numbered from 0."""
        return self._members

    def member_beams(self, member: int) -> list[int]:
        """The beam elements of ``member``, from its first node to its last."""
        member = self._check_member(member, "member_beams")
        return [k for k, b in enumerate(self.beams) if b[5] == member]

    def add_member_load(self, member: int, q, direction: str = "local_z", case: int = 0) -> None:
        """A distributed load on ``member``, N per m of member length: ``q`` a number (uniform)
        or ``(start, end)`` (linear from the member's first node to its last), along
        ``direction``: "local_z" (perpendicular to the member: its direction turned +90 deg),
        "local_x" (along it), "global_y" or "global_z".  Exact on prismatic and tapered
        members (fixed-end forces by the force method, :mod:`fem.loads`); ``section_forces``
        include it between the nodes."""
        from .loads import DIRECTIONS

        self._member_load(member, q, direction, case, DIRECTIONS)

    def add_gravity(self, g=(0.0, -9.81), case: int | None = None) -> int:
        """Self-weight of every beam whose section has a density (rho A g per length) and of the
        point masses (:meth:`add_mass`) as load case ``case`` (default: a new one, after the
        highest used); returns the case.  ``g`` (m/s^2) in global (y, z)."""
        g = tuple(float(v) for v in vector2(g, "add_gravity: g", nonzero=False))
        if case is None:
            used = [max(self.loads, default=-1)] + [c for *_, c in self.member_loads] + [c for _, c in self.gravity]
            case = max(used) + 1
        case = self._case(case)
        self.gravity.append((g, case))
        return case

    def release(self, beam: int, end: str = "j") -> None:
        """A moment release (a hinge) at end ``"i"`` or ``"j"`` of beam element ``beam``, exact
        by static condensation of the element (no extra node); both ends released: the beam
        carries axial force only."""
        if isinstance(beam, (bool, np.bool_)) or not (isinstance(beam, (int, np.integer)) and 0 <= beam < len(self.beams)):
            raise ModelError(f"release: beam {str(beam)[:40]} does not exist (the model has {len(self.beams)} beams)")
        if end not in ("i", "j"):
            raise ModelError(f"release: end must be 'i' or 'j', got {str(end)[:40]!r}")
        self.releases[int(beam)] = self.releases.get(int(beam), 0) | (1 if end == "i" else 2)

    def add_mass(self, node: int, m: float, J: float = 0.0, direction: ArrayLike | None = None) -> None:
        """A point mass at ``node``: ``m`` (kg) on both translations -- or only along the unit
        ``direction`` (a carriage that moves along its rail: m d d^T) -- and ``J`` (kg m^2) on the
        rotation; added to any mass already there."""
        node = self._check_node(node)
        m = real(m, "add_mass: m", nonnegative=True)
        J = real(J, "add_mass: J", nonnegative=True)
        d = None if direction is None else tuple(self._direction(direction, "add_mass"))
        self.masses.setdefault(node, []).append((m, J, d))

    def node_mass(self, node: int) -> NDArray[np.float64]:
        """(3, 3) point-mass matrix of ``node`` (y, z, rotation)."""
        M = np.zeros((3, 3))
        for m, J, d in self.masses.get(node, []):
            M[:2, :2] += m * (np.eye(2) if d is None else np.outer(d, d))
            M[2, 2] += J
        return M

    def modal(self, n_modes: int = 6, mass: str = "consistent", rotary_inertia: bool = False, clip: bool = False):
        """The lowest ``n_modes`` natural frequencies and mode shapes; see :func:`fem.modal.modal`."""
        from .modal import modal

        return modal(self, n_modes, mass=mass, rotary_inertia=rotary_inertia, clip=clip)

    def n_cases(self) -> int:
        """Load cases in use: nodal loads, member loads and gravity, 0..max."""
        used = [max(self.loads, default=0)] + [c for *_, c in self.member_loads] + [c for _, c in self.gravity]
        return max(used) + 1

    def _solve(self, loads: NDArray | None, check: bool):
        """The linear solve of :meth:`solve`: :func:`fem.solve.solve`."""
        from .solve import solve

        return solve(self, loads, check=check)

    def solve_nonlinear(self, case: int = 0, steps: int = 10, tol: float = 1.0e-10, max_iter: int = 30,
                        max_halvings: int = 12, on_failure: str = "raise", local: str = "arch"):
        """The geometrically exact (co-rotational, large displacements) static solution of load
        case ``case`` by Newton-Raphson in ``steps`` load increments, a
        :class:`fem.nonlinear.NonlinearSolution` with the tangent stiffness at the loaded state;
        a limit point or a failure to converge raises :class:`fem.errors.NonlinearSolveError`
        (``on_failure="return"``: returned, marked).  See :mod:`fem.nonlinear`."""
        from .nonlinear import solve_nonlinear

        return solve_nonlinear(self, case, steps, tol, max_iter, max_halvings, on_failure, local)

    def dimension(self):
        """The plane solver's pieces for buckling and the second-order solve (:mod:`fem.dimension`)."""
        from .dimension import plane

        return plane()
