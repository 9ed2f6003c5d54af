"""The largest regular workspace of a map: the largest circle and the largest axis-aligned
square inside which every point is valid (no pose the tool refuses -- out of reach, at a serial
or a parallel singularity, cond(A) beyond its limit --, within the margins and the specification).

Found in two steps:

1. On the map's grid (points outside the grid count as invalid): for every valid grid point,
   the distance to the nearest invalid grid point -- Euclidean for the circle (an exact
   distance transform), the largest half-side whose closed square holds no invalid point for
   the square (prefix sums of the invalid points, bisection per point).  The best few grid
   points are the candidate centres.
2. Refined with the validity predicate itself, evaluated at new points.  At a candidate centre
   the grid has judged every grid point already: the shape of its grid size less one (coarser)
   grid step holds only grid points certified valid and on one side, and counts as verified at
   the grid step; the size is bisected between it and the grid size plus one step (no larger
   shape holds no uncertified grid point -- an invalid one, or one at a side change or near a
   hole, whose invalid neighbour lies within the step), the band between the verified size and
   the tried one sampled at ``sampling`` (half the grid step, or 1/200 of the map's extent on
   grids finer than 100 steps).  A candidate whose upper bound cannot beat the best size found
   is skipped.  Then the centre is moved by a pattern search in eight directions (steps from
   half a grid step down to ``tolerance``) while the size grows: a step judges its eight trial
   shapes one resolution beyond the current size, four times more coarsely sampled first (a
   trial with an invalid coarse sample cannot gain); the sizes by an 8-ary search.

Last, the outer ring of the shape is checked at 8 times the sampling density -- an invalid
corner poking in between the sampled points from beyond crosses it -- and where it holds an
invalid point the size is bisected down in the band one sampling step deep at that density.
The result is certified at the grid step inside the grid-certified size of the candidate it
started from, at the sampling spacing in the band beyond it, and at an eighth of it on its outer
ring (every sampled point valid, on one side); its size is within ``tolerance`` of the largest
the predicate allows at that centre, except where the invalid set pokes in by less than the fine
spacing, or, inside the grid-certified size, by less than a grid step between grid points.  The
shape stays within the map's extent.

What sampling cannot see is certified otherwise (:mod:`compare.studies.region_refiner`): a singular curve
(zero width) by the side of every sample (:attr:`Verdict.side`, the sign of det(A)) -- a shape
with samples on two sides is invalid, and on the grid both ends of an edge whose side changes are
invalid (:func:`certified_grid`); isolated refused points and small discs (:class:`Hole`) by exact
geometry, as the map's edge; and a circle is shrunk by twice the sagitta of its outer ring's
fine sampling, the deepest a straight boundary can cut in between two of its samples.  Each
region names the limit met just beyond it (:attr:`Region.bounded_by`): the most frequent on
the innermost ring beyond it that meets one, at the sampling spacing, or at an eighth of it
where that ring meets none or more than one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from compare.studies.region_refiner import AMBIGUOUS, Hole, Predicate, Refiner, Verdict, ring_sagitta, verdict_of

__all__ = ["Hole", "Predicate", "Region", "Verdict", "grid_of", "largest_regions"]

@dataclass(frozen=True)
class Region:
    """One regular region: ``shape`` "circle" or "square", its centre (m) and ``size`` (the
    radius of a circle, the side of a square, m); ``size`` 0 where no point is valid.
    ``bounded_by``: the limit met just beyond the region (a name of the predicate's, a hole's
    reason, :data:`MAP_EDGE` or :data:`SIDE_CHANGE`); None where not found or not asked."""

    shape: str
    centre: tuple[float, float]
    size: float
    bounded_by: str | None = None


def grid_of(points: NDArray, valid: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """(y axis (ny,), z axis (nz,), valid (ny, nz)) of points that form a full grid, in any
    order.  Raises ValueError when they do not."""
    points = np.asarray(points, dtype=float)
    y, iy = np.unique(points[:, 0], return_inverse=True)
    z, iz = np.unique(points[:, 1], return_inverse=True)
    if len(y) * len(z) != len(points):
        raise ValueError(f"the points do not form a grid: {len(points)} points on {len(y)} x {len(z)} axes")
    grid = np.zeros((len(y), len(z)), dtype=bool)
    seen = np.zeros_like(grid)
    grid[iy, iz] = np.asarray(valid, dtype=bool)
    seen[iy, iz] = True
    if not seen.all():
        raise ValueError("the points do not form a grid: some (y, z) appear twice")
    return y, z, grid


def _steps(axis: NDArray) -> float:
    return float(np.min(np.diff(axis))) if len(axis) > 1 else 1.0


def circle_radii(y: NDArray, z: NDArray, valid: NDArray) -> NDArray[np.float64]:
    """(ny, nz): per valid grid point the distance (m) to the nearest invalid grid point or to
    the first row beyond the grid (0 at invalid points)."""
    from scipy.ndimage import distance_transform_edt

    hy, hz = _steps(y), _steps(z)
    padded = np.pad(valid, 1, constant_values=False)
    if not padded.any():
        return np.zeros(valid.shape)
    distance = distance_transform_edt(padded, sampling=(hy, hz))
    return distance[1:-1, 1:-1]


def square_half_sides(y: NDArray, z: NDArray, valid: NDArray) -> NDArray[np.float64]:
    """(ny, nz): per valid grid point the smallest half-side a (m) whose closed square
    |dy| <= a, |dz| <= a about it holds an invalid grid point or leaves the grid (0 at invalid
    points): the largest valid square's half-side is just below it."""
    hy, hz = _steps(y), _steps(z)
    ny, nz = valid.shape
    bad = np.pad(~valid, 1, constant_values=True).astype(np.int64)
    S = np.zeros((ny + 3, nz + 3), dtype=np.int64)
    S[1:, 1:] = bad.cumsum(0).cumsum(1)
    # candidate half-sides: the distances at which a new row or column enters the square
    sizes = np.unique(np.concatenate([hy * np.arange(1, ny + 1), hz * np.arange(1, nz + 1)]))
    i, j = np.nonzero(valid)
    lo, hi = np.zeros(len(i), dtype=int), np.full(len(i), len(sizes) - 1)
    while np.any(lo < hi):  # the first size at which the square holds an invalid point
        mid = (lo + hi) // 2
        a = sizes[mid]
        ki = np.floor(a / hy + 1e-9).astype(int)
        kj = np.floor(a / hz + 1e-9).astype(int)
        r0, r1 = np.clip(i - ki + 1, 0, ny + 1), np.clip(i + ki + 1, 0, ny + 1)  # in padded indices
        c0, c1 = np.clip(j - kj + 1, 0, nz + 1), np.clip(j + kj + 1, 0, nz + 1)
        count = S[r1 + 1, c1 + 1] - S[r0, c1 + 1] - S[r1 + 1, c0] + S[r0, c0]
        hit = count > 0
        hi = np.where(hit, mid, hi)
        lo = np.where(hit, lo, mid + 1)
    out = np.zeros(valid.shape)
    out[i, j] = sizes[lo]
    return out


