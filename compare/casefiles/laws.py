"""A section property along a bar: a number (uniform) or ``{start, end}`` (linear), checked > 0;
or the section of a shape a designer types (``section: {shape: tube, d: ..., t: ...}``, :mod:`fem.shapes`)."""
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


def section_laws(block: Section, inertia: str) -> tuple[LinearLaw, LinearLaw | None]:
    """The area and inertia laws of a bar or crank ``block``: ``area`` (and ``inertia``), each a
    number or ``{start, end}``, or ``section: {shape, dimensions}`` -- a uniform section of a
    :mod:`fem.shapes` shape (circle, tube, rectangle, rectangular_tube, I; m), bending in the
    machine's plane with h in that plane (I = Iy of the shape; a circle or tube either way).

    ``inertia``: "required", "optional" (None where absent) -- how the block's ``inertia`` key is read.
    """
    if block.has("section"):
        for key in ("area", "inertia"):
            if block.has(key):
                raise CaseError(f"{block.key_path(key)}: give either section (a shape) or area and inertia, not both",
                                block.key_path(key))
        from fem.errors import ModelError
        from fem.shapes import shape_from_mapping

        path = block.key_path("section")
        try:
            area, moment, _ = shape_from_mapping(block.raw("section"), path).plane("y")
        except ModelError as exc:
            text = str(exc)
            key = text.split(":", 1)[0] if text.startswith(path) else path
            raise CaseError(text, key) from None
        return LinearLaw(area, area), LinearLaw(moment, moment)
    area = bar_law(block.raw("area", alternative="or give section: {shape: ..., dimensions}"),
                   block.key_path("area"), "m^2")
    value = block.raw("inertia") if inertia == "required" else block.raw("inertia", None)
    return area, None if value is None else bar_law(value, block.key_path("inertia"), "m^4")
