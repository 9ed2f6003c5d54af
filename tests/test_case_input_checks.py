"""Reading case files: unit-mistake warnings, misspelling hints, bounded sampling keys, the bulk
trajectory CSV reader, names that reach the terminal, drive keys, masses a machine cannot carry,
and wrenches whose energies leave double precision (issue 20)."""
from __future__ import annotations

import copy
import math
import re
from pathlib import Path

import numpy as np
import pytest

from analytic.compliance import analyze
from compare.casefiles import yaml12
from compare.__main__ import main
from compare.casefiles.case import WRENCH_RANGE, load_case, parse_case
from compare.casefiles.errors import CaseError
from compare.casefiles.limits import Limits
from compare.casefiles.plausibility import unit_warnings
from compare.casefiles.pose_csv import read_pose_csv
from conftest import CASES, ROOT

CASE1 = (CASES / "case1.yaml").read_text()
EXAMPLE2 = (CASES / "example2.yaml").read_text()
WORKSPACE = (CASES / "workspace.yaml").read_text()


def data_of(name: str) -> dict:
    return yaml12.load((CASES / name).read_text()).data


def refused(data: dict, pattern: str) -> str:
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert re.search(pattern, str(info.value)), str(info.value)
    return str(info.value)


def write(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def where(text: str, needle: str) -> str:
    """``line:column`` (1-based) where ``needle`` starts in ``text``."""
    at = text.index(needle)
    return f"{text.count(chr(10), 0, at) + 1}:{at - text.rfind(chr(10), 0, at)}"


# ---------------------------------------------------------------- 1. likely unit mistakes warn
def _set(data: dict, path: tuple, value) -> dict:
    data = copy.deepcopy(data)
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    if isinstance(node, dict):
        node.pop(f"{path[-1]}_deg", None)  # phi replaces phi_deg
    return data


@pytest.mark.parametrize("case, path, value, key, text", [
    # 20 rad = 20 * 180 / pi = 1145.9 deg: phi_deg's 20.0 written as phi
    ("case1.yaml", ("pose", "phi"), 20.0, "pose.phi", r"20 rad is 1146 deg, more than a full turn"),
    ("example2.yaml", ("trajectory", "phi"), -7.0, "trajectory.phi", r"-7 rad is -401 deg"),
    ("case1.yaml", ("reference", "theoretical", "dphi"), 10.0, "reference.theoretical.dphi", r"10 rad is 573 deg"),
    ("case1.yaml", ("spec",), {"max_rotation": 30.0}, "spec.max_rotation", r"30 rad is 1719 deg"),
    # 300 mm^2 typed as m^2: sqrt(300) = 17.3 m across a bar of 0.8 m
    ("case1.yaml", ("robot", "bars", "area"), {"start": 300.0, "end": 200.0}, "robot.bars.area",
     r"300 m\^2 is 17.3 m across, more than the bar's length 0.8 m"),
    ("machines/3prr.yaml", ("machine", "legs", 1, "bar", "area"), 300.0, "machine.legs[1].bar.area",
     r"17.3 m across, more than the bar's length 0.35 m"),
    # 2500 mm^4 typed as m^4: a square of side (12 * 2500)^(1/4) = 13.2 m
    ("machines/3prr.yaml", ("machine", "legs", 0, "bar", "inertia"), 2500.0, "machine.legs[0].bar.inertia",
     r"a square 13.2 m across, more than the bar's length 0.35 m"),
    ("machines/3rrr.yaml", ("machine", "legs", 2, "crank", "area"), 1200.0, "machine.legs[2].crank.area",
     r"34.6 m across, more than the bar's length 0.3 m"),
    ("case1.yaml", ("robot", "bars", "E"), 200.0, "robot.bars.E", r"Young's modulus 200 Pa is outside .* GPa\?"),
    ("machines/3rrr.yaml", ("machine", "legs", 0, "crank", "E"), 2.0e5, "machine.legs[0].crank.E", r"200000 Pa is outside"),
    ("modes.yaml", ("masses", "bar_density"), 7.85, "masses.bar_density", r"7.85 kg/m\^3 .* g/cm\^3\?"),
    ("modes.yaml", ("masses", "gravity"), [0.0, -9810.0], "masses.gravity", r"\|g\| = 9810 m/s\^2"),
])
def test_a_value_no_machine_has_warns_with_its_key(case, path, value, key, text):
    """Each value is beyond what a machine can have by orders of magnitude (2 pi rad; a section
    wider than its bar's length; E of engineering materials 1e8..1e13 Pa; densities of solids
    100..3e4 kg/m^3; gravity 9.81 m/s^2): one warning naming the key, and the case still parses."""
    data = _set(data_of(case), path, value)
    parse_case(data)  # a warning, not an error
    warnings = unit_warnings(data)
    assert [k for k, _ in warnings] == [key], warnings
    assert re.search(text, warnings[0][1]), warnings[0][1]


@pytest.mark.parametrize("path", sorted(CASES.glob("**/*.yaml")), ids=lambda p: str(p.relative_to(CASES)))
def test_shipped_cases_give_no_unit_warning(path):
    assert unit_warnings(yaml12.load(path.read_text()).data) == []


def test_the_cli_warns_on_stderr_with_file_line_column_and_exits_0(tmp_path, capsys):
    text = CASE1.replace("pose: {y: 0.15, z: 0.30, phi_deg: 20.0", "pose: {y: 0.15, z: 0.30, phi: 0.349")
    text = text.replace("area: {start: 0.00356, end: 0.001632}", "area: {start: 3560.0, end: 1632.0}")
    path = write(tmp_path, text)
    assert main([str(path), "--quiet"]) == 0  # the phi is 20 deg in rad, fine; the area is mm^2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"warning: {path}:{where(text, '{start: 3560.0')}: robot.bars.area: a section of 3560 m^2 is 59.7 m "
                   "across, more than the bar's length 0.8 m: an area in mm^2? (SI: m^2)"]


