"""``--out`` for a spatial machine (issue 23, "VTK of the deformed 3D machine ... figures that a
designer would put in a report"): the files written for each of the four shipped machines, the
VTK files read back with meshio against the report's numbers, the 3D figure's scaling, the VTK
series of a trajectory, and nothing written for a refused case."""
from __future__ import annotations

import json
import math
import re
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.casefiles.case import load_case, parse_case
from compare.cli.main import run
from compare.models.machine import machine_of
from compare.models.spatial_frame import build_spatial_frame
from conftest import CASES
from fem.vtk import read_field_data

MACHINES = ["6ups-cubic", "6ups-gough", "6pus-hexaglide", "6rus"]
UNITS = ("fx", "fy", "fz", "mx", "my", "mz")
UNIT_TEXTS = ("unit force f_x = 1 N at P", "unit force f_y = 1 N at P", "unit force f_z = 1 N at P",
              "unit moment m_x = 1 N m at P", "unit moment m_y = 1 N m at P", "unit moment m_z = 1 N m at P")


@pytest.fixture(scope="module", params=MACHINES)
def written(request, tmp_path_factory):
    """(machine name, its --out folder, the report's JSON, the case) for one shipped machine."""
    name = request.param
    out = tmp_path_factory.mktemp(name) / "out"
    path = CASES / "machines" / f"{name}.yaml"
    assert run([str(path), "--out", str(out), "--quiet", "--format", "json"]) == 0
    return name, out, json.loads((out / f"{name}.json").read_text()), load_case(path)


