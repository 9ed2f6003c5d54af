"""The space VTK export read back with meshio: the deformed shape between the nodes is the exact
cubic of a prismatic Euler-Bernoulli cantilever (Timoshenko & Gere: under a tip force P,
v(s) = P s^2 (3 L - s) / (6 E I), the Hermite functions' own shape), the section orientation is
the element's local axes, and unknown stresses are absent or NaN, never 0."""
from __future__ import annotations

import numpy as np
import pytest

meshio = pytest.importorskip("meshio")

from fem import SpaceFrameModel, SpaceSection  # noqa: E402

E, G, A, IY, IZ, J, L = 2e11, 8e10, 1e-3, 3e-6, 1e-6, 2e-6, 2.0


def test_vtu_of_an_inclined_cantilever(tmp_path):
    axis = np.array([0.0, 0.6, 0.8])
    m = SpaceFrameModel()
    root, tip = m.add_node(0, 0, 0), m.add_node(*(L * axis))
    m.add_beam(root, tip, SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J), vecxz=(1.0, 0.0, 0.0))
    far, far2 = m.add_node(5, 5, 5), m.add_node(5, 5, 5)   # links apart from the beam: a bushing to the
    m.add_bushing(far, None, np.eye(6) * 1e3)                # ground, one between two nodes, a spring
    m.add_bushing(far, far2, np.eye(6))
    m.add_spring(far2, None, 1e3, direction=(1, 0, 0))
    m.fix(root)
    sol = m.solve()
    y, z = sol.beams.axes[0, 1], sol.beams.axes[0, 2]
    P = 500.0
    m.add_load(tip, *(P * y))
    sol = m.solve()
    path = sol.write_vtu(tmp_path / "frame.vtu", points_per_element=4, field_data={"case": "tip load"})
    mesh = meshio.read(path)
    u = mesh.point_data["displacement"]
    assert u[:4] == pytest.approx(sol.u[0][:, :3], abs=1e-15)   # the 4 nodes first
    s = 0.5 * L   # the middle of the 4-segment beam: its point 2, after the 4 nodes
    v = u[4 + 2] @ y
    assert v == pytest.approx(P * s**2 * (3 * L - s) / (6 * E * IZ), rel=1e-12)
    cell = {name: np.concatenate(blocks) for name, blocks in mesh.cell_data.items()}
    beams = cell["kind"] == 0
    assert beams.sum() == 4
    assert cell["local_y"][beams] == pytest.approx(np.tile(y, (4, 1)))
    assert cell["local_z"][beams] == pytest.approx(np.tile(z, (4, 1)))
    assert cell["Vy"][beams] == pytest.approx(np.full(4, P), rel=1e-12)
    assert "sigma_max" not in mesh.cell_data   # no section gives cy and cz
    kinds = np.concatenate(mesh.cell_data["kind"])
    ids = np.concatenate(mesh.cell_data["id"])
    forces = np.concatenate(mesh.cell_data["spring_force"])
    links = (kinds == 1) | (kinds == 2)
    assert sorted(ids[links].astype(int)) == [0, 1, 2]
    by_id = dict(zip(ids[links].astype(int), forces[links]))
    assert np.isnan(by_id[0]) and np.isnan(by_id[1])      # a bushing has no scalar force: NaN, not 0
    assert by_id[2] == pytest.approx(0.0, abs=1e-12)      # the spring's, known (unloaded)


def test_sigma_max_is_written_where_known_and_nan_elsewhere(tmp_path):
    """One beam whose section gives cy and cz, one whose does not: sigma_max is the stress on
    the first's segments and NaN on the second's and on every non-beam cell."""
    m = SpaceFrameModel()
    a, b, c = m.add_node(0, 0, 0), m.add_node(1, 0, 0), m.add_node(2, 0, 0)
    known = SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J, cy=0.02, cz=0.03)
    m.add_beam(a, b, known, vecxz=(0, 0, 1))
    m.add_beam(b, c, SpaceSection(E=E, G=G, A=A, Iy=IY, Iz=IZ, J=J), vecxz=(0, 0, 1))
    m.fix(a)
    m.add_load(c, fx=1e3, fz=100.0)
    sol = m.solve()
    mesh = meshio.read(sol.write_vtu(tmp_path / "s.vtu", points_per_element=2))
    cell = {name: np.concatenate(blocks) for name, blocks in mesh.cell_data.items()}
    first, second = (cell["kind"] == 0) & (cell["id"] == 0), (cell["kind"] == 0) & (cell["id"] == 1)
    assert cell["sigma_max"][first] == pytest.approx(np.full(2, sol.sigma_max()[0, 0]), rel=1e-12)
    assert sol.sigma_max()[0, 0] > 0
    assert np.isnan(cell["sigma_max"][second]).all() and np.isnan(cell["sigma_max"][cell["kind"] != 0]).all()
