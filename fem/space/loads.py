"""Span loads of space beams: member loads and self-weight, exact on tapered and Timoshenko
elements by the force method (the plane solver's :func:`fem.loads.fixed_end_forces`, once per
bending plane).

A load per unit length has local components (p_x, p_y, p_z), each a polynomial of degree <= 2
in u = 1 - s / L (:mod:`fem.loads`).  The x-y plane is the plane solver's (v, rz, E Iz, shear
G Asy); the x-z plane is the same problem in (w, -ry) with E Iy and G Asz, so its fixed-end
forces are the plane ones with the moment's sign turned.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..loads import fixed_end_forces, linear_coefficients, quadratic_coefficients, span_section_forces
from ..sections import inverse_law_moments

DIRECTIONS = ("local_x", "local_y", "local_z", "global_x", "global_y", "global_z")
"""Directions of a member load: along a local axis of the member or a global axis (N per m of
member length)."""


def span_coefficients(model, beams, n_cases: int) -> NDArray | None:
    """(n_cases, 3, 3, m) local load coefficients (component x, y, z; c0, c1, c2; beam) of the
    member loads and of gravity (rho A g, exact where rho A is quadratic), None without any."""
    if not model.member_loads and not (model.gravity and any(s.rho is not None for s in model.sections)):
        return None
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    index, xi0, xi1, member = table[:, 2].astype(int), table[:, 3], table[:, 4], table[:, 5].astype(int)
    p = np.zeros((n_cases, 3, 3, len(table)))
    for mem, q0, q1, direction, case in model.member_loads:
        rows = np.flatnonzero(member == mem)
        c = linear_coefficients(q0 + (q1 - q0) * xi0[rows], q0 + (q1 - q0) * xi1[rows])
        _add(p[case], rows, c, direction, beams.axes)
    for g, case in model.gravity:
        for k, section in enumerate(model.sections):
            rows = np.flatnonzero(index == k)
            if rows.size == 0 or section.rho is None:
                continue
            w = [section.values("rho", x) * section.values("A", x) for x in (xi0[rows], 0.5 * (xi0[rows] + xi1[rows]),
                                                                          xi1[rows])]
            c = quadratic_coefficients(*w)
            local = beams.axes[rows] @ np.asarray(g, dtype=float)      # (rows, 3): g in local axes
            p[case][:, :, rows] += c[None, :, :] * local.T[:, None, :]
    return p


def _add(p: NDArray, rows: NDArray, c: NDArray, direction: str, axes: NDArray) -> None:
    if direction.startswith("local_"):
        p["xyz".index(direction[-1]), :, rows] += c.T
    else:
        e = np.eye(3)["xyz".index(direction[-1])]
        local = axes[rows] @ e
        p[:, :, rows] += c[None, :, :] * local.T[:, None, :]


def fixed_end(model, beams, p: NDArray) -> NDArray[np.float64]:
    """(n_cases, m, 12) local forces the nodes exert on each clamped beam under its span loads."""
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    index = table[:, 2].astype(int)
    m = len(beams.L)
    mom = {name: np.zeros((n, m)) for name, n in (("A", 4), ("Iy", 6), ("Iz", 6), ("Asy", 4), ("Asz", 4))}
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(index == k)
        if rows.size == 0:
            continue
        for name, store in mom.items():
            if getattr(section, name) is not None:
                store[:, rows] = inverse_law_moments(section, name, table[rows, 3], table[rows, 4],
                                                     tuple(range(store.shape[0])), modulus=section.modulus(name))
    out = np.zeros((p.shape[0], m, 12))
    for c in range(p.shape[0]):
        xy = fixed_end_forces(beams.L, mom["A"], mom["Iz"], p[c, 0], p[c, 1], mom["Asy"])
        xz = fixed_end_forces(beams.L, mom["A"], mom["Iy"], np.zeros_like(p[c, 0]), p[c, 2], mom["Asz"])
        for end, o in ((0, 0), (3, 6)):
            out[c, :, o + 0] = xy[:, end]
            out[c, :, o + 1] = xy[:, end + 1]
            out[c, :, o + 5] = xy[:, end + 2]
            out[c, :, o + 2] = xz[:, end + 1]
            out[c, :, o + 4] = -xz[:, end + 2]
    if beams.released is not None:
        from .releases import condense

        _, out = condense(beams.K_full, beams.released, out)
    return out


def span_resultants(p: NDArray, L: NDArray, s: NDArray) -> NDArray[np.float64]:
    """(n_cases, m, k, 6) the span loads' part of the stress resultants at stations s (m, k):
    N = -int p_x, Vy = -int p_y, Vz = -int p_z, My = -int p_z (s - t), Mz = +int p_y (s - t)
    (:mod:`fem.space.element`'s convention)."""
    out = np.zeros((p.shape[0],) + np.shape(s) + (6,))
    for c in range(p.shape[0]):
        N, Vy, Mz = span_section_forces(p[c, 0], p[c, 1], L, s)
        _, Vz, My = span_section_forces(p[c, 0], p[c, 2], L, s)
        out[c, ..., 0], out[c, ..., 1], out[c, ..., 5] = N, -Vy, Mz
        out[c, ..., 2], out[c, ..., 4] = -Vz, -My
    return out
