"""The memory allocator of a process that evaluates designs: the working arrays a design frees
are kept for the next design, not handed back to the operating system and faulted in again.

A design of 10^4 poses allocates and frees tens of MB of arrays (the batched FE's stiffness
entries, factors, displacements; the indices).  glibc serves arrays above its mmap threshold
(128 kB, rising to at most 32 MB as mapped blocks are freed) with fresh mappings and returns
freed memory at the top of its heap beyond its trim threshold: every design then pays the page
faults of its arrays again.  On this project's 2-core VM that was about half of a design's FE
time (docs/design-studies.md, "The allocator").  :func:`keep_freed_memory` sets, once per
process, an mmap threshold of :data:`MMAP_THRESHOLD_MB`, a trim threshold of
:data:`TRIM_THRESHOLD_MB` and a top pad of :data:`TOP_PAD_MB`: arrays below 32 MB come from
the heap and its freed memory is reused.  The process's peak memory does not grow (the heap
holds no more than the largest design needed); arrays above 32 MB are mapped as before.

Only on glibc (Linux); nowhere else, and never where the user set glibc's own ``MALLOC_*_``
variables or glibc.malloc tunables (``GLIBC_TUNABLES``) for the process (those win) -- except Dask's nanny's own default,
``MALLOC_TRIM_THRESHOLD_=65536`` (distributed.nanny.pre-spawn-environ), which every worker it
spawns gets unless told otherwise: that is overridden (a worker started with another value
keeps it).
"""
from __future__ import annotations

import os

MMAP_THRESHOLD_MB, TRIM_THRESHOLD_MB, TOP_PAD_MB = 32, 128, 16
"""The settings (MB) :func:`keep_freed_memory` gives glibc's allocator: 32 MB is the largest mmap
threshold every glibc takes (2.34 and older refuse more than HEAP_MAX_SIZE / 2, 32 MB on 64-bit
machines); measured here, 32 and 64 MB give a design the same time."""
_M_TRIM_THRESHOLD, _M_TOP_PAD, _M_MMAP_THRESHOLD = -1, -2, -3  # glibc's mallopt parameters (malloc.h)
USER_VARIABLES = ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_")
DASK_DEFAULTS = {"MALLOC_TRIM_THRESHOLD_": "65536"}
"""What Dask's nanny sets in its workers' environment by default (not a choice of the user's)."""
_state: dict[str, bool] = {}


def keep_freed_memory() -> bool:
    """Tune this process's allocator for repeated designs (module docstring), once; whether it
    is tuned (False: not glibc, or the user's ``MALLOC_*_`` variables are set)."""
    if "tuned" not in _state:
        _state["tuned"] = _tune()
    return _state["tuned"]


def _tune() -> bool:
    if any(name in os.environ and os.environ[name] != DASK_DEFAULTS.get(name) for name in USER_VARIABLES):
        return False
    if "glibc.malloc." in os.environ.get("GLIBC_TUNABLES", ""):
        return False
    import platform

    if platform.system() != "Linux" or platform.libc_ver()[0] != "glibc":
        return False
    import ctypes

    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    answers = [mallopt(parameter, mb << 20) for parameter, mb in ((_M_MMAP_THRESHOLD, MMAP_THRESHOLD_MB),
                                                                  (_M_TRIM_THRESHOLD, TRIM_THRESHOLD_MB),
                                                                  (_M_TOP_PAD, TOP_PAD_MB))]  # each one, whatever
    return all(answer == 1 for answer in answers)                                               # the others say
