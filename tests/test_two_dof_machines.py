"""2-DOF machines with a point platform -- the five-bar (2-RRR) and the biglide (2-PRR): two legs
whose bars meet in a revolute at the tool point P, A, C and K of 2 x 2 (issue 20, "Planar,
complete: 2-DOF machines").

The references are independent of the code under test: the FE model on :mod:`fem` against the
generic closed form (another code), K = J^T diag(k) J for rigid links with J = dq/dx from this
file's own inverse kinematics by central differences (Gosselin 1990, "Stiffness mapping for
parallel manipulators", IEEE T-RA 6(3): virtual work of the actuators alone), the mirror
symmetry of a symmetric five-bar, and the point mass on K.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest

from analytic.geometry import LinearLaw
from analytic.planar import Bar, Crank, DescriptionError, Drive, Leg, PlanarMachine, analyze_machine, solve_legs
from compare.cli import main as cli
from compare.casefiles import yaml12
from compare.casefiles.case import FemOptions, load_case, parse_case
from compare.casefiles.errors import CaseError
from compare.models.described_fem import analyze_machine_fem, analyze_machine_fem_batch
from conftest import CASES

SHIPPED = ["five-bar", "biglide", "five-bar_workspace", "biglide_workspace"]
TYPES = [("RRR", "RRR"), ("PRR", "PRR"), ("RRR", "PRR")]


def _unit(angle: float) -> np.ndarray:
    return np.array([np.cos(angle), np.sin(angle)])


def random_point_machine(types, rng: np.random.Generator, rigid: bool = False) -> tuple[PlanarMachine, str]:
    """Two legs of ``types`` assembled with P at the origin (home): random bases and rails on
    either side, random link lengths, sections and drives; ``rigid``: the drives alone comply.
    Returns the machine and the branch it is assembled in at home."""
    legs, branch = [], ""
    for k, kind in enumerate(types):
        side = np.pi * k + rng.uniform(-0.5, 0.5)  # leg 1 towards +y, leg 2 towards -y
        E = rng.uniform(1.5e11, 2.2e11)
        bar = None if rigid else Bar(E, LinearLaw(*rng.uniform(2e-4, 6e-4, 2)),
                                     LinearLaw(*rng.uniform(1e-9, 6e-9, 2)) if rng.random() < 0.5 else None,
                                     int(rng.integers(1, 3)))
        if kind == "RRR":
            B = rng.uniform(0.25, 0.4) * _unit(side - 0.6)
            l1 = rng.uniform(0.2, 0.3)
            D = float(np.hypot(*B))
            e = -B / D                                          # from B towards P
            turn = rng.choice([-1.0, 1.0]) * rng.uniform(0.6, 1.2)
            elbow = B + l1 * (np.cos(turn) * e + np.sin(turn) * np.array([-e[1], e[0]]))
            l2 = float(np.hypot(*elbow))
            branch += "+" if turn > 0 else "-"
            crank = None if rigid else Crank(E, LinearLaw(*rng.uniform(4e-4, 8e-4, 2)),
                                             LinearLaw(*rng.uniform(2e-9, 8e-9, 2)))
            legs.append(Leg("RRR", "P", base=tuple(B), crank_length=l1, bar_length=l2,
                            drive=Drive("rotary", rng.uniform(2e4, 8e4)), bar=bar, crank=crank))
        else:
            d = _unit(np.pi / 2 + rng.uniform(-0.5, 0.5))       # a rail roughly along z
            up = rng.uniform(0.2, 1.2)                          # the bars 0.74 to 2.74 rad apart: not collinear
            R = rng.uniform(0.2, 0.35) * _unit(up if k == 0 else np.pi - up)   # the bar's proximal revolute
            offset = rng.uniform(-0.04, 0.04, 2)
            G = R - offset - rng.uniform(-0.2, 0.2) * d
            length = float(np.hypot(*R))
            w = -G - offset
            q0 = float((R - G - offset) @ d)
            branch += "+" if q0 >= w @ d else "-"
            legs.append(Leg("PRR", "P", base=tuple(G), rail=tuple(d), offset=tuple(offset), bar_length=length,
                            drive=Drive("linear", rng.uniform(1e6, 5e6)), bar=bar))
    return PlanarMachine(tuple(legs), {"P": (0.0, 0.0)}, {}, "-".join(types)).check(), branch


def random_point_poses(machine, branch, n, rng, max_condition=1e4) -> np.ndarray:
    """n poses (y, z) near home that both legs reach with cond(A) below ``max_condition``."""
    from analytic.linalg2 import inv_and_condition
    from analytic.planar.model import force_matrix

    poses = rng.uniform(-0.02, 0.02, (8 * n, 2))
    config = solve_legs(machine, poses, branch, strict=False)
    ok = config.reachable
    cond = np.full(len(poses), np.inf)
    cond[ok] = inv_and_condition(force_matrix(config.take(ok)))[1]
    good = poses[cond < max_condition]
    assert len(good) >= n
    return good[:n]


def own_actuated_joints(machine: PlanarMachine, branch: str, x: np.ndarray) -> np.ndarray:
    """q (2,) at the point x, by this file's own inverse kinematics (not analytic.planar's):
    RRR -- the crank angle from the law of cosines; PRR -- the root of the slider's quadratic
    |G + o + q d - x|^2 = l^2 on the branch's side."""
    q = []
    for leg, sign in zip(machine.legs, branch):
        s = 1.0 if sign == "+" else -1.0
        if leg.type == "RRR":
            v = x - np.array(leg.base)
            D = np.hypot(*v)
            alpha = np.arccos((leg.crank_length**2 + D**2 - leg.bar_length**2) / (2 * leg.crank_length * D))
            q.append(np.arctan2(v[1], v[0]) + s * alpha)       # "+": the elbow to the left of B -> x
        else:
            d, c = np.array(leg.rail), np.array(leg.base) + np.array(leg.offset) - x
            b, cc = 2 * d @ c, c @ c - leg.bar_length**2        # q^2 + b q + cc = 0
            q.append((-b + s * np.sqrt(b * b - 4 * cc)) / 2)
    return np.array(q)


