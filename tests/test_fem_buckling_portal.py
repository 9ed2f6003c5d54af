"""Sway buckling of a portal frame with hinged bases against its closed form.

Two columns (height h, E I_c) hinged at their bases, joined rigidly at their tops by a beam
(span b, E I_b), each column loaded by P at its top.  In the sway mode both columns lean alike
and the beam bends antisymmetrically, so it holds each column top by a rotational spring
C = 6 E I_b / b; no horizontal reaction acts at the bases, so a column's moment is E I_c w'' =
-P w with w(0) = 0: w = A sin(kx), k^2 = P / (E I_c), and the top's moment balance P sin(kh) =
C k cos(kh) gives kh tan(kh) = 6 (I_b / b) (h / I_c) (Timoshenko & Gere, *Theory of Elastic
Stability*, 2nd ed., 1961, ch. 2, buckling of frames: the frame with hinged supports).  The symmetric (non-sway)
mode lies higher.  The closed form takes the members inextensible: the FE gives them A = 5 m^2
(with A = 5e-3 the columns' axial strain under the beam's shear lowers the load by 1.7e-3).  FE: 8
elements per column, 4 in the beam (1e-6 above the closed form; the error falls as h^4).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from fem import FrameModel, Section

E, h, b = 2.0e11, 3.0, 4.0
I_c, I_b = 2.0e-5, 3.0e-5
P = 1.0e5


def sway_load() -> float:
    ratio = 6 * (I_b / b) * (h / I_c)
    kh = brentq(lambda x: x * np.tan(x) - ratio, 1e-6, np.pi / 2 - 1e-12)
    return (kh / h) ** 2 * E * I_c


def portal(n_column: int, n_beam: int) -> FrameModel:
    m = FrameModel()
    a, b_ = m.add_node(0.0, 0.0), m.add_node(b, 0.0)
    c, d = m.add_node(0.0, h), m.add_node(b, h)
    m.add_member(a, c, Section(E=E, A=5.0, I=I_c), n_elements=n_column)
    m.add_member(b_, d, Section(E=E, A=5.0, I=I_c), n_elements=n_column)
    m.add_member(c, d, Section(E=E, A=5.0, I=I_b), n_elements=n_beam)
    m.fix(a, ["uy", "uz"])
    m.fix(b_, ["uy", "uz"])
    m.add_load(c, fz=-P)
    m.add_load(d, fz=-P)
    return m


def test_portal_frame_sways_at_the_closed_form_load():
    result = portal(8, 4).buckling(2)
    assert result.load_factors[0] * P == pytest.approx(sway_load(), rel=2e-6)
    sway = result.normalized()[0]
    c, d = 2, 3
    assert sway[c, 0] == pytest.approx(sway[d, 0], rel=1e-6)     # both tops move alike
    assert result.load_factors[1] > 2 * result.load_factors[0]


def test_portal_frame_converges_as_h4():
    exact = sway_load() / P
    errors = [portal(n, n).buckling(1).load_factors[0] / exact - 1 for n in (2, 4)]
    assert errors[0] > 0 and errors[0] / errors[1] > 12
