"""The 3-PRS machine (the Sprint Z3 head's kind): a rigid platform on three legs, each an
actuated slider on a rail, a revolute whose axis is fixed to the slider, a bar of fixed length
clamped in the revolute's body, and a spherical joint at a platform point.

Leg k: the rail through G_k along the unit e_k, the slider at S_k = G_k + q_k e_k, the revolute
axis a_k (unit, fixed to the slider, normal to the rail: a_k . e_k = 0), the bar of length l_k
from S_k to A_k = P + R b_k, R = Rz(rz) Ry(ry) Rx(rx) (the pose convention of
:mod:`analytic.spatial`).  The revolute keeps the bar normal to its axis, (A_k - S_k) . a_k = 0,
and as a_k . e_k = 0 that is (A_k - G_k) . a_k = 0 whatever q_k: three equations on the pose
alone.  So the platform has three DOF; its independent coordinates are (z, rx, ry) -- m and rad,
the case keys z, rx_deg, ry_deg -- and the parasitic (x, y, rz) follow in closed form: with
m_k = Ry(ry) Rx(rx) b_k and Rz(rz) m_k = (c m_x - s m_y, s m_x + c m_y, m_z), c = cos rz,
s = sin rz, each equation is linear in (x, y, c, s):

    a_x x + a_y y + (m_x a_x + m_y a_y) c + (m_x a_y - m_y a_x) s = (G - z e_z - m_z e_z) . a,

three equations in four unknowns: (x, y, c, s) = p + t v (p the least-norm solution, v the null
vector, both from the SVD), and c^2 + s^2 = 1 a quadratic in t.  Of its two roots the one of
smallest |rz| is the assembly (the other turns the platform by about 180 deg).  Exact to
rounding (no iteration); near a double root (the two assemblies meet: a constraint
singularity) rz keeps about half the digits, and a discriminant within rounding of 0 is 0.
A pose where the quadratic has no real root has no platform orientation meeting the three
legs' planes: out of reach (why NO_ORIENTATION).

Then q_k by :func:`~analytic.spatial.lower.legs.slider_travel` (branch "+": the larger root,
the slider further along e_k), out of reach or serial (the bar normal to its rail) per leg.

Wrenches, at P: with the drives locked a leg transmits the forces through A_k in the plane of
its bar u_k and its axis a_k.  The force along a_k does no work on the slider (a_k . e_k = 0):
the leg's constraint wrench, carried with the drive free; the force along the bar its
actuation wrench.  A constraint singularity: the three constraint wrenches dependent (the
platform gains a DOF with the drives locked); a parallel one: the six dependent while the
three constraint wrenches are not.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...parts import DescriptionError, Drive
from ..chains import Chain, DriveSpring, Joint, Link
from ..description import SpaceBar
from ..kinematics import rotation_matrices
from .common import NO_ORIENTATION, Refusals, ThreeLegged, mark_singular
from .legs import line_wrench, slider_travel, unit, why_codes

__all__ = ["PRSLeg", "PRSMachine", "PRSConfiguration", "solve_prs", "prs_chains", "prs_wrenches"]

POSE_KEYS = ("z", "rx", "ry")
"""The independent coordinates (m, rad); the parasitic ones are PARASITIC."""
PARASITIC = ("x", "y", "rz")



@dataclass(frozen=True)
class PRSLeg:
    """One PRS leg (module docstring): ``rail_origin`` G and unit ``rail`` e (ground, m), unit
    revolute ``axis`` a (normal to e), ``platform_point`` b (platform frame, m), ``bar_length``
    l (m); ``drive`` (linear, N/m) and ``bar`` (a SpaceBar from the slider, xi = 0, to the
    spherical joint; its local z is the revolute axis, so Iy carries the bending along a -- the
    constraint direction -- and Iz the in-plane bending the revolute frees) -- None: rigid."""

    rail_origin: tuple[float, float, float]
    rail: tuple[float, float, float]
    axis: tuple[float, float, float]
    platform_point: tuple[float, float, float]
    bar_length: float
    drive: Drive | None = None
    bar: SpaceBar | None = None
    name: str = ""


@dataclass(frozen=True)
class PRSMachine(ThreeLegged):
    """Three PRS legs; P = the platform frame's origin."""

    legs: tuple[PRSLeg, ...]
    name: str = ""
    what = "3-PRS machine"

    def check(self) -> "PRSMachine":
        """Refuse a machine no model can be built of, naming the key path; returns self."""
        self._check_count()
        for k, leg in enumerate(self.legs):
            where = f"legs[{k}]"
            for key in ("rail", "axis"):
                if not np.isclose(np.linalg.norm(getattr(leg, key)), 1.0):
                    raise DescriptionError(f"{where}.{key}", "must be a unit vector [dx, dy, dz]")
            if abs(float(np.dot(leg.rail, leg.axis))) > 1e-9:
                raise DescriptionError(f"{where}.axis", "the revolute axis must be normal to the rail (else the "
                                       "legs' planes move with the sliders)")
            if not leg.bar_length > 0:
                raise DescriptionError(f"{where}.bar_length", "must be > 0")
            if leg.drive is not None and leg.drive.kind != "linear":
                raise DescriptionError(f"{where}.drive", "a PRS leg's drive is linear (N/m)")
        return self


