"""The exact vectorized sum behind a study's mean indices (analytic/exact_sum.py): the
correctly rounded sum, checked against exact rational arithmetic (fractions.Fraction) and
CPython's math.fsum (Shewchuk's algorithm, an independent code), on hand cases where plain
floating-point summation is wrong, and the same float for any order of the points."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from analytic.exact_sum import exact_sum, exact_sums


def exact(values) -> float:
    """The correctly rounded sum by exact rational arithmetic (float(Fraction) rounds once)."""
    return float(sum((Fraction(v) for v in values), Fraction(0)))


def test_hand_cases_where_the_rounded_sum_is_wrong():
    """2^53 + 1 - 2^53 = 1 exactly (a rounded sum gives 0); ten times fl(0.1) =
    1.0000000000000000555..., nearest double 1.0 (a running sum gives 0.9999999999999999);
    1e16 + 1 - 1e16 + 1 = 2; integers times the smallest subnormal 2^-1074 add as the integers."""
    assert exact_sum(np.array([2.0 ** 53, 1.0, -2.0 ** 53])) == 1.0
    assert exact_sum(np.full(10, 0.1)) == 1.0 and sum([0.1] * 10) == 0.9999999999999999
    assert exact_sum(np.array([1e16, 1.0, -1e16, 1.0])) == 2.0
    k = np.array([3, -7, 1 << 40, 12345, -(1 << 40)])
    assert exact_sum(k * 2.0 ** -1074) == float(sum(k.tolist())) * 2.0 ** -1074
    assert exact_sum(np.zeros(0)) == 0.0


@pytest.mark.parametrize("kind", ["one sign", "mixed", "wide exponents", "cancelling", "subnormal", "huge"])
def test_equals_exact_rational_arithmetic_and_fsum(kind):
    """Random rows of each kind (the one-pass and the multi-pass paths, near the overflow and
    subnormal ends): bit for bit the Fraction sum and math.fsum."""
    rng = np.random.default_rng(sum(map(ord, kind)))
    for n in (1, 2, 7, 100, 3001):
        x = rng.uniform(1.0, 2.0, n) * 1e-7
        if kind == "mixed":
            x = rng.normal(size=n)
        elif kind == "wide exponents":
            x = rng.normal(size=n) * 10.0 ** rng.integers(-200, 200, n)
        elif kind == "cancelling":
            half = rng.normal(size=n) * 10.0 ** rng.integers(-5, 5, n)
            x = np.concatenate([half, -half[::-1], [1e-30]])
        elif kind == "subnormal":
            x = rng.integers(-10 ** 6, 10 ** 6, n) * 2.0 ** -1074
        elif kind == "huge":
            x = rng.uniform(-1.0, 1.0, n) * 1e300
        got = exact_sum(x)
        assert got == exact(x.tolist()) == math.fsum(x.tolist()), (kind, n)


def test_the_same_float_for_any_order():
    """A permutation of the points gives the identical float (numpy's pairwise sum does not)."""
    rng = np.random.default_rng(3)
    x = rng.uniform(1.0, 2.0, 8200) * 10.0 ** rng.integers(-3, 3, 8200)
    sums = {exact_sum(x[rng.permutation(len(x))]) for _ in range(5)}
    assert sums == {exact(x.tolist())}
    assert len({float(np.sum(x[rng.permutation(len(x))])) for _ in range(20)}) > 1  # the test can fail


def test_rows_and_refusal():
    x = np.array([[1.0, 2.0, 3.0], [1e16, 1.0, -1e16]])
    assert exact_sums(x).tolist() == [6.0, 1.0]
    with pytest.raises(ValueError, match="rows"):
        exact_sums(np.zeros(3))
