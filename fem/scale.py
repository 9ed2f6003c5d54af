"""The stiffness scale an element must keep for the solver to work in double precision.

The solve multiplies stiffnesses with each other (the LDL^T's Schur updates K_ik K_kj / K_kk,
the flexibility determinants of the force-method elements, the products of the eigen solvers),
so a stiffness beyond about sqrt(1.8e308) -- or below its inverse -- overflows (or underflows)
to inf (or 0) in a product, and inf / NaN pivots were read as a mechanism or as
ill-conditioning.  Every element stiffness EA / L, E I / L^3, E I / L and every spring must lie
in :data:`STIFFNESS_RANGE` (its SI value); outside, the model is refused by name with
:class:`fem.errors.StiffnessScaleError`.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .errors import StiffnessScaleError

STIFFNESS_RANGE = (1.0e-150, 1.0e150)
"""Smallest and largest stiffness (N/m, N m/rad, SI) of an element or spring: the product of two
stays a normal double."""

_QUANTITIES = (("E A / L", "N/m", "A", "m^2"), ("E I / L^3", "N/m", "I", "m^4"), ("E I / L", "N m", "I", "m^4"))


def beam_stiffness_scales(flexibility: NDArray) -> NDArray[np.float64]:
    """(3, m) axial EA / L = 1 / a0, bending E I / L^3 = 1 / (3 b2) and E I / L = 1 / b0 of beam
    elements from their flexibility integrals (a0, b0, b1, b2) (4, m) (prismatic: exact)."""
    a0, b0, _, b2 = np.asarray(flexibility, dtype=float)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        out = np.stack([1.0 / a0, 1.0 / (3.0 * b2), 1.0 / b0])
    return np.where(np.isnan(out), np.inf, out)


def check_beam_scales(model, flexibility: NDArray, L: NDArray, table: NDArray) -> None:
    """Raise StiffnessScaleError for the first beam whose stiffness leaves STIFFNESS_RANGE.

    ``flexibility`` (4, m), ``L`` (m,) lengths, m, ``table`` (m, 6) the model's beam rows
    (i, j, section, xi0, xi1, member).
    """
    lo, hi = STIFFNESS_RANGE
    s = beam_stiffness_scales(flexibility)
    bad = ~((s >= lo) & (s <= hi))
    if not np.any(bad):
        return
    q, k = (int(v[0]) for v in np.nonzero(bad))
    what, unit, law, law_unit = _QUANTITIES[q]
    section = model.sections[int(table[k, 2])]
    try:
        x = float(section.values(law, np.array(table[k, 3])))
    except ValueError:
        x = float("nan")
    name = getattr(section, "name", None)
    beam = model.beam_names[k]
    where = f"{name} ({beam})" if name else beam
    E = f"{name}.E" if name else "E"
    flow = "overflows" if s[q, k] > hi else "underflows"
    raise StiffnessScaleError(
        f"{where}: its stiffness {flow} double precision: {what} = {s[q, k]:.3g} {unit} ({E} = {section.E:.3g} Pa, "
        f"{law} = {x:.3g} {law_unit}, L = {L[k]:.3g} m) is outside {lo:g} to {hi:g}, the range in which the solver "
        "can multiply two stiffnesses: check E, the section and the length", name, what, float(s[q, k]))


def check_spring_scale(k: float, label: str) -> None:
    """Raise StiffnessScaleError if a spring stiffness ``k`` (N/m or N m/rad) leaves STIFFNESS_RANGE."""
    lo, hi = STIFFNESS_RANGE
    if not lo <= k <= hi:
        raise StiffnessScaleError(f"{label}: its stiffness {'overflows' if k > hi else 'underflows'} double "
                                  f"precision: k = {k:.3g} is outside {lo:g} to {hi:g}, the range in which the "
                                  "solver can multiply two stiffnesses", None, "k", float(k))
