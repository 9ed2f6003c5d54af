"""Buckling of the machines' legs under the case's wrench (issue 25): the analytic Euler loads of
pinned bars with their taper (analytic.euler) and the FE's whole-frame linearized buckling."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.euler import euler_load, linear_law, square_law

BESSEL_ROOT = 14.5112495395319728428303947908
"""p = P L^2 / (E I0) of a pinned column with I = I0 (1 + x / L): the first root of
J_1(2 sqrt(p)) Y_1(2 sqrt(2 p)) - J_1(2 sqrt(2 p)) Y_1(2 sqrt(p)) (Timoshenko & Gere, Theory of
Elastic Stability, 1961, ch. 2; evaluated with mpmath at 40 digits in tests/test_fem_buckling_taper.py)."""


def test_euler_load_of_a_linearly_tapered_column_is_the_bessel_root():
    E, I0, L = 2.0e11, 3.0e-9, 0.8
    P = euler_load(E, linear_law(I0, 2 * I0), L)
    assert P * L**2 / (E * I0) == pytest.approx(BESSEL_ROOT, rel=1e-10)
    assert euler_load(E, linear_law(2 * I0, I0), L) == pytest.approx(P, rel=1e-10)  # reversed: the same column


def test_euler_load_of_a_uniform_bar_and_of_parallel_bars():
    """pi^2 E I / L^2 (Euler); count bars buckle together at count times one."""
    E, I, L = 7.0e10, 5.0e-9, 0.45
    assert euler_load(E, linear_law(I, I), L) == pytest.approx(np.pi**2 * E * I / L**2, rel=1e-14)
    assert euler_load(E, linear_law(I, 1.5 * I), L, count=2) == pytest.approx(
        2 * euler_load(E, linear_law(I, 1.5 * I), L), rel=1e-12)


def test_euler_load_of_a_square_bar_lies_between_its_end_sections():
    """Sturm comparison: between the uniform bars of the smallest and the largest section, and
    below the linear law through the end values of A^2 / 12 (the square of a linear law lies
    under its chord)."""
    E, L, a0, a1 = 2.0e11, 0.6, 2e-4, 4e-4
    P = euler_load(E, square_law(a0, a1), L)
    low, high = (np.pi**2 * E * a * a / 12 / L**2 for a in (a0, a1))
    assert low < P < high
    assert P < euler_load(E, linear_law(a0 * a0 / 12, a1 * a1 / 12), L)


def test_fe_frame_buckles_at_the_first_legs_euler_load_on_a_stiff_planar_machine():
    """The 3-PRR case: its most compressed bar buckles first; the FE's whole-frame factor (its
    bars meshed, every member's K_G) matches that leg's Euler factor to the mesh error and the
    elastic restraint of the bar's ends (measured 3.3e-5)."""
    from analytic.planar import analyze_machine
    from analytic.planar.loaded import bar_buckling_loads, buckling_factors
    from compare.casefiles.case import parse_case, read_document
    from compare.models.loaded_fem import machine_buckling_factor
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "cases" / "machines" / "3prr.yaml"
    case = parse_case(read_document(path).data, path)
    an = analyze_machine(case.machine, case.pose, case.wrench, case.branch)
    factors = buckling_factors(bar_buckling_loads(case.machine), an.joint_forces)[0]
    first = int(np.nanargmin(factors))
    assert an.joint_forces[0, first] == an.joint_forces[0].min()  # the same bars: the most compressed
    fe = machine_buckling_factor(case.machine, an.config, case.wrench, case.fem)
    assert fe == pytest.approx(factors[first], rel=1e-3)
