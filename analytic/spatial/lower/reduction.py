"""A rigid platform on legs some of whose directions are rigid: the machine's 6x6 compliance at
P with those directions kept as rigid (compliance 0) instead of refused, a mechanism named by
its free DOFs, and the blocks of K in the actuated and the constrained directions.

Per leg (:class:`~analytic.spatial.chains.Chain`), with N a basis of the wrenches its passive
joints cannot move and M = N^T C_c N (:mod:`analytic.spatial.chains`), M = V diag(w) V^T: the
wrenches N V_j of w_j <= RIGID_RTOL max(w) the leg carries with no yield (a rigid bar, a rigid
parallelogram's couple), the others with the finite stiffness

    K_f = N V_f diag(1 / w_f) V_f^T N^T.

The machine: W_r the rigid wrenches of all legs at P, T (6, r) a basis of the twists they do no
work on (W_r^T T = 0), K_T = T^T (sum K_f) T, and

    C = T K_T^-1 T^T   (compliance 0 along every rigid wrench: W_r^T C = 0).

With no rigid wrench, T = I and C = K^-1.  Where K_T is singular the platform moves freely: a
:class:`MechanismError` names those DOFs.  (The rigid-link limit of a lower-mobility machine:
its legs hold the constrained directions rigidly, the drives the actuated ones -- Pashkevich,
Chablat, Wenger, Mech. Mach. Theory 44 (2009) 966-982, sec. 4.)

The directions (:func:`direction_blocks`): with W = [W_a, W_c] (6, 6) the unit wrenches the drives
carry (a 3-PRS's bar forces, a Delta's parallelogram pulls) and those the legs' constraints carry
with the drives free (a 3-PRS's forces along its revolute axes, a Delta's parallelogram couples),
both at P, the leg coordinates s = W^T t of a platform twist t (the work-conjugates of those
wrenches) give

    C_s = W^T C W   and   K_s = W^-1 K W^-T = C_s^-1,

their upper-left 3x3 block the actuated directions, the lower-right the constrained ones; the
twists T_s = W^-T (columns: a unit of one leg coordinate, the others 0) are those directions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..chains import RIGID_RTOL, Chain, _points, constraint_bases
from ..screws import twist_transform

DOF_NAMES = ("dx", "dy", "dz", "rx", "ry", "rz")
MECHANISM_RTOL = 1e-10
"""Eigenvalues of K_T (scaled) below this times the largest: a free motion of the platform."""
RANK_RTOL = 1e-9
"""Singular values of the rigid wrenches (scaled) below this times the largest count as zero."""


class MechanismError(ValueError):
    """The platform moves freely at a pose: ``free`` the DOF names its free twists span,
    ``pose`` the first such pose."""

    def __init__(self, message: str, pose: int, free: tuple[str, ...]):
        super().__init__(message)
        self.pose, self.free = pose, free


@dataclass(frozen=True)
class ReducedStiffness:
    """The machine at n poses, reference point P (ground axes).

    Attributes
    ----------
    compliance : (n, 6, 6)   C, m/N, rad/(N m); 0 along the rigid wrenches
    motion : (n, 6, r)       T: a basis of the twists the rigid parts allow (r = 6: none rigid)
    stiffness : (n, r, r)    K_T = T^T K_f T in that basis
    rigid : (n, 6, 6 - r)    an orthonormal (scaled) basis of the rigid wrenches, N and N m
    """

    compliance: NDArray
    motion: NDArray
    stiffness: NDArray
    rigid: NDArray

    @property
    def is_rigid(self) -> bool:
        """True where some direction is rigid (its stiffness infinite)."""
        return self.rigid.shape[2] > 0


def _scale(length: float) -> NDArray:
    return np.array([length] * 3 + [1.0] * 3)


def split_leg(chain: Chain, at: NDArray, length: float = 1.0) -> tuple[NDArray, NDArray]:
    """(K_f (n, 6, 6), rigid wrenches (n, 6, k)) of one leg at ``at`` (n, 3): reduced at its
    ``end`` and moved to ``at``.  Raises ValueError where the count k changes between poses."""
    end = at if chain.end is None else _points(chain.end, len(at))
    C, J = chain.compliance(end), chain.twists(end)
    K, groups = np.zeros_like(C), []
    for poses, N in constraint_bases(J, length):
        if poses.size == 0:
            continue
        Nt = np.swapaxes(N, 1, 2)
        M = Nt @ C[poses] @ N
        w, V = np.linalg.eigh(0.5 * (M + np.swapaxes(M, 1, 2)))
        rigid = w <= RIGID_RTOL * np.abs(w[:, -1:]) if w.shape[1] else np.zeros_like(w, dtype=bool)
        inverse = np.where(rigid, 0.0, 1.0 / np.where(rigid, 1.0, w))
        NV = N @ V
        K[poses] = NV @ (inverse[:, :, None] * np.swapaxes(NV, 1, 2))
        groups.append((poses, NV, rigid.sum(axis=1)))
    counts = np.concatenate([c for _, _, c in groups])
    if counts.size and np.any(counts != counts[0]):
        raise ValueError(f"{chain.name or 'a leg'}: the number of its rigid directions changes between the poses "
                         f"({sorted(set(counts.tolist()))}): evaluate them apart")
    k = int(counts[0]) if counts.size else 0
    W = np.zeros((len(at), 6, k))
    for poses, NV, _ in groups:
        W[poses] = NV[:, :, :k]  # eigh sorts w ascending: the rigid ones first
    if chain.end is None:
        return K, W
    T = twist_transform(end - at)  # moved from E to at: K_at = T(E - at)^T K T(E - at), w_at = T(E - at)^T w_E
    Tt = np.swapaxes(T, 1, 2)
    return Tt @ K @ T, Tt @ W


def free_names(twists: NDArray, length: float = 1.0) -> tuple[str, ...]:
    """The DOFs (dx ... rz, in that order) that parametrize the free twists ``twists`` (6, f): f
    of them, whose rows of the twists are independent -- the rotations where they suffice (a
    translation the rotation drags is the rotation's), else the translations, else the rows
    picked greedily by their norm (lengths over ``length``)."""
    scaled = twists / _scale(length)[:, None]
    f = scaled.shape[1]
    for rows in ((3, 4, 5), (0, 1, 2), tuple(range(6))):
        sub = scaled[list(rows)]
        if np.linalg.matrix_rank(sub, tol=RANK_RTOL * max(np.abs(scaled).max(), np.finfo(float).tiny)) == f:
            break
    picked, rest = [], sub.copy()
    for _ in range(f):  # greedy Gram-Schmidt over the rows: the largest remaining, projected out
        i = int(np.argmax(np.linalg.norm(rest, axis=1)))
        picked.append(rows[i])
        v = rest[i] / np.linalg.norm(rest[i])
        rest = rest - np.outer(rest @ v, v)
    return tuple(DOF_NAMES[i] for i in sorted(picked))


def reduce_machine(chains, at: ArrayLike, length: float = 1.0) -> ReducedStiffness:
    """The machine of legs ``chains`` at the tool point ``at`` (n, 3) (module docstring);
    ``length`` m the scale of the moment arms (the platform's size).  Raises
    :class:`MechanismError` naming the free DOFs where the platform moves freely."""
    at = np.atleast_2d(np.asarray(at, dtype=float))
    n = len(at)
    parts = [split_leg(chain, at, length) for chain in chains]
    K = sum((p[0] for p in parts), np.zeros((n, 6, 6)))
    W = np.concatenate([p[1] for p in parts], axis=2)
    D = _scale(length)
    if W.shape[2]:
        U, s, _ = np.linalg.svd(D[:, None] * W, full_matrices=True)  # D W: twists scaled by 1 / D
        rank = np.sum(s > RANK_RTOL * s[:, :1], axis=1)
        if np.any(rank != rank[0]):
            raise ValueError(f"the number of rigid directions changes between the poses ({sorted(set(rank.tolist()))})"
                             ": evaluate them apart")
        r = int(rank[0])
        rigid, T = U[:, :, :r] / D[:, None], D[:, None] * U[:, :, r:]
    else:
        rigid, T = np.zeros((n, 6, 0)), np.broadcast_to(np.eye(6), (n, 6, 6))
    KT = np.swapaxes(T, 1, 2) @ K @ T
    KT = 0.5 * (KT + np.swapaxes(KT, 1, 2))
    if KT.shape[1] == 0:
        return ReducedStiffness(np.zeros((n, 6, 6)), T, KT, rigid)
    w, V = np.linalg.eigh(KT)
    bad = np.flatnonzero(~(w[:, 0] > MECHANISM_RTOL * np.abs(w[:, -1])))
    if bad.size:
        p = int(bad[0])
        free = T[p] @ V[p][:, w[p] <= MECHANISM_RTOL * abs(w[p, -1])]
        names = free_names(free, length)
        raise MechanismError(f"pose #{p}: the platform moves freely ({', '.join(names) or 'a combined twist'}): "
                             "a mechanism, its stiffness there is 0", pose=p, free=names)
    C = T @ np.linalg.solve(KT, np.swapaxes(T, 1, 2))
    return ReducedStiffness(0.5 * (C + np.swapaxes(C, 1, 2)), T, KT, rigid)


def direction_blocks(compliance: ArrayLike, actuation: ArrayLike, constraint: ArrayLike) -> dict[str, NDArray]:
    """The compliance and stiffness in the leg coordinates (module docstring): ``compliance``
    C (n, 6, 6) at P, ``actuation`` W_a (n, 6, k), ``constraint`` W_c (n, 6, 6 - k) unit wrenches
    at P.  Returns "C_s" (n, 6, 6) W^T C W; its blocks "C_actuated" (n, k, k), "C_constrained"
    (n, 6 - k, 6 - k) (0 where the constraints are rigid); "K_actuated" = C_actuated^-1 (N/m,
    the stiffness the drives' directions show with the constraints free to yield as they do);
    "twists" (n, 6, 6) W^-T, the directions (first k: actuated).  NaN where W is singular (a
    parallel or constraint singularity)."""
    C = np.asarray(compliance, dtype=float)
    W = np.concatenate([np.asarray(actuation, dtype=float), np.asarray(constraint, dtype=float)], axis=2)
    k = np.asarray(actuation).shape[2]
    Cs = np.swapaxes(W, 1, 2) @ C @ W
    with np.errstate(invalid="ignore", divide="ignore"):
        Ca = Cs[:, :k, :k]
        wa = np.linalg.eigvalsh(Ca)
        Ka = np.full_like(Ca, np.nan)
        ok = wa[:, 0] > 0
        Ka[ok] = np.linalg.inv(Ca[ok])
        cond = np.linalg.cond(W)
        twists = np.full_like(W, np.nan)
        good = cond < 1e12
        twists[good] = np.swapaxes(np.linalg.inv(W[good]), 1, 2)
    return {"C_s": Cs, "C_actuated": Ca, "C_constrained": Cs[:, k:, k:], "K_actuated": Ka, "twists": twists}
