"""fem.batch_results.ElementResults: the results of chosen elements from a batch solved without
element results equal the single-model solver's (fem.solve) -- chain end forces, the axial force
at either end, spring forces, the reaction at a constrained node -- and a bent chain's axial force
is read along its own end elements."""
from __future__ import annotations

import numpy as np
import pytest

from fem import ModelError
from fem.batch import plan_batch, solve_batch, unit_loads
from fem.batch_results import ElementResults
from test_fem_batch import frame, shifts


@pytest.mark.parametrize("settle, chunk", [(0.0, None), (1e-4, None), (1e-4, 2)])
def test_chosen_element_results_equal_the_single_model_solver(settle, chunk):
    """Reference: FrameModel.solve of each model (section forces, spring forces, the clamp's
    constraint force): the batch's displacements and one chain's stiffness give the same forces
    -- with the solve's own geometry (one chunk) and with it made again (three chunks)."""
    models = [frame(s, False, settle) for s in shifts(5, seed=3)]
    plan = plan_batch(models[0], loaded_nodes=[1])
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(models[0].load_matrix().reshape(-1, 3, 2), 2, 0)
    lean = solve_batch(plan, coords, loads, forces=False, chunk=chunk)
    assert lean.chain_end_forces == []  # nothing per element was computed by the solve
    assert (lean.geometry is None) == (chunk is not None)
    results = ElementResults(lean, coords, loads[:, plan.retained])
    for k, model in enumerate(models):
        single = model.solve()
        for c, chain in enumerate(plan.chains):
            N = single.section_forces()[0]
            last, first = chain.beams[-1], chain.beams[0]
            np.testing.assert_allclose(results.chain_axial_force(c, -1)[k],
                                       N[:, last, 0] if chain.flip[-1] else N[:, last, 1], rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(results.chain_axial_force(c, 0)[k],
                                       N[:, first, 1] if chain.flip[0] else N[:, first, 0], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(results.spring_force(0)[k], single.spring_forces[:, 0], rtol=1e-10)
        np.testing.assert_allclose(results.reaction(0)[k], np.stack([single.constraint_force("clamp", c)
                                                                      for c in range(2)]), rtol=1e-9, atol=1e-6)


def test_chosen_results_equal_the_full_batch_results():
    """The same chains' end forces as solve_batch(forces=True) (its element results), bit for bit
    up to rounding."""
    models = [frame(s, True) for s in shifts(4, seed=5)]
    plan = plan_batch(models[0], loaded_nodes=[1])
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(models[0].load_matrix().reshape(-1, 3, 2), 2, 0)
    full = solve_batch(plan, coords, loads)
    results = ElementResults(solve_batch(plan, coords, loads, forces=False), coords, loads[:, plan.retained])
    for c in range(len(plan.chains)):
        np.testing.assert_allclose(results.chain_end_forces(c), full.chain_end_forces[c], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(results.reaction(0), full.reaction(0), rtol=1e-12, atol=1e-9)


def test_bad_requests_are_named():
    models = [frame(s) for s in shifts(2)]
    plan = plan_batch(models[0], loaded_nodes=[1])
    coords = np.stack([np.asarray(m.nodes) for m in models])
    loads = np.moveaxis(models[0].load_matrix().reshape(-1, 3, 2), 2, 0)
    sol = solve_batch(plan, coords, loads, forces=False)
    results = ElementResults(sol, coords, loads)
    with pytest.raises(ModelError, match="chain 7"):
        results.chain_axial_force(7)
    with pytest.raises(ModelError, match="spring 3"):
        results.spring_force(3)
    with pytest.raises(ModelError, match="loads must be the solve's"):
        ElementResults(sol, coords, loads[:, :, :2])
    with pytest.raises(ModelError, match="coords must have shape"):
        ElementResults(sol, coords[:1], loads)
    interior = int(np.flatnonzero(plan.node_position < 0)[0])
    with pytest.raises(ModelError, match="condensed inside a chain"):
        unit_loads(plan, interior)
