"""What every described machine -- planar (:mod:`compare.models.described`) or spatial
(:mod:`compare.models.spatial`) -- answers the same way from its legs: its description in the
report, the units of its actuated joints, whether it has beams, and every branch's
inverse-kinematics solution at a pose."""
from __future__ import annotations

from typing import Any

from numpy.typing import NDArray


class LeggedMachine:
    """The part of a described machine's :class:`~compare.models.machine.Machine` that reads
    only its legs.  Subclasses give ``ROTARY`` (the leg types whose actuated joint is a revolute)
    and :meth:`_solve` (their inverse kinematics)."""

    ROTARY: tuple[str, ...] = ()

    def _solve(self, pose: NDArray, branch: str):
        raise NotImplementedError

    def closed_form(self, detail) -> bool:
        """Whether the analytic model covers the FE model with ``detail``: only as described."""
        return not detail.relaxed

    @property
    def has_beams(self) -> bool:
        return any(leg.bar is not None or leg.crank is not None for leg in self.machine.legs)

    def description(self) -> dict[str, Any] | None:
        machine = self.machine
        return {"name": machine.name or "-".join(leg.type for leg in machine.legs),
                "legs": [leg.type for leg in machine.legs],
                "dof": machine.n_dof,
                "actuator_units": ["N m" if leg.type in self.ROTARY else "N" for leg in machine.legs],
                "beams": self.has_beams}

    def joint_units(self) -> list[str]:
        return ["rad" if leg.type in self.ROTARY else "m" for leg in self.machine.legs]

    def solutions(self, pose: NDArray) -> list:
        """Every branch's solution at ``pose`` that reaches it, branch order."""
        out = []
        for branch in self.machine.branches:
            config = self._solve(pose, branch)
            if config.reachable[0]:
                out.append(config)
        return out
