"""The loaded-mode stiffness of a Delta (P-Pa: linear Delta, Orthoglide; R-Pa: rotary Delta)
under the forces the case's wrench puts in its parallelograms' rods (read
:mod:`analytic.spatial.lower.loaded` first: the same model, on legs with two rods).

Each rod runs from a universal joint on its proximal cross-bar's end Q_j = M_k -/+ h_k (the
joint holds only the rod's spin) to a spherical joint at D_j = A_k -/+ h_k on the platform, so
the platform meets the legs in six pure forces: by statics alone (six equations, six rods),
sum_j N_j w(-v_j at D_j) = -W with v_j the rod's unit from Q_j to D_j and N_j its tension; the
rod pulls the platform with g_j = -N_j v_j.  The tangent is

    K(F) = sum_k J_k^T H_k J_k + sum_j [(g_j . r_j) I - (g_j r_j^T + r_j g_j^T) / 2]  (rotations),

J_k (6, 6) taking the platform's twist to the motions of a leg's two points D_a, D_b, r_j =
D_j - P, and H_k (6 x 6) the leg's stiffness at (D_a, D_b) with its coordinates condensed:

- the actuated body at M_k: a P-Pa slider (its travel s on the drive's spring along the rail; it
  does not turn), or an R-Pa crank -- its turn phi about the axis on the drive's rotational
  spring, the crank a beam (in segments, its consistent geometric stiffness under its axial force
  N_c = -(g_a + g_b) . c, c from the crank's centre to M_k) or rigid (the lever-arm term of the
  rods' pull about the crank's axis: f = g_a + g_b on the turn, r = M_k - B_k);
- the rigid cross-bar from M_k to Q_j, turning with the crank end under g_j (its lever-arm term
  on the crank end's rotation; nothing on a slider, which does not turn);
- each rod's universal joint (two turns about the parallelogram's normal n and u x n), the rod a
  beam in segments with its consistent geometric stiffness under N_j (as a rod between a
  universal and a spherical joint carries only its axial force, the string stiffness N_j / l
  across it), its spherical end's turns free.

The FE frame's (:mod:`compare.models.lower_frame_build`) parts one by one, so the assumptions
are those of :mod:`analytic.spatial.lower.loaded`.  Rigid rods (a loop of rigid parts) are
refused: ValueError.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..links import link_compliance
from ..screws import twist_transform
from .delta import DeltaConfiguration
from .legs import unit
from ..loaded import _skew
from .loaded import _lever, bar_geometric, segments


class _Leg:
    """The stiffness (n, m, m) of one leg's coordinates, grown as its parts are added."""

    def __init__(self, n: int):
        self.n, self.m, self.K = n, 0, np.zeros((n, 0, 0))

    def coords(self, count: int) -> slice:
        grown = np.zeros((self.n, self.m + count, self.m + count))
        grown[:, :self.m, :self.m] = self.K
        self.K, self.m = grown, self.m + count
        return slice(self.m - count, self.m)

    def pad(self, B: NDArray) -> NDArray:
        """``B`` (n, 6, m') padded with zero columns to the current m."""
        return np.concatenate([B, np.zeros((self.n, B.shape[1], self.m - B.shape[2]))], axis=2)

    def node(self) -> NDArray:
        """A free node: six new coordinates; its twist map (n, 6, m)."""
        where = self.coords(6)
        B = np.zeros((self.n, 6, self.m))
        B[:, :, where] = np.eye(6)
        return B

    def add(self, B: NDArray, K: NDArray) -> None:
        B = self.pad(B)
        self.K += np.swapaxes(B, 1, 2) @ K @ B

    def member(self, start: NDArray, bar, X0: NDArray, X1: NDArray, vecxz, N: NDArray, elements: int) -> NDArray:
        """A beam member from the node of twist map ``start`` at X0 to a new node at X1, in
        ``elements`` segments (linear closed-form stiffness and consistent K_G under ``N``);
        returns the end node's twist map."""
        L = np.linalg.norm(X1 - X0, axis=1)
        for j, (part, phi_y, phi_z) in enumerate(segments(bar, elements)):
            Y0, Y1 = X0 + (j / elements) * (X1 - X0), X0 + ((j + 1) / elements) * (X1 - X0)
            end = self.node()
            start = self.pad(start)
            D = end - twist_transform(Y1 - Y0) @ start
            self.add(D, np.linalg.inv(link_compliance(part, Y0, Y1, vecxz, Y1)))
            seg = (L / elements) ** 2
            self.add(np.concatenate([start, end], axis=1), bar_geometric(Y0, Y1, vecxz, N, phi_y / seg, phi_z / seg))
            start = end
        return start

    def lever(self, B: NDArray, f: NDArray, r: NDArray) -> None:
        """The lever-arm term of a rigid link from the node of twist map ``B`` under the force
        ``f`` it exerts on its far end, ``r`` = far end - node."""
        self.add(B[:, 3:], -_lever(f, r))

    def condensed(self, keep: list[int]) -> NDArray:
        K = 0.5 * (self.K + np.swapaxes(self.K, 1, 2))
        keep = np.asarray(keep)
        rest = np.setdiff1d(np.arange(self.m), keep)
        Kkr = K[:, keep][:, :, rest]
        return K[:, keep][:, :, keep] - Kkr @ np.linalg.solve(K[:, rest][:, :, rest], np.swapaxes(Kkr, 1, 2))


