"""A section property along a bar: a number (uniform) or ``{start, end}`` (linear), checked > 0."""
from __future__ import annotations

from typing import Any

from analytic.geometry import LinearLaw

from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section, check_number

def bar_law(value: Any, path: str, unit: str) -> LinearLaw:
    """A number (uniform) or {start, end}: linear along the bar from R (start) to A/B (end), > 0."""
    if not isinstance(value, dict):
        v = check_number(value, path)
        if v <= 0:
            raise CaseError(f"{path}: must be > 0, got {v!r} {unit}", path)
        return LinearLaw(v, v)
    law = Section(value, path)
    start, end = law.number("start"), law.number("end")
    law.close()
    for key, v in (("start", start), ("end", end)):
        if v <= 0:
            raise CaseError(
                f"{law.key_path(key)}: the law must stay > 0 along the whole bar, "
                f"got {v!r} {unit} at the {'R' if key == 'start' else 'platform'} end", law.key_path(key)
            )
    return LinearLaw(start, end)