def without_side_changes(valid: NDArray, side: NDArray | None) -> NDArray[np.bool_]:
    """``valid`` (a grid of any dimension) less both ends of every grid edge (neighbours along
    an axis, both valid) whose ``side`` differs: a singular curve or surface crosses it."""
    ok = np.array(valid, dtype=bool)
    if side is None:
        return ok
    side = np.asarray(side)
    for axis in range(ok.ndim):
        a, b = [slice(None)] * ok.ndim, [slice(None)] * ok.ndim
        a[axis], b[axis] = slice(None, -1), slice(1, None)
        a, b = tuple(a), tuple(b)
        crossed = valid[a] & valid[b] & (side[a] != side[b])
        ok[a] &= ~crossed
        ok[b] &= ~crossed
    return ok


def certified_grid(y: NDArray, z: NDArray, valid: NDArray, side: NDArray | None = None,
                   holes: tuple[Hole, ...] = ()) -> NDArray[np.bool_]:
    """(ny, nz) the grid points the grid stage may count as valid: ``valid`` less the two ends of
    every grid edge (4-neighbours, both valid) whose ``side`` differs -- a singular curve crosses
    it -- and less the points within a grid step of a hole."""
    ok = without_side_changes(valid, side)
    if holes:
        Y, Z = np.meshgrid(y, z, indexing="ij")
        reach = max(_steps(y), _steps(z))
        for hole in holes:
            ok &= np.hypot(Y - hole.centre[0], Z - hole.centre[1]) > hole.radius + reach
    return ok


