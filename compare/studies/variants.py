"""The variants of an assumption study: the baseline, each relaxed assumption alone, then
cumulatively -- for a planar detail (:class:`analytic.structure.Detail`) and a spatial one
(:class:`compare.casefiles.spatial_detail.SpatialDetail`) alike: anything with ``relaxed`` and
``only(names)``."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Variant:
    label: str
    kind: str            # "baseline", "one at a time", "cumulative"
    detail: Any


def variants(detail, baseline: str = "paper-equivalent") -> list[Variant]:
    """Baseline, each relaxed assumption alone, then cumulatively in :data:`SWITCHES` order."""
    on = detail.relaxed
    out = [Variant(baseline, "baseline", detail.only(()))]
    out += [Variant(name, "one at a time", detail.only((name,))) for name in on]
    out += [Variant(" + ".join(on[:k]), "cumulative", detail.only(on[:k])) for k in range(2, len(on) + 1)]
    return out
