"""Every VTK file the CLI writes carries the case's field data, text as text, and no unknown 0.

The audit (issue 20): ``example2_indices.vtu`` had no field data at all (written by its own
meshio call), text metadata were packed into array names (``load_case = wrench fy = ...``), and
``sigma_max`` was written as 0 on every beam of every CLI .vtu although the case file cannot give
the fibre distance -- ParaView read 0 as "unstressed" on a bar carrying 585 N.  Now one writer
(fem.vtk.write_mesh) puts the field data into every file, text as UTF-8 arrays meshio reads, and
a stress that is not known is left out (no fibre distance anywhere) or NaN (a beam without one).
Expected stresses: |M| c / I of a cantilever at its clamp (beam theory).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import pytest

from compare.__main__ import main
from fem import FrameModel, Section
from fem.vtk import field_text, read_field_data, to_mesh, write_vtu

CASES = Path(__file__).resolve().parents[1] / "cases"


def cantilever(c_first, c_second) -> FrameModel:
    """Two cantilevers of 1 m, 1 kN across their tips; fibre distances as given (None: not known)."""
    m = FrameModel()
    for k, c in enumerate((c_first, c_second)):
        a, b = m.add_node(0.0, float(k)), m.add_node(1.0, float(k))
        m.add_beam(a, b, Section(E=2e11, A=1e-3, I=2e-7, c=c))
        m.fix(a)
        m.add_load(b, fz=-1000.0)
    return m


def test_sigma_max_is_left_out_where_no_section_gives_the_fibre_distance():
    assert "sigma_max" not in to_mesh(cantilever(None, None).solve()).cell_data


def test_sigma_max_is_the_beam_stress_and_nan_where_unknown():
    """Given c = 0.05 m: max |M| c / I = 1000 N x 1 m x 0.05 m / 2e-7 m^4 = 2.5e8 Pa at the clamp
    (no axial force); the second beam has no c: NaN, never 0."""
    mesh = to_mesh(cantilever(0.05, None).solve(), points_per_element=2)
    kinds = [int(b[0]) for b in mesh.cell_data["kind"]]
    beams = mesh.cell_data["sigma_max"][kinds.index(0)]
    ids = mesh.cell_data["id"][kinds.index(0)]
    assert beams[ids == 0] == pytest.approx(1000.0 * 1.0 * 0.05 / 2e-7, rel=1e-12)
    assert np.all(np.isnan(beams[ids == 1]))
    assert not np.any(mesh.cell_data["sigma_max"][kinds.index(4)] == 0.0)


def test_text_field_data_is_a_value_meshio_reads(tmp_path):
    path = write_vtu(tmp_path / "c.vtu", cantilever(None, None).solve(),
                     field_data={"load_case": "tip load P = 1 kN, ±", "pose": [0.1, 0.2], "unknown": float("nan")})
    mesh = meshio.read(path)
    assert field_text(mesh.field_data["load_case"]) == "tip load P = 1 kN, ±"
    assert mesh.field_data["pose"].ravel().tolist() == [0.1, 0.2]
    assert "unknown" not in mesh.field_data  # a value that is not known is left out
    assert read_field_data(path) == {"load_case": "tip load P = 1 kN, ±", "pose": [0.1, 0.2]}


def _vtk_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.suffix in (".vtu", ".vtm", ".pvd"))


@pytest.mark.parametrize("case, edit, flags", [
    ("modes.yaml", None, ["--modes", "2"]),
    ("example2.yaml", ("points: 72", "points: 3"), []),
])
def test_every_vtk_file_of_the_cli_carries_the_case_field_data(tmp_path, capsys, case, edit, flags):
    text = (CASES / case).read_text()
    if edit:
        assert edit[0] in text
        text = text.replace(*edit)
    path = tmp_path / case
    path.write_text(text)
    out = tmp_path / "out"
    assert main([str(path), "--quiet", "--out", str(out), *flags]) == 0, capsys.readouterr().err
    files = _vtk_files(out)
    vtu = [p for p in files if p.suffix == ".vtu"]
    assert vtu and (case != "example2.yaml" or any(p.name.endswith("_indices.vtu") for p in vtu))
    for file in files:
        if file.suffix == ".pvd":  # a collection: every file it plays exists and is one of those checked
            for step in ET.parse(file).getroot().iter("DataSet"):
                assert (file.parent / step.get("file")).resolve() in {p.resolve() for p in vtu}
            continue
        mesh = meshio.read(file)
        fields = mesh.field_data
        assert field_text(fields["case"]) and field_text(fields["case_file"]) == case, file.name
        assert "SI:" in field_text(fields["units"]) and len(fields["wrench"].ravel()) == 3
        assert not any(" = " in name for name in fields), file.name   # no text packed into a name
        assert "sigma_max" not in mesh.cell_data, file.name  # the case gives no fibre distance