def largest_regions(y: NDArray, z: NDArray, valid: NDArray, predicate: Predicate | None = None,
                    candidates: int = 2, tolerance: float | None = None, side: NDArray | None = None,
                    holes: tuple[Hole, ...] = (), names: tuple[str, ...] = ("invalid",)) -> dict:
    """The largest circle and square of a map (see the module docstring).

    Parameters
    ----------
    y, z : (ny,), (nz,) ndarray      grid axes, m (ascending)
    valid : (ny, nz) bool ndarray    validity on the grid
    predicate : callable, optional   validity at any points (m, 2): bool (m,) or a
                                     :class:`Verdict`; without it only the grid step
    candidates : int                 grid centres refined per shape (the best by grid size)
    tolerance : float, optional      size and centre tolerance, m (default: the grid step / 64)
    side : (ny, nz) int ndarray, optional
                                     the side of the singular curves on the grid (the
                                     predicate's :attr:`Verdict.side`)
    holes : tuple of Hole            refused discs the regions must not touch (exact)
    names : tuple of str             the predicate's limits, reason k being ``names[k - 1]``

    Returns
    -------
    dict
        ``{"circle": Region, "square": Region, "grid": {...}, "resolution": {...}}``; the grid
        estimates (``grid``) are the sizes the grid alone certifies.
    """
    y, z, valid = np.asarray(y, dtype=float), np.asarray(z, dtype=float), np.asarray(valid, dtype=bool)
    valid = certified_grid(y, z, valid, side, holes)
    hy, hz = _steps(y), _steps(z)
    h = min(hy, hz)
    tolerance = h / 64 if tolerance is None else float(tolerance)
    extent = max(float(np.ptp(y)), float(np.ptp(z)), h)
    spacing = max(h / 2, extent / 200)  # half a step; on fine grids (over 100 steps) extent / 200
    bounds = (np.array([y[0], z[0]]), np.array([y[-1], z[-1]]))
    out: dict = {"resolution": {"grid_step": [hy, hz], "sampling": spacing if predicate else None,
                                "size_tolerance": tolerance if predicate else max(hy, hz),
                                "centre_step": tolerance if predicate else max(hy, hz)},
                 "grid": {}}
    for shape, sizes in (("circle", circle_radii(y, z, valid)), ("square", 2.0 * square_half_sides(y, z, valid))):
        if not valid.any():
            out[shape] = Region(shape, (float("nan"), float("nan")), 0.0)
            out["grid"][shape] = 0.0
            continue
        order = np.argsort(-sizes, axis=None, kind="stable")[:max(candidates, 1)]
        picks = [np.unravel_index(k, sizes.shape) for k in order if sizes.flat[k] > 0]
        # the grid certifies the largest shape holding no invalid grid point: a bit less than the
        # distance to the nearest one; on the grid alone, report that distance less one step
        grid_best = picks[0]
        coarse = max(hy, hz)  # the coarser step decides what the grid alone can certify
        out["grid"][shape] = float(max(sizes[grid_best] - (coarse if shape == "circle" else 2 * coarse), 0.0))
        if predicate is None:
            i, j = grid_best
            out[shape] = Region(shape, (float(y[i]), float(z[j])), out["grid"][shape])
            continue
        refiner = Refiner(shape, predicate, bounds, spacing, tolerance, holes, names)
        step = coarse if shape == "circle" else 2.0 * coarse  # the grid's certainty, in sizes
        starts = [(np.array([y[i], z[j]]), float(sizes[i, j]), None if side is None else int(side[i, j]))
                  for i, j in picks]
        out[shape] = _refine(refiner, starts, step, h)
        out["resolution"].setdefault("evaluations", 0)
        out["resolution"]["evaluations"] += refiner.evaluations
    return out


def _refine(refiner: Refiner, starts: list[tuple[NDArray, float, int | None]], step: float, h: float) -> Region:
    """The best region from candidate centres (centre, grid size, side there -- None where the
    grid has no sides): the size at each, bisected with the predicate between the grid's
    certified size (``step`` less than its grid size) and its upper bound (``step`` more), a
    candidate whose upper bound cannot beat the best found skipped; the pattern search from the
    best; the fine check of its outer ring, a guard against a half-plane cutting a circle
    between two samples of its outer ring, the limit just beyond."""
    best = None
    for centre, grid_size, side in starts:
        if best is not None and grid_size + step <= best[1]:
            continue  # nearest uncertified grid point + one step: no larger shape about it
        size = _size_from_grid(refiner, centre, grid_size, side, step)
        if best is None or size > best[1]:
            best = (centre, size, refiner.side)
    centre, size, refiner.side = best
    centre, size = refiner.search(centre, size, 0.5 * h)
    final = refiner.finalize(centre, size)
    fine = refiner.like(refiner.spacing / 8)
    if final < size:  # a corner the coarse sampling missed: move the centre again, finely sampled,
        # by steps of the order of the size lost (the coarse search placed it to its sampling)
        centre, final = fine.search(centre, final, min(refiner.spacing, max(4.0 * (size - final), refiner.tolerance)))
    if refiner.shape == "circle":
        final = max(final - 2.0 * ring_sagitta(final, fine.spacing), 0.0)
    bounded_by = None
    if final > 0:  # named from rings at the sampling spacing first; finer where they find nothing, or
        # more than one limit on the ring that meets one (which is met first lies between its samples)
        bounded_by = refiner.limit_at(centre, final, refiner.spacing, unanimous=True)
        if bounded_by in (None, AMBIGUOUS):
            bounded_by = fine.limit_at(centre, final, fine.spacing)
    refiner.evaluations += fine.evaluations
    return Region(refiner.shape, (float(centre[0]), float(centre[1])), float(final), bounded_by)


