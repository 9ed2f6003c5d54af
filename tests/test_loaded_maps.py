"""``--loaded`` on trajectories and maps (issue 25): the per-point loaded stiffness of both models,
the verdict count, the buckling margins, ``analysis: {loaded: true}``, and the outputs without
``--loaded`` unchanged."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from compare.__main__ import main

CASES = Path(__file__).resolve().parents[1] / "cases"


def _run(capsys, path, *flags) -> tuple[int, str, str]:
    code = main([str(path), "--quiet", *flags])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _write(tmp_path, doc: dict, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _trajectory_of(doc: dict, second: dict) -> dict:
    """The pose case ``doc`` as a trajectory of its own pose, then ``second``."""
    doc = dict(doc)
    pose = dict(doc.pop("pose"))
    branch = pose.pop("branch", None)
    doc["trajectory"] = {"poses": [pose, second], **({"branch": branch} if branch else {})}
    return doc


SECOND = {"machines/3rpr.yaml": {"y": 0.0, "z": 0.01, "phi_deg": 0.0},
          "case1.yaml": {"y": 0.1, "z": 0.35, "phi_deg": 10.0},
          "machines/6ups-cubic.yaml": {"x": 0.01, "y": 0.0, "z": 0.0, "rx_deg": 0.0, "ry_deg": 0.0, "rz_deg": 2.0}}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n.startswith("machines/6") else n
                                  for n in SECOND])
def test_loaded_trajectory_first_point_equals_the_pose_report(capsys, tmp_path, name):
    """The loaded trajectory's first point (a 3-RPR, the 2PRR-PPR of the paper through its
    generic description, a 6-UPS) carries the pose report's --loaded numbers at that pose: both
    models' loaded K, their changes from the linear K, FE vs analytic, the FE's second-order and
    co-rotational deflection changes with the latter's status, and the buckling factors (the
    same models; source: the pose report)."""
    doc = yaml.safe_load((CASES / name).read_text())
    code, out, _ = _run(capsys, CASES / name, "--loaded", "--format", "json")
    assert code == 0
    pose = json.loads(out)["loaded"]
    code, out, _ = _run(capsys, _write(tmp_path, _trajectory_of(doc, SECOND[name])), "--loaded", "--format", "json")
    assert code == 0
    loaded = json.loads(out)["loaded"]
    p = loaded["points"]
    assert loaded["checked"] == 2
    for model in ("analytic", "fem"):
        m = pose["models"][model]
        K = np.array(p["stiffness"][model]["loaded"][0])
        assert np.allclose(K, m["stiffness"], rtol=1e-12, atol=1e-12 * np.abs(K).max())
        assert np.allclose(np.array(p["stiffness"][model]["loaded"][0]) - np.array(p["stiffness"][model]["linear"][0]),
                           m["stiffness_change"], rtol=0, atol=1e-9 * np.abs(K).max())
        assert p["relative_change"][model][0] == pytest.approx(m["relative_change"], rel=1e-9)
        assert np.allclose(p["joint_forces"][model][0], m["joint_forces"], rtol=1e-12, atol=1e-9)
    assert p["fem_vs_analytic"][0] == pytest.approx(pose["difference"]["max_relative"], rel=1e-6, abs=1e-15)
    assert p["deflection_change_fem"][0] == pytest.approx(pose["models"]["fem"]["deflection"]["relative_change"],
                                                          rel=1e-9)
    b = loaded["buckling"]["points"]
    assert b["factor"]["analytic"][0] == pytest.approx(pose["buckling"]["analytic"]["factor"], rel=1e-12) \
        if pose["buckling"]["analytic"]["factor"] is not None else b["factor"]["analytic"][0] is None
    assert b["first_leg"][0] == pose["buckling"]["analytic"]["first_leg"]
    fe = pose["buckling"]["fem"]["factor"]
    assert (b["factor"]["fem"][0] is None) if fe is None else b["factor"]["fem"][0] == pytest.approx(fe, rel=1e-9)
    assert p["ok"][0] == (1 if pose["verdict"].startswith("the linear answer holds") else 0)
    d = pose["models"]["fem"]["deflection"]  # the co-rotational solve, planar or spatial (6-UPS)
    assert p["nonlinear_status"][0] == d["nonlinear_status"] == "converged"
    assert p["deflection_change_fem_nonlinear"][0] == pytest.approx(d["nonlinear_relative_change"], rel=1e-9)


BAR = {"length": 0.5, "E": 2.0e11, "area": 5.0e-6, "inertia": 1.0e-10}  # EA / l = 2e6 N/m
HANGING = {  # a point platform hung from two PRR legs on rigid sliders (no drive): two bars
    "name": "2-PRR hanging point platform",
    "machine": {"ground": {"points": {"G1": [0.3, 0.0], "G2": [-0.3, 0.0]}},
                "legs": [{"type": "PRR", "actuated": 1, "rail": {"origin": "G1", "direction": [0.0, 1.0]},
                          "bar": dict(BAR), "platform": "P"},
                         {"type": "PRR", "actuated": 1, "rail": {"origin": "G2", "direction": [0.0, 1.0]},
                          "bar": dict(BAR), "platform": "P"}]},
    "trajectory": {"poses": [{"y": 0.0, "z": 0.0}, {"y": 0.02, "z": 0.0}], "branch": "++"},
    "wrench": {"fy": 0.0, "fz": -1000.0},
}


def test_loaded_stiffness_of_two_force_legs_is_the_string_stiffness_by_hand(capsys, tmp_path):
    """Hand calculation at P = (0, 0), the sliders held rigidly at (+-0.3, 0.4): bars of L = 0.5 m
    and EA / L = k = 2e6 N/m along u = (+-0.6, 0.8), each in tension F = 1000 / (2 x 0.8) = 625 N;
    K = sum k u u^T + (F / L) (I - u u^T) (the string stiffness of
    a bar under tension, Przemieniecki 1968, ch. 15) = diag(1.44e6 + 1600, 2.56e6 + 900) N/m; the
    linear K = diag(1.44e6, 2.56e6).  Both models, at the trajectory's first point."""
    code, out, _ = _run(capsys, _write(tmp_path, HANGING), "--loaded", "--format", "json")
    assert code == 0
    p = json.loads(out)["loaded"]["points"]
    hand = np.diag([1.44e6 + 1600.0, 2.56e6 + 900.0])
    assert np.allclose(p["joint_forces"]["analytic"][0], [625.0, 625.0], rtol=1e-12)
    assert np.allclose(p["stiffness"]["analytic"]["loaded"][0], hand, rtol=1e-12, atol=1e-6)
    assert p["relative_change"]["analytic"][0] == pytest.approx(1600.0 / 1.44e6, rel=1e-9)  # along y
    # the FE's second-order state: its geometry and forces moved by the deflection (0.4 mm over
    # 0.5 m, ~1e-3), the string term F / L with them
    assert np.allclose(p["stiffness"]["fem"]["linear"][0], np.diag([1.44e6, 2.56e6]), rtol=1e-9, atol=1e-6)
    assert np.allclose(p["joint_forces"]["fem"][0], [625.0, 625.0], rtol=1e-3)
    change = np.diag(np.array(p["stiffness"]["fem"]["loaded"][0]) - np.array(p["stiffness"]["fem"]["linear"][0]))
    assert np.allclose(change, [1600.0, 900.0], rtol=1e-3)
    from compare.studies.loaded_maps import with_loaded_columns

    csv = with_loaded_columns("index\n0\n1\n", json.loads(out)["loaded"]).splitlines()  # a point platform's names
    names = csv[0].split(",")
    assert names[names.index("K_dy_dy_N_per_m_loaded_analytic")] and "K_dphi_dphi_N_m_per_rad_loaded_analytic" not in names
    assert float(csv[1].split(",")[names.index("K_dy_dy_N_per_m_loaded_analytic")]) == pytest.approx(1441600.0, rel=1e-12)


