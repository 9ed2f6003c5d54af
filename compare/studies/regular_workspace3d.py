"""The largest regular workspace of a 3D grid of positions: the largest sphere and the largest
axis-aligned cube inside which every point is valid (the 3D counterpart of
:mod:`compare.studies.regular_workspace`, whose :class:`Verdict` a predicate answers).

Found in two steps:

1. On the grid (points outside it count as invalid, and both ends of a grid edge whose
   :attr:`Verdict.side` changes -- a singular surface crosses it): per valid grid point the
   Euclidean distance to the nearest invalid one (an exact distance transform) for the sphere,
   the smallest half-side whose closed cube holds an invalid one (3D prefix sums) for the cube.
   The best few grid points are the candidate centres (by that size, at most the distance to
   the map's edge; among equal sizes, the deepest by the other shape's measure).
2. At each candidate centre, bisection on the size with the predicate itself: the solid band
   between the verified size and the tried one sampled on a lattice ``sampling`` apart (half
   the finest grid step) and on its outer surface at the same spacing.  A shape is accepted
   only when it stays within the grid's extent, every sample is valid and every sample lies on
   the centre's side.  Last, the outer band (one sampling step deep) is checked at a quarter of
   the spacing and the size bisected down where it fails there; a sphere is shrunk by how deep
   a plane can cut between two neighbouring samples of its surface, R (1 - cos(s / R)).

The result is certified at the sampling spacing (inside) and a quarter of it (the outer band);
its size is within ``tolerance`` of the largest the predicate allows at that centre.  The centre
is the best grid candidate (not moved off the grid).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from compare.studies.region_refiner import MAP_EDGE, SIDE_CHANGE, Predicate, verdict_of
from compare.studies.regular_workspace import without_side_changes

SHAPES = (("sphere", "radius"), ("cube", "side"))
"""The shapes and the name of their size (a sphere's radius, a cube's side, m)."""


@dataclass(frozen=True)
class Region3:
    """One regular region of a 3D grid: ``shape`` "sphere" or "cube", its centre (x, y, z) m and
    ``size`` (the radius of a sphere, the side of a cube, m; 0 where no point is valid);
    ``bounded_by``: the limit met just beyond (a predicate's name, "map edge" or "parallel
    singularity"), None where not found or not asked."""

    shape: str
    centre: tuple[float, float, float]
    size: float
    bounded_by: str | None = None


def _step(axis: NDArray) -> float:
    return float(np.min(np.diff(axis))) if len(axis) > 1 else 1.0


def sphere_radii(axes: tuple[NDArray, NDArray, NDArray], valid: NDArray) -> NDArray[np.float64]:
    """(nx, ny, nz): per valid grid point the distance (m) to the nearest invalid grid point or to
    the first layer beyond the grid (0 at invalid points)."""
    from scipy.ndimage import distance_transform_edt

    padded = np.pad(valid, 1, constant_values=False)
    if not padded.any():
        return np.zeros(valid.shape)
    return distance_transform_edt(padded, sampling=[_step(a) for a in axes])[1:-1, 1:-1, 1:-1]


def cube_half_sides(axes: tuple[NDArray, NDArray, NDArray], valid: NDArray) -> NDArray[np.float64]:
    """(nx, ny, nz): per valid grid point the smallest half-side a (m) whose closed cube about it
    holds an invalid grid point or leaves the grid (0 at invalid points)."""
    h = [_step(a) for a in axes]
    n = valid.shape
    bad = np.pad(~valid, 1, constant_values=True).astype(np.int64)
    S = np.zeros(tuple(k + 3 for k in n), dtype=np.int64)
    S[1:, 1:, 1:] = bad.cumsum(0).cumsum(1).cumsum(2)
    sizes = np.unique(np.concatenate([hk * np.arange(1, nk + 1) for hk, nk in zip(h, n)]))
    idx = np.nonzero(valid)
    lo, hi = np.zeros(len(idx[0]), dtype=int), np.full(len(idx[0]), len(sizes) - 1)
    while np.any(lo < hi):  # the first size at which the cube holds an invalid point
        mid = (lo + hi) // 2
        r0, r1 = [], []
        for i, hk, nk in zip(idx, h, n):
            k = np.floor(sizes[mid] / hk + 1e-9).astype(int)
            r0.append(np.clip(i - k + 1, 0, nk + 1))
            r1.append(np.clip(i + k + 1, 0, nk + 1) + 1)
        (a0, b0, c0), (a1, b1, c1) = r0, r1
        count = (S[a1, b1, c1] - S[a0, b1, c1] - S[a1, b0, c1] - S[a1, b1, c0]
                 + S[a0, b0, c1] + S[a0, b1, c0] + S[a1, b0, c0] - S[a0, b0, c0])
        hit = count > 0
        hi, lo = np.where(hit, mid, hi), np.where(hit, lo, mid + 1)
    out = np.zeros(n)
    out[idx] = sizes[lo]
    return out


def _surface(shape: str, size: float, spacing: float) -> NDArray:
    """Points (m, 3) of the sphere of radius ``size`` (a Fibonacci lattice) or the cube of
    half-side ``size`` (each face on a square lattice), about the origin, ``spacing`` apart."""
    if size <= 0:
        return np.zeros((1, 3))
    if shape == "sphere":
        k = max(int(np.ceil(4 * np.pi * size**2 / spacing**2)), 12)
        i = np.arange(k) + 0.5
        z = 1.0 - 2.0 * i / k
        t = np.pi * (1.0 + 5.0**0.5) * i
        r = np.sqrt(1.0 - z * z)
        return size * np.column_stack([r * np.cos(t), r * np.sin(t), z])
    s = np.linspace(-size, size, max(int(np.ceil(2 * size / spacing)), 1) + 1)
    U, V = (g.ravel() for g in np.meshgrid(s, s, indexing="ij"))
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            face = np.empty((len(U), 3))
            face[:, axis], face[:, (axis + 1) % 3], face[:, (axis + 2) % 3] = sign * size, U, V
            faces.append(face)
    return np.concatenate(faces)


def _band(shape: str, a: float, b: float, spacing: float) -> NDArray:
    """Points (m, 3) about the origin of the solid band a < size(p) <= b -- a lattice ``spacing``
    apart -- and of the outer surface at b (size: |p| for a sphere, max |p_i| for a cube)."""
    k = int(np.ceil(b / spacing))
    s = spacing * np.arange(-k, k + 1)
    P = np.stack(np.meshgrid(s, s, s, indexing="ij"), axis=-1).reshape(-1, 3)
    size = np.linalg.norm(P, axis=1) if shape == "sphere" else np.abs(P).max(axis=1)
    inside = (size > a) & (size <= b) if a > 0 else size <= b
    return np.concatenate([P[inside], _surface(shape, b, spacing)])


class _Refiner3:
    """Bisection of one shape's size at a centre with the predicate (module docstring)."""

    def __init__(self, shape: str, predicate: Predicate, bounds: tuple[NDArray, NDArray], spacing: float,
                 tolerance: float, names: tuple[str, ...]):
        self.shape, self.predicate, self.bounds = shape, predicate, bounds
        self.spacing, self.tolerance, self.names = spacing, tolerance, names
        self.evaluations = 0

    def _half(self, size: float) -> float:
        return size if self.shape == "sphere" else 0.5 * size

    def limit(self, centre: NDArray, a: float, b: float, spacing: float, side: int) -> str | None:
        """None where the band a < size <= b (sizes m: radius, or side) holds, else the limit met."""
        ha, hb = self._half(a), self._half(b)
        if np.any(centre - hb < self.bounds[0] - 1e-12) or np.any(centre + hb > self.bounds[1] + 1e-12):
            return MAP_EDGE
        verdict = verdict_of(self.predicate(centre + _band(self.shape, ha, hb, spacing)))
        self.evaluations += 1
        bad = verdict.reason != 0
        if bad.any():
            return self.names[min(int(verdict.reason[bad][0]), len(self.names)) - 1]
        if np.any(verdict.side != side):
            return SIDE_CHANGE
        return None

    def size_at(self, centre: NDArray, hi: float) -> tuple[float, str | None]:
        """The largest size (m) at ``centre`` to the tolerance, below ``hi``, and the limit beyond."""
        verdict = verdict_of(self.predicate(centre[None, :]))
        self.evaluations += 1
        if verdict.reason[0] != 0:
            return 0.0, self.names[min(int(verdict.reason[0]), len(self.names)) - 1]
        side = int(verdict.side[0])
        edge = float(np.min(np.minimum(centre - self.bounds[0], self.bounds[1] - centre)))
        edge = edge if self.shape == "sphere" else 2.0 * edge  # the largest size within the map
        hi = min(hi, edge)
        lo, why = 0.0, self.limit(centre, 0.0, hi, self.spacing, side)
        if why is None:
            lo, why = hi, (MAP_EDGE if hi == edge else None)
        while hi - lo > self.tolerance and why is not None:
            mid = 0.5 * (lo + hi)
            found = self.limit(centre, lo, mid, self.spacing, side)
            lo, hi, why = (mid, hi, why) if found is None else (lo, mid, found)
        fine = 0.25 * self.spacing  # the outer band, more finely
        while lo > 0:
            found = self.limit(centre, max(lo - self.spacing, 0.0), lo, fine, side)
            if found is None:
                break
            lo, why = max(lo - self.tolerance, 0.0), found
        if self.shape == "sphere" and lo > 0:
            lo = max(lo - lo * (1.0 - np.cos(min(self.spacing / lo, np.pi / 2))), 0.0)
        return lo, why


def size_at(region: Region3, predicate: Predicate, axes: tuple[NDArray, NDArray, NDArray], spacing: float,
            tolerance: float, beyond: float, names: tuple[str, ...] = ("invalid",)) -> float:
    """The size (m) of ``region``'s shape at its centre under another ``predicate`` (another
    model's), sampled as :func:`largest_regions3` sampled (``spacing``, ``tolerance``): the
    region's size where that predicate holds the shape and not one tolerance beyond, else
    bisected up to ``beyond`` (m) past it; 0 where the region has no size or its centre fails."""
    if region.size <= 0:
        return 0.0
    bounds = (np.array([a[0] for a in axes]), np.array([a[-1] for a in axes]))
    refiner = _Refiner3(region.shape, predicate, bounds, spacing, tolerance, names)
    centre = np.array(region.centre, dtype=float)
    verdict = verdict_of(predicate(centre[None, :]))
    if verdict.reason[0] != 0:
        return 0.0
    side = int(verdict.side[0])
    if refiner.limit(centre, 0.0, region.size, spacing, side) is None and \
            refiner.limit(centre, region.size, region.size + tolerance, spacing, side) is not None:
        return float(region.size)
    return float(refiner.size_at(centre, region.size + beyond)[0])


def largest_regions3(axes: tuple[NDArray, NDArray, NDArray], valid: NDArray, predicate: Predicate | None = None,
                     candidates: int = 2, tolerance: float | None = None, side: NDArray | None = None,
                     names: tuple[str, ...] = ("invalid",)) -> dict:
    """The largest sphere and cube of a 3D grid (see the module docstring).

    Parameters
    ----------
    axes : three (nk,) ndarrays      the grid's x, y, z axes, m (ascending)
    valid : (nx, ny, nz) bool        validity on the grid
    predicate : callable, optional   validity at any points (m, 3): bool (m,) or a Verdict;
                                     without it only the grid estimate
    candidates : int                 grid centres refined per shape
    tolerance : float, optional      size tolerance, m (default: the finest grid step / 64)
    side : (nx, ny, nz) int, optional  the side of the singular surfaces on the grid
    names : tuple of str             the predicate's limits, reason k being ``names[k - 1]``

    Returns
    -------
    dict
        ``{"sphere": Region3, "cube": Region3, "grid": {"sphere", "cube"}, "resolution": {...}}``.
    """
    axes = tuple(np.asarray(a, dtype=float) for a in axes)
    valid = without_side_changes(np.asarray(valid, dtype=bool), side)
    steps = [_step(a) for a in axes]
    h, coarse = min(steps), max(steps)
    tolerance = h / 64 if tolerance is None else float(tolerance)
    spacing = h / 2
    bounds = (np.array([a[0] for a in axes]), np.array([a[-1] for a in axes]))
    out: dict = {"resolution": {"grid_step": steps, "sampling": spacing if predicate else None,
                                "size_tolerance": tolerance if predicate else coarse, "evaluations": 0},
                 "grid": {}}
    radii, sides = sphere_radii(axes, valid), 2.0 * cube_half_sides(axes, valid)
    # the distance of each grid point to the map's edge: no shape may pass it
    edge = np.min(np.stack(np.meshgrid(*[np.minimum(a - a[0], a[-1] - a) for a in axes], indexing="ij")), axis=0)
    ranked = (("sphere", np.minimum(radii, edge), sides), ("cube", np.minimum(sides, 2 * edge), radii))
    for shape, sizes, other in ranked:
        if not valid.any():
            out[shape], out["grid"][shape] = Region3(shape, (np.nan,) * 3, 0.0), 0.0
            continue
        # the best grid sizes first; among equal ones the deepest by the other shape's measure
        order = np.lexsort((-other.ravel(), -sizes.ravel()))[:max(candidates, 1)]
        picks = [np.unravel_index(k, sizes.shape) for k in order if sizes.flat[k] > 0]
        if not picks:  # every valid point on the map's edge (an axis of two points): no shape fits
            out[shape], out["grid"][shape] = Region3(shape, (np.nan,) * 3, 0.0, MAP_EDGE), 0.0
            continue
        # the grid alone certifies a bit less than the distance to the nearest invalid point
        full = radii if shape == "sphere" else sides  # the grid's own measure, the first layer beyond it invalid
        out["grid"][shape] = float(max(full[picks[0]] - (coarse if shape == "sphere" else 2 * coarse), 0.0))
        centres = [np.array([a[i] for a, i in zip(axes, p)]) for p in picks]
        if predicate is None:
            out[shape] = Region3(shape, tuple(map(float, centres[0])), out["grid"][shape])
            continue
        refiner = _Refiner3(shape, predicate, bounds, spacing, tolerance, names)
        best = None
        for centre, p in zip(centres, picks):
            size, why = refiner.size_at(centre, float(sizes[p]) + (coarse if shape == "sphere" else 2 * coarse))
            if best is None or size > best.size:
                best = Region3(shape, tuple(map(float, centre)), float(size), why)
        out[shape] = best
        out["resolution"]["evaluations"] += refiner.evaluations
    return out