def _max_rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(a)))


@pytest.mark.parametrize("types", TYPES, ids=["-".join(t) for t in TYPES])
def test_fe_equals_the_generic_closed_form_for_random_point_platform_machines(types):
    """Batched and single-model FE = the generic analytic model to 1e-9 (deflection, C, K, leg
    forces, energies) over random geometry, sections, drives, poses and every branch, 1 to 9
    elements per bar: two independent codes of the same assumptions."""
    rng = np.random.default_rng(TYPES.index(types))
    for draw in range(2):
        machine, home = random_point_machine(types, rng)
        for branch in machine.branches:
            poses = random_point_poses(machine, home, 3, rng)
            config = solve_legs(machine, poses, branch, strict=False)
            keep = config.reachable
            if not keep.any():
                continue
            W = rng.uniform(-500, 500, 2)
            try:
                an = analyze_machine(machine, poses[keep], W, branch, max_condition=1e4)
            except ValueError:  # this branch is singular somewhere near home: another draw covers it
                continue
            options = FemOptions(elements_per_bar=int(rng.integers(1, 10)))
            fems = [analyze_machine_fem_batch(machine, an.config, W, options)]
            if branch == home:  # the single-model path (the VTK files'), its first pose
                fems.append(analyze_machine_fem(machine, an.config.take(slice(0, 1)), W, options))
            for fe in fems:
                assert fe.compliance.shape[1:] == (2, 2) and fe.stiffness.shape[1:] == (2, 2)
                for name in ("displacement", "compliance", "stiffness", "joint_forces", "energies"):
                    a, f = getattr(an, name)[:len(fe.stiffness)], getattr(fe, name)
                    assert _max_rel(a, f) < 1e-9, (types, draw, branch, name)


