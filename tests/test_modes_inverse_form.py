"""Natural frequencies stay exact as an inertia goes to zero, and memory stays linear in the mesh.

The audit (issue 20): a platform of J = 1e-16 kg m^2 gave 0 and 1321 Hz in the analytic model
where the exact answer is 1181 and 1498 Hz, the FE model silently returned 2 of the 3 modes
asked, and the report said the two agreed; a point mass on a rigid-link slave over massless
beams raised numpy's LinAlgError; --modes held dense matrices (3.5 GB at 2000 elements per bar).
Both models now solve the inverse form K^-1 M (mu = 1 / omega^2), the FE one sparse for large
models.  Expected values: J -> 0 condenses the rotation statically (by hand: the translations
then have the stiffness (C_tt)^-1, the Schur complement of K; a tip mass on a cantilever
3 E I / L^3 across, E A / L along); the Euler-Bernoulli cantilever beta_1 L = 1.8751.
"""
from __future__ import annotations

import json
import math
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from compare.__main__ import main
from compare.studies.dynamics import Masses, analytic_frequencies
from fem import FrameModel, ModelError, Section

E, A, I, L = 2.1e11, 1e-4, 1e-8, 0.5
CASES = Path(__file__).resolve().parents[1] / "cases"


def cantilever_with(mass: float, J: float, offset: float = 0.0) -> FrameModel:
    """A massless cantilever along y; the point mass at its tip, or on a rigid link ``offset``
    beyond it."""
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(L, 0.0)
    m.add_beam(a, b, Section(E=E, A=A, I=I))
    m.fix(a)
    if offset:
        body = m.add_node(L + offset, 0.0)
        m.rigid_link(b, body)
        b = body
    m.add_mass(b, mass, J)
    return m


def test_point_mass_on_a_rigid_link_slave_by_hand():
    """m at d beyond the tip, J = 0: transverse omega^2 = E I / (m (L^3/3 + d L^2 + d^2 L)) (the
    tip's deflection and rotation under a force at the body: unit-load method), axial E A / (m L);
    the third direction has no inertia -- refused by name, not LinAlgError."""
    mass, d = 5.0, 0.2
    model = cantilever_with(mass, 0.0, d)
    expected = sorted([E * I / (mass * (L**3 / 3 + d * L**2 + d * d * L)), E * A / (mass * L)])
    assert model.modal(2).omega ** 2 == pytest.approx(expected, rel=1e-12)
    with pytest.raises(ModelError, match=r"2 of the 3 modes asked: 1 mode\(s\) have an inertia below"):
        model.modal(3)


@pytest.mark.parametrize("J", [1e-16, 1e-30])
def test_tiny_tip_inertia_gives_the_condensed_limit_and_says_what_is_missing(J):
    mass = 5.0
    modal = cantilever_with(mass, J).modal(3, clip=True)
    assert modal.omega**2 == pytest.approx(sorted([3 * E * I / (mass * L**3), E * A / (mass * L)]), rel=1e-12)
    assert modal.requested == 3 and modal.note.startswith("2 of the 3 modes asked")
    with pytest.raises(ModelError, match="2 of the 3 modes asked"):
        cantilever_with(mass, J).modal(3)


def test_analytic_rigid_platform_with_a_tiny_inertia():
    """K of a stiff platform (N/m, N/rad), m = 20 kg, J = 1e-16: the two finite frequencies are
    sqrt(eig((C_tt)^-1) / m) / 2 pi, the third is beyond resolution (NaN, not 0 Hz)."""
    K = np.array([[[3.1e8, 0.4e8, 2.0e6], [0.4e8, 1.7e8, -3.0e6], [2.0e6, -3.0e6, 9.0e5]]])
    C_tt = np.linalg.inv(K[0])[:2, :2]
    expected = np.sqrt(np.linalg.eigvalsh(np.linalg.inv(C_tt)) / 20.0) / (2 * math.pi)
    f = analytic_frequencies(K, Masses(platform=(20.0, 1e-16)), np.zeros(1))[0]
    assert f[:2] == pytest.approx(expected, rel=1e-12) and np.isnan(f[2])
    f = analytic_frequencies(K, Masses(platform=(20.0, 0.3)), np.zeros(1))[0]   # a real J: three modes
    M = np.diag([20.0, 20.0, 0.3])
    assert f == pytest.approx(np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K[0])).real)) / (2 * math.pi),
                              rel=1e-12)


def test_the_cli_says_when_fewer_modes_than_asked(tmp_path, capsys):
    """cases/modes.yaml with only a platform of J = 1e-16 (massless legs): both models give the
    limit of the condensed rotation, from the case's own C; the missing mode is said on stderr,
    in the report and in the JSON."""
    text = (CASES / "modes.yaml").read_text()
    path = tmp_path / "tiny_J.yaml"
    path.write_text(text[:text.index("masses:")] + "masses:\n  platform: {m: 20.0, J: 1.0e-16}\n")
    assert main([str(path), "--modes", "3", "--format", "json"]) == 0
    out, err = capsys.readouterr()
    assert "note: --modes 3: the FE model gives 2 of the 3 modes asked" in err
    report = json.loads(out)
    modes = report["modes"]
    C = np.array(report["models"]["analytic"]["compliance"], dtype=float)
    assert modes["requested"] == 3 and len(modes["fem"]) == 2 and modes["analytic"][2] is None
    assert "2 of the 3 modes asked" in modes["fem_note"] and "2 of the 3 modes asked" in modes["note"]
    assert modes["fem"] == pytest.approx(modes["analytic"][:2], rel=1e-9)
    assert modes["fem"] == pytest.approx([1180.96, 1497.80], abs=0.01)  # the exact answer
    limit = np.sqrt(np.linalg.eigvalsh(np.linalg.inv(C[:2, :2])) / 20.0) / (2 * math.pi)
    assert modes["fem"] == pytest.approx(limit, rel=1e-6)  # C as printed in the JSON (its digits)


def test_modal_memory_is_linear_in_the_mesh():
    """A cantilever of 3000 elements (9000 DOFs): the sparse shift-invert solve holds no dense
    matrix (one would be 650 MB); the first frequency beta_1 L = 1.8751 (to the rounding of a
    stiffness whose condition number grows as n^4: the former dense path was off by 3e-3 at 1000
    elements)."""
    rho, n = 7850.0, 3000
    m = FrameModel()
    a, b = m.add_node(0.0, 0.0), m.add_node(2.0, 0.0)
    m.add_member(a, b, Section(E=2e11, A=1e-3, I=1e-6, rho=rho), n)
    m.fix(a)
    tracemalloc.start()
    try:
        modal = m.modal(2)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 60e6, peak
    expected = 1.8751040687**2 / (2 * math.pi * 4.0) * math.sqrt(2e11 * 1e-6 / (rho * 1e-3))
    assert modal.frequencies[0] == pytest.approx(expected, rel=1e-5)  # rounding ~ eps (n^2)^2 at this mesh
