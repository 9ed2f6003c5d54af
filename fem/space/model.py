"""The space frame model: a thin builder over plain lists, 6 DOF per node.

>>> from fem import SpaceFrameModel, SpaceSection
>>> m = SpaceFrameModel()
>>> a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(2.0, 0.0, 0.0)
>>> s = SpaceSection(E=200e9, G=80e9, A=1e-3, Iy=2e-6, Iz=1e-6, J=3e-6)
>>> _ = m.add_beam(a, b, s, vecxz=(0.0, 0.0, 1.0))
>>> _ = m.fix(a)
>>> m.add_load(b, fy=-1000.0)
>>> round(float(m.solve().displacement(b)[1]) * 1e3, 4)   # -P L^3 / (3 E Iz), mm
-13.3333
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..builder import Builder, Constraint
from ..checks import _shown, real, vector3, whole
from ..errors import ModelError
from ..model import MAX_ELEMENTS_PER_MEMBER, MIN_RELATIVE_LENGTH
from ..scale import check_spring_scale
from . import constraints as cons
from .dofs import DOF_NAMES
from .element import MIN_VECXZ_SINE
from .sections import SpaceSection

COINCIDENT_TOL = 1.0e-9
"""Nodes closer than this fraction of the model's size (at least 1 m) coincide."""
ORTHOGONAL_TOL = 1.0e-9
"""Largest |cos| between the two axes of a universal joint."""
SYMMETRY_TOL = 1.0e-12
"""Largest |K6 - K6^T| of a bushing, relative to its largest entry."""