BIGLIDE_E, BIGLIDE_I, BIGLIDE_L = 200.0e9, 2.5e-9, 0.35


def _biglide_up(fz: float) -> dict:
    doc = yaml.safe_load((CASES / "machines/biglide.yaml").read_text())
    doc.pop("pose")
    doc["trajectory"] = {"poses": [{"y": 0.0, "z": 0.0}, {"y": 0.03, "z": 0.0}], "branch": "++"}
    doc["wrench"] = {"fy": 0.0, "fz": fz}
    return doc


def test_buckling_margin_is_the_euler_load_over_the_leg_force(capsys, tmp_path):
    """The biglide at its symmetric pose (sliders above P) pushed up by fz = 1000 N: each bar
    (l = 0.35 m at 0.2 m across, sin = sqrt(0.35^2 - 0.2^2) / 0.35) carries the compression
    fz / (2 sin); it buckles at pi^2 E I / l^2 (Euler, pinned at both ends), so the margin is
    pi^2 E I / l^2 / (fz / (2 sin)) -- the smallest over the path's two points is this one."""
    code, out, _ = _run(capsys, _write(tmp_path, _biglide_up(1000.0)), "--loaded", "--format", "json")
    assert code == 0
    b = json.loads(out)["loaded"]["buckling"]
    sin = math.sqrt(BIGLIDE_L**2 - 0.2**2) / BIGLIDE_L
    hand = math.pi**2 * BIGLIDE_E * BIGLIDE_I / BIGLIDE_L**2 / (1000.0 / (2 * sin))
    assert b["points"]["factor"]["analytic"][0] == pytest.approx(hand, rel=1e-9)
    assert b["points"]["first_leg"][0] in (1, 2)
    assert b["smallest"]["analytic"]["value"] <= hand * (1 + 1e-12)
    # the FE frame's linearized buckling of the same bars (beam elements): Euler's to the mesh
    assert b["points"]["factor"]["fem"][0] == pytest.approx(hand, rel=2e-3)


