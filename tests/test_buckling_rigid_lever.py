"""The FE buckling factor of a machine's frame counts the rigid links' geometric stiffness: a
cantilever column of length L with a rigid extension of length a on top, loaded at the
extension's tip by a vertical force P that keeps its direction.  The closed form (Timoshenko &
Gere, Theory of Elastic Stability, sec. 2.3, the column with a rigid bar on its free end; derived
from EI w'' = P (delta + a theta - w)): tan(k L) = 1 / (k a), P_cr = k^2 EI.  Without the links'
term the frame would buckle at the bare cantilever's pi^2 EI / (4 L^2) -- 2.1 times too high here."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from compare.models.loaded_fem import frame_buckling_factor
from fem import FrameModel, Section, SpaceFrameModel, SpaceSection

L, A_EXT, E, I, P = 1.0, 0.5, 2.0e11, 1.0e-6, 1000.0


def closed_form_factor() -> float:
    k = brentq(lambda k: math.tan(k * L) - 1.0 / (k * A_EXT), 1e-6, math.pi / (2 * L) - 1e-9)
    return k * k * E * I / P


def test_plane_column_with_a_rigid_extension_buckles_at_the_closed_form_load():
    model = FrameModel()
    base, top, tip = model.add_node(0.0, 0.0), model.add_node(0.0, L), model.add_node(0.0, L + A_EXT)
    model.fix(base)
    model.add_member(base, top, Section(E=E, A=1e-2, I=I), n_elements=16)
    model.rigid_link(top, tip)
    factor = frame_buckling_factor(model, tip, np.array([0.0, -P, 0.0]))
    assert factor == pytest.approx(closed_form_factor(), rel=1e-5)
    assert factor < 0.5 * math.pi**2 * E * I / (4 * L * L) / P  # the bare cantilever's, 2.1x higher


def test_space_column_with_a_rigid_extension_buckles_at_the_closed_form_load():
    model = SpaceFrameModel()
    base, top, tip = model.add_node(0.0, 0.0, 0.0), model.add_node(0.0, 0.0, L), model.add_node(0.0, 0.0, L + A_EXT)
    model.fix(base)
    model.add_member(base, top, SpaceSection(E=E, G=8e10, A=1e-2, Iy=I, Iz=2 * I, J=1e-6), n_elements=16,
                     vecxz=(1.0, 0.0, 0.0))
    model.rigid_link(top, tip)
    factor = frame_buckling_factor(model, tip, np.array([0.0, 0.0, -P, 0.0, 0.0, 0.0]))
    assert factor == pytest.approx(closed_form_factor(), rel=1e-5)  # the weaker plane, I
