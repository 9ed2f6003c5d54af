"""The refinement of a regular region (:mod:`compare.studies.regular_workspace`) with the validity
predicate: what a predicate answers (:class:`Verdict`), the refused sets known in closed form
(:class:`Hole`), the sampled shapes, and the :class:`Refiner` (bisection of the size, pattern
search of the centre, the fine check of the outer band, the limit met just beyond).

A shape is accepted only when

- it stays inside the map and touches no :class:`Hole` (exact geometry, no sampling);
- every sample of it is valid; and
- every sample lies on the same side of the singular curves (:attr:`Verdict.side`, e.g. the sign
  of det(A)) as the shape's centre: a singular curve is a refused set of zero width that passes
  between any samples, but it cannot pass between two samples without putting them on different
  sides.  The boundary of the refusal set is so bisected like the specification's.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import NDArray

MAP_EDGE = "map edge"
SIDE_CHANGE = "parallel singularity"
AMBIGUOUS = "more than one limit"  # Refiner.limit_at(unanimous=True): a finer sampling decides
"""The limits a shape leaving the map, and a shape whose samples lie on both sides of a singular
curve, are bounded by (:attr:`compare.studies.regular_workspace.Region.bounded_by`)."""


@dataclass(frozen=True)
class Verdict:
    """Validity of points (m, 2) with the reason and the side of each.

    Attributes
    ----------
    reason : (m,) int ndarray   0 where the point is valid, else k: the limit ``names[k - 1]``
                                of the predicate's names (:class:`Refiner`)
    side : (m,) int ndarray     the side of the singular curves the point lies on (the sign of
                                det(A)); two sides in one shape: a singular curve between them
    """

    reason: NDArray[np.int64]
    side: NDArray[np.int64]


Predicate = Callable[[NDArray[np.float64]], "NDArray[np.bool_] | Verdict"]
"""Validity of points (m, 2) (y, z in m): (m,) bool, or a :class:`Verdict`."""


def verdict_of(result) -> Verdict:
    """A predicate's answer as a :class:`Verdict` (a bool array: reason 1 where False, one side)."""
    if isinstance(result, Verdict):
        return Verdict(np.asarray(result.reason, dtype=np.int64), np.asarray(result.side, dtype=np.int64))
    ok = np.asarray(result, dtype=bool)
    return Verdict(np.where(ok, 0, 1), np.zeros(len(ok), dtype=np.int64))


@dataclass(frozen=True)
class Hole:
    """A closed disc of the map's plane (centre and radius, m) the region must not touch: a
    refused set too small for sampling to find, known in closed form (the base of an RPR leg,
    where its length is zero; the inner hole of an RRR leg, |l1 - l2| about its base)."""

    centre: tuple[float, float]
    radius: float
    reason: str


def _disc(centre: NDArray, r_in: float, r_out: float, spacing: float) -> NDArray:
    """Points of the band r_in < rho <= r_out about ``centre`` (the centre itself where r_in is
    0), rings ``spacing`` apart, points ``spacing`` apart along each ring, the outer ring exact."""
    rings = [] if r_in > 0 else [np.zeros((1, 2))]
    if r_out > r_in:
        count = max(int(np.ceil((r_out - r_in) / spacing)), 1)
        for rho in r_in + (r_out - r_in) * np.arange(1, count + 1) / count:
            k = _ring_points(rho, spacing)
            t = 2 * np.pi * np.arange(k) / k
            rings.append(rho * np.column_stack([np.cos(t), np.sin(t)]))
    return centre + np.concatenate(rings)


def _ring_points(rho: float, spacing: float) -> int:
    return max(int(np.ceil(2 * np.pi * rho / spacing)), 8)


def ring_sagitta(rho: float, spacing: float) -> float:
    """How deep (m) a half-plane can cut into a disc of radius ``rho`` between two neighbouring
    points of its outer ring sampled at ``spacing``: rho (1 - cos(pi / k)), k points on the ring."""
    return float(rho * (1.0 - np.cos(np.pi / _ring_points(rho, spacing)))) if rho > 0 else 0.0


