"""The loaded-mode stiffness of the machines of lower mobility (analytic.spatial.lower.loaded)
against the FE's tangent at the loaded state (compare.models.lower_loaded_fem: the frame's
K + K_G(N) + the rigid links' term, an independent code: fem's element kernels, exact joints,
no leg Hessians) on random 3-PRS and Tricept machines, poses and wrenches; against the hand
calculation of a 3-PRS leg under an axial preload (the string stiffness N / L of its bar in the
revolute's plane, the cantilever's 3 E I / L^3 + 6 N / (5 L) along its axis -- Przemieniecki,
Theory of Matrix Structural Analysis, 1968, ch. 15: the consistent geometric stiffness of the
cubic, the bar's exact first-order term); the zero-load limit (the linear reduction); the bars'
Euler loads; and the CLI's --loaded on the shipped machines."""
from __future__ import annotations

import json

import numpy as np
import pytest

from analytic.spatial.chains import leg_stiffness
from analytic.spatial.lower import prs_chains, reduce_machine, solve_prs, solve_tricept, tricept_chains
from analytic.spatial.lower.loaded import prs_leg_hessians, prs_loaded_stiffness, tricept_loaded_stiffness
from analytic.spatial.lower.tricept import central_chain
from compare.__main__ import main
from compare.models.lower_loaded_fem import lower_fem_buckling, lower_fem_loaded

from analytic.spatial.lower import delta_chains
from analytic.spatial.lower.loaded_delta import delta_loaded_stiffness

from test_lower_fem_delta import _machine as random_delta
from test_lower_fem_prs import random_poses as prs_poses
from test_lower_fem_prs import random_prs
from test_lower_fem_tricept import random_poses as tricept_poses
from test_lower_fem_tricept import random_tricept
from test_lower_mobility_prs import AREA, E, IY, symmetric_prs

CASES = __import__("pathlib").Path(__file__).resolve().parents[1] / "cases" / "machines"
SCALE = np.array([1.0, 1.0, 1.0, 0.2, 0.2, 0.2])


def _gaps(K, fe, K0):
    """(max |K - FE| / max |K|, max |K - FE| / max |K - K0|) over the poses."""
    d = np.abs(K - fe).max(axis=(1, 2))
    return float(np.max(d / np.abs(K).max(axis=(1, 2)))), float(np.max(d / np.abs(K - K0).max(axis=(1, 2))))


@pytest.mark.parametrize("seed, elements", [(0, 1), (1, 2)])
def test_loaded_3prs_equals_the_fe_tangent_on_random_machines(seed, elements):
    """Random tilted 3-PRS (tapered bars, Iy != Iz, shear areas or none), 2 poses, a wrench of
    2e4-2e5 N: the analytic K(F) = the FE's linear-force tangent to 1e-9 of K and 1e-7 of the
    change K(F) - K(0) (measured ~1e-14 and ~1e-11), with as many bar segments as FE elements."""
    rng = np.random.default_rng(seed)
    machine = random_prs(rng)
    config = solve_prs(machine, prs_poses(rng, 2), "---")
    W = rng.normal(size=6) * SCALE * 10 ** rng.uniform(4.3, 5.3)
    K = prs_loaded_stiffness(config, W, elements)["stiffness"]
    K0 = np.linalg.inv(reduce_machine(prs_chains(config), config.points["P"], machine.size).compliance)
    fe = lower_fem_loaded(machine, config, W, elements=elements, second_order=False)["stiffness"]
    of_K, of_change = _gaps(K, fe, K0)
    assert of_K < 1e-9 and of_change < 1e-7, (of_K, of_change)
    assert np.abs(K - K0).max() > 1e-5 * np.abs(K0).max()  # the load changes K: the test can fail


