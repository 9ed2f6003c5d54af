"""The space beam element: local axes from ``vecxz`` and the 12x12 stiffness by the force method.

Local axes (the OpenSees ``geomTransf`` convention, so a model ports both ways): x from node i to
node j; ``vecxz`` any vector in the local x-z plane; y = vecxz x x / |vecxz x x|; z = x x y.
Local DOFs per node (u_x, u_y, u_z, r_x, r_y, r_z), node i then node j.

The end forces ``q = K_local u_local`` (12,) are the forces and moments the nodes exert on the
element, in local axes.  The stress resultants at a station s (on the face with outward normal +x,
the part beyond s acting on the part before it) are then

    N = -Fx_i,  Vy = -Fy_i,  Vz = -Fz_i,  T = -Mx_i,  My = -My_i - s Fz_i,  Mz = -Mz_i + s Fy_i,

so dMz/ds = -Vy and dMy/ds = Vz; N > 0 in tension, T > 0 twisting right-handed about +x.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError

MIN_VECXZ_SINE = 1.0e-6
"""A ``vecxz`` within this sine of the member's axis is refused: it fixes no plane."""


def _real(values) -> NDArray:
    """``values`` as a float array: long double stays long double (the batch's second pass)."""
    values = np.asarray(values)
    return values.astype(np.result_type(values.dtype, np.float64), copy=False)


def local_axes(coords_i: NDArray, coords_j: NDArray, vecxz: NDArray, labels=None) -> tuple[NDArray, NDArray]:
    """Lengths (m,) and rotations (m, 3, 3) of elements, rows the local x, y, z in global axes.

    Parameters
    ----------
    coords_i, coords_j : (m, 3) array
        End coordinates, m.
    vecxz : (m, 3) array
        A vector in each element's local x-z plane.
    labels : sequence of str, optional
        Element names for the errors.

    Raises
    ------
    ModelError
        A zero-length element, or a ``vecxz`` (nearly) parallel to its element or zero.

    Examples
    --------
    >>> L, R = local_axes(np.zeros((1, 3)), np.array([[0.0, 0.0, 2.0]]), np.array([[1.0, 0.0, 0.0]]))
    >>> float(L[0]), R[0].astype(int).tolist()    # a column: x up, y = X x Z = -Y, z = X
    (2.0, [[0, 0, 1], [0, -1, 0], [1, 0, 0]])
    """
    delta = _real(coords_j) - _real(coords_i)
    L = np.linalg.norm(delta, axis=-1)
    def label(k: int) -> str:   # built only for an error: the batch calls this per chunk of models
        return labels[k] if labels is not None else f"beam {k}"

    for k in np.flatnonzero(~(L > 0)):
        raise ModelError(f"{label(k)}: its nodes coincide (zero length)")
    ex = delta / L[:, None]
    v = _real(vecxz)
    ey = np.cross(v, ex)
    norm_v = np.linalg.norm(v, axis=-1)
    sine = np.linalg.norm(ey, axis=-1) / np.where(norm_v > 0, norm_v, 1.0)
    for k in np.flatnonzero(~(sine > MIN_VECXZ_SINE) | ~(norm_v > 0)):
        raise ModelError(f"{label(k)}: vecxz = {tuple(float(c) for c in v[k])} is "
                         f"{'zero' if not norm_v[k] > 0 else 'parallel to the member'} (its axis "
                         f"{tuple(round(float(c), 6) for c in ex[k])}), so it fixes no local x-z plane: give a "
                         "vector across the member")
    ey /= np.linalg.norm(ey, axis=-1)[:, None]
    ez = np.cross(ex, ey)
    return L, np.stack([ex, ey, ez], axis=1)


def rotation(R3: NDArray) -> NDArray[np.float64]:
    """(m, 12, 12) global-to-local rotation of the element DOFs, four copies of R3 (m, 3, 3)."""
    R = np.zeros(R3.shape[:-2] + (12, 12), dtype=_real(R3).dtype)
    for o in range(0, 12, 3):
        R[..., o:o + 3, o:o + 3] = R3
    return R


def equilibrium(L: NDArray) -> NDArray[np.float64]:
    """(m, 12, 6) D with the element's end forces q = D q_j from the forces q_j at node j and
    the cantilever's tip deformation delta = D^T u (u: the element's local displacements).

    D = [Gamma; I], Gamma the end-i forces that balance q_j: Fi = -Fj, Mx_i = -Mx_j,
    My_i = -My_j + L Fz_j, Mz_i = -Mz_j - L Fy_j.
    """
    L = _real(L)
    D = np.zeros(L.shape + (12, 6), dtype=L.dtype)
    for k in range(6):
        D[..., k, k] = -1.0
        D[..., 6 + k, k] = 1.0
    D[..., 4, 2] = L
    D[..., 5, 1] = -L
    return D


def global_equilibrium(L: NDArray, R3: NDArray) -> NDArray:
    """(m, 12, 6) B = R^T D: the :func:`equilibrium` D in global axes (R the :func:`rotation`
    of the local axes R3 (m, 3, 3)), written entry by entry -- every entry of R^T D is one
    product, so this equals the matrix product exactly without the 12 x 12 rotation."""
    L = _real(L)
    Rt = np.swapaxes(_real(R3), -1, -2)
    B = np.zeros(L.shape + (12, 6), dtype=np.result_type(L, Rt))
    B[..., 0:3, 0:3] = B[..., 3:6, 3:6] = -Rt
    B[..., 6:9, 0:3] = B[..., 9:12, 3:6] = Rt
    B[..., 3:6, 2] = Rt[..., :, 1] * L[..., None]       # D[4, 2] = L: the local ry at i
    B[..., 3:6, 1] = Rt[..., :, 2] * -L[..., None]      # D[5, 1] = -L: the local rz at i
    return B


