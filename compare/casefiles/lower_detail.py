"""The ``detail:`` block of a machine of lower mobility (3-PRS, Delta / Orthoglide, Tricept): the
switches that relax the analytic model's ideal joints and a Delta's rigid cross-bars, read into
a :class:`LowerDetail`.

```yaml
detail:
  joints:                          # a bushing in series with every joint of that kind
    revolute: {k_trans: 2.0e8, k_rot: 5.0e4}      # N/m, N m/rad (3-PRS: the revolute on the slider)
    universal: {k_trans: 1.0e8, k_rot: 2.0e4}     # Delta: the rods' proximal joints; Tricept: every one
    spherical: {stiffness: [[...6 rows of 6...]]} # a 6x6 on (dx, dy, dz, rx, ry, rz), ground axes
  cross_bars: {E: 70.0e9, G: 26.0e9, section: {shape: rectangle, b: 0.01, h: 0.02}}   # Delta only
  platform: {E: 70.0e9, G: 26.0e9, section: {shape: rectangle, b: 0.03, h: 0.01}}     # 3-PRS, Delta
```

A bushing is the stiffness of the joint's leg side relative to its other body at the joint's
centre (N/m, N/rad, N m/rad, ground axes, the same at every pose), symmetric positive definite
(:func:`compare.casefiles.spatial_detail._bushing`).  The joints a machine has: a 3-PRS revolute
and spherical; a Delta universal (a rod's proximal end) and spherical (its distal end); a Tricept
universal (its UPS legs' and its central leg's) and spherical; any other is refused by key path.
``cross_bars`` makes a Delta's cross-bars beams of that section (E, G, area, Iy, Iz, J or
section; local z in the parallelogram's plane), each half a cantilever from its cross-bar's
midpoint.  ``platform`` (3-PRS, Delta) makes the platform a star of spokes of that section from P
to each leg's platform point, local z the platform's normal (Iy: bending out of its plane).  The
analytic model carries every switch (:mod:`analytic.spatial.lower.detail`).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from analytic.spatial import SpaceBar
from analytic.spatial.lower.detail import JOINTS

from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section
from compare.casefiles.spatial_detail import _bushing

SWITCHES = ("platform", "cross_bars", "joints")
"""The switches in the order the assumption report relaxes them cumulatively."""
JOINT_NAMES = ("revolute", "universal", "spherical")
HAS = JOINTS
"""The joints of each machine kind a bushing may sit in series with (its passive joints)."""
WHERE = {"3-PRS": "its legs' revolute (on the slider) and spherical (on the platform) joints",
         "Delta": "its rods' universal (proximal) and spherical (distal) joints; the actuated joint's yield is its "
                  "drive (machine.legs[k].drive)",
         "Tricept": "its UPS legs' universal and spherical joints and its central universal joint"}


@dataclass(frozen=True)
class LowerDetail:
    """The relaxed assumptions of a lower-mobility case (None: the ideal part).

    revolute, universal, spherical : (6, 6) ndarray or None   the bushings' stiffness
    cross_bars : SpaceBar or None                              a Delta's cross-bars as beams
    platform : SpaceBar or None                                the platform's spokes from P
    """

    revolute: Any = None
    universal: Any = None
    spherical: Any = None
    cross_bars: SpaceBar | None = None
    platform: SpaceBar | None = None

    @property
    def relaxed(self) -> tuple[str, ...]:
        """The switches that are on, in :data:`SWITCHES` order."""
        on = {"platform": self.platform is not None, "cross_bars": self.cross_bars is not None,
              "joints": any(getattr(self, name) is not None for name in JOINT_NAMES)}
        return tuple(name for name in SWITCHES if on[name])

    def only(self, names) -> "LowerDetail":
        """This detail with only ``names`` switched on."""
        names = set(names)
        joints = {name: getattr(self, name) if "joints" in names else None for name in JOINT_NAMES}
        return replace(self, cross_bars=self.cross_bars if "cross_bars" in names else None,
                       platform=self.platform if "platform" in names else None, **joints)

    @property
    def bushings(self) -> dict[str, np.ndarray]:
        """{joint: (6, 6)} of the joints with a bushing (the FE builder's ``bushings``)."""
        return {name: getattr(self, name) for name in JOINT_NAMES if getattr(self, name) is not None}

    @property
    def closed_form(self) -> bool:
        """The analytic side carries every switch (:mod:`analytic.spatial.lower.detail`)."""
        return True

    def describe(self) -> str:
        return "as described" if not self.relaxed else " + ".join(self.relaxed)


def _joints(section: Section, kind: str) -> dict[str, Any]:
    for name in JOINT_NAMES:
        if section.has(name) and name not in HAS[kind]:
            where = section.key_path(name)
            raise CaseError(f"{where}: a {kind} has no passive {name} joint to put a bushing in series with "
                            f"(bushings go in {WHERE[kind]})", where, at_key=True)
    out = {name: _bushing(section.raw(name), section.key_path(name)) for name in HAS[kind] if section.has(name)}
    section.close()
    if not out:
        raise CaseError(f"{section.path}: give {' and/or '.join(HAS[kind])} (a bushing {{k_trans, k_rot}} or "
                        "{stiffness: 6x6})", section.path)
    return out


def _beam(detail: Section, key: str, what: str, ends: tuple[str, str], length_is: str) -> SpaceBar:
    """The section of ``key`` (cross_bars, platform): a SpaceBar; rigid, a length, no E refused."""
    from compare.casefiles.spatial_block import _link

    where = detail.key_path(key)
    raw = detail.raw(key)
    if not isinstance(raw, dict):
        raise CaseError(f"{where}: the {what}' section {{E, G, area, Iy, Iz, J}} (or E, G and section: "
                        f"{{shape, ...}}); rigid is the model as described: leave {key} out", where)
    block = Section(raw, where)
    if block.has("length"):
        raise CaseError(f"{block.key_path('length')}: {length_is}: leave length out", block.key_path("length"))
    _, bar = _link(block, ends, False)
    if bar is None:
        raise CaseError(f"{where}: give the {what}' E and section (E, G, area, Iy, Iz, J or section: {{shape, ...}})",
                        where)
    return bar


def _cross_bars(detail: Section, kind: str) -> SpaceBar:
    where = detail.key_path("cross_bars")
    if kind != "Delta":
        raise CaseError(f"{where}: only a Delta's (or Orthoglide's) parallelograms have cross-bars; a {kind} has none",
                        where, at_key=True)
    return _beam(detail, "cross_bars", "cross-bars", ("midpoint", "joint"), "a cross-bar is as long as the "
                 "parallelogram's cross_bar vector (machine.legs[k].parallelogram.cross_bar)")


def _platform(detail: Section, machine) -> SpaceBar:
    where = detail.key_path("platform")
    if machine.kind == "Tricept":
        raise CaseError(f"{where}: a Tricept's platform stays rigid (its UPS legs are the full-mobility machine's); "
                        "relax its joints", where, at_key=True)
    for k, leg in enumerate(machine.model.legs):
        b = np.asarray(leg.platform_point, dtype=float)
        if not np.linalg.norm(np.cross(b, [0.0, 0.0, 1.0])) > 1e-9 * max(np.linalg.norm(b), 1e-300):
            raise CaseError(f"{where}: leg {k + 1}'s platform point {tuple(float(v) for v in b)} is at P or on the "
                            "platform's z axis through it: a spoke from P there has no length or no section axes",
                            where)
    return _beam(detail, "platform", "platform spokes", ("P", "platform-point"),
                 "a spoke runs from P to a leg's platform point")


def parse_lower_detail(detail: Section, machine) -> LowerDetail:
    """``detail:`` of a lower-mobility case (``machine`` a
    :class:`~compare.casefiles.lower_block.LowerMachine`): ``joints`` and/or ``cross_bars``
    (module docstring); unknown keys, a joint the machine lacks, a bushing that is not symmetric
    positive definite refused by key path."""
    values: dict[str, Any] = {}
    if detail.has("joints"):
        values.update(_joints(detail.section("joints"), machine.kind))
    if detail.has("cross_bars"):
        values["cross_bars"] = _cross_bars(detail, machine.kind)
    if detail.has("platform"):
        values["platform"] = _platform(detail, machine)
    for key in ("offsets",):
        if detail.has(key):
            where = detail.key_path(key)
            raise CaseError(f"{where}: not an assumption study of a machine of lower mobility (its switches: joints, "
                            "platform, and a Delta's cross_bars)", where, at_key=True)
    detail.close()
    if not values:
        raise CaseError(f"{detail.path}: switches nothing on; give joints (bushings at {WHERE[machine.kind]})"
                        + (" and/or cross_bars (their section)" if machine.kind == "Delta" else ""), detail.path)
    return LowerDetail(**values)


__all__ = ["HAS", "LowerDetail", "SWITCHES", "parse_lower_detail"]
