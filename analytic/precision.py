"""Extended precision where the machine is near a singularity.

Near a parallel singularity the force matrix A (Eq. 8) is ill-conditioned and B = A^-1 (so the
joint forces and C = B^T S B) loses about log10 cond(A) digits in double precision: at
cond(A) = 1e6 only ~10 are left, from the rounding of the platform points alone.  The analytic
model therefore evaluates the poses whose cond(A) exceeds :data:`REFINE_CONDITION` a second
time in ``numpy.longdouble`` (x87 80-bit on x86-64 Linux: 64-bit mantissa, eps = 1.1e-19),
which gives C and the joint forces to ~1e-13 of their largest entry up to cond(A) = 1e6.
Where ``longdouble`` is plain double (Windows, Apple arm64), :data:`EXTENDED` is False and the
second pass is skipped: C then carries errors of about eps * cond(A) there.

The stiffness K = A S^-1 A^T needs no such care: it is a product of well-conditioned factors.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

REFINE_CONDITION = 1.0e3
"""cond(A) above which a pose is evaluated again in extended precision."""
EXTENDED_EPS = float(np.finfo(np.longdouble).eps)
EXTENDED = EXTENDED_EPS < 1e-18
"""True where ``numpy.longdouble`` carries more digits than double."""


def real_array(values: ArrayLike) -> NDArray:
    """``values`` as a float array: long double stays long double, anything else becomes float64.

    >>> real_array([1, 2]).dtype, real_array(np.ones(2, np.longdouble)).dtype == np.longdouble
    (dtype('float64'), True)
    """
    array = np.asarray(values)
    if array.dtype == np.longdouble:
        return array
    return np.asarray(values, dtype=float)
