"""A design study whose Dask cluster fails ends with one line, exit code 2, the finished rows
kept, within the times compare.studies.design.cluster states (docs/design-studies.md, "When the
cluster fails"): an address where no scheduler answers (a silent TCP server, an HTTP server, a
banner of another service), workers killed again and again, no worker at all, a scheduler
killed mid-study; and a study leaves nothing in the system's temporary folder.  Loopback only
(127.0.0.1); every study is a few designs of six poses."""
from __future__ import annotations

import contextlib
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from compare.studies.design import cluster as clusters
from compare.studies.design.study import run_study
from compare.casefiles.errors import ClusterError
from conftest import ROOT
from test_design_studies import design, study_of

pytest.importorskip("distributed")


def tiny(n: int = 6, no_workers_s: float = 1.0) -> dict:
    """``n`` Latin-hypercube designs of the Table 1 machine on a 3 x 2 map, one design per task."""
    data = design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"], "min": 0.001,
                                       "max": 0.005},
                              "a": {"key": "robot.a", "min": 0.45, "max": 0.55}},
                  sampling={"method": "latin", "samples": n, "seed": 1},
                  execution={"target_task_s": 0.01, "no_workers_timeout_s": no_workers_s})
    data["base"]["workspace"]["y"]["points"] = 3
    data["base"]["workspace"]["z"]["points"] = 2
    return data


@contextlib.contextmanager
def server(greeting: bytes | None):
    """A loopback TCP server that accepts every connection and sends ``greeting`` (None: nothing,
    ever); yields its address."""
    sock = socket.create_server(("127.0.0.1", 0))
    held, stop = [], threading.Event()

    def serve():
        sock.settimeout(0.1)
        while not stop.is_set():
            try:
                conn, _ = sock.accept()
            except OSError:
                continue
            held.append(conn)
            if greeting is not None:
                conn.sendall(greeting)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{sock.getsockname()[1]}"
    finally:
        stop.set()
        thread.join()
        for conn in held:
            conn.close()
        sock.close()


@pytest.mark.parametrize("greeting, pattern", [
    (None, r"accepts connections but sends nothing within 0\.3 s"),
    (b"HTTP/1.1 400 Bad Request\r\n\r\n", r"answers, but not as a Dask scheduler \(it sent 'HTTP/1.1 400 Bad'\)"),
    (b"SSH-2.0-OpenSSH_9.6\r\n", r"answers, but not as a Dask scheduler \(it sent 'SSH-2.0-OpenSSH_'\)"),
])
def test_an_address_where_no_dask_scheduler_answers_is_refused_by_the_probe(monkeypatch, greeting, pattern):
    """The probe reads the scheduler's greeting (Dask's handshake, sent first by the listener)
    before Dask reads anything: 'HTTP/1.1' read as Dask's frame size would be 3.5e18 bytes
    (the "asks for more memory" of before)."""
    monkeypatch.setattr(clusters, "GREETING_S", 0.3)
    with server(greeting) as address:
        start = time.monotonic()
        with pytest.raises(ClusterError, match=rf"^--scheduler {address}: {pattern}"):
            clusters.probe(address)
        assert time.monotonic() - start < 2.0
    with pytest.raises(ClusterError, match="cannot reach a Dask scheduler there"):
        clusters.probe(address)  # closed now


def _cli(path: Path, *args: str, env=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "compare", str(path), "--quiet", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120, env=env)


def test_a_scheduler_address_that_never_answers_ends_in_one_line_within_the_stated_time(tmp_path):
    """Before: a TCP server that accepts and never answers hung the study past 200 s (Dask's
    client timeout, 10 s, does not bound its handshake).  Now: one line, exit 2, nothing
    written, after GREETING_S (5 s) plus the start of the command (~2 s idle; the bound leaves
    room for a loaded machine; the probe's own time is checked to the second above)."""
    path = tmp_path / "study.yaml"
    path.write_text(json.dumps(tiny()))
    out = tmp_path / "out"
    with server(None) as address:
        start = time.monotonic()
        proc = _cli(path, "--out", str(out), "--scheduler", address)
        elapsed = time.monotonic() - start
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"error: --scheduler {address}: accepts connections but sends nothing within 5 s")
    assert lines[0].endswith("nothing was written")
    assert clusters.GREETING_S <= elapsed < 60
    assert not out.exists()


def test_an_http_server_at_the_scheduler_address_is_refused_in_one_line(monkeypatch):
    """Before: Dask sent its handshake, read the reply 'HTTP/1.1 400 ...' as a frame size and
    answered "asks for more memory than this machine has".  An HTTP server waits for a request:
    the probe, which sends nothing, hears nothing and says so."""
    import http.server

    monkeypatch.setattr(clusters, "GREETING_S", 0.3)
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.SimpleHTTPRequestHandler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        with pytest.raises(ClusterError, match=r"sends nothing within 0\.3 s .*an HTTP server"):
            clusters.probe(f"tcp://127.0.0.1:{httpd.server_address[1]}")
    finally:
        httpd.shutdown()
        httpd.server_close()


def _rows(path: Path) -> int:
    return max(len(path.read_text().splitlines()) - 1, 0) if path.exists() else 0


