"""matplotlib, imported only when a figure is drawn (the CLI starts fast without it), and
figures saved atomically."""
from __future__ import annotations

from pathlib import Path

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
