"""Newton stalling near a limit point without meeting an indefinite tangent is a "limit point",
not "not converged", where the converged states' stiffness trend brackets the limit
(:func:`fem.nonlinear.limit_ahead`; ``FrameModel.solve_nonlinear``).

Source: the shallow two-bar (von Mises) truss of tests/test_nonlinear_limits.py, whose limit load
is the maximum of its closed-form equilibrium P(v) (Bazant & Cedolin, *Stability of Structures*,
1991, sec. 2.1).  With few Newton iterations and few halvings allowed, every try beyond the
last converged state fails to converge (none ends on an indefinite tangent or jumps: the
previous classification said "not converged"); the stiffness falls towards the limit as
sqrt(lambda_c - lambda).
"""
from __future__ import annotations

import pytest

from fem.errors import NonlinearSolveError
from fem.nonlinear import limit_ahead
from test_nonlinear_limits import limit_load, von_mises_truss


def test_a_stalled_newton_below_the_limit_is_reported_as_a_limit_point():
    """1.5 times the limit load, 4 steps, 3 halvings, 6 iterations: the solve stops within 2 %
    below the closed-form limit (load factor 1 / 1.5) and calls it a limit point, naming the
    extrapolated zero of the stiffness, which lies beyond the limit (the sqrt law)."""
    m, _ = von_mises_truss(1.5 * limit_load())
    with pytest.raises(NonlinearSolveError, match="limit point lies there") as caught:
        m.solve_nonlinear(steps=4, max_halvings=3, max_iter=6)
    r = caught.value.result
    assert r.status == "limit point" and "extrapolates to zero" in r.message
    assert 0.98 < 1.5 * r.load_factor < 1.0


def test_a_stalled_newton_far_from_a_limit_stays_not_converged():
    """A cantilever that stiffens (tension) given one Newton iteration: every try fails, the
    stiffness does not fall, so the verdict stays "not converged"."""
    from fem import FrameModel, Section

    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(1.0, 0.0)
    m.add_member(a, b, Section(E=1.0, A=1e3, I=1.0), n_elements=4)
    m.fix(a)
    m.add_load(b, fy=50.0, fz=-3.0)
    r = m.solve_nonlinear(steps=2, max_iter=1, max_halvings=2, on_failure="return")
    assert r.status == "not converged"


def test_the_bracketing_rule():
    """rho = sqrt(1 - lambda): sampled at 0.85 and 0.95 (a step of 0.1, the limit 0.05 ahead) its
    secant reaches zero at 1 + sqrt(0.05 * 0.15) = 1.0866, bracketed (within 2 x 0.1); sampled at
    0.8 and 0.9 (the limit a whole step ahead) at 1.1414, beyond 2 x 0.1: not claimed; a rising
    stiffness brackets nothing."""
    zero = limit_ahead([(0.85, 0.15 ** 0.5), (0.95, 0.05 ** 0.5)], 0.1)
    assert zero == pytest.approx(1.0 + (0.05 * 0.15) ** 0.5, rel=1e-12)
    assert limit_ahead([(0.8, 0.2 ** 0.5), (0.9, 0.1 ** 0.5)], 0.1) is None
    assert limit_ahead([(0.0, 1.0), (0.5, 1.2)], 0.5) is None