# ---------------------------------------------------------------- 2. misspelling hints, positions
def test_a_missing_key_never_suggests_a_valid_one_and_is_located(tmp_path):
    text = "\n".join(line for line in CASE1.splitlines() if not line.startswith("wrench:")) + "\n"
    with pytest.raises(CaseError) as info:
        load_case(write(tmp_path, text))
    message = str(info.value)
    assert "misspelling" not in message and "reference" not in message, message
    assert re.fullmatch(r".*case\.yaml:\d+:\d+: wrench: missing \(required\)", message), message


@pytest.mark.parametrize("old, new, expected", [
    ("wrench:", "wrenhc:", "wrench: missing (required); found 'wrenhc' -- a misspelling?"),
    ("robot:", "robto:", "robot: missing (required); found 'robto' -- a misspelling?"),
    ("pose:", "poes:", "give exactly one of pose, trajectory or workspace (found none); found 'poes' -- a misspelling?"),
])
def test_top_level_errors_point_at_file_line_column(tmp_path, old, new, expected):
    text = CASE1.replace(old, new, 1)
    with pytest.raises(CaseError) as info:
        load_case(write(tmp_path, text))
    assert str(info.value) == f"{tmp_path / 'case.yaml'}:{where(text, new)}: {expected}"


def test_every_top_level_key_the_parser_reads_is_declared(monkeypatch):
    """ROOT_KEYS (never offered as misspellings) holds every key parse_case reads at the top."""
    from compare.casefiles import case as cases
    from compare.casefiles import schema

    seen: set[str] = set()
    close = schema.Section.close

    def record(self):
        if self.path == "":
            seen.update(self.known)
        close(self)

    monkeypatch.setattr(schema.Section, "close", record)
    for name in ("case1.yaml", "machines/3prr.yaml", "modes.yaml", "assumptions.yaml", "indices.yaml"):
        parse_case(data_of(name))
    assert seen and seen <= set(cases.ROOT_KEYS), seen - set(cases.ROOT_KEYS)


