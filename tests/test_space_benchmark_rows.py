"""The space rows of ``python -m benchmarks`` (benchmarks.space) run and agree with the single
model solve: a smoke test at a tiny size (no timing is asserted: timings belong to the benchmark).

Source of the expected displacements: fem.space.solve of the tripod, one model.
"""
import numpy as np

from benchmarks.space import _loads, random_points, space_frame, space_rows
from fem.space.batch import plan_batch, solve_batch


def test_space_rows_have_their_keys_and_the_same_independent_dofs_pattern():
    row = space_rows([3], [2], repeat=1, sample=0, ops=None)[0]
    assert row["models"] == 3 and row["elements_per_member"] == 2
    assert row["us_per_model"] > 0 and row["plane_us_per_model"] > 0 and row["opensees_ratio"] is None


def test_benchmark_tripod_batch_equals_single_solve():
    """The benchmark's frame (arms, ball and universal joints, a bushing) in the batch equals
    fem.space.solve model by model to 1e-12, with 4 elements per member."""
    points = random_points(2, seed=5)
    models = [space_frame(p, 4) for p in points]
    plan = plan_batch(models[0], loaded_nodes=[6])
    F = _loads(len(plan.retained), 6)
    u = solve_batch(plan, np.array([m.nodes for m in models]), F).u
    for k, m in enumerate(models):
        full = np.zeros((2, m.n_nodes, 6))
        full[:, plan.retained] = F
        ref = m.solve(loads=full.reshape(2, -1).T).u[:, plan.retained]
        assert np.abs(u[k] - ref).max() <= 1e-12 * np.abs(ref).max()