def _size_from_grid(refiner: Refiner, centre: NDArray, grid_size: float, side: int | None, step: float) -> float:
    """The size at a grid centre: every grid point of the shape of ``grid_size`` - ``step`` is
    certified valid, on one side (:func:`certified_grid`): that shape counts as verified at the
    grid step, and only the band beyond it, up to ``grid_size`` + ``step``, is bisected with the
    predicate (:meth:`Refiner.size_at`).  Without the grid's sides the centre anchors the side
    (one point: the grid then certifies validity only, so a predicate with sides needs them);
    where the grid certifies nothing, the whole shape is sampled."""
    inner = grid_size - step
    if inner <= 0:
        return refiner.size_at(centre, grid_size + step)
    if side is None:
        if not refiner.anchor(centre):
            return 0.0
    else:
        refiner.side = side
    return refiner.size_at(centre, grid_size + step, lo=inner)


def sizes_confirmed(predicate: Predicate, regions: list[tuple[Region, float]], bounds: tuple[NDArray, NDArray],
                    spacing: float, tolerance: float, holes: tuple[Hole, ...] = (),
                    names: tuple[str, ...] = ("invalid",)) -> list[float | None]:
    """Another model's sizes of ``regions`` at their centres where it confirms them, all in one
    predicate call (:meth:`Refiner.size_near` for many): per (region, inner size), the region's
    own size where the other model holds the centre and the band inner < size <= the region's
    (sampled at ``spacing``, on the centre's side) and not the band one ``tolerance`` beyond
    (an invalid sample, another side or an exact limit there), else None (bisect afresh)."""
    refiners, groups, parts = [], [], []
    for region, inner in regions:
        refiner = Refiner(region.shape, predicate, bounds, spacing, tolerance, holes, names)
        centre, size = np.asarray(region.centre, dtype=float), float(region.size)
        held = refiner.band(centre, inner, size) if size > inner else np.zeros((0, 2))
        beyond = refiner.band(centre, size, size + tolerance)
        refiners.append(refiner)
        parts.append((len(held), len(beyond)))
        groups += [centre[None, :], held, beyond]
    verdict = verdict_of(predicate(np.concatenate(groups)))
    out, start = [], 0
    for (region, _), refiner, (n_held, n_beyond) in zip(regions, refiners, parts):
        reason = verdict.reason[start:start + 1 + n_held + n_beyond]
        side = verdict.side[start:start + 1 + n_held + n_beyond]
        start += 1 + n_held + n_beyond
        good = (reason == 0) & (side == side[0])
        centre, size = np.asarray(region.centre, dtype=float), float(region.size)
        held = bool(np.all(good[:1 + n_held])) and refiner.geometry(centre, size) is None
        refused = refiner.geometry(centre, size + tolerance) is not None or not np.all(good[1 + n_held:])
        out.append(size if held and refused else None)
    return out


def verdict_in_chunks(predicate: Predicate, points: NDArray, chunk: int = 8192) -> Verdict:
    """``predicate(points)`` (points (n, 2)) as one :class:`Verdict`, judged ``chunk`` points at a
    time: the fused analysis of this project's paper machine costs 0.5 us a point on 10^4 points
    and 0.9 us on 4 x 10^4 (arrays out of cache), on this project's 2-core AMD EPYC VM."""
    parts = [verdict_of(predicate(points[k:k + chunk])) for k in range(0, len(points), chunk)]
    return Verdict(np.concatenate([p.reason for p in parts]), np.concatenate([p.side for p in parts]))
