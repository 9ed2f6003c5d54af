"""Castigliano compliance of the 2PRR-PPR machine (Eq. 11-24, corrected form of paper.md).

Each compliant component k (bar 1, bar 2, motor 1..3) carries a force g_k . W that is linear in
the wrench, and stores U_k = s_k (g_k . W)^2 / 2 with s_k its compliance:

    bar i:    g = B_i (row i of B = A^-1),   s = integral_0^b dx / (E A_bar(x))
    motor 1:  g = c1 B_1, motor 2: g = c2 B_2, motor 3: g = B_3,   s = 1 / K_m

with c_i the rail-wise share of the bar force and K_m = (2 pi / (N l_b))^2 k_tor (Eq. 27).
Castigliano (dS = dU/dW) then gives C = sum_k s_k g_k g_k^T and dS = C W.  Every g_k is a row
of B scaled, so C = B^T S B with S = diag(d) the compliance on each joint force, and the
stiffness is computed as K = C^-1 = A S^-1 A^T -- without inverting C, whose condition number
is about cond(A)^2.  Near a singularity B and C are evaluated again in extended precision
(:mod:`analytic.precision`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import PoseError
from .fast import FIELD_SHAPES, analyze_fields
from .geometry import LinearLaw, RobotParameters
from .kinematics import BRANCHES, Configuration, as_poses, inverse_kinematics
from .structure import structure_compliances, structure_components
from .statics import DEFAULT_MAX_CONDITION, check_conditioning, force_analysis, joint_forces, nut_forces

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


ROW = {"bar_1": 0, "motor_1": 0, "offset_1": 0, "column_1": 0,
       "bar_2": 1, "motor_2": 1, "offset_2": 1, "column_2": 1,
       "motor_3": 2, "guide_rod": 2}
"""The joint force (row of B: F_A, F_B, F_Cy) each compliant component carries a share of."""


def component_table(params: RobotParameters, config: Configuration, detail=None):
    """The compliant components at every pose: names, the joint force each carries, s_k and c_k.

    Component k carries the force c_k F_row(k), F = B W the joint forces, and stores
    U_k = s_k (c_k F_row(k))^2 / 2: bars c = 1; motors 1, 2 the rail-wise share c1, c2; motor 3
    and the structure's parts (:mod:`analytic.structure`) c = 1.

    Returns
    -------
    components : tuple of str
    rows : (k,) int ndarray          row of B (0: F_A, 1: F_B, 2: F_Cy)
    s : (n, k) ndarray               compliance, m/N
    c : (n, k) ndarray               force share, dimensionless
    """
    n = len(config.poses)
    c12 = config.transmission
    components = COMPONENTS + structure_components(detail)
    s = np.empty((n, len(components)), dtype=c12.dtype)
    c = np.ones_like(s)
    s[:, :5] = component_compliances(params)
    c[:, 2:4] = c12
    if len(components) > 5:
        per_pose = structure_compliances(params, config, detail)
        for k, name in enumerate(components[5:], start=5):
            s[:, k] = per_pose[name]
    return components, np.array([ROW[name] for name in components]), s, c


def row_compliances(rows: NDArray, s: NDArray, c: NDArray) -> NDArray:
    """S = diag(d) of C = B^T S B: d_r = sum over the components on joint force r of s_k c_k^2, (n, 3)."""
    d = np.zeros((len(s), 3), dtype=s.dtype)
    for r in range(3):
        d[:, r] = np.sum(s[:, rows == r] * c[:, rows == r] ** 2, axis=1)
    return d


def compliance_matrix(B: NDArray, d: NDArray) -> NDArray:
    """C = B^T diag(d) B = sum_k s_k g_k g_k^T (g_k = c_k B_row(k)), (n, 3, 3); units m/N, m/(N m),
    rad/N, rad/(N m)."""
    return np.matmul(np.swapaxes(B, 1, 2) * d[:, None, :], B)


def stiffness_matrix(A: NDArray, d: NDArray) -> NDArray:
    """K = C^-1 = A diag(1/d) A^T, (n, 3, 3), without inverting C.

    cond(C) ~ cond(A)^2, so inverting C loses twice the digits that A does; this product of
    well-conditioned factors is exact to rounding of its largest entry at every pose.
    """
    return np.matmul(A / d[:, None, :], np.swapaxes(A, 1, 2))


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
    energies : (n, k) ndarray               strain energy of each of ``components``, J.
    components : tuple of str               :data:`COMPONENTS`, then the parts a
                                            :class:`analytic.structure.Detail` makes compliant.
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
    components: tuple[str, ...] = COMPONENTS

    @property
    def energy_shares(self) -> NDArray[np.float64]:
        """(n, k) share of each component in the total strain energy (sums to 1); NaN
        (undefined) where the total is zero, under a zero wrench."""
        return energy_shares(self.energies)


def energy_shares(energies: NDArray) -> NDArray[np.float64]:
    """Shares of the total strain energy per row of ``energies`` (n, k); NaN where the total is
    zero or not finite (a share of nothing is undefined, not 0/0 noise)."""
    total = energies.sum(axis=1, keepdims=True)
    ok = np.isfinite(total) & (total > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ok, energies / np.where(ok, total, 1.0), np.nan)


def analyze(
    params: RobotParameters,
    pose: ArrayLike,
    wrench: ArrayLike,
    branch: str = "++",
    max_condition: float = DEFAULT_MAX_CONDITION,
    detail=None,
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
    detail : analytic.structure.Detail, optional
        Parts the paper takes as rigid, made compliant where a closed form exists (offsets,
        columns, guide rods); ValueError for the others.

    Raises
    ------
    UnreachablePoseError, SingularPoseError
    """
    if branch not in BRANCHES:
        raise ValueError(f"unknown branch {branch!r}: use one of {', '.join(BRANCHES)}")
    poses = as_poses(pose)
    W = np.array(np.broadcast_to(np.asarray(wrench, dtype=float), (len(poses), 3)))
    if len(poses) <= CHUNK:
        return _analyze(params, poses, W, branch, max_condition, detail)
    return _concatenate([part for _, part in iter_analyze(params, poses, W, branch, max_condition, detail=detail)])


