"""Frame3DD's example B (the pyramid frame) with shear and geometric stiffness on, load case 1,
against Frame3DD's printed output.

Source: Frame3DD (H. P. Gavin), ``examples/exB.3dd`` and ``examples/exB.out`` (github
hpgavin/frame3dd, Frame3DD 20140514+; the same numbers are WISDEM/pyFrame3DD's
``test/test_frame.py::FrameTestEXB``): four legs from the corners (+-1200, +-900, 0) mm to the
apex (0, 0, 1000) mm, A = 36 mm^2, Asy = Asz = 20 mm^2, J = 1000 mm^4, Iy = Iz = 492 mm^4,
E = 200000 MPa, G = 79300 MPa, rho = 7.85e-9 t/mm^3, clamped feet; case 1: self-weight
(g = -9806.33 mm/s^2 along z) and (100, -200, -100) N at the apex.  Frame3DD's "geometric
stiffness on" iterates (K + K_G(N)) u = f to a fixed point (its quasi-Newton loop on the
equilibrium error ||f - K(u) u|| / ||f||, main.c), the second-order solve of
:mod:`fem.second_order`.

The apex displacement and rotation agree to all printed digits (6 decimals, mm and rad), where
the linear solve does not (Y-dsp -0.050228, X-rot 0.000036, Y-rot 0.000008), and so do the legs'
axial end forces (3 decimals, N).  The bending moments agree to 3e-3 N mm (6 significant digits):
Frame3DD assembles each element's K_G from its axial force at end i with the self-weight's
fixed-end share (we take the mean of both ends, which that share leaves out) and recovers the end
forces with the elastic axial force -- its moments move by those few 1e-3 N mm.

(Issue 25 quotes apex 0.141295, -0.502425, -0.203476 mm and leg forces 1076.909 C, 1828.163 C,
175.354 T, 926.609 T for example B: no version of exB in Frame3DD's history or in pyFrame3DD
prints them; the shipped example's case 1 is checked here.)
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import SpaceFrameModel, SpaceSection

APEX = [0.014127, -0.050229, -0.022374, 0.000037, 0.000009, 0.000000]
LEG_AXIAL = [(113.543, -110.772), (185.886, -188.657), (-14.410, 11.639), (-86.753, 89.524)]
"""Nx at the element's first and second node (Frame3DD's local end forces, c = compression)."""
LEG_MOMENTS = [(-627.689, 6.040), (-620.114, -2.774), (-622.621, -4.568), (-629.366, 4.619)]
"""Myy, Mzz at each element's first node."""


def example_b() -> SpaceFrameModel:
    m = SpaceFrameModel()
    for p in [(0, 0, 1000), (-1200, -900, 0), (1200, -900, 0), (1200, 900, 0), (-1200, 900, 0)]:
        m.add_node(*p)
    leg = SpaceSection(E=200000.0, G=79300.0, A=36.0, Iy=492.0, Iz=492.0, J=1000.0, Asy=20.0, Asz=20.0, rho=7.85e-9)
    for i, j in [(1, 0), (0, 2), (0, 3), (4, 0)]:   # Frame3DD's elements 1-4 (nodes numbered from 0 here)
        m.add_beam(i, j, leg)
    for n in (1, 2, 3, 4):
        m.fix(n)
    m.add_load(0, fx=100.0, fy=-200.0, fz=-100.0)
    m.add_gravity((0.0, 0.0, -9806.33), case=0)
    return m


def test_example_b_apex_to_frame3dds_printed_digits_with_geometric_stiffness():
    m = example_b()
    second = m.solve(geometric=True)
    assert np.round(second.u[0, 0], 6).tolist() == pytest.approx(APEX, abs=1e-12)
    linear = np.round(m.solve().u[0, 0], 6)
    assert linear[1] != APEX[1] and linear[3] != APEX[3]     # without K_G the printed digits differ


def test_example_b_leg_forces_to_frame3dds_printed_digits():
    q = example_b().solve(geometric=True).end_forces[0]
    assert np.round(q[:, [0, 6]], 3) == pytest.approx(np.array(LEG_AXIAL), abs=1e-9)
    assert q[:, [4, 5]] == pytest.approx(np.array(LEG_MOMENTS), abs=3e-3)
