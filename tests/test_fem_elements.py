"""Element-level invariants of the frame solver (symmetry, rigid-body modes, textbook matrices)."""
from __future__ import annotations

import numpy as np
import pytest

from fem.elements import beam_stiffness_global, beam_stiffness_local, geometry, rotation, spring_stiffness
from fem.sections import Section, flexibility_integrals


def element(section: Section, L: float = 1.3, angle: float = 0.4, taper: str = "exact"):
    flex = flexibility_integrals(section, np.array([0.0]), np.array([1.0]), np.array([L]), taper)
    R = rotation(np.array([[np.cos(angle), np.sin(angle)]]))
    return beam_stiffness_global(R, beam_stiffness_local(np.array([L]), flex))[0]


TAPERED = Section(E=210e9, A=(4e-3, 1e-3), I=(3e-6, 0.5e-6))


def test_prismatic_element_is_the_textbook_matrix():
    """Przemieniecki (1968), Eq. 5.28 / any FE text: EA/L, 12EI/L^3, 6EI/L^2, 4EI/L, 2EI/L."""
    E, A, I, L = 200e9, 2e-3, 4e-6, 1.5
    K = element(Section(E, A, I), L=L, angle=0.0)
    a, b, c, d, e = E * A / L, 12 * E * I / L**3, 6 * E * I / L**2, 4 * E * I / L, 2 * E * I / L
    ref = np.array([
        [a, 0, 0, -a, 0, 0], [0, b, c, 0, -b, c], [0, c, d, 0, -c, e],
        [-a, 0, 0, a, 0, 0], [0, -b, -c, 0, b, -c], [0, c, e, 0, -c, d],
    ])
    np.testing.assert_allclose(K, ref, rtol=1e-12, atol=1e-6 * a)


@pytest.mark.parametrize("taper", ["exact", "stepped"])
def test_element_symmetric_with_three_rigid_body_modes(taper):
    K = element(TAPERED, taper=taper)
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-9 * np.abs(K).max())
    w = np.linalg.eigvalsh(K)
    assert np.sum(np.abs(w) < 1e-9 * w.max()) == 3
    y0, z0, y1, z1 = 0.0, 0.0, 1.3 * np.cos(0.4), 1.3 * np.sin(0.4)
    modes = np.array([[1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0], [-z0, y0, 1, -z1, y1, 1]], dtype=float)
    np.testing.assert_allclose(K @ modes.T, 0.0, atol=1e-7 * np.abs(K).max())


def test_zero_taper_equals_prismatic_element():
    uniform = element(Section(210e9, (2e-3, 2e-3), (1e-6, 1e-6)))
    prismatic = element(Section(210e9, 2e-3, 1e-6))
    callable_law = element(Section(210e9, lambda xi: 2e-3 + 0 * xi, lambda xi: 1e-6 + 0 * xi))
    np.testing.assert_allclose(uniform, prismatic, rtol=1e-13)
    np.testing.assert_allclose(callable_law, prismatic, rtol=1e-12, atol=1e-3)


def test_linear_and_callable_laws_agree():
    """The closed-form axial integral (linear A) equals Gauss-Legendre on the same law as a callable."""
    law = Section(210e9, lambda xi: 4e-3 + (1e-3 - 4e-3) * xi, lambda xi: 3e-6 + (0.5e-6 - 3e-6) * xi)
    np.testing.assert_allclose(element(law), element(TAPERED), rtol=1e-11)


def test_spring_matrix_along_direction():
    d = np.array([[0.6, 0.8]])
    K = spring_stiffness(np.array([5.0]), d)[0]
    u = np.array([0.0, 0.0, 0.0, 0.6, 0.8, 0.3])  # unit stretch along d, a rotation that does nothing
    assert 0.5 * u @ K @ u == pytest.approx(2.5)
    np.testing.assert_allclose(K, K.T)


def test_geometry_lengths_and_directions():
    L, d = geometry(np.array([[0.0, 0.0]]), np.array([[3.0, 4.0]]))
    assert L[0] == 5.0 and d[0].tolist() == [0.6, 0.8]