# ---------------------------------------------------------------- 3. bounded sampling keys
@pytest.mark.parametrize("text, old, new, key", [
    (EXAMPLE2, "radius: 0.15,", "radius: 0.15, start_deg: 1.5e308,", r"trajectory\.circle\.start_deg: 1\.5e\+308 deg is "
                                                                     r"beyond \+-3600 deg"),
    (EXAMPLE2, "radius: 0.15,", "radius: 0.15, start_deg: -1.0e308,", r"trajectory\.circle\.start_deg: -1e\+308 deg"),
    (EXAMPLE2, "radius: 0.15,", "radius: 0.15, start_deg: .nan,", r"trajectory\.circle\.start_deg: must be a finite"),
    (EXAMPLE2, "radius: 0.15,", "radius: 0.15, start_deg: -.inf,", r"trajectory\.circle\.start_deg: must be a finite"),
    (EXAMPLE2, "radius: 0.15,", "radius: 0.15, start_deg: nan,", r"trajectory\.circle\.start_deg: must be a number"),
    (EXAMPLE2, "radius: 0.15,", "radius: 1.0e308,", r"trajectory\.circle\.radius: 1e\+308 m is beyond \+-8000 m "
                                                  r"\(1e\+04 machine sizes"),
    (EXAMPLE2, "centre: [0.0, 0.30]", "centre: [-1.0e308, 0.30]", r"trajectory\.circle\.centre\[0\]: -1e\+308 m"),
    (EXAMPLE2, "points: 72", "points: 1.0e308", r"trajectory\.circle\.points: the number of circle points is .*above "
                                               r"the limit"),
    (EXAMPLE2, "points: 72", "points: .nan", r"trajectory\.circle\.points: must be a finite number"),
    (EXAMPLE2, "phi_deg: 0.0", "phi_deg: 1.0e308", r"trajectory\.phi_deg: 1e\+308 deg is beyond \+-3600 deg"),
    (EXAMPLE2, "circle: {centre: [0.0, 0.30], radius: 0.15, points: 72}",
     "line: {start: [0.0, 0.3], end: [1.0e308, 0.3], points: 5}", r"trajectory\.line\.end\[0\]: 1e\+308 m"),
    (WORKSPACE, "y: {start: -0.6, stop: 0.6", "y: {start: -1.0e308, stop: 1.0e308", r"workspace\.y\.start: -1e\+308 m"),
    (WORKSPACE, "z: {start: -0.4, stop: 0.9", "z: {start: -0.4, stop: 1.5e308", r"workspace\.z\.stop: 1\.5e\+308 m"),
    (WORKSPACE, "points: 14", "points: 1.0e308", r"workspace: the grid's .* points is .*above the limit"),
    (WORKSPACE, "phi_deg: 20.0", "phi: -1.0e308", r"workspace\.phi: -1e\+308 rad is beyond \+-62\.8319 rad"),
    (CASE1, "pose: {y: 0.15, z: 0.30, phi_deg: 20.0", "pose: {y: 0.15, z: 0.30, phi_deg: 1.5e308",
     r"^pose\.phi_deg: 1\.5e\+308 deg"),
])
def test_every_sampling_key_is_finite_and_bounded(text, old, new, key):
    """Each key that feeds the sampled poses is refused beyond its bound with the key named: angles
    within ten turns (3600 deg, 20 pi rad), coordinates within 1e4 machine sizes (0.8 m: 8000 m),
    counts within the points cap -- never numpy's 'arange: cannot compute length'."""
    assert old in text
    data = yaml12.load(text.replace(old, new, 1)).data
    assert "arange" not in refused(data, key)


# ---------------------------------------------------------------- 4. trajectory CSV in bulk
def csv_poses(tmp_path: Path, text: str, **kw):
    path = tmp_path / "path.csv"
    path.write_text(text, encoding="utf-8")
    return read_pose_csv(path, "trajectory.csv", Limits(**kw))


def _rows(n: int) -> list[str]:
    return [f"{0.001 * k:g},{0.3 + 0.0001 * k:g},{k % 7}" for k in range(n)]


