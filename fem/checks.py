"""Argument checks of the public API: a bad value is a ModelError naming the argument and value."""
from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import ModelError


def _shown(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:60] + "..."


def real(value, what: str, positive: bool = False, nonnegative: bool = False) -> float:
    """``value`` as a finite float (not a bool, not text); > 0 with ``positive``.

    >>> real(2, "E"), real(np.float32(1.5), "y")
    (2.0, 1.5)
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ModelError(f"{what} must be a number, got {_shown(value)}")
    value = float(value)
    if not math.isfinite(value):
        raise ModelError(f"{what} must be finite, got {value!r}")
    if positive and not value > 0:
        raise ModelError(f"{what} must be > 0, got {value!r}")
    if nonnegative and not value >= 0:
        raise ModelError(f"{what} must be >= 0, got {value!r}")
    return value


def whole(value, what: str, minimum: int = 0) -> int:
    """``value`` as an int >= ``minimum`` (not a bool, not a float)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ModelError(f"{what} must be a whole number, got {_shown(value)}")
    if value < minimum:
        raise ModelError(f"{what} must be >= {minimum}, got {int(value)}")
    return int(value)


def vector2(value, what: str, nonzero: bool = True) -> np.ndarray:
    """A finite (y, z) vector, non-zero unless ``nonzero`` is False."""
    return vector(value, what, "(y, z)", nonzero)


def vector3(value, what: str, nonzero: bool = True) -> np.ndarray:
    """A finite (x, y, z) vector, non-zero unless ``nonzero`` is False."""
    return vector(value, what, "(x, y, z)", nonzero)


def vector(value, what: str, components: str, nonzero: bool = True) -> np.ndarray:
    """A finite vector of the ``components`` named (e.g. "(y, z)"), non-zero unless ``nonzero``
    is False, or a ModelError naming ``what`` and the value."""
    size = components.count(",") + 1
    try:
        d = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be a non-zero {components} vector, got {_shown(value)}") from None
    if d.shape != (size,) or not np.all(np.isfinite(d)) or (nonzero and not np.linalg.norm(d) > 0):
        raise ModelError(f"{what} must be a {'non-zero ' if nonzero else ''}{components} vector, got {_shown(value)}")
    return d


def node_index(value, n_nodes: int, what: str = "node") -> int:
    """A node index 0 <= value < n_nodes (an int, not a bool)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or not 0 <= value < n_nodes:
        raise ModelError(f"{what} {_shown(value)} does not exist (the model has {n_nodes} nodes, numbered from 0)")
    return int(value)


def frame_model(model, what: str = "model"):
    """``model`` if it is a :class:`fem.FrameModel` (known by its class's ``frame_model`` mark, so
    this module needs no import of :mod:`fem.model`, which imports the solvers that call it)."""
    if getattr(type(model), "frame_model", None) is not True:
        raise ModelError(f"{what} must be a fem.FrameModel, got {_shown(model)}")
    return model


def space_frame_model(model, what: str = "model"):
    """``model`` if it is a :class:`fem.SpaceFrameModel` (known by its class's
    ``space_frame_model`` mark; a plane model is refused here, a space one by :func:`frame_model`)."""
    if getattr(type(model), "space_frame_model", None) is not True:
        raise ModelError(f"{what} must be a fem.SpaceFrameModel, got {_shown(model)}")
    return model