def _square(centre: NDArray, a_in: float, a_out: float, spacing: float) -> NDArray:
    """Points of the square band a_in < max(|dy|, |dz|) <= a_out, perimeters ``spacing`` apart."""
    rings = [] if a_in > 0 else [np.zeros((1, 2))]
    if a_out > a_in:
        count = max(int(np.ceil((a_out - a_in) / spacing)), 1)
        for a in a_in + (a_out - a_in) * np.arange(1, count + 1) / count:
            k = max(int(np.ceil(2 * a / spacing)), 1)
            s = np.linspace(-a, a, k + 1)
            side = [np.column_stack([s, np.full_like(s, -a)]), np.column_stack([s, np.full_like(s, a)]),
                    np.column_stack([np.full_like(s, -a), s]), np.column_stack([np.full_like(s, a), s])]
            rings.append(np.concatenate(side))
    return centre + np.concatenate(rings)


def band_groups(ways: int) -> list[list[int]]:
    """The bands 0 .. ``ways`` - 1 of a search step in groups of 1, 1, 2, 4, ... (inner first).

    >>> band_groups(8)
    [[0], [1], [2, 3], [4, 5, 6, 7]]
    """
    groups, start, size = [], 0, 1
    while start < ways:
        groups.append(list(range(start, min(start + size, ways))))
        start += size
        size = size if len(groups) == 1 else 2 * size
    return groups