@pytest.mark.parametrize("types", TYPES, ids=["-".join(t) for t in TYPES])
def test_rigid_links_give_k_equal_jt_diag_k_j(types):
    """Rigid cranks and bars, compliant drives only: K = J^T diag(k) J (Gosselin 1990), J = dq/dx
    by central differences of this file's own inverse kinematics."""
    rng = np.random.default_rng(7 + TYPES.index(types))
    for _ in range(3):
        machine, branch = random_point_machine(types, rng, rigid=True)
        x = random_point_poses(machine, branch, 1, rng)[0]
        h = 1e-6
        J = np.column_stack([(own_actuated_joints(machine, branch, x + h * e) -
                              own_actuated_joints(machine, branch, x - h * e)) / (2 * h) for e in np.eye(2)])
        k = np.array([leg.drive.stiffness for leg in machine.legs])
        K = analyze_machine(machine, x, [1.0, 0.0], branch).stiffness[0]
        assert _max_rel(J.T @ np.diag(k) @ J, K) < 1e-7


def symmetric_five_bar(rigid: bool = False) -> PlanarMachine:
    cr = None if rigid else Crank(2e11, LinearLaw(1.2e-3, 1.0e-3), LinearLaw(4e-7, 3e-7))
    bar = Bar(2e11, LinearLaw(3e-4, 2e-4))
    legs = tuple(Leg("RRR", "P", base=(s * 0.15, 0.0), crank_length=0.25, bar_length=0.3,
                     drive=Drive("rotary", 1e6), bar=bar, crank=cr) for s in (1.0, -1.0))
    return PlanarMachine(legs, {"P": (0.0, 0.0)}).check()


@pytest.mark.parametrize("branch", ["-+", "+-"])
def test_a_symmetric_five_bar_on_its_axis_has_no_y_z_coupling(branch):
    """The five-bar with its bases at (+/-0.15, 0) is its own mirror image in the z axis
    (y -> -y), leg 1 turning into leg 2; the elbows keep their sides only if leg 1's branch
    sign is leg 2's opposite (the sign is measured from B -> P, which the mirror turns the
    other way round), so "-+" and "+-" are symmetric configurations.  At a pose on the axis
    (y = 0) the mirror S = diag(-1, 1) maps the machine and its deflections onto themselves:
    K = S K S, i.e. K_yz = -K_yz = 0.  Both models, with bending cranks and tapered bars."""
    machine = symmetric_five_bar()
    pose = np.array([[0.0, 0.35], [0.0, 0.42]])
    an = analyze_machine(machine, pose, [100.0, -200.0], branch)
    for fe in (an, analyze_machine_fem_batch(machine, an.config, [100.0, -200.0], FemOptions())):
        K = fe.stiffness
        assert np.all(np.abs(K[:, 0, 1]) < 1e-12 * np.abs(K).max(axis=(1, 2)))
        assert np.all(np.abs(K[:, 1, 0]) < 1e-12 * np.abs(K).max(axis=(1, 2)))
    off = analyze_machine(machine, [[0.03, 0.35]], [1.0, 0.0], branch).stiffness[0]
    assert abs(off[0, 1]) > 1e-3 * np.abs(off).max()  # off the axis the coupling is there: the test can fail


def test_modes_of_a_point_mass_on_k_in_both_models():
    """A point mass m at P on massless legs: f = sqrt(eig(K) / m) / (2 pi) -- the analytic model
    and the FE modal solve (its own mass and stiffness matrices) give it to 1e-9."""
    from compare.studies.dynamics import Masses, analytic_frequencies, fem_modes

    data = yaml12.load((CASES / "machines" / "five-bar.yaml").read_text()).data
    data["masses"] = {"platform": {"m": 5.0}}
    case = parse_case(data)
    an = analyze_machine(case.machine, case.pose, case.wrench, case.branch)
    expected = np.sqrt(np.linalg.eigvalsh(an.stiffness[0]) / 5.0) / (2 * np.pi)
    assert np.allclose(analytic_frequencies(an.stiffness, Masses(platform=(5.0, 0.0)), [0.0])[0], expected,
                       rtol=1e-12)
    modal, _ = fem_modes(case, an.config, case.masses, 2)
    assert np.allclose(modal.frequencies[:2], expected, rtol=1e-9)


