"""matplotlib, imported only when a figure is drawn (the CLI starts fast without it), and
figures saved atomically."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fem.files import atomic_path


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig, path: str | Path, fmt: str = "png") -> Path:
    """Write ``fig`` to ``path`` completely or not at all, then close it."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt)
    pyplot().close(fig)
    return path


DRAWN_FRACTION = 0.08
"""The magnification rule of every figure: the largest displacement is drawn at about this
fraction of the drawing's size, the factor rounded to a power of ten (so two cases of similar
stiffness get the same factor and compare by eye)."""


def auto_scale(displacement: np.ndarray, size: float, fraction: float = DRAWN_FRACTION) -> float:
    """10^k, k an integer, drawing the largest |displacement| at ~``fraction`` of ``size``
    (between fraction / 3 and 3 fraction).

    >>> auto_scale(np.array([4.8e-7]), 1.0), auto_scale(np.array([7.4e-7]), 1.0)
    (100000.0, 100000.0)
    """
    finite = np.asarray(displacement, dtype=float)
    finite = finite[np.isfinite(finite)]
    peak = float(np.max(np.abs(finite))) if finite.size else 0.0
    if not peak > 0:
        return 1.0
    return 10.0 ** round(math.log10(fraction * size / peak))


def scale_text(scale: float) -> str:
    """'x 1e+05' as a power of ten where it is one, else the factor."""
    k = math.log10(scale)
    return f"x 10^{k:.0f}" if abs(k - round(k)) < 1e-9 else f"x {scale:.4g} (10^{k:.2f})"


def axis_shown(name: str, axis: np.ndarray) -> tuple[np.ndarray, str]:
    """A map's grid axis as the figures show it: (values, label) -- m, or deg for an angle (a
    spatial map's rx, ry, rz, rad inside)."""
    if name.startswith("r"):
        return np.degrees(axis), f"{name} (deg)"
    return np.asarray(axis), f"{name} (m)"
