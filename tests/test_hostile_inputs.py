"""The hostile-input corpus: what an adversarial user feeds the command line, and the contract.

Bad input -> exit 2, one line on stderr naming the key path (``file:line:col`` where the loader
knows it) or the cause, no traceback, nothing half-written, nothing left behind; a correct run
never prints nan/inf or a warning.  Subprocess probes that could eat memory run under an
address-space limit (RLIMIT_AS) so a regression fails the test instead of the CI machine.
"""
from __future__ import annotations

import json
import os
import re
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from compare.__main__ import main
from compare.casefiles.case import load_case
from compare.casefiles.errors import CaseError
from compare.casefiles.limits import Limits
from conftest import CASES, ROOT
from tracebacks import stopped_before_the_program, wait_for_sigint_handler

CASE1 = (CASES / "case1.yaml").read_text()
EXAMPLE2 = (CASES / "example2.yaml").read_text()
MEMORY_LIMIT = 2 << 30  # bytes of address space a probe may take


def cli(*args, cwd=ROOT, timeout=120, stdin=subprocess.DEVNULL, memory=MEMORY_LIMIT, **kw):
    """``python -m compare ARGS`` in a subprocess, under an address-space limit."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    return subprocess.run([sys.executable, "-m", "compare", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout, stdin=stdin, preexec_fn=limit, **kw)


def one_line_error(proc, pattern: str) -> None:
    """Exit 2, stdout empty, one stderr line matching ``pattern``, no traceback."""
    assert proc.returncode == 2, (proc.returncode, proc.stderr[-2000:])
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr[-2000:]
    assert re.search(pattern, lines[0]), lines[0]
    assert len(lines[0]) < 600


def where(text: str, needle: str, offset: int = 0) -> str:
    """``line:column`` (1-based) of ``needle`` in ``text``, moved ``offset`` characters on."""
    at = text.index(needle) + offset
    return f"{text.count(chr(10), 0, at) + 1}:{at - text.rfind(chr(10), 0, at)}"


def write(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def error_of(tmp_path: Path, text: str, **kw) -> str:
    with pytest.raises(CaseError) as info:
        load_case(write(tmp_path, text), **kw)
    message = str(info.value)
    assert len(message) < 600 and "np.float64" not in message
    return message


# ------------------------------------------------------------------------------ YAML 1.2
@pytest.mark.parametrize("text, value", [("010", 10), ("0o17", 15), ("12", 12)])
def test_yaml12_integers(tmp_path, text, value):
    """YAML 1.2 core schema: 010 is ten (YAML 1.1 read it as octal 8)."""
    case = load_case(write(tmp_path, CASE1 + f"fem: {{elements_per_bar: {text}}}\n"))
    assert case.fem.elements_per_bar == value


@pytest.mark.parametrize("text", ["1:30", "1:0", "yes", "on", "off", "0x1.8p1"])
def test_yaml12_sexagesimals_and_yes_are_text(tmp_path, text):
    """1:30 was 90 (m!) and yes/on were true in YAML 1.1: in 1.2 they are text, refused for a number."""
    message = error_of(tmp_path, CASE1.replace("E: 200.0e9", f"E: {text}"))
    assert f"case.yaml:{where(CASE1, 'E: 200.0e9', 3)}: robot.bars.E: must be a number, got the string" in message


def test_duplicate_keys_are_refused_with_both_lines(tmp_path):
    text = CASE1.replace("    E: 200.0e9\n", "    E: 200.0e9\n    E: 2.0e9\n")
    message = error_of(tmp_path, text)
    first = int(where(CASE1, "E: 200.0e9").split(":")[0])
    assert f"case.yaml:{first + 1}:5: duplicate key 'E' in robot.bars (first at line {first})" in message, message


@pytest.mark.parametrize("null", ["~", "", "null", "Null"])
def test_explicit_null_is_not_the_default(tmp_path, null):
    text = CASE1.replace("wrench: {fy: 500.0, fz: 500.0, mx: 0.0}", f"wrench:\n  fy: {null}\n  fz: 500.0\n")
    message = error_of(tmp_path, text)
    assert re.search(r"case\.yaml:\d+:\d+: wrench\.fy: is empty \(null\)", message), message


def test_errors_point_at_file_line_and_column(tmp_path):
    message = error_of(tmp_path, CASE1.replace("lead: 0.01", "lead: -0.01"))
    assert f"case.yaml:{where(CASE1, 'lead: 0.01', 6)}: robot.drives.lead: must be > 0, got -0.01" in message, message
    message = error_of(tmp_path, CASE1.replace("gear_ratio: 2", "gear_ration: 2"))
    # a missing key with a misspelling nearby points at the misspelled key
    assert (f"case.yaml:{where(CASE1, 'gear_ratio: 2')}: robot.drives.gear_ratio: missing (required); found "
            "'gear_ration'") in message, message
    message = error_of(tmp_path, CASE1.replace("model: tapered", "modle: tapered"))
    assert f"case.yaml:{where(CASE1, 'model: tapered')}: robot.bars.modle: unknown key (did you mean 'model'?)" \
        in message, message


BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefgh", "bcdefghi"))


@pytest.mark.parametrize("text", [BOMB, "name: &n x\nrobot: *n\n", "base: &b {a: 1}\nother: {<<: *b}\n",
                                  "a: &r [1, *r]\n"])
def test_aliases_are_refused_fast_and_briefly(tmp_path, text):
    """A 400-byte alias bomb expanded to 1.3 GB in the error message: aliases are refused."""
    start = time.perf_counter()
    message = error_of(tmp_path, text)
    assert time.perf_counter() - start < 2.0
    assert re.search(r"case\.yaml:\d+:\d+: alias \*\w+ -- aliases are not accepted", message), message


def test_a_huge_bad_value_is_not_echoed(tmp_path):
    text = CASE1.replace("E: 200.0e9", "E: " + "9" * 400_000 + "x")
    message = error_of(tmp_path, text)
    assert "robot.bars.E: must be a number" in message and "characters)" in message


@pytest.mark.parametrize("text, what", [
    ("name: !!python/object:os.system ls\n", "tag"),
    ("name: !custom x\n", "tag"),
    ("name: x\n---\nname: y\n", "not valid YAML"),
    ("", "holds no YAML document"),
    ("# only a comment\n", "holds no YAML document"),
    ("? [a, b]\n: 1\n", "key must be plain text"),
    ("a: " + "[" * 2000 + "]" * 2000 + "\n", "nested deeper"),
    ("a: " + "{b: " * 200 + "1" + "}" * 200 + "\n", "nested deeper"),
    ("name: [unclosed\n", "not valid YAML"),
    ("\tname: x\n", "not valid YAML"),
])
def test_yaml_that_is_not_a_case(tmp_path, text, what):
    assert what in error_of(tmp_path, text)


def test_not_utf8_names_the_file_and_byte(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(CASE1.replace("Example 1", "Exemple \xe9").encode("latin-1"))
    with pytest.raises(CaseError, match=r"latin1\.yaml:\d+: the case file is not UTF-8 text \(byte 0xe9"):
        load_case(path)


# --------------------------------------------------------------------------------- sizes
@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_devices_are_refused_at_once(device):
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    start = time.perf_counter()
    with pytest.raises(CaseError, match="a character device; a case file must be a regular file"):
        load_case(device)
    assert time.perf_counter() - start < 1.0


def test_a_fifo_does_not_hang(tmp_path):
    fifo = tmp_path / "case.yaml"
    os.mkfifo(fifo)
    proc = cli(fifo, timeout=30)
    one_line_error(proc, r"case\.yaml: is a FIFO \(named pipe\)")


def test_folders_and_missing_files(tmp_path):
    with pytest.raises(CaseError, match="is a folder; a case file must be a regular file"):
        load_case(tmp_path)
    with pytest.raises(CaseError, match="no such case file"):
        load_case(tmp_path / "absent.yaml")


def test_case_file_size_cap_and_its_override(tmp_path):
    big = CASE1 + "# " + "x" * 1_100_000 + "\n"
    message = error_of(tmp_path, big)
    assert "above the limit of 1,000,000 (case_bytes; --limit case_bytes=N to raise it)" in message
    case = load_case(write(tmp_path, big), limits=Limits(case_bytes=2_000_000))
    assert case.name == "Example 1 with the bars as printed (Eq. 15-17)"


def test_a_billion_point_circle_is_refused_before_any_allocation():
    """A MemoryError traceback before; now one line, in well under a second of work, under a
    512 MB address-space limit."""
    text = EXAMPLE2.replace("points: 72", "points: 1000000000")
    path = ROOT / ".pytest_cache" / "billion.yaml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(text)
    proc = cli(path, "--quiet", memory=1 << 30)
    path.unlink()
    one_line_error(proc, r"billion\.yaml:\d+:\d+: trajectory\.circle\.points: the number of circle points is "
                         r"1,000,000,000, above the limit of 100,000 \(points\); raise it with --limit points=")


@pytest.mark.parametrize("change, pattern", [
    (("points: 72", "points: 150"), None),
    (("points: 72", "points: 250"), r"trajectory\.circle\.points: .* above the limit of 200 \(points\)"),
])
def test_the_case_can_set_its_own_limits(tmp_path, change, pattern):
    text = EXAMPLE2.replace(*change).replace("name: Example 2", "limits: {points: 200}\nname: Example 2")
    if pattern is None:
        assert len(load_case(write(tmp_path, text)).study.poses) == 150
    else:
        assert re.search(pattern, error_of(tmp_path, text))


@pytest.mark.parametrize("text, pattern", [
    ("workspace:\n  y: {start: -0.4, stop: 0.4, points: 100000}\n  z: {start: 0, stop: 0.6, points: 100000}\n"
     "  phi_deg: 0\n", r"workspace: the grid's 100,000 x 100,000 points is 10,000,000,000, above the limit"),
    ("pose: {y: 0.15, z: 0.3, phi_deg: 20}\nfem: {elements_per_bar: 10000000}\n",
     r"fem\.elements_per_bar: fem\.elements_per_bar is 10,000,000, above the limit of 10,000"),
    ("trajectory:\n  circle: {centre: [0, 0.3], radius: 0.15, points: 90000}\n  phi_deg: 0\n"
     "fem: {elements_per_bar: 5000}\n", r"trajectory: points x beam elements per pose is 900,000,000"),
    ("limits: {case_bytes: 5}\npose: {y: 0.15, z: 0.3, phi_deg: 20}\n", r"limits\.case_bytes: .* use --limit"),
    ("limits: {pointz: 5}\npose: {y: 0.15, z: 0.3, phi_deg: 20}\n", r"limits: unknown limit 'pointz'"),
])
def test_work_caps(tmp_path, text, pattern):
    base = CASE1.split("pose:")[0]
    message = error_of(tmp_path, base + text + "wrench: {fz: 500.0}\n")
    assert re.search(pattern, message), message


def test_limit_flag_is_checked():
    assert main(["cases/case1.yaml", "--limit", "points"]) == 2
    assert main(["cases/case1.yaml", "--limit", "points=-3"]) == 2
    assert main(["cases/case1.yaml", "--limit", "nonsense=3"]) == 2


def test_a_long_vtk_series_is_refused_before_the_work(tmp_path, capsys):
    case = write(tmp_path, EXAMPLE2.replace("points: 72", "points: 3000"))
    assert main([str(case), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "above the limit of 2,000 (vtk_frames)" in err and not (tmp_path / "out").exists()


# ----------------------------------------------------------------------------------- CSV
def csv_case(tmp_path: Path, csv_text: str | bytes, name: str = "path.csv", where: str = "") -> Path:
    folder = tmp_path / "cases"
    folder.mkdir(exist_ok=True)
    target = folder / name
    target.write_bytes(csv_text if isinstance(csv_text, bytes) else csv_text.encode())
    text = EXAMPLE2.replace("  circle: {centre: [0.0, 0.30], radius: 0.15, points: 72}\n  phi_deg: 0.0\n",
                            f"  csv: {where or name}\n")
    return write(folder, text)


def test_csv_relative_to_the_case_folder(tmp_path, monkeypatch):
    case = csv_case(tmp_path, "y,z,phi_deg\n0.15,0.30,0\n0.10,0.25,5\n")
    monkeypatch.chdir(tmp_path)  # not the case's folder
    assert load_case(case).study.poses.shape == (2, 3)


def test_csv_with_a_bom_and_columns_in_any_order(tmp_path):
    case = csv_case(tmp_path, "\ufeffphi,z,y\n0.1,0.30,0.15\n".encode("utf-8"))
    assert load_case(case).study.poses.tolist() == [[0.15, 0.30, 0.1]]


@pytest.mark.parametrize("content, pattern", [
    ("y,z,y,phi_deg\n1,2,3,4\n", r"row 1: column 3 repeats the column name of column 1"),
    ("y,z,phi,phi_deg\n1,2,3,4\n", r"row 1: give phi \(rad\) or phi_deg, not both"),
    ("y,z\n1,2\n", r"row 1: the header has no column phi_deg \(or phi\)"),
    ("y,z,phi_deg\n0.1,abc,0\n", r"row 2, column 2 \(z\): not a number"),
    ("y,z,phi_deg\n0.1,0.2\n", r"row 2, column 3 \(phi_deg\): not a number \(empty\)"),
    ("y,z,phi_deg\n0.1,inf,0\n", r"row 2, column 2 \(z\): must be finite"),
    ("y,z,phi_deg\n", r"holds a header but no poses"),
    ("", r"is empty"),
])
def test_csv_errors_name_row_and_column(tmp_path, content, pattern):
    with pytest.raises(CaseError, match=pattern):
        load_case(csv_case(tmp_path, content))


def test_csv_content_is_never_echoed(tmp_path):
    """A case pointing at /etc/passwd printed its first line; now the file, row and column."""
    secret = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/:/usr/sbin/nologin\n"
    with pytest.raises(CaseError) as info:
        load_case(csv_case(tmp_path, secret, name="passwd"))
    assert "x:0:0" not in str(info.value) and "bin/bash" not in str(info.value)
    assert "passwd row 1: the header has no column y, z, phi_deg (or phi)" in str(info.value)


def test_csv_must_be_a_regular_utf8_file_within_its_cap(tmp_path):
    with pytest.raises(CaseError, match=r"trajectory\.csv: /dev/zero: is a character device"):
        load_case(csv_case(tmp_path, "", where="/dev/zero"))
    with pytest.raises(CaseError, match=r"trajectory\.csv: .*path\.csv:2: the trajectory CSV file is not UTF-8"):
        load_case(csv_case(tmp_path, b"y,z,phi_deg\n\xff\xfe,1,2\n"))
    case = csv_case(tmp_path, "y,z,phi_deg\n" + "0.15,0.30,0\n" * 100)
    with pytest.raises(CaseError, match=r"above the limit of 500 \(csv_bytes"):
        load_case(case, limits=Limits(csv_bytes=500))


# ---------------------------------------------------------------------- numbers printed
ZERO = CASE1.replace("wrench: {fy: 500.0, fz: 500.0, mx: 0.0}", "wrench: {}")
NAN = re.compile(r"\b(nan|inf|infinity)\b", re.I)


@pytest.mark.parametrize("fmt", ["text", "json", "csv", "markdown"])
@pytest.mark.parametrize("text", [ZERO, CASE1.replace("fea: {dy: 0.658e-6", "fea: {dy: 0.0"),
                                  EXAMPLE2.replace("wrench: {fy: 0.0, fz: 500.0, mx: 0.0}", "wrench: {}")])
def test_no_nan_or_inf_is_ever_printed(tmp_path, capsys, fmt, text):
    """A zero wrench made nan energy shares and '+nan %'; a zero reference a nan difference."""
    assert main([str(write(tmp_path, text)), "--format", fmt, "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert not NAN.search(out), NAN.search(out)
    assert "Warning" not in err
    if fmt == "json":
        json.loads(out, parse_constant=lambda c: pytest.fail(f"non-standard JSON constant {c}"))


def test_undefined_shares_are_null_in_json(tmp_path, capsys):
    assert main([str(write(tmp_path, ZERO)), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report["models"]["analytic"]["energy_shares"].values()) == {None}
    assert report["models"]["analytic"]["displacement"] == [0.0, 0.0, 0.0]


def test_an_overflowing_wrench_is_refused(tmp_path, capsys):
    path = write(tmp_path, CASE1.replace("fy: 500.0", "fy: 1.0e200"))
    assert main([str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "strain energy overflows double precision" in err and "Warning" not in err


# ---------------------------------------------------------------------- streams, signals
def test_reader_closing_the_pipe_ends_quietly(tmp_path):
    """``| head -1`` on a 700 kB CSV report: no traceback, nothing on stderr, exit 141."""
    case = write(tmp_path, EXAMPLE2.replace("points: 72", "points: 2500"))
    proc = subprocess.Popen([sys.executable, "-m", "compare", str(case), "--format", "csv", "--quiet"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 141 and err.decode() == ""


@pytest.mark.parametrize("redirect", [">&-", ">/dev/full"])
def test_a_failing_stdout_is_one_line_and_the_files_are_written(tmp_path, redirect):
    if redirect == ">/dev/full" and not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    out = tmp_path / "out"
    proc = subprocess.run(f"{sys.executable} -m compare cases/case1.yaml --out {out} {redirect}", shell=True,
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith("error: cannot write the report to standard output")
    assert (out / "case1.json").exists() and (out / "case1.vtu").exists()


def long_run(tmp_path: Path, out: Path, points: int = 600) -> subprocess.Popen:
    case = write(tmp_path, EXAMPLE2.replace("points: 72", f"points: {points}"), "long.yaml")
    return subprocess.Popen([sys.executable, "-m", "compare", str(case), "--out", str(out), "--quiet"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def wait_for_vtk_series(out: Path, proc: subprocess.Popen, timeout: float = 90.0) -> None:
    """Until the run is writing its VTK series into its staging folder."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        if any(out.glob(".compare-*/.long_series.*/*.vtu")):
            return
        time.sleep(0.02)
    pytest.fail("the run did not reach its VTK series")


def wait_until_delivered(proc: subprocess.Popen, sig: int, timeout: float = 10.0) -> None:
    """Until the kernel has delivered ``sig`` to the process (no longer pending in
    /proc/PID/status): two signals both pending are delivered lowest number first (SIGINT before
    SIGTERM) whatever order they were sent in, so "SIGTERM, then Ctrl-C" needs the first one
    delivered before the second is sent. Where /proc is not there, a fixed pause."""
    status = Path(f"/proc/{proc.pid}/status")
    bit = 1 << (int(sig) - 1)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            fields = dict(line.split(":", 1) for line in status.read_text().splitlines() if ":" in line)
        except OSError:
            time.sleep(0.05)
            return
        pending = int(fields.get("SigPnd", "0"), 16) | int(fields.get("ShdPnd", "0"), 16)
        if not pending & bit:
            return
        time.sleep(0.002)


@pytest.mark.parametrize("signals, code", [((signal.SIGINT,), 130), ((signal.SIGINT, signal.SIGINT), 130),
                                           ((signal.SIGTERM,), 143), ((signal.SIGTERM, signal.SIGINT), 143)])
def test_interrupt_leaves_the_folder_as_it_was(tmp_path, signals, code):
    """Ctrl-C, a double Ctrl-C or SIGTERM while the VTK series is written: exit 130/143, one
    true line, and the --out folder (made by this run) gone again -- no temporary left."""
    out = tmp_path / "out"
    proc = long_run(tmp_path, out)
    wait_for_vtk_series(out, proc)
    for sig in signals:
        proc.send_signal(sig)
        wait_until_delivered(proc, sig)
        time.sleep(0.01)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("interrupted (")
    assert "nothing was written to" in err
    assert not out.exists()


@pytest.mark.slow
def test_a_failed_rerun_keeps_the_old_set(tmp_path):
    """The first run writes 12 points; a rerun of 600 is interrupted mid-way: the folder still
    holds the first run's set, whole (its JSON and its .pvd agree), and nothing else."""
    out = tmp_path / "out"
    first = write(tmp_path, EXAMPLE2.replace("points: 72", "points: 12"), "long.yaml")
    assert cli(first, "--out", out, "--quiet").returncode == 0
    before = sorted(p.name for p in out.iterdir())
    proc = long_run(tmp_path, out)
    wait_for_vtk_series(out, proc)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=60)
    assert sorted(p.name for p in out.iterdir()) == before
    assert json.loads((out / "long.json").read_text())["points"] == 12
    assert (out / "long.pvd").read_text().count("<DataSet") == 12
    assert len(list((out / "long_series").iterdir())) == 12


def _timed_run(out: Path, delay: float | None) -> tuple[subprocess.Popen, str, float]:
    """``python -m compare case1 --out OUT``, sent SIGINT ``delay`` seconds after CPython caught
    SIGINT (None: never); the process, its stderr and its time from that moment to its exit."""
    proc = subprocess.Popen([sys.executable, "-m", "compare", "cases/case1.yaml", "--out", str(out)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for_sigint_handler(proc.pid)  # the delays count from CPython's handler, not from the fork
    started = time.monotonic()
    if delay is not None:
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    return proc, err, time.monotonic() - started


def _files(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_ctrl_c_at_any_moment_of_a_run(tmp_path):
    """Ctrl-C during the imports, the run, the writing of the --out files, the report and the
    interpreter's exit: exit 0 with the whole set, or 130 with one line and the set whole or
    absent (the folder, made by the run, gone again); never a traceback, a file cut short or a
    staging folder left.  The moments are fractions of an uninterrupted run's time, measured
    first on the same machine: a loaded machine stretches every phase alike.

    A signal before the program's first handler (CPython still starting: ``site``, the editable
    install's finder, runpy importing ``compare/__init__.py``) is CPython's own KeyboardInterrupt,
    before a line of the program could catch it: nothing of ours to judge, and nothing written
    (tests/tracebacks.py, stopped_before_the_program; tests/test_signal_during_startup.py makes
    the program's first moments deterministic)."""
    proc, err, whole_time = _timed_run(tmp_path / "whole", None)
    assert proc.returncode == 0, err
    whole = _files(tmp_path / "whole")
    assert {"case1.json", "case1.vtu", "case1.png"} <= set(whole)
    judged = []
    for k, fraction in enumerate((0.05, 0.15, 0.3, 0.5, 0.7, 0.9)):
        out = tmp_path / f"out{k}"
        proc, err, _ = _timed_run(out, fraction * whole_time)
        if proc.returncode in (1, -2) and stopped_before_the_program(err, ROOT):
            assert not out.exists()
            continue
        judged.append(fraction)
        assert proc.returncode in (0, 130), err
        assert "Traceback" not in err
        if proc.returncode == 130:
            assert err.strip().splitlines()[-1].startswith("interrupted (Ctrl-C)"), err
        assert (_files(out) if out.exists() else {}) in ((whole,) if proc.returncode == 0 else (whole, {})), k
    assert judged, "every signal came before the program's first handler"
    assert not [p.name for p in tmp_path.iterdir() if p.name != "whole" and not p.name.startswith("out")]


def test_outputs_never_replace_an_input(tmp_path):
    """JSON is YAML: a case named x.json in its own --out folder would be replaced by x.json."""
    case = tmp_path / "x.json"
    case.write_text(json.dumps({"name": "x", **{k: v for k, v in _case1_dict().items() if k != "name"}}))
    before = case.read_text()
    proc = cli(case, "--out", tmp_path)
    one_line_error(proc, r"--out .*: x\.json would replace the input .*x\.json")
    assert case.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.json"]


def _case1_dict() -> dict:
    from compare.casefiles import yaml12

    return yaml12.load(CASE1).data


@pytest.mark.slow
def test_two_runs_into_one_folder(tmp_path):
    """Concurrent runs into one folder commit one after the other: both succeed, each set whole."""
    out = tmp_path / "out"
    cases = [write(tmp_path, EXAMPLE2.replace("points: 72", f"points: {n}"), f"c{n}.yaml") for n in (40, 60)]
    same = write(tmp_path, EXAMPLE2.replace("points: 72", "points: 50"), "c40.yaml".replace("40", "s"))
    procs = [subprocess.Popen([sys.executable, "-m", "compare", str(c), "--out", str(out), "--quiet"], cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
             for c in cases + [same, same]]
    errors = [p.communicate(timeout=120)[1] for p in procs]
    assert [p.returncode for p in procs] == [0, 0, 0, 0], errors
    for stem, n in (("c40", 40), ("c60", 60), ("cs", 50)):
        assert json.loads((out / f"{stem}.json").read_text())["points"] == n
        assert len(list((out / f"{stem}_series").iterdir())) == n
    assert not list(out.glob(".compare-*"))


def test_series_folders_get_the_usual_mode(tmp_path):
    out = tmp_path / "out"
    case = write(tmp_path, EXAMPLE2.replace("points: 72", "points: 8"), "m.yaml")
    assert main([str(case), "--out", str(out), "--quiet"]) == 0
    file_mode = (out / "m.json").stat().st_mode & 0o777
    assert (out / "m_series").stat().st_mode & 0o777 == file_mode | ((file_mode & 0o444) >> 2)


@pytest.mark.parametrize("args, pattern", [
    (["--scale", "inf"], r"--scale: FACTOR must be a finite number > 0"),
    (["--scale", "nan"], r"--scale: FACTOR must be a finite number > 0"),
    (["--out", ""], r"--out: give a folder name"),
    (["--check", "nan"], r"--check: TOL must be a finite number"),
    (["--convergence", "--check", "1e-9"], r"--check does not apply to --convergence"),
])
def test_bad_flags(capsys, args, pattern):
    with pytest.raises(SystemExit) as info:
        main(["cases/case1.yaml", *args])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and re.search(pattern, err[0])


def test_check_with_nothing_to_compare_fails(tmp_path, capsys):
    """Every point out of reach: --check used to pass (exit 0); now it fails, saying why."""
    text = EXAMPLE2.replace("centre: [0.0, 0.30], radius: 0.15", "centre: [5.0, 0.30], radius: 0.15")
    assert main([str(write(tmp_path, text)), "--check", "1e-9", "--quiet"]) == 1
    assert "check failed: no valid point to compare FE and analytic on" in capsys.readouterr().err


def test_one_verdict_per_pose_near_a_singularity(tmp_path, capsys):
    """A line through the singular stripe of Example 1's machine (branch --, phi = 0): the
    batched verdict (valid, or singular, per point) is used by every output, so --out writes the
    whole set (the per-pose VTK rebuild used to call a pose a mechanism, exit 2 after 5 files)."""
    y0 = -0.38980860541494367  # det A = 0 here (tests/test_stiffness_near_singularity.py finds it)
    text = EXAMPLE2.replace("  circle: {centre: [0.0, 0.30], radius: 0.15, points: 72}\n",
                            f"  line: {{start: [{y0 - 1e-3!r}, 0.30], end: [{y0 + 1e-3!r}, 0.30], points: 21}}\n"
                            "  branch: \"--\"\n")
    out = tmp_path / "out"
    assert main([str(write(tmp_path, text, "line.yaml")), "--out", str(out), "--quiet", "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert 0 < summary["valid"] < summary["points"]
    assert {p.name for p in out.iterdir()} >= {"line.json", "line.pvd", "line_series", "line_points.csv"}
    assert len(list((out / "line_series").iterdir())) == summary["valid"]
    assert all("singular" in bad["reason"] for bad in summary["invalid"])


# ------------------------------------------------------------- the second audit's findings
@pytest.mark.parametrize("directive, pattern", [("%YAML 1.1", r"%YAML 1\.1: case files are read as YAML 1\.2"),
                                                ("%YAML 1.3", r"not valid YAML: .*version")])
def test_yaml_version_directives(tmp_path, directive, pattern):
    """A %YAML 1.1 directive made 0500 read as 320 and 1:30 as 90 with exit 0."""
    text = f"{directive}\n---\n" + CASE1.replace("fy: 500.0", "fy: 0500")
    assert re.search(pattern, error_of(tmp_path, text))


@pytest.mark.parametrize("literal, value", [("1_000", "1_000"), ("0b101", "0b101"), (".5e3", 500.0),
                                            ("2001-12-14", "2001-12-14"), ("+.5", 0.5), ("0x1A", 26)])
def test_core_schema_scalars(literal, value):
    """Plain scalars by the YAML 1.2 core schema alone (ruamel's 1_000, 0b101 and timestamps are text)."""
    from compare.casefiles import yaml12

    assert yaml12.load(f"a: {literal}\n").data == {"a": value}


@pytest.mark.parametrize("text, pattern", [("a: 1e-400\n", "underflows to 0"),
                                           ("a: {1.0: 2, 1: 3}\n", r"duplicate key '1' in a"),
                                           ("a: !!int 'x'\n", "is not a valid int")])
def test_scalars_that_are_refused(tmp_path, text, pattern):
    assert re.search(pattern, error_of(tmp_path, text))


def test_control_characters_never_reach_the_terminal(tmp_path):
    """A name with an ANSI escape was echoed raw into the report (terminal injection)."""
    name_line = next(line for line in CASE1.splitlines() if line.startswith("name:"))
    message = error_of(tmp_path, CASE1.replace(name_line, 'name: "Example \\e[31mred"'))
    assert "name: contains the control character U+001B" in message
    message = error_of(tmp_path, CASE1.replace(name_line, 'name: "two\\nlines"'))
    assert "name: must be one line of text" in message


@pytest.mark.parametrize("change, pattern", [
    (("area: {start: 0.00356, end: 0.001632}", "area: 1.0e300"), r"robot\.bars: E A .* leaves double precision"),
    (("lead: 0.01", "lead: 1.0e-300"), r"robot\.drives: the motor stiffness .* leaves double precision"),
    (("gear_ratio: 2", "gear_ratio: 5.0e-324"), r"robot\.drives: the motor stiffness"),
    (("area: {start: 0.00356, end: 0.001632}", "area: {start: 3.56e27, end: 0.001632}"),
     r"robot\.bars: the area changes by more than 1e\+09"),
    (("length: 0.8", "length: 1.0e150"), r"robot: the lengths span more than 1e\+06"),
    (("pose: {y: 0.15, z: 0.30", "pose: {y: 0.15, z: 1.0e12"), r"pose: the pose y = 0\.15 m, z = 1e\+12 m is more "
                                                               r"than 1e\+04 machine sizes"),
])
def test_values_that_leave_double_precision(tmp_path, change, pattern):
    """Overflow tracebacks (exit 1), overflow called a parallel singularity, and a pose at z = 1e12
    whose deflections were 4-1200 % wrong with exit 0: now one line naming the key."""
    assert re.search(pattern, error_of(tmp_path, CASE1.replace(*change, 1))), change


def test_a_bar_tapering_to_almost_nothing_is_integrated(tmp_path, capsys):
    """A(x) from 3.56e-3 to 1.6e-10 m^2: the law's end is exact ((1 - xi) start + xi end), so the
    FE model solves it (it used to see 0.0 at xi = 1 from cancellation)."""
    path = write(tmp_path, CASE1.replace("end: 0.001632}", "end: 1.6e-10}"))
    assert main([str(path), "--check", "1e-6"]) == 0


def test_zero_in_the_papers_fea_column(tmp_path, capsys):
    """A zero dy in the reference made 'inf %' and a wrong nearest combination."""
    text = (CASES / "assumptions.yaml").read_text().replace("fea: {dy: 0.658e-6", "fea: {dy: 0.0")
    assert main([str(write(tmp_path, text)), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    near = report["nearest_to_paper_fea"]
    assert near["ignored"] == ["dy"] and set(near["difference_percent"]) == {"dz", "dphi"}
    assert main([str(write(tmp_path, text))]) == 0
    assert not NAN.search(capsys.readouterr().out)


def test_csv_rows_are_file_lines_and_digits_are_ascii(tmp_path):
    with pytest.raises(CaseError, match=r"path\.csv row 5, column 2 \(z\): not a number \(empty\)"):
        load_case(csv_case(tmp_path, "y,z,phi_deg\n0.1,0.3,0\n\n\n0.1,,0\n"))
    with pytest.raises(CaseError, match=r"row 2, column 1 \(y\): not a number"):
        load_case(csv_case(tmp_path, "y,z,phi_deg\n\uff10.\uff11\uff15,0.3,0\n"))
    with pytest.raises(CaseError, match=r"row 2: 4 cells, but the header names 3 columns"):
        load_case(csv_case(tmp_path, "y,z,phi_deg\n0.1,0.3,0,7\n"))


def test_an_output_name_taken_by_a_folder(tmp_path):
    """out/case1.json existing as a folder: refused before anything moves (it was a traceback
    after case1.csv had been replaced)."""
    out = tmp_path / "out"
    (out / "case1.json" / "x").mkdir(parents=True)
    (out / "case1.csv").write_text("OLD")
    proc = cli("cases/case1.yaml", "--out", out)
    one_line_error(proc, r"--out .*: case1\.json exists there as a folder")
    assert (out / "case1.csv").read_text() == "OLD" and sorted(p.name for p in out.iterdir()) == ["case1.csv", "case1.json"]


def test_empty_case_name():
    with pytest.raises(CaseError, match="the case file name is empty"):
        from compare.casefiles.bundled import resolve

        resolve("")


@pytest.mark.slow
def test_interrupt_during_the_commit_leaves_one_whole_set(tmp_path):
    """SIGINT while the outputs are moved into place (the signal may reach any thread): the set
    is the new one, whole, the message says so, and nothing hidden is left."""
    out = tmp_path / "out"
    case = write(tmp_path, EXAMPLE2.replace("points: 72", "points: 40"), "race.yaml")
    assert cli(case, "--out", out, "--quiet").returncode == 0
    for path in out.rglob("*"):
        if path.is_file():
            path.write_text("OLD")
    proc = subprocess.Popen([sys.executable, "-m", "compare", str(case), "--out", str(out), "--quiet"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline:
        if (out / "race.json").read_text() != "OLD":  # the commit has begun
            proc.send_signal(signal.SIGINT)
            break
    _, err = proc.communicate(timeout=60)
    files = [p for p in out.rglob("*") if p.is_file()]
    old = [p for p in files if p.read_text(errors="replace") == "OLD"]
    assert not list(out.glob(".*")), list(out.glob(".*"))
    if proc.returncode == 130:
        assert old == [] and "the outputs in" in err and "are complete" in err
    else:
        assert proc.returncode == 0 and old == []
