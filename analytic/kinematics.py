"""Inverse kinematics of the 2PRR-PPR machine (Eq. 3-4, with the corrections of paper.md).

Chain 1 (right): nut N1 = (a, q1) on the rail y = +a, revolute R1 = (a - d1, q1), bar R1-A.
Chain 2 (left):  nut N2 = (-a, q2), revolute R2 = (-(a - d2), q2), bar R2-B.
Chain 3: guide rod N31-N32 at height z_C between the rails, carriage at C, q3 = a - d3 - y_C.

    q1 = z_A +/- sqrt(b1^2 - (a - d1 - y_A)^2)
    q2 = z_B +/- sqrt(b2^2 - (y_B + a - d2)^2)
    q3 = a - d3 - y_C

Everything is vectorized over poses: a pose array has shape (n, 3) holding (y, z, phi) in m, m, rad.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .geometry import RobotParameters, platform_points
from .precision import real_array
from .reach import raise_unreachable

BRANCHES: tuple[str, ...] = ("++", "--", "+-", "-+")
"""Branch labels: signs of the square roots in q1 and q2, in Table 2's order #1..#4."""


def as_poses(pose: ArrayLike) -> NDArray[np.float64]:
    """Poses as an (n, 3) float array of (y, z, phi), m, m, rad (long double stays long double)."""
    poses = np.atleast_2d(real_array(pose))
    if poses.ndim != 2 or poses.shape[1] != 3:
        raise ValueError(f"a pose array must have shape (n, 3) of (y, z, phi), got {np.shape(pose)}")
    return poses


@dataclass(frozen=True)
class Configuration:
    """One inverse-kinematics solution (one branch) for n poses.

    Attributes
    ----------
    branch : str
        "++", "--", "+-" or "-+".
    poses : (n, 3) ndarray
        (y, z, phi) of the tool point P, m, m, rad.
    q : (n, 3) ndarray
        Actuated joint positions q1, q2 (nut heights, m) and q3 (carriage, m); NaN where
        the pose is out of reach.
    points : dict of str to (n, 2) ndarray
        P, A, B, C (platform); N1, R1, N2, R2 (nuts and revolutes of chains 1-2);
        N3 (the chain-3 carriage, at C), N31, N32 (ends of the guide rod on the rails), m.
    shortfall : (n, 3) ndarray
        How far each chain is out of reach, m: |y_A - y_R1| - b1, |y_B - y_R2| - b2 and
        |y_C| - a (the carriage must stay between the rails).  Reachable where all are < 0.
    bar_lengths : (2,) ndarray
        b1, b2, m.
    """

    branch: str
    poses: NDArray[np.float64]
    q: NDArray[np.float64]
    points: dict[str, NDArray[np.float64]]
    shortfall: NDArray[np.float64]
    bar_lengths: NDArray[np.float64]

    def take(self, index) -> "Configuration":
        """The configuration of a subset of the poses (a slice, an index array or a mask)."""
        from analytic.rows import take_rows

        if not isinstance(index, slice):  # the indices once, np.take for every array (analytic.rows)
            index = np.asarray(index)
            index = np.flatnonzero(index) if index.dtype == bool and index.shape == self.poses.shape[:1] else index
        return Configuration(self.branch, take_rows(self.poses, index), take_rows(self.q, index),
                             {k: take_rows(v, index) for k, v in self.points.items()}, take_rows(self.shortfall, index),
                             self.bar_lengths)

    @property
    def reachable(self) -> NDArray[np.bool_]:
        """(n,) bool: every chain reaches the pose."""
        return np.all(self.shortfall < 0.0, axis=1)

    @property
    def transmission(self) -> NDArray[np.float64]:
        """(n, 2): c1 = (q1 - z_A) / b1 and c2 = (q2 - z_B) / b2, the rail-wise share of each bar force."""
        zA, zB = self.points["A"][:, 1], self.points["B"][:, 1]
        return np.stack([(self.q[:, 0] - zA), (self.q[:, 1] - zB)], axis=1) / self.bar_lengths