@dataclass
class SpaceFrameModel(Builder):
    """A 3D frame: nodes, beams, springs and bushings, constraints and load cases.

    Node coordinates (x, y, z) in m; loads (fx, fy, fz, mx, my, mz) in N and N m; DOFs
    ``ux, uy, uz, rx, ry, rz`` (:mod:`fem.space.dofs`).  Build with the ``add_*`` and joint
    methods, then :meth:`solve`.
    """

    space_frame_model = True
    """The mark :func:`fem.checks.space_frame_model` knows a space model by (and the plane
    solver's :func:`fem.checks.frame_model` refuses it)."""
    dof_names = DOF_NAMES

    nodes: list[tuple[float, float, float]] = field(default_factory=list)
    node_names: list[str] = field(default_factory=list)
    sections: list[SpaceSection] = field(default_factory=list)
    beams: list[tuple[int, int, int, float, float, int]] = field(default_factory=list)
    """(i, j, section index, xi0, xi1, member) per beam element."""
    beam_vecxz: list[tuple[float, float, float]] = field(default_factory=list)
    beam_names: list[str] = field(default_factory=list)
    links: list[tuple[int, int, NDArray[np.float64]]] = field(default_factory=list)
    """(i, j, K6) per spring and bushing, j = -1 to the ground, K6 (6, 6) on u_j - u_i (or u_i)."""
    link_kinds: list[tuple[str, float, tuple[float, float, float] | None]] = field(default_factory=list)
    """("spring", k, direction), ("rotational_spring", k, axis) or ("bushing", nan, None) per link."""
    link_names: list[str] = field(default_factory=list)
    constraints: list[Constraint] = field(default_factory=list)
    loads: dict[int, dict[int, NDArray[np.float64]]] = field(default_factory=dict)
    releases: dict[int, dict[str, int]] = field(default_factory=dict)
    """beam -> {"rx" | "ry" | "rz": 1 end i, 2 end j, 3 both} released local rotations."""
    masses: dict[int, list[tuple[float, NDArray[np.float64]]]] = field(default_factory=dict)
    """node -> [(m, J (3, 3)), ...] point masses."""
    member_loads: list[tuple[int, float, float, str, int]] = field(default_factory=list)
    """(member, q start, q end, direction, case) per member load."""
    gravity: list[tuple[tuple[float, float, float], int]] = field(default_factory=list)
    """(g, case) per self-weight load case."""
    joint_axes: dict[str, tuple[NDArray[np.float64], ...]] = field(default_factory=dict)
    """joint name -> its unit axes at the undeformed state (revolute, prismatic, cylindrical: (a,);
    universal: (axis1, axis2)), for the large-rotation solve."""
    _members: int = 0

    # ----------------------------------------------------------------- nodes and elements
    def add_node(self, x: float, y: float, z: float, name: str | None = None) -> int:
        """Add a node at (x, y, z), m; returns its index."""
        p = (real(x, "node coordinate x"), real(y, "node coordinate y"), real(z, "node coordinate z"))
        self.nodes.append(p)
        self.node_names.append(name or f"node {len(self.nodes) - 1}")
        return len(self.nodes) - 1

    def _size(self) -> float:
        if not self.nodes:
            return 1.0
        p = np.asarray(self.nodes, dtype=float)
        extent = float(np.max(p.max(axis=0) - p.min(axis=0)))
        return extent if extent > 0 else 1.0

    def _gap(self, a: int, b: int) -> float:
        return float(np.linalg.norm(np.subtract(self.nodes[b], self.nodes[a])))

    def add_beam(self, i: int, j: int, section: SpaceSection, vecxz: ArrayLike | None = None, name: str | None = None,
                 xi: tuple[float, float] = (0.0, 1.0), member: int | None = None) -> int:
        """Add one beam element i -> j; ``vecxz`` (global) lies in its local x-z plane (OpenSees'
        geomTransf convention: local y = vecxz x x, z = x x y).  ``vecxz`` may be left out only
        for a section with Iy = Iz (then global z, or global x for a member along z).  ``xi`` is
        the range of the section laws the element covers, ``member`` the member it belongs to
        (a new one by default); :meth:`add_member` sets both."""
        label = name or f"beam {len(self.beams)}"
        i, j = self._check_node(i), self._check_node(j)
        if not isinstance(section, SpaceSection):
            raise ModelError(f"{label}: section must be a fem.SpaceSection, got {_shown(section)}")
        length = self._gap(i, j)
        if not length > 0:
            raise ModelError(f"{label}: {self.node_label(i)} and {self.node_label(j)} coincide (zero length)")
        if length < MIN_RELATIVE_LENGTH * self._size():
            raise ModelError(f"{label}: its length {length:.3g} m is below {MIN_RELATIVE_LENGTH:g} of the model's size "
                             f"({self._size():.3g} m): merge the nodes, or join them by a rigid link or a joint")
        axis = np.subtract(self.nodes[j], self.nodes[i]) / length
        if vecxz is None:
            if not section.symmetric:
                raise ModelError(f"{label}: vecxz is needed (its section has Iy != Iz, so the orientation of its "
                                 "local axes matters): give a vector in the member's local x-z plane")
            vecxz = (1.0, 0.0, 0.0) if abs(axis[2]) > 0.9 else (0.0, 0.0, 1.0)
        v = vector3(vecxz, f"{label}: vecxz")
        sine = float(np.linalg.norm(np.cross(v, axis))) / float(np.linalg.norm(v))
        if not sine > MIN_VECXZ_SINE:
            raise ModelError(f"{label}: vecxz = {tuple(float(c) for c in v)} is parallel to the member (from "
                             f"{self.node_label(i)} to {self.node_label(j)}), so it fixes no local x-z plane: give a "
                             "vector across the member")
        xi = (real(xi[0], f"{label}: xi start"), real(xi[1], f"{label}: xi end"))
        for law in ("A", "Iy", "Iz", "J", "Asy", "Asz"):  # a linear law that vanishes on the element diverges
            values = getattr(section, law)
            if values is None or callable(values) or np.size(values) != 2:
                continue
            values = np.asarray(values, dtype=float)
            at = (1.0 - np.asarray(xi)) * values[0] + np.asarray(xi) * values[1]
            if np.any(at <= 0):
                raise ModelError(f"{label}: its section's {law} law reaches zero at the member's "
                                 f"{'first' if at[0] <= 0 else 'last'} end, so its flexibility integral diverges there; "
                                 "give that end a small positive value")
        if member is None:
            member, self._members = self._members, self._members + 1
        else:   # an element of a member numbered by the caller: the member exists from now on
            member = whole(member, f"{label}: member")
            self._members = max(self._members, member + 1)
        self.beams.append((i, j, self._section_index(section), xi[0], xi[1], member))
        self.beam_vecxz.append(tuple(float(c) for c in v))
        self.beam_names.append(label)
        return len(self.beams) - 1

    def add_member(self, i: int, j: int, section: SpaceSection, n_elements: int = 1, vecxz: ArrayLike | None = None,
                   name: str | None = None) -> list[int]:
        """A straight member i -> j meshed into ``n_elements`` beams sharing ``vecxz``; the section
        laws run over the whole member (xi = 0 at i, 1 at j).  Returns its node indices, i to j."""
        i, j = self._check_node(i), self._check_node(j)
        n = whole(n_elements, "n_elements", minimum=1)
        if n > MAX_ELEMENTS_PER_MEMBER:
            raise ModelError(f"n_elements = {n:,} is above {MAX_ELEMENTS_PER_MEMBER:,} per member")
        label = name or f"member {self._members}"
        p0, p1 = np.array(self.nodes[i]), np.array(self.nodes[j])
        first = len(self.nodes)
        chain = [i] + [self.add_node(*(p0 + (p1 - p0) * k / n), name=f"{label} node {k}") for k in range(1, n)] + [j]
        member = self._members
        try:
            for k in range(n):
                self.add_beam(chain[k], chain[k + 1], section, vecxz, name=f"{label} element {k}",
                              xi=(k / n, (k + 1) / n), member=member)
        except ModelError:  # nothing half-built
            del self.nodes[first:], self.node_names[first:]
            keep = [b[5] != member for b in self.beams]
            self.beams[:] = [b for b, ok in zip(self.beams, keep) if ok]
            self.beam_vecxz[:] = [v for v, ok in zip(self.beam_vecxz, keep) if ok]
            self.beam_names[:] = [v for v, ok in zip(self.beam_names, keep) if ok]
            self._members = member
            raise
        return chain

    @property
    def n_members(self) -> int:
        return self._members

    # -------------------------------------------------------------- springs and bushings
    def _ends(self, i, j) -> tuple[int, int]:
        i = self._check_node(i)
        return i, (-1 if j is None else self._check_node(j))

    def _spring_input(self, i, j, k, vector, label: str, what: str):
        """(label, i, j, k, unit vector) of a spring, each checked by name."""
        i, j = self._ends(i, j)
        k = real(k, f"{label}: stiffness", positive=True)
        check_spring_scale(k, label)
        d = vector3(vector, f"{label}: {what}")
        return label, i, j, k, d / np.linalg.norm(d)

    def _link(self, i: int, j: int, K6: NDArray, kind: tuple, label: str) -> int:
        self.links.append((i, j, K6))
        self.link_kinds.append(kind)
        self.link_names.append(label)
        return len(self.links) - 1

    def add_spring(self, i: int, j: int | None, k: float, direction: ArrayLike, name: str | None = None) -> int:
        """A translational spring of stiffness ``k`` (N/m) along ``direction`` between nodes i and
        j (j None: to the ground).  Between distinct nodes it must act along the line joining
        them (else its force would be a couple nobody carries)."""
        label, i, j, k, d = self._spring_input(i, j, k, direction, name or f"spring {len(self.links)}", "direction")
        if j >= 0 and self._gap(i, j) > 1e-12 * self._size():
            gap = np.subtract(self.nodes[j], self.nodes[i]) / self._gap(i, j)
            sine = float(np.linalg.norm(np.cross(d, gap)))
            if sine > 1e-9:
                raise ModelError(f"{label}: direction {tuple(round(float(v), 6) for v in d)} is not along the line "
                                 f"from {self.node_label(i)} to {self.node_label(j)} "
                                 f"({np.degrees(np.arcsin(min(sine, 1.0))):.3g} deg off): a spring between distinct "
                                 "nodes acts along the line that joins them")
        K6 = np.zeros((6, 6))
        K6[:3, :3] = k * np.outer(d, d)
        return self._link(i, j, K6, ("spring", float(k), tuple(d)), label)

    def add_rotational_spring(self, i: int, j: int | None, k: float, axis: ArrayLike, name: str | None = None) -> int:
        """A rotational spring of stiffness ``k`` (N m/rad) about ``axis`` between the rotations of
        nodes i and j (j None: to the ground)."""
        label, i, j, k, a = self._spring_input(i, j, k, axis, name or f"rotational spring {len(self.links)}", "axis")
        K6 = np.zeros((6, 6))
        K6[3:, 3:] = k * np.outer(a, a)
        return self._link(i, j, K6, ("rotational_spring", float(k), tuple(a)), label)

    def add_bushing(self, i: int, j: int | None, K6: ArrayLike, name: str | None = None) -> int:
        """A joint stiffness ``K6`` (6x6, symmetric positive semi-definite, on (ux..rz) of
        u_j - u_i in global axes; N/m, N/rad, N m/rad) between coincident nodes i and j (j None:
        to the ground) -- a bearing, a flexure, a joint's compliance."""
        label = name or f"bushing {len(self.links)}"
        i, j = self._ends(i, j)
        try:
            K = np.array(K6, dtype=float)
        except (TypeError, ValueError):
            raise ModelError(f"{label}: K6 must be a 6x6 array of numbers, got {_shown(K6)}") from None
        if K.shape != (6, 6) or not np.all(np.isfinite(K)):
            raise ModelError(f"{label}: K6 must be a finite 6x6 array, got shape {K.shape}")
        top = float(np.max(np.abs(K)))
        if not top > 0:
            raise ModelError(f"{label}: K6 is all zero")
        asym = float(np.max(np.abs(K - K.T)))
        if asym > SYMMETRY_TOL * top:
            raise ModelError(f"{label}: K6 is not symmetric (max |K6 - K6^T| = {asym:.3g}, {asym / top:.3g} of its "
                             "largest entry)")
        K = 0.5 * (K + K.T)
        d = np.sqrt(np.where(np.diag(K) > 0, np.diag(K), 1.0))
        lowest = float(np.linalg.eigvalsh(K / d[:, None] / d[None, :])[0])
        if lowest < -1e-12 or np.any(np.diag(K) < 0):
            raise ModelError(f"{label}: K6 is not positive semi-definite (its diagonally scaled form has the "
                             f"eigenvalue {lowest:.3g}): a joint stiffness stores energy in every motion")
        for v in np.diag(K)[np.diag(K) > 0]:
            check_spring_scale(float(v), label)
        if j >= 0 and self._gap(i, j) > COINCIDENT_TOL * max(1.0, self._size()):
            raise ModelError(f"{label}: {self.node_label(i)} and {self.node_label(j)} must coincide (they are "
                             f"{self._gap(i, j):.3g} m apart): a 6x6 joint stiffness joins coincident nodes")
        return self._link(i, j, K, ("bushing", float("nan"), None), label)

    # ---------------------------------------------------------------------- constraints
    def _check_coincident(self, a: int, b: int, label: str) -> None:
        gap = self._gap(a, b)
        if gap > COINCIDENT_TOL * max(1.0, self._size()):
            raise ModelError(f"{label}: {self.node_label(a)} and {self.node_label(b)} must coincide (they are "
                             f"{gap:.3g} m apart)")

    def rigid_link(self, master: int, slave: int, name: str | None = None) -> str:
        """``slave`` follows the rigid-body motion of ``master`` (offset from the coordinates)."""
        label = name or f"rigid link {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        offset = np.subtract(self.nodes[slave], self.nodes[master])
        return self._add(label, "rigid_link", [master, slave], cons.rigid_link_equations(master, slave, offset))

    def spherical(self, master: int, slave: int, name: str | None = None) -> str:
        """A ball joint between coincident nodes: translations shared, rotations free."""
        label = name or f"spherical {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        return self._add(label, "spherical", [master, slave], cons.shared_equations(master, slave, range(3)))

    def revolute(self, master: int, slave: int, axis: ArrayLike, name: str | None = None) -> str:
        """A hinge between coincident nodes: translations shared, rotations shared but about ``axis``."""
        label = name or f"revolute {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        a = vector3(axis, f"{label}: axis")
        eqs = cons.shared_equations(master, slave, range(3)) + cons.along_axis_equations(
            master, slave, a / np.linalg.norm(a), 3)
        name = self._add(label, "revolute", [master, slave], eqs)
        self.joint_axes[label] = (a / np.linalg.norm(a),)
        return name

    def prismatic(self, master: int, slave: int, direction: ArrayLike, name: str | None = None) -> str:
        """A slider between coincident nodes: free to translate along ``direction``, the other
        translations and all rotations shared."""
        label = name or f"prismatic {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        d = vector3(direction, f"{label}: direction")
        eqs = cons.along_axis_equations(master, slave, d / np.linalg.norm(d), 0) + cons.shared_equations(
            master, slave, range(3, 6))
        name = self._add(label, "prismatic", [master, slave], eqs)
        self.joint_axes[label] = (d / np.linalg.norm(d),)
        return name

    def cylindrical(self, master: int, slave: int, axis: ArrayLike, name: str | None = None) -> str:
        """A cylindrical joint between coincident nodes: free to slide along and turn about
        ``axis``, the other relative motions held."""
        label = name or f"cylindrical {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        a = vector3(axis, f"{label}: axis")
        a = a / np.linalg.norm(a)
        eqs = cons.along_axis_equations(master, slave, a, 0) + cons.along_axis_equations(master, slave, a, 3)
        name = self._add(label, "cylindrical", [master, slave], eqs)
        self.joint_axes[label] = (a,)
        return name

    def universal(self, master: int, slave: int, axis1: ArrayLike, axis2: ArrayLike, name: str | None = None) -> str:
        """A universal (Cardan) joint between coincident nodes: translations shared, free to turn
        about the orthogonal ``axis1`` and ``axis2``, no relative rotation about axis1 x axis2."""
        label = name or f"universal {len(self.constraints)}"
        master, slave = self._pair(master, slave, label)
        self._check_coincident(master, slave, label)
        a1, a2 = vector3(axis1, f"{label}: axis1"), vector3(axis2, f"{label}: axis2")
        a1, a2 = a1 / np.linalg.norm(a1), a2 / np.linalg.norm(a2)
        cosine = float(a1 @ a2)
        if abs(cosine) > ORTHOGONAL_TOL:
            raise ModelError(f"{label}: axis1 {tuple(float(c) for c in a1)} and axis2 {tuple(float(c) for c in a2)} "
                             f"are not orthogonal ({np.degrees(np.arccos(np.clip(cosine, -1, 1))):.6g} deg apart): a "
                             "universal joint's two axes cross at a right angle")
        eqs = cons.shared_equations(master, slave, range(3)) + cons.across_normal_equations(
            master, slave, np.cross(a1, a2), 3)
        name = self._add(label, "universal", [master, slave], eqs)
        self.joint_axes[label] = (a1, a2)
        return name

    # --------------------------------------------------------------------------- loads
    def add_load(self, node: int, fx: float = 0.0, fy: float = 0.0, fz: float = 0.0, mx: float = 0.0,
                 my: float = 0.0, mz: float = 0.0, case: int = 0) -> None:
        """Add a nodal force (N) and moment (N m), global axes, to load case ``case``."""
        node = self._check_node(node)
        case = self._case(case)
        f = np.array([real(v, n) for v, n in zip((fx, fy, fz, mx, my, mz), ("fx", "fy", "fz", "mx", "my", "mz"))])
        loads = self.loads.setdefault(case, {})
        loads[node] = loads.get(node, np.zeros(6)) + f

    def add_member_load(self, member: int, q, direction: str = "local_z", case: int = 0) -> None:
        """A distributed load on ``member``, N per m of member length: ``q`` a number (uniform) or
        ``(start, end)`` (linear from the member's first node to its last), along ``direction``
        (:data:`fem.space.loads.DIRECTIONS`: "local_x|y|z" or "global_x|y|z").  Exact on
        tapered and Timoshenko members (fixed-end forces by the force method); the stress
        resultants include it between the nodes."""
        from .loads import DIRECTIONS

        self._member_load(member, q, direction, case, DIRECTIONS)

    def add_gravity(self, g: ArrayLike = (0.0, 0.0, -9.81), case: int | None = None) -> int:
        """Self-weight of every beam whose section has a density (rho A g per length) and of the
        point masses (:meth:`add_mass`, m g) as load case ``case`` (default: a new one after the
        highest used); returns the case.  ``g`` (m/s^2) in global axes."""
        g = tuple(float(v) for v in vector3(g, "add_gravity: g", nonzero=False))
        if case is None:
            case = self.n_cases() if (self.loads or self.member_loads or self.gravity) else 0
        case = self._case(case)
        self.gravity.append((g, case))
        return case

    def n_cases(self) -> int:
        """Load cases in use (nodal loads, member loads, gravity), 0..max."""
        used = [max(self.loads, default=0)] + [c for *_, c in self.member_loads] + [c for _, c in self.gravity]
        return max(used) + 1

    def release(self, beam: int, end: str = "j", dofs: Sequence[str] = ("ry", "rz")) -> None:
        """Release the local rotations ``dofs`` ("rx": the twist, "ry", "rz": bending) at end "i"
        or "j" of beam element ``beam``: a hinge about those local axes, exact by static
        condensation (:mod:`fem.space.releases`), no extra node.  Both bending rotations at
        both ends and the twist at one: an axial bar.  A node that only released ends meet has
        rotations nothing holds: fix them (the verdict names them otherwise)."""
        from .releases import RELEASE_DOFS

        if isinstance(beam, (bool, np.bool_)) or not (isinstance(beam, (int, np.integer)) and 0 <= beam < len(self.beams)):
            raise ModelError(f"release: beam {str(beam)[:40]} does not exist (the model has {len(self.beams)} beams)")
        if end not in ("i", "j"):
            raise ModelError(f"release: end must be 'i' or 'j', got {_shown(end)}")
        dofs = (dofs,) if isinstance(dofs, str) else tuple(dofs)
        bad = [d for d in dofs if d not in RELEASE_DOFS]
        if bad or not dofs:
            raise ModelError(f"release: dofs must be some of {', '.join(RELEASE_DOFS)} (local rotations), got {dofs!r}")
        by_dof = self.releases.setdefault(int(beam), {})
        for d in dofs:
            by_dof[d] = by_dof.get(d, 0) | (1 if end == "i" else 2)

    def add_mass(self, node: int, m: float, J: ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """A point mass at ``node``: ``m`` (kg) on its translations and the inertia ``J`` (kg m^2,
        global axes) on its rotations -- (Jxx, Jyy, Jzz) or a symmetric positive semi-definite
        3x3 tensor; added to any mass already there."""
        node = self._check_node(node)
        m = real(m, "add_mass: m", nonnegative=True)
        try:
            J = np.array(J, dtype=float)
        except (TypeError, ValueError):
            raise ModelError(f"add_mass: J must be (Jxx, Jyy, Jzz) or a 3x3 tensor, got {_shown(J)}") from None
        if J.shape == (3,):
            J = np.diag(J)
        if J.shape != (3, 3) or not np.all(np.isfinite(J)):
            raise ModelError(f"add_mass: J must be finite (Jxx, Jyy, Jzz) or a 3x3 tensor, got shape {J.shape}")
        if np.abs(J - J.T).max() > 1e-12 * max(np.abs(J).max(), 1e-300) or np.linalg.eigvalsh(0.5 * (J + J.T))[0] < \
                -1e-12 * max(np.abs(J).max(), 1e-300):
            raise ModelError(f"add_mass: J must be symmetric positive semi-definite, got {J.tolist()}")
        self.masses.setdefault(node, []).append((m, 0.5 * (J + J.T)))

    def modal(self, n_modes: int = 6, mass: str = "consistent", rotary_inertia: bool = False, clip: bool = False):
        """The lowest ``n_modes`` natural frequencies and mode shapes; see :func:`fem.space.modal.modal`."""
        from .modal import modal

        return modal(self, n_modes, mass=mass, rotary_inertia=rotary_inertia, clip=clip)

    def _solve(self, loads: NDArray | None, check: bool):
        """The linear solve of :meth:`solve`: :func:`fem.space.solution.solve`."""
        from .solution import solve

        return solve(self, loads, check=check)

    def solve_nonlinear(self, case: int = 0, steps: int = 10, tol: float = 1.0e-10, **options):
        """The geometrically exact static solution of load case ``case`` (co-rotational beams,
        finite rotations, Newton with ``steps`` load increments); see
        :func:`fem.space.nonlinear.solve_nonlinear` (options ``max_iter``, ``max_halvings``,
        ``on_failure``, ``local``)."""
        from .nonlinear import solve_nonlinear

        return solve_nonlinear(self, case, steps, tol, **options)

    def dimension(self):
        """The space solver's pieces for buckling and the second-order solve (:mod:`fem.dimension`)."""
        from .buckling import space

        return space()

    def fix(self, node: int, dofs: Sequence[str] | None = None, values: Sequence[float] | None = None,
            name: str | None = None) -> str:
        """Prescribe DOFs of ``node`` ("ux", "uy", "uz", "rx", "ry", "rz"; all by default) to
        ``values`` (0; m and rad)."""
        return super().fix(node, dofs, values, name)
