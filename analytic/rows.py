"""Rows of arrays by poses: a slice, a boolean mask or an index array over the first axis.

numpy's fancy indexing of the first axis of an (n, k) or (n, k, k) array by an index array
costs ~100 us for 10^4 rows here (numpy 2.4), ``np.take`` along axis 0 7-30 us for the same
copy (measured on this project's 2-core AMD EPYC VM, 2026-12-17); the subsets of a
configuration, a force analysis or an FE analysis are taken that way.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def take_rows(values: NDArray, index) -> NDArray:
    """``values[index]`` along the first axis: a view for a slice, else a copy by ``np.take``
    (a boolean mask of the first axis' length first turned into its indices).

    >>> a = np.arange(12.0).reshape(4, 3)
    >>> take_rows(a, np.array([True, False, False, True])).tolist()
    [[0.0, 1.0, 2.0], [9.0, 10.0, 11.0]]
    >>> take_rows(a, [2]).tolist(), take_rows(a, slice(1, 2)).tolist()
    ([[6.0, 7.0, 8.0]], [[3.0, 4.0, 5.0]])
    """
    if isinstance(index, slice):
        return values[index]
    index = np.asarray(index)
    if index.dtype == bool:
        if index.shape != values.shape[:1]:
            return values[index]  # numpy's own error for a mask of another length
        index = np.flatnonzero(index)
    return np.take(values, index, axis=0)
