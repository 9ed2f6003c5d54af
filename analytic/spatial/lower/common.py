"""What the three-legged machines of this package share: the codes of their refused poses and
the lines that name them, the marking of constraint and parallel singularities, a machine's
size and leg count."""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ...parts import DescriptionError
from .legs import REACH, SERIAL, smallest_singular_ratio

NO_ORIENTATION, CONSTRAINT, PARALLEL = 3, 4, 5
"""Why codes beyond REACH and SERIAL (per leg, :mod:`.legs`), for every leg of a pose: no
platform orientation meets the legs' constraints (3-PRS), the constraint wrenches dependent (the
platform gains a DOF with the drives locked), the six wrenches dependent."""
SINGULAR_RTOL = 1e-9
"""s_min / s_max of the wrenches (forces times the machine's size) below which a pose is refused."""
WHY_TEXT = {REACH: "out of reach", SERIAL: "serial singularity: {serial}",
            NO_ORIENTATION: "no platform orientation meets the three legs' planes",
            CONSTRAINT: "constraint singularity: the legs' constraint wrenches are dependent",
            PARALLEL: "parallel singularity: the actuation and constraint wrenches are dependent"}


class ThreeLegged:
    """A machine of three legs, each with a ``platform_point`` (platform frame, m)."""

    what = "machine"

    @property
    def size(self) -> float:
        """m: the largest |b_k| (the moment arms' scale)."""
        return max(float(np.linalg.norm(leg.platform_point)) for leg in self.legs) or 1.0

    def _check_count(self) -> None:
        if len(self.legs) != 3:
            raise DescriptionError("legs", f"a {self.what} has 3 legs, got {len(self.legs)}")


class Refusals:
    """A configuration with ``why`` (n, 3) codes; ``serial`` what a leg's serial singularity is."""

    serial = "its rod is normal to its rail, or lies in its crank's plane"

    @property
    def reachable(self) -> NDArray:
        return np.all(self.why == 0, axis=1)

    def reasons(self) -> list[str]:
        """One line per pose naming the first refused leg and why ("" where reached)."""
        out = []
        for row in self.why:
            bad = np.flatnonzero(row)
            out.append("" if bad.size == 0 else
                       f"leg {bad[0] + 1}: {WHY_TEXT[int(row[bad[0]])].format(serial=self.serial)}")
        return out


def mark_singular(why: NDArray, actuation: NDArray, constraint: NDArray, size: float) -> tuple[NDArray, NDArray]:
    """Mark (in place, on poses every leg reaches) CONSTRAINT and PARALLEL in ``why`` (n, 3) from
    the unit wrenches at P (n, 6, 3) each; returns the margins (constraint, parallel) (n,)."""
    cm = smallest_singular_ratio(constraint, size)
    pm = smallest_singular_ratio(np.concatenate([actuation, constraint], axis=2), size)
    ok = np.all(why == 0, axis=1)
    why[ok & (pm < SINGULAR_RTOL)] = PARALLEL
    why[ok & (cm < SINGULAR_RTOL)] = CONSTRAINT
    return cm, pm
