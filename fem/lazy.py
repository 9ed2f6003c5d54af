"""scipy imported on first use, not with :mod:`fem`.

Importing scipy.sparse costs a quarter of a second, longer than a small case takes to solve;
the batched solver and the small dense systems need none of it.  ``sp`` and ``spla`` stand for
``scipy.sparse`` and ``scipy.sparse.linalg`` and import them at their first attribute access.
"""
from __future__ import annotations

import importlib


class LazyModule:
    """A module imported at the first attribute access."""

    def __init__(self, name: str):
        self._name = name
        self._module = None

    def __getattr__(self, attribute: str):
        if attribute.startswith("__"):
            raise AttributeError(attribute)
        if self._module is None:
            self._module = importlib.import_module(self._name)
        return getattr(self._module, attribute)


sp = LazyModule("scipy.sparse")
spla = LazyModule("scipy.sparse.linalg")
