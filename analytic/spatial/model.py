"""The generic closed-form stiffness model of a spatial machine of full mobility (Castigliano, as
the planar model does it, in six dimensions).

Each leg k is a two-force member between its universal and its spherical joint: it transmits
one force F_k to the platform along the unit vector u_k from its platform point A_k towards its
universal joint (tension positive).  Equilibrium of the platform under the wrench W at P:
W = A F, column k of A = -[u_k; (A_k - P) x u_k] -- the transpose of the inverse Jacobian
(Gosselin 1990).  Every compliant part p of leg k carries a force c_p F_k and stores
U_p = s_p (c_p F_k)^2 / 2:

    part                  s_p                                    c_p
    bar (UPS: the leg;    int dx / (count E A(x)) over its       1
      PUS, RUS: the rod)  length (UPS: the pose's leg length)
    linear drive          1 / k                                  1 (UPS), u . e (PUS: the rail e)
    rotary drive (RUS)    1 / k                                  a . ((E - B) x u) (the moment arm, m)
    crank, axial          int dx / (E A(x))                      u . t
    crank, in its plane   int (l - x)^2 / (E Iz(x)) dx           u . (a x t)
    crank, along its axis int (l - x)^2 / (E Iy(x)) dx           u . a

(a the crank axis, t the crank's direction from its centre B to its end E, the crank clamped in
its drive at B.)  With d_k = sum over the leg's parts of s_p c_p^2, C = B^T diag(d) B (B = A^-1)
and K = A diag(1/d) A^T, without inverting C; for rigid legs of drive stiffness k_i this is
K = J^T diag(k) J, J = A^T (Gosselin 1990).

What it assumes: a rigid platform, rigid rails, offsets and joint housings, ideal joints (a
universal joint's axes decide nothing but where the leg's spin is held), legs that only stretch
(bending of a bar or rod does not enter), a crank clamped in its drive and loaded at its end on
its centre line (so it does not twist); every leg compliant (d_k > 0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..parts import components
from ..compliance import StiffnessAnalysis
from ..errors import SingularPoseError
from ..linalg6 import CHUNK, condition_numbers, gauss_jordan, gram, matvec
from ..precision import EXTENDED, REFINE_CONDITION
from ..statics import DEFAULT_MAX_CONDITION
from .description import N_DOF, WRENCH_NAMES, SpatialMachine
from .kinematics import SpatialConfiguration, solve_spatial_legs, spatial_pose_text


def platform_size(machine: SpatialMachine) -> float:
    """The characteristic length (m): the largest distance between two platform points -- what
    turns the moment rows of A into force rows in cond(A), and rotations into lengths in the
    differences."""
    pts = np.array(list(machine.platform.values()), dtype=float)
    return float(max(np.max(np.linalg.norm(pts[:, None] - pts[None], axis=2)), 1e-300))


def _direction_entries(config: SpatialConfiguration) -> NDArray:
    """(3, 6, n): component i of the unit vector u_k of leg k at each pose (see force_directions)."""
    pts = config.points
    U = np.empty((3, config.machine.n_legs, len(config.poses)), dtype=config.poses.dtype)
    for k, leg in enumerate(config.machine.legs):
        U[:, k] = pts[f"leg{k}.joint"].T - pts[leg.platform_point].T  # (3, n): contiguous rows from the IK
    U /= np.sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2])
    return U


def force_directions(config: SpatialConfiguration) -> NDArray:
    """(n, 6, 3): the unit vector u_k along which leg k pulls the platform where F_k > 0 (from
    its platform point towards its universal joint)."""
    return _direction_entries(config).transpose(2, 1, 0)


def _force_entries(config: SpatialConfiguration, U: NDArray, out: NDArray | None = None) -> NDArray:
    """(6, 6, n) entries of A from the directions U (3, 6, n): column k = -[u_k; (A_k - P) x u_k]
    (into ``out`` where given)."""
    P, pts = config.points["P"], config.points
    a = np.empty((N_DOF,) + U.shape[1:], dtype=U.dtype) if out is None else out
    np.negative(U, out=a[:3])
    arm = np.empty_like(U)
    for k, leg in enumerate(config.machine.legs):
        arm[:, k] = pts[leg.platform_point].T - P.T
    (rx, ry, rz), (ux, uy, uz) = arm, U
    a[3] = rz * uy - ry * uz  # -(r x u)
    a[4] = rx * uz - rz * ux
    a[5] = ry * ux - rx * uy
    return a


def force_matrix(config: SpatialConfiguration, u: NDArray | None = None) -> NDArray:
    """A of W = A F, (n, 6, 6): rows fx, fy, fz, mx, my, mz at P; columns the legs (``u``: the
    directions (n, 6, 3) of force_directions, computed when not given)."""
    U = _direction_entries(config) if u is None else np.ascontiguousarray(np.moveaxis(u, 0, -1).swapaxes(0, 1))
    return _force_entries(config, U).transpose(2, 0, 1)


def part_compliances(machine: SpatialMachine) -> dict[str, tuple[float, ...]]:
    """The pose-independent s_p of every compliant part by name: a bar's per metre of its length
    (m/N per m), a crank's (axial, in its plane, along its axis), a drive's (m/N or rad/(N m))."""
    out = {}
    for name, k in components(machine):
        leg, part = machine.legs[k], name.split("_")[0]
        if part == "bar":
            out[name] = (leg.bar.axial_compliance(1.0),)
        elif part == "crank":
            r = leg.crank_length
            out[name] = (leg.crank.axial_compliance(r), leg.crank.bending_compliance(r, "z"),
                         leg.crank.bending_compliance(r, "y"))
        else:
            out[name] = (leg.drive.compliance,)
    return out


def part_terms(config: SpatialConfiguration, u: NDArray,
               compliances: dict | None = None) -> list[tuple[str, int, list[tuple[NDArray, NDArray]]]]:
    """Per compliant part: (name, leg, [(s, c) ...]) -- one term, or three for a crank (axial, in
    its plane, along its axis); s and c (n,) in the working precision (``compliances``: those of
    part_compliances, computed when not given)."""
    machine, pts = config.machine, config.points
    compliances = part_compliances(machine) if compliances is None else compliances
    dtype = u.dtype
    real = dtype.type
    one = np.ones(len(u), dtype=dtype)
    out = []
    for name, k in components(machine):
        leg, uk = machine.legs[k], u[:, k]
        part = name.split("_")[0]
        if part == "bar":
            length = config.q[:, k] if leg.type == "UPS" else real(leg.rod_length)
            out.append((name, k, [(one * real(compliances[name][0]) * length, one)]))
        elif part == "crank":
            a = np.array(leg.axis, dtype=dtype)
            t = (pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]) / real(leg.crank_length)
            axial, in_plane, along = (one * real(value) for value in compliances[name])
            out.append((name, k, [(axial, np.sum(uk * t, axis=1)), (in_plane, np.sum(uk * np.cross(a, t), axis=1)),
                                  (along, uk @ a)]))
        else:
            s = one * real(compliances[name][0])
            if leg.type == "UPS":
                c = one
            elif leg.type == "PUS":
                c = uk @ np.array(leg.rail, dtype=dtype)
            else:  # RUS: the torque of the rod force about the crank axis, per unit force
                arm = pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]
                c = np.cross(arm, uk) @ np.array(leg.axis, dtype=dtype)
            out.append((name, k, [(s, c)]))
    return out


@dataclass(frozen=True)
class SpatialAnalysis(StiffnessAnalysis):
    """Force analysis and Castigliano compliance of a spatial machine at n poses (one branch):
    the fields of :class:`analytic.compliance.StiffnessAnalysis` in six dimensions.

    Attributes (those that differ)
    ------------------------------
    config : SpatialConfiguration
    force_matrix : (n, 6, 6)      A (rows fx, fy, fz, mx, my, mz; columns the legs)
    wrench : (n, 6)               (fx, fy, fz, mx, my, mz) at P, N and N m
    joint_forces : (n, 6)         F_k, N (tension positive)
    nut_forces : (n, 6)           the force (N) or torque (N m) of each actuator, c_drive F_k;
                                  NaN for a leg without a drive
    compliance, stiffness : (n, 6, 6)
    displacement : (n, 6)         (dx, dy, dz, rx, ry, rz): m and rad (small rotations about
                                  the ground axes)
    energies : (n, k)             per part of ``components`` (bar_k, crank_k, drive_k), J
    """

    config: SpatialConfiguration


def leg_compliances(config: SpatialConfiguration, u: NDArray | None = None) -> NDArray:
    """(n, 6) d_k: each leg's compliance on its own force, m/N."""
    u = force_directions(config) if u is None else u
    return _compliances(part_terms(config, u), len(u), config.machine.n_legs, u.dtype).T


