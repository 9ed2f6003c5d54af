"""The sample of designs: a full grid, or a Latin hypercube or scrambled Sobol' sequence
(scipy.stats.qmc), or a Saltelli design for Sobol' indices (:mod:`.sobol`: ``samples`` N gives
N (n_parameters + 2) designs), reproducible from the seed.

Each parameter is a range ``[min, max]`` (uniform, or uniform in log with ``log``) or a list of
values.  A unit-cube coordinate u in [0, 1) maps to ``min + u (max - min)`` (``min (max/min)^u``
in log); on a list it picks item ``floor(u n)``.  A grid takes ``points`` values per range
(end points included; geometric in log) and every list item, all combinations, the first
parameter varying slowest.
"""
from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

METHODS = ("grid", "latin", "sobol", "saltelli")


@dataclass(frozen=True)
class Parameter:
    """One design parameter.

    name : str                 its column in the results
    targets : tuple            ((key path parts, key path text, times, plus), ...): each key set
                               to ``times * value + plus``
    low, high : float or None  the range (None for a list)
    log : bool
    values : tuple or None     the list of values
    points : int or None       grid values over the range
    """

    name: str
    targets: tuple
    low: float | None = None
    high: float | None = None
    log: bool = False
    values: tuple[float, ...] | None = None
    points: int | None = None

    def from_unit(self, u: NDArray) -> NDArray[np.float64]:
        """Values (n,) at unit-cube coordinates ``u`` (n,) in [0, 1)."""
        u = np.asarray(u, dtype=float)
        if self.values is not None:
            index = np.minimum((u * len(self.values)).astype(int), len(self.values) - 1)
            return np.asarray(self.values, dtype=float)[index]
        if self.log:
            return self.low * (self.high / self.low) ** u
        return self.low + u * (self.high - self.low)

    def grid(self) -> NDArray[np.float64]:
        if self.values is not None:
            return np.asarray(self.values, dtype=float)
        if self.points == 1:
            return np.array([self.low])
        if self.log:
            return np.geomspace(self.low, self.high, self.points)
        values = np.linspace(self.low, self.high, self.points)
        values[-1] = self.high
        return values


def sample(parameters: list[Parameter], method: str, samples: int | None, seed: int) -> NDArray[np.float64]:
    """(n_designs, n_parameters) values, design order = row order.

    >>> p = [Parameter("a", (), 1.0, 2.0, points=3), Parameter("b", (), values=(5.0, 6.0))]
    >>> sample(p, "grid", None, 0).tolist()
    [[1.0, 5.0], [1.0, 6.0], [1.5, 5.0], [1.5, 6.0], [2.0, 5.0], [2.0, 6.0]]
    """
    if method == "grid":
        axes = [p.grid() for p in parameters]
        return np.array(list(itertools.product(*axes)), dtype=float).reshape(-1, len(parameters))
    from scipy.stats import qmc

    d = len(parameters)
    if method == "latin":
        u = _engine(qmc.LatinHypercube, d, seed).random(samples)
    elif method == "saltelli":
        from compare.studies.design.sobol import saltelli_matrices

        u = saltelli_matrices(_sobol(qmc, 2 * d, seed, samples), d)
    else:
        u = _sobol(qmc, d, seed, samples)
    return np.column_stack([p.from_unit(u[:, k]) for k, p in enumerate(parameters)])


def _sobol(qmc, d: int, seed: int, samples: int) -> NDArray[np.float64]:
    """(samples, d) points of a scrambled Sobol' sequence seeded by ``seed``."""
    engine = _engine(qmc.Sobol, d, seed, scramble=True)
    with warnings.catch_warnings():  # not a power of 2: the balance is lost, the sample is still valid
        warnings.simplefilter("ignore", UserWarning)
        return engine.random(samples)


def _engine(cls, d: int, seed: int, **options):
    """A qmc engine seeded by ``seed`` (scipy >= 1.15 names it ``rng``, older ones ``seed``)."""
    try:
        return cls(d=d, rng=np.random.default_rng(seed), **options)
    except TypeError:
        return cls(d=d, seed=np.random.default_rng(seed), **options)
