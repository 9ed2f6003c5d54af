"""A spatial machine's dynamics: the rigid platform's 6x6 mass matrix, its six natural
frequencies on K, the FE frame's with leg masses, the self-weight deflection, the mode shapes'
VTK series, and the ``masses`` block of a spatial case."""
from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import pytest

from analytic.spatial import rotation_matrices
from analytic.spatial.inertia import cross_matrix, natural_frequencies, rigid_body_mass, weight_wrench
from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from compare.casefiles.spatial_masses import RigidBody
from compare.studies import dynamics
from compare.studies.pose import run_case
from conftest import CASES
from fem import SpaceFrameModel

MACHINES = ("6ups-cubic", "6ups-gough", "6pus-hexaglide", "6rus")
BODY = {"m": 20.0, "J": [[0.5, 0.02, 0.0], [0.02, 0.6, -0.01], [0.0, -0.01, 0.9]], "com": [0.01, -0.02, -0.03]}


def machine_case(name: str, **masses) -> dict:
    data = yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data
    data["fem"] = {"elements_per_bar": 2, "elements_per_member": 2}   # fast; the models agree at any mesh
    data["masses"] = {"platform": copy.deepcopy(BODY), "spindle": {"m": 5.0, "J": [0.02, 0.02, 0.01],
                                                                    "at": [0.0, 0.01, -0.1]}, **masses}
    return data


def test_a_rigid_box_on_six_axial_springs_along_its_axes_decouples():
    """Hand closed form: a box (m, principal J along the axes, centre at P) on springs k_i along
    and about the ground axes: six single-DOF oscillators, f = sqrt(k / m) / (2 pi) and
    sqrt(k_r / J_i) / (2 pi)."""
    m, J = 12.0, np.array([0.3, 0.5, 0.7])
    k = np.array([1.0e6, 2.0e6, 3.0e6, 4.0e4, 5.0e4, 6.0e4])
    M = rigid_body_mass([RigidBody(m, np.diag(J), np.zeros(3))], np.eye(3)[None])
    f = natural_frequencies(np.diag(1.0 / k)[None], M)[0]
    inertia = np.array([m, m, m, *J])
    assert np.allclose(f, np.sort(np.sqrt(k / inertia)) / (2 * math.pi), rtol=1e-13)


def test_the_mass_matrix_at_p_is_the_parallel_axis_theorem_in_ground_axes():
    """Hand calculation: m = 2 kg, J = diag(1, 2, 3) kg m^2 about its centre at r = (0.1, 0, 0)
    in the platform; the platform turned 90 deg about z: c = (0, 0.1, 0), R J R^T = diag(2, 1, 3),
    m (|c|^2 I - c c^T) = diag(0.02, 0, 0.02); a rotation rz moves the centre by rz (-0.1, 0, 0),
    so M[x, rz] = -0.2 and M[z, rx] = 0.2... (M = [[m I, -m [c]x], [m [c]x, J_P]])."""
    R = rotation_matrices(np.array([[0.0, 0.0, math.pi / 2]]))
    M = rigid_body_mass([RigidBody(2.0, np.diag([1.0, 2.0, 3.0]), np.array([0.1, 0.0, 0.0]))], R)[0]
    expected = np.zeros((6, 6))
    expected[:3, :3] = 2.0 * np.eye(3)
    expected[3:, 3:] = np.diag([2.02, 1.0, 3.02])
    expected[0, 5] = expected[5, 0] = -0.2
    expected[2, 3] = expected[3, 2] = 0.2
    assert np.allclose(M, expected, atol=1e-14)
    assert np.allclose(cross_matrix(np.array([1.0, 2.0, 3.0])) @ [4.0, 5.0, 6.0], np.cross([1, 2, 3], [4, 5, 6]))


