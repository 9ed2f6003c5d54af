"""Poses out of reach: the one error every machine's inverse kinematics raises, naming the pose,
the chain (leg) and by how much."""
from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.typing import NDArray

from .errors import UnreachablePoseError


def pose_text(pose, n_dof: int = 3) -> str:
    """"pose y = .. m, z = .. m, phi = .. deg" (a point platform: no phi).

    >>> pose_text([0.1, 0.25, np.radians(30.0)]), pose_text([0.1, 0.25], n_dof=2)
    ('pose y = 0.1 m, z = 0.25 m, phi = 30 deg', 'pose y = 0.1 m, z = 0.25 m')
    """
    y, z = (float(v) for v in pose[:2])
    text = f"pose y = {y:.6g} m, z = {z:.6g} m"
    return text if n_dof == 2 else f"{text}, phi = {np.degrees(float(pose[2])):.6g} deg"


def raise_unreachable(poses: NDArray, shortfall: NDArray, reasons: Callable[[NDArray], list[str]],
                      n_dof: int = 3) -> None:
    """Raise :class:`~analytic.errors.UnreachablePoseError` for the first pose with a chain out of
    reach (``shortfall >= 0``); nothing if every pose is reachable.

    Parameters
    ----------
    poses : (n, n_dof) array
        The poses (m, rad).
    shortfall : (n, chains) array
        How far (m) each chain is out of reach at each pose; < 0 where it reaches.
    reasons : callable
        ``reasons(rows)`` -> one line per row of ``shortfall`` (k, chains): "unreachable: ..."
        for a pose out of reach, any other text for a singular one ("" where reachable).
    n_dof : int
        3 (y, z, phi) or 2 (a point platform).
    """
    bad = np.argwhere(shortfall >= 0.0)
    if bad.size == 0:
        return
    index, chain = (int(v) for v in bad[0])
    where = pose_text(poses[index], n_dof)
    if len(poses) > 1:
        where = f"pose #{index} ({where})"
    reason = reasons(shortfall[index:index + 1])[0]
    if reason.startswith("unreachable: "):
        message = f"unreachable {where}: {reason.removeprefix('unreachable: ')}"
    else:
        message = f"singular {where}: {reason}"
    raise UnreachablePoseError(message, chain=chain + 1, shortfall=float(shortfall[index, chain]))
