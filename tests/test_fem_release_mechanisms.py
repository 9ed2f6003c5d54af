"""A mechanism made of end releases is refused whatever the bar's orientation.

The audit (issue 20): a bar released at both ends off a wall under 1 N moved 2.3e10 m, two
collinear pin-jointed bars under 1 kN at the hinge 1.4e12 m, a near-vertical one a plausible
1.4e-6 m -- all at exit 0, while the same bars turned 0.1 rad were refused.  The condensed
bending block K_ff - K_fr K_rr^-1 K_rf of a released element kept ~1e-16 of the bending
stiffness as rounding in its null directions; on an axis-aligned bar that rounding was the whole
diagonal of the free DOF, and the pivot test read it as stiffness.  A bar on a pin a little off
an axis (1e-8 .. 1e-4 rad) fooled the unpivoted elimination itself: a small early pivot
multiplied the rounding of the last one; such eliminations are confirmed by the balanced
model's eigenvalues.  Expected verdicts are those
of statics (a bar pinned at both ends carries no transverse load; three collinear hinges are a
mechanism); expected numbers are textbook closed forms.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, MechanismError, Section
from fem.elements import beam_stiffness_local, condense_released

ANGLES = [0.0, 1e-8, -1e-8, np.pi / 2, np.pi / 2 + 1e-8, np.pi / 2 - 1e-8, np.pi, 0.3]
# sections and lengths of the audit's kind; with the old condensation most of them gave a
# spurious stiffness at some angle
SECTIONS = [(1.0, Section(E=2.1e11, A=1e-4, I=1e-9)),
            *[(float(10 ** r[0]), Section(E=float(10 ** r[1]), A=float(10 ** r[2]), I=float(10 ** r[3])))
              for r in np.random.default_rng(7).uniform([-2, 9, -6, -12], [1, 12, -2, -6], (2, 4))]]


def released_bar(angle: float, L: float, section: Section) -> FrameModel:
    """A bar off a clamped wall node, released at both ends, 1 N across it at its tip."""
    m = FrameModel()
    d = np.array([np.cos(angle), np.sin(angle)])
    a, b = m.add_node(0.0, 0.0), m.add_node(*(L * d))
    m.add_beam(a, b, section)
    m.release(0, "i")
    m.release(0, "j")
    m.fix(a)
    m.add_load(b, fy=-d[1], fz=d[0])
    return m


def pin_jointed_pair(angle: float, L: float, section: Section) -> FrameModel:
    """Two collinear bars pinned to the ground at their far ends and to each other, 1 kN across
    them at the hinge (released at every end)."""
    m = FrameModel()
    d = np.array([np.cos(angle), np.sin(angle)])
    a, b, c = m.add_node(0.0, 0.0), m.add_node(*(L * d)), m.add_node(*(2 * L * d))
    m.add_beam(a, b, section)
    m.add_beam(b, c, section)
    for beam in (0, 1):
        m.release(beam, "i")
        m.release(beam, "j")
    m.fix(a, ("uy", "uz"))
    m.fix(c, ("uy", "uz"))
    m.add_load(b, fy=-1000.0 * d[1], fz=1000.0 * d[0])
    return m


def pinned_bar(angle: float, L: float, section: Section, end: str = "j") -> FrameModel:
    """A bar on a pin (its rotation free), released at one end: it turns about the pin freely."""
    m = FrameModel()
    d = np.array([np.cos(angle), np.sin(angle)])
    a, b = m.add_node(0.0, 0.0), m.add_node(*(L * d))
    m.add_beam(a, b, section)
    m.release(0, end)
    m.fix(a, ("uy", "uz"))
    m.add_load(b, fy=-d[1], fz=d[0])
    return m


def pinned_bar_i(angle: float, L: float, section: Section) -> FrameModel:
    return pinned_bar(angle, L, section, "i")


@pytest.mark.parametrize("angle", ANGLES + [1e-6, 1e-4, np.pi / 2 + 1e-5])
@pytest.mark.parametrize("build", [released_bar, pin_jointed_pair, pinned_bar, pinned_bar_i])
def test_release_mechanisms_are_refused_at_any_orientation(build, angle):
    """Refused as a mechanism naming the free node's translation(s), never solved."""
    for L, section in SECTIONS:
        with pytest.raises(MechanismError, match=r"mechanism.*node [01] (u[yz]|rx)") as info:
            build(angle, L, section).solve()
        free = {(n, dof) for n, dof in info.value.free}
        assert free & {(1, "uy"), (1, "uz")}, free


