"""Co-rotational kernels of the space frame: beams, chord springs and joint stiffnesses at large
rotations, their consistent tangents by complex-step differentiation.

A node's state is its displacement u (3,) and its rotation matrix R (3, 3) (the turn of its
triad from the initial one), carried as A = R - I (:func:`turn`) so that small rotations keep
their relative accuracy (a tiny load gives the linear solution to 1e-9); a variation of the state is (du, dw), dw the spatial spin
(R + dR = exp(skew(dw)) R), and every force vector here is conjugate to (du, dw).

The beam (Battini & Pacoste, "Co-rotational beam elements with warping effects in instability
problems", CMAME 191 (2002) 1755-1789, sec. 3; Crisfield, *Non-linear Finite Element Analysis
of Solids and Structures*, vol. 2, 1997, ch. 17) keeps its own linear local stiffness in a
frame R_r = [r_1 r_2 r_3] that follows the element: r_1 along the current chord, r_3 = r_1 x q /
|r_1 x q| with q the mean of the end triads' local y axes, r_2 = r_3 x r_1.  Its seven natural
deformations are the stretch u_bar = l_n - l_0 and the local end rotations
theta_k = log(R_r^T R_k R_0) (rotation vectors, R_0 the initial local axes); their forces
q = dE/d(u_bar, theta_1, theta_2) come from the element's linear local stiffness k_n
(:func:`natural_stiffness`; tapered, Timoshenko and released elements keep theirs) and from the
shortening of the chord by the element's bending in both planes, (1/2) (theta_z^T G_z theta_z +
theta_y^T G_y theta_y) (the shallow arch of :mod:`fem.corotational`).  The internal forces are

    f = [-N r_1, R_r m_1, N r_1, R_r m_2] - E G (m_1 + m_2),   m_k = T_s^-T(theta_k) q_k,

with T_s^-1(theta) = a I + (1 - a) e e^T - skew(theta) / 2 (a = (theta/2) cot(theta/2)) the map
from a local spin to the change of the rotation vector, E = diag(R_r, R_r, R_r, R_r) and G the
12 x 3 matrix of Battini & Pacoste's eq. (22) that gives the spin of R_r from the element's
variations.  The tangent K_t = df / d(du, dw) is the exact derivative of f, taken by the complex
step (Squire & Trapp 1998; Martins, Sturdza & Alonso, ACM TOMS 29 (2003) 245-262): each of the
12 variations is applied as i h, h = 1e-30, every function here being analytic in its
arguments, so Im f / h is the derivative to rounding (no subtractive error).  It is not
symmetric where the nodes carry moments (the spin variables: its skew part is half the skew of
the nodal moments), and symmetric at a state without nodal moments.

A joint stiffness K6 between nodes i and j (or node i and the ground) acts on the relative
motion x = (u_j - u_i, log(R_j R_i^T)) in global axes: E = x^T K6 x / 2 (a bushing, a rotational
spring, a spring between coincident nodes or to the ground: their global directions stay).  A
translational spring between distinct nodes acts along the current chord.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

STEP = 1.0e-30
"""The complex step h."""
NATURAL_DOF = (6, 3, 4, 5, 9, 10, 11)
"""The local DOFs (u_x j, r_x i, r_y i, r_z i, r_x j, r_y j, r_z j) the natural deformations are."""


def natural_stiffness(K_local: NDArray) -> NDArray[np.float64]:
    """(..., 7, 7) stiffness of (u_bar, theta_1, theta_2) from local element stiffnesses (..., 12, 12):
    K_local annihilates the rigid motions, so these rows and columns are exactly k_n."""
    idx = np.array(NATURAL_DOF)
    return np.asarray(K_local, dtype=float)[..., idx[:, None], idx[None, :]]


def skew(v: NDArray) -> NDArray:
    """(..., 3, 3) skew matrices of vectors (..., 3): skew(a) b = a x b."""
    v = np.asarray(v)
    out = np.zeros(v.shape + (3,), dtype=v.dtype)
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return out


_SPINS = skew(np.eye(3))
"""skew(e_k), k = x, y, z."""


def _dot(a, b):
    return np.sum(a * b, axis=-1)        # no conjugate: analytic for the complex step


def _cross(a, b):
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1], a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], -1)


def exp_rotation(w: NDArray) -> NDArray[np.float64]:
    """(..., 3, 3) rotation matrices exp(skew(w)) of real rotation vectors w (..., 3) (Rodrigues).

    >>> np.round(exp_rotation(np.array([0.0, 0.0, np.pi / 2])), 12).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    return np.eye(3) + turn(w)