def _rpr_path(scale: float) -> dict:
    doc = yaml.safe_load((CASES / "machines/3rpr.yaml").read_text())
    doc.pop("pose")
    doc["trajectory"] = {"poses": [{"y": y, "z": -0.01, "phi_deg": 5.0} for y in (-0.06, -0.02, 0.02, 0.06)]}
    doc["wrench"] = {k: scale * v for k, v in doc["wrench"].items()}
    return doc


def test_verdict_counts_the_points_where_the_linear_answer_is_off(capsys, tmp_path):
    """The 3-RPR's legs are two-force bars of rigid length: its analytic K(F) - K_0 is linear in
    the forces (bar_hessian: u u^T / d + (F / L)(I - u u^T)), so under s times the wrench each
    point's analytic change is s times its change at 1x.  s is picked so that 1 % falls between
    the points' scaled changes: the report counts the points above it (the FE's change and
    deflection are far smaller here, ~1e-4 of it and below)."""
    code, out, _ = _run(capsys, _write(tmp_path, _rpr_path(1.0)), "--loaded", "--format", "json")
    assert code == 0
    changes = np.array(json.loads(out)["loaded"]["points"]["relative_change"]["analytic"])
    order = np.sort(changes)
    s = 0.01 / math.sqrt(order[1] * order[2])  # the 1 % line between the second and third smallest
    expected = int(np.sum(s * changes > 0.01))
    assert expected == 2
    code, out, _ = _run(capsys, _write(tmp_path, _rpr_path(s)), "--loaded", "--format", "json")
    assert code == 0
    loaded = json.loads(out)["loaded"]
    assert np.allclose(loaded["points"]["relative_change"]["analytic"], s * changes, rtol=1e-9)
    assert loaded["failing"] == expected
    assert loaded["points"]["ok"].count(0) == expected
    assert loaded["verdict"].startswith(f"the linear answer is off at the case's load at {expected} of 4 points")
    from compare.studies.trajectory import render_text

    text = " ".join(render_text(json.loads(out)).split())
    assert f"off at the case's load at {expected} of 4 points" in text


