"""The ``detail:`` block of a spatial machine's case (6-UPS, 6-PUS, 6-RUS): the switches that
relax the analytic model's two-force-leg assumption, read into a :class:`SpatialDetail`.

```yaml
detail:
  joints:                          # a bushing in series with each ideal joint, every leg
    universal: {k_trans: 2.0e8, k_rot: 5.0e4}     # N/m, N m/rad (isotropic shorthand)
    spherical: {stiffness: [[...6 rows of 6...]]} # a 6x6 on (dx, dy, dz, rx, ry, rz), ground axes
  offsets:                         # a joint's centre off the leg's axis (spherical and/or universal)
    spherical: [0.0, 0.02, 0.0]    # e, m, platform frame: S = A + R e
    universal: [0.015, 0.0, 0.0]   # m, ground frame (UPS, PUS legs): the universal joint at U + e
    lever: {E: 210.0e9, area: 4.0e-4, Iy: 1.0e-8, Iz: 1.0e-8, J: 2.0e-8}   # default: rigid
```

A bushing's matrix is the stiffness of the leg's side relative to the joint's body at the joint's
centre, N/m, N/rad, N m/rad, in ground axes (the same at every pose; the shorthand is the same
in any axes): symmetric and positive definite, else refused.  Offsets bend the legs, so every
leg needs its bar's (UPS) or rod's (PUS, RUS) section; the universal joint's offset is read for
UPS and PUS legs (an RUS leg's universal joint sits on its crank's end: refused).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from analytic.spatial import SpaceBar, SpatialMachine

from compare.casefiles.block_parts import vector
from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section
from compare.casefiles.yaml12 import short

SWITCHES = ("offsets", "joints")
"""The spatial switches in the order the assumption report relaxes them cumulatively."""
SYMMETRY_RTOL = 1e-9
"""|K - K^T| beyond this times max |K|: a bushing's matrix is not symmetric."""
BUSHING_KEYS = ("k_trans", "k_rot", "stiffness")


@dataclass(frozen=True)
class SpatialDetail:
    """The relaxed assumptions of a spatial case (None: the ideal part).

    universal, spherical : (6, 6) ndarray or None   the bushings' stiffness (module docstring)
    offset : (3,) ndarray or None                    e, m, platform frame (the spherical joint)
    universal_offset : (3,) ndarray or None          m, ground frame (the universal joint)
    lever : SpaceBar or None                         the levers from the bar's ends to the offset
                                                     joints (None: rigid)
    """

    universal: Any = None
    spherical: Any = None
    offset: Any = None
    universal_offset: Any = None
    lever: SpaceBar | None = None

    @property
    def relaxed(self) -> tuple[str, ...]:
        """The switches that are on, in :data:`SWITCHES` order."""
        on = {"offsets": self.offset is not None or self.universal_offset is not None,
              "joints": self.universal is not None or self.spherical is not None}
        return tuple(name for name in SWITCHES if on[name])

    def only(self, names) -> "SpatialDetail":
        """This detail with only ``names`` switched on."""
        names = set(names)
        keep_joints, keep_offsets = "joints" in names, "offsets" in names
        return replace(self, universal=self.universal if keep_joints else None,
                       spherical=self.spherical if keep_joints else None,
                       offset=self.offset if keep_offsets else None, lever=self.lever if keep_offsets else None,
                       universal_offset=self.universal_offset if keep_offsets else None)

    @property
    def closed_form(self) -> bool:
        """The analytic side carries every switch: the leg-chain model takes bushings, offsets and
        the lever (:mod:`analytic.spatial.leg_detail`)."""
        return True

    def describe(self) -> str:
        return "as described" if not self.relaxed else " + ".join(self.relaxed)


