"""The parts the paper takes as rigid or ideal, as a user can relax them (issue: "what each
modelling assumption costs"), and the closed-form compliance terms where statics allow them.

Switches (each None = the paper's assumption):

- ``platform``: the platform as beams A-P, P-B, B-C, C-A instead of rigid;
- ``offsets``: the nut blocks N_i-R_i as cantilever beams instead of rigid links;
- ``guide_rods``: the double guide rod N31-N32 of chain 3 as a beam clamped in two blocks that
  slide on the rails, ball screw 3 between carriage and rod;
- ``columns``: the two rails as columns clamped at z = ``column_base_z``, carrying the nuts;
- ``joints``: the bar-end revolutes (R1, A, R2, B) with a rotational stiffness (N m/rad) or
  ``"clamped"``, instead of ideal pins.

Closed forms (Castigliano, each part statically determinate given the bar forces):

- offset i, a horizontal cantilever of length d_i clamped at the nut and loaded at R_i by the
  bar force F e (e = (A - R) / b): U = F^2 (d e_y^2 / (E A) + d^3 e_z^2 / (3 E I)) / 2;
- column i, a vertical cantilever of height h = q_i - z_base loaded at the nut by the force
  F e and the moment M = r_y F e_z (r = R - N, the offset): with the global flexibility
  [[h^3/3EI, -h^2/2EI], [-h^2/2EI, h/EI]] for (F_y, M) and h/EA for F_z;
- the guide rod, loaded along its axis by F_Cy at y_C and held by both blocks: its two parts
  act in parallel, k = E A (1 / (a - y_C) + 1 / (a + y_C)).

No closed form is offered for the platform or the joints (statically indeterminate), nor for
columns and guide rods together (the rod ends load the columns: indeterminate too).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from .geometry import RobotParameters
from .kinematics import Configuration

SWITCHES = ("platform", "offsets", "guide_rods", "columns", "joints")
"""The relaxable assumptions, in the order the cumulative report relaxes them."""


@dataclass(frozen=True)
class MemberSection:
    """A uniform beam section: E (Pa), A (m^2), I (m^4, in-plane bending), and where it came from."""

    E: float
    A: float
    I: float
    source: str = ""


DEFAULT_SECTIONS: dict[str, MemberSection] = {
    "platform": MemberSection(
        200e9, 0.03 * 0.1, 0.03 * 0.1**3 / 12,
        "steel plate 30 mm thick, members 100 mm deep in the plane (a guess: the paper gives no platform section)"),
    "offsets": MemberSection(
        200e9, 0.1 * 0.1, 0.1**4 / 12,
        "solid steel nut block 100 x 100 mm (a guess: the paper gives only the offset length d)"),
    "guide_rods": MemberSection(
        200e9, 2 * np.pi * 0.02**2, 2 * np.pi * 0.04**4 / 64,
        "two 40 mm steel guide shafts (a common linear-guide size; a guess)"),
    "columns": MemberSection(
        200e9, 0.3**2 - 0.26**2, (0.3**4 - 0.26**4) / 12,
        "steel box column 300 x 300 x 20 mm, as on a medium machine tool (a guess: the paper draws columns, no size)"),
}
DEFAULT_JOINT_STIFFNESS = 1.0e5
"""N m/rad: a plausible rotational stiffness of a preloaded bearing pair (a guess)."""


@dataclass(frozen=True)
class Detail:
    """Which of the paper's assumptions are relaxed, with the sections used (None: rigid/ideal)."""

    platform: MemberSection | None = None
    offsets: MemberSection | None = None
    guide_rods: MemberSection | None = None
    columns: MemberSection | None = None
    joints: float | str | None = None
    column_base_z: float = 0.0

    @property
    def relaxed(self) -> tuple[str, ...]:
        """The switches that are on, in :data:`SWITCHES` order."""
        return tuple(name for name in SWITCHES if getattr(self, name) is not None)

    def only(self, names) -> "Detail":
        """This detail with only ``names`` switched on (the others back to the paper's assumption)."""
        return replace(self, **{name: getattr(self, name) if name in names else None for name in SWITCHES})

    @property
    def closed_form(self) -> bool:
        """True where the analytic model has the closed-form terms of every relaxed part."""
        on = set(self.relaxed)
        return not ({"platform", "joints"} & on) and not {"columns", "guide_rods"} <= on

    def describe(self) -> str:
        return "paper-equivalent" if not self.relaxed else " + ".join(self.relaxed)


def structure_components(detail: Detail | None) -> tuple[str, ...]:
    """Names of the extra compliant components the analytic model gets from ``detail``."""
    if detail is None:
        return ()
    names = []
    if detail.offsets is not None:
        names += ["offset_1", "offset_2"]
    if detail.columns is not None:
        names += ["column_1", "column_2"]
    if detail.guide_rods is not None:
        names.append("guide_rod")
    return tuple(names)


def structure_compliances(params: RobotParameters, config: Configuration, detail: Detail) -> dict[str, NDArray]:
    """Per-pose compliance s (n,) of each extra component, to multiply its force (bar force for
    offsets and columns, F_Cy for the guide rod) squared; m/N."""
    if not detail.closed_form:
        raise ValueError(f"no closed form for {detail.describe()}: only offsets, columns or guide rods "
                         "(columns and guide rods not together)")
    pts, q = config.points, config.q
    out: dict[str, NDArray] = {}
    for chain, corner, b, d in ((1, "A", params.b1, params.d1), (2, "B", params.b2, params.d2)):
        e = (pts[corner] - pts[f"R{chain}"]) / b
        if detail.offsets is not None:
            s = detail.offsets
            out[f"offset_{chain}"] = d * e[:, 0] ** 2 / (s.E * s.A) + d**3 * e[:, 1] ** 2 / (3 * s.E * s.I)
        if detail.columns is not None:
            s = detail.columns
            h = q[:, chain - 1] - detail.column_base_z
            if np.any(h <= 0):
                raise ValueError(f"nut {chain} lies below the column base z = {detail.column_base_z} m")
            lever = (pts[f"R{chain}"] - pts[f"N{chain}"])[:, 0]   # r_y; r_z = 0
            m = lever * e[:, 1]                                  # M / F
            EI, EA = s.E * s.I, s.E * s.A
            out[f"column_{chain}"] = (h**3 / (3 * EI) * e[:, 0] ** 2 - 2 * h**2 / (2 * EI) * e[:, 0] * m
                                      + h / EI * m**2 + h / EA * e[:, 1] ** 2)
    if detail.guide_rods is not None:
        s = detail.guide_rods
        yC = pts["C"][:, 0]
        out["guide_rod"] = 1.0 / (s.E * s.A * (1.0 / (params.a - yC) + 1.0 / (params.a + yC)))
    return out
