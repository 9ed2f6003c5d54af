"""The generic closed-form stiffness model of a planar machine (Castigliano, as the paper does it
for the 2PRR-PPR, written for any legs of the described types).

Each leg k transmits one force F_k to the platform along a unit vector u_k: along its two-force
member (RPR: from the platform point to the base revolute; PRR, RRR: along the bar, towards its
proximal joint -- tension positive), or, for a PPR leg, along the normal n of its passive
direction.  Equilibrium of the platform, W = A F with column k of A = -[u_k; (A_k - P) x u_k].
Every compliant part p of leg k carries a force c_p F_k and stores U_p = s_p (c_p F_k)^2 / 2:

    part                 s_p                                   c_p
    bar (PRR, RRR)       int dx / (count E A(x))               1
    linear drive         1 / k                                 u . d (PRR), 1 (RPR), n . d1 (PPR)
    rotary drive (RRR)   1 / k                                 (E - B) x u  (the moment arm, m)
    crank, axial         int dx / (E A(x))                     u . t
    crank, bending       int (l - x)^2 / (E I(x)) dx           u . t_perp

(t: the crank's direction from its joint to the elbow).  With d_k = sum over the leg's parts of
s_p c_p^2, C = B^T diag(d) B (B = A^-1) and K = A diag(1/d) A^T, without inverting C.

What it assumes: a rigid platform and rigid offsets, ideal joints, bars pinned at both ends
(bending of a bar does not enter), a crank clamped in its drive; every leg compliant (d_k > 0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..parts import components
from ..compliance import StiffnessAnalysis, compliance_matrix, stiffness_matrix
from ..geometry import characteristic_length
from ..linalg2 import inv_and_condition
from ..precision import EXTENDED, REFINE_CONDITION
from ..statics import DEFAULT_MAX_CONDITION, check_conditioning
from .description import PlanarMachine
from .kinematics import PlanarConfiguration, solve_legs


def _cross(a: NDArray, b: NDArray) -> NDArray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def force_directions(config: PlanarConfiguration) -> NDArray:
    """(n, n_legs, 2): the unit vector u_k along which leg k pulls the platform where F_k > 0."""
    machine, pts = config.machine, config.points
    n = len(config.poses)
    u = np.empty((n, machine.n_legs, 2), dtype=config.poses.dtype)
    for k, leg in enumerate(machine.legs):
        A = pts[leg.platform_point]
        if leg.type == "PPR":
            u[:, k] = np.array(leg.normal, dtype=u.dtype)
            continue
        other = pts[f"leg{k}.base"] if leg.type == "RPR" else pts[f"leg{k}.joint"]
        v = other - A
        u[:, k] = v / np.hypot(v[:, 0], v[:, 1])[:, None]
    return u


def force_matrix(config: PlanarConfiguration, u: NDArray | None = None) -> NDArray:
    """A of W = A F, (n, n_dof, n_legs): rows f_y, f_z, m_x at P (a point platform: f_y, f_z --
    its legs all act at P, so there is no moment row); columns the legs."""
    u = force_directions(config) if u is None else u
    P = config.points["P"]
    machine = config.machine
    A = np.empty((len(P), machine.n_dof, machine.n_legs), dtype=u.dtype)
    for k, leg in enumerate(machine.legs):
        A[:, 0, k] = -u[:, k, 0]
        A[:, 1, k] = -u[:, k, 1]
        if machine.n_dof == 3:
            A[:, 2, k] = -_cross(config.points[leg.platform_point] - P, u[:, k])
    return A


def part_terms(config: PlanarConfiguration, u: NDArray) -> list[tuple[str, int, list[tuple[float, NDArray]]]]:
    """Per compliant part: (name, leg, [(s, c) ...]) -- one term, or two for a crank (axial,
    bending); c (n,) in the working precision."""
    machine, pts = config.machine, config.points
    real = config.poses.dtype.type
    one = np.ones(len(config.poses), dtype=u.dtype)
    out = []
    for name, k in components(machine):
        leg, uk = machine.legs[k], u[:, k]
        part = name.split("_")[0]
        if part == "bar":
            out.append((name, k, [(real(leg.bar.axial_compliance(leg.bar_length)), one)]))
        elif part == "crank":
            t = (pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]) / real(leg.crank_length)
            t_perp = np.stack([-t[:, 1], t[:, 0]], axis=1)
            out.append((name, k, [(real(leg.crank.axial_compliance(leg.crank_length)), np.sum(uk * t, axis=1)),
                                  (real(leg.crank.bending_compliance(leg.crank_length)), np.sum(uk * t_perp, axis=1))]))
        else:
            s = real(leg.drive.compliance)
            if leg.type == "RPR":
                c = one
            elif leg.type == "PRR":
                c = uk @ np.array(leg.rail, dtype=u.dtype)
            elif leg.type == "PPR":
                c = one * real(np.dot(leg.normal, leg.rail))
            else:  # RRR: the torque of the bar force about the base joint, per unit force
                c = -_cross(pts[f"leg{k}.joint"] - pts[f"leg{k}.base"], uk)
            out.append((name, k, [(s, c)]))
    return out


@dataclass(frozen=True)
class PlanarAnalysis(StiffnessAnalysis):
    """Force analysis and Castigliano compliance of a machine at n poses (one branch): the
    fields of :class:`analytic.compliance.StiffnessAnalysis` with legs in place of chains.

    Attributes (those that differ)
    ------------------------------
    config : PlanarConfiguration
    force_matrix : (n, n_dof, n_legs)   A; n_dof = 3, or 2 for a point platform (then also
                                  wrench, displacement (n, 2) and compliance, stiffness (n, 2, 2))
    joint_forces : (n, n_legs)    F_k, N (tension positive along two-force members)
    nut_forces : (n, n_legs)      the force (N) or torque (N m) of each actuator, c_drive F_k
    energies : (n, k)             per part of ``components`` (bar_k, crank_k, drive_k), J
    """

    config: PlanarConfiguration


def _evaluate(config: PlanarConfiguration, W: NDArray) -> dict[str, NDArray]:
    u = force_directions(config)
    A = force_matrix(config, u)
    B, cond = inv_and_condition(A, characteristic_length(config.machine))  # scale-free (statics.force_analysis)
    B = B.astype(A.dtype, copy=False)
    terms = part_terms(config, u)
    n, m = len(A), config.machine.n_legs
    d = np.zeros((n, m), dtype=A.dtype)
    for _, k, pairs in terms:
        for s, c in pairs:
            d[:, k] += s * c * c
    if np.any(~(d > 0)):
        k = int(np.argwhere(~(d > 0))[0, 1])
        raise ValueError(f"legs[{k}]: the leg has no compliant part (or none that carries its force): add a drive, "
                         "a bar or a crank")
    with np.errstate(invalid="ignore", over="ignore"):  # a singular A (B infinite) is refused by the caller
        F = np.matmul(B, W[:, :, None].astype(B.dtype))[:, :, 0]
        C = compliance_matrix(B, d)
    actuator = np.full((n, m), np.nan, dtype=A.dtype)
    energies = np.empty((n, len(terms)), dtype=A.dtype)
    with np.errstate(over="ignore", invalid="ignore"):
        for j, (name, k, pairs) in enumerate(terms):
            energies[:, j] = sum(0.5 * s * (c * F[:, k]) ** 2 for s, c in pairs)
            if name.startswith("drive"):
                actuator[:, k] = pairs[0][1] * F[:, k]
    with np.errstate(invalid="ignore", over="ignore"):
        displacement = np.matmul(C, W[:, :, None].astype(C.dtype))[:, :, 0]
    return {"A": A, "condition": cond, "joint_forces": F, "nut_forces": actuator, "compliance": C,
            "stiffness": stiffness_matrix(A, d), "displacement": displacement, "energies": energies}


def analyze_machine(machine: PlanarMachine, pose: ArrayLike, wrench: ArrayLike, branch: str = "",
                    max_condition: float = DEFAULT_MAX_CONDITION) -> PlanarAnalysis:
    """Inverse kinematics, force analysis and compliance at one or many poses of ``machine``.

    Poses with cond(A) above REFINE_CONDITION are evaluated again in long double (as
    :func:`analytic.analyze` does).  Raises UnreachablePoseError and SingularPoseError.
    ``wrench`` has ``machine.n_dof`` components: (f_y, f_z, m_x), or (f_y, f_z) for a point
    platform, whose A, C and K are then 2 x 2.
    """
    config = solve_legs(machine, pose, branch)
    W = np.asarray(wrench, dtype=float)
    if W.shape[-1:] != (machine.n_dof,):
        raise ValueError(f"a wrench of this machine has {machine.n_dof} components "
                         f"({'f_y, f_z' if machine.n_dof == 2 else 'f_y, f_z, m_x'}), got shape {W.shape}")
    W = np.array(np.broadcast_to(W, (len(config.poses), machine.n_dof)))
    out = _evaluate(config, W)
    check_conditioning(out["condition"], config.poses[:, :machine.n_dof], max_condition, "the force matrix A (W = A F)",
                       "the legs")
    near = np.flatnonzero(out["condition"] > REFINE_CONDITION)
    if near.size and EXTENDED:
        config_x = solve_legs(machine, config.poses[near].astype(np.longdouble), branch, strict=False)
        again = _evaluate(config_x, W[near])
        for name in ("joint_forces", "nut_forces", "compliance", "displacement", "energies", "condition"):
            out[name][near] = again[name]
    names = tuple(name for name, _ in components(machine))
    return PlanarAnalysis(config=config, force_matrix=out["A"], condition=out["condition"], wrench=W,
                          joint_forces=out["joint_forces"], nut_forces=out["nut_forces"], compliance=out["compliance"],
                          stiffness=out["stiffness"], displacement=out["displacement"], energies=out["energies"],
                          components=names)