def turn(w: NDArray) -> NDArray[np.float64]:
    """(..., 3, 3) exp(skew(w)) - I of real rotation vectors w (..., 3): a W + b W^2, accurate to
    rounding relative to |w| however small (the state keeps its rotations in this form)."""
    w = np.asarray(w, dtype=float)
    t2 = np.sum(w * w, axis=-1)
    t = np.sqrt(t2)
    small = t2 < 1e-8
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(small, 1.0 - t2 / 6.0, np.sin(t) / np.where(small, 1.0, t))
        b = np.where(small, 0.5 - t2 / 24.0, 2.0 * np.sin(0.5 * t) ** 2 / np.where(small, 1.0, t2))
    W = skew(w)
    return a[..., None, None] * W + b[..., None, None] * (W @ W)


def log_rotation(R: NDArray) -> NDArray:
    """(..., 3) rotation vectors of rotation matrices (..., 3, 3), |theta| <= pi.

    >>> np.round(log_rotation(exp_rotation(np.array([0.3, -1.2, 2.0]))), 12).tolist()
    [0.3, -1.2, 2.0]
    """
    return log_turn(np.asarray(R) - np.eye(3))


def log_turn(A: NDArray) -> NDArray:
    """(..., 3) rotation vectors theta of rotations given as A = R - I (..., 3, 3), |theta| <= pi,
    through the unit quaternion (Spurrier's choice of the largest of its four components, by real
    parts): small rotations keep their relative accuracy (w = sqrt(4 + tr A) / 2, v from the
    skew part of A); analytic, so complex-step safe.

    >>> float(log_turn(turn(np.array([1e-12, 0.0, 0.0])))[0])
    1e-12
    """
    A = np.asarray(A)
    trA = A[..., 0, 0] + A[..., 1, 1] + A[..., 2, 2]
    tr = 3.0 + trA
    dtype = np.result_type(A.dtype, np.float64)
    if np.all(tr.real > 0.0):       # every angle below 2 pi / 3 (local rotations): w >= 1/2, the trace branch
        w = 0.5 * np.sqrt(4.0 + trA)
        v = np.stack([A[..., 2, 1] - A[..., 1, 2], A[..., 0, 2] - A[..., 2, 0], A[..., 1, 0] - A[..., 0, 1]], -1)
        return _from_quaternion(w, v / (4 * w)[..., None], dtype)
    R = A + np.eye(3)
    d = [R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]]
    choice = np.argmax(np.stack([tr.real, d[0].real, d[1].real, d[2].real], -1), axis=-1)
    quat = np.empty(A.shape[:-2] + (4,), dtype=dtype)
    with np.errstate(divide="ignore", invalid="ignore"):
        cases = []
        w = 0.5 * np.sqrt(4.0 + trA + 0j if dtype.kind == "c" else 4.0 + trA)
        cases.append((w, (A[..., 2, 1] - A[..., 1, 2]) / (4 * w), (A[..., 0, 2] - A[..., 2, 0]) / (4 * w),
                      (A[..., 1, 0] - A[..., 0, 1]) / (4 * w)))
        for k in range(3):
            i, j = (k + 1) % 3, (k + 2) % 3
            arg = 1.0 + d[k] - d[i] - d[j]
            v = 0.5 * np.sqrt(arg + 0j if dtype.kind == "c" else arg)
            comp = [None, None, None]
            comp[k] = v
            comp[i] = (R[..., i, k] + R[..., k, i]) / (4 * v)
            comp[j] = (R[..., j, k] + R[..., k, j]) / (4 * v)
            cases.append(((R[..., j, i] - R[..., i, j]) / (4 * v), *comp))
    for c, (w, x, y, z) in enumerate(cases):
        pick = choice == c
        quat[pick] = np.stack([w, x, y, z], -1)[pick]
    quat = np.where((quat[..., :1].real < 0), -quat, quat)
    return _from_quaternion(quat[..., 0], quat[..., 1:], dtype)


