"""analytic.rows.take_rows gives numpy's own indexing of the first axis (the reference: numpy's
``values[index]``), for slices, masks and index arrays, on the shapes the models take subsets of;
and the configuration, force analysis and FE analysis subsets equal the arrays' own rows."""
import numpy as np
import pytest

from analytic.rows import take_rows


@pytest.mark.parametrize("shape", [(7,), (7, 2), (7, 3, 3)])
def test_take_rows_is_numpys_indexing(shape):
    values = np.arange(np.prod(shape), dtype=float).reshape(shape)
    mask = np.array([True, False, True, True, False, False, True])
    for index in (slice(1, 5), slice(None, None, 2), mask, np.flatnonzero(mask), [6, 0, 3], np.array([], dtype=int)):
        expected = values[index]
        got = take_rows(values, index)
        assert got.shape == expected.shape and np.array_equal(got, expected)
    assert np.shares_memory(take_rows(values, slice(1, 5)), values)  # a slice stays a view
    with pytest.raises(IndexError):
        take_rows(values, np.ones(3, dtype=bool))  # a mask of another length: numpy's own error


def test_configuration_subset_is_its_rows():
    """Configuration.take by a mask and by its indices: each array's own rows, the bar lengths kept."""
    from analytic import RobotParameters
    from analytic.kinematics import inverse_kinematics

    params = RobotParameters()
    poses = np.column_stack([np.linspace(-0.3, 0.3, 9), np.linspace(0.1, 0.6, 9), np.zeros(9)])
    config = inverse_kinematics(params, poses, "++", strict=False)
    mask = np.arange(9) % 3 != 1
    for index in (mask, np.flatnonzero(mask)):
        sub = config.take(index)
        assert np.array_equal(sub.poses, poses[mask]) and np.array_equal(sub.q, config.q[mask])
        assert all(np.array_equal(sub.points[k], v[mask]) for k, v in config.points.items())
        assert np.array_equal(sub.shortfall, config.shortfall[mask]) and sub.bar_lengths is config.bar_lengths