def test_workers_that_die_stop_the_study_in_one_line_with_its_rows_kept(tmp_path):
    """A 1-worker cluster that gives a task up at its first dead worker (allowed-failures 0):
    its worker killed (os.kill, SIGKILL) again and again as the nanny restarts it, while the
    study runs, ends it with KilledWorker's one line, the rows before kept -- not a traceback."""
    import dask.config
    from dask.distributed import Client, LocalCluster

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                               scheduler_kwargs={"dashboard_address": ":0"}, silence_logs=logging.CRITICAL)
    client = Client(cluster)
    try:
        results = tmp_path / "a" / "k_designs.csv"
        stop = threading.Event()

        def kill_workers_again_and_again():  # as they come back, until one dies running a task
            deadline = time.monotonic() + 30
            while _rows(results) < 3 and time.monotonic() < deadline:  # 2 calibrated here, 1 from the worker
                time.sleep(0.005)
            while not stop.is_set() and time.monotonic() < deadline:
                with contextlib.suppress(Exception):
                    for pid in client.run(os.getpid, wait=True).values():
                        os.kill(pid, signal.SIGKILL)
                stop.wait(0.05)

        killer = threading.Thread(target=kill_workers_again_and_again)
        killer.start()
        try:
            with pytest.raises(ClusterError, match=r"^a task of the study killed the workers that ran it"):
                run_study(study_of(tiny(40)), tmp_path / "a", "k", scheduler=cluster.scheduler_address,
                          progress=False)
        finally:
            stop.set()
            killer.join()
        assert 3 <= _rows(results) < 40
    finally:
        client.close()
        cluster.close()


def test_a_cluster_without_workers_stops_the_study_after_the_stated_wait(tmp_path):
    """A scheduler with no worker (as when every external worker is gone or a nanny fails to
    start one): before, the study waited for ever; now it stops after
    execution.no_workers_timeout_s (1 s), one line, the two designs calibrated in this process
    kept. (A cluster of no workers from the start: a killed worker's nanny may restart it, which
    made a killed-worker version of this test depend on timing.)"""
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=0, threads_per_worker=1, processes=True, dashboard_address=None,
                           scheduler_kwargs={"dashboard_address": ":0"}, silence_logs=logging.CRITICAL)
    client = Client(cluster)
    try:
        assert not client.scheduler_info()["workers"]
        start = time.monotonic()
        with pytest.raises(ClusterError, match=r"^no Dask worker for 1 s \(the scheduler at tcp://127\.0\.0\.1:"):
            run_study(study_of(tiny(6)), tmp_path / "b", "n", scheduler=cluster.scheduler_address, progress=False)
        assert time.monotonic() - start < 1 + clusters.QUERY_S + 5  # 2 designs calibrated here, then 1 s
        assert _rows(tmp_path / "b" / "n_designs.csv") == 2
    finally:
        client.close()
        cluster.close()


def test_a_scheduler_killed_mid_study_ends_it_in_one_line_with_its_rows_kept(tmp_path):
    """An external cluster (its own process group) killed with SIGKILL once the first task's rows
    are in: before, FutureCancelledError tracebacks (or a wait for ever); now one line, within a
    few seconds."""
    script = ("import logging, time\nfrom distributed import LocalCluster\n"
              "c = LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None, "
              "scheduler_kwargs={'dashboard_address': ':0'}, silence_logs=logging.CRITICAL)\n"
              "print(c.scheduler_address, flush=True)\ntime.sleep(120)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, start_new_session=True)
    results = tmp_path / "s_designs.csv"
    killed = []
    try:
        address = proc.stdout.readline().strip()
        assert address.startswith("tcp://127.0.0.1:"), address

        def kill_when_the_cluster_computes():
            deadline = time.monotonic() + 30
            while _rows(results) < 3 and time.monotonic() < deadline:
                time.sleep(0.005)
            os.killpg(proc.pid, signal.SIGKILL)
            killed.append(time.monotonic())

        killer = threading.Thread(target=kill_when_the_cluster_computes)
        killer.start()
        with pytest.raises(ClusterError, match=r"^lost the Dask scheduler \(the scheduler at tcp://127\.0\.0\.1:"):
            run_study(study_of(tiny(200)), tmp_path, "s", scheduler=address, progress=False)
        stopped = time.monotonic()
        killer.join()
        assert stopped - killed[0] < clusters.QUERY_S + clusters.CLOSE_S + 2
        assert 3 <= _rows(results) < 200
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)


def test_a_study_leaves_nothing_in_the_temporary_folder_and_no_nan_cells(tmp_path, monkeypatch):
    """Before: dask-scratch-space/global.lock and purge.lock stayed in the system's temporary
    folder after every study.  The local cluster's scratch space is a folder of the study's own,
    removed at the end: the temporary folder (here a fresh one) is empty afterwards.  The rows
    (the results file, --format csv) have empty cells where a value does not exist (the docs),
    no ``nan``."""
    import tempfile

    from compare.studies.design.summary import render_csv

    temporary = tmp_path / "tmp"
    temporary.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temporary))
    data = tiny(4, no_workers_s=60)
    data["parameters"]["a"] = {"key": "robot.a", "values": [0.5, 2.0]}  # rails at 2 m: no pose reached
    data["parameters"]["area"]["points"] = 2
    data["sampling"] = {"method": "grid"}
    result = run_study(study_of(data), tmp_path / "out", "t", workers=1, progress=False)
    assert result.execution.workers == 1 and result.execution.computed == 4
    assert list(temporary.iterdir()) == []
    for text in ((tmp_path / "out" / "t_designs.csv").read_text(), render_csv(result)):
        cells = [c for line in text.splitlines()[1:] for c in line.split(",")]
        assert "nan" not in cells and "" in cells