def _bushing(raw: Any, path: str) -> np.ndarray:
    """A 6x6 bushing stiffness from {k_trans, k_rot} or {stiffness: 6x6}."""
    block = Section(raw, path, BUSHING_KEYS)
    if block.has("stiffness"):
        for key in ("k_trans", "k_rot"):
            if block.has(key):
                raise CaseError(f"{block.key_path(key)}: give either stiffness (a 6x6) or k_trans and k_rot, "
                                "not both", block.key_path(key))
        where = block.key_path("stiffness")
        rows = block.raw("stiffness")
        if not isinstance(rows, (list, tuple)) or len(rows) != 6:
            raise CaseError(f"{where}: must be 6 rows of 6 numbers (N/m, N/rad, N m/rad), got {short(rows)}", where)
        K = np.array([vector(row, f"{where}[{i}]", 6, "a row of 6 numbers") for i, row in enumerate(rows)])
        block.close()
        top = float(np.abs(K).max())
        asym = float(np.abs(K - K.T).max())
        if not top > 0 or asym > SYMMETRY_RTOL * top:
            i, j = np.unravel_index(int(np.argmax(np.abs(K - K.T))), K.shape)
            raise CaseError(f"{where}: a bushing's stiffness must be symmetric: [{i}][{j}] = {K[i, j]:g} but "
                            f"[{j}][{i}] = {K[j, i]:g}", where)
        smallest = float(np.linalg.eigvalsh(0.5 * (K + K.T))[0])
        if not smallest > 1e-12 * top:
            raise CaseError(f"{where}: a bushing's stiffness must be positive definite (its smallest eigenvalue is "
                            f"{smallest:.3g}): a direction it does not resist is a loose joint -- give it a stiffness",
                            where)
        return 0.5 * (K + K.T)
    k_trans = block.number("k_trans", positive=True)
    k_rot = block.number("k_rot", positive=True)
    block.close()
    return np.diag([k_trans] * 3 + [k_rot] * 3)


def _joints(section: Section) -> dict[str, Any]:
    out = {name: _bushing(section.raw(name), section.key_path(name))
           for name in ("universal", "spherical") if section.has(name)}
    section.close()
    if not out:
        raise CaseError(f"{section.path}: give universal and/or spherical (a bushing {{k_trans, k_rot}} or "
                        "{stiffness: 6x6})", section.path)
    return out


def _lever(raw: Any, path: str) -> SpaceBar | None:
    if raw == "rigid":
        return None
    from compare.casefiles.spatial_block import _link

    block = Section(raw, path)
    if block.has("length"):
        raise CaseError(f"{block.key_path('length')}: a lever runs from the bar's end to its offset joint: its "
                        "length is the offset's; leave length out", block.key_path("length"))
    _, bar = _link(block, ("bar-end", "joint"), False)
    if bar is None:
        raise CaseError(f"{path}: rigid or a section {{E, area, Iy, Iz, J}} (or E and section: {{shape, ...}})", path)
    return bar


def _offset(section: Section, joint: str, frame: str) -> np.ndarray | None:
    """The offset of ``joint``'s centre, (3,) m, or None where not given; zero refused."""
    if not section.has(joint):
        return None
    where = section.key_path(joint)
    e = np.array(vector(section.raw(joint), where, 3, f"an offset [x, y, z] in m ({frame} frame)"))
    if not np.any(e):
        raise CaseError(f"{where}: the offset [0, 0, 0] relaxes nothing: give the {joint} joint's centre off the "
                        f"leg's axis, or leave {joint} out", where)
    return e


def _offsets(section: Section, machine: SpatialMachine) -> dict[str, Any]:
    e, e_u = _offset(section, "spherical", "platform"), _offset(section, "universal", "ground")
    if e is None and e_u is None:
        raise CaseError(f"{section.path}: give spherical (an offset in the platform frame) and/or universal (in the "
                        "ground frame), m", section.path)
    lever = _lever(section.raw("lever", "rigid"), section.key_path("lever"))
    section.close()
    rotary = [k for k, leg in enumerate(machine.legs) if leg.type == "RUS"]
    if e_u is not None and rotary:
        where = section.key_path("universal")
        raise CaseError(f"{where}: leg {rotary[0] + 1} is an RUS leg, whose universal joint sits on its crank's end "
                        "(the crank is the lever there): offset its spherical joint instead", where)
    for k, leg in enumerate(machine.legs):
        if leg.bar is None:
            what = "bar" if leg.type == "UPS" else "rod"
            raise CaseError(f"{section.path}: an offset bends leg {k + 1}'s {what}, which has no section (rigid): give "
                            f"machine.legs[{k}].bar its E and section", section.path)
    return {"offset": e, "universal_offset": e_u, "lever": lever}


def parse_spatial_detail(detail: Section, machine: SpatialMachine) -> SpatialDetail:
    """``detail:`` of a spatial case: ``joints`` and/or ``offsets`` (module docstring); unknown
    keys, wrong shapes and a bushing that is not symmetric positive definite refused by key path."""
    values: dict[str, Any] = {}
    if detail.has("joints"):
        values.update(_joints(detail.section("joints")))
    if detail.has("offsets"):
        values.update(_offsets(detail.section("offsets"), machine))
    detail.close()
    if not values:
        raise CaseError(f"{detail.path}: switches nothing on; for a spatial machine give joints (bushings at the "
                        "universal and/or spherical joints) and/or offsets (the spherical joint off the leg's axis)",
                        detail.path)
    return SpatialDetail(**values)


__all__ = ["SWITCHES", "SpatialDetail", "parse_spatial_detail"]
