"""The rigid platform's dynamics: its 6x6 mass matrix at P and its six natural frequencies on
the Castigliano stiffness (the legs massless), vectorized over poses.

Coordinates: the deflection of P (dx, dy, dz, rx, ry, rz), small rotations about the ground
axes (the stiffness model's).  A rigid body of mass m, inertia J about its centre of mass in
platform axes, its centre at r in the platform frame, at a pose of rotation R: its centre is at
c = R r from P and its kinetic energy 1/2 m |v - [c]x w|^2 + 1/2 w^T (R J R^T) w, so

    M = [[m I,      -m [c]x               ],
         [m [c]x,    R J R^T + m [c]x^T [c]x]]

([c]x the cross-product matrix, [c]x^T [c]x = |c|^2 I - c c^T: the parallel-axis theorem).
The frequencies solve K phi = omega^2 M phi, in the inverse form mu = 1 / omega^2 the
eigenvalues of L^T C L (L L^T = M, C = K^-1 the compliance the model gives without an inverse).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
from numpy.typing import NDArray


def cross_matrix(c: NDArray) -> NDArray[np.float64]:
    """(..., 3, 3) [c]x with [c]x v = c x v, of c (..., 3).

    >>> cross_matrix(np.array([1.0, 2.0, 3.0])) @ np.array([0.0, 0.0, 1.0])
    array([ 2., -1.,  0.])
    """
    c = np.asarray(c, dtype=float)
    out = np.zeros(c.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = -c[..., 2], c[..., 1]
    out[..., 1, 0], out[..., 1, 2] = c[..., 2], -c[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -c[..., 1], c[..., 0]
    return out


def rigid_body_mass(bodies: Sequence, R: NDArray) -> NDArray[np.float64]:
    """(n, 6, 6) mass matrix at P of the rigid bodies on the platform (see the module).

    Parameters
    ----------
    bodies : sequence of objects with ``m`` (kg), ``J`` (3, 3) kg m^2 about the centre of mass in
        platform axes and ``at`` (3,) m the centre in the platform frame
    R : (n, 3, 3) or (3, 3)
        The platform's rotation at each pose.
    """
    R = np.asarray(R, dtype=float)
    single = R.ndim == 2
    R = R[None] if single else R
    M = np.zeros((len(R), 6, 6))
    for body in bodies:
        c = R @ np.asarray(body.at, dtype=float)
        X = cross_matrix(c)
        m = float(body.m)
        M[:, :3, :3] += m * np.eye(3)
        M[:, :3, 3:] -= m * X
        M[:, 3:, :3] += m * X
        M[:, 3:, 3:] += R @ np.asarray(body.J, dtype=float) @ np.swapaxes(R, 1, 2) + m * np.swapaxes(X, 1, 2) @ X
    return M[0] if single else M


def natural_modes(compliance: NDArray, M: NDArray) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rigid platform's six modes on the compliance ``compliance`` (n, 6, 6) at P with mass
    matrix ``M`` (n, 6, 6) (generalized symmetric eigenproblem K phi = omega^2 M phi): the
    frequencies (n, 6) (Hz, ascending) 1 / (2 pi sqrt(mu)), mu the eigenvalues of L^T C L
    (L L^T = M), and the shapes (n, 6, 6), column j mode j, phi = L^-T psi (phi^T M phi = 1).

    Raises
    ------
    numpy.linalg.LinAlgError
        ``M`` is not positive definite.
    """
    C = np.asarray(compliance, dtype=float)
    L = np.linalg.cholesky(np.broadcast_to(np.asarray(M, dtype=float), C.shape))
    S = np.swapaxes(L, -1, -2) @ C @ L
    mu, psi = np.linalg.eigh(0.5 * (S + np.swapaxes(S, -1, -2)))
    mu, psi = mu[..., ::-1], psi[..., ::-1]        # descending mu: the lowest mode first
    phi = np.linalg.solve(np.swapaxes(L, -1, -2), psi)
    return 1.0 / (2.0 * np.pi * np.sqrt(mu)), phi


def natural_frequencies(compliance: NDArray, M: NDArray) -> NDArray[np.float64]:
    """(n, 6) natural frequencies (Hz, ascending) of :func:`natural_modes`."""
    return natural_modes(compliance, M)[0]


def paired_modes(phi: NDArray, shapes: NDArray, M: NDArray) -> tuple[NDArray[np.int_], NDArray[np.float64]]:
    """For each rigid-platform mode (columns of ``phi`` (6, 6)) the mode among ``shapes`` (k, 6):
    another model's motions of P) most like it by the mass-weighted modal assurance criterion
    MAC = (phi^T M u)^2 / ((phi^T M phi)(u^T M u)), ``M`` (6, 6): indices (6,) and MACs (6,)."""
    phi, U, M = (np.asarray(a, dtype=float) for a in (phi, shapes, M))
    cross = (phi.T @ M @ U.T) ** 2
    norms = np.einsum("ij,ik,kj->j", phi, M, phi)[:, None] * np.einsum("ki,ij,kj->k", U, M, U)[None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        mac = np.where(norms > 0, cross / np.where(norms > 0, norms, 1.0), 0.0)
    best = np.argmax(mac, axis=1)
    return best, mac[np.arange(len(best)), best]


def weight_wrench(bodies: Sequence, R: NDArray, gravity: NDArray) -> NDArray[np.float64]:
    """(n, 6) wrench at P (N, N m, ground axes) of the bodies' weights m g at their centres R r."""
    R = np.asarray(R, dtype=float).reshape(-1, 3, 3)
    g = np.asarray(gravity, dtype=float)
    W = np.zeros((len(R), 6))
    for body in bodies:
        F = float(body.m) * g
        W[:, :3] += F
        W[:, 3:] += np.cross(R @ np.asarray(body.at, dtype=float), F)
    return W


__all__ = ["cross_matrix", "natural_frequencies", "natural_modes", "paired_modes", "rigid_body_mass", "weight_wrench"]
