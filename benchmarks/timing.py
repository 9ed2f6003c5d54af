"""Timing a job the way every benchmark row does: the best of ``repeat`` runs (the least disturbed
by the other work of a shared machine)."""
from __future__ import annotations

import time

import numpy as np


def best_time(job, repeat: int) -> tuple[float, object]:
    """(the shortest wall time of ``repeat`` calls of ``job``, s; the last call's result)."""
    best, out = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = job()
        best = min(best, time.perf_counter() - start)
    return best, out