def test_loaded_tricept_equals_the_fe_tangent_on_a_random_machine():
    """Random Tricept (UPS legs, tapered shear-deformable tube), 2 poses, 2 elements per member:
    the analytic K(F) = the FE's tangent to 1e-9 of K and 1e-7 of the change (measured ~1e-15,
    ~1e-11): its UPS bars are two-force members (string F / q), its tube carries no axial force."""
    rng = np.random.default_rng(3)
    machine = random_tricept(rng)
    config = solve_tricept(machine, tricept_poses(rng, 2))
    P = config.legs.points["P"]
    W = rng.normal(size=6) * SCALE * 2e4
    K = tricept_loaded_stiffness(config, W, leg_stiffness(central_chain(config), P, machine.size))["stiffness"]
    K0 = np.linalg.inv(reduce_machine(tricept_chains(config), P, machine.size).compliance)
    fe = lower_fem_loaded(machine, config, W, elements=2, second_order=False)["stiffness"]
    of_K, of_change = _gaps(K, fe, K0)
    assert of_K < 1e-9 and of_change < 1e-7, (of_K, of_change)


@pytest.mark.parametrize("kind, parts, elements", [("P-Pa", {}, 1), ("R-Pa", {}, 1),
                                                   pytest.param("R-Pa", {"crank": False}, 1, marks=pytest.mark.slow)])
def test_loaded_delta_equals_the_fe_tangent_on_random_machines(kind, parts, elements):
    """Random linear and rotary Deltas (two different rods per leg, tilted rails and axes; cranks
    tapered, shear-deformable, or rigid), 2 poses, 2e3 N wrenches: the analytic K(F) = the FE's
    tangent to 1e-9 of K and 1e-7 of the change (measured ~1e-13 and ~1e-10); K(0) the linear
    reduction to 1e-12."""
    rng, machine, config = random_delta(kind, 4)
    W = rng.normal(size=6) * SCALE * 2e3
    K = delta_loaded_stiffness(config, W, elements)["stiffness"]
    K0 = np.linalg.inv(reduce_machine(delta_chains(config), config.points["P"], machine.size).compliance)
    assert np.abs(delta_loaded_stiffness(config, 0 * W)["stiffness"] - K0).max() < 1e-12 * np.abs(K0).max()
    fe = lower_fem_loaded(machine, config, W, elements=elements, second_order=False)["stiffness"]
    of_K, of_change = _gaps(K, fe, K0)
    assert of_K < 1e-9 and of_change < 1e-7, (of_K, of_change)


def test_zero_load_gives_the_linear_reduction():
    """K(0) = reduce_machine's K (the linear model) to 1e-12 of its largest entry, both kinds."""
    rng = np.random.default_rng(5)
    machine = random_prs(rng)
    config = solve_prs(machine, prs_poses(rng, 2), "---")
    K0 = np.linalg.inv(reduce_machine(prs_chains(config), config.points["P"], machine.size).compliance)
    K = prs_loaded_stiffness(config, np.zeros(6), 2)["stiffness"]
    assert np.abs(K - K0).max() < 1e-12 * np.abs(K0).max()
    tricept = random_tricept(rng)
    config = solve_tricept(tricept, tricept_poses(rng, 2))
    P = config.legs.points["P"]
    K0 = np.linalg.inv(reduce_machine(tricept_chains(config), P, tricept.size).compliance)
    K = tricept_loaded_stiffness(config, np.zeros(6), leg_stiffness(central_chain(config), P, tricept.size))
    assert np.abs(K["stiffness"] - K0).max() < 1e-12 * np.abs(K0).max()