CHUNK = 16384
"""Poses per block in :func:`analyze`: temporaries stay in cache and memory is reused."""


def _check_detail(detail) -> None:
    if detail is not None and not detail.closed_form:
        raise ValueError(f"no closed form for {detail.describe()}: the analytic model covers offsets, columns "
                         "or guide rods (columns and guide rods not together)")


def _analyze(params, poses, W, branch, max_condition, detail=None) -> StiffnessAnalysis:
    _check_detail(detail)
    config = inverse_kinematics(params, poses, branch)
    statics = force_analysis(params, config)
    check_conditioning(statics.condition, config.poses, max_condition)
    return analyze_configuration(params, config, statics, W, detail)


def analyze_configuration(params: RobotParameters, config, statics, wrench: ArrayLike,
                          detail=None) -> StiffnessAnalysis:
    """What :func:`analyze` gives after its inverse kinematics and its conditioning check, from
    a ``config`` and its ``statics`` (:class:`analytic.statics.ForceAnalysis`) of the same poses,
    each reachable and judged regular by the caller: one inverse kinematics and one force
    analysis serve both the verdict of the poses and the model at them
    (:func:`analytic.statics.pose_conditions` with ``statics=True``).  ``wrench`` (3,) or (n, 3).
    """
    _check_detail(detail)
    W = np.array(np.broadcast_to(np.asarray(wrench, dtype=float), (len(config.poses), 3)))
    components, fields = _castigliano(params, config, statics.A, statics.B, W, detail)
    if statics.extended is not None:  # near a singularity: B, F and C again in extended precision
        index, config_x, A_x, B_x = statics.extended
        for name, value in _castigliano(params, config_x, A_x, B_x, W[index], detail)[1].items():
            if name != "stiffness":  # K = A S^-1 A^T is exact in double already
                fields[name][index] = value
    return StiffnessAnalysis(config=config, force_matrix=statics.A, condition=statics.condition, wrench=W,
                             components=components, **fields)


