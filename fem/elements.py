"""Element matrices as pure functions, vectorized over leading axes (elements, or poses x elements).

Local axes of a two-node element: x' from node i to node j, y' = x' turned +90 deg (towards +z
when x' = +y).  Local DOFs (u', v', theta) per node; theta is the same in both frames.

Beam end forces and section forces (sign convention)::

            y'                                  on the face with outward normal +x':
            ^                                     N  along +x'  (tension positive)
     i o----|--------------o j  --> x'            V  along -y'
                                                  M  counter-clockwise
        N(s) = -Fx_i,  V(s) = Fy_i,  M(s) = s Fy_i - M_i    (so dM/ds = V)

where (Fx_i, Fy_i, M_i, Fx_j, Fy_j, M_j) = K_local u_local are the forces the nodes exert on the
element, in local axes.  A cantilever clamped at i with a tip load -P along y' has M(s) =
-P (L - s): hogging is negative.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def beam_stiffness_local(L: NDArray, flexibility: NDArray) -> NDArray[np.float64]:
    """6x6 local stiffness of beam elements from their cantilever flexibility (force method).

    The free end j of a cantilever clamped at i deforms by delta = F q_j under end forces
    q_j = (N, V, M), with

        F = [[a0, 0,  0 ],
             [0,  b2, b1],
             [0,  b1, b0]]       (a0, b0, b1, b2 from :func:`fem.sections.flexibility_integrals`).

    Equilibrium gives q_i = Gamma q_j, Gamma = [[-1, 0, 0], [0, -1, 0], [0, -L, -1]], and
    delta = D^T u with D = [Gamma; I], so K = D F^-1 D^T.  For a prismatic element this is the
    textbook matrix (EA/L, 12EI/L^3, 6EI/L^2, 4EI/L, 2EI/L).

    Parameters
    ----------
    L : (...,) array
        Element lengths, m.
    flexibility : (4, ...) array
        (a0, b0, b1, b2).

    Returns
    -------
    (..., 6, 6) ndarray

    Examples
    --------
    >>> K = beam_stiffness_local(np.array([2.0]), np.array([[2.0], [2.0], [2.0], [8 / 3]]))  # EA = EI = 1
    >>> np.round(K[0, 1, [1, 2, 4, 5]], 6).tolist()   # 12/L^3, 6/L^2, -12/L^3, 6/L^2
    [1.5, 1.5, -1.5, 1.5]
    """
    L = np.asarray(L, dtype=float)
    a0, b0, b1, b2 = np.asarray(flexibility, dtype=float)
    det = b0 * b2 - b1**2
    k = np.zeros(L.shape + (3, 3))
    k[..., 0, 0] = 1.0 / a0
    k[..., 1, 1] = b0 / det
    k[..., 1, 2] = k[..., 2, 1] = -b1 / det
    k[..., 2, 2] = b2 / det
    D = np.zeros(L.shape + (6, 3))
    D[..., 0, 0] = D[..., 1, 1] = D[..., 2, 2] = -1.0
    D[..., 2, 1] = -L
    D[..., 3, 0] = D[..., 4, 1] = D[..., 5, 2] = 1.0
    return np.einsum("...ia,...ab,...jb->...ij", D, k, D)


def rotation(direction: NDArray) -> NDArray[np.float64]:
    """(..., 6, 6) global-to-local rotation for elements along unit vectors ``direction`` (..., 2)."""
    c, s = direction[..., 0], direction[..., 1]
    R = np.zeros(c.shape + (6, 6))
    for o in (0, 3):
        R[..., o, o] = R[..., o + 1, o + 1] = c
        R[..., o, o + 1] = s
        R[..., o + 1, o] = -s
        R[..., o + 2, o + 2] = 1.0
    return R


def geometry(coords_i: NDArray, coords_j: NDArray) -> tuple[NDArray, NDArray]:
    """Lengths (...,) and unit directions (..., 2) of elements from end coordinates (..., 2)."""
    delta = np.asarray(coords_j, float) - np.asarray(coords_i, float)
    L = np.linalg.norm(delta, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return L, delta / L[..., None]


def beam_stiffness_global(R: NDArray, K_local: NDArray) -> NDArray[np.float64]:
    """K = R^T K_local R, (..., 6, 6)."""
    return np.einsum("...ai,...ab,...bj->...ij", R, K_local, R)


def spring_stiffness(k: NDArray, direction: NDArray | None) -> NDArray[np.float64]:
    """(..., 6, 6) stiffness of two-node springs (COMBIN14-like).

    With a unit ``direction`` d (..., 2): a translational spring along d between the nodes'
    translations, k [[d d^T, -d d^T], [-d d^T, d d^T]].  With None: a rotational spring
    between the nodes' rotations.
    """
    k = np.asarray(k, dtype=float)
    K = np.zeros(k.shape + (6, 6))
    if direction is None:
        block = np.zeros(k.shape + (3, 3))
        block[..., 2, 2] = k
    else:
        d = np.zeros(k.shape + (3,))
        d[..., :2] = direction
        block = k[..., None, None] * d[..., :, None] * d[..., None, :]
    K[..., :3, :3] = K[..., 3:, 3:] = block
    K[..., :3, 3:] = K[..., 3:, :3] = -block
    return K


def spring_forces(u: NDArray, springs, rows: NDArray | None = None) -> NDArray[np.float64]:
    """Spring forces (..., n_springs) from nodal displacements ``u`` (..., n_rows, 3).

    ``springs`` are (i, j, k, direction) as in :attr:`fem.FrameModel.springs` (j = -1: to the
    ground; direction None: rotational); ``rows`` maps a node to its row of ``u`` (identity by
    default).  The force is k times the elongation along the direction, u_j - u_i (u_i for a
    spring to ground): positive when stretched.
    """
    rows = np.arange(u.shape[-2]) if rows is None else np.asarray(rows)
    out = np.zeros(u.shape[:-2] + (len(springs),))
    for index, (i, j, k, d) in enumerate(springs):
        ui = u[..., rows[i], :]
        rel = ui if j < 0 else u[..., rows[j], :] - ui
        out[..., index] = k * (rel[..., 2] if d is None else rel[..., :2] @ np.asarray(d))
    return out


def spring_energies(forces: NDArray, springs) -> NDArray[np.float64]:
    """Strain energy F^2 / (2 k) of each spring, from :func:`spring_forces`, J."""
    k = np.array([spring[2] for spring in springs], dtype=float)
    return 0.5 * forces**2 / k if len(k) else np.zeros_like(forces)


def section_forces(q_local: NDArray, L: NDArray, s: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """N, V, M at stations ``s`` (m, from node i) from local end forces q_local (..., 6).

    ``s`` broadcasts against the leading axes with one extra trailing axis of stations.
    """
    Fx_i, Fy_i, M_i = q_local[..., 0], q_local[..., 1], q_local[..., 2]
    N = -Fx_i[..., None] + 0.0 * s
    V = Fy_i[..., None] + 0.0 * s
    M = s * Fy_i[..., None] - M_i[..., None]
    return N, V, M


def hermite_displacements(u_local: NDArray, L: NDArray, t: NDArray) -> tuple[NDArray, NDArray]:
    """Local displacements (u', v') and rotation along elements at fractions ``t`` in [0, 1].

    Axial u' linear; transverse v' by the cubic Hermite functions (exact for a prismatic
    Euler-Bernoulli element without span load).  Returns ((..., n_t, 2), (..., n_t)).
    """
    u = np.asarray(u_local, dtype=float)
    t = np.asarray(t, dtype=float)
    Lb = np.asarray(L, dtype=float)[..., None]
    ax = (1 - t) * u[..., 0, None] + t * u[..., 3, None]
    h1, h2 = 1 - 3 * t**2 + 2 * t**3, Lb * (t - 2 * t**2 + t**3)
    h3, h4 = 3 * t**2 - 2 * t**3, Lb * (-(t**2) + t**3)
    v = h1 * u[..., 1, None] + h2 * u[..., 2, None] + h3 * u[..., 4, None] + h4 * u[..., 5, None]
    dh1, dh2 = (-6 * t + 6 * t**2) / Lb, 1 - 4 * t + 3 * t**2
    dh3, dh4 = (6 * t - 6 * t**2) / Lb, -2 * t + 3 * t**2
    theta = dh1 * u[..., 1, None] + dh2 * u[..., 2, None] + dh3 * u[..., 4, None] + dh4 * u[..., 5, None]
    return np.stack([ax, v], axis=-1), theta


RELEASED_DOF = {1: (2,), 2: (5,), 3: (2, 5)}
"""Local DOFs whose moment is released, per release flag (1: end i, 2: end j, 3: both)."""


def release_shape(K_local: NDArray, flags: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """The static shape of released plane elements (:func:`static_shape` with the rotations of
    :data:`RELEASED_DOF` released per flag (m,))."""
    flags = np.asarray(flags)
    released = np.zeros((len(flags), 6), dtype=bool)
    for flag, dofs in RELEASED_DOF.items():
        released[np.ix_(flags == flag, dofs)] = True
    return static_shape(K_local, released)


def static_shape(K_local: NDArray, released: NDArray, dropped: NDArray | None = None
                 ) -> tuple[NDArray, NDArray, NDArray]:
    """The static shape of elements with released DOFs, for any element size n (the plane's 6,
    the space's 12): their full local displacement from their nodes' u_full = T u - G r, the
    released DOFs u_r = -K_rr^-1 (K_rf u_f + r_r) (r: the element's fixed-end forces), T of the
    released columns zero, G = K_rr^-1 in the released block.  A ``dropped`` DOF is the
    element's own free motion, which no stiffness ties to the others (the twist of a space beam
    released at both ends): its row of T is zero -- it follows nothing and carries nothing.

    Parameters
    ----------
    K_local : (m, n, n)     element stiffness before the releases
    released : (m, n) bool  the released DOFs (K_rr of each element's set nonsingular)
    dropped : (m, n) bool   optional, the dropped DOFs

    Returns ``(rows, T, G)``: the elements with a released or dropped DOF (indices) and their
    (k, n, n) T and G; every condensation below is T^T (.) T of these rows, exact.
    """
    released = np.asarray(released, dtype=bool)
    dropped = np.zeros_like(released) if dropped is None else np.asarray(dropped, dtype=bool)
    n = released.shape[1]
    rows = np.flatnonzero(np.any(released | dropped, axis=1))
    T = np.repeat(np.eye(n)[None], len(rows), axis=0)
    G = np.zeros((len(rows), n, n))
    for k, row in enumerate(rows):
        d = np.flatnonzero(released[row] & ~dropped[row])
        f = np.flatnonzero(~released[row] & ~dropped[row])
        z = np.flatnonzero(dropped[row])
        T[k][z, z] = 0.0
        if d.size == 0:
            continue
        Krr_inv = np.linalg.inv(K_local[row][np.ix_(d, d)])
        T[k][np.ix_(d, d)] = 0.0
        T[k][np.ix_(d, f)] = -Krr_inv @ K_local[row][np.ix_(d, f)]
        G[k][np.ix_(d, d)] = Krr_inv
    return rows, T, G


def condense_released(K_local: NDArray, flags: NDArray, fixed_end: NDArray | None = None):
    """Static condensation of moment releases, exact: K_c = T^T K T = K_ff - K_fr K_rr^-1 K_rf,
    the released rows and columns zero; the fixed-end forces likewise r_c = T^T r =
    r - K_:r K_rr^-1 r_r (:func:`release_shape`).

    Parameters
    ----------
    K_local : (m, 6, 6)      element stiffness in local axes
    flags : (m,) int         0 none, 1 end i, 2 end j, 3 both
    fixed_end : (c, m, 6)    fixed-end forces per load case, optional

    Returns
    -------
    K_c (m, 6, 6), r_c (c, m, 6) or None
    """
    K = np.array(K_local, dtype=float, copy=True)
    r = None if fixed_end is None else np.array(fixed_end, dtype=float, copy=True)
    rows, T, _ = release_shape(K, flags)
    if rows.size:
        K[rows] = _exact_bending_rank(np.einsum("kai,kab,kbj->kij", T, K[rows], T), np.asarray(flags)[rows])
        if r is not None:
            r[:, rows] = np.einsum("kai,cka->cki", T, r[:, rows])
    return K, r


BENDING_DOF = (1, 2, 4, 5)
"""Local bending DOFs (v_i, theta_i, v_j, theta_j); axial (0, 3) and bending do not couple."""


def _exact_bending_rank(K_c: NDArray, flags: NDArray) -> NDArray:
    """Condensed elements (k, 6, 6) with their bending block of its exact rank: 1 with one end
    released (one bending mode, a transverse force at the released end: the block is
    c c^T / c_p, c its column of the released end's translation v_p -- v_j for end j, v_i for
    end i), 0 with both ends released.

    K_ff - K_fr K_rr^-1 K_rf leaves rounding of ~1e-16 of the bending stiffness in the null
    directions; on an axis-aligned bar that rounding is the whole diagonal of a free DOF, which
    the pivot test (:mod:`fem.stability`) must read as stiffness -- a mechanism solved as if
    stable, depending on the bar's orientation.  Built this way the null space is exact.
    """
    K = np.array(K_c, copy=True)
    b = np.array(BENDING_DOF)
    flags = np.asarray(flags)
    p = np.where(flags == 2, 2, 0)                     # v_j (end j) or v_i (end i), within BENDING_DOF
    k = np.arange(len(flags))[:, None]
    c = K[k, b[None, :], b[p][:, None]]                # (k, 4): the column of v_p
    c_pp = c[k[:, 0], p]
    one = (flags != 3) & (c_pp > 0)
    block = np.zeros((len(flags), 4, 4))
    block[one] = c[one, :, None] * c[one, None, :] / c_pp[one, None, None]
    K[:, b[:, None], b[None, :]] = block
    return K


def released_rotations(K_local: NDArray, flags: NDArray, u_local: NDArray, fixed_end: NDArray | None) -> NDArray:
    """(c, m, 6) local element displacements with the rotations of released ends replaced by the
    element's own end rotation, u_full = T u - G r (:func:`release_shape`; for drawing the
    deformed element)."""
    u = np.array(u_local, dtype=float, copy=True)
    rows, T, G = release_shape(K_local, flags)
    if rows.size:
        full = np.einsum("kab,ckb->cka", T, u[:, rows])
        if fixed_end is not None:
            full = full - np.einsum("kab,ckb->cka", G, fixed_end[:, rows])
        u[:, rows] = full
    return u