def _from_quaternion(w: NDArray, v: NDArray, dtype) -> NDArray:
    """The rotation vector of the unit quaternion (w >= 0, v): 2 atan(|v| / w) v / |v|."""
    s = np.sqrt(_dot(v, v) + (0j if dtype.kind == "c" else 0.0))
    small = np.abs(s.real) < 1e-6 * np.maximum(np.abs(w.real), 1e-300)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = s / w
        series = 2.0 / w * (1.0 - x**2 / 3.0 + x**4 / 5.0)
        angle = np.where(w.real > 0.5 * s.real, 2.0 * np.arctan(x), np.pi - 2.0 * np.arctan(w / s))
        factor = np.where(small, series, angle / np.where(small, 1.0, s))
    return factor[..., None] * v


def inverse_tangent(theta: NDArray) -> NDArray:
    """(..., 3, 3) T_s^-1(theta) = a I + (1 - a) e e^T - skew(theta) / 2, a = (t/2) cot(t/2): the
    change of the rotation vector theta of R per spatial spin of R (d theta = T_s^-1 dw)."""
    t2 = _dot(theta, theta)
    small = np.abs(t2.real) < 1e-4
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.sqrt(t2 + (0j if np.iscomplexobj(theta) else 0.0))
        half = 0.5 * np.where(small, 1.0, t)
        a_exact = half / np.tan(half)
        a = np.where(small, 1.0 - t2 / 12.0 - t2**2 / 720.0 - t2**3 / 30240.0, a_exact)
        b = np.where(small, 1.0 / 12.0 + t2 / 720.0 + t2**2 / 30240.0, (1.0 - a_exact) / np.where(small, 1.0, t2))
    return (a[..., None, None] * np.eye(3) + b[..., None, None] * theta[..., :, None] * theta[..., None, :]
            - 0.5 * skew(theta))


def beam_deformations(X21: NDArray, R0: NDArray, u: NDArray, A: NDArray) -> tuple:
    """(d (m, 7), R_r (m, 3, 3), l_n (m,), r_1 (m, 3), (q, q_1, q_2)): the natural deformations
    (u_bar, theta_1, theta_2) of beams (arguments as :func:`beam_forces`), the co-rotated frame
    (columns r_1, r_2, r_3), the chord's length and direction, and the mean and end y axes.

    Every rotation is carried as its difference from a reference (R_k - I, R_r - R_0), so the
    local rotations theta_k = log(R_r^T R_k R_0) keep their relative accuracy at any size: with
    R_r = R_0 + D, R_r^T R_k R_0 - I = R_0^T A_k R_0 + D^T R_0 + D^T A_k R_0."""
    L0 = np.sqrt(_dot(X21, X21))
    gap = u[:, 1] - u[:, 0]
    x = X21 + gap
    ln = np.sqrt(_dot(x, x))
    stretch = (2.0 * _dot(X21, gap) + _dot(gap, gap)) / (ln + L0)
    r1 = x / ln[:, None]
    e1, e2, e3 = R0[:, :, 0], R0[:, :, 1], R0[:, :, 2]
    d1 = (gap * L0[:, None] - X21 * stretch[:, None]) / (ln * L0)[:, None]      # r_1 - e_1
    a1 = np.einsum("mab,mb->ma", A[:, 0], e2)
    a2 = np.einsum("mab,mb->ma", A[:, 1], e2)
    q1, q2 = e2 + a1, e2 + a2
    dq = 0.5 * (a1 + a2)
    q = e2 + dq
    dc = _cross(e1, dq) + _cross(d1, e2) + _cross(d1, dq)                       # r_1 x q - e_3
    c2 = 1.0 + 2.0 * _dot(e3, dc) + _dot(dc, dc)
    c = np.sqrt(c2)
    inv_m1 = -(c2 - 1.0) / (c * (1.0 + c))                                       # 1 / |c| - 1
    d3 = dc / c[:, None] + e3 * inv_m1[:, None]                                  # r_3 - e_3
    d2 = _cross(e3, d1) + _cross(d3, e1) + _cross(d3, d1)                        # r_2 - e_2 (e_3 x e_1 = e_2)
    D = np.stack([d1, d2, d3], axis=-1)
    Rr = R0 + D
    DT = np.swapaxes(D, 1, 2)
    R0T = np.swapaxes(R0, 1, 2)

    def local(Ak):
        return R0T @ Ak @ R0 + DT @ R0 + DT @ Ak @ R0

    t1, t2 = log_turn(local(A[:, 0])), log_turn(local(A[:, 1]))
    d = np.concatenate([stretch[:, None], t1, t2], axis=1)
    return d, Rr, ln, r1, (q, q1, q2)


