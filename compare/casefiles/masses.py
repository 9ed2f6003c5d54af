"""The ``masses`` case block (docs/dynamics.md), SI."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from compare.casefiles.schema import Section


@dataclass(frozen=True)
class Masses:
    """The ``masses`` case block, SI.  Parts left out are massless (no default is invented).

    platform : (m kg, J kg m^2 about P) or None
    spindle : (m, J about its own centre, (r_y, r_z) m from P in the platform frame) or None
    carriage : kg on each actuated slider, nut or carriage (P-driven legs), or None
    bar_density, crank_density : kg/m^3 of the bars (the 2PRR-PPR's double bars, a machine's
        bars) and of a machine's bending cranks, or None
    gravity : (g_y, g_z) m/s^2 of the self-weight load case
    """

    platform: tuple[float, float] | None = None
    spindle: tuple[float, float, tuple[float, float]] | None = None
    carriage: float | None = None
    bar_density: float | None = None
    crank_density: float | None = None
    gravity: tuple[float, float] = (0.0, -9.81)

    def describe(self) -> dict[str, Any]:
        return {"platform": None if self.platform is None else {"m": self.platform[0], "J": self.platform[1]},
                "spindle": None if self.spindle is None else {"m": self.spindle[0], "J": self.spindle[1],
                                                              "at": list(self.spindle[2])},
                "carriages": self.carriage, "bar_density": self.bar_density, "crank_density": self.crank_density,
                "gravity": list(self.gravity)}

    @property
    def rigid_mass(self) -> float:
        """kg of the platform and the spindle."""
        return sum(part[0] for part in (self.platform, self.spindle) if part is not None)

    @property
    def legs_massless(self) -> bool:
        return self.carriage is None and self.bar_density is None and self.crank_density is None


def read_carriage(section: Section, key: str) -> float:
    """The carriage's mass at ``key`` of the ``masses`` block: a number or ``{m}`` (kg, > 0)."""
    raw = section.raw(key)
    if isinstance(raw, dict):  # {m: kg}
        part = Section(raw, section.key_path(key))
        value = part.number("m", positive=True)
        part.close()
        return value
    return section.number(key, positive=True)