@pytest.mark.parametrize("quote", ["", '"'], ids=["bulk", "csv module"])
@pytest.mark.parametrize("line, bad, pattern", [
    (1500, "0.1,abc,0", r"row 1500, column 2 \(z\): not a number$"),
    (1999, "0.1,0.3", r"row 1999, column 3 \(phi_deg\): not a number \(empty\)"),
    (2001, "0.1,0.3,0,7", r"row 2001: 4 cells, but the header names 3 columns"),
    (7, "0.1,-inf,0", r"row 7, column 2 \(z\): must be finite"),
    (300, "0.1,0.3,\uff11", r"row 300, column 3 \(phi_deg\): not a number$"),
    (301, "1_0,0.3,1", r"row 301, column 1 \(y\): not a number$"),
])
def test_csv_errors_name_the_file_line_and_column(tmp_path, quote, line, bad, pattern):
    """Rows are numbered by file line with blank lines (and lines of commas) counted: line 1 the
    header, lines 3 and 10 blank; the bad row is the file's line ``line``; a quote anywhere sends the
    file through the csv module, whose answers must be the same."""
    rows = _rows(2001)
    lines = [f"y,z,{quote}phi_deg{quote}"] + rows
    lines[2], lines[9] = "", " , ,"
    lines[line - 1] = bad
    with pytest.raises(CaseError, match=pattern):
        csv_poses(tmp_path, "\n".join(lines) + "\n")


def test_bulk_and_csv_module_read_the_same_poses(tmp_path):
    """The same rows through both readers (a quote in a text column sends them to the csv module)."""
    body = "\n".join(f"{r},x" for r in _rows(500))
    bulk = csv_poses(tmp_path, "y,z,phi_deg,note\n" + body)
    quoted = csv_poses(tmp_path, 'y,z,phi_deg,"note"\n' + body)
    expected = np.array([[0.001 * k, 0.3 + 0.0001 * k, math.radians(k % 7)] for k in range(500)])
    assert np.array_equal(bulk, quoted) and np.allclose(bulk, expected, rtol=1e-12, atol=0)


def test_csv_points_cap_is_checked_before_any_cell_is_converted(tmp_path):
    """100,001 rows of text: the answer is the points cap (from the row count), not a cell error."""
    with pytest.raises(CaseError, match=r"the number of CSV rows is 100,001, above the limit of 100,000 \(points\)"):
        csv_poses(tmp_path, "y,z,phi_deg\n" + "x,x,x\n" * 100_001)


# ---------------------------------------------------------------- 5. names that reach the terminal
@pytest.mark.parametrize("path, value, key", [
    (("machine", "legs", 0, "name"), "leg\u202e1", r"machine\.legs\[0\]\.name: contains the format character "
                                                   r"U\+202E \(RIGHT-TO-LEFT OVERRIDE\); a name is one line"),
    (("machine", "legs", 2, "name"), "first\nsecond", r"machine\.legs\[2\]\.name: must be one line of text, without the control character U\+000A"),
    (("machine", "name"), "a\u2028b", r"machine\.name: .* line separator character U\+2028"),
    (("machine", "name"), "a\u200bb", r"machine\.name: .* U\+200B \(ZERO WIDTH SPACE\)"),
    (("name",), "3-RPR \u202eevil", r"^name: .* U\+202E"),
    (("name",), "tab\there", r"^name: .* U\+0009"),
    (("description",), "two lines\nare fine, \u2066isolates\u2069 are not", r"^description: contains the format "
                                                                          r"character U\+2066"),
])
def test_names_with_controls_or_format_characters_are_refused(path, value, key):
    refused(_set(data_of("machines/3rpr.yaml"), path, value), key)