def beam_forces(X21: NDArray, R0: NDArray, k_n: NDArray, Gz: NDArray, Gy: NDArray, u: NDArray, A: NDArray
                ) -> tuple[NDArray, NDArray]:
    """Internal forces and natural forces of space co-rotational beams (the module docstring).

    Parameters
    ----------
    X21 : (m, 3)          initial chord X_j - X_i, m
    R0 : (m, 3, 3)        initial local axes as columns (local x, y, z in global axes)
    k_n : (m, 7, 7)       natural stiffness (:func:`natural_stiffness`), axial row uncoupled
    Gz, Gy : (m, 2, 2)    bowing matrices of the x-y and x-z planes (zero: the linear local element)
    u : (m, 2, 3)         end displacements, m (real or complex)
    A : (m, 2, 3, 3)      end rotations as R - I (:func:`turn`)

    Returns
    -------
    f : (m, 12)   internal forces (f_i, m_i, f_j, m_j), global axes, conjugate to (du, dw); N, N m
    q : (m, 7)    natural forces (N, M_1 (3), M_2 (3)): axial force (tension positive) and the
                  end moments in the co-rotated frame
    """
    d, Rr, ln, r1, (q, q1, q2) = beam_deformations(X21, R0, u, A)
    t1, t2 = d[:, 1:4], d[:, 4:7]
    qn = np.einsum("mab,mb->ma", k_n, d)
    tz, ty = np.stack([t1[:, 2], t2[:, 2]], 1), np.stack([t1[:, 1], t2[:, 1]], 1)
    Gtz, Gty = np.einsum("mab,mb->ma", Gz, tz), np.einsum("mab,mb->ma", Gy, ty)
    qn[:, 0] = qn[:, 0] + k_n[:, 0, 0] * 0.5 * (_dot(tz, Gtz) + _dot(ty, Gty))
    N = qn[:, 0]
    qn[:, [3, 6]] = qn[:, [3, 6]] + N[:, None] * Gtz
    qn[:, [2, 5]] = qn[:, [2, 5]] + N[:, None] * Gty
    m1 = np.einsum("mba,mb->ma", inverse_tangent(t1), qn[:, 1:4])
    m2 = np.einsum("mba,mb->ma", inverse_tangent(t2), qn[:, 4:7])
    s = m1 + m2
    ql, q1l, q2l = (np.einsum("mba,mb->ma", Rr, v) for v in (q, q1, q2))
    eta, e11, e12 = ql[:, 0] / ql[:, 1], q1l[:, 0] / ql[:, 1], q1l[:, 1] / ql[:, 1]
    e21, e22 = q2l[:, 0] / ql[:, 1], q2l[:, 1] / ql[:, 1]
    zero = np.zeros_like(ln)
    tu = np.stack([zero, -s[:, 2] / ln, (eta * s[:, 0] + s[:, 1]) / ln], 1)     # (G s) at u_i, local; -that at u_j
    w1 = np.stack([0.5 * e12 * s[:, 0], -0.5 * e11 * s[:, 0], zero], 1)
    w2 = np.stack([0.5 * e22 * s[:, 0], -0.5 * e21 * s[:, 0], zero], 1)
    rot = lambda v: np.einsum("mab,mb->ma", Rr, v)   # noqa: E731  local -> global
    f = np.concatenate([-N[:, None] * r1 - rot(tu), rot(m1 - w1), N[:, None] * r1 + rot(tu), rot(m2 - w2)], axis=1)
    return f, qn


