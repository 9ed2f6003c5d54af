"""The work a case may ask for, capped before anything is allocated.

Each cap is documented in docs/case-files.md ("Limits") and can be changed for one run with
``--limit NAME=N`` (repeatable) or, except ``case_bytes``, with the case key ``limits: {NAME: N}``.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from compare.casefiles.errors import CaseError


@dataclass(frozen=True)
class Limits:
    """Caps on input sizes and on the work of one run.

    Attributes
    ----------
    case_bytes : int
        Size of the case file.
    csv_bytes : int
        Size of a trajectory CSV file.
    points : int
        Poses of a trajectory (circle, line, list or CSV rows) or points of a workspace grid.
    elements_per_bar : int
        ``fem.elements_per_bar``.
    elements_per_member : int
        ``fem.elements_per_member``.
    element_poses : int
        Points times beam elements per pose: the FE work of a study.
    vtk_frames : int
        Frames of the VTK series a trajectory writes with ``--out`` (one .vtu per valid point).
    designs : int
        Designs of a design study (its grid's combinations or its samples), before constraints.
    """

    case_bytes: int = 1_000_000
    csv_bytes: int = 20_000_000
    points: int = 100_000
    elements_per_bar: int = 10_000
    elements_per_member: int = 10_000
    element_poses: int = 100_000_000
    vtk_frames: int = 2_000
    designs: int = 1_000_000

    def replace(self, changes: dict[str, int], where: str) -> "Limits":
        known = {f.name for f in dataclasses.fields(self)}
        for name, value in changes.items():
            if name not in known:
                raise CaseError(f"{where}: unknown limit {name!r}; the limits are {', '.join(sorted(known))}")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value < 1 or int(value) != value:
                raise CaseError(f"{where}: {name} must be a whole number >= 1, got {str(value)[:60]!r}")
        return dataclasses.replace(self, **{k: int(v) for k, v in changes.items()})

    def refuse(self, name: str, asked: int, what: str, key: str) -> None:
        """Raise :class:`CaseError` when ``asked`` exceeds the cap ``name``."""
        cap = getattr(self, name)
        if asked > cap:
            raise CaseError(f"{key}: {what} is {asked:,}, above the limit of {cap:,} ({name}); raise it with "
                            f"--limit {name}={asked} or the case key limits.{name} if the machine can take it", key)


def parse_limit_flags(items: list[str]) -> Limits:
    """``--limit NAME=N`` flags -> :class:`Limits` (N may be written 1e6)."""
    changes: dict[str, int] = {}
    for item in items:
        name, sep, text = item.partition("=")
        try:
            value = float(text)
        except ValueError:
            value = None
        if not sep or value is None:
            raise CaseError(f"--limit: give NAME=N, got {item[:60]!r}")
        changes[name.strip()] = value
    return Limits().replace(changes, "--limit")