def _compliances(terms, n: int, m: int, dtype) -> NDArray:
    """(6, n) d_k = sum over the parts of leg k of s_p c_p^2, from part_terms."""
    d = np.zeros((m, n), dtype=dtype)
    for _, k, pairs in terms:
        for s, c in pairs:
            d[k] += s * c * c
    return d


def _evaluate(config: SpatialConfiguration, W: NDArray, length: float) -> dict[str, NDArray]:
    """Every field of the analysis at the poses of ``config`` (in their precision), computed on
    entries (k, k, n) chunk by chunk of CHUNK poses (analytic.linalg6); the (n, 6, 6) and (n, 6)
    arrays returned are views of those entries."""
    n, m, dtype = len(config.poses), config.machine.n_legs, config.poses.dtype
    scale = np.ones(N_DOF, dtype=dtype)  # cond of A with its moment rows divided by the platform size
    scale[3:] = 1.0 / dtype.type(length)
    w = np.ascontiguousarray(W.T.astype(dtype))
    a, C, K = (np.empty((N_DOF, m, n), dtype=dtype) for _ in range(3))
    F, X = np.empty((m, n), dtype=dtype), np.empty((N_DOF, n), dtype=dtype)
    condition = np.empty(n)  # float64, as numbers of the report (computed in the working precision)
    actuator = np.full((n, m), np.nan, dtype=dtype)
    energies = np.empty((n, len(components(config.machine))), dtype=dtype)
    compliances = part_compliances(config.machine)
    for start in range(0, n, CHUNK):
        part = slice(start, start + CHUNK)
        piece = config.take(part)
        U = _direction_entries(piece)
        A = _force_entries(piece, U, out=a[:, :, part])
        terms = part_terms(piece, U.transpose(2, 1, 0), compliances)
        d = _compliances(terms, len(piece.poses), m, dtype)
        if np.any(~(d > 0)):
            k = int(np.argwhere(~(d.T > 0))[0, 1])
            raise ValueError(f"legs[{k}]: the leg has no compliant part that carries its force: add a drive, a bar "
                             "or a crank")
        with np.errstate(invalid="ignore", over="ignore"):  # a singular A (B infinite) is refused by the caller
            B = gauss_jordan(A)
            condition[part] = condition_numbers(A, B, row_scale=scale)
            gram(B, weights=d, out=C[:, :, part])
            gram(A, rows=True, weights=1.0 / d, out=K[:, :, part])
            F[:, part] = f = matvec(B, w[:, part])
            X[:, part] = matvec(C[:, :, part], w[:, part])
            for j, (name, k, pairs) in enumerate(terms):
                energies[part, j] = sum(0.5 * s * (c * f[k]) ** 2 for s, c in pairs)
                if name.startswith("drive"):
                    actuator[part, k] = pairs[0][1] * f[k]
    return {"A": a.transpose(2, 0, 1), "condition": condition, "joint_forces": F.T, "nut_forces": actuator,
            "compliance": C.transpose(2, 0, 1), "stiffness": K.transpose(2, 0, 1), "displacement": X.T,
            "energies": energies}