def link_forces(K6: NDArray, u: NDArray, A: NDArray) -> NDArray:
    """(m, 12) forces of joint stiffnesses K6 (m, 6, 6) between two nodes, on (u (m, 2, 3), A = R - I
    (m, 2, 3, 3)): E = x^T K6 x / 2, x = (u_j - u_i, log(R_j R_i^T)); conjugate to (du, dw) of both."""
    AiT = np.swapaxes(A[:, 0], 1, 2)
    Arel = A[:, 1] + AiT + A[:, 1] @ AiT                   # R_j R_i^T - I
    Rrel = Arel + np.eye(3)
    theta = log_turn(Arel)
    F = np.einsum("mab,mb->ma", K6, np.concatenate([u[:, 1] - u[:, 0], theta], axis=1))
    mj = np.einsum("mba,mb->ma", inverse_tangent(theta), F[:, 3:])
    mi = -np.einsum("mba,mb->ma", Rrel, mj)
    return np.concatenate([-F[:, :3], mi, F[:, :3], mj], axis=1)


def ground_forces(K6: NDArray, u: NDArray, A: NDArray) -> NDArray:
    """(m, 6) forces of joint stiffnesses K6 (m, 6, 6) from nodes to the ground: x = (u, log R), A = R - I."""
    theta = log_turn(A[:, 0])
    F = np.einsum("mab,mb->ma", K6, np.concatenate([u[:, 0], theta], axis=1))
    return np.concatenate([F[:, :3], np.einsum("mba,mb->ma", inverse_tangent(theta), F[:, 3:])], axis=1)


def chord_forces(X21: NDArray, k: NDArray, u: NDArray, A: NDArray) -> NDArray:
    """(m, 12) forces of translational springs k (m,) N/m along the current chord between nodes
    first X21 (m, 3) apart: N = k (l_n - l_0) along it."""
    L0 = np.sqrt(_dot(X21, X21))
    gap = u[:, 1] - u[:, 0]
    x = X21 + gap
    ln = np.sqrt(_dot(x, x))
    N = k * (2.0 * _dot(X21, gap) + _dot(gap, gap)) / (ln + L0)
    e = x / ln[:, None]
    z = np.zeros_like(e)
    return np.concatenate([-N[:, None] * e, z, N[:, None] * e, z], axis=1)


def with_tangent(kernel, data: tuple, u: NDArray, A: NDArray) -> tuple[NDArray, NDArray, object]:
    """(f (m, 6n), K_t (m, 6n, 6n), the rest of the kernel's output or None) of
    ``kernel(*data, u, A)`` (a kernel above, the forces its output or its first one; ``data`` its
    element arrays, leading axis m) at end states u (m, n, 3), A = R - I (m, n, 3, 3):
    K_t[:, :, k] = Im f(state + i h e_k) / h, the translation DOFs perturbed additively and the
    rotation DOFs by a spin, R -> (I + i h skew(e)) R, i.e. A -> A + i h skew(e) (I + A) (exp's
    first order: exact in the complex step)."""
    m, n = u.shape[:2]
    out = kernel(*data, u, A)
    f, rest = (out[0], out[1:]) if isinstance(out, tuple) else (out, None)
    nk = 6 * n
    if m == 0:
        return f, np.zeros((0, nk, nk)), rest
    uc = np.array(np.broadcast_to(u, (nk,) + u.shape), dtype=complex)
    Ac = np.array(np.broadcast_to(A, (nk,) + A.shape), dtype=complex)
    for k in range(nk):
        node, c = divmod(k, 6)
        if c < 3:
            uc[k, :, node, c] += 1j * STEP
        else:
            Ac[k, :, node] = Ac[k, :, node] + 1j * STEP * _SPINS[c - 3] @ (np.eye(3) + Ac[k, :, node])
    tiled = tuple(np.concatenate([np.asarray(a)] * nk, axis=0) for a in data)
    fc = kernel(*tiled, uc.reshape((nk * m,) + u.shape[1:]), Ac.reshape((nk * m,) + A.shape[1:]))
    fc = fc[0] if isinstance(fc, tuple) else fc
    K = np.moveaxis(fc.reshape(nk, m, nk).imag / STEP, 0, 2)
    return f, K, rest