def test_the_mass_matrix_gives_the_fe_rigid_body_s_frequencies():
    """An independent code: fem.space's modal solve of a node P on a random 6x6 bushing to the
    ground, with the body a point mass (m, R J R^T) on a node at its centre rigidly linked to P,
    has the frequencies of rigid_body_mass on the bushing's K (to 1e-10)."""
    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    K = A @ A.T + 6 * np.eye(6)
    K[:3, :3] *= 1e6
    K[3:, 3:] *= 1e3
    K[:3, 3:] *= 3e4
    K[3:, :3] *= 3e4
    body = RigidBody(7.0, np.array(BODY["J"]), np.array([0.05, -0.04, 0.12]))
    R = rotation_matrices(np.array([[0.3, -0.2, 0.5]]))[0]
    model = SpaceFrameModel()
    P = model.add_node(0.4, 0.1, 0.2)
    c = model.add_node(*(np.array([0.4, 0.1, 0.2]) + R @ body.at))
    model.add_bushing(P, None, K)
    model.rigid_link(P, c)
    model.add_mass(c, body.m, R @ body.J @ R.T)
    f_fe = model.modal(6).frequencies
    f_an = natural_frequencies(np.linalg.inv(K)[None], rigid_body_mass([body], R[None]))[0]
    assert np.allclose(f_fe, f_an, rtol=1e-10)


_RESULTS: dict = {}


def _analyses(name: str, **masses):
    """The case of machine ``name`` with ``masses`` and its pose result (both models solved once
    per machine: the masses do not enter the static models)."""
    case = parse_case(machine_case(name, **masses))
    if name not in _RESULTS:
        _RESULTS[name] = run_case(case, views=False)
    return case, dataclasses.replace(_RESULTS[name], case=case)


@pytest.mark.parametrize("name", MACHINES)
def test_fe_modes_with_massless_legs_are_the_analytic_ones(name):
    """With massless legs the FE frame carries exactly the analytic model's masses on the same
    stiffness: both give the same six frequencies (to 1e-9) and the same self-weight deflection."""
    case, result = _analyses(name)
    modes = dynamics.pose_modes(result, 6)
    assert max(modes["relative_difference"]) < 1e-9
    assert modes["legs_massless"]
    w = modes["self_weight"]
    assert np.allclose(w["fem"], w["analytic"], rtol=1e-9, atol=1e-9 * np.abs(w["analytic"]).max())
    assert all(fem == pytest.approx(an, rel=1e-9) for fem, an in zip(modes["paired"]["fem"], modes["analytic"]))


@pytest.mark.parametrize("name, masses", [("6ups-gough", {"bar_density": 7850.0}),
                                          ("6pus-hexaglide", {"carriages": 3.0, "bar_density": 2700.0}),
                                          ("6rus", {"crank_density": 7850.0, "bar_density": 2700.0})])
def test_leg_masses_lower_every_frequency(name, masses):
    """Rayleigh's theorem: added mass never raises the k-th eigenvalue (M' >= M on the same K),
    so with leg masses the FE's k-th frequency is at most the rigid platform's; and the weight
    of the legs adds to the platform's, so the self-weight deflection grows in z."""
    case, result = _analyses(name, **masses)
    modes = dynamics.pose_modes(result, 6)
    assert all(fe <= an * (1 + 1e-12) for fe, an in zip(modes["fem"], modes["analytic"]))
    assert min(modes["relative_difference"]) > 1e-6
    assert not modes["legs_massless"]
    w = modes["self_weight"]
    assert abs(w["fem"][2]) > abs(w["analytic"][2])


def test_self_weight_is_the_weight_wrench_on_the_compliance():
    """Closed form: the weight wrench at P of a body m at c = R r is (m g, c x m g); with g along
    -z and c = (0.1, 0, 0): my = +0.1 m g (the weight to the side of +x tips the platform about +y
    the wrong way round: c x F = (0, -0.1 * -m g, 0))."""
    W = weight_wrench([RigidBody(2.0, np.zeros((3, 3)), np.array([0.1, 0.0, 0.0]))], np.eye(3), (0.0, 0.0, -10.0))[0]
    assert np.allclose(W, [0.0, 0.0, -20.0, 0.0, 2.0, 0.0])