class Refiner:
    """Bisection of the size at a centre, and the pattern search of the centre.

    ``names``: the predicate's limits, reason k of a :class:`Verdict` being ``names[k - 1]``
    (only :meth:`limit_at` uses them); ``holes``: :class:`Hole` s; ``side``: the side the
    shapes must lie on (set by :meth:`anchor` from the first centre).
    """

    def __init__(self, shape: str, predicate: Predicate, bounds: tuple[NDArray, NDArray], spacing: float,
                 tolerance: float, holes: tuple[Hole, ...] = (), names: tuple[str, ...] = ("invalid",),
                 side: int | None = None):
        self.shape, self.predicate, self.spacing, self.tolerance = shape, predicate, spacing, tolerance
        self.resolution = tolerance / 4  # the bisection's: sizes compared in the centre search are this exact
        self.lo_bound, self.hi_bound = bounds
        self.holes, self.names, self.side = tuple(holes), tuple(names), side
        self.evaluations = 0

    def like(self, spacing: float) -> "Refiner":
        """The same refiner (predicate, holes, side) sampling at ``spacing``."""
        return Refiner(self.shape, self.predicate, (self.lo_bound, self.hi_bound), spacing, self.tolerance,
                       self.holes, self.names, self.side)

    def _half(self, size: float) -> float:
        return size if self.shape == "circle" else 0.5 * size

    def geometry(self, centre: NDArray, size: float) -> str | None:
        """:data:`MAP_EDGE` where the shape of ``size`` about ``centre`` leaves the map, a hole's
        reason where it touches the hole, None where neither (exact)."""
        half = self._half(size)
        if np.any(centre - half < self.lo_bound - 1e-12) or np.any(centre + half > self.hi_bound + 1e-12):
            return MAP_EDGE
        for hole in self.holes:
            offset = np.abs(np.asarray(hole.centre) - centre)
            gap = np.hypot(*offset) - half if self.shape == "circle" else np.hypot(*np.maximum(offset - half, 0.0))
            if gap <= hole.radius:
                return hole.reason
        return None

    def band(self, centre: NDArray, a: float, b: float, spacing: float | None = None) -> NDArray:
        make = _disc if self.shape == "circle" else _square
        return make(centre, self._half(a), self._half(b), self.spacing if spacing is None else spacing)

    def evaluate(self, points: NDArray) -> Verdict:
        verdict = verdict_of(self.predicate(points))
        self.evaluations += len(verdict.reason)
        return verdict

    def anchor(self, centre: NDArray) -> bool:
        """Whether ``centre`` is valid; the side every shape must then lie on is its side."""
        verdict = self.evaluate(centre[None, :])
        self.side = int(verdict.side[0])
        return bool(verdict.reason[0] == 0) and self.geometry(centre, 0.0) is None

    def fits(self, centre: NDArray, a: float, b: float) -> bool:
        return self.fits_many([(centre, a, b)])[0]

    def fits_many(self, bands: list[tuple[NDArray, float, float]]) -> list[bool]:
        """Per band (centre, a, b): the shape of size b about centre leaves neither the map nor
        touches a hole, and every sample of its band a < size <= b is valid and on the side of
        :attr:`side` -- all bands in one call of the predicate."""
        clear = [self.geometry(c, b) is None for c, _, b in bands]
        groups = [self.band(c, a, b) for (c, a, b), ok in zip(bands, clear) if ok]
        if not groups:
            return clear
        verdict = self.evaluate(np.concatenate(groups))
        good = (verdict.reason == 0) & (verdict.side == self.side)
        out, start, groups = [], 0, iter(groups)
        for ok in clear:
            if not ok:
                out.append(False)
                continue
            g = next(groups)
            out.append(bool(np.all(good[start:start + len(g)])))
            start += len(g)
        return out

    def fits_coarse_first(self, bands: list[tuple[NDArray, float, float]], factor: int = 4) -> list[bool]:
        """:meth:`fits_many`, the bands sampled ``factor`` times more coarsely first: a band
        with an invalid coarse sample does not fit (most trials of a search); only the others are
        sampled at the spacing (two predicate calls at most)."""
        coarse = self.like(factor * self.spacing)
        first = coarse.fits_many(bands)
        self.evaluations += coarse.evaluations
        again = [k for k, ok in enumerate(first) if ok]
        out = [False] * len(bands)
        for k, ok in zip(again, self.fits_many([bands[k] for k in again]) if again else []):
            out[k] = ok
        return out

    def narrow(self, centre: NDArray, lo: float, hi: float, ways: int = 8) -> float:
        """The largest verified size in [lo, hi] (lo verified, hi not): ``ways``-ary search, each
        step dividing the interval by ``ways``.  A step needs the bands up to the first invalid
        one only: they are judged inner ones first, in predicate calls of 1, 1, 2, 4, ... bands
        (:func:`band_groups`), and the step stops at the call that finds it -- the same sizes as
        judging all ``ways`` bands at once, at about half the samples."""
        while hi - lo > self.resolution:
            sizes = lo + (hi - lo) * np.arange(ways + 1) / ways
            bands = [(centre, a, b) for a, b in zip(sizes[:-1], sizes[1:])]
            first_bad = ways
            for group in band_groups(ways):
                good = self.fits_many([bands[k] for k in group])
                if False in good:
                    first_bad = group[good.index(False)]
                    break
            lo, hi = sizes[first_bad], sizes[min(first_bad + 1, ways)] if first_bad < ways else hi
            if first_bad == ways:  # every band valid: hi itself was (should not be, by the caller)
                return hi
        return lo

    def size_at(self, centre: NDArray, hi: float, lo: float = 0.0) -> float:
        """The largest verified size at ``centre``, to ``tolerance``: bisection between ``lo``
        (the caller has verified the shape of that size) and ``hi`` (doubled first while the
        shape of that size is valid); 0 where the centre itself is invalid (a new centre, lo 0,
        anchors the side)."""
        if lo == 0.0 and not self.anchor(centre):
            return 0.0
        hi = max(hi, lo + self.tolerance)
        while self.fits(centre, lo, hi):  # hi fits: the size is larger still
            lo, hi = hi, 2.0 * hi
        return self.narrow(centre, lo, hi)

    def size_near(self, centre: NDArray, size: float, inner: float = 0.0) -> float:
        """This predicate's size at ``centre`` where another model found ``size``: ``size``
        itself where the shape holds from ``inner`` (the caller has verified it below) up to
        ``size`` and not one tolerance beyond, else :meth:`size_at` bisected afresh."""
        if self.anchor(centre) and self.fits(centre, inner, size) and \
                not self.fits(centre, size, size + self.tolerance):
            return float(size)
        return float(self.size_at(centre, size))

    def finalize(self, centre: NDArray, size: float, factor: int = 8) -> float:
        """Check the outer ring of the found shape at ``factor`` times the sampling density -- an
        invalid corner poking in between the sampled points from beyond crosses it -- and where
        it fails bisect the size down in the band one sampling step deep, at that density."""
        fine = self.like(self.spacing / factor)
        depth = self.spacing if self.shape == "circle" else 2.0 * self.spacing
        lo = max(size - depth, 0.0)
        if size <= 0 or fine.fits(centre, size * (1.0 - 1e-12), size):  # its outer ring
            self.evaluations += fine.evaluations
            return size
        # the violation lies in the outer band; inside it the coarse sampling verified
        lo = fine.narrow(centre, lo, size)
        self.evaluations += fine.evaluations
        return lo

    def search(self, centre: NDArray, size: float, step: float) -> tuple[NDArray, float]:
        """Move the centre while the size grows (steps halved from ``step`` to ``tolerance``)."""
        while step >= 0.5 * self.tolerance:
            moved = False
            diagonal = step / np.sqrt(2.0)
            trials = [centre + np.array(d) for d in ((step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step),
                                                    (diagonal, diagonal), (diagonal, -diagonal),
                                                    (-diagonal, diagonal), (-diagonal, -diagonal))]
            # the shape of size - shift about a trial centre lies inside the verified one about the
            # current centre: only the band beyond it needs checking.  All trials in one call, to
            # the size one resolution larger: a trial gains only where that fits
            # (a square moved by at most ``step`` along each axis: its side less 2 step inside)
            inner = max(size - (step if self.shape == "circle" else 2.0 * step), 0.0)
            larger = size + self.resolution
            fits = self.fits_coarse_first([(t, inner if size > 0 else 0.0, larger) for t in trials])
            for trial, fit in zip(trials, fits):
                if fit:  # the first that gains: the size there, from the one verified
                    centre, size, moved = trial, self.size_at(trial, size + 2 * step, lo=larger), True
                    break
            if not moved:
                step *= 0.5
        return centre, size

    def limit_at(self, centre: NDArray, size: float, spacing: float, rounds: int = 4, rings: int = 8,
                 unanimous: bool = False) -> str | None:
        """The limit the shape of ``size`` meets first as it grows: the exact geometry (map edge,
        hole) or, on the ``rings`` sizes before it in size < s <= size + depth (depth 4
        tolerances, four times deeper each round; each ring sampled at ``spacing``), the most
        frequent reason of the innermost ring holding an invalid sample.  None where nothing is
        met within the deepest band; with ``unanimous``, :data:`AMBIGUOUS` where that ring holds
        more than one reason (two limits meet within a ring: a finer sampling tells which is met
        first)."""
        depth = 4.0 * self.tolerance
        for _ in range(rounds):
            sizes = size + depth * np.arange(1, rings + 1) / rings
            geometric = next((s for s in sizes if self.geometry(centre, s) is not None), None)
            before = sizes if geometric is None else sizes[sizes < geometric]
            found = self._first_sample_limit(centre, size, before, spacing, unanimous) if len(before) else None
            if found is not None:
                return found
            if geometric is not None:
                return self.geometry(centre, geometric)
            depth *= 4.0
        return None

    def _first_sample_limit(self, centre: NDArray, size: float, sizes: NDArray, spacing: float,
                            unanimous: bool = False) -> str | None:
        """The most frequent reason on the first band (size, sizes[0]], (sizes[0], sizes[1]], ...
        (one ring each) with an invalid sample; None where none has one.  The rings are judged
        inner ones first, in predicate calls of 1, 1, 2, 4, ... rings (:func:`band_groups`),
        up to the call that finds one."""
        inners = np.r_[size, sizes[:-1]]
        for group in band_groups(len(sizes)):
            points = [self.band(centre, inners[k], sizes[k], spacing) for k in group]
            verdict = self.evaluate(np.concatenate(points))
            start = 0
            for ring in points:
                reason = verdict.reason[start:start + len(ring)]
                other_side = (reason == 0) & (verdict.side[start:start + len(ring)] != self.side)
                start += len(ring)
                if reason.any() or other_side.any():
                    names = [self.names[k - 1] for k in reason[reason > 0]] + [SIDE_CHANGE] * int(other_side.sum())
                    values, counts = np.unique(names, return_counts=True)
                    return AMBIGUOUS if unanimous and len(values) > 1 else str(values[np.argmax(counts)])
        return None
