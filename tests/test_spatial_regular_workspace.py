"""The largest regular workspace of a spatial machine: the 3D grid's sphere and cube
(compare/studies/regular_workspace3d.py) against shapes known by hand, and the spatial slice's
circle and the 3D grid's sphere of the Gough-Stewart platform bounded by the spec, checked
against the worst-case deflection evaluated pose by pose."""
from __future__ import annotations

import math

import numpy as np
import pytest

from analytic.spatial.indices import local_indices, within
from compare import load_case, machine_of
from compare.studies.regular_workspace3d import largest_regions3
from compare.studies.region_refiner import Verdict
from conftest import ROOT


def grid(n: int = 21):
    x = np.linspace(-1.0, 1.0, n)
    points = np.stack(np.meshgrid(x, x, x, indexing="ij"), axis=-1)
    return (x, x, x), points.reshape(-1, 3), points.shape[:3]


def test_the_largest_sphere_and_cube_of_a_ball_are_the_ball_and_its_inscribed_cube():
    """Valid: the ball |p - c| <= 0.6, c a grid point.  By hand: the sphere is the ball (radius
    0.6, less at most the surface-sampling guard R (1 - cos(s / R)) and the tolerance), the cube
    the inscribed one, side 2 R / sqrt(3), within the tolerance; both centred at c."""
    axes, points, shape = grid()
    c, R = np.array([0.2, -0.1, 0.0]), 0.6
    valid = lambda p: np.linalg.norm(p - c, axis=1) <= R
    found = largest_regions3(axes, valid(points).reshape(shape), valid)
    tol, s = found["resolution"]["size_tolerance"], found["resolution"]["sampling"]
    sphere, cube = found["sphere"], found["cube"]
    assert np.allclose(sphere.centre, c) and np.allclose(cube.centre, c)
    assert R - R * (1 - math.cos(s / R)) - tol <= sphere.size <= R
    assert 2 * R / math.sqrt(3) - tol <= cube.size <= 2 * R / math.sqrt(3)
    assert sphere.bounded_by == cube.bounded_by == "invalid"


def test_a_box_and_a_singular_plane_bound_the_sphere_and_cube():
    """Valid: the box |x| <= 0.5, |y| <= 0.7, |z| <= 0.9 -- the sphere's radius 0.5 and the cube's
    side 1.0 by hand; then every point valid but the side (sign of det A) changing at x = 0.3:
    the sphere may not cross the plane, nor leave the grid [-1, 1]^3, so its radius is at most
    0.65 (0.6 at the best grid centre x = -0.4), bounded by the map edge or the singularity."""
    axes, points, shape = grid()
    box = np.array([0.5, 0.7, 0.9])
    valid = lambda p: np.all(np.abs(p) <= box, axis=1)
    found = largest_regions3(axes, valid(points).reshape(shape), valid)
    tol, s = found["resolution"]["size_tolerance"], found["resolution"]["sampling"]
    assert 0.5 - 0.5 * (1 - math.cos(s / 0.5)) - tol <= found["sphere"].size <= 0.5
    assert 1.0 - tol <= found["cube"].size <= 1.0

    def sided(p):
        return Verdict(np.zeros(len(p), dtype=np.int64), np.where(p[:, 0] < 0.3, 1, -1).astype(np.int64))

    verdict = sided(points)
    found = largest_regions3(axes, (verdict.reason == 0).reshape(shape), sided, side=verdict.side.reshape(shape))
    assert 0.6 - 0.6 * (1 - math.cos(s / 0.6)) - tol <= found["sphere"].size <= 0.65
    assert found["sphere"].centre[0] + found["sphere"].size <= 0.3
    assert found["sphere"].bounded_by in ("map edge", "parallel singularity")


@pytest.fixture(scope="module")
def gough(tmp_path_factory):
    """The Gough-Stewart platform with a deflection limit that the slice z = 0.6 m crosses
    (its worst deflection under 500 N, 20 N m runs from 5.5 to 6.4 um over |x|, |y| <= 0.1 m)."""
    import yaml

    data = yaml.safe_load((ROOT / "cases" / "machines" / "6ups-gough.yaml").read_text())
    data["spec"] = {"force": 500.0, "moment": 20.0, "max_deflection": 5.8e-6}
    path = tmp_path_factory.mktemp("gough") / "gough.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_case(path)


def worst(case, poses):
    an = machine_of(case).analyze(poses)
    return local_indices(an.compliance, an.stiffness, 500.0, 20.0, 1.0)["worst_deflection"]