def test_a_prs_leg_under_axial_preload_by_hand():
    """A vertical bar (rail along the bar, l = 0.4 m, prismatic 210 GPa bar, no shear): under
    the axial force N its Hessian at the spherical joint is, by hand, N / l across the bar in the
    revolute's plane (the bar turns freely about the revolute: the string stiffness, exact), the
    series drive-bar 1 / (1/k + l / EA) along it (no geometric term on the axis), and along the
    revolute axis the cantilever 3 E Iy / l^3 with dH/dN = 6 / (5 l) at N = 0 (central difference;
    the consistent K_G of the cubic, exact to first order: int v'^2 of v = (3 xi^2 - xi^3) / 2)."""
    l, k = 0.4, 5e7
    machine = symmetric_prs(r=0.25, rb=0.25, l=l, stiffness=(k, k, k))
    config = solve_prs(machine, np.array([[-0.3, 0.0, 0.0]]), "+++")
    u = np.array([0.0, 0.0, 1.0])  # from the slider S down to A: A - S = -l e_z, so the bar's unit is -e_z
    a = np.asarray(machine.legs[0].axis)
    t = np.cross(a, u)

    def H(N):
        g = np.zeros((1, 3, 3))
        g[0, :] = N * u  # the leg pulls A up (towards S) with N > 0: tension
        return prs_leg_hessians(config, g)[0, 0]

    N = 2e3
    assert H(N) @ t @ t == pytest.approx(N / l, rel=1e-9)
    assert H(-N) @ t @ t == pytest.approx(-N / l, rel=1e-9)
    assert H(N) @ u @ u == pytest.approx(1.0 / (1.0 / k + l / (E * AREA)), rel=1e-9)
    assert H(0.0) @ a @ a == pytest.approx(3 * E * IY / l**3, rel=1e-9)
    small = 1.0  # N l^2 / (E Iy) ~ 1e-4: the odd higher orders of the condensation below 1e-8
    assert (H(small) - H(-small)) @ a @ a / (2 * small) == pytest.approx(6 / (5 * l), rel=1e-7)


def test_the_bars_euler_loads_and_factors_by_hand():
    """The symmetric 3-PRS pushed up by fz alone (every bar in compression, by statics
    N = -(fz / 3) l / h, h the bar's height): the analytic factor is pi^2 E I_min / l^2 / |N|."""
    from compare.casefiles.case import FemOptions
    from compare.studies.lower_loaded import bar_buckling

    machine = symmetric_prs()
    config = solve_prs(machine, np.array([[-0.3, 0.0, 0.0]]), "+++")
    fz = 5e4
    out = prs_loaded_stiffness(config, np.array([0.0, 0.0, fz, 0.0, 0.0, 0.0]))
    h = np.sqrt(0.4**2 - 0.1**2)
    assert out["axial"][0] == pytest.approx(np.full(3, -fz / 3 * 0.4 / h), rel=1e-12)

    case = type("Case", (), {"machine": type("M", (), {"kind": "3-PRS", "model": machine}), "fem": FemOptions()})
    loads, factors = bar_buckling(case, config, out["axial"])
    P_cr = np.pi**2 * E * IY / 0.4**2  # IY < IZ
    assert loads[0] == pytest.approx(np.full(3, P_cr), rel=1e-9)
    assert factors[0] == pytest.approx(P_cr / (fz / 3 * 0.4 / h), rel=1e-9)


@pytest.mark.slow
def test_the_frame_buckling_factor_halves_when_the_load_doubles():
    """The same pushed 3-PRS: the FE frame's linearized buckling factor exists and halves when
    the wrench doubles (K phi = -lambda K_G(W) phi, K_G linear in W)."""
    machine = symmetric_prs()
    config = solve_prs(machine, np.array([[-0.3, 0.0, 0.0]]), "+++")
    one, two = lower_fem_buckling(machine, config, [0.0, 0.0, 5e4, 0.0, 0.0, 0.0]), \
        lower_fem_buckling(machine, config, [0.0, 0.0, 1e5, 0.0, 0.0, 0.0])
    assert np.isfinite(one[0]) and two[0] == pytest.approx(one[0] / 2, rel=1e-9)


@pytest.mark.parametrize("name", ["3prs", pytest.param("tricept", marks=pytest.mark.slow),
                                  pytest.param("delta", marks=pytest.mark.slow)])
