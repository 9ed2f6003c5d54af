"""Element matrices of a space model, stacked, and the balanced stiffness of its verdicts.

Springs and bushings are one kind of element here: a 6x6 joint stiffness K6 between the motion
of node i and that of node j (or the ground), a spring along d being k [[d d^T, 0], [0, 0]] and a
rotational one about a being k [[0, 0], [0, a a^T]].
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..assembly import assemble
from ..dofs import element_dofs
from ..lazy import sp
from ..scale import STIFFNESS_RANGE
from ..errors import StiffnessScaleError
from .dofs import DOFS_PER_NODE
from .element import beam_stiffness_local, link_stiffness, local_axes, rotation, to_global
from .releases import condense, release_flags
from .sections import flexibility


@dataclass(frozen=True)
class SpaceBeamArrays:
    """Stacked data of the m beam elements.

    Attributes
    ----------
    connectivity : (m, 2) int ndarray
    dofs : (m, 12) int ndarray
    L : (m,) ndarray                lengths, m
    axes : (m, 3, 3) ndarray        rows: local x, y, z in global axes
    flexibility : (10, m) ndarray   :data:`fem.space.sections.FLEXIBILITY_ROWS`
    K_local, R, K : (m, 12, 12) ndarray   local stiffness, global-to-local rotation, global stiffness
    """

    connectivity: NDArray[np.int_]
    dofs: NDArray[np.int_]
    L: NDArray[np.float64]
    axes: NDArray[np.float64]
    flexibility: NDArray[np.float64]
    K_local: NDArray[np.float64]
    R: NDArray[np.float64]
    K: NDArray[np.float64]
    released: NDArray[np.int_] | None = None   # (m, 3) flags for (rx, ry, rz): 0, 1 end i, 2 end j, 3 both
    K_full: NDArray[np.float64] | None = None   # (m, 12, 12) local stiffness before the releases


def beam_geometry(model) -> tuple[NDArray, NDArray, NDArray]:
    """(m, 2) node pairs, (m,) lengths and (m, 3, 3) local axes of the beams of a space model."""
    coords = np.asarray(model.nodes, dtype=float).reshape(-1, 3)
    conn = np.array([b[:2] for b in model.beams], dtype=int).reshape(-1, 2)
    vecxz = np.asarray(model.beam_vecxz, dtype=float).reshape(-1, 3)
    L, axes = local_axes(coords[conn[:, 0]], coords[conn[:, 1]], vecxz, model.beam_names)
    return conn, L, axes


def beam_arrays(model) -> SpaceBeamArrays:
    """Element matrices of all beams of a :class:`fem.SpaceFrameModel`, vectorized per section."""
    conn, L, axes = beam_geometry(model)
    table = np.array([b[2:5] for b in model.beams], dtype=float).reshape(-1, 3)
    flex = np.empty((10, len(conn)))
    index = table[:, 0].astype(int)
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(index == k)
        if rows.size:
            flex[:, rows] = flexibility(section, table[rows, 1], table[rows, 2], L[rows])
    check_scales(model, flex, L)
    K_local = beam_stiffness_local(L, flex)
    R = rotation(axes)
    flags = release_flags(model)
    if flags is None:
        return SpaceBeamArrays(conn, element_dofs(conn, DOFS_PER_NODE), L, axes, flex, K_local, R,
                               to_global(R, K_local))
    K_c, _ = condense(K_local, flags)
    return SpaceBeamArrays(conn, element_dofs(conn, DOFS_PER_NODE), L, axes, flex, K_c, R, to_global(R, K_c), flags,
                           K_local)


_SCALES = (("E A / L", lambda f: 1.0 / f[0]), ("G J / L", lambda f: 1.0 / f[1]),
           ("E Iz / L^3", lambda f: 1.0 / (3.0 * f[4])), ("E Iy / L^3", lambda f: 1.0 / (3.0 * f[7])),
           ("E Iz / L", lambda f: 1.0 / f[2]), ("E Iy / L", lambda f: 1.0 / f[5]))


def check_scales(model, flex: NDArray, L: NDArray) -> None:
    """A StiffnessScaleError for the first beam whose axial, torsion or bending stiffness leaves
    :data:`fem.scale.STIFFNESS_RANGE` (the range in which two stiffnesses multiply)."""
    lo, hi = STIFFNESS_RANGE
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        for what, scale in _SCALES:
            s = np.nan_to_num(scale(flex), nan=np.inf)
            bad = np.flatnonzero(~((s >= lo) & (s <= hi)))
            if bad.size:
                k = int(bad[0])
                raise StiffnessScaleError(
                    f"{model.beam_names[k]}: its stiffness {'overflows' if s[k] > hi else 'underflows'} double "
                    f"precision: {what} = {s[k]:.3g} (L = {L[k]:.3g} m) is outside {lo:g} to {hi:g}: check the "
                    "moduli, the section and the length", None, what, float(s[k]))


@dataclass(frozen=True)
class LinkArrays:
    """The springs and bushings: two-node ones (12x12) and those to the ground (6x6).

    ``two_node`` and ``ground`` index :attr:`fem.SpaceFrameModel.links`.
    """

    two_node: NDArray[np.int_]
    ground: NDArray[np.int_]
    K2: NDArray[np.float64]
    dofs2: NDArray[np.int_]
    Kg: NDArray[np.float64]
    dofsg: NDArray[np.int_]


def link_arrays(links) -> LinkArrays:
    """Stacked matrices of links ``(i, j, K6)`` (j = -1: to the ground)."""
    conn = np.array([(i, j) for i, j, _ in links], dtype=int).reshape(-1, 2)
    K6 = np.array([k for _, _, k in links], dtype=float).reshape(-1, 6, 6)
    two, ground = np.flatnonzero(conn[:, 1] >= 0), np.flatnonzero(conn[:, 1] < 0)
    return LinkArrays(two, ground, link_stiffness(K6[two]), element_dofs(conn[two], DOFS_PER_NODE),
                      K6[ground], element_dofs(conn[ground, :1], DOFS_PER_NODE))


def stiffness_matrix(model) -> tuple[sp.csr_matrix, SpaceBeamArrays, LinkArrays]:
    """The global stiffness K (n_dof, n_dof) of a space model, with its element arrays."""
    beams = beam_arrays(model)
    links = link_arrays(model.links)
    K = assemble(model.n_dof, (beams.K, beams.dofs), (links.K2, links.dofs2), (links.Kg, links.dofsg))
    return K, beams, links


def balanced_joint(K6: NDArray, l_ref: float) -> NDArray[np.float64]:
    """A 6x6 joint stiffness with the null space of K6 and unit scale: D (I - Q Q^T) D, D =
    diag(1, 1, 1, r, r, r) with r^2 = l_ref^2 / 3 (the balanced rotational spring), Q an
    orthonormal basis of D N, N an orthonormal basis of the null space of K6: the complement of
    its range W = diag(sqrt(d)) V (V the eigenvectors of its diagonally scaled form above 1e-13
    of the largest, d its diagonal; rows with d = 0 are in the null space).  Its null space is
    exactly K6's.  (N is built from the range, not from the scaled null eigenvectors: those vanish
    on the rows where d = 0 -- a spring along a global plane -- and a QR of the zero columns they
    leave gave a Q that lost the spring.)"""
    d = np.diag(K6).copy()
    live = d > 0
    root = np.sqrt(np.where(live, d, 0.0))
    s = np.where(live, 1.0 / np.where(live, root, 1.0), 0.0)
    lam, vec = np.linalg.eigh(K6 * s[:, None] * s[None, :])
    W = root[:, None] * vec[:, lam > 1e-13 * max(float(lam[-1]), 0.0)]   # the range of K6
    basis = np.linalg.svd(W, full_matrices=True)[0] if W.shape[1] else np.eye(6)
    N = basis[:, W.shape[1]:]                                             # its orthogonal complement
    D = np.diag(np.r_[np.ones(3), np.full(3, l_ref / np.sqrt(3.0))])
    Q = np.linalg.qr(D @ N)[0] if N.shape[1] else np.zeros((6, 0))
    return D @ (np.eye(6) - Q @ Q.T) @ D


def balanced_stiffness_matrix(model) -> sp.csr_matrix:
    """K of the model with every stiffness balanced: each beam prismatic with EA / L = GJ / L * 12
    / L^2 = 12 EI / L^3 = 1 in both planes, each link of its own null space at unit scale
    (:func:`balanced_joint`).  Its null space -- the mechanisms -- is the model's own;
    :func:`fem.solve.check_mechanism` uses it to tell a mechanism from an ill-conditioned model."""
    conn, L, axes = beam_geometry(model)
    one = np.ones_like(L)
    flex = np.stack([one, 12.0 / L**2, 12.0 / L**2, 6.0 / L, 4.0 * one, 12.0 / L**2, 6.0 / L, 4.0 * one,
                     0.0 * one, 0.0 * one])
    K_loc = beam_stiffness_local(L, flex)
    flags = release_flags(model)
    if flags is not None:   # a released end is a hinge of the balanced model too
        K_loc, _ = condense(K_loc, flags)
    K_beams = to_global(rotation(axes), K_loc)
    l_ref = float(np.median(L)) if len(L) else 1.0
    links = [(i, j, balanced_joint(np.asarray(K6), l_ref)) for i, j, K6 in model.links]
    arrays = link_arrays(links)
    return assemble(model.n_dof, (K_beams, element_dofs(conn, DOFS_PER_NODE)), (arrays.K2, arrays.dofs2),
                    (arrays.Kg, arrays.dofsg))
