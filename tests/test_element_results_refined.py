"""fem.batch_results.ElementResults of models the batch solves again in long double (stiffness
ratio above fem.batch.REFINE_RATIO): their element forces keep the refined solve's accuracy,
as solve_batch(forces=True) does -- its docstring promises the numbers of forces=True (it solves
those models again with their element results; from the double displacements they lost ~1e-8
of the force at a stiffness ratio of 2e8, found by an independent review).

Reference: statics.  A stiff straight bar whose two ends ride rollers along its own line, one
end held by a soft spring along that line and the other loaded by 1000 N along it: the load goes
through the bar and the spring alike, the bar's axial force is 1000 N (tension) whatever its
section.  A bar of area 1 m^2 against a 1e3 N/m spring has a stiffness ratio of ~2e8: the double
solve loses ~8 digits of the bar's (tiny) elongation, the long-double refinement keeps them.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, Section
from fem.batch import plan_batch, solve_batch
from fem.batch_results import ElementResults
from fem.stability import EXTENDED

ANGLE, LOAD = 0.3, 1000.0


def bar_on_rails(area: float, stretch: float) -> FrameModel:
    """The bar of the module docstring, ``1 + stretch`` m long, at ANGLE to y."""
    e = np.array([np.cos(ANGLE), np.sin(ANGLE)])
    m = FrameModel()
    a = m.add_node(0.0, 0.0)
    b = m.add_node(*((1.0 + stretch) * e))
    m.add_member(a, b, Section(2.0e11, area, 1e-4), 3)
    m.roller(a, e)
    m.add_ground_spring(a, 1e3, e)
    m.roller(b, e)
    m.fix(b, ("rx",))
    m.add_load(b, *(LOAD * e), 0.0)
    return m


@pytest.mark.skipif(not EXTENDED, reason="long double is double here: no refinement")
def test_refined_models_keep_their_accuracy_in_element_results():
    models = [bar_on_rails(1.0, s) for s in (0.0, 0.01, 0.02)]
    plan = plan_batch(models[0], loaded_nodes=[1])
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(models[0].load_matrix().reshape(-1, 3, 1), 2, 0)[:, plan.retained]
    full = solve_batch(plan, coords, loads)
    assert np.all(full.status == 0) and full.stiffness_ratio.min() > 1e8
    # the refined solve's own element results: statics to ~1e-11 (1.1e-11 measured)
    np.testing.assert_allclose(full.chain_axial_force(0, -1)[:, 0], LOAD, rtol=1e-10)
    lean = ElementResults(solve_batch(plan, coords, loads, forces=False), coords, loads)
    np.testing.assert_allclose(lean.chain_axial_force(0, -1)[:, 0], LOAD, rtol=1e-10)
    # the load runs along the rails: the loaded end's roller carries none of it (statics), and the
    # refined models' reaction is the full path's
    np.testing.assert_allclose(lean.reaction(1)[:, 0, :2], 0.0, atol=1e-9 * LOAD)
    np.testing.assert_array_equal(lean.reaction(1), full.reaction(1))