def inverse_kinematics(
    params: RobotParameters, pose: ArrayLike, branch: str = "++", strict: bool = True
) -> Configuration:
    """Solve the inverse kinematics of n poses on one branch.

    Parameters
    ----------
    params : RobotParameters
    pose : (3,) or (n, 3) array_like
        (y, z, phi) of P, m, m, rad.
    branch : {"++", "--", "+-", "-+"}
        Signs of the square roots in q1 and q2.
    strict : bool
        Raise :class:`UnreachablePoseError` for the first pose out of reach; with False,
        out-of-reach poses get NaN in ``q`` and a positive ``shortfall``.

    Returns
    -------
    Configuration

    Examples
    --------
    >>> import numpy as np
    >>> conf = inverse_kinematics(RobotParameters(), [0.15, 0.30, np.radians(20.0)])
    >>> conf.q.round(4).tolist()
    [[1.1271, 0.9551, 0.3092]]
    """
    if branch not in BRANCHES:
        raise ValueError(f"unknown branch {branch!r}: use one of {', '.join(BRANCHES)}")
    poses = as_poses(pose)
    pts = platform_points(params, poses[:, 0], poses[:, 1], poses[:, 2])
    A, B, C = pts["A"], pts["B"], pts["C"]
    real = poses.dtype.type  # the parameters in the working precision, before any arithmetic
    a, d1, d2, d3, b1, b2 = (real(getattr(params, k)) for k in ("a", "d1", "d2", "d3", "b1", "b2"))
    y_R1, y_R2 = a - d1, -(a - d2)
    run1, run2 = y_R1 - A[:, 0], B[:, 0] - y_R2
    shortfall = np.stack([np.abs(run1) - b1, np.abs(run2) - b2, np.abs(C[:, 0]) - a], axis=1)
    if strict:
        raise_unreachable(poses, shortfall, lambda rows: unreachable_reasons(rows, params))
    with np.errstate(invalid="ignore"):
        rise1 = np.sqrt(b1 * b1 - run1 * run1)
        rise2 = np.sqrt(b2 * b2 - run2 * run2)
    sign1 = 1.0 if branch[0] == "+" else -1.0
    sign2 = 1.0 if branch[1] == "+" else -1.0
    q1 = A[:, 1] + sign1 * rise1
    q2 = B[:, 1] + sign2 * rise2
    q3 = a - d3 - C[:, 0]
    q = np.stack([q1, q2, q3], axis=1)
    q[np.any(shortfall >= 0.0, axis=1)] = np.nan
    points = dict(pts)
    fixed_y = {"N1": a, "R1": y_R1, "N2": -a, "R2": y_R2, "N31": a, "N32": -a}
    heights = {"N1": q[:, 0], "R1": q[:, 0], "N2": q[:, 1], "R2": q[:, 1], "N31": C[:, 1], "N32": C[:, 1]}
    block = np.empty((len(fixed_y), len(poses), 2), dtype=poses.dtype)
    for k, (name, y) in enumerate(fixed_y.items()):
        block[k, :, 0] = y
        block[k, :, 1] = heights[name]
        points[name] = block[k]
    points["N3"] = C.copy()
    return Configuration(
        branch=branch, poses=poses, q=q, points=points, shortfall=shortfall,
        bar_lengths=np.array([params.b1, params.b2]),
    )


def all_solutions(params: RobotParameters, pose: ArrayLike, strict: bool = True) -> list[Configuration]:
    """The four inverse-kinematics solutions, in Table 2's order ("++", "--", "+-", "-+")."""
    return [inverse_kinematics(params, pose, branch, strict=strict) for branch in BRANCHES]


_CHAIN_TEXT = {
    0: "chain 1 (right, bar R1-A): |y_R1 - y_A| = {run:.6g} m exceeds b1 = {limit:.6g} m",
    1: "chain 2 (left, bar R2-B): |y_B - y_R2| = {run:.6g} m exceeds b2 = {limit:.6g} m",
    2: "chain 3 (carriage at C): |y_C| = {run:.6g} m is outside the rails at +/-a = {limit:.6g} m",
}


def unreachable_reason(shortfall: NDArray, params: RobotParameters) -> str:
    """One line naming the first chain of a pose that is out of reach, from its shortfall row (3,)."""
    return unreachable_reasons(np.asarray(shortfall)[None], params)[0]


def unreachable_reasons(shortfall: NDArray, params: RobotParameters) -> list[str]:
    """:func:`unreachable_reason` of every row of ``shortfall`` (n, 3) ("" where reachable); the
    chain of each pose found by array operations, only the text per pose."""
    shortfall = np.asarray(shortfall, dtype=float)
    out = shortfall >= 0.0
    chain = np.argmax(out, axis=1)
    limits = np.array([params.b1, params.b2, params.a])
    value = shortfall[np.arange(len(shortfall)), chain].tolist()
    texts = []
    for hit, k, short in zip(out.any(axis=1).tolist(), chain.tolist(), value):
        if not hit:
            texts.append("")
        elif short == 0.0:  # exactly at the limit: a bar fully stretched, the carriage at a rail
            what = ("chain 1 (right, bar R1-A)", "chain 2 (left, bar R2-B)", "chain 3 (carriage at C)")[k]
            texts.append(f"unreachable: {what} is exactly at its reach limit {limits[k]:.6g} m (fully stretched: "
                         "a serial singularity, refused)")
        else:
            text = _CHAIN_TEXT[k].format(run=short + limits[k], limit=limits[k])
            texts.append(f"unreachable: {text} -- out of reach by {short:.6g} m")
    return texts


def serial_margin(config: Configuration) -> NDArray[np.float64]:
    """(n, 3) angle (rad, 0 to pi/2) of each chain from its serial singularity: for chains 1
    and 2 the angle between the bar and the rail's normal e_y, arccos(|y_A - y_R1| / b1) (the
    bar fully stretched normal to its vertical rail at 0); NaN for chain 3 (its carriage has
    none, only the ends of its rails) and for poses out of reach."""
    pts = config.points
    out = np.full((len(config.poses), 3), np.nan)
    for k, (corner, joint) in enumerate((("A", "R1"), ("B", "R2"))):
        run = np.abs(pts[corner][:, 0] - pts[joint][:, 0]).astype(float)
        with np.errstate(invalid="ignore"):
            out[:, k] = np.arccos(np.clip(run / float(config.bar_lengths[k]), 0.0, 1.0))
    out[~np.isfinite(config.q).all(axis=1)] = np.nan
    return out
