"""A design study on a real Dask cluster (docs/design-studies.md, "On a real cluster"): a
scheduler and two workers started as separate processes with Dask's own command line (``dask
scheduler``, ``dask worker``), the study run through ``python -m compare CASE --scheduler
tcp://...``, one worker killed (SIGKILL, its nanny and worker process at once: a lost host)
while it holds a task of the study, and the finished study's rows checked: every design exactly
once, each equal to a serial evaluation of the same designs in this process.

Skipped where the ``dask`` command-line tools are not installed next to this Python.  No fixed
port (the scheduler binds port 0 and writes its address to a scheduler file); every process is
stopped in ``finally``; nothing is written outside ``tmp_path``.
"""
from __future__ import annotations

import copy
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from compare.casefiles import yaml12
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.journal import Journal
from compare.studies.design.spec import parse_design
from conftest import ROOT

pytest.importorskip("distributed")

DASK = Path(sys.executable).parent / "dask"
START_S = 90.0      # generous: the scheduler and two workers start on a loaded 2-core machine
STUDY_S = 180.0
STEM = "cluster"
REL = 1e-12


def _skip_without_dask_cli() -> None:
    if not DASK.is_file() or not os.access(DASK, os.X_OK):
        pytest.skip(f"Dask's command-line tools are not installed next to {sys.executable} (no {DASK}; "
                    "pip install distributed)")


def _case(tmp_path: Path) -> Path:
    """The shipped study (cases/design_2prr-ppr.yaml) as a Latin sample of 40 (39 designs after
    its constraint) over an 81 x 49 map, without the regular workspace (whose refinement costs
    0.02-1.2 s per design, unevenly): ~0.09 s per design, tasks of ~5 designs, 4 per worker, so
    that both workers are busy for a while when one is killed."""
    data = copy.deepcopy(yaml12.load((ROOT / "cases" / "design_2prr-ppr.yaml").read_text()).data)
    data["base"]["workspace"]["y"]["points"] = 81
    data["base"]["workspace"]["z"]["points"] = 49
    data["regular_workspace"] = False
    del data["objectives"]["circle_radius_m_fem"]
    for parameter in data["parameters"].values():
        parameter.pop("points", None)
    data["parameters"]["rail_distance"] = {"key": "robot.a", "min": 0.4, "max": 0.6}
    data["sampling"] = {"method": "latin", "samples": 40, "seed": 3}
    path = tmp_path / f"{STEM}.yaml"
    path.write_text(json.dumps(data))
    return path


def _env(scratch: Path) -> dict:
    """This environment, the project importable, Dask's scratch space (``temporary-directory``:
    the scheduler's and the workers' lock files) in ``scratch``."""
    env = dict(os.environ)
    env["DASK_TEMPORARY_DIRECTORY"] = str(scratch)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    env.pop("DASK_SCHEDULER_ADDRESS", None)
    return env


def _start(args: list[str], log: Path, cwd: Path, stdout: Path | None = None) -> subprocess.Popen:
    """A process in a session (and process group) of its own, its output in ``log`` (its
    standard output in ``stdout`` where given)."""
    (cwd / "scratch").mkdir(exist_ok=True)
    with open(log, "wb") as err, open(stdout or os.devnull, "wb") as out:
        return subprocess.Popen(args, cwd=cwd, stdout=out if stdout else err, stderr=err, stdin=subprocess.DEVNULL,
                                env=_env(cwd / "scratch"), start_new_session=True)