def cantilever_stiffness(flex: NDArray) -> NDArray[np.float64]:
    """(m, 6, 6) inverse of the cantilever flexibility at node j, block by block.

    The flexibility of the tip (N, Vy, Vz, T, My, Mz) -> (u, v, w, rx, ry, rz) is

        a0 along x, t0 in torsion,
        [[bz2 + sy, bz1], [bz1, bz0]]   for (Vy, Mz) -> (v, rz),
        [[by2 + sz, -by1], [-by1, by0]] for (Vz, My) -> (w, ry)

    (a tip force +Vz bends the x-z plane to a negative rotation about y).
    """
    entries = cantilever_entries(flex)
    k = np.zeros(entries[(0, 0)].shape + (6, 6), dtype=entries[(0, 0)].dtype)
    for (r, q), value in entries.items():
        k[..., r, q] = k[..., q, r] = value
    return k


def cantilever_entries(flex: NDArray) -> dict[tuple[int, int], NDArray]:
    """The nonzero entries (r, q), r <= q, of :func:`cantilever_stiffness`, each of the shape of
    a row of ``flex`` (10, ...): the batch takes them as they are, one array per entry."""
    a0, t0, bz0, bz1, bz2, by0, by1, by2, sy, sz = _real(flex)
    k = {(0, 0): 1.0 / a0, (3, 3): 1.0 / t0}
    for (p, r), (f_pp, f_pr, f_rr) in (((1, 5), (bz2 + sy, bz1, bz0)), ((2, 4), (by2 + sz, -by1, by0))):
        det = f_pp * f_rr - f_pr**2
        k[(p, p)] = f_rr / det
        k[(p, r)] = -f_pr / det
        k[(r, r)] = f_pp / det
    return k


def beam_stiffness_local(L: NDArray, flex: NDArray) -> NDArray[np.float64]:
    """(m, 12, 12) local stiffness of space beam elements, K = D F^-1 D^T (force method, exact
    for the section laws the flexibility integrates; a prismatic Euler-Bernoulli element gives
    the textbook EA/L, GJ/L, 12EI/L^3, 6EI/L^2, 4EI/L, 2EI/L).

    Parameters
    ----------
    L : (m,) array
        Lengths, m.
    flex : (10, m) array
        Flexibility integrals, :data:`fem.space.sections.FLEXIBILITY_ROWS`.

    Examples
    --------
    >>> from fem.space.sections import SpaceSection, flexibility
    >>> s = SpaceSection(E=1.0, G=1.0, A=1.0, Iy=2.0, Iz=3.0, J=4.0)
    >>> K = beam_stiffness_local(np.array([1.0]), flexibility(s, np.zeros(1), np.ones(1), np.ones(1)))[0]
    >>> [round(float(K[i, i]), 9) for i in range(6)]   # EA, 12 EIz, 12 EIy, GJ, 4 EIy, 4 EIz (L = 1)
    [1.0, 36.0, 24.0, 4.0, 8.0, 12.0]
    """
    D = equilibrium(L)
    return np.einsum("...ia,...ab,...jb->...ij", D, cantilever_stiffness(flex), D)


def to_global(R: NDArray, K_local: NDArray) -> NDArray[np.float64]:
    """K = R^T K_local R, (..., 12, 12)."""
    return np.einsum("...ai,...ab,...bj->...ij", R, K_local, R)


def link_stiffness(K6: NDArray) -> NDArray[np.float64]:
    """(..., 12, 12) stiffness of a two-node link of joint stiffness K6 (..., 6, 6) between the
    relative motion u_j - u_i of coincident nodes: [[K6, -K6], [-K6, K6]]."""
    K6 = np.asarray(K6, dtype=float)
    K = np.zeros(K6.shape[:-2] + (12, 12))
    K[..., :6, :6] = K[..., 6:, 6:] = K6
    K[..., :6, 6:] = K[..., 6:, :6] = -K6
    return K


def resultants(q: NDArray, s: NDArray) -> NDArray[np.float64]:
    """(..., k, 6) stress resultants (N, Vy, Vz, T, My, Mz) at stations ``s`` (..., k) (m from
    node i; s broadcasts against q without its last axis, plus one axis of stations) from the
    local end forces q (..., 12), the convention of this module's docstring.

    >>> q = np.zeros(12); q[1], q[5] = -1.0, -2.0     # node i holds a cantilever loaded by Fy = 1 at s = 2
    >>> resultants(q, np.array([0.0, 2.0]))[:, [1, 5]].tolist()
    [[1.0, 2.0], [1.0, 0.0]]
    """
    q = np.asarray(q, dtype=float)
    s = np.asarray(s, dtype=float)
    Fi, Mi = q[..., None, 0:3], q[..., None, 3:6]
    shape = np.broadcast_shapes(q.shape[:-1] + (1,), s.shape)
    out = np.zeros(shape + (6,))
    out[..., 0:3] = -Fi
    out[..., 3:6] = -Mi
    out[..., 4] -= s * Fi[..., 2]
    out[..., 5] += s * Fi[..., 1]
    return out
