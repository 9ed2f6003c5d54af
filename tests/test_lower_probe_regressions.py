"""Regressions found by probing the lower-mobility studies (3-PRS, Delta, Orthoglide, Tricept) as a
user would: each test failed before its fix."""
from __future__ import annotations

import json

import pytest

from compare.__main__ import main
from compare.casefiles import yaml12
from conftest import CASES


def _case(tmp_path, name: str, change) -> str:
    data = yaml12.load((CASES / "machines" / name).read_text()).data
    change(data)
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def test_modes_n_lists_n_modes_in_both_models_and_pairs_only_those(capsys):
    """``--modes 3`` on the shipped 3-PRS: both models list the three lowest modes, and each analytic
    mode is paired with an FE mode of the same motion.  With massless legs the FE model and the
    analytic one are the same rigid platform on the same K (docs/lower-mobility.md, "Natural
    frequencies"), so the pairing is one to one with a mass-weighted MAC of 1 (a MAC of a mode with
    itself, by its definition) and the frequencies agree to rounding.  Before the fix the analytic
    side listed all six, and its modes 4-6 were "paired" with FE modes 1-2 at a MAC of 1e-30, a
    relative difference of -89 % printed as a result."""
    assert main([str(CASES / "machines" / "3prs.yaml"), "--modes", "3", "--format", "json", "--quiet"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert modes["requested"] == 3 and len(modes["analytic"]) == len(modes["fem"]) == 3
    assert sorted(modes["paired"]["fem_mode"]) == [1, 2, 3]
    assert min(modes["paired"]["mac"]) > 1 - 1e-9
    assert max(abs(v) for v in modes["paired"]["relative_difference"]) < 1e-9


def _listing(folder):
    return sorted(p.name for p in folder.iterdir())


def test_loaded_with_a_zero_wrench_is_refused_naming_the_wrench(tmp_path, capsys):
    """``--loaded`` asks for the stiffness under the case's wrench; under a zero wrench every change
    it reports is 0 / 0 (the report printed "0 %" for the FE deflection's change).  Exit 2 naming
    ``wrench``, before any model runs, and the --out folder left as it was."""
    zero = {k: 0.0 for k in ("fx", "fy", "fz", "mx", "my", "mz")}
    path = _case(tmp_path, "3prs.yaml", lambda d: d.update(wrench=zero))
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert main([path, "--loaded", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "wrench" in err and "--loaded" in err and "Traceback" not in err
    assert _listing(out) == ["keep.txt"] and (out / "keep.txt").read_text() == "mine"


def test_modes_on_the_assumption_study_is_refused_not_dropped(tmp_path, capsys):
    """``--modes 3`` on a case with ``detail:`` (the shipped Delta assumption study, with masses
    added): the assumption report has no frequencies, and before the fix the flag was silently
    ignored (exit 0, no modes).  Exit 2 naming ``--modes``, nothing written under --out."""
    path = _case(tmp_path, "delta_assumptions.yaml",
                 lambda d: d.update(masses={"platform": {"m": 2.0, "J": [0.01, 0.01, 0.02]}}))
    out = tmp_path / "out"
    assert main([path, "--modes", "3", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--modes" in err and "detail" in err and "Traceback" not in err
    assert not out.exists() or _listing(out) == []


@pytest.mark.slow
def test_full_mobility_pairs_no_fe_mode_unlike_the_analytic_one(capsys):
    """``--modes 3`` on the shipped Gough-Stewart (leg masses on): the rigid platform has six
    modes, the FE three.  The mass-weighted MAC is in [0, 1] (1: the same motion of P); before the
    fix analytic modes 4-6 were "paired" with FE mode 3 at a MAC of 1e-4 and printed a relative
    difference of -63 % to -74 %.  Now a pair needs a MAC of at least 0.5 (more like than unlike);
    below it the FE mode, frequency and difference are null, the MAC itself kept."""
    assert main([str(CASES / "machines" / "6ups-gough.yaml"), "--modes", "3", "--format", "json", "--quiet"]) == 0
    paired = json.loads(capsys.readouterr().out)["modes"]["paired"]
    assert len(paired["mac"]) == 6
    for mode, fem, rel, mac in zip(paired["fem_mode"], paired["fem"], paired["relative_difference"], paired["mac"]):
        assert 0.0 <= mac <= 1.0 + 1e-12
        assert (mode is None) == (fem is None) == (rel is None) == (mac < 0.5)
    assert paired["fem_mode"][3:] == [None] * 3 and "null where" in paired["note"]


@pytest.mark.slow
def test_lower_map_summary_has_the_full_mobility_map_keys(tmp_path):
    """A lower-mobility map's JSON names the quantities a full-mobility map's does
    (compare/studies/spatial_workspace.py): ``grid.kind``, ``grid.fixed``, ``largest_translation_m``,
    ``largest_rotation_rad``, ``max_difference_relative`` as ``{value, index, pose}``.  Expected values
    from the case file (y = 0 fixed) and from the per-point CSV of the same run (the largest analytic
    |(dx, dy, dz)|, |(rx, ry, rz)| and relative difference over its rows), by hand here."""
    import csv
    import math

    out = tmp_path / "out"
    assert main([str(CASES / "machines" / "delta_workspace.yaml"), "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "delta_workspace.json").read_text())
    assert s["grid"]["kind"] == "slice" and s["grid"]["fixed"] == {"y": 0.0}
    with (out / "delta_workspace.csv").open() as f:  # one row per point
        rows = [r for r in csv.DictReader(f) if r["valid"] == "1"]
    for key, cols in (("largest_translation_m", ("dx", "dy", "dz")), ("largest_rotation_rad", ("rx", "ry", "rz"))):
        norms = [math.hypot(*(float(r[f"analytic_{c}"]) for c in cols)) for r in rows]
        best = max(range(len(rows)), key=norms.__getitem__)
        assert s[key]["value"] == pytest.approx(norms[best], rel=1e-12)
        assert s[key]["index"] == int(rows[best]["index"])
        assert s[key]["pose"]["x"] == pytest.approx(float(rows[best]["x"]), abs=1e-15)
    assert s["max_difference_relative"]["value"] == pytest.approx(s["max_difference"]["relative"], rel=1e-15)
    assert s["max_difference_relative"]["index"] == s["max_difference"]["at"]


@pytest.mark.slow
def test_lower_pose_report_has_the_full_mobility_compliance_ellipsoids(capsys):
    """The pose report of the shipped Tricept names its compliance ellipsoids as a full-mobility
    report does (``compliance_ellipsoids.<model>.<translational|rotational>.{semi_axes, axes,
    unit}``).  Expected: the ellipsoid's semi-axes are the eigenvalues of the 3x3 blocks C_tt, C_rr
    of the report's own C (numpy's eigh here, largest first) and its axes their unit eigenvectors."""
    import numpy as np

    assert main([str(CASES / "machines" / "tricept.yaml"), "--format", "json", "--quiet"]) == 0
    report = json.loads(capsys.readouterr().out)
    for model in ("analytic", "fem"):
        C = np.asarray(report["models"][model]["compliance"], dtype=float)
        for kind, block, unit in (("translational", C[:3, :3], "m/N"), ("rotational", C[3:, 3:], "rad/(N m)")):
            e = report["compliance_ellipsoids"][model][kind]
            values, vectors = np.linalg.eigh(0.5 * (block + block.T))
            assert e["unit"] == unit
            assert np.allclose(e["semi_axes"], values[::-1], rtol=1e-9, atol=0)
            for axis, v in zip(e["axes"], vectors.T[::-1]):
                assert abs(abs(np.dot(axis, v)) - 1.0) < 1e-9


def test_a_study_without_a_valid_point_says_so_not_that_the_fe_model_is_missing(tmp_path, capsys):
    """A Delta trajectory whose only point is out of reach (x = 9 m, the legs ~0.85 m long): no model
    runs.  Before the fix the summary said the FE model of these machines "is not on this branch
    yet: only the analytic model is reported" -- neither is true.  Now ``fem_note`` and the text say
    there is no valid point."""
    def one_far_point(d):
        d.pop("pose")
        d["trajectory"] = {"poses": [{"x": 9.0, "y": 0.0, "z": -0.55}]}
    path = _case(tmp_path, "delta.yaml", one_far_point)
    assert main([path, "--format", "json", "--quiet"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["valid"] == 0 and s["fem_note"].startswith("no valid point")
    assert main([path, "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "No valid point" in text and "not on this branch" not in text and "Analytic model only" not in text
