"""The batched space solver re-solves its ill-conditioned but stable models in long double
(fem.batch.refine_in_long_double, shared with the plane batch).

Source (exact by construction): a beam along x from node A to node B, A held in every DOF but
u_x and tied to the ground along x by a very soft spring k, B loaded by (Fx, Fy).  Statics: the
spring carries Fx, the beam carries Fx axially and Fy as a cantilever, so

    u_A = Fx / k,   u_Bx = Fx / k + Fx L / (E A),   u_By = Fy L^3 / (3 E Iz)

(Euler-Bernoulli; local y = global y with vecxz = z).  The stiffness ratio is E A / (L k) ~
1e10: in double precision the pivot E A / L + k - (E A / L)^2 / (E A / L) keeps only ~6 digits
of k, so u_A is ~1e-6 off; in long double (eps 1e-19) ~1e-9.  (The single-model solver, in
double with its LU and one refinement step, measured 8e-8 here.)
"""
from __future__ import annotations

import numpy as np
import pytest

import fem.batch
import fem.space.batch
from fem import SpaceFrameModel, SpaceSection
from fem.space.batch import plan_batch, solve_batch
from fem.stability import EXTENDED

E, A, IZ, K_SOFT, FX, FY = 2.1e11, 1.3e-3, 8.7e-8, 2.3e-2, 1.7e3, 3.1e1


def soft_spring_beam() -> SpaceFrameModel:
    m = SpaceFrameModel()
    a, b = m.add_node(0, 0, 0), m.add_node(0.7, 0, 0)
    m.add_beam(a, b, SpaceSection(E=E, G=8e10, A=A, Iy=1.1e-7, Iz=IZ, J=2e-7), vecxz=(0, 0, 1))
    m.fix(a, dofs=("uy", "uz", "rx", "ry", "rz"))
    m.add_spring(a, None, K_SOFT, direction=(1.0, 0.0, 0.0))
    return m


def batch(lengths):
    """(plan, coords (n, 2, 3), loads (1, 2, 6), the closed-form u_A, u_Bx, u_By (n, 3))."""
    m = soft_spring_beam()
    plan = plan_batch(m, loaded_nodes=[1])
    coords = np.zeros((len(lengths), 2, 3))
    coords[:, 1, 0] = lengths
    loads = np.zeros((1, 2, 6))
    loads[0, 1, :2] = FX, FY
    L = np.asarray(lengths)
    exact = np.stack([np.full_like(L, FX / K_SOFT), FX / K_SOFT + FX * L / (E * A), FY * L**3 / (3 * E * IZ)], axis=1)
    return plan, coords, loads, exact


def errors(sol, exact) -> np.ndarray:
    ours = np.stack([sol.u[:, 0, 0, 0], sol.u[:, 0, 1, 0], sol.u[:, 0, 1, 1]], axis=1)
    return np.abs(ours / exact - 1)


def free_forces(sol) -> np.ndarray:
    """|K u - f| on the free DOFs u_x of A and u_x, u_y of B (zero for the exact u)."""
    R = sol.nodal_reactions[:, 0]
    return np.abs(np.stack([R[:, 0, 0], R[:, 1, 0], R[:, 1, 1]], axis=1))


@pytest.mark.skipif(not EXTENDED, reason="numpy.longdouble is plain double on this platform")
def test_ill_conditioned_models_of_a_space_batch_are_solved_in_long_double(monkeypatch):
    """Stiffness ratio ~1e10 (> fem.space.batch.REFINE_RATIO): the batch's u agrees with the
    closed form to 1e-8 (measured 7e-10) and the forces on the free DOFs (K u - f) vanish to
    1e-8 Fx (measured 2e-9); the same batch in double only (REFINE_RATIO lifted) misses both
    (measured 2.5e-6 and 2e-6 Fx); the models stay OK with their stiffness ratio reported."""
    lengths = [0.7, 0.93, 1.21, 0.55, 1.7]
    plan, coords, loads, exact = batch(lengths)
    sol = solve_batch(plan, coords, loads)
    assert np.all(sol.status == fem.batch.OK)
    assert np.all(sol.stiffness_ratio > 1e9)
    assert errors(sol, exact).max() < 1e-8
    assert free_forces(sol).max() < 1e-8 * FX
    assert sol.nodal_reactions[:, 0, 0, 1] == pytest.approx(-FY, rel=1e-12)   # the support carries Fy
    monkeypatch.setattr(fem.space.batch, "REFINE_RATIO", np.inf)
    plain = solve_batch(plan, coords, loads)
    assert errors(plain, exact).max() > 1e-8
    assert free_forces(plain).max() > 1e-8 * FX