def test_mode_shapes_are_written_as_a_vtk_series(tmp_path):
    """The series has one .vtu per mode and a .pvd; P's displacement in mode k is the FE mode
    shape at P scaled to a largest translation of 1 m."""
    import meshio

    case, result = _analyses("6rus")
    written = dynamics.write_mode_shapes(tmp_path, result, 3, "m")
    assert [p.name for p in written] == ["m_modes_mode_01.vtu", "m_modes_mode_02.vtu", "m_modes_mode_03.vtu",
                                         "m_modes.pvd"]
    modal, frame = dynamics.fem_modes(case, result.analytic.config, case.masses, 3)
    P = frame.nodes["P"]
    for k in range(3):
        mesh = meshio.read(tmp_path / f"m_modes_mode_{k + 1:02d}.vtu")
        shape = modal.shapes[k] / np.abs(modal.shapes[k][:, :3]).max()
        assert np.allclose(mesh.point_data["displacement"][P], shape[P, :3], atol=1e-12)
        assert np.abs(mesh.point_data["displacement"]).max() <= 1.0 + 1e-9


REFUSALS = [
    ({"platform": {"m": 1.0, "J": [[1, 0, 0], [0.5, 1, 0], [0, 0, 1]]}}, "masses.platform.J", r"symmetric"),
    ({"platform": {"m": 1.0, "J": [1.0, -1.0, 1.0]}}, "masses.platform.J", r"positive definite"),
    ({"platform": {"m": 1.0, "J": [1.0, 1.0, 3.0]}}, "masses.platform.J", r"largest exceeds the sum"),
    ({"platform": {"m": 1.0, "J": [1.0, 1.0]}}, "masses.platform.J", r"\[Jxx, Jyy, Jzz\] or a 3x3"),
    ({"platform": {"m": 1.0, "J": [1, 1, 1], "com": [0, 0]}}, "masses.platform.com", r"\[x, y, z\]"),
    ({"platform": {"m": -1.0}}, "masses.platform.m", r""),
    ({"platform": {"m": 1.0}}, "masses", r"mass matrix is singular"),
    ({"spindle": {"m": 1.0, "J": [1, 1, 1], "at": "A9"}}, "masses.spindle.at", r"unknown platform point 'A9'"),
    ({"platform": {"m": 1.0, "J": [1, 1, 1]}, "carriages": 2.0}, "masses.carriages", r"only PUS legs"),
    ({"platform": {"m": 1.0, "J": [1, 1, 1]}, "crank_density": 2.0}, "masses.crank_density", r"no cranks"),
    ({"platform": {"m": 1.0, "J": [1, 1, 1]}, "gravity": [0, -9.81]}, "masses.gravity", r"\[g_x, g_y, g_z\]"),
    ({"bar_density": 7850.0}, "masses", r"need the moving platform's mass"),
    ({"platform": {"m": 1.0, "J": [1, 1, 1], "at": [0, 0, 0]}}, "masses.platform.at", r"unknown key"),
]


@pytest.mark.parametrize("masses, key, pattern", REFUSALS, ids=[r[1] + ":" + r[2][:20] for r in REFUSALS])
def test_spatial_masses_refusals_name_their_key_path(masses, key, pattern):
    import re

    data = yaml12.load((CASES / "machines" / "6ups-gough.yaml").read_text()).data
    data["masses"] = masses
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert info.value.path == key or str(info.value).startswith(key), (info.value.path, str(info.value))
    assert re.search(pattern, str(info.value)), str(info.value)


def test_a_spatial_masses_block_is_read_in_si_with_its_defaults():
    """J as three principal moments is the diagonal tensor; com defaults to P, gravity to
    (0, 0, -9.81); a point name for ``at`` is that platform point."""
    data = machine_case("6ups-gough")
    data["masses"] = {"platform": {"m": 3.0, "J": [0.1, 0.2, 0.25]}, "spindle": {"m": 1.0, "at": "A1"}}
    masses = parse_case(data).masses
    assert np.array_equal(masses.platform.J, np.diag([0.1, 0.2, 0.25]))
    assert np.array_equal(masses.platform.at, np.zeros(3))
    assert masses.gravity == (0.0, 0.0, -9.81)
    assert np.allclose(masses.spindle.at, parse_case(data).machine.platform["A1"])
    assert np.array_equal(masses.spindle.J, np.zeros((3, 3)))


