"""Element matrices of a whole model at once, and their scatter into one sparse matrix."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .lazy import sp

from .dofs import DOFS_PER_NODE, element_dofs
from .errors import ModelError
from .elements import (beam_stiffness_global, beam_stiffness_local, condense_released, geometry, rotation,
                       spring_stiffness)
from .scale import check_beam_scales
from .sections import flexibility_integrals


@dataclass(frozen=True)
class BeamArrays:
    """Stacked data of the m beam elements of a model.

    Attributes
    ----------
    connectivity : (m, 2) int ndarray
    dofs : (m, 6) int ndarray
    L : (m,) ndarray                       lengths, m
    direction : (m, 2) ndarray             unit vectors i -> j
    flexibility : (4, m) ndarray           (a0, b0, b1, b2)
    K_local : (m, 6, 6) ndarray
    R : (m, 6, 6) ndarray                  global-to-local rotations
    K : (m, 6, 6) ndarray                  global element stiffness
    """

    connectivity: NDArray[np.int_]
    dofs: NDArray[np.int_]
    L: NDArray[np.float64]
    direction: NDArray[np.float64]
    flexibility: NDArray[np.float64]
    K_local: NDArray[np.float64]
    R: NDArray[np.float64]
    K: NDArray[np.float64]
    released: NDArray[np.int_] | None = None     # (m,) 0 none, 1 end i, 2 end j, 3 both
    K_full: NDArray[np.float64] | None = None    # (m, 6, 6) local stiffness before the releases


def beam_arrays(model) -> BeamArrays:
    """Element matrices of all beams of a :class:`fem.FrameModel`, vectorized per section."""
    coords = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    conn = table[:, :2].astype(int)
    section_index = table[:, 2].astype(int)
    L, direction = geometry(coords[conn[:, 0]], coords[conn[:, 1]])
    flex = np.empty((4, len(conn)))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(section_index == k)
        if rows.size:
            flex[:, rows] = flexibility_integrals(section, table[rows, 3], table[rows, 4], L[rows], model.taper)
    check_beam_scales(model, flex, L, table)
    K_local = beam_stiffness_local(L, flex)
    R = rotation(direction)
    releases = getattr(model, "releases", {})
    if releases:
        flags = np.zeros(len(conn), dtype=int)
        for beam, flag in releases.items():
            flags[beam] = flag
        K_full = K_local
        K_local, _ = condense_released(K_full, flags)
        return BeamArrays(conn, element_dofs(conn), L, direction, flex, K_local, R, beam_stiffness_global(R, K_local),
                          flags, K_full)
    return BeamArrays(conn, element_dofs(conn), L, direction, flex, K_local, R, beam_stiffness_global(R, K_local))


def span_loads(model, beams: BeamArrays, n_cases: int):
    """Per load case the local span-load coefficients of every beam (member loads and gravity,
    :mod:`fem.loads`): (px, py), each (n_cases, 3, m) -- None when the model has neither."""
    from .loads import linear_coefficients, quadratic_coefficients

    member_loads, gravity = getattr(model, "member_loads", []), getattr(model, "gravity", [])
    if not member_loads and not (gravity and any(s.rho is not None for s in model.sections)):
        return None
    m = len(beams.L)
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    member, xi0, xi1 = table[:, 5].astype(int), table[:, 3], table[:, 4]
    d = beams.direction
    n = np.stack([-d[:, 1], d[:, 0]], axis=1)
    px, py = np.zeros((n_cases, 3, m)), np.zeros((n_cases, 3, m))
    for mem, q0, q1, direction, case in member_loads:
        rows = np.flatnonzero(member == mem)
        c = linear_coefficients(q0 + (q1 - q0) * xi0[rows], q0 + (q1 - q0) * xi1[rows])
        if direction == "local_x":
            px[case][:, rows] += c
        elif direction == "local_z":
            py[case][:, rows] += c
        else:
            g = np.array([1.0, 0.0]) if direction == "global_y" else np.array([0.0, 1.0])
            px[case][:, rows] += c * (d[rows] @ g)
            py[case][:, rows] += c * (n[rows] @ g)
    section_index = table[:, 2].astype(int)
    for g, case in gravity:
        g = np.asarray(g, dtype=float)
        for k, section in enumerate(model.sections):
            rows = np.flatnonzero(section_index == k)
            if rows.size == 0 or section.rho is None:
                continue
            w = [section.values("rho", x) * section.values("A", x)
                 for x in (xi0[rows], 0.5 * (xi0[rows] + xi1[rows]), xi1[rows])]
            c = quadratic_coefficients(*w)   # mass per length, kg/m, exact where rho A is quadratic
            px[case][:, rows] += c * (d[rows] @ g)
            py[case][:, rows] += c * (n[rows] @ g)
    return px, py


def fixed_end_forces_of(model, beams: BeamArrays, px: NDArray, py: NDArray, condense: bool = True) -> NDArray[np.float64]:
    """(n_cases, m, 6) local forces the nodes exert on each clamped beam under its span loads,
    condensed where the beam has releases."""
    from .loads import fixed_end_forces
    from .sections import inverse_law_moments, shear_moments

    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    section_index = table[:, 2].astype(int)
    m = len(beams.L)
    A_mom, I_mom = np.zeros((4, m)), np.zeros((6, m))
    S_mom = np.zeros((4, m)) if any(s.As is not None for s in model.sections) else None   # Timoshenko
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(section_index == k)
        if rows.size:
            A_mom[:, rows] = inverse_law_moments(section, "A", table[rows, 3], table[rows, 4], (0, 1, 2, 3), model.taper)
            I_mom[:, rows] = inverse_law_moments(section, "I", table[rows, 3], table[rows, 4], tuple(range(6)),
                                                 model.taper)
            if section.As is not None:
                S_mom[:, rows] = shear_moments(section, table[rows, 3], table[rows, 4], (0, 1, 2, 3), model.taper)
    r = np.stack([fixed_end_forces(beams.L, A_mom, I_mom, px[c], py[c], S_mom) for c in range(px.shape[0])])
    if condense and beams.released is not None:
        _, r = condense_released(beams.K_full, beams.released, r)
    return r


@dataclass(frozen=True)
class SpringArrays:
    """Stacked springs: two-node ones (6x6) and those to ground (3x3)."""

    two_node: NDArray[np.int_]          # indices into model.springs
    ground: NDArray[np.int_]
    K2: NDArray[np.float64]             # (n2, 6, 6)
    dofs2: NDArray[np.int_]             # (n2, 6)
    Kg: NDArray[np.float64]             # (ng, 3, 3)
    dofsg: NDArray[np.int_]             # (ng, 3)


def spring_arrays(model, stiffness=None) -> SpringArrays:
    """Element matrices of all springs of a model (translational and rotational).

    ``stiffness(k, rotational)``, if given, replaces the stiffnesses (arrays in, array out).
    """
    springs = model.springs
    conn = np.array([(i, j) for i, j, _, _ in springs], dtype=int).reshape(-1, 2)
    k = np.array([s[2] for s in springs], dtype=float)
    rotational = np.array([s[3] is None for s in springs], dtype=bool)
    if stiffness is not None:
        k = np.asarray(stiffness(k, rotational), dtype=float) * np.ones_like(k)
    direction = np.array([s[3] if s[3] is not None else (0.0, 0.0) for s in springs], dtype=float).reshape(-1, 2)
    K = np.where(rotational[:, None, None], spring_stiffness(k, None), spring_stiffness(k, direction))
    ground = np.flatnonzero(conn[:, 1] < 0)
    two = np.flatnonzero(conn[:, 1] >= 0)
    return SpringArrays(
        two_node=two,
        ground=ground,
        K2=K[two],
        dofs2=element_dofs(conn[two]),
        Kg=K[ground][:, :3, :3],
        dofsg=element_dofs(conn[ground, :1]),
    )


def assemble(n_dof: int, *groups: tuple[NDArray, NDArray]) -> sp.csr_matrix:
    """Scatter stacked element matrices into one sparse matrix.

    Parameters
    ----------
    n_dof : int
    *groups : ((m, p, p) ndarray, (m, p) int ndarray)
        Element matrices and their global DOFs; duplicates are summed (COO -> CSR).
    """
    rows, cols, vals = [], [], []
    for Ke, dofs in groups:
        if len(dofs) == 0:
            continue
        p = dofs.shape[1]
        rows.append(np.broadcast_to(dofs[:, :, None], (len(dofs), p, p)).ravel())
        cols.append(np.broadcast_to(dofs[:, None, :], (len(dofs), p, p)).ravel())
        vals.append(np.asarray(Ke).ravel())
    if not rows:
        return sp.csr_matrix((n_dof, n_dof))
    return sp.coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_dof, n_dof)
    ).tocsr()


def stiffness_matrix(model) -> tuple[sp.csr_matrix, BeamArrays, SpringArrays]:
    """The global stiffness K (n_dof, n_dof) of a model, with its element arrays."""
    beams = beam_arrays(model)
    springs = spring_arrays(model)
    n_dof = DOFS_PER_NODE * len(model.nodes)
    K = assemble(n_dof, (beams.K, beams.dofs), (springs.K2, springs.dofs2), (springs.Kg, springs.dofsg))
    return K, beams, springs


def balanced_stiffness_matrix(model) -> sp.csr_matrix:
    """K of the model with every stiffness replaced by a balanced one: each beam a prismatic
    element with EA / L = 12 EI / L^3 = 1, each translational spring 1, each rotational spring
    l^2 / 3 (l the median beam length, else 1).  Its null space -- the mechanisms -- is the
    model's own (the null space of sum B_e^T k_e B_e does not depend on the positive k_e);
    :mod:`fem.stability` uses it to tell a mechanism from an ill-conditioned model."""
    coords = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    conn = np.asarray(model.beams, dtype=float).reshape(-1, 6)[:, :2].astype(int)
    L, direction = geometry(coords[conn[:, 0]], coords[conn[:, 1]])
    flex = balanced_flexibility(L)
    K_loc = beam_stiffness_local(L, flex)
    releases = getattr(model, "releases", {})
    if releases:  # a released end is a hinge of the balanced model too (its mechanisms are the model's)
        flags = np.zeros(len(conn), dtype=int)
        for beam, flag in releases.items():
            flags[beam] = flag
        K_loc, _ = condense_released(K_loc, flags)
    K_beams = beam_stiffness_global(rotation(direction), K_loc)
    l_ref = float(np.median(L)) if len(L) else 1.0
    springs = spring_arrays(model, stiffness=lambda k, rotational: np.where(rotational, l_ref**2 / 3.0, 1.0))
    return assemble(DOFS_PER_NODE * len(model.nodes), (K_beams, element_dofs(conn)),
                    (springs.K2, springs.dofs2), (springs.Kg, springs.dofsg))


def balanced_flexibility(L: NDArray) -> NDArray[np.float64]:
    """(a0, b0, b1, b2) of prismatic elements with EA / L = 1 and EI = L^3 / 12, (4, ...)."""
    L = np.asarray(L, dtype=float)
    return np.stack([np.ones_like(L), 12.0 / L**2, 6.0 / L, np.full_like(L, 4.0)])
