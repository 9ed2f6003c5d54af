"""Natural frequencies of space frames against closed forms.

Sources: Blevins, *Formulas for Natural Frequency and Mode Shape*, Table 8-1 (a clamped-free
beam: f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)), beta L = 1.87510407, 4.69409113)
and Table 8-19 / Timoshenko, *Vibration Problems in Engineering* (a clamped-free shaft in
torsion: f_n = (2 n - 1) sqrt(G J / (rho Ip)) / (4 L), Ip the polar moment); a point mass on a
massless spring: f = sqrt(k / m) / (2 pi), k the static stiffness with the massless DOFs free
(3 E I / L^3 for a cantilever's tip, G J / L in torsion).
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import ModelError, SpaceFrameModel, SpaceSection

E, G, RHO, A, IY, IZ, J, L = 2e11, 8e10, 7850.0, 1e-3, 2e-7, 8e-8, 1e-9, 1.0


def cantilever(section, n):
    """Along an inclined axis (so every mode mixes the global DOFs)."""
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(*(L * axis))
    m.add_member(root, tip, section, n, vecxz=(0.0, 0.0, 1.0))
    m.fix(root)
    return m, tip


def test_cantilever_bending_in_both_planes_and_torsion():
    """The two bending families (Iz in the x-y plane, Iy in x-z) and the torsional family, 40
    consistent elements: bending to 1e-6 (Hermite elements converge as h^4), the first torsion
    mode to 1e-4 (linear twist: (k h)^2 / 24 = 6e-5)."""
    m, _ = cantilever(SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, rho=RHO), 40)
    f = m.modal(6).frequencies
    bend = lambda bl, I: bl**2 / (2 * np.pi * L**2) * np.sqrt(E * I / (RHO * A))
    torsion = np.sqrt(G * J / (RHO * (IY + IZ))) / (4 * L)
    for expected, rel in ((bend(1.87510407, IZ), 1e-6), (bend(1.87510407, IY), 1e-6), (torsion, 1e-4),
                          (bend(4.69409113, IZ), 1e-6)):
        assert np.min(np.abs(f / expected - 1)) < rel, (expected, f)


def test_lumped_mass_carries_the_twist_too():
    """Lumped: the lever rule on the translations and on the torsional inertia, so the first
    torsional frequency still appears (to 2e-4 with 40 elements; measured 6.4e-5)."""
    m, _ = cantilever(SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, rho=RHO), 40)
    f = m.modal(3, mass="lumped").frequencies
    torsion = np.sqrt(G * J / (RHO * (IY + IZ))) / (4 * L)
    assert np.min(np.abs(f / torsion - 1)) < 2e-4


def test_point_mass_on_a_massless_cantilever_exactly():
    """A massless cantilever (no rho) with a tip mass m and inertia Jxx about the member's axis
    (local = global here): f = sqrt(k / m) / (2 pi) for k = E A / L, 3 E Iz / L^3, 3 E Iy / L^3,
    and sqrt(G J / (L Jxx)) / (2 pi) -- the tip's bending rotations carry no mass and are
    condensed; effective masses m along y and z."""
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(L, 0, 0)
    m.add_member(root, tip, SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J), 3, vecxz=(0, 0, 1))
    m.fix(root)
    mass, Jxx = 5.0, 0.02
    m.add_mass(tip, mass, J=(Jxx, 0.0, 0.0))
    sol = m.modal(4)
    k = np.array([3 * E * IZ / L**3, 3 * E * IY / L**3, G * J / L, E * A / L])
    inertia = np.array([mass, mass, Jxx, mass])
    expected = np.sort(np.sqrt(k / inertia) / (2 * np.pi))
    assert sol.frequencies == pytest.approx(expected, rel=1e-10)
    assert sol.effective_mass[:, :3].sum(axis=0) == pytest.approx([mass, mass, mass], rel=1e-10)
    with pytest.raises(ModelError, match="4 DOFs carry mass"):
        m.modal(5)


def test_modal_misuse_is_named():
    m, tip = cantilever(SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J), 2)
    with pytest.raises(ModelError, match="the model has no mass"):
        m.modal(2)
    with pytest.raises(ModelError, match="J must be symmetric positive semi-definite"):
        m.add_mass(tip, 1.0, J=[[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    with pytest.raises(ModelError, match="add_mass: m must be >= 0"):
        m.add_mass(tip, -1.0)
    with pytest.raises(ModelError, match="mass must be 'consistent' or 'lumped'"):
        m.modal(2, mass="diagonal")
