"""Castigliano compliance of the 2PRR-PPR machine (Eq. 11-24, corrected form of paper.md).

Each compliant component k (bar 1, bar 2, motor 1..3) carries a force g_k . W that is linear in
the wrench, and stores U_k = s_k (g_k . W)^2 / 2 with s_k its compliance:

    bar i:    g = B_i (row i of B = A^-1),   s = integral_0^b dx / (E A_bar(x))
    motor 1:  g = c1 B_1, motor 2: g = c2 B_2, motor 3: g = B_3,   s = 1 / K_m

with c_i the rail-wise share of the bar force and K_m = (2 pi / (N l_b))^2 k_tor (Eq. 27).
Castigliano (dS = dU/dW) then gives C = sum_k s_k g_k g_k^T, K = C^-1 and dS = C W.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .geometry import LinearLaw, RobotParameters
from .kinematics import BRANCHES, Configuration, inverse_kinematics
from .statics import DEFAULT_MAX_CONDITION, check_conditioning, force_matrix, joint_forces, nut_forces

COMPONENTS: tuple[str, ...] = ("bar_1", "bar_2", "motor_1", "motor_2", "motor_3")


def mean_inverse_area(law, rtol: float = 1e-12, max_points: int = 4096) -> float:
    """Mean of 1 / A(xi) over xi in [0, 1], 1/m^2, by Gauss-Legendre quadrature.

    The number of points doubles from 8 until two successive results agree to ``rtol``.

    Examples
    --------
    >>> round(mean_inverse_area(lambda xi: 1.0 + xi) * 1e6) / 1e6  # ln 2
    0.693147
    """
    previous = None
    n = 8
    while n <= max_points:
        x, w = np.polynomial.legendre.leggauss(n)
        value = float(np.sum(0.5 * w / np.asarray(law(0.5 * (x + 1.0)), dtype=float)))
        if previous is not None and abs(value - previous) <= rtol * abs(value):
            return value
        previous, n = value, 2 * n
    raise ValueError(f"the bar area law did not converge to rtol {rtol} with {max_points} Gauss points")


def bar_compliance(params: RobotParameters, bar: int) -> float:
    """Axial compliance of double bar ``bar`` (1 or 2) under the chosen bar model, m/N.

    ``tapered``: b / (count E) * mean(1/A), in closed form for a :class:`LinearLaw`
    (b ln(A_end / A_start) / (count E (A_end - A_start))), by Gauss-Legendre otherwise.
    ``mean``: b / (E (A(0) + A(b)) / 2), one uniform bar.

    Examples
    --------
    >>> round(bar_compliance(RobotParameters(), 1) * 200e9, 3)  # Eq. 23a's 161.816 / E
    161.816
    """
    b = params.bar_lengths[bar - 1]
    count, one_bar = params.bar_model_bars()
    if params.bar_model == "tapered" and isinstance(params.area, LinearLaw):
        inv = params.area.mean_inverse()
    else:
        inv = mean_inverse_area(one_bar)
    return b * inv / (count * params.E)


def component_compliances(params: RobotParameters) -> NDArray[np.float64]:
    """s_k of (bar 1, bar 2, motor 1, motor 2, motor 3), m/N, shape (5,)."""
    return np.concatenate(
        [[bar_compliance(params, 1), bar_compliance(params, 2)], 1.0 / params.motor_stiffness]
    )


def component_gradients(config: Configuration, B: NDArray[np.float64]) -> NDArray[np.float64]:
    """g_k per pose: the force in component k is g_k . W; shape (n, 5, 3)."""
    c = config.transmission
    return np.stack([B[:, 0], B[:, 1], c[:, :1] * B[:, 0], c[:, 1:] * B[:, 1], B[:, 2]], axis=1)


def compliance_matrix(s: NDArray[np.float64], G: NDArray[np.float64]) -> NDArray[np.float64]:
    """C = sum_k s_k g_k g_k^T, shape (n, 3, 3); units m/N, m/(N m), rad/(N m)."""
    return np.einsum("k,nki,nkj->nij", s, G, G)


@dataclass(frozen=True)
class StiffnessAnalysis:
    """Force analysis and Castigliano compliance at n poses, one branch.

    Attributes
    ----------
    config : Configuration
    force_matrix : (n, 3, 3) ndarray        A of Eq. 8.
    condition : (n,) ndarray                cond(A).
    wrench : (n, 3) ndarray                 (f_y, f_z, m_x), N, N, N m.
    joint_forces : (n, 3) ndarray           (F_A, F_B, F_Cy), N; bars tension positive.
    nut_forces : (n, 3) ndarray             f_N1..f_N3 (Eq. 21), N.
    compliance : (n, 3, 3) ndarray          C.
    stiffness : (n, 3, 3) ndarray           K = C^-1.
    displacement : (n, 3) ndarray           dS = C W: (dy, dz, dphi), m, m, rad.
    energies : (n, 5) ndarray               strain energy of each of :data:`COMPONENTS`, J.
    """

    config: Configuration
    force_matrix: NDArray[np.float64]
    condition: NDArray[np.float64]
    wrench: NDArray[np.float64]
    joint_forces: NDArray[np.float64]
    nut_forces: NDArray[np.float64]
    compliance: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    displacement: NDArray[np.float64]
    energies: NDArray[np.float64]

    @property
    def energy_shares(self) -> NDArray[np.float64]:
        """(n, 5) share of each component in the total strain energy (sums to 1)."""
        total = self.energies.sum(axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.energies / total


def analyze(
    params: RobotParameters,
    pose: ArrayLike,
    wrench: ArrayLike,
    branch: str = "++",
    max_condition: float = DEFAULT_MAX_CONDITION,
) -> StiffnessAnalysis:
    """Inverse kinematics, force analysis and Castigliano compliance at one or many poses.

    Parameters
    ----------
    params : RobotParameters
    pose : (3,) or (n, 3) array_like
        (y, z, phi), m, m, rad.
    wrench : (3,) or (n, 3) array_like
        (f_y, f_z, m_x) applied at P, N, N, N m.
    branch : str
        Inverse-kinematics branch, one of "++", "--", "+-", "-+".
    max_condition : float
        Poses with cond(A) above this raise :class:`SingularPoseError`.

    Raises
    ------
    UnreachablePoseError, SingularPoseError
    """
    if branch not in BRANCHES:
        raise ValueError(f"unknown branch {branch!r}: use one of {', '.join(BRANCHES)}")
    config = inverse_kinematics(params, pose, branch)
    A = force_matrix(config)
    cond = check_conditioning(A, config.poses, max_condition)
    B = np.linalg.inv(A)
    W = np.array(np.broadcast_to(np.asarray(wrench, dtype=float), (len(config.poses), 3)))
    F = joint_forces(B, W)
    s = component_compliances(params)
    G = component_gradients(config, B)
    C = compliance_matrix(s, G)
    forces = np.einsum("nkj,nj->nk", G, W)
    return StiffnessAnalysis(
        config=config,
        force_matrix=A,
        condition=cond,
        wrench=W,
        joint_forces=F,
        nut_forces=nut_forces(config, F),
        compliance=C,
        stiffness=np.linalg.inv(C),
        displacement=np.einsum("nij,nj->ni", C, W),
        energies=0.5 * s * forces**2,
    )