@pytest.mark.parametrize("fmt", ["json", "csv", "text"])
def test_planar_outputs_without_loaded_are_unchanged_by_it(capsys, tmp_path, fmt):
    """--loaded only adds: the JSON gains the key ``loaded``, the CSV columns at the end of each
    row, the text a block at the end; without it the output carries none of them (the same
    bytes as before --loaded took a study: the other keys, columns and lines are those of the
    study without it)."""
    path = _write(tmp_path, _rpr_path(1.0))
    code, plain, _ = _run(capsys, path, "--format", fmt)
    assert code == 0
    code, loaded, _ = _run(capsys, path, "--format", fmt, "--loaded")
    assert code == 0
    if fmt == "json":
        with_, without = json.loads(loaded), json.loads(plain)
        assert "loaded" not in without and with_.pop("loaded")
        assert with_ == without
    elif fmt == "csv":
        rows, base = loaded.splitlines(), plain.splitlines()
        assert len(rows) == len(base) == 5
        assert all(r.startswith(b + ",") for r, b in zip(rows, base))
        assert "loaded_change_analytic" in rows[0] and "buckling_factor_analytic" in rows[0]
        assert "loaded" not in base[0]
    else:
        assert loaded.startswith(plain.rstrip("\n")) and "--loaded" not in plain


def test_analysis_loaded_in_the_case_is_loaded_flag(capsys, tmp_path):
    """``analysis: {loaded: true}`` gives what --loaded gives; a value that is not a boolean is
    one line naming the key, exit 2."""
    doc = _rpr_path(1.0)
    code, flag, _ = _run(capsys, _write(tmp_path, doc), "--loaded", "--format", "json")
    doc["analysis"] = {"loaded": True}
    code2, key, _ = _run(capsys, _write(tmp_path, doc, "key.yaml"), "--format", "json")
    assert code == code2 == 0
    a, b = json.loads(flag), json.loads(key)
    a.pop("file"), b.pop("file")
    assert a == b
    doc["analysis"] = {"loaded": "yes"}
    code, out, err = _run(capsys, _write(tmp_path, doc, "bad.yaml"))
    assert code == 2 and out == ""
    assert "analysis.loaded: must be true or false" in err and "Traceback" not in err


def test_design_column_is_the_smallest_buckling_factor_of_the_sweep(tmp_path):
    """The design study's column ``buckling_factor_min_analytic``: the smallest analytic factor
    over the design's poses where its case says analysis.loaded (the biglide pushed up: the
    symmetric pose's hand value bounds it from above), NaN where it does not; the column is
    registered (objectives may name it, a parameter may not)."""
    from compare.casefiles.case import load_case
    from compare.studies.design.columns import columns, result_columns
    from compare.studies.loaded_buckling import design_values
    from compare.studies.sweep import run_sweep

    doc = _biglide_up(1000.0)
    assert math.isnan(design_values(run_sweep(load_case(_write(tmp_path, doc)), False, False))
                      ["buckling_factor_min_analytic"])
    doc["analysis"] = {"loaded": True}
    value = design_values(run_sweep(load_case(_write(tmp_path, doc, "on.yaml")), False, False))
    sin = math.sqrt(BIGLIDE_L**2 - 0.2**2) / BIGLIDE_L
    hand = math.pi**2 * BIGLIDE_E * BIGLIDE_I / BIGLIDE_L**2 / (1000.0 / (2 * sin))
    assert 0.5 * hand < value["buckling_factor_min_analytic"] <= hand * (1 + 1e-12)
    assert "buckling_factor_min_analytic" in columns([], ("analytic",), False, False)
    assert "buckling_factor_min_analytic" in result_columns()


def _small_map() -> dict:
    doc = yaml.safe_load((CASES / "machines/3rpr_workspace.yaml").read_text())
    doc["workspace"].update(y={"start": -0.05, "stop": 0.05, "points": 3}, z={"start": -0.05, "stop": 0.05, "points": 3})
    return doc