def test_cli_loaded_pose_report_of_the_shipped_machines(name, capsys):
    """--loaded --format json: the full-mobility keys, FE = analytic in the loaded K to 1e-6
    (the FE's second-order forces against the statics': a second-order gap), a verdict."""
    assert main([str(CASES / f"{name}.yaml"), "--loaded", "--format", "json"]) == 0
    loaded = json.loads(capsys.readouterr().out)["loaded"]
    assert set(loaded) == {"tolerance", "models", "notes", "difference", "verdict", "buckling"}
    assert set(loaded["models"]["fem"]) == {"stiffness", "compliance", "stiffness_change", "relative_change",
                                            "joint_forces", "deflection"}
    assert loaded["difference"]["max_relative"] < 1e-6
    assert loaded["verdict"].startswith("the linear answer holds at this load")
    fe, an = loaded["models"]["fem"]["joint_forces"], loaded["models"]["analytic"]["joint_forces"]
    assert np.allclose(fe, an, rtol=1e-3, atol=1e-6 * np.abs(an).max())


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(3))
def test_loaded_machines_equal_the_fe_tangent_on_more_random_machines(seed):
    """As the default tests, more seeds and meshes of 1-3 elements, both kinds."""
    rng = np.random.default_rng(10 + seed)
    elements = int(rng.integers(1, 4))
    machine = random_prs(rng)
    config = solve_prs(machine, prs_poses(rng, 2), "---")
    W = rng.normal(size=6) * SCALE * 1e5
    K = prs_loaded_stiffness(config, W, elements)["stiffness"]
    K0 = np.linalg.inv(reduce_machine(prs_chains(config), config.points["P"], machine.size).compliance)
    fe = lower_fem_loaded(machine, config, W, elements=elements, second_order=False)["stiffness"]
    assert max(a / b for a, b in zip(_gaps(K, fe, K0), (1e-9, 1e-7))) < 1
    tricept = random_tricept(rng)
    config = solve_tricept(tricept, tricept_poses(rng, 2))
    P = config.legs.points["P"]
    K = tricept_loaded_stiffness(config, W, leg_stiffness(central_chain(config), P, tricept.size))["stiffness"]
    K0 = np.linalg.inv(reduce_machine(tricept_chains(config), P, tricept.size).compliance)
    fe = lower_fem_loaded(tricept, config, W, elements=elements, second_order=False)["stiffness"]
    assert max(a / b for a, b in zip(_gaps(K, fe, K0), (1e-9, 1e-7))) < 1


@pytest.mark.slow
def test_cli_loaded_map_of_the_shipped_3prs(tmp_path, capsys):
    """The shipped 5 x 5 slice map with --loaded: every point checked, the full-mobility JSON
    keys, the --loaded CSV columns, FE = analytic (second-order gap) below 1e-6 everywhere; --out
    writes the loaded and buckling figures."""
    assert main([str(CASES / "3prs_workspace.yaml"), "--loaded", "--format", "json", "--quiet"]) == 0
    loaded = json.loads(capsys.readouterr().out)["loaded"]
    assert loaded["checked"] == 25 and loaded["failing"] == 0
    assert {"largest_change", "fem_vs_analytic_max", "points", "verdict", "buckling"} <= set(loaded)
    assert max(v for v in loaded["points"]["fem_vs_analytic"] if v is not None) < 1e-6
    assert set(loaded["buckling"]["smallest"]) == {"analytic", "fem"}
    assert main([str(CASES / "3prs_workspace.yaml"), "--loaded", "--format", "csv", "--quiet"]) == 0
    header = capsys.readouterr().out.splitlines()[0].split(",")
    assert {"loaded_change_analytic", "loaded_fem_vs_analytic", "loaded_ok", "buckling_factor_fem"} <= set(header)
    assert main([str(CASES / "3prs_workspace.yaml"), "--loaded", "--quiet", "--out", str(tmp_path / "out")]) == 0
    assert {"3prs_workspace_loaded.png", "3prs_workspace_buckling.png"} <= {p.name for p in (tmp_path / "out").iterdir()}


def test_cli_refuses_loaded_with_rigid_rods_by_key_path(tmp_path, capsys):
    """A Delta leg whose parallelogram has no section (rigid rods: a rigid loop): exit 2, the
    key path, no traceback."""
    text = (CASES / "delta.yaml").read_text()
    section = ", E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.016, t: 0.0015}"
    assert section in text
    path = tmp_path / "rigid.yaml"
    path.write_text(text.replace(section, "", 1))
    assert main([str(path), "--loaded"]) == 2
    err = capsys.readouterr().err
    assert "machine.legs[0].parallelogram: --loaded needs the part's section" in err and "Traceback" not in err