def _stop(proc: subprocess.Popen) -> None:
    """SIGTERM to the process group (the nanny and its worker process), SIGKILL after 10 s."""
    for sig, wait_s in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 10.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass
        try:
            proc.wait(timeout=wait_s)
            break
        except subprocess.TimeoutExpired:
            continue
    try:  # a worker process left behind by a nanny that exited first
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _until(what: str, condition, timeout_s: float, procs=(), poll_s: float = 0.05):
    """Poll ``condition()`` until it returns something truthy; fail naming ``what`` after
    ``timeout_s`` or when one of ``procs`` has exited."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = condition()
        if value:
            return value
        for proc, log in procs:
            assert proc.poll() is None, f"{what}: {proc.args[:3]} exited ({proc.returncode}): {log.read_text()[-2000:]}"
        assert time.monotonic() < deadline, f"{what}: not within {timeout_s:g} s"
        time.sleep(poll_s)


def _journal_designs(path: Path) -> list[int]:
    """The design numbers of the complete rows of a results file (a torn last line is not one)."""
    if not path.exists():
        return []
    text = path.read_text()
    lines = text[:text.rfind("\n") + 1].splitlines()[1:]
    return [int(line.split(",", 1)[0]) for line in lines]


def _design_of(key: str) -> int:
    """The first design of a study task, from its key ``designs-<first design>-<pid>-<ns>``
    (compare.studies.design.execute._distributed)."""
    return int(str(key).split("-")[1])


def _same(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for column, va in a.items():
        vb = b[column]
        if isinstance(va, float) and math.isnan(va):
            assert isinstance(vb, float) and math.isnan(vb), (a["design"], column, vb)
        elif isinstance(va, float):
            assert vb == pytest.approx(va, rel=REL, abs=0.0), (a["design"], column, va, vb)
        else:
            assert va == vb, (a["design"], column, va, vb)


@pytest.mark.slow
def test_a_study_on_dask_cli_workers_survives_a_killed_worker_every_design_once_equal_to_serial(tmp_path):
    """``dask scheduler`` and two ``dask worker --nthreads 1`` processes; the study through the
    CLI with ``--scheduler``; once the journal shows the first rows from the cluster, the worker
    that holds a study task whose designs are not in the journal yet is killed outright.  The
    study must finish (exit 0) with every design of the sample in the journal exactly once
    (the killed task's designs included: the scheduler ran them again on the live worker), each
    row equal to the serial evaluation of the same design in this process to 1e-12 (the
    reference is the model itself run with no Dask at all)."""
    _skip_without_dask_cli()
    from distributed import Client

    case = _case(tmp_path)
    out = tmp_path / "out"
    results = out / f"{STEM}_designs.csv"
    scheduler_file = tmp_path / "scheduler.json"
    procs: list[tuple[subprocess.Popen, Path]] = []
    workers: dict[str, subprocess.Popen] = {}
    client = study = None
    try:
        procs.append((_start([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                              "--scheduler-file", str(scheduler_file), "--idle-timeout", "300s"],
                             tmp_path / "scheduler.log", tmp_path), tmp_path / "scheduler.log"))
        address = _until("the scheduler's address", lambda: scheduler_file.exists() and _address(scheduler_file),
                         START_S, procs)
        for name in ("w1", "w2"):
            log = tmp_path / f"{name}.log"
            (tmp_path / name).mkdir()
            proc = _start([str(DASK), "worker", address, "--nthreads", "1", "--nworkers", "1", "--name", name,
                           "--no-dashboard", "--local-directory", str(tmp_path / name), "--death-timeout", "60"],
                          log, tmp_path)
            procs.append((proc, log))
            workers[name] = proc
        client = Client(address, timeout="30s")
        client.wait_for_workers(2, timeout=START_S)

        study = _start([sys.executable, "-m", "compare", str(case), "--scheduler", address, "--out", str(out),
                        "--quiet", "--format", "json"], tmp_path / "study.log", tmp_path, stdout=tmp_path / "study.json")
        study_log = tmp_path / "study.log"
        # the first two designs run in the driver (calibration); then the cluster's rows arrive
        _until("the first rows from the cluster", lambda: len(_journal_designs(results)) > 2, STUDY_S,
               [(study, study_log)])

        def busy_victim():
            """The name of a worker holding a study task none of whose designs is in the
            journal yet, and that design."""
            names = {addr: info.get("name") for addr, info in client.scheduler_info()["workers"].items()}
            processing = client.processing()
            done = set(_journal_designs(results))
            for addr, keys in processing.items():
                for key in keys:
                    if str(key).startswith("designs-") and _design_of(key) not in done:
                        return names.get(addr), _design_of(key)
            return None

        victim, lost_design = _until("a worker busy with a study task", busy_victim, STUDY_S, [(study, study_log)],
                                     poll_s=0.01)
        before = _journal_designs(results)
        os.killpg(workers[victim].pid, signal.SIGKILL)
        workers[victim].wait(timeout=30)
        assert lost_design not in before

        _until("the study's end", lambda: study.poll() is not None, STUDY_S)
        assert study.returncode == 0, study_log.read_text()[-3000:]
        summary = json.loads((tmp_path / "study.json").read_text())
        survivors = [info.get("name") for info in client.scheduler_info()["workers"].values()]
        assert victim not in survivors and len(survivors) == 1
    finally:
        if client is not None:
            client.close(timeout=10)
        if study is not None and study.poll() is None:
            _stop(study)
        for proc, _ in reversed(procs):
            _stop(proc)

    parsed = parse_design(yaml12.load(case.read_text()).data, case)
    ids = sorted(int(d) for d in parsed.ids)
    designs = _journal_designs(results)
    assert sorted(designs) == ids, "a design lost or run twice"
    assert len(before) < len(ids), "the worker was killed after the study had finished"
    assert summary["execution"]["designs_computed"] == len(ids)
    assert summary["execution"]["workers"] == 2
    evaluator = Evaluator.of(parsed)
    journal = Journal(out, STEM, evaluator.columns, parsed.fingerprint(), len(ids))
    serial = evaluator.rows(parsed.ids, parsed.values)
    assert [r["status"] for r in serial].count("ok") >= len(ids) // 2  # the sample is not all refused designs
    for row in serial:
        _same(row, journal.done[int(row["design"])])


def _address(scheduler_file: Path) -> str | None:
    try:
        return json.loads(scheduler_file.read_text())["address"]
    except (OSError, ValueError, KeyError):
        return None  # written but not complete yet
