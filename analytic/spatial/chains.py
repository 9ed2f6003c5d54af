"""A leg as a serial chain of compliant parts and ideal passive joints, reduced to its 6x6
stiffness at the platform (the virtual-joint method), and a machine's stiffness as the sum of
its legs' -- vectorized over n poses.

Twists, wrenches and the moving of a reference point are those of :mod:`analytic.spatial.screws`:
t = (dx, dy, dz, rx, ry, rz) m and rad, w = (fx, fy, fz, mx, my, mz) N and N m, ground axes.

The parts, each with its compliance at the chain's end point E (n, 6, 6):

- :class:`Link` -- a straight beam clamped in the body before it (:mod:`analytic.spatial.links`);
- :class:`DriveSpring` -- an actuated joint held by its drive: a spring of compliance c on the
  joint's own motion, C = c xi xi^T with xi the joint's unit twist at E;
- :class:`Bushing` -- a joint or a housing with its own 6x6 compliance at a point, in its axes.

A rigid offset is a part of no compliance: it enters only through the positions of the parts
after it.  The passive joints (:class:`Joint`: revolute R, prismatic P, universal U = two
revolutes, spherical S = three) each give their unit twists xi_j at E, the columns of J_q.

Under a wrench w at E every part carries w (moved to its own point), so the end twist is
t = C_c w + J_q dq, C_c = sum over the parts of their compliances at E (Pashkevich, Chablat,
Wenger, "Stiffness analysis of overconstrained parallel manipulators", Mech. Mach. Theory 44
(2009) 966-982: K_c = (sum J_i K_i^-1 J_i^T)^-1), and the passive joints carry nothing:
J_q^T w = 0.  So w = N lam with N (6, 6 - rank J_q) a basis of the wrenches the passive joints
cannot move (the null space of J_q^T); N^T t = N^T C_c N lam, and

    K_leg = N (N^T C_c N)^-1 N^T.

That is the virtual-joint reduction of Pashkevich et al. (2009),

    K_leg = K_c - K_c J_q (J_q^T K_c J_q)^-1 J_q^T K_c,   K_c = C_c^-1,

without inverting C_c.  Proof: with J_q of full column rank m (else a basis of its range in its
place) both sides M satisfy M J_q = 0 (N^T J_q = 0; K_c J_q - K_c J_q (..)^-1 J_q^T K_c J_q = 0)
and M C_c N = N (N (N^T C_c N)^-1 N^T C_c N = N; K_c C_c N - K_c J_q (..)^-1 J_q^T N = N, as
J_q^T N = 0), and the 6 columns [J_q, C_c N] are independent (J_q a + C_c N b = 0 gives
N^T C_c N b = 0, so b = 0 and a = 0): M is fixed by its action on them.  The direct form
subtracts two matrices as large as the chain's stiffest part (a bar's axial E A / L beside its
bending 3 E I / L^3, a stiff drive) and needs C_c regular and J_q independent; this one never
forms them, takes a singular C_c (a rigid part) where N^T C_c N stays regular, and dependent
joints (a rod's spin between two spherical joints).  N comes from the SVD of J_q in units that
give twists and wrenches one scale (lengths over ``length``); any basis of that null space gives
the same K_leg (N -> N G, G invertible, leaves it unchanged).

The platform is rigid, so a leg's stiffness can be referred to P directly (E = P) or to its
platform point A and moved (:func:`~analytic.spatial.screws.move_stiffness`): the same K, but
better conditioned the second way (a chain's ``end``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..parts import Drive
from .description import SpaceBar
from .links import link_compliance
from .screws import move_compliance, move_stiffness, prismatic_twist, revolute_twist, turn

RANK_RTOL = 1e-9
"""Singular values of J_q (scaled) below this times the largest count as zero: dependent passive
joints (a rod's spin between two spherical joints)."""
RIGID_RTOL = 64 * np.finfo(float).eps
"""Eigenvalues of N^T C_c N below this times the largest: a wrench no part yields to."""
JOINT_TWISTS = {"R": 1, "P": 1, "U": 2, "S": 3}


class RigidChainError(ValueError):
    """The chain yields to no wrench in some direction its passive joints cannot move (a part
    there is missing or rigid): its stiffness there is infinite.  ``pose``: the first such pose."""

    def __init__(self, message: str, pose: int):
        super().__init__(message)
        self.pose = pose


def _points(v: ArrayLike, n: int) -> NDArray:
    return np.broadcast_to(np.asarray(v, dtype=float), (n, 3))


@dataclass(frozen=True)
class Link:
    """A straight beam link from ``start`` (clamped in the body before it) to ``end``, (n, 3) or
    (3,) m; ``vecxz`` fixes its local z axis (:func:`~analytic.spatial.links.member_axes`)."""

    bar: SpaceBar
    start: ArrayLike
    end: ArrayLike
    vecxz: ArrayLike

    def compliance(self, at: NDArray) -> NDArray:
        return link_compliance(self.bar, _points(self.start, len(at)), _points(self.end, len(at)), self.vecxz, at)


@dataclass(frozen=True)
class DriveSpring:
    """An actuated joint held by its drive: ``drive.kind`` "linear" slides along the unit
    ``axis``, "rotary" turns about it through ``point``; (n, 3) or (3,)."""

    drive: Drive
    axis: ArrayLike
    point: ArrayLike = (0.0, 0.0, 0.0)

    def twist(self, at: NDArray) -> NDArray:
        """(n, 6) the joint's unit twist at ``at``."""
        axis = np.broadcast_to(np.asarray(self.axis, dtype=float), at.shape)
        if self.drive.kind == "linear":
            return prismatic_twist(axis)
        return revolute_twist(_points(self.point, len(at)), axis, at)

    def compliance(self, at: NDArray) -> NDArray:
        xi = self.twist(at)
        return self.drive.compliance * xi[:, :, None] * xi[:, None, :]


@dataclass(frozen=True)
class Bushing:
    """A 6x6 compliance ``matrix`` (6, 6) given at ``point`` in the axes whose columns (in ground
    axes) are ``axes`` ((n, 3, 3) or (3, 3)); :meth:`from_stiffness` for a diagonal stiffness."""

    matrix: ArrayLike
    point: ArrayLike
    axes: ArrayLike = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

    @classmethod
    def from_stiffness(cls, stiffness: ArrayLike, point: ArrayLike, axes: ArrayLike = np.eye(3)) -> "Bushing":
        """A bushing of diagonal stiffness (6,) (N/m, N m/rad; inf: rigid in that direction)."""
        k = np.asarray(stiffness, dtype=float)
        if k.shape != (6,) or np.any(~(k > 0)):
            raise ValueError(f"a bushing's stiffness is 6 values > 0 (inf: rigid), got {k!r}")
        return cls(np.diag(1.0 / k), point, axes)

    def compliance(self, at: NDArray) -> NDArray:
        C = turn(np.broadcast_to(np.asarray(self.matrix, dtype=float), (len(at), 6, 6)), self.axes)
        return move_compliance(C, at - _points(self.point, len(at)))


@dataclass(frozen=True)
class Joint:
    """A passive joint: ``kind`` R or P (one unit ``axes`` row), U (two: the first on the body
    before it, the second on the body after it), S (three independent axes; None: the ground
    axes), (k, 3) or (n, k, 3); ``point`` its centre, (n, 3) or (3,) m (not used by P)."""

    kind: str
    point: ArrayLike = (0.0, 0.0, 0.0)
    axes: ArrayLike | None = None

    def twists(self, at: NDArray) -> NDArray:
        """(n, 6, k): the joint's unit twists at ``at``."""
        if self.kind not in JOINT_TWISTS:
            raise ValueError(f"unknown passive joint {self.kind!r}: use one of {', '.join(JOINT_TWISTS)}")
        k = JOINT_TWISTS[self.kind]
        axes = np.eye(3) if self.axes is None and self.kind == "S" else np.asarray(self.axes, dtype=float)
        if axes.shape[-2:] != (k, 3):
            raise ValueError(f"a joint {self.kind} has {k} axis (k, 3) rows, got shape {axes.shape}")
        axes = np.broadcast_to(axes, (len(at), k, 3))
        if self.kind == "P":
            return np.swapaxes(prismatic_twist(axes), 1, 2)
        centre = _points(self.point, len(at))[:, None, :]
        return np.swapaxes(revolute_twist(centre, axes, at[:, None, :]), 1, 2)


@dataclass(frozen=True)
class Chain:
    """A leg: its compliant ``parts`` (Link, DriveSpring, Bushing, Parallelogram -- a part with
    passive twists of its own) and its passive ``joints`` (Joint), each at its position at the n
    poses; the order does not enter (every part carries the whole end wrench).  ``end`` (n, 3) or (3,): the chain's own end (a leg's platform point),
    where :func:`leg_stiffness` reduces it before moving the stiffness where it is asked for --
    a compliance moved far from its parts is worse conditioned (by ~ (distance / size)^2) than
    the stiffness moved there; None: reduced where asked."""

    parts: tuple
    joints: tuple = ()
    end: ArrayLike | None = None
    name: str = ""

    def compliance(self, at: ArrayLike) -> NDArray:
        """(n, 6, 6) C_c at ``at`` (n, 3): the sum of the parts' compliances there."""
        at = np.atleast_2d(np.asarray(at, dtype=float))
        C = np.zeros((len(at), 6, 6))
        for part in self.parts:
            C += part.compliance(at)
        return C

    def twists(self, at: ArrayLike) -> NDArray:
        """(n, 6, m) J_q at ``at`` (n, 3): the passive joints' unit twists (joint order), then
        those of the parts that move freely in some directions (a parallelogram's)."""
        at = np.atleast_2d(np.asarray(at, dtype=float))
        free = tuple(self.joints) + tuple(part for part in self.parts if hasattr(part, "twists"))
        cols = [joint.twists(at) for joint in free]
        return np.concatenate(cols, axis=2) if cols else np.zeros((len(at), 6, 0))


def constraint_bases(J: NDArray, length: float = 1.0, rtol: float = RANK_RTOL) -> list[tuple[NDArray, NDArray]]:
    """Bases N of the wrenches the passive joints cannot move (J_q^T N = 0), grouped by the rank
    of J_q: [(poses (g,), N (g, 6, 6 - rank)), ...]; J (n, 6, m), ``length`` m the scale of the
    moment arms (twists (d / length, r), wrenches (f length, m))."""
    J = np.asarray(J, dtype=float)
    n, _, m = J.shape
    if m == 0:
        return [(np.arange(n), np.broadcast_to(np.eye(6), (n, 6, 6)))]
    scale = np.array([1.0 / length] * 3 + [1.0] * 3)
    U, s, _ = np.linalg.svd(scale[:, None] * J, full_matrices=True)
    rank = np.sum(s > rtol * np.maximum(s[:, :1], np.finfo(float).tiny), axis=1)
    return [(np.flatnonzero(rank == r), scale[:, None] * U[rank == r][:, :, r:]) for r in np.unique(rank)]


def reduce_passive(C: ArrayLike, J: ArrayLike, length: float = 1.0, rtol: float = RANK_RTOL) -> NDArray:
    """(n, 6, 6) K_leg = N (N^T C N)^-1 N^T of a chain of compliance ``C`` (n, 6, 6) and passive
    joint twists ``J`` (n, 6, m), both at one point (see the module docstring); 0 where the
    passive joints move the end freely in every direction.  Raises :class:`RigidChainError`
    where N^T C N is singular."""
    C = np.asarray(C, dtype=float)
    K = np.zeros_like(C)
    for poses, N in constraint_bases(J, length, rtol):
        if N.shape[2] == 0 or poses.size == 0:
            continue
        Nt = np.swapaxes(N, 1, 2)
        M = Nt @ C[poses] @ N
        M = 0.5 * (M + np.swapaxes(M, 1, 2))
        w = np.linalg.eigvalsh(M)
        bad = np.flatnonzero(~(w[:, 0] > RIGID_RTOL * np.abs(w[:, -1])))
        if bad.size:
            raise RigidChainError(f"pose #{int(poses[bad[0]])}: the chain yields to no wrench in a direction its "
                                  "passive joints cannot move (N^T C N is singular: a part there is rigid or "
                                  "missing), so its stiffness there is infinite", pose=int(poses[bad[0]]))
        X = N @ np.linalg.solve(M, Nt)
        K[poses] = 0.5 * (X + np.swapaxes(X, 1, 2))
    return K


def leg_stiffness(chain: Chain, at: ArrayLike, length: float = 1.0) -> NDArray:
    """(n, 6, 6) the leg's stiffness at ``at`` (n, 3): :func:`reduce_passive` of its chain at its
    ``end`` (or at ``at``), moved to ``at``."""
    at = np.atleast_2d(np.asarray(at, dtype=float))
    end = at if chain.end is None else _points(chain.end, len(at))
    try:
        K = reduce_passive(chain.compliance(end), chain.twists(end), length)
    except RigidChainError as err:
        raise RigidChainError(f"{chain.name}: {err}" if chain.name else str(err), err.pose) from None
    return K if chain.end is None else move_stiffness(K, at - end)


def machine_stiffness(chains, at: ArrayLike, length: float = 1.0) -> NDArray:
    """(n, 6, 6) the stiffness at ``at`` (n, 3) -- the tool point P -- of a rigid platform on the
    legs ``chains``: the sum of the legs' stiffnesses there, N/m, N/rad, N m/rad."""
    at = np.atleast_2d(np.asarray(at, dtype=float))
    return sum((leg_stiffness(chain, at, length) for chain in chains), np.zeros((len(at), 6, 6)))