def test_out_writes_the_reports_vtk_files_and_the_figure(written):
    """The report files, the wrench's .vtu, one .vtu per unit wrench fx .. mz with the .pvd that
    plays them (times 0 .. 5, in that order) and the PNG -- and nothing else."""
    name, out, _, _ = written
    units = [f"{name}_unit_{u}.vtu" for u in UNITS]
    expected = {f"{name}{s}" for s in (".txt", ".json", ".csv", ".md", ".vtu", ".pvd", ".png")} | set(units)
    assert {p.name for p in out.iterdir()} == expected
    steps = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(out / f"{name}.pvd").iter("DataSet")]
    assert steps == [(float(k), f) for k, f in enumerate(units)]
    assert (out / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_vtk_points_are_the_fe_nodes_and_p_moves_as_the_report_says(written):
    """Read back with meshio: the first points are the FE frame's nodes (built here from the
    case's inverse kinematics), and the displacement and rotation fields at P are the report's
    FE deflection (dx, dy, dz, rx, ry, rz; the batched solver's) to 1e-12 relative."""
    name, out, report, case = written
    machine = machine_of(case)
    frame = build_spatial_frame(case.machine, machine.analyze(case.pose).config, case.fem)
    nodes = np.asarray(frame.model.nodes, dtype=float)
    mesh = meshio.read(out / f"{name}.vtu")
    np.testing.assert_allclose(mesh.points[:len(nodes)], nodes, rtol=0, atol=1e-15)
    d = np.array(report["models"]["fem"]["displacement"])
    P = frame.nodes["P"]
    at_p = np.concatenate([mesh.point_data["displacement"][P], mesh.point_data["rotation"][P]])
    np.testing.assert_allclose(at_p[:3], d[:3], rtol=0, atol=1e-12 * np.linalg.norm(d[:3]))
    np.testing.assert_allclose(at_p[3:], d[3:], rtol=0, atol=1e-12 * np.linalg.norm(d[3:]))


def test_unit_files_are_the_columns_of_the_reported_compliance(written):
    """P's deflection in ``<stem>_unit_<j>.vtu`` is column j of the report's FE compliance, and
    the wrench's file is their superposition W_j (linearity) at every point."""
    name, out, report, case = written
    C = np.array(report["models"]["fem"]["compliance"])
    P = build_spatial_frame(case.machine, machine_of(case).analyze(case.pose).config, case.fem).nodes["P"]
    total = 0.0
    for j, u in enumerate(UNITS):
        mesh = meshio.read(out / f"{name}_unit_{u}.vtu")
        six = np.concatenate([mesh.point_data["displacement"], mesh.point_data["rotation"]], axis=1)
        np.testing.assert_allclose(six[P], C[:, j], rtol=0, atol=1e-12 * np.abs(C[:, j]).max())
        total = total + case.wrench[j] * six
        assert read_field_data(out / f"{name}_unit_{u}.vtu")["load_case"] == UNIT_TEXTS[j]
    wrench = meshio.read(out / f"{name}.vtu")
    six = np.concatenate([wrench.point_data["displacement"], wrench.point_data["rotation"]], axis=1)
    np.testing.assert_allclose(six, total, rtol=0, atol=1e-10 * np.abs(total).max())


def test_vtk_members_carry_their_section_axes_and_element_fields(written):
    """Every beam segment's local_y and local_z are orthonormal and normal to the segment (the
    section's orientation); the axial force N and the energy are there; the field data names
    the load case with the six wrench components and the pose of six (m, rad)."""
    name, out, report, case = written
    mesh = meshio.read(out / f"{name}.vtu")
    for block, kind, y, z in zip(mesh.cells, *(mesh.cell_data[f] for f in ("kind", "local_y", "local_z"))):
        beams = kind == 0
        if block.type != "line" or not beams.any():
            continue
        axis = np.diff(mesh.points[block.data[beams]], axis=1)[:, 0]
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        y, z = y[beams], z[beams]
        for a, b in ((y, z), (y, axis), (z, axis)):
            np.testing.assert_allclose(np.sum(a * b, axis=1), 0.0, atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(np.stack([y, z]), axis=-1), 1.0, atol=1e-12)
    assert {"N", "T", "My", "Mz", "energy"} <= set(mesh.cell_data)
    fields = read_field_data(out / f"{name}.vtu")
    W = case.wrench
    assert fields["load_case"] == (f"wrench fx = {W[0]:g} N, fy = {W[1]:g} N, fz = {W[2]:g} N, mx = {W[3]:g} N m, "
                                   f"my = {W[4]:g} N m, mz = {W[5]:g} N m at P")
    np.testing.assert_allclose(fields["pose_x_y_z_rx_ry_rz"], case.pose)
    assert fields["units"].startswith("SI: displacement m, rotation rad (rx, ry, rz")


def test_figure_has_equal_axis_scaling_labels_and_a_stated_bounded_factor():
    """The 3D figure: a metre as long on x, y and z (box aspect proportional to the limits), axes
    labelled in m, the factor in the title, and the magnified rotation at most 3 x 0.08 rad
    (auto_scale's bound) so the rigid platform is not drawn stretched; --scale is used as given."""
    from compare.outputs.spatial_figure import figure_spatial_machine
    from compare.studies.pose import run_case

    result = run_case(load_case(CASES / "machines" / "6pus-hexaglide.yaml"))
    fig, scale = figure_spatial_machine(result)
    ax = fig.axes[0]
    sides = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
    np.testing.assert_allclose(ax.get_box_aspect() / np.max(ax.get_box_aspect()), sides / sides.max(), rtol=1e-9)
    assert [ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()] == ["x (m)", "y (m)", "z (m)"]
    assert f"x 10^{round(math.log10(scale))}" in ax.get_title()
    rotation = np.abs(np.array(result.fem.displacement[0][3:])).max()
    assert scale * rotation <= 3 * 0.08
    _, given = figure_spatial_machine(result, 2.0e3)
    assert given == 2.0e3


def spatial_trajectory(tmp_path):
    data = yaml12.load((CASES / "machines" / "6ups-gough.yaml").read_text()).data
    pose = dict(data.pop("pose"))
    branch = pose.pop("branch", None)
    data["trajectory"] = {"poses": [pose, {**pose, "x": pose.get("x", 0.0) + 0.02, "rz_deg": 4.0}]}
    if branch is not None:
        data["trajectory"]["branch"] = branch
    return parse_case(data, tmp_path / "hexapod_path.yaml")


def test_trajectory_series_of_a_spatial_machine(tmp_path):
    """write_series of a spatial trajectory (listed poses): one space-frame .vtu per point, each
    with its pose of six and P's displacement equal to the sweep's (batched) FE deflection."""
    from compare.cli.writes import write_series
    from compare.studies.sweep import run_sweep

    case = spatial_trajectory(tmp_path)
    sweep = run_sweep(case, progress=False)
    labels = [int(i) for i in np.flatnonzero(sweep.valid)]
    assert labels == [0, 1]
    solutions = machine_of(case).iter_solutions(sweep.analytic.config, check=False)
    folder, pvd = write_series(tmp_path, "path", solutions, labels, case, case.study.parameter,
                               case.study.parameter_label)
    assert sorted(p.name for p in folder.iterdir()) == ["path_00000.vtu", "path_00001.vtu"]
    assert "pose_x_y_z_rx_ry_rz" in pvd.read_text()
    for label in labels:
        file = folder / f"path_{label:05d}.vtu"
        fields = read_field_data(file)
        np.testing.assert_allclose(fields["pose_x_y_z_rx_ry_rz"], case.study.poses[label])
        P = build_spatial_frame(case.machine, sweep.analytic.config, case.fem, label).nodes["P"]
        d = sweep.fem.displacement[label]
        np.testing.assert_allclose(meshio.read(file).point_data["displacement"][P], d[:3], rtol=0,
                                   atol=1e-12 * np.linalg.norm(d[:3]))


def test_refused_spatial_case_writes_nothing(tmp_path, capsys):
    """A pose out of reach is refused (exit 2, one line naming it) and --out leaves no folder."""
    text = (CASES / "machines" / "6rus.yaml").read_text()
    path = tmp_path / "far.yaml"
    path.write_text(re.sub(r"z: 0\.35", "z: 3.5", text))
    out = tmp_path / "out"
    assert run([str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "Traceback" not in err
    assert not out.exists()


def test_planar_field_texts_are_unchanged():
    """The planar load-case texts as the planar writer wrote them before the spatial one shared
    the code (tests/test_cli.py reads them from case1's files)."""
    from compare.outputs.vtk_fields import pose_key, unit_load_text, wrench_text

    assert [unit_load_text(n) for n in ("unit_fy", "unit_fz", "unit_mx")] == [
        "unit force f_y = 1 N at P", "unit force f_z = 1 N at P", "unit moment m_x = 1 N m at P"]
    assert wrench_text([500.0, -100.0, 3.0]) == "fy = 500 N, fz = -100 N, mx = 3 N m"
    assert (pose_key(2), pose_key(3), pose_key(6)) == ("pose_y_z", "pose_y_z_phi", "pose_x_y_z_rx_ry_rz")