@dataclass(frozen=True)
class PRSConfiguration(Refusals):
    """The 3-PRS at n poses.

    Attributes
    ----------
    machine : PRSMachine
    branch : str              one "+" or "-" per leg (the slider's root)
    poses : (n, 6)            (x, y, z, rx, ry, rz), m and rad, the parasitic x, y, rz solved
    rotation : (n, 3, 3)
    q : (n, 3)                slider travels, m; NaN where refused
    points : dict             (n, 3): "P", "leg{k}.slider", "leg{k}.platform"
    shortfall : (n, 3)        > 0 out of reach by that much (m), 0 serial, < 0 reached
    why : (n, 3)              0 reached, else a code of common.WHY_TEXT (per leg; NO_ORIENTATION,
                              CONSTRAINT, PARALLEL for every leg of the pose)
    constraint_margin : (n,)  s_min / s_max of the three constraint wrenches (scaled)
    parallel_margin : (n,)    s_min / s_max of the six wrenches (scaled)
    """

    machine: PRSMachine
    branch: str
    poses: NDArray
    rotation: NDArray
    q: NDArray
    points: dict
    shortfall: NDArray
    why: NDArray
    constraint_margin: NDArray
    parallel_margin: NDArray

    serial = "its bar is normal to its rail"


def _parasitic(machine: PRSMachine, z: NDArray, R_xy: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """(x (n,), y (n,), rz (n,)) of the closed form (module docstring); NaN where no root or
    where the three equations are dependent (their 3x4 matrix of rank < 3)."""
    n = len(z)
    A, rhs = np.zeros((n, 3, 4)), np.zeros((n, 3))
    for k, leg in enumerate(machine.legs):
        a, b, G = (np.asarray(v, dtype=float) for v in (leg.axis, leg.platform_point, leg.rail_origin))
        m = R_xy @ b
        A[:, k] = np.stack([np.full(n, a[0]), np.full(n, a[1]), m[:, 0] * a[0] + m[:, 1] * a[1],
                            m[:, 0] * a[1] - m[:, 1] * a[0]], axis=1)
        rhs[:, k] = G @ a - (z + m[:, 2]) * a[2]
    U, s, Vt = np.linalg.svd(A)
    flat = ~(s[:, 2] > 1e-12 * s[:, 0])  # the three equations dependent: no closed form (refused)
    s[flat] = 1.0
    p = np.einsum("nki,nk->ni", Vt[:, :3], np.einsum("nij,ni->nj", U, rhs) / s)
    v = Vt[:, 3]
    qa = v[:, 2] ** 2 + v[:, 3] ** 2
    qb = 2.0 * (p[:, 2] * v[:, 2] + p[:, 3] * v[:, 3])
    qc = p[:, 2] ** 2 + p[:, 3] ** 2 - 1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        disc = qb * qb - 4.0 * qa * qc
        disc[np.abs(disc) <= 64 * np.finfo(float).eps * (qb * qb + 4.0 * qa * (qc + 2.0))] = 0.0  # a double root
        root = np.sqrt(disc)
        sols = [p + ((-qb + sign * root) / (2.0 * qa))[:, None] * v for sign in (1.0, -1.0)]
    rz = np.stack([np.arctan2(x[:, 3], x[:, 2]) for x in sols], axis=1)
    pick = np.argmin(np.where(np.isnan(rz), np.inf, np.abs(rz)), axis=1)
    best = np.where((pick == 0)[:, None], sols[0], sols[1])
    best[flat] = np.nan
    return best[:, 0], best[:, 1], np.arctan2(best[:, 3], best[:, 2])


def solve_prs(machine: PRSMachine, coordinates: ArrayLike, branch: str = "+++") -> PRSConfiguration:
    """The parasitic motions and the inverse kinematics of ``machine`` at (z, rx, ry) (3,) or
    (n, 3), m and rad (module docstring); refused poses are marked in ``why``, never raised."""
    s = np.atleast_2d(np.asarray(coordinates, dtype=float))
    if s.ndim != 2 or s.shape[1] != 3:
        raise ValueError(f"a 3-PRS pose is (z, rx, ry): shape (n, 3), got {np.shape(coordinates)}")
    if len(branch) != 3 or set(branch) - set("+-"):
        raise ValueError(f"a 3-PRS branch is three '+' or '-' characters (one per leg), got {branch!r}")
    n = len(s)
    R_xy = rotation_matrices(np.stack([s[:, 1], s[:, 2], np.zeros(n)], axis=1))
    x, y, rz = _parasitic(machine, s[:, 0], R_xy)
    poses = np.stack([x, y, s[:, 0], s[:, 1], s[:, 2], rz], axis=1)
    R = rotation_matrices(poses[:, 3:])
    P = poses[:, :3]
    points, q, shortfall, why = {"P": P}, np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3), dtype=int)
    for k, leg in enumerate(machine.legs):
        e, G = np.asarray(leg.rail, dtype=float), np.asarray(leg.rail_origin, dtype=float)
        A = P + R @ np.asarray(leg.platform_point, dtype=float)
        q[:, k], shortfall[:, k] = slider_travel(A - G, e, leg.bar_length, 1.0 if branch[k] == "+" else -1.0)
        why[:, k] = why_codes(shortfall[:, k], leg.bar_length)
        points[f"leg{k}.platform"], points[f"leg{k}.slider"] = A, G + q[:, k, None] * e
    no_root = np.isnan(rz)
    why[no_root] = NO_ORIENTATION
    config = PRSConfiguration(machine, branch, poses, R, q, points, shortfall, why, np.zeros(n), np.zeros(n))
    cm, pm = mark_singular(why, *prs_wrenches(config), machine.size)
    q[~np.all(why == 0, axis=1)] = np.nan
    return PRSConfiguration(machine, branch, poses, R, q, points, shortfall, why, cm, pm)


