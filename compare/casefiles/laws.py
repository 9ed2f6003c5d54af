"""A section property along a bar: a number (uniform) or ``{start, end}`` (linear), checked > 0;
or the section of a shape a designer types (``section: {shape: tube, d: ..., t: ...}``, :mod:`fem.shapes`)."""
from __future__ import annotations

from typing import Any

from analytic.geometry import LinearLaw

from compare.casefiles.errors import CaseError
from compare.casefiles.schema import Section, check_number


def bar_law(value: Any, path: str, unit: str, ends: tuple[str, str] = ("R", "platform")) -> LinearLaw:
    """A number (uniform) or {start, end}: linear along the bar from R (start) to A/B (end), > 0;
    ``ends`` names the start and end in the message refusing a law that is not > 0."""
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
                f"got {v!r} {unit} at the {ends[0] if key == 'start' else ends[1]} end", law.key_path(key)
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
        area, moment, _ = _shape(block, ("area", "inertia"), "area and inertia").plane("y")
        return LinearLaw(area, area), LinearLaw(moment, moment)
    area = bar_law(block.raw("area", alternative="or give section: {shape: ..., dimensions}"),
                   block.key_path("area"), "m^2")
    value = block.raw("inertia") if inertia == "required" else block.raw("inertia", None)
    return area, None if value is None else bar_law(value, block.key_path("inertia"), "m^4")


SPACE_LAWS = ("area", "Iy", "Iz", "J")
"""The section laws of a spatial machine's bar, rod or crank (m^2, m^4, m^4, m^4)."""


def space_section_laws(block: Section, ends: tuple[str, str]):
    """The laws (area, Iy, Iz, J) and shear areas of a spatial link ``block``: ``area`` (required)
    and ``Iy``, ``Iz``, ``J`` (optional, None where absent), each a number or ``{start, end}``
    from the link's ``ends[0]`` to its ``ends[1]``; or ``section: {shape, dimensions}`` -- a
    uniform section of a :mod:`fem.shapes` shape in the link's local axes (b along y, h along z),
    which also gives the shear areas (Asy, Asz), m^2 (None for laws).

    Returns
    -------
    (area, Iy, Iz, J) : LinearLaw, LinearLaw or None (x3)
    shear_areas : (Asy, Asz) or None
    """
    if block.has("section"):
        props = _shape(block, SPACE_LAWS, "area, Iy, Iz and J")
        laws = tuple(LinearLaw(v, v) for v in (props.A, props.Iy, props.Iz, props.J))
        return laws, (props.Asy, props.Asz)
    area = bar_law(block.raw("area", alternative="or give section: {shape: ..., dimensions}"),
                   block.key_path("area"), "m^2", ends)
    rest = tuple(None if not block.has(key) else bar_law(block.raw(key), block.key_path(key), "m^4", ends)
                 for key in SPACE_LAWS[1:])
    return (area, *rest), None


def _shape(block: Section, laws: tuple[str, ...], named: str):
    """The :class:`fem.shapes.ShapeProperties` of ``block.section``; none of ``laws`` given with it."""
    for key in laws:
        if block.has(key):
            raise CaseError(f"{block.key_path(key)}: give either section (a shape) or {named}, not both",
                            block.key_path(key))
    from fem.errors import ModelError
    from fem.shapes import shape_from_mapping

    path = block.key_path("section")
    try:
        return shape_from_mapping(block.raw("section"), path)
    except ModelError as exc:
        text = str(exc)
        key = text.split(":", 1)[0] if text.startswith(path) else path
        raise CaseError(text, key) from None
