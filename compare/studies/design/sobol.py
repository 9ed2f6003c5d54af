"""Sobol' sensitivity indices from a Saltelli design (``sampling: {method: saltelli, samples: N}``).

The design (Saltelli 2002; Saltelli et al. 2010, "Variance based sensitivity analysis of model
output", Comput. Phys. Commun. 181, 259-270): two independent samples A and B of N points in
the unit cube of the d parameters -- the two halves of one scrambled Sobol' sequence of 2 d
dimensions -- and, for each parameter i, the matrix AB_i: A with its column i taken from B.
The designs run in that order, N (d + 2) of them: A, B, AB_1, ..., AB_d.

With the outputs f(A), f(B), f(AB_i) (N,) each and V the variance of f over A and B together:

- first order (Saltelli et al. 2010, Table 2 (b)):  S_i  = mean(f(B) (f(AB_i) - f(A))) / V
- total (Jansen 1999; Saltelli et al. 2010, Table 2 (f)):  ST_i = mean((f(A) - f(AB_i))^2) / (2 V)

S_i is the share of the output's variance that parameter i causes alone, ST_i the share it
takes part in (alone and with the others): ST_i - S_i is its interactions, 1 - sum S_i all the
interactions.  The estimators converge as 1/sqrt(N); both can come out slightly below 0 or
above 1 at small N.  A point j whose outputs are not all finite (a design with no valid pose) is
left out of every index, so that each index pairs the same points.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

METHOD = ("Sobol' indices from a Saltelli design: first order S1 (Saltelli et al. 2010), total ST (Jansen "
          "1999), each the share of the column's variance over the designs")


def saltelli_matrices(u: NDArray, d: int) -> NDArray[np.float64]:
    """The Saltelli design of ``u`` (N, 2 d) unit-cube points: (N (d + 2), d), the rows of A,
    B, AB_1, ..., AB_d in turn (A = u[:, :d], B = u[:, d:]).

    >>> saltelli_matrices(np.array([[0.1, 0.2, 0.7, 0.8]]), 2).tolist()
    [[0.1, 0.2], [0.7, 0.8], [0.7, 0.2], [0.1, 0.8]]
    """
    u = np.asarray(u, dtype=float)
    if u.ndim != 2 or u.shape[1] != 2 * d:
        raise ValueError(f"a Saltelli design of {d} parameters takes (N, {2 * d}) points, got {u.shape}")
    a, b = u[:, :d], u[:, d:]
    blocks = [a, b]
    for i in range(d):
        ab = a.copy()
        ab[:, i] = b[:, i]
        blocks.append(ab)
    return np.vstack(blocks)


def split(y: NDArray, d: int) -> tuple[NDArray, NDArray, NDArray]:
    """The outputs ``y`` (N (d + 2),) in design order as f(A) (N,), f(B) (N,), f(AB) (d, N)."""
    y = np.asarray(y, dtype=float)
    if y.ndim != 1 or len(y) % (d + 2):
        raise ValueError(f"a Saltelli design of {d} parameters has N ({d} + 2) outputs, got {y.shape}")
    blocks = y.reshape(d + 2, -1)
    return blocks[0], blocks[1], blocks[2:]


def sobol_indices(y: NDArray, d: int) -> dict:
    """First-order and total Sobol' indices of the outputs ``y`` (N (d + 2),) of a Saltelli
    design (:func:`saltelli_matrices` order) of ``d`` parameters.

    Returns
    -------
    dict
        ``S1`` (d,) and ``ST`` (d,) ndarrays (NaN where the output does not vary or fewer than
        two points are finite), ``n`` the points used (of N) and ``variance`` V.

    An output of x1 alone: f(AB_2) = f(A), so x2's indices are 0 exactly.

    >>> u = saltelli_matrices(np.random.default_rng(0).random((64, 4)), 2)
    >>> r = sobol_indices(u[:, 0] ** 2, 2)
    >>> r["n"], float(r["S1"][1]), float(r["ST"][1])
    (64, 0.0, 0.0)
    """
    f_a, f_b, f_ab = split(y, d)
    finite = np.isfinite(f_a) & np.isfinite(f_b) & np.isfinite(f_ab).all(axis=0)
    n = int(finite.sum())
    nan = np.full(d, np.nan)
    if n < 2:
        return {"S1": nan, "ST": nan.copy(), "n": n, "variance": float("nan")}
    f_a, f_b, f_ab = f_a[finite], f_b[finite], f_ab[:, finite]
    variance = float(np.var(np.concatenate([f_a, f_b])))
    if not variance > 0:
        return {"S1": nan, "ST": nan.copy(), "n": n, "variance": variance}
    first = np.mean(f_b * (f_ab - f_a), axis=1) / variance
    total = 0.5 * np.mean((f_a - f_ab) ** 2, axis=1) / variance
    return {"S1": first, "ST": total, "n": n, "variance": variance}


def summary(outputs: dict[str, NDArray], names: list[str]) -> dict:
    """The summary's ``sobol`` block of a Saltelli design of the parameters ``names``:
    ``outputs`` maps each result column to its values (N (d + 2),) in design order (NaN where a
    design has no value: its point is left out); per column, each parameter's ``S1`` and ``ST``
    (None where unknown)."""
    d = len(names)
    values: dict[str, dict] = {}
    used = {}
    n_designs = 0
    for column, y in outputs.items():
        found = sobol_indices(y, d)
        n_designs = len(y)
        used[column] = found["n"]
        values[column] = {name: {"S1": _clean(found["S1"][k]), "ST": _clean(found["ST"][k])}
                          for k, name in enumerate(names)}
    return {"method": METHOD, "base_samples": n_designs // (d + 2), "points_used": used, "values": values}


def _clean(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None
