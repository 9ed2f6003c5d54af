"""The paper's model at many poses, only the fields asked for, as closed forms over vectors.

For n poses the analysis is a few hundred flops per pose; numpy reaches that speed only when
every quantity is one contiguous vector of poses (structure of arrays) and nothing is computed
that nobody asked for.  :func:`analyze_fields` does the inverse kinematics, the force matrix A
(Eq. 8-9, corrected), B = A^-1 by the adjugate, the row compliances d (Eq. 15-21) and then only
the requested C = B^T diag(d) B, K = A diag(1/d) A^T, dS = C W, F = B W, nut forces and
energies, entry by entry.

The condition number decides two things, the refusal above ``max_condition`` and the second
pass in extended precision above :data:`analytic.precision.REFINE_CONDITION`.  Both use the
Frobenius bound kappa_2 <= ||A||_F ||B||_F <= 3 kappa_2 (3 x 3): a pose below the threshold by
the bound is below it, and only the poses the bound cannot clear get the exact 2-norm value
(:func:`analytic.linalg3.inv3_and_condition`).  Those poses, and any block with a pose out of
reach or refused, go through :func:`analytic.compliance.analyze` itself, so the numbers, the
extended-precision treatment and the error messages are the same as there.  The exact
cond(A) of every pose is computed only when ``condition`` is one of the fields.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .geometry import RobotParameters, characteristic_length
from .linalg3 import _largest_eigenvalue_gram, inv3_and_condition
from .precision import EXTENDED, REFINE_CONDITION

FIELD_SHAPES = {"condition": (), "joint_forces": (3,), "nut_forces": (3,), "compliance": (3, 3),
                "stiffness": (3, 3), "displacement": (3,), "energies": (5,)}
"""The fields :func:`analyze_fields` computes, with their shape per pose."""


def _entries(params: RobotParameters, y: NDArray, z: NDArray, phi: NDArray, branch: str):
    """Reachability, the transmissions t1, t2 (= c1, c2) and the entries of A, one vector each."""
    a, d1, d2, d3, b1, b2 = (float(getattr(params, k)) for k in ("a", "d1", "d2", "d3", "b1", "b2"))
    h1, h2, h3 = float(params.h1), float(params.h2), float(params.h3)
    c, s = np.cos(phi), np.sin(phi)
    run1 = (a - d1) - (y + h1 * c)                       # y_R1 - y_A
    run2 = (y - h2 * c) + (a - d2)                       # y_B - y_R2
    Cy = y - h3 * s
    reachable = (np.abs(run1) < b1) & (np.abs(run2) < b2) & (np.abs(Cy) < a)
    with np.errstate(invalid="ignore"):
        t1 = np.sqrt(b1 * b1 - run1 * run1) * ((1.0 if branch[0] == "+" else -1.0) / b1)
        t2 = np.sqrt(b2 * b2 - run2 * run2) * ((1.0 if branch[1] == "+" else -1.0) / b2)
    uAy, uBy = run1 / b1, -run2 / b2                     # u_A = (R1 - A) / b1, u_B = (R2 - B) / b2
    hc1, hs1, hc2, hs2 = h1 * c, h1 * s, h2 * c, h2 * s
    A = [[-uAy, -uBy, -1.0],
         [-t1, -t2, 0.0],
         [-(hc1 * t1 - hs1 * uAy), -(hs2 * uBy - hc2 * t2), h3 * c]]  # -(corner - P) x u; C_z - P_z
    return reachable, t1, t2, A


def _inverse(A: list) -> tuple[list, NDArray]:
    """B = A^-1 by the adjugate, entries; and det(A)."""
    (a, b, c), (d, e, f), (g, h, i) = A
    adj = [[e * i - f * h, c * h - b * i, b * f - c * e],
           [f * g - d * i, a * i - c * g, c * d - a * f],
           [d * h - e * g, b * g - a * h, a * e - b * d]]
    det = a * adj[0][0] + b * adj[1][0] + c * adj[2][0]
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        return [[adj[r][k] * inv for k in range(3)] for r in range(3)], det


def _frobenius(M: list) -> NDArray:
    return sum(np.square(M[r][k]) for r in range(3) for k in range(3))


def _stack(M: list, n: int) -> NDArray:
    """(3, 3, n) array of entries (scalars broadcast)."""
    out = np.empty((3, 3, n))
    for r in range(3):
        for k in range(3):
            out[r, k] = M[r][k]
    return out


def analyze_fields(params: RobotParameters, poses: NDArray, W: NDArray, branch: str, max_condition: float,
                   fields: tuple[str, ...], out: dict[str, NDArray], start: int, s: NDArray, fallback) -> None:
    """Write the ``fields`` of poses (m, 3) into ``out[name][start:start + m]``.

    ``W`` (m, 3) are the wrenches, ``s`` (5,) the compliances of bar_1, bar_2, motor_1..3
    (:func:`analytic.compliance.component_compliances`); ``fallback(index)`` returns the full
    :class:`analytic.compliance.StiffnessAnalysis` of the poses ``index`` of this block (and
    raises the model's errors), for the poses the closed forms here leave to it.
    """
    m = len(poses)
    y, z, phi = (np.ascontiguousarray(poses[:, k]) for k in range(3))
    reachable, t1, t2, A = _entries(params, y, z, phi, branch)
    if not reachable.all():
        fallback(np.arange(m))  # raises UnreachablePoseError for the first pose out of reach
    B, det = _inverse(A)
    # cond(A) of S A, S = diag(1, 1, 1 / L), as analytic.statics.force_analysis: (S A)^-1 = B S^-1
    length = characteristic_length(params)
    A_s = [A[0], A[1], [entry / length for entry in A[2]]]
    B_s = [[row[0], row[1], row[2] * length] for row in B]
    # which poses the Frobenius bound cannot clear; their exact cond(A) decides
    threshold = min(REFINE_CONDITION, max_condition) if EXTENDED else max_condition
    with np.errstate(over="ignore", invalid="ignore"):
        bound = np.sqrt(_frobenius(A_s) * _frobenius(B_s))
    unsure = np.flatnonzero(~(bound <= threshold))
    refine = np.zeros(0, dtype=int)
    if unsure.size:
        exact = inv3_and_condition(np.moveaxis(_stack(A, m)[..., unsure], -1, 0), length)[1]
        if np.any(~(exact <= max_condition)):
            fallback(np.arange(m))  # raises SingularPoseError naming the first such pose
        refine = unsure[exact > REFINE_CONDITION] if EXTENDED else refine
    d = [s[0] + s[2] * t1 * t1, s[1] + s[3] * t2 * t2, np.full(m, s[4])]
    wanted = set(fields)
    if "condition" in wanted:
        M, M_inv = _stack(A_s, m), _stack(B_s, m)
        with np.errstate(invalid="ignore", over="ignore"):
            cond = np.sqrt(_largest_eigenvalue_gram(M) * _largest_eigenvalue_gram(M_inv))
        out["condition"][start:start + m] = np.where(np.isfinite(det) & (det != 0), cond, np.inf)
    if wanted & {"compliance", "displacement"}:
        C = [[None] * 3 for _ in range(3)]
        for i in range(3):
            for j in range(i, 3):
                C[i][j] = C[j][i] = d[0] * B[0][i] * B[0][j] + d[1] * B[1][i] * B[1][j] + d[2] * B[2][i] * B[2][j]
        if "compliance" in wanted:
            _write(m, out["compliance"], start, C)
        if "displacement" in wanted:
            _write(m, out["displacement"], start, [C[i][0] * W[:, 0] + C[i][1] * W[:, 1] + C[i][2] * W[:, 2]
                                                for i in range(3)])
    if "stiffness" in wanted:
        inv_d = [1.0 / d[0], 1.0 / d[1], 1.0 / d[2]]
        K = [[None] * 3 for _ in range(3)]
        for i in range(3):
            for j in range(i, 3):
                K[i][j] = K[j][i] = sum(A[i][r] * A[j][r] * inv_d[r] for r in range(3) if not _zero(A[i][r], A[j][r]))
        _write(m, out["stiffness"], start, K)
    if wanted & {"joint_forces", "nut_forces", "energies"}:
        F = [B[r][0] * W[:, 0] + B[r][1] * W[:, 1] + B[r][2] * W[:, 2] for r in range(3)]
        if "joint_forces" in wanted:
            _write(m, out["joint_forces"], start, F)
        if "nut_forces" in wanted:
            _write(m, out["nut_forces"], start, [F[0] * t1, F[1] * t2, F[2]])
        if "energies" in wanted:
            with np.errstate(over="ignore", invalid="ignore"):
                _write(m, out["energies"], start, [0.5 * s[0] * F[0] ** 2, 0.5 * s[1] * F[1] ** 2,
                                                0.5 * s[2] * (t1 * F[0]) ** 2, 0.5 * s[3] * (t2 * F[1]) ** 2,
                                                0.5 * s[4] * F[2] ** 2])
    if refine.size:  # near a singularity: the model's own path, extended precision included
        part = fallback(refine)
        for name in fields:
            out[name][start + refine] = getattr(part, name)


def _zero(*values) -> bool:
    return any(isinstance(v, float) and v == 0.0 for v in values)


def _write(m: int, target: NDArray, start: int, entries: list) -> None:
    """Entries (a list, or a list of lists, of (m,) vectors or scalars) into target[start:start + m]."""
    block = target[start:start + m]
    for i, row in enumerate(entries):
        if isinstance(row, list):
            for j, value in enumerate(row):
                block[:, i, j] = value
        else:
            block[:, i] = row
