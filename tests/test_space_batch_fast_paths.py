"""The space batch's fast paths give the numbers of the element functions they replace.

Sources: the single-element functions of fem.space.element (local_axes, rotation, equilibrium,
cantilever_stiffness: each verified against closed forms in tests/test_space_closed_forms.py)
and the batch's own results at another chunking.  B = R^T D, the cantilever entries and the
chunking are the same operations rearranged: exact (0 ulp); the axes of all segments at once
are computed component by component (local_axes uses norm and cross): to 4e-16.
"""
from __future__ import annotations

import numpy as np

from benchmarks.space import _loads, random_points, space_frame
from fem.space.batch import default_chunk, plan_batch, segment_axes, solve_batch
from fem.space.element import (cantilever_entries, cantilever_stiffness, equilibrium, global_equilibrium,
                               local_axes, rotation)

NODES = ("b0", "b1", "b2", "t0", "t1", "t2", "c", "t1", "t2", "bend")


def tripod(n: int):
    points = random_points(n, seed=3)
    plan = plan_batch(space_frame(points[0], 2), loaded_nodes=[6])
    X = np.array([[q[k] for k in NODES] for q in points])
    return plan, X, _loads(len(plan.retained), 6)


def test_global_equilibrium_is_the_rotated_equilibrium_exactly():
    """B = R^T D entry by entry equals the matrix product of rotation(R3)^T and equilibrium(L)."""
    rng = np.random.default_rng(7)
    L, R3 = local_axes(rng.normal(size=(40, 3)), rng.normal(size=(40, 3)), rng.normal(size=(40, 3)))
    assert np.array_equal(global_equilibrium(L, R3), np.matmul(rotation(R3).transpose(0, 2, 1), equilibrium(L)))


def test_all_segments_at_once_equal_local_axes_and_the_cantilever_stiffness():
    """segment_axes over (n_seg, n) equals local_axes segment by segment; cantilever_entries
    are cantilever_stiffness's entries, including its zeros."""
    plan, X, _ = tripod(30)
    L, axes = segment_axes(plan, X)
    pos = plan.node_position
    for c, seg in enumerate(plan.segments):
        L1, R1 = local_axes(X[:, pos[seg.nodes[0]]], X[:, pos[seg.nodes[-1]]], np.broadcast_to(seg.vecxz, (30, 3)))
        assert np.allclose(L[c], L1, rtol=1e-15, atol=0)
        assert np.allclose(np.array([[axes[a][b][c] for b in range(3)] for a in range(3)]).transpose(2, 0, 1), R1,
                           rtol=0, atol=4e-16)
    flex = np.random.default_rng(2).uniform(0.5, 2.0, (10, 5))
    k = cantilever_stiffness(flex)
    entries = cantilever_entries(flex)
    for r in range(6):
        for q in range(r, 6):
            assert np.array_equal(k[:, r, q], entries.get((r, q), np.zeros(5)))


def test_default_chunk_gives_the_numbers_of_any_other_chunking():
    """The default (equal chunks of up to 8192 models) against chunks of 7: identical arrays."""
    plan, X, F = tripod(40)
    assert default_chunk(plan) == 8192
    a = solve_batch(plan, X, F)
    b = solve_batch(plan, X, F, chunk=7)
    for name in ("u", "nodal_reactions", "segment_end_forces", "stiffness_ratio"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