def test_condensed_released_elements_have_their_exact_rank():
    """One end released: a rank-1 bending block, 3 E I / L^3 [1, L, -1; ...] (prismatic: the
    propped cantilever); both ends: bending block exactly zero (only EA / L is left)."""
    L, EA, EI = 0.7, 3.0e7, 4.0e2
    flex = np.array([[L / EA], [L / EI], [L**2 / (2 * EI)], [L**3 / (3 * EI)]])
    K = np.repeat(beam_stiffness_local(np.array([L]), flex), 3, axis=0)
    Kc, _ = condense_released(K, np.array([1, 2, 3]))
    bend = np.ix_([1, 2, 4, 5], [1, 2, 4, 5])
    k = 3 * EI / L**3
    assert np.allclose(Kc[1][bend], k * np.array([[1, L, -1, 0], [L, L * L, -L, 0], [-1, -L, 1, 0], [0, 0, 0, 0]]),
                       rtol=1e-13, atol=0)
    assert np.allclose(Kc[0][bend], k * np.array([[1, 0, -1, L], [0, 0, 0, 0], [-1, 0, 1, -L], [L, 0, -L, L * L]]),
                       rtol=1e-13, atol=0)
    assert np.all(Kc[2][bend] == 0.0) and Kc[2][0, 0] == pytest.approx(EA / L, rel=1e-15)
    assert np.linalg.matrix_rank(Kc[1][bend]) == 1


@pytest.mark.parametrize("angle", [0.0, np.pi / 2, 1e-8, 0.7])
def test_simply_supported_beam_of_releases_matches_the_closed_form(angle):
    """A beam clamped at both supports but released there (so simply supported), two elements,
    P at mid-span: w = P L^3 / (48 E I), end rotation P L^2 / (16 E I) (Roark, Table 8.1)."""
    E, A, I, L, P = 2.1e11, 1e-4, 1e-9, 1.2, 50.0
    m = FrameModel()
    d = np.array([np.cos(angle), np.sin(angle)])
    n = np.array([-d[1], d[0]])
    a, b, c = m.add_node(0, 0), m.add_node(*(0.5 * L * d)), m.add_node(*(L * d))
    s = Section(E=E, A=A, I=I)
    m.add_beam(a, b, s)
    m.add_beam(b, c, s)
    m.release(0, "i")
    m.release(1, "j")
    m.fix(a)
    m.fix(c)
    m.add_load(b, *(-P * n))
    sol = m.solve()
    assert sol.displacement(b)[:2] @ n == pytest.approx(-P * L**3 / (48 * E * I), rel=1e-10)
    assert sol.element_local_displacements[0, 0, 2] == pytest.approx(-P * L**2 / (16 * E * I), rel=1e-10)


@pytest.mark.parametrize("angle", [0.0, np.pi / 2, 1e-8, 0.4])
def test_three_hinged_arch_of_releases_at_any_orientation(angle):
    """A three-hinged arch (span 2 m, rise 0.5 m) of clamped beams released at the supports and
    the crown, turned by ``angle`` with its load: thrust H = P L / (4 h) (statics)."""
    P, span, rise = 100.0, 2.0, 0.5
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, -s], [s, c]])
    m = FrameModel()
    left, top, right = (m.add_node(*(R @ p)) for p in ([0.0, 0.0], [span / 2, rise], [span, 0.0]))
    sec = Section(E=2.1e11, A=1e-3, I=1e-7)
    m.add_beam(left, top, sec)
    m.add_beam(top, right, sec)
    for beam in (0, 1):
        m.release(beam, "i")
        m.release(beam, "j")
    m.fix(left, name="left")
    m.fix(right, name="right")
    m.add_load(top, *(R @ [0.0, -P]))
    force = m.solve().constraint_force("left")[:2]
    assert R[:, 0] @ force == pytest.approx(P * span / (4 * rise), rel=1e-9)