def test_the_point_platform_indices_leave_the_rotational_ones_out():
    """C, K (2, 2): the compliance ellipse's semi-axes are C's eigenvalues, the worst |dP| under
    |f| <= F is F times the larger (the spectral norm), k_rot, coupled_compliance and
    worst_rotation are absent (not 0)."""
    from analytic.indices import local_indices

    C = np.array([[[2e-8, 5e-9], [5e-9, 1e-8]]])
    out = local_indices(C, np.linalg.inv(C), 300.0, 0.0, 1.0)
    w = np.linalg.eigvalsh(C[0])
    assert not {"k_rot", "coupled_compliance", "worst_rotation"} & set(out)
    assert np.isclose(out["ellipse_major"][0], w[1]) and np.isclose(out["ellipse_minor"][0], w[0])
    assert np.isclose(out["worst_deflection"][0], 300.0 * w[1])
    assert np.isclose(out["k_trans_min"][0], 1 / w[1])


def _run(argv, capsys) -> tuple[int, str, str]:
    code = cli.run(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("name", ["five-bar", "biglide"])
def test_shipped_point_platform_cases_report_vectors_of_two(name):
    """The shipped five-bar and biglide (whose --check 1e-9 tests/test_trajectories_and_workspace.py
    runs with every case file): the JSON has the pose {y, z}, the wrench {fy, fz}, deflections of
    two and 2 x 2 C and K, FE = analytic to 1e-9, no rotational index and no spec moment."""
    from compare.studies.report import build_report
    from compare.studies.pose import run_case

    report = build_report(run_case(load_case(CASES / "machines" / f"{name}.yaml"), views=False))
    assert set(report["pose"]) == {"y", "z"} and set(report["wrench"]) == {"fy", "fz"}
    assert report["machine"]["dof"] == 2 and report["difference"]["max_relative"] < 1e-9
    for model in report["models"].values():
        assert len(model["displacement"]) == 2
        assert np.shape(model["compliance"]) == (2, 2) and np.shape(model["stiffness"]) == (2, 2)
    assert "k_rot" not in report["indices"] and "worst_rotation" not in report["indices"]
    assert report["spec"]["moment"] is None


def test_out_writes_the_vtk_files_and_the_figure_of_a_five_bar(capsys, tmp_path):
    """--out: the VTK files of the wrench and of the two unit forces (no unit moment: nothing
    loads a point platform with one), the series file and the figure; the text report of two
    components (no dphi row)."""
    code, _, err = _run(["cases/machines/five-bar.yaml", "--out", str(tmp_path), "--quiet"], capsys)
    assert code == 0, err
    files = {p.name for p in tmp_path.iterdir()}
    assert {"five-bar.vtu", "five-bar_unit_fy.vtu", "five-bar_unit_fz.vtu", "five-bar.pvd", "five-bar.png"} <= files
    assert "five-bar_unit_mx.vtu" not in files
    text = (tmp_path / "five-bar.txt").read_text()
    assert "dy (m)" in text and "dphi" not in text and "phi =" not in text


@pytest.mark.parametrize("name", ["five-bar_workspace", "biglide_workspace"])
def test_point_platform_maps_have_no_phi_and_agree(name):
    """The shipped maps on a coarser grid (11 x 11): FE = analytic to 1e-9 at every valid point,
    no phi in the grid or the regular workspace, a regular workspace found, no rotational index."""
    from compare.studies import workspace
    from compare.studies.sweep import run_sweep

    data = _data(name)
    data["workspace"]["y"]["points"] = data["workspace"]["z"]["points"] = 11
    sweep = run_sweep(parse_case(data), progress=False)
    summary = workspace.summary(sweep)
    assert summary["valid"] > 0 and summary["max_difference_relative"]["value"] < 1e-9
    assert "phi" not in summary["grid"] and "phi" not in summary["regular_workspace"]
    assert summary["regular_workspace"]["circle"]["radius"] > 0
    assert "mean_k_rot" not in summary["indices"] and "mean_kh_min" in summary["indices"]
    assert "phi_rad" not in workspace.points_csv(sweep).splitlines()[0]
    fig = workspace.figure_maps(sweep)  # no "rotation free" on a point platform: K is 2x2
    titles = [ax.get_title() for ax in fig.axes]
    assert any("eig. of K" in t for t in titles) and not any("rotation free" in t for t in titles)
    import matplotlib.pyplot as plt

    plt.close(fig)


def _data(name="five-bar") -> dict:
    return copy.deepcopy(yaml12.load((CASES / "machines" / f"{name}.yaml").read_text()).data)


def _bad(edit):
    data = _data()
    edit(data)
    return data


BAD = {
    "machine.legs[1].type": lambda d: d["machine"]["legs"][1].update({"type": "PPR"}),
    "machine.legs[0].platform": lambda d: d["machine"]["legs"][0].update({"platform": "A"}),
    "machine.platform.points.A": lambda d: d["machine"].update({"platform": {"points": {"A": [0.1, 0.0]}}}),
    "pose.phi_deg": lambda d: d["pose"].update({"phi_deg": 0.0}),
    "wrench.mx": lambda d: d["wrench"].update({"mx": 1.0}),
    "spec.moment": lambda d: d.update({"spec": {"force": 100.0, "moment": 1.0}}),
    "masses.platform.J": lambda d: d.update({"masses": {"platform": {"m": 1.0, "J": 0.1}}}),
    "detail.platform": lambda d: d.update({"detail": {"platform": True}}),
    "reference.paper.dphi_deg": lambda d: d.update({"reference": {"paper": {"dy": 1e-5, "dphi_deg": 0.1}}}),
    "machine.legs": lambda d: d["machine"]["legs"].append(copy.deepcopy(d["machine"]["legs"][0])) or
    d["machine"]["legs"].append(copy.deepcopy(d["machine"]["legs"][0])),
}


@pytest.mark.parametrize("key", list(BAD))
def test_bad_point_platform_descriptions_are_refused_by_key(key):
    """A PPR (or RPR) leg on a point platform, legs not meeting at P, platform points besides P,
    a phi, a moment, a rotation or a rotational inertia on a point platform, four legs:
    CaseError naming the key path."""
    with pytest.raises(CaseError) as info:
        parse_case(_bad(BAD[key]))
    assert str(info.value).startswith(key), str(info.value)


def test_a_bad_point_platform_case_exits_2_with_one_line(tmp_path, capsys):
    """On the command line: exit code 2, one line naming the key, no traceback."""
    path = tmp_path / "bad.yaml"
    data = _bad(BAD["wrench.mx"])
    import yaml

    path.write_text(yaml.safe_dump(data))
    code, out, err = _run([str(path)], capsys)
    assert code == 2 and "wrench.mx" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_the_description_refuses_an_rpr_leg_and_legs_apart_on_a_point_platform():
    """analytic.planar itself (without the case loader): DescriptionError naming the key."""
    rrr = Leg("RRR", "P", base=(0.15, 0.0), crank_length=0.25, bar_length=0.3, drive=Drive("rotary", 1e6))
    rpr = Leg("RPR", "P", base=(-0.15, 0.0), drive=Drive("linear", 1e6))
    with pytest.raises(DescriptionError, match=r"legs\[1\]\.type"):
        PlanarMachine((rrr, rpr), {"P": (0.0, 0.0)}).check()
    apart = Leg("RRR", "A", base=(-0.15, 0.0), crank_length=0.25, bar_length=0.3, drive=Drive("rotary", 1e6))
    with pytest.raises(DescriptionError, match=r"platform\.points\.A"):
        PlanarMachine((rrr, apart), {"P": (0.0, 0.0), "A": (0.05, 0.0)}).check()


def test_a_design_study_of_the_five_bar_evaluates_with_a_point_mass(tmp_path):
    """A design row of the five-bar (evaluated in-process, as one Dask task does): the moving
    mass by hand -- rho A l over two bars and two cranks plus the 5 kg point mass; the
    stiffness index columns that do not apply to a point (k_rot, worst_rotation) are NaN (left
    out, never 0), the others finite; FE = analytic to 1e-9."""
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.spec import parse_design

    base = _data("five-bar_workspace")
    base["workspace"]["y"]["points"] = base["workspace"]["z"]["points"] = 5
    base["masses"] = {"platform": {"m": 5.0}, "bar_density": 7850.0, "crank_density": 7850.0}
    data = {"name": "five-bar design", "study": "design", "base": base,
            "parameters": {"crank_length": {"keys": ["machine.legs[0].crank.length", "machine.legs[1].crank.length"],
                                            "values": [0.25]}},
            "sampling": {"method": "grid"}, "models": ["analytic", "fem"], "regular_workspace": False,
            "objectives": {"min_k_trans_min_fem": "max", "moving_mass_kg": "min"}}
    study = parse_design(data, tmp_path / "d.yaml")
    (row,) = Evaluator.of(study).rows(study.ids, study.values)
    assert row["status"] == "ok", row["status"]
    assert row["moving_mass_kg"] == pytest.approx(5.0 + 2 * 7850.0 * (3.0e-4 * 0.3 + 1.2e-3 * 0.25), rel=1e-12)
    assert np.isnan(row["mean_k_rot_fem"]) and np.isnan(row["max_worst_rotation_analytic"])
    assert row["min_k_trans_min_fem"] > 0 and row["fem_vs_analytic_max"] < 1e-9


def test_a_point_platform_trajectory_from_a_csv_of_y_and_z(tmp_path):
    """A trajectory CSV of a point platform has the columns y and z only: its points CSV has no
    phi or dphi column, FE = analytic along it; a phi_deg column is refused naming the file."""
    from compare.studies import trajectory
    from compare.studies.sweep import run_sweep

    (tmp_path / "path.csv").write_text("y,z\n0.0,0.40\n0.01,0.41\n-0.01,0.39\n")
    data = _data()
    del data["pose"]
    data["trajectory"] = {"csv": "path.csv", "branch": "-+"}
    sweep = run_sweep(parse_case(data, tmp_path / "t.yaml"), progress=False)
    header = trajectory.points_csv(sweep).splitlines()[0].split(",")
    assert {"y_m", "z_m", "dy_fem_m", "dz_fem_m"} <= set(header) and not [h for h in header if "phi" in h]
    summary = trajectory.summary(sweep)
    assert summary["valid"] == 3 and summary["max_difference"]["relative"] < 1e-9
    assert set(summary["maxima"]["analytic"]) == {"dy", "dz"}
    (tmp_path / "path.csv").write_text("y,z,phi_deg\n0.0,0.40,0\n")
    with pytest.raises(CaseError, match="phi_deg"):
        parse_case(data, tmp_path / "t.yaml")


def test_a_point_platform_map_out_of_reach_everywhere_reports_no_valid_point():
    """No pose reached: both models at no pose keep the point platform's shapes (2, 2), and the
    map says 0 valid points instead of failing on (0, 3) against (0, 2) arrays."""
    from compare.studies import workspace
    from compare.studies.sweep import run_sweep

    data = _data("five-bar_workspace")
    data["workspace"]["y"] = data["workspace"]["z"] = {"start": 2.0, "stop": 2.1, "points": 2}
    sweep = run_sweep(parse_case(data), progress=False)
    assert sweep.fem.stiffness.shape == (0, 2, 2) and workspace.summary(sweep)["valid"] == 0
