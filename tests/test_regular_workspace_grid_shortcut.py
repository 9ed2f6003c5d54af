"""The regular workspace's grid shortcut (compare/studies/regular_workspace.py, issue 26): at a
candidate centre the shape of the grid-certified size counts as verified at the grid step and
only the band beyond it is bisected with the predicate.  Sound where the invalid set pokes in
between grid points (an exact closed-form clearance and a brute-force scan are the reference),
and the interior the grid certified is never sampled again (counts, not times)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from compare.studies.regular_workspace import largest_regions

Y = Z = np.linspace(0.0, 1.0, 41)  # grid step h = 0.025 m, sampling h / 2
H = Y[1] - Y[0]
CENTRE, R = np.array([0.5, 0.5]), 0.4
RHO = 0.4 * H  # a tooth: no grid point within it (0.707 h from a cell centre to its corners)


def _teeth() -> np.ndarray:
    """Tooth centres: the cell centres nearest 8 directions, 0.5-1 h inside the boundary, so a
    tooth pokes in 0.9-1.4 h -- between grid points, where the grid cannot see it."""
    out = []
    for angle in np.arange(8) * np.pi / 4 + 0.3:
        target = CENTRE + (R - 0.75 * H) * np.array([math.cos(angle), math.sin(angle)])
        out.append((np.floor(target / H) + 0.5) * H)
    return np.array(out)


TEETH = _teeth()


def _valid(points: np.ndarray, teeth: np.ndarray = TEETH) -> np.ndarray:
    ok = np.hypot(*(points - CENTRE).T) <= R
    for t in teeth:
        ok &= np.hypot(*(points - t).T) > RHO
    return ok


def _grid(predicate) -> np.ndarray:
    YY, ZZ = np.meshgrid(Y, Z, indexing="ij")
    return predicate(np.column_stack([YY.ravel(), ZZ.ravel()])).reshape(YY.shape)


def _scan(shape: str, centre: np.ndarray, size: float, step: float = H / 40) -> np.ndarray:
    """A lattice of spacing ``step`` over the region (closed)."""
    half = size if shape == "circle" else size / 2
    axis = np.arange(-half, half + step / 2, step)
    P = centre + np.stack(np.meshgrid(axis, axis, indexing="ij"), -1).reshape(-1, 2)
    keep = np.hypot(*(P - centre).T) <= half if shape == "circle" else np.max(np.abs(P - centre), axis=1) <= half
    return P[keep]


def test_the_grid_does_not_see_the_teeth_the_refinement_does():
    """The teeth hold no grid point (same grid verdict with and without them); the circle found
    with them is smaller than the plain disc's (R) by more than half a grid step -- a tooth
    bounds it -- and the square (its corners at 45 deg, between the teeth) no larger."""
    assert np.array_equal(_grid(_valid), _grid(lambda p: _valid(p, TEETH[:0])))
    with_teeth = largest_regions(Y, Z, _grid(_valid), _valid)
    plain = largest_regions(Y, Z, _grid(_valid), lambda p: _valid(p, TEETH[:0]))
    assert plain["circle"].size == pytest.approx(R, abs=2 * plain["resolution"]["size_tolerance"])
    assert with_teeth["circle"].size < R - 0.5 * H
    assert with_teeth["circle"].bounded_by == "invalid"
    assert with_teeth["square"].size <= plain["square"].size


@pytest.mark.parametrize("shape", ["circle", "square"])
def test_regions_keep_out_of_teeth_between_grid_points(shape):
    """Exact: the circle's radius is at most its closed-form clearance, min(R - |c - c0|,
    |c - t| - rho over the teeth); the square's corners lie in the disc and its Euclidean
    distance to every tooth centre is at least rho.  Brute force: a lattice of h / 40 over the
    region holds no invalid point."""
    region = largest_regions(Y, Z, _grid(_valid), _valid)[shape]
    c, size = np.asarray(region.centre), region.size
    if shape == "circle":
        clearance = min(R - math.dist(c, CENTRE), min(math.dist(c, t) - RHO for t in TEETH))
        assert size <= clearance + 1e-12
    else:
        half = size / 2
        corners = c + half * np.array([(1, 1), (1, -1), (-1, 1), (-1, -1)])
        assert np.all(np.hypot(*(corners - CENTRE).T) <= R + 1e-12)
        gaps = np.hypot(*np.maximum(np.abs(TEETH - c) - half, 0.0).T)
        assert np.all(gaps >= RHO - 1e-12)
    assert _valid(_scan(shape, c, size)).all()


def test_the_grid_certified_interior_is_never_sampled_again():
    """Every point the predicate judges, but the centre itself (judged once per shape for its
    side: a boolean predicate, no side grid), lies beyond the grid-certified size of the
    candidate centre less two grid steps (the pattern search moves the centre by up to half a
    step per level and checks its band one step deep) -- the interior is certified by the grid,
    not resampled -- and the count stays below the points of the whole region sampled at an
    eighth of the sampling spacing (the density of the final ring)."""
    judged = []

    def predicate(points):
        judged.append(np.array(points))
        return _valid(points, TEETH[:0])

    grid = _grid(lambda p: _valid(p, TEETH[:0]))
    out = largest_regions(Y, Z, grid, predicate, candidates=1)
    points = np.concatenate(judged)
    start = np.array([0.5, 0.5])  # the grid's best centre: the disc's own (a grid point)
    certified = out["grid"]["circle"]
    distance = np.hypot(*(points - start).T)
    assert np.count_nonzero(distance == 0.0) == 2
    assert distance[distance > 0].min() >= min(certified, out["grid"]["square"] / 2) - 2 * H
    spacing = out["resolution"]["sampling"]
    assert out["resolution"]["evaluations"] == len(points)
    assert len(points) < math.pi * R**2 / (spacing / 8) ** 2