def test_loaded_figures_of_a_path_and_a_map(tmp_path):
    """The figure at 1, 2, 5, 10 times the wrench: a trajectory's three panels (change of K, the
    FE's second-order deflection change, the buckling factors), a map's two rows of one panel per
    load level and its buckling map (built, not rendered: the slow test writes the files); the
    higher loads' analytic change grows with the load (RPR legs: in proportion)."""
    from compare.casefiles.case import load_case
    from compare.outputs.figures import pyplot
    from compare.studies.loaded_figure import figure_buckling_map, figure_maps, figure_path, load_levels
    from compare.studies.loaded_maps import study_loaded
    from compare.studies.sweep import run_sweep

    figures = []
    for doc, name in ((_rpr_path(1.0), "path"), (_small_map(), "map")):
        sweep = run_sweep(load_case(_write(tmp_path, doc, f"{name}.yaml")), progress=False)
        _, state, buckling = study_loaded(sweep)
        levels = load_levels(sweep, state)
        assert list(levels) == [1.0, 2.0, 5.0, 10.0] and levels[1.0] is state
        assert np.allclose(levels[10.0].change["analytic"], 10 * state.change["analytic"], rtol=1e-9)
        assert np.all(np.isfinite(levels[10.0].deflection_change))  # the FE at 10 W, every point
        if name == "path":
            figures.append(figure_path(sweep, levels, buckling, 0.01))
        else:
            figures += [figure_maps(sweep, levels, 0.01), figure_buckling_map(sweep, buckling)]
    assert [len(f.axes) for f in figures][:1] == [3]
    assert sum(1 for ax in figures[1].axes if ax.get_title()) == 8  # 2 rows x 4 load levels
    for f in figures:
        pyplot().close(f)


@pytest.mark.slow
def test_out_writes_the_loaded_figures_and_columns(capsys, tmp_path):
    """--out with --loaded writes the figures (PNG signature) and the CSV with the loaded columns."""
    code, _, _ = _run(capsys, _write(tmp_path, _rpr_path(1.0), "path.yaml"), "--loaded", "--out", str(tmp_path / "a"))
    assert code == 0
    code, _, _ = _run(capsys, _write(tmp_path, _small_map(), "map.yaml"), "--loaded", "--out", str(tmp_path / "b"))
    assert code == 0
    for f in (tmp_path / "a" / "path_loaded.png", tmp_path / "b" / "map_loaded.png", tmp_path / "b" / "map_buckling.png"):
        assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    csv = (tmp_path / "b" / "map_points.csv").read_text().splitlines()
    header = csv[0].split(",")
    assert header[-4:] == ["buckling_first_leg", "buckling_factor_fem", "loaded_deflection_change_fem_nonlinear",
                           "loaded_nonlinear_status"] and len(csv) == 10


def test_relative_changes_of_many_poses_are_scipys_generalized_eigenvalues():
    """The vectorized measure against scipy.linalg.eigh(K_L - K_0, K_0) pose by pose (an
    independent code), on badly scaled random K_0 (N/m beside N m/rad); NaN, not an exception,
    where K_0 is not positive definite (the figure's 10 x wrench past a buckling load raised
    'Matrix is not positive definite' before)."""
    import scipy.linalg as sla

    from compare.studies.loaded import relative_changes

    rng = np.random.default_rng(7)
    A = rng.normal(size=(6, 3, 3))
    scale = np.sqrt(np.array([1e8, 1e8, 1e3]))
    K0 = (A @ np.swapaxes(A, 1, 2) + 0.1 * np.eye(3)) * scale[:, None] * scale[None, :]
    D = rng.normal(size=(6, 3, 3)) * 1e-2
    KL = K0 + (D + np.swapaxes(D, 1, 2)) * np.sqrt(np.abs(np.diagonal(K0, axis1=1, axis2=2)[:, :, None]
                                                          * np.diagonal(K0, axis1=1, axis2=2)[:, None, :]))
    expected = [np.max(np.abs(sla.eigh(KL[i] - K0[i], K0[i], eigvals_only=True))) for i in range(6)]
    assert np.allclose(relative_changes(KL, K0), expected, rtol=1e-10)
    K0[2] = -K0[2]
    K0[4, 2, 2] = -1.0
    got = relative_changes(KL, K0)
    assert np.isnan(got[2]) and np.isnan(got[4]) and np.allclose(got[[0, 1, 3, 5]], np.array(expected)[[0, 1, 3, 5]])


def test_loaded_on_a_design_study_is_refused_with_the_key_that_applies(capsys):
    """A design study took --loaded silently (nothing loaded was computed): one line, exit 2,
    naming what gives a design its buckling column."""
    code, out, err = _run(capsys, CASES / "design_2prr-ppr.yaml", "--loaded")
    assert code == 2 and out == ""
    assert "--loaded: does not apply to a design study" in err and "buckling_factor_min_analytic" in err