def test_modes_of_a_shipped_spatial_machine_through_the_command_line(capsys, tmp_path):
    """``--modes 6 --format json`` on a shipped machine (its masses stated in the file; a coarse
    mesh for speed): exit 0, six frequencies per model, vectors of six for the self-weight, each
    analytic mode paired."""
    import json

    from compare.__main__ import main

    data = yaml12.load((CASES / "machines" / "6ups-gough.yaml").read_text()).data
    data["fem"] = {"elements_per_bar": 2}
    (tmp_path / "gough.yaml").write_text(json.dumps(data))   # JSON is YAML 1.2
    assert main([str(tmp_path / "gough.yaml"), "--modes", "6", "--format", "json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert len(modes["analytic"]) == len(modes["fem"]) == 6
    assert len(modes["self_weight"]["fem"]) == 6 and modes["self_weight"]["names"][3] == "rx"
    assert len(modes["fem_effective_mass"][0]) == 6
    assert modes["paired"]["mac"][0] > 0.99
    assert modes["masses"]["spindle"]["at"] == [0.0, 0.0, -0.1]


def test_the_analytic_frequencies_are_vectorized_over_poses():
    """An independent code: scipy.linalg.eigh(K, M) pose by pose (the generalized symmetric
    eigenproblem) gives the batched frequencies at random poses and stiffnesses."""
    from scipy.linalg import eigh

    rng = np.random.default_rng(5)
    n = 7
    A = rng.normal(size=(n, 6, 6))
    K = A @ np.swapaxes(A, 1, 2) + 6 * np.eye(6)
    R = rotation_matrices(rng.uniform(-0.5, 0.5, size=(n, 3)))
    bodies = [RigidBody(3.0, np.diag([0.2, 0.3, 0.4]), np.array([0.1, 0.0, -0.05])),
              RigidBody(1.0, np.zeros((3, 3)), np.array([0.0, 0.2, 0.1]))]
    f = natural_frequencies(np.linalg.inv(K), rigid_body_mass(bodies, R))
    for i in range(n):
        M = rigid_body_mass(bodies, R[i])
        expected = np.sqrt(eigh(K[i], M, eigvals_only=True)) / (2 * math.pi)
        assert np.allclose(f[i], expected, rtol=1e-10)


def test_a_spatial_trajectory_s_lowest_frequency_is_both_models_per_point():
    """Along a list of poses (massless legs) the FE's lowest frequency is the analytic one at
    every point, and it changes with the pose (the legs' directions change)."""
    from compare.studies.sweep import run_sweep

    data = machine_case("6ups-gough")
    pose = data.pop("pose")
    data["trajectory"] = {"poses": [pose, {**pose, "y": 0.08, "rz_deg": -10.0}]}
    modes = dynamics.sweep_lowest(run_sweep(parse_case(data), progress=False))
    assert np.allclose(modes["fem"], modes["analytic"], rtol=1e-9)
    assert abs(modes["analytic"][1] - modes["analytic"][0]) > 1e-3 * modes["analytic"][0]


def test_the_moving_mass_of_a_spatial_machine_sums_its_parts():
    """Hand sum for the hexaglide: platform 20 kg + spindle 5 kg + six 3 kg sliders + six steel
    struts 30 x 3 mm of 0.75 m (7850 kg/m^3 x pi / 4 (0.030^2 - 0.024^2) m^2 x 0.75 m each)."""
    from compare.models.machine import machine_of
    from compare.models.mass import moving_mass

    case = parse_case(machine_case("6pus-hexaglide", carriages=3.0, bar_density=7850.0))
    model = machine_of(case)
    bars, total = moving_mass(model, model.conditions(case.study.poses, reasons=False)[0])
    strut = 7850.0 * math.pi / 4 * (0.030**2 - 0.024**2) * 0.75
    assert bars[0] == pytest.approx(6 * strut, rel=1e-12)
    assert total[0] == pytest.approx(20.0 + 5.0 + 6 * 3.0 + 6 * strut, rel=1e-12)
