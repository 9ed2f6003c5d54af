"""Force analysis of the platform (Eq. 6-10 and 21, with the corrected moment arms).

Unknowns F = (F_A, F_B, F_Cy): the axial forces of bars 1 and 2 (tension positive) and the
horizontal force of chain 3 on the platform (+y positive; F_Cz = 0 with friction neglected).
A bar in tension pulls its platform corner towards its rail-side revolute, so the force on the
platform at A is F_A u_A with u_A = (R1 - A) / b1 (likewise u_B = (R2 - B) / b2).  Equilibrium
of the platform under the wrench W = (f_y, f_z, m_x) applied at P:

    F_A u_A + F_B u_B + F_Cy e_y + f = 0
    (A - P) x F_A u_A + (B - P) x F_B u_B + (C - P) x F_Cy e_y + m_x = 0

so W = A F with A = -[[u_A, u_B, e_y], [(A-P) x u_A, (B-P) x u_B, (C-P) x e_y]] and F = B W,
B = A^-1 (Eq. 8-10).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import SingularPoseError
from .geometry import characteristic_length
from .kinematics import Configuration, inverse_kinematics
from .linalg3 import inv3_and_condition
from .precision import EXTENDED, REFINE_CONDITION

DEFAULT_MAX_CONDITION = 1.0e6
"""cond(A) above which a pose is refused as near-singular."""


def _cross(r: NDArray, f: NDArray) -> NDArray:
    """z component of the planar cross product r x f for (n, 2) arrays."""
    return r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]


def force_matrix(config: Configuration) -> NDArray[np.float64]:
    """The matrix A of W = A F (Eq. 8-9, corrected), shape (n, 3, 3).

    Rows: y force, z force (N), moment about x at P (N m); columns: F_A, F_B, F_Cy.
    """
    pts = config.points
    P = pts["P"]
    u_A = (pts["R1"] - pts["A"]) / config.bar_lengths[0]
    u_B = (pts["R2"] - pts["B"]) / config.bar_lengths[1]
    A = np.empty((len(P), 3, 3), dtype=P.dtype)
    for column, (corner, u) in enumerate(((pts["A"], u_A), (pts["B"], u_B))):
        A[:, 0, column] = -u[:, 0]
        A[:, 1, column] = -u[:, 1]
        A[:, 2, column] = -_cross(corner - P, u)
    A[:, 0, 2] = -1.0
    A[:, 1, 2] = 0.0
    A[:, 2, 2] = pts["C"][:, 1] - P[:, 1]  # -(C - P) x e_y
    return A


@dataclass(frozen=True)
class ForceAnalysis:
    """The force matrix, its inverse and its condition number at n poses of one configuration.

    Attributes
    ----------
    A, B : (n, 3, 3) ndarray
        A of Eq. 8 and B = A^-1 (Eq. 10), float64.
    condition : (n,) ndarray
        cond(A) (2-norm); inf where A is exactly singular or out of reach (NaN entries).
    extended : tuple or None
        ``(index, config, A, B)`` of the poses evaluated again in extended precision
        (cond(A) > :data:`analytic.precision.REFINE_CONDITION`): their indices, and their
        configuration, A and B in ``numpy.longdouble``.  ``B`` and ``condition`` above hold
        these values rounded to float64.
    """

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    condition: NDArray[np.float64]
    extended: tuple | None = None

    def take(self, index: NDArray[np.int_]) -> "ForceAnalysis":
        """The force analysis at the poses ``index`` (ascending indices into these poses)."""
        from analytic.rows import take_rows

        index = np.asarray(index, dtype=int)
        extended = None
        if self.extended is not None:
            near, config_x, A_x, B_x = self.extended
            keep = np.isin(near, index)
            if keep.any():
                extended = (np.searchsorted(index, near[keep]), config_x.take(keep), A_x[keep], B_x[keep])
        return ForceAnalysis(take_rows(self.A, index), take_rows(self.B, index), take_rows(self.condition, index),
                             extended)


def force_analysis(params, config: Configuration) -> ForceAnalysis:
    """A, B = A^-1 and cond(A) at every pose of ``config``, in extended precision near a singularity.

    Poses out of reach (NaN in ``config.q``) get cond(A) = inf.  cond(A) is of A with its moment
    row divided by the platform size (:func:`analytic.geometry.characteristic_length`): the same
    number in any unit of length and at any scale of the machine.
    """
    A = force_matrix(config)
    length = characteristic_length(params)
    B, cond = inv3_and_condition(A, length)
    near = np.flatnonzero(np.isfinite(np.sum(A, axis=(1, 2))) & ~(cond <= REFINE_CONDITION))
    extended = None
    if near.size and EXTENDED:
        config_x = inverse_kinematics(params, config.poses[near].astype(np.longdouble), config.branch, strict=False)
        A_x = force_matrix(config_x)
        B_x, cond_x = inv3_and_condition(A_x, length)
        B[near], cond[near] = B_x, cond_x
        extended = (near, config_x, A_x, B_x)
    return ForceAnalysis(A, B, cond, extended)


def condition_numbers(A: NDArray[np.float64]) -> NDArray[np.float64]:
    """cond(A) (2-norm) per pose in working precision; inf where A is exactly singular or holds NaN."""
    return inv3_and_condition(A)[1]


def pose_conditions(params, poses: ArrayLike, branch: str = "++", statics: bool = False):
    """Inverse kinematics of every pose (out-of-reach poses kept, see ``shortfall``) and cond(A)
    per pose: NaN where out of reach, inf where exactly singular.  cond(A) is the value the
    analytic model judges a pose by (extended precision near a singularity), so a sweep and
    :func:`analytic.analyze` give every pose the same verdict.

    Returns (configuration, cond(A)), and with ``statics`` the :class:`ForceAnalysis` as well
    (its ``condition`` is the cond(A) returned): :func:`analytic.compliance.analyze_configuration`
    then gives the model at the regular poses without solving them again."""
    config = inverse_kinematics(params, poses, branch, strict=False)
    analysis = force_analysis(params, config)
    condition = analysis.condition
    condition[~config.reachable] = np.nan
    return (config, condition, analysis) if statics else (config, condition)


def check_conditioning(
    cond: NDArray[np.float64], poses: NDArray[np.float64], max_condition: float = DEFAULT_MAX_CONDITION,
    matrix: str = "the force matrix A (Eq. 8)", of: str = "the three chains",
) -> NDArray[np.float64]:
    """Raise :class:`SingularPoseError` at the first pose whose cond(A) exceeds the limit
    (``matrix`` and ``of`` name the matrix and the legs in the message)."""
    bad = np.flatnonzero(~(cond <= max_condition))
    if bad.size:
        i = int(bad[0])
        y, z = poses[i][:2]
        angle = f", phi = {np.degrees(poses[i][2]):.6g} deg" if len(poses[i]) > 2 else ""
        value = f"cond(A) = {cond[i]:.3e} > {max_condition:.1e}" if np.isfinite(cond[i]) else "no inverse"
        raise SingularPoseError(
            f"singular pose y = {y:.6g} m, z = {z:.6g} m{angle}: "
            f"{matrix} has {value}; "
            f"the platform is not held (a parallel singularity of {of})",
            condition_number=float(cond[i]),
        )
    return cond


def joint_forces(B: NDArray[np.float64], wrench: ArrayLike) -> NDArray[np.float64]:
    """F = B W: (F_A, F_B, F_Cy) per pose, N, shape (n, 3).

    ``wrench`` is (3,) or (n, 3): (f_y, f_z, m_x) in N, N, N m.
    """
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (B.shape[0], 3)).astype(B.dtype, copy=False)
    return np.matmul(B, W[:, :, None])[:, :, 0]


def nut_forces(config: Configuration, F: NDArray[np.float64]) -> NDArray[np.float64]:
    """Axial force each ball screw exerts on its nut (Eq. 21), N, shape (n, 3).

    f_N1 = F_A (q1 - z_A) / b1 and f_N2 = F_B (q2 - z_B) / b2 along +z; f_N3 = F_Cy along +y.
    """
    c = config.transmission
    out = F.copy()
    out[:, :2] *= c
    return out