def rod_points(config: DeltaConfiguration) -> tuple[NDArray, NDArray]:
    """(Q (n, 6, 3), D (n, 6, 3)): the rods' proximal and distal ends, leg by leg (a, b)."""
    Q, D = [], []
    for k, leg in enumerate(config.machine.legs):
        A, M = config.points[f"leg{k}.platform"].astype(float), config.points[f"leg{k}.proximal"].astype(float)
        h = np.asarray(leg.half_bar, dtype=float)
        for s in (-1.0, 1.0):
            Q.append(M + s * h)
            D.append(A + s * h)
    return np.stack(Q, axis=1), np.stack(D, axis=1)


def rod_tensions(config: DeltaConfiguration, wrench: NDArray) -> NDArray[np.float64]:
    """(n, 6) the rods' tensions N_j (N) that balance ``wrench`` (6,) or (n, 6) at P."""
    Q, D = rod_points(config)
    P = config.points["P"].astype(float)
    v = unit(D - Q)
    A = np.concatenate([-v, np.cross(D - P[:, None], -v)], axis=2)  # (n, 6 rods, 6)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (len(P), 6))
    return np.linalg.solve(np.swapaxes(A, 1, 2), -W[:, :, None])[:, :, 0]


def _leg_hessian(config: DeltaConfiguration, k: int, g: NDArray, elements: int) -> NDArray:
    leg, n = config.machine.legs[k], len(config.poses)
    A, M = config.points[f"leg{k}.platform"].astype(float), config.points[f"leg{k}.proximal"].astype(float)
    h = np.asarray(leg.half_bar, dtype=float)
    u = unit(A - M)
    normal = unit(np.cross(h, u))
    chain = _Leg(n)
    body = np.zeros((n, 6, 0))
    if leg.kind == "P-Pa":
        if leg.drive is not None:
            where = chain.coords(1)
            chain.K[:, where.start, where.start] += leg.drive.stiffness
            body = np.zeros((n, 6, chain.m))
            body[:, :3, where.start] = np.asarray(leg.rail, dtype=float)
    else:
        B, a = config.points[f"leg{k}.base"].astype(float), np.asarray(leg.axis, dtype=float)
        root = np.zeros((n, 6, 0))
        if leg.drive is not None:
            where = chain.coords(1)
            chain.K[:, where.start, where.start] += leg.drive.stiffness
            root = np.zeros((n, 6, chain.m))
            root[:, 3:, where.start] = a
        pull = g[:, 0] + g[:, 1]  # what the rods' cross-bars pass to the crank's end
        if leg.crank is None:
            body = twist_transform(M - B) @ root
            chain.lever(root, pull, M - B)
        else:
            N_c = -np.sum(pull * unit(M - B), axis=1)
            body = chain.member(root, leg.crank, B, M, a, N_c, elements)
    keep = []
    for j, s in enumerate((-1.0, 1.0)):
        Q, D = M + s * h, A + s * h
        if leg.kind == "R-Pa":
            chain.lever(chain.pad(body), g[:, j], Q - M)
        cross = chain.pad(twist_transform(Q - M) @ body)
        turns = chain.coords(2)
        start = chain.pad(cross)
        start[:, 3:, turns.start] = normal
        start[:, 3:, turns.start + 1] = np.cross(u, normal)
        N = -np.sum(g[:, j] * unit(D - Q), axis=1)
        end = chain.member(start, leg.bars[j], Q, D, normal, N, elements)
        keep += [int(np.flatnonzero(end[0, i])[0]) for i in range(3)]
    return chain.condensed(keep)


def delta_loaded_stiffness(config: DeltaConfiguration, wrench: NDArray, elements: int = 1) -> dict[str, NDArray]:
    """The Delta's loaded state under ``wrench`` (6,) or (n, 6) at P: "stiffness" (n, 6, 6) K(F)
    (module docstring), "forces" (n, 6, 3) the rods' forces on the platform at D_j, "axial" (n, 6)
    the rods' tensions (N; leg by leg, rods a, b); the rods and the crank in ``elements``
    segments.  Raises ValueError for rigid rods."""
    for k, leg in enumerate(config.machine.legs):
        if leg.bars is None:
            raise ValueError(f"legs[{k}]: rigid rods close a rigid loop: the loaded model needs the rods' sections")
    Q, D = rod_points(config)
    N = rod_tensions(config, wrench)
    g = -N[:, :, None] * unit(D - Q)
    n = len(config.poses)
    K = np.zeros((n, 6, 6))
    P = config.points["P"].astype(float)
    for k in range(3):
        Hk = _leg_hessian(config, k, g[:, 2 * k:2 * k + 2], elements)
        J = np.zeros((n, 6, 6))
        for j in range(2):
            r = D[:, 2 * k + j] - P
            J[:, 3 * j:3 * j + 3, :3] = np.eye(3)
            J[:, 3 * j:3 * j + 3, 3:] = -_skew(r)
        K += np.swapaxes(J, 1, 2) @ Hk @ J
    for j in range(6):
        K[:, 3:, 3:] += _lever(g[:, j], D[:, j] - P)
    return {"stiffness": K, "forces": g, "axial": N}
