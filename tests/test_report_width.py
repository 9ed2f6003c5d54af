"""Every line of every text report is within 100 columns: each shipped case (a design study
aside: tests/test_design_studies.py), and a CSV trajectory of non-round poses with signs on both
coordinates, read from a folder with a long name (the global-indices table was 105 columns wide
for such a trajectory: two "(-0.0999, -0.227)" positions; a long path was never broken).

Workspace maps run on a grid thinned to at most 4 x 4 points (a second or two each instead of
up to 11 s): the widths come from the number formats, not from the grid's size."""
from __future__ import annotations

import math

import pytest

from compare.casefiles import yaml12
from compare.__main__ import main
from conftest import CASES

WIDTH = 100
CASE_FILES = sorted(p.relative_to(CASES).as_posix() for p in CASES.rglob("*.yaml")
                    if not p.name.startswith("design_"))


def _thinned(name: str, folder) -> str:
    """The case itself, or a copy of a workspace case with at most 7 points per grid axis."""
    data = yaml12.load((CASES / name).read_text(encoding="utf-8")).data
    grid = data.get("workspace")
    if not grid:
        return str(CASES / name)
    for axis in grid.values():  # the ranges: y and z in the plane, any two or three of a spatial map
        if isinstance(axis, dict) and "points" in axis:
            axis["points"] = min(axis["points"], 4)
    import yaml

    copy = folder / name.replace("/", "_")
    copy.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return str(copy)


def _wide(text: str) -> list[str]:
    return [f"{len(line)}: {line}" for line in text.splitlines() if len(line) > WIDTH]


def is_map(name: str) -> bool:
    """Whether the shipped case is a workspace map (the cases :func:`_thinned` thins)."""
    return bool(yaml12.load((CASES / name).read_text(encoding="utf-8")).data.get("workspace"))


@pytest.mark.parametrize("name", CASE_FILES)
def test_every_report_line_of_every_shipped_case_fits(name, tmp_path, capsys):
    """Within 100 columns, and the answer in the first lines (FE = analytic to ...; an
    assumption report opens with its own table).  The same on the maps at their shipped size:
    tests/test_markdown_reports.py::test_text_report_fits_100_columns_and_answers_first (slow)."""
    assert main([_thinned(name, tmp_path), "--quiet"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert _wide("\n".join(lines)) == []
    if "assumptions" not in name:
        assert any(line.startswith(("FE = analytic to", "FE = analytic")) for line in lines[:4]), lines[:4]


def test_csv_trajectory_report_fits(tmp_path, capsys):
    folder = tmp_path / ("a_folder_with_a_long_name_" * 5)
    folder.mkdir()
    rows = ["y,z,phi_deg"]
    for k in range(24):  # a circle about (0, 0.3) of radius 0.1234567 m, phi swinging +/- 3.21 deg
        t = 2 * math.pi * k / 24
        rows.append(f"{0.1234567 * math.cos(t):.7f},{0.3 + 0.1234567 * math.sin(t):.7f},{3.21 * math.sin(t):.5f}")
    rows += ["0.9,0.3,0", "-0.28,0.3,75"]  # out of reach; near Example 1's parallel singularity
    (folder / "path_with_a_long_file_name_for_the_report_width_test.csv").write_text("\n".join(rows) + "\n")
    data = yaml12.load((CASES / "example3.yaml").read_text(encoding="utf-8")).data
    data["trajectory"] = {"csv": "path_with_a_long_file_name_for_the_report_width_test.csv"}
    del data["reference"]
    import yaml

    case = folder / "csv_trajectory.yaml"
    case.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    assert main([str(case), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "beyond small-displacement theory" in text and "unreachable" in text  # both lines are there
    assert _wide(text) == []