def test_within_decides_as_the_certified_worst_case(gough):
    """analytic.spatial.indices.within (bounds first, the certified maximum where they do not
    decide) says what worst_deflection <= limit says, pose by pose, on either side of the limit."""
    rng = np.random.default_rng(2)
    poses = np.zeros((200, 6))
    poses[:, :3] = rng.uniform(-0.1, 0.1, (200, 3)) + [0.0, 0.0, 0.6]
    poses[:, 3:] = rng.uniform(-0.05, 0.05, (200, 3))
    C = machine_of(gough).analyze(poses).compliance
    values = worst(gough, poses)
    assert (values <= 5.8e-6).any() and (values > 5.8e-6).any()
    deflection, rotation = within(C, 500.0, 20.0, 5.8e-6, None)
    assert np.array_equal(deflection, values <= 5.8e-6) and rotation.all()


def test_a_spatial_slice_circle_is_bounded_by_the_spec(gough):
    """The slice (x, y) at z = 0.6 m: the largest circle is bounded by the spec's deflection; at
    64 poses on its rim the worst deflection (evaluated pose by pose) is within the limit, and
    some pose a little beyond it (4 tolerances) is not.  A slice over a rotation is refused."""
    from compare.studies.spatial_regular import slice_regular_workspace

    v = np.linspace(-0.1, 0.1, 5)
    base = np.array([0.0, 0.0, 0.6, 0.0, 0.0, 0.0])
    found = slice_regular_workspace(gough, (0, 1), (v, v), base, tolerance=0.05 / 16)
    circle = found["circle"]
    assert found["axes"] == ["x", "y"] and circle["bounded_by"] == "spec deflection"
    assert 0.02 < circle["radius"] < 0.1
    t = np.linspace(0.0, 2 * math.pi, 64, endpoint=False)
    tol = found["resolution"]["size_tolerance"]
    for r, inside in ((circle["radius"], True), (circle["radius"] + 4 * tol, False)):
        poses = np.tile(base, (64, 1))
        poses[:, 0] = circle["centre"][0] + r * np.cos(t)
        poses[:, 1] = circle["centre"][1] + r * np.sin(t)
        assert np.all(worst(gough, poses) <= 5.8e-6) == inside
    with pytest.raises(ValueError, match="mixes m and rad"):
        slice_regular_workspace(gough, (0, 3), (v, v), base)


def test_a_spatial_grid_sphere_is_bounded_by_the_spec(gough):
    """A 5 x 5 x 5 grid of positions about (0, 0, 0.6) m at zero orientation: the largest sphere,
    bounded by the spec's deflection or the map's edge, holds only poses within the limit (its
    surface at 200 points, pose by pose); the cube's centre lies in the grid."""
    from compare.studies.spatial_regular import grid_regular_workspace

    v = np.linspace(-0.06, 0.06, 5)
    found = grid_regular_workspace(gough, (v, v, v + 0.6), np.zeros(3), tolerance=0.03 / 16)
    sphere = found["sphere"]
    assert sphere["bounded_by"] in ("spec deflection", "map edge") and sphere["radius"] > 0
    k = np.arange(200) + 0.5
    z = 1 - 2 * k / 200
    u = np.column_stack([np.sqrt(1 - z * z) * np.cos(np.pi * (1 + 5**0.5) * k),
                         np.sqrt(1 - z * z) * np.sin(np.pi * (1 + 5**0.5) * k), z])
    poses = np.zeros((200, 6))
    poses[:, :3] = np.array(sphere["centre"]) + sphere["radius"] * u
    assert np.all(worst(gough, poses) <= 5.8e-6)
    assert found["cube"]["side"] > 0 and found["axes"] == ["x", "y", "z"]


def test_a_map_gets_the_regular_workspace_of_its_kind(gough):
    """regular_workspace_of_map reads the map's grid_names: x, y -> the slice's circle and square
    at the map's fixed coordinates; y, rz -> None (no circle over a rotation)."""
    import dataclasses
    from types import SimpleNamespace

    from compare.studies.spatial_regular import regular_workspace_of_map

    v = np.linspace(-0.1, 0.1, 3)
    poses = np.zeros((9, 6))
    poses[:, 0], poses[:, 1] = np.repeat(v, 3), np.tile(v, 3)
    poses[:, 2] = 0.62
    def result(names):
        case = dataclasses.replace(gough, study=SimpleNamespace(grid=(v, v), grid_names=names))
        return SimpleNamespace(case=case, valid=np.ones(9, dtype=bool), poses=poses)

    found = regular_workspace_of_map(result(("x", "y")))
    assert found["axes"] == ["x", "y"] and found["fixed"]["z"] == 0.62 and "circle" in found and "square" in found
    assert regular_workspace_of_map(result(("y", "rz"))) is None
