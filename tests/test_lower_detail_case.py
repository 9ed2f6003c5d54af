"""The assumption study (``detail:``) of a machine of lower mobility from its case file: the keys
refused by key path (a joint the machine lacks, cross-bars where there are none, a bushing that is
not symmetric positive definite, a switch of the full-mobility study), and the command line end to
end on cases/machines/delta_assumptions.yaml (exit codes, the report's variants, --out files)."""
from __future__ import annotations

import contextlib
import copy
import io
import json

import pytest

from compare.__main__ import main
from compare.casefiles import yaml12
from compare.casefiles.case import parse_case
from compare.casefiles.errors import CaseError
from conftest import CASES

BUSHING = {"k_trans": 2.0e7, "k_rot": 50.0}
SECTION = {"E": 70.0e9, "G": 26.0e9, "section": {"shape": "rectangle", "b": 0.01, "h": 0.02}}


def case(name: str, detail) -> dict:
    data = yaml12.load((CASES / "machines" / f"{name}.yaml").read_text(encoding="utf-8")).data
    data.pop("detail", None)
    data["detail"] = copy.deepcopy(detail)
    return data


def refused(data: dict, path: str, text: str) -> None:
    with pytest.raises(CaseError, match=text) as info:
        parse_case(data)
    assert info.value.path == path, (info.value.path, str(info.value))


def test_a_detail_is_read_for_each_kind_with_the_joints_it_has():
    prs = parse_case(case("3prs", {"joints": {"revolute": BUSHING, "spherical": BUSHING}})).detail
    assert prs.relaxed == ("joints",) and prs.revolute[0, 0] == 2.0e7 and prs.revolute[5, 5] == 50.0
    delta = parse_case(case("delta", {"joints": {"universal": BUSHING}, "cross_bars": SECTION,
                                      "platform": SECTION})).detail
    assert delta.relaxed == ("platform", "cross_bars", "joints") and delta.spherical is None
    assert delta.cross_bars.E == 70.0e9 and delta.only(("joints",)).cross_bars is None
    tricept = parse_case(case("tricept", {"joints": {"universal": BUSHING, "spherical": BUSHING}})).detail
    assert set(tricept.bushings) == {"universal", "spherical"}


@pytest.mark.parametrize("name,joint", [("3prs", "universal"), ("delta", "revolute"), ("orthoglide", "revolute"),
                                        ("tricept", "revolute")])
def test_a_joint_the_machine_has_not_is_refused_by_key_path(name, joint):
    refused(case(name, {"joints": {joint: BUSHING}}), f"detail.joints.{joint}", f"has no passive {joint} joint")


@pytest.mark.parametrize("name", ["3prs", "tricept"])
def test_cross_bars_are_refused_where_the_machine_has_no_parallelogram(name):
    refused(case(name, {"cross_bars": SECTION}), "detail.cross_bars", "only a Delta's")


def test_bad_details_are_refused_by_key_path():
    refused(case("delta", {"cross_bars": "rigid"}), "detail.cross_bars", "leave cross_bars out")
    refused(case("delta", {"cross_bars": {"E": 7e10, "length": 0.03, "area": 1e-4}}), "detail.cross_bars.length",
            "leave length out")
    refused(case("delta", {}), "detail", "switches nothing on")
    refused(case("tricept", {"platform": SECTION}), "detail.platform", "platform stays rigid")
    refused(case("3prs", {"platform": "rigid"}), "detail.platform", "leave platform out")
    centred = case("delta", {"platform": SECTION})
    centred["machine"]["platform"]["points"]["A1"] = [0.0, 0.0, 0.0]
    refused(centred, "detail.platform", r"leg 1's platform point \(0.0, 0.0, 0.0\) is at P")
    refused(case("delta", {"joints": {}}), "detail.joints", "give universal and/or spherical")
    refused(case("delta", {"offsets": {"spherical": [0, 0.02, 0]}}), "detail.offsets", "not an assumption study")
    asymmetric = [[1e7 if i == j else 0.0 for j in range(6)] for i in range(6)]
    asymmetric[0][1] = 1e5
    refused(case("3prs", {"joints": {"spherical": {"stiffness": asymmetric}}}), "detail.joints.spherical.stiffness",
            "must be symmetric")
    refused(case("3prs", {"joints": {"spherical": {"k_trans": -1.0, "k_rot": 5.0}}}), "detail.joints.spherical.k_trans",
            "must be > 0")


def run(*args: str) -> tuple[int, str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        code = main([*args, "--quiet"])
    return code, out.getvalue()


def test_a_bad_detail_exits_2_naming_its_key_path(tmp_path, capsys):
    text = (CASES / "machines" / "delta_assumptions.yaml").read_text(encoding="utf-8")
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace("    universal: {k_trans", "    revolute: {k_trans"), encoding="utf-8")
    assert main([str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "detail.joints.revolute: a Delta has no passive revolute joint" in err and "Traceback" not in err


@pytest.mark.slow
def test_the_shipped_delta_case_runs_end_to_end_with_its_files(tmp_path):
    """Exit 0 with --check 1e-9 (every variant has its analytic counterpart, FE = analytic),
    exit 1 where the tolerance is below the rounding, the JSON's variants, and --out's files."""
    path = str(CASES / "machines" / "delta_assumptions.yaml")
    code, text = run(path, "--format", "json", "--check", "1e-9", "--out", str(tmp_path))
    assert code == 0
    report = json.loads(text)
    assert [v["label"] for v in report["variants"]] == ["as described", "cross_bars", "joints",
                                                         "cross_bars + joints"]
    for v in report["variants"]:
        assert v["fem_vs_analytic"] < 1e-9 and v["compliance_fem_vs_analytic"] < 1e-9
        assert v["analytic_carries"] and set(v["fem"]) == {"dx", "dy", "dz", "rx", "ry", "rz"}
    assert all(v["fem"]["rx"] != report["variants"][0]["fem"]["rx"] for v in report["variants"][1:])
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(f"delta_assumptions{s}" for s in (".json", ".txt", ".csv", ".md", "_tornado.png",
                                                             "_detailed.vtu"))
    assert run(path, "--check", "0")[0] == 1