def prs_wrenches(config: PRSConfiguration) -> tuple[NDArray, NDArray]:
    """(W_a (n, 6, 3), W_c (n, 6, 3)) at P: each leg's unit force along its bar through A_k (the
    drive's) and along its revolute axis through A_k (the constraint's)."""
    P, n = config.points["P"], len(config.poses)
    Wa, Wc = [], []
    for k, leg in enumerate(config.machine.legs):
        A, S = config.points[f"leg{k}.platform"], config.points[f"leg{k}.slider"]
        Wa.append(line_wrench(unit(A - S), A, P))
        Wc.append(line_wrench(np.broadcast_to(np.asarray(leg.axis, dtype=float), (n, 3)), A, P))
    return np.stack(Wa, axis=2), np.stack(Wc, axis=2)


def prs_chains(config: PRSConfiguration) -> list[Chain]:
    """Every leg as a :class:`~analytic.spatial.chains.Chain` at the poses: the drive spring on
    the slider (its guide rigid), the revolute at S_k, the bar a beam link from S_k (clamped in
    the revolute's body, local z = a_k) to A_k, the spherical joint at A_k; end A_k."""
    out = []
    for k, leg in enumerate(config.machine.legs):
        A, S = config.points[f"leg{k}.platform"], config.points[f"leg{k}.slider"]
        a = np.asarray(leg.axis, dtype=float)
        parts = []
        if leg.drive is not None:
            parts.append(DriveSpring(leg.drive, leg.rail))
        if leg.bar is not None:
            parts.append(Link(leg.bar, S, A, a))
        joints = (Joint("R", S, a[None]), Joint("S", A))
        out.append(Chain(tuple(parts), joints, end=A, name=leg.name or f"leg {k + 1}"))
    return out
