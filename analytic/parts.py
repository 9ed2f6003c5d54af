"""The parts every described machine is made of, planar or spatial: a drive's stiffness, the
error a description that cannot be built raises, and the closed form of a tapered link's
bending compliance."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class DescriptionError(ValueError):
    """A machine description that cannot be built; ``path`` names the key (``legs[1].rail``)."""

    def __init__(self, path: str, message: str):
        super().__init__(f"{path}: {message}" if path else message)
        self.path = path


@dataclass(frozen=True)
class Drive:
    """The actuator's stiffness at its joint: N/m for a prismatic joint, N m/rad for a revolute."""

    kind: str          # "linear" or "rotary"
    stiffness: float

    @property
    def compliance(self) -> float:
        return 1.0 / self.stiffness



def second_moment_integral(start: float, end: float) -> float:
    """int_0^1 (1 - t)^2 / I(t) dt for I(t) = start (1 - t) + end t, 1/m^4.

    With s = 1 - t and I = end (1 + x s), x = (start - end) / end: a power series in x where
    |x| < 1/2 (the closed form cancels there), else the closed form
    1/(2c) - a/c^2 + a^2/c^3 ln((a + c)/a), a = end, c = start - end.

    >>> round(second_moment_integral(2.0, 2.0) * 6, 12)  # 1 / (3 I)
    1.0
    """
    a, c = float(end), float(start) - float(end)
    x = c / a
    if abs(x) < 0.5:
        return sum((-x) ** k / (k + 3) for k in range(80)) / a
    return 1.0 / (2.0 * c) - a / c**2 + a**2 / c**3 * float(np.log1p(x))


def branch_strings(mode_legs: int) -> tuple[str, ...]:
    """Every branch string of a machine with ``mode_legs`` legs of two assembly modes, one
    character ("+" or "-") each, in leg order ("" when none has two).

    >>> branch_strings(2)
    ('++', '+-', '-+', '--')
    """
    out = [""]
    for _ in range(mode_legs):
        out = [b + s for b in out for s in "+-"]
    return tuple(out)


def components(machine) -> tuple[tuple[str, int], ...]:
    """(name, leg) of every compliant part of a described machine's legs -- bar_k, crank_k,
    drive_k (k from 1) -- in leg order: the parts whose energies the models report."""
    out = []
    for k, leg in enumerate(machine.legs):
        for part in ("bar", "crank", "drive"):
            if getattr(leg, part) is not None:
                out.append((f"{part}_{k + 1}", k))
    return tuple(out)