def test_a_point_name_with_a_bidi_override_is_refused(tmp_path, capsys):
    text = (CASES / "machines" / "3rpr.yaml").read_text().replace("A1", "A\u202e1")
    assert main([str(write(tmp_path, text)), "--quiet"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and re.fullmatch(r"error: .*case\.yaml:\d+:\d+: a key contains the format character U\+202E "
                                      r"\(RIGHT-TO-LEFT OVERRIDE\); a key is one line of printable text\n", err), err


# ---------------------------------------------------------------- 6. drive keys of the other kind
def test_k_rot_on_a_linear_drive_is_named():
    data = _set(data_of("machines/3prr.yaml"), ("machine", "legs", 1, "drive"), {"k_rot": 4.0e4, "gear_ratio": 2})
    refused(data, r"^machine\.legs\[1\]\.drive\.k_rot: a PRR leg's drive is linear .* give k \(N/m\) or a ball screw "
                  r"\{lead, gear_ratio, k_tor\}")


def test_a_linear_key_on_a_rotary_drive_is_named():
    data = _set(data_of("machines/3rrr.yaml"), ("machine", "legs", 0, "drive"), {"lead": 0.01, "gear_ratio": 5})
    refused(data, r"^machine\.legs\[0\]\.drive\.lead: an RRR leg's drive is rotary .* give k_rot \(N m/rad\)")


# ---------------------------------------------------------------- 7. masses the machine cannot carry
MASSES = {"platform": {"m": 10.0, "J": 0.1}}


@pytest.mark.parametrize("case, part, key", [
    ("machines/3rpr.yaml", {"carriages": 2.0}, r"^masses\.carriages: the machine has no carriage"),
    ("machines/3rrr.yaml", {"carriage": {"m": 2.0}}, r"^masses\.carriage: the machine has no carriage"),
    ("machines/3rpr.yaml", {"bar_density": 7850.0}, r"^masses\.bar_density: the machine has no bars"),
])
def test_masses_of_parts_the_machine_lacks_are_refused(case, part, key):
    refused(_set(data_of(case), ("masses",), {**MASSES, **part}), key)


def test_masses_of_parts_the_machine_has_are_kept():
    case = parse_case(_set(data_of("machines/3prr.yaml"), ("masses",), {**MASSES, "carriages": 2.0,
                                                                       "bar_density": 7850.0}))
    assert (case.masses.carriage, case.masses.bar_density) == (2.0, 7850.0)


# ---------------------------------------------------------------- 8. wrenches beyond double precision
def test_a_wrench_whose_energies_underflow_is_refused(tmp_path, capsys):
    text = CASE1.replace("wrench: {fy: 500.0, fz: 500.0", "wrench: {fy: 1.0e-160, fz: 1.0e-160")
    assert main([str(write(tmp_path, text)), "--quiet", "--format", "json"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and re.fullmatch(r"error: .*case\.yaml:\d+:\d+: wrench: its largest component is 1e-160 \(N or N "
                                      r"m\), below 1e-100: its strain energy underflows double precision .*\n", err), err


@pytest.mark.parametrize("scale", [WRENCH_RANGE[0] / 500.0, WRENCH_RANGE[1] / 500.0])
def test_energy_shares_are_the_same_over_the_accepted_wrench_range(scale):
    """Shares are scale-free (U_k ~ s_k F_k^2, all F_k linear in W): at the smallest and the
    largest accepted wrench they equal those at the case's own, and the energies scale by W^2."""
    base = data_of("case1.yaml")
    scaled = _set(base, ("wrench",), {k: v * scale for k, v in base["wrench"].items()})
    results = [analyze(c.params, c.pose, c.wrench, c.branch) for c in map(parse_case, (base, scaled))]
    assert np.all(np.isfinite(results[1].energy_shares))
    np.testing.assert_allclose(results[1].energy_shares, results[0].energy_shares, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(results[1].energies, results[0].energies * scale ** 2, rtol=1e-12)


@pytest.mark.parametrize("low, high", [(-1.0e308, 1.0e308), (-1.7e308, 5.0e307)])
def test_a_design_range_wider_than_double_precision_is_refused(low, high):
    """A sampler's max - min must be finite: linspace(-1e308, 1e308) steps by inf (nan designs)."""
    pytest.importorskip("distributed")
    from compare.studies.design.spec import parse_design

    data = {"name": "study", "study": "design", "base": data_of("case1.yaml"), "sampling": {"method": "grid"},
            "parameters": {"y": {"key": "pose.y", "min": low, "max": high, "points": 3}}, "regular_workspace": False}
    with pytest.raises(CaseError, match=r"^parameters\.y: the range .* is wider than double precision holds"):
        parse_design(data, None)
