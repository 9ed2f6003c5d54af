"""Speed-ups of the spatial models that must not change a number, and the FE model's regular
workspace of a spatial map: the FE template of a machine planned once for every ``fem_batch``
call (compare.models.spatial.fem_template), Gauss-Jordan with threshold pivoting per chunk
(analytic.linalg6), the FE sizes of a map's circle, square, sphere and cube
(compare.studies.spatial_regular).

Sources: a fresh template's results (another, equal machine's, planned at the poses it solves);
numpy.linalg (LAPACK) for inverses; the partial-pivoting bound of Gauss-Jordan elimination
(Higham 2002, 14.3) for a matrix whose chunk-wide pivot is tiny; the FE model's own worst-case
deflection pose by pose on a circle's rim; shapes in a ball known by hand.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import fem.space.batch
from analytic import linalg6
from analytic.spatial import solve_spatial_legs
from benchmarks.hexapod import gough_case, gough_poses
from compare import machine_of
from compare.models import spatial as spatial_model
from test_spatial_regular_workspace import gough  # noqa: F401 (a fixture)

EPS = float(np.finfo(float).eps)


@pytest.fixture
def plans(monkeypatch):
    """The number of FE plans made (fem.space.batch.plan_batch calls), from an empty cache of templates."""
    monkeypatch.setattr(spatial_model, "TEMPLATES", type(spatial_model.TEMPLATES)())
    count = [0]
    plan = fem.space.batch.plan_batch

    def counted(*args, **kwargs):
        count[0] += 1
        return plan(*args, **kwargs)

    monkeypatch.setattr(fem.space.batch, "plan_batch", counted)
    return count


def test_fem_batch_plans_one_template_per_machine_and_options(plans):
    """Two fem_batch calls through two Machine objects of one case (as two studies make them)
    plan one template (equal options too); another (equal) machine plans its own -- and the
    second call gives the numbers of that other machine's template, planned at its poses."""
    case = gough_case(1)
    config = solve_spatial_legs(case.machine, gough_poses(3, seed=1))
    machine_of(case).fem_batch(config.take(slice(0, 1)))
    second = machine_of(case).fem_batch(config.take(slice(1, 3)))
    assert plans[0] == 1
    machine_of(case).fem_batch(config.take(slice(0, 1)), dataclasses.replace(case.fem))  # equal options
    assert plans[0] == 1
    assert (id(case.machine), dataclasses.replace(case.fem, elements_per_bar=2)) not in spatial_model.TEMPLATES
    other = dataclasses.replace(case, machine=dataclasses.replace(case.machine))
    fresh = machine_of(other).fem_batch(config.take(slice(1, 3)))
    assert plans[0] == 2
    for name in ("compliance", "stiffness", "displacement", "joint_forces"):
        got, ref = getattr(second, name), getattr(fresh, name)
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max(), name


def test_a_tiny_chunk_wide_pivot_is_not_taken_where_it_is_small():
    """Most matrices of the chunk pivot column 0 on row 0; a few have a 1e-14 entry there (and
    would lose ~14 digits without a row exchange): they take their own largest entry, and every
    inverse is LAPACK's to ~eps cond (partial pivoting's accuracy, Higham 2002, 14.3)."""
    rng = np.random.default_rng(8)
    M = rng.normal(size=(200, 6, 6))
    M[:, 0, 0] = 10.0
    M[::17, 0, 0] = 1e-14
    B = linalg6.inverse(M)
    ref = np.linalg.inv(M)
    error = np.abs(B - ref).max(axis=(1, 2)) / np.abs(ref).max(axis=(1, 2))
    assert np.all(error <= 50 * EPS * np.linalg.cond(M))


def fe_worst(case, poses):
    """The worst-case deflection under the spec (500 N, 20 N m) from the FE model pose by pose."""
    from analytic.spatial.indices import local_indices

    config = solve_spatial_legs(case.machine, poses)
    fe = machine_of(case).fem_batch(config)
    return local_indices(fe.compliance, fe.stiffness, 500.0, 20.0, 1.0)["worst_deflection"]


