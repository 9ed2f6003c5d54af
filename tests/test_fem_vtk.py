"""VTK export: files meshio (and so ParaView) reads back, with the curved deformed shape."""
from __future__ import annotations

import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from fem import FrameModel, Section
from fem.vtk import KIND, write_series, write_vtu

E, I = 200e9, 8e-6


def loaded_cantilever():
    m = FrameModel()
    root, tip = m.add_node(0.0, 0.0, "root"), m.add_node(2.0, 0.0, "tip")
    m.add_member(root, tip, Section(E, 2e-3, I, c=0.05), 2)
    m.fix(root)
    arm = m.add_node(2.0, 0.4)
    m.rigid_link(tip, arm)
    m.add_ground_spring(arm, 1e5, (1.0, 0.0))
    m.add_load(tip, fz=-1000.0, case=0)
    m.add_load(tip, mx=300.0, case=1)
    return m.solve()


def test_vtu_round_trip(tmp_path):
    sol = loaded_cantilever()
    path = write_vtu(tmp_path / "cantilever.vtu", sol, points_per_element=4)
    mesh = meshio.read(path)
    n_points = sol.model.n_nodes + 2 * 5
    assert mesh.points.shape == (n_points, 3) and np.all(mesh.points[:, 0] == 0.0)
    assert mesh.point_data["displacement"].shape == (n_points, 3)
    assert mesh.point_data["rotation"].shape == (n_points,)
    kinds = [int(block[0]) for block in mesh.cell_data["kind"]]
    assert kinds == [KIND["beam"], KIND["ground_spring"], KIND["constraint"], KIND["support"]]
    assert [b.type for b in mesh.cells] == ["line", "vertex", "line", "vertex"]
    assert len(mesh.cells[0].data) == 2 * 4
    assert not list(tmp_path.glob("*.part"))


def test_hermite_points_follow_the_cubic_deflection(tmp_path):
    """A cantilever under a tip load deflects as w(s) = P s^2 (3L - s) / (6EI), a cubic: the drawn
    points between the nodes lie on it exactly (one element, 8 points)."""
    m = FrameModel()
    root, tip = m.add_node(0.0, 0.0), m.add_node(2.0, 0.0)
    m.add_beam(root, tip, Section(E, 2e-3, I))
    m.fix(root)
    m.add_load(tip, fz=-1000.0)
    mesh = meshio.read(write_vtu(tmp_path / "c.vtu", m.solve(), points_per_element=8))
    s = mesh.points[2:, 1]
    w = -1000.0 * s**2 * (3 * 2.0 - s) / (6 * E * I)
    np.testing.assert_allclose(mesh.point_data["displacement"][2:, 2], w, rtol=1e-12, atol=1e-18)


def test_series_pvd_lists_every_load_case(tmp_path):
    sol = loaded_cantilever()
    pvd = write_series(tmp_path / "series.pvd", sol)
    files = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet")]
    assert files == ["series_000.vtu", "series_001.vtu"]
    second = meshio.read(tmp_path / files[1])
    assert second.point_data["rotation"][1] == pytest.approx(sol.u[1, 1, 2])


def test_no_nan_in_any_array_and_spring_forces_apart(tmp_path):
    """ParaView draws NaN yellow and a +580 N spring-to-ground cell spoiled N's colour range: every
    array is finite, N/V/M are the beams' own, spring forces have their array -- except
    sigma_max, a stress only a beam with a fibre distance has: NaN (no value) on every other
    cell, never 0 ("unstressed", issue 20)."""
    sol = loaded_cantilever()
    mesh = meshio.read(write_vtu(tmp_path / "c.vtu", sol))
    kinds = [int(b[0]) for b in mesh.cell_data["kind"]]
    for name, blocks in mesh.cell_data.items():
        if name == "sigma_max":
            assert all(np.all(np.isfinite(b) == (kind == KIND["beam"])) for b, kind in zip(blocks, kinds))
            continue
        assert all(np.all(np.isfinite(b)) for b in blocks), name
    spring = kinds.index(KIND["ground_spring"])
    assert mesh.cell_data["N"][spring].tolist() == [0.0]
    assert mesh.cell_data["spring_force"][spring][0] == pytest.approx(sol.spring_forces[0, 0])
    assert np.all(mesh.cell_data["spring_force"][kinds.index(KIND["beam"])] == 0.0)


def test_field_data_is_in_the_file(tmp_path):
    """meshio 5.3 drops field_data when it writes a .vtu: it is inserted into the XML, and read
    back from the XML (not from a meshio object)."""
    from fem.vtk import read_field_data

    path = write_vtu(tmp_path / "c.vtu", loaded_cantilever(), field_data={"load_case": "tip load P = 1 kN",
                                                                          "pose": [0.1, 0.2, 0.3], "index": 7})
    root = ET.parse(path).getroot()
    assert root.find("UnstructuredGrid").find("FieldData") is not None
    assert read_field_data(path) == {"load_case": "tip load P = 1 kN", "pose": [0.1, 0.2, 0.3], "index": [7.0]}
    assert meshio.read(path).points.shape[1] == 3  # still a file meshio (and ParaView) reads
