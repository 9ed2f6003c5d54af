"""The second-order static solve (K + K_G(N)) u = f, plane and space, against closed forms.

The benchmark cantilever quoted by issue 25 from AISC Design Guide 25 (E = 29,500 ksi,
I = 2,150 in^4, L = 196 in, H = 10 kip at the top, P = alpha P_cr, P_cr = pi^2 E I / (4 L^2)):
tip 0.3957 / 0.7860 / 1.1879 in and base moment 1960.00 / 3560.98 / 5202.31 kip in at alpha = 0 /
0.5 / 0.67 with a free top, 0.0989 / 0.1129 / 0.1186 in and 980.00 / 1094.96 / 1141.81 kip in with
its rotation fixed.  The beam-column closed forms behind them (Timoshenko & Gere, *Theory of
Elastic Stability*, 2nd ed., 1961, ch. 1, beam-columns; k = sqrt(P / E I)): free top Delta = H (tan kL - kL)
/ (k P), M = H tan(kL) / k; the top's rotation fixed (two cantilevers of L/2 meeting at the
inflection point) Delta = 2 H (tan(kL/2) - kL/2) / (k P), M = H tan(kL/2) / k.  Mesh: 16 elements
(the error falls as h^4: measured 1.7e-7 of the tip at alpha = 0.67, 1.1e-8 at 32 elements).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, Section, SolveError, SpaceFrameModel, SpaceSection, ModelError

E, I, L, H = 29500.0, 2150.0, 196.0, 10.0     # ksi, in^4, in, kip
P_CR = np.pi**2 * E * I / (4 * L**2)
PRINTED = {"free": {0.0: (0.3957, 1960.00), 0.5: (0.7860, 3560.98), 0.67: (1.1879, 5202.31)},
           "rotation fixed": {0.0: (0.0989, 980.00), 0.5: (0.1129, 1094.96), 0.67: (0.1186, 1141.81)}}


def closed_form(top: str, alpha: float) -> tuple[float, float]:
    P = alpha * P_CR
    if P == 0:
        return (H * L**3 / (3 * E * I), H * L) if top == "free" else (H * L**3 / (12 * E * I), H * L / 2)
    k = np.sqrt(P / (E * I))
    if top == "free":
        return H * (np.tan(k * L) - k * L) / (k * P), H * np.tan(k * L) / k
    return 2 * H * (np.tan(k * L / 2) - k * L / 2) / (k * P), H * np.tan(k * L / 2) / k


def cantilever(top: str, alpha: float, n: int = 16) -> tuple[float, float]:
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_member(a, b, Section(E=E, A=14.1, I=I), n_elements=n)
    m.fix(a)
    if top != "free":
        m.fix(b, ["rx"])
    m.add_load(b, fy=H, fz=-alpha * P_CR)
    s = m.solve(geometric=True)
    return float(s.displacement(b)[0]), float(abs(s.reactions()[a, 2]))


@pytest.mark.parametrize("top", list(PRINTED))
@pytest.mark.parametrize("alpha", [0.0, 0.5, 0.67])
def test_aisc_benchmark_cantilever_to_its_printed_digits_and_its_closed_form(top, alpha):
    tip, moment = cantilever(top, alpha)
    exact_tip, exact_moment = closed_form(top, alpha)
    assert tip == pytest.approx(exact_tip, rel=1e-6) and moment == pytest.approx(exact_moment, rel=1e-6)
    printed_tip, printed_moment = PRINTED[top][alpha]
    assert round(tip, 4) == printed_tip and round(moment, 2) == pytest.approx(printed_moment, abs=1e-9)


def test_aisc_benchmark_mesh_convergence_to_1e5_and_beyond():
    exact = closed_form("free", 0.67)[0]
    errors = [abs(cantilever("free", 0.67, n)[0] / exact - 1) for n in (4, 8, 16)]
    assert errors[2] < 1e-5 * 0.1
    assert errors[0] / errors[1] > 12 and errors[1] / errors[2] > 12


def test_the_end_forces_of_a_second_order_solve_balance_the_deformed_frame():
    """The base moment is H L + P Delta: the moment of the loads about the base in the deformed
    position, read from the end forces of the element at the base."""
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_member(a, b, Section(E=E, A=14.1, I=I), n_elements=8)
    m.fix(a)
    m.add_load(b, fy=H, fz=-0.5 * P_CR)
    s = m.solve(geometric=True)
    delta = s.displacement(b)[0]
    assert abs(s.end_forces[0, 0, 2]) == pytest.approx(H * L + 0.5 * P_CR * delta, rel=1e-9)
    assert abs(m.solve().end_forces[0, 0, 2]) == pytest.approx(H * L, rel=1e-12)   # the linear solve: H L only


def test_a_load_beyond_the_buckling_load_is_refused_by_case():
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, L)
    m.add_member(a, b, Section(E=E, A=14.1, I=I), n_elements=4)
    m.fix(a)
    m.add_load(b, fy=H, fz=-0.5 * P_CR)
    m.add_load(b, fy=H, fz=-1.2 * P_CR, case=1)
    with pytest.raises(SolveError, match="load case 1 is at or beyond a buckling load"):
        m.solve(geometric=True)
    with pytest.raises(ModelError, match="tol must be a number"):
        m.solve(geometric=True, tol=2.0)


def test_tension_stiffens_a_taut_spring_chord_by_n_over_l():
    """A vertical spring of length L pulled by T, its top held sideways by a ground spring k and
    pushed by H: u = H / (k + T / L) (hand calculation; the spring's force is T exactly)."""
    k, T, Hs, Ls = 2.0e3, 5.0e4, 3.0, 1.5
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(0.0, Ls)
    m.fix(a)
    m.fix(b, ["rx"])
    m.add_spring(a, b, 1e8, direction=(0.0, 1.0))
    m.add_ground_spring(b, k, direction=(1.0, 0.0))
    m.add_load(b, fy=Hs, fz=T)
    s = m.solve(geometric=True)
    assert s.displacement(b)[0] == pytest.approx(Hs / (k + T / Ls), rel=1e-12)
    assert m.solve().displacement(b)[0] == pytest.approx(Hs / k, rel=1e-12)


def test_the_space_solver_gives_the_plane_second_order_solution():
    """The AISC cantilever in space (bending about local z in the plane x = 0): the plane
    solver's tip and base moment to 1e-10."""
    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(0.0, 0.0, L)
    m.add_member(a, b, SpaceSection(E=E, G=11300.0, A=14.1, Iy=2 * I, Iz=I, J=1.0), n_elements=16, vecxz=(1.0, 0.0, 0.0))
    m.fix(a)
    m.add_load(b, fy=H, fz=-0.67 * P_CR)
    s = m.solve(geometric=True)
    tip, moment = cantilever("free", 0.67)
    assert s.displacement(b)[1] == pytest.approx(tip, rel=1e-10)
    assert abs(s.reactions()[a, 3]) == pytest.approx(moment, rel=1e-10)
    assert s.iterations.tolist() == [m.solve(geometric=True).iterations[0]]


def test_the_iteration_stops_at_its_fixed_point_in_a_frame_whose_axial_forces_move():
    """A fixed-base portal frame pushed sideways and loaded down: the second-order moments move
    the columns' axial forces, so the iteration takes several solves; at its end u solves
    (K + K_G(N(u))) u = f with N recomputed from u itself (the definition of the solve)."""
    from fem.assembly import stiffness_matrix
    from fem.geometric import axial_forces, geometric_matrix

    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(4.0, 0.0)
    c, d = m.add_node(0.0, 3.0), m.add_node(4.0, 3.0)
    for i, j, n in ((a, c, 6), (b, d, 6), (c, d, 6)):
        m.add_member(i, j, Section(E=2e11, A=2e-3, I=8e-6), n_elements=n)
    m.fix(a)
    m.fix(b)
    m.add_load(c, fy=2e4, fz=-8e5)
    m.add_load(d, fz=-8e5)
    s = m.solve(geometric=True, tol=1e-13)
    assert s.iterations[0] >= 3
    N, N_springs = axial_forces(s, 0)
    K_G, _ = geometric_matrix(m, s.beams, N, N_springs)
    K, _, _ = stiffness_matrix(m)
    free = np.setdiff1d(np.arange(m.n_dof), [0, 1, 2, 3, 4, 5])     # nodes a and b are clamped
    u = s.u[0].ravel()
    residual = ((K + K_G) @ u - s.loads[:, 0])[free]
    assert np.abs(residual).max() <= 1e-9 * np.abs(s.loads).max()
    linear = m.solve()
    assert s.displacement(c)[0] > 1.05 * linear.displacement(c)[0]        # the sway amplified