def test_the_fe_circle_at_a_centre_is_bounded_by_the_fe_models_spec_deflection(gough):
    """The Gough-Stewart platform bounded by the spec, slice (x, y) at z = 0.6 m: the FE size of a
    circle at (0, 0) started from 0.06 m (an analytic size, below the FE model's) -- on its rim the
    FE model's own worst deflection (pose by pose) is within the limit, 4 tolerances beyond it is
    not."""
    from compare.studies.regular_workspace import Region
    from compare.studies.spatial_regular import _predicate, fem_slice_size

    case = dataclasses.replace(gough, fem=dataclasses.replace(gough.fem, elements_per_bar=1))
    base = np.array([0.0, 0.0, 0.6, 0.0, 0.0, 0.0])
    bounds = (np.array([-0.1, -0.1]), np.array([0.1, 0.1]))
    tol = 0.05 / 16
    size = fem_slice_size(_predicate(case, base, (0, 1), "fem"), Region("circle", (0.0, 0.0), 0.06), bounds,
                          {"sampling": 0.025, "size_tolerance": tol})
    assert 0.06 < size < 0.1
    t = np.linspace(0.0, 2 * math.pi, 32, endpoint=False)
    for r, inside in ((size, True), (size + 4 * tol, False)):
        poses = np.tile(base, (32, 1))
        poses[:, 0], poses[:, 1] = r * np.cos(t), r * np.sin(t)
        assert np.all(fe_worst(case, poses) <= 5.8e-6) == inside


def balls(monkeypatch, analytic: float, fem: float, centre):
    """Stand-in verdicts for both models: valid within ``analytic`` / ``fem`` m of ``centre``
    (positions), reason "spec deflection" beyond."""
    from compare.studies import spatial_regular
    from compare.studies.indices import LIMITS
    from compare.studies.region_refiner import Verdict

    def verdict(case, poses, model):
        far = np.linalg.norm(poses[:, :3] - centre, axis=1) > (analytic if model == "analytic" else fem)
        return Verdict(np.where(far, LIMITS.index("spec deflection") + 1, 0), np.ones(len(poses), dtype=np.int64))

    monkeypatch.setattr(spatial_regular, "pose_verdict", verdict)


@pytest.mark.parametrize("names", [("x", "y"), ("x", "y", "z")])
def test_a_map_that_ran_the_fe_model_states_both_models_sizes(gough, monkeypatch, names):
    """A map (slice x, y at z = 0.6 m, or a 3D grid) whose analytic model is valid within 0.05 m
    of (0, 0, 0.6) and FE model within 0.04 m: by hand the circle / sphere radius 0.05 and 0.04,
    the square / cube side 0.1 and 0.08 in the plane z = 0.6 (sqrt(2) and sqrt(3) smaller for a
    square / cube inscribed in the ball) -- each within the search's tolerance and guards; a map
    without the FE model leaves the FE sizes None with the note saying why."""
    from types import SimpleNamespace

    from compare.studies.spatial_regular import FEM_DONE, FEM_NOTE, regular_workspace_of_map

    centre = np.array([0.0, 0.0, 0.6])
    balls(monkeypatch, 0.05, 0.04, centre)
    v = np.linspace(-0.1, 0.1, 5 if len(names) == 2 else 9)  # a coarse slice: its search is slower
    grid = (v, v) if len(names) == 2 else (v, v, v + 0.6)
    poses = np.zeros((len(v) ** len(names), 6))
    points = np.stack(np.meshgrid(*grid, indexing="ij"), axis=-1).reshape(-1, len(names))
    poses[:, :len(names)] = points
    if len(names) == 2:
        poses[:, 2] = 0.6
    case = dataclasses.replace(gough, study=SimpleNamespace(grid=grid, grid_names=names))
    run = lambda fem: regular_workspace_of_map(SimpleNamespace(case=case, valid=np.ones(len(poses), dtype=bool),
                                                               poses=poses, fem=fem))
    found = run(object())
    tol = found["resolution"]["size_tolerance"]
    round_, key = ("circle", "radius") if len(names) == 2 else ("sphere", "radius")
    square, side = ("square", "side") if len(names) == 2 else ("cube", "side")
    root = math.sqrt(len(names))
    assert found["fem_note"] == FEM_DONE
    for radius, model in ((0.05, key), (0.04, "fem")):
        assert radius - 0.1 * radius - tol <= found[round_][model] <= radius + tol
        assert 2 * radius / root - 2 * tol <= found[square][side if model == key else "fem"] <= 2 * radius / root + tol
    alone = run(None)
    assert alone[round_]["fem"] is None and alone["fem_note"] == FEM_NOTE
