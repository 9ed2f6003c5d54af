"""Correctly rounded sums of many floats, vectorized over the floats: the value ``math.fsum``
gives, bit for bit, so that a mean does not depend on the order of its points -- ~25 us for
8,200 points where ``math.fsum`` of ``tolist()`` takes ~300 us.

The values are split without error into slices of fixed precision, the extraction step of Rump,
Ogita & Oishi ("Accurate floating-point summation part I: faithful rounding", SIAM J. Sci.
Comput. 31 (2008) 189): with sigma = 2^M ufp(max |p|) and 2^M >= 2 (n + 1) (ufp: the largest
power of 2 not above its argument),

    q = (sigma + p) - sigma,    p <- p - q,

both exact in round-to-nearest: every q is a multiple of eps sigma (eps = 2^-53) and every
partial sum of the n values q stays within sigma, so ``sum(q)`` is exact in whatever order numpy
adds them; the remainders p are the rounding errors of sigma + p, at most eps sigma.  Each pass
takes 53 - M bits of every value (38 for 8,200 points); the passes stop where no remainder is
left, and the exact sum is then the few partial sums' total, rounded once by ``math.fsum``.
Values of one sign whose exponents lie within 53 - 2M of each other (23 for 8,200 points: a
spread of up to ~4e6) take one pass: their remainders, multiples of the smallest value's unit,
then add without error as they are, and the two exact sums are rounded once by their addition.
Values near the largest float (sigma would overflow), or not finite, go to ``math.fsum`` as they
are (which raises on an overflow or inf - inf, as before).

:func:`exact_sums` takes (k, n) rows a row at a time: a pass's temporaries are then one row long
(8,200 points: 64 KiB, reused by the allocator), where a (k, n) block of them is fresh memory
each time -- 22 rows of 8,200 points at once took 2.1 ms, a row at a time 0.55 ms, on this
project's 2-core AMD EPYC VM (the page faults of fresh memory cost more than the arithmetic).

Examples
--------
>>> import numpy as np
>>> x = np.array([[1e16, 1.0, -1e16, 1.0], [0.1, 0.1, 0.1, 0.1]])
>>> exact_sums(x).tolist()                            # what math.fsum gives
[2.0, 0.4]
>>> float(np.sum(x[0]))                               # numpy's rounded sum
1.0
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

_FLOOR = 2.0 ** -969
"""Below this largest remainder a row's last bits are summed by ``math.fsum``: there eps sigma
would approach the subnormal range, where a pass no longer takes a fixed number of bits."""


def exact_sum(values: ArrayLike, bounds: tuple[float, float] | None = None) -> float:
    """The correctly rounded sum of ``values`` (``math.fsum`` of them; module docstring).

    Parameters
    ----------
    values : (n,) array_like     finite floats (with a NaN or inf they are given to
                                 ``math.fsum`` as they are)
    bounds : (min, max) of ``values`` where the caller has them (else computed here)

    Returns
    -------
    float
    """
    x = np.asarray(values, dtype=float).ravel()          # read only: the passes work on copies
    n = x.size
    if n == 0:
        return 0.0
    bits = math.ceil(math.log2(2 * (n + 1)))             # M: 2^M >= 2 (n + 1)
    low, high = (float(x.min()), float(x.max())) if bounds is None else map(float, bounds)
    largest = max(high, -low)
    if not (math.isfinite(largest) and 0.0 < largest < 2.0 ** (1023 - bits) and bits <= 26):
        return math.fsum(x.tolist())  # zeros, near overflow, not finite, > 3e7 points (< 27 bits a pass)
    if low > 0.0 or high < 0.0:
        e_high = math.frexp(max(abs(high), abs(low)))[1]
        e_low = math.frexp(min(abs(high), abs(low)))[1]
        if e_high - e_low <= 53 - 2 * bits:  # one pass; the remainders' sum is exact as it is
            sigma = math.ldexp(0.5, bits + e_high)       # 2^M ufp(largest)
            q = x + sigma
            q -= sigma                                   # exact: a multiple of eps sigma
            return float(q.sum() + (x - q).sum())        # |partial sums| <= 2^52 units: exact
    parts: list[float] = []
    p = x.copy()
    while largest >= _FLOOR:
        sigma = math.ldexp(0.5, bits + math.frexp(largest)[1])  # 2^M ufp(largest)
        q = p + sigma
        q -= sigma                                       # exact: a multiple of eps sigma
        p -= q                                           # exact: the rounding error of sigma + p
        parts.append(float(q.sum()))                     # exact in any order: |partial sums| <= sigma
        largest = max(float(p.max()), -float(p.min()))
    return math.fsum(parts + (p.tolist() if largest > 0.0 else []))


def exact_sums(values: ArrayLike) -> NDArray[np.float64]:
    """:func:`exact_sum` of each row of (k, n) ``values``: (k,) floats."""
    rows = np.asarray(values, dtype=float)
    if rows.ndim != 2:
        raise ValueError(f"exact_sums takes (k, n) rows, got {rows.shape}")
    return np.array([exact_sum(row) for row in rows], dtype=float).reshape(len(rows))