def check_spatial_conditioning(condition: NDArray, poses: NDArray, max_condition: float) -> None:
    """Raise :class:`~analytic.errors.SingularPoseError` at the first pose whose cond(A) exceeds
    ``max_condition`` (a parallel singularity of the six legs)."""
    bad = np.flatnonzero(~(condition <= max_condition))
    if bad.size:
        i = int(bad[0])
        value = (f"cond(A) = {condition[i]:.3e} > {max_condition:.1e}" if np.isfinite(condition[i])
                 else "no inverse")
        raise SingularPoseError(f"singular {spatial_pose_text(poses[i])}: the force matrix A (W = A F) has {value}; "
                                "the platform is not held (a parallel singularity of the legs)",
                                condition_number=float(condition[i]))


def analyze_spatial_machine(machine: SpatialMachine, pose: ArrayLike, wrench: ArrayLike, branch: str = "",
                            max_condition: float = DEFAULT_MAX_CONDITION) -> SpatialAnalysis:
    """Inverse kinematics, force analysis and compliance at one or many poses (n, 6) of a
    spatial machine, with the wrench (6,) or (n, 6) at P.

    Poses with cond(A) above REFINE_CONDITION are evaluated again in long double (as the planar
    model does).  Raises UnreachablePoseError (a leg out of reach or serial singular) and
    SingularPoseError (cond(A) above ``max_condition``).
    """
    config = solve_spatial_legs(machine, pose, branch)
    W = np.asarray(wrench, dtype=float)
    if W.shape[-1:] != (N_DOF,):
        raise ValueError(f"a wrench of a spatial machine has 6 components ({', '.join(WRENCH_NAMES)}), got shape "
                         f"{W.shape}")
    W = np.array(np.broadcast_to(W, (len(config.poses), N_DOF)))
    length = platform_size(machine)
    out = _evaluate(config, W, length)
    condition = out["condition"]
    # long double where cond(A) > REFINE_CONDITION, its condition number too (exact to ~1e-13 up
    # to cond 1e6), so that a refusal near max_condition is decided on it; a pose certainly
    # refused (or singular) is not evaluated again
    near = np.flatnonzero((condition > REFINE_CONDITION) & (condition <= max_condition * (1.0 + 1e-6)))
    if near.size and EXTENDED:
        config_x = solve_spatial_legs(machine, config.poses[near].astype(np.longdouble), branch, strict=False)
        again = _evaluate(config_x, W[near], length)
        for name in ("condition", "joint_forces", "nut_forces", "compliance", "displacement", "energies"):
            out[name][near] = again[name]
    check_spatial_conditioning(condition, config.poses, max_condition)
    names = tuple(name for name, _ in components(machine))
    return SpatialAnalysis(config=config, force_matrix=out["A"], condition=out["condition"], wrench=W,
                           joint_forces=out["joint_forces"], nut_forces=out["nut_forces"],
                           compliance=out["compliance"], stiffness=out["stiffness"],
                           displacement=out["displacement"], energies=out["energies"], components=names)