def _castigliano(params, config, A, B, W, detail) -> tuple[tuple[str, ...], dict[str, NDArray]]:
    """Joint forces, C, K, dS and energies from A, B = A^-1 (any float dtype) and the wrenches."""
    components, rows, s, c = component_table(params, config, detail)
    d = row_compliances(rows, s, c)
    F = joint_forces(B, W)
    C = compliance_matrix(B, d)
    with np.errstate(over="ignore", invalid="ignore"):  # a wrench too large to square: see compare.studies.report
        energies = 0.5 * s * (c * F[:, rows]) ** 2
    return components, {
        "joint_forces": F,
        "nut_forces": nut_forces(config, F),
        "compliance": C,
        "stiffness": stiffness_matrix(A, d),
        "displacement": np.matmul(C, W[:, :, None].astype(C.dtype))[:, :, 0],
        "energies": energies,
    }


BATCH_FIELDS = ("condition", "joint_forces", "nut_forces", "compliance", "stiffness", "displacement", "energies")


def iter_analyze(params: RobotParameters, pose: ArrayLike, wrench: ArrayLike, branch: str = "++",
                 max_condition: float = DEFAULT_MAX_CONDITION, chunk: int = CHUNK, detail=None):
    """Yield ``(start, StiffnessAnalysis)`` for consecutive blocks of ``chunk`` poses.

    Memory stays bounded by the block whatever the number of poses; ``start`` is the index of
    the block's first pose.
    """
    poses = as_poses(pose)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (len(poses), 3))
    for start in range(0, len(poses), chunk):
        try:
            yield start, _analyze(params, poses[start:start + chunk], np.array(W[start:start + chunk]), branch,
                                  max_condition, detail)
        except PoseError as exc:
            if start:
                exc.args = (f"{exc} [pose numbers count from #{start}, the start of this block]",)
            raise


def analyze_many(params: RobotParameters, pose: ArrayLike, wrench: ArrayLike, branch: str = "++",
                 max_condition: float = DEFAULT_MAX_CONDITION, fields: tuple[str, ...] = BATCH_FIELDS,
                 chunk: int = CHUNK) -> dict[str, NDArray[np.float64]]:
    """The ``fields`` of :class:`StiffnessAnalysis` for many poses, block by block.

    Only the requested fields are computed and kept (:mod:`analytic.fast`: closed forms over
    vectors of poses; for a million poses C, K and dS take 170 MB, the full analysis with every
    point of the machine 650 MB).  The numbers and errors are those of :func:`analyze`.

    ``fields``: any of ``analytic.fast.FIELD_SHAPES`` (condition, joint_forces, nut_forces,
    compliance, stiffness, displacement, energies).
    """
    poses = as_poses(pose)
    unknown = [name for name in fields if name not in FIELD_SHAPES]
    if unknown:
        raise ValueError(f"unknown field(s) {unknown}: choose from {', '.join(FIELD_SHAPES)}")
    if branch not in BRANCHES:
        raise ValueError(f"unknown branch {branch!r}: use one of {', '.join(BRANCHES)}")
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (len(poses), 3))
    out = {name: np.empty((len(poses),) + FIELD_SHAPES[name]) for name in fields}
    s = component_compliances(params)
    for start in range(0, len(poses), chunk):
        block, W_block = poses[start:start + chunk], W[start:start + chunk]

        def fallback(index, block=block, W_block=W_block, start=start):
            try:
                return _analyze(params, block[index], np.array(W_block[index]), branch, max_condition)
            except PoseError as exc:
                if start:
                    exc.args = (f"{exc} [pose numbers count from #{start}, the start of this block]",)
                raise

        analyze_fields(params, block.astype(float, copy=False), W_block, branch, max_condition, fields, out, start, s,
                       fallback)
    return out


def _concatenate(parts: list[StiffnessAnalysis]) -> StiffnessAnalysis:
    """One analysis from consecutive blocks of poses."""
    first = parts[0].config
    config = Configuration(
        branch=first.branch,
        poses=np.concatenate([p.config.poses for p in parts]),
        q=np.concatenate([p.config.q for p in parts]),
        points={k: np.concatenate([p.config.points[k] for p in parts]) for k in first.points},
        shortfall=np.concatenate([p.config.shortfall for p in parts]),
        bar_lengths=first.bar_lengths,
    )
    fields = {name: np.concatenate([getattr(p, name) for p in parts])
              for name in ("force_matrix", "condition", "wrench", "joint_forces", "nut_forces", "compliance",
                           "stiffness", "displacement", "energies")}
    return StiffnessAnalysis(config=config, components=parts[0].components, **fields)
