"""The designs of a study on Dask (dask.distributed): a local cluster of this machine's cores by
default, or an existing cluster by address (``--scheduler tcp://HOST:PORT``, or Dask's own
``DASK_SCHEDULER_ADDRESS``).

The work is cut into tasks of whole designs (a design's global indices and regular workspace
need all its poses; inside a task the batched FE runs the poses in its own blocks of 8,192
models).  A task's size comes from the cost measured here on the first designs: about
``target_task_s`` seconds of work, and at least four tasks per worker so the cluster stays busy
to the end.  Rows reach the journal as each task finishes.  A worker that dies takes only its
task with it: the scheduler runs that task again elsewhere (Dask's ``allowed-failures``).
"""
from __future__ import annotations

import logging
import math
import os
import shutil
import signal
import time
import tracemalloc
from dataclasses import dataclass, field

import numpy as np

from compare.casefiles.errors import CaseError, ClusterError
from compare.outputs.progress import Progress
from compare.studies.design.cluster import _one_line


@dataclass
class Execution:
    """How the designs ran (the summary's ``execution`` block)."""

    scheduler: str = "none (every design was read back)"
    workers: int = 0
    tasks: int = 0
    designs_per_task: int = 0
    calibration_s_per_design: float | None = None
    calibration_peak_mb: float | None = None
    poses_per_design: int | None = None
    computed: int = 0
    read_back: int = 0
    wall_s: float = 0.0
    task_s: list = field(default_factory=list)

    def describe(self) -> dict:
        task = np.asarray(self.task_s, dtype=float)
        return {"scheduler": self.scheduler, "workers": self.workers, "tasks": self.tasks,
                "designs_per_task": self.designs_per_task, "designs_computed": self.computed,
                "designs_read_back": self.read_back, "wall_s": round(self.wall_s, 3),
                "designs_per_s": round(self.computed / self.wall_s, 3) if self.wall_s > 0 and self.computed else None,
                "calibration": {"s_per_design": self.calibration_s_per_design,
                                "s_per_pose": (self.calibration_s_per_design / self.poses_per_design
                                               if self.calibration_s_per_design and self.poses_per_design else None),
                                "peak_mb_per_design": self.calibration_peak_mb},
                "task_s": {"mean": float(task.mean()), "max": float(task.max())} if task.size else None}


def _run_chunk(evaluator, designs, values):
    """One Dask task: the rows of a chunk of designs, and the seconds they took."""
    start = time.perf_counter()
    rows = evaluator.rows(designs, values)
    return rows, time.perf_counter() - start


def chunk_size(pending: int, workers: int, s_per_design: float, target_s: float) -> int:
    """Designs per task: ~``target_s`` of work, and at least 4 tasks per worker.

    >>> chunk_size(1000, 2, 0.15, 2.0)
    13
    >>> chunk_size(10, 4, 0.1, 2.0)
    1
    """
    by_time = max(1, int(round(target_s / max(s_per_design, 1e-6))))
    by_balance = max(1, math.ceil(pending / (4 * max(workers, 1))))
    return int(min(by_time, by_balance))


WORKER_MB = 75.0
"""A local worker process's memory before its designs' arrays: measured 64 MB idle and 72 MB after
a design of 6 poses (psutil RSS; dask 2026.11, numpy 2.4, Python 3.11, docs/design-studies.md)."""


def memory_mb() -> float | None:
    """This machine's physical memory (os.sysconf), None where the platform does not say."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") / 2 ** 20
    except (ValueError, OSError, AttributeError):
        return None


def check_workers(n: int, per_design_mb: float = 0.0) -> None:
    """Refuse ``--workers n`` beyond 4 processes per core or beyond this machine's memory at
    :data:`WORKER_MB` plus ``per_design_mb`` (a design's peak, measured on the first) each.

    >>> check_workers(1)
    """
    cores = os.cpu_count() or 1
    if n > 4 * cores:
        raise CaseError(f"--workers: {n} processes on {cores} cores (at most 4 per core, {4 * cores} here; a "
                        "design study is compute-bound, more processes than cores only share them)")
    total = memory_mb()
    each = WORKER_MB + max(per_design_mb, 0.0)
    if total is not None and n * each > total:
        raise CaseError(f"--workers: {n} processes need ~{n * each / 1024:.1f} GB (~{each:.0f} MB each) and this "
                        f"machine has {total / 1024:.1f} GB: at most {max(int(total // each), 1)} here")


def local_workers(workers: int | None, per_design_mb: float = 0.0) -> int:
    """The local cluster's size: ``--workers`` checked (:func:`check_workers`), or by default
    this machine's cores, fewer where its memory holds fewer.

    >>> local_workers(1)
    1
    """
    if workers is not None:
        check_workers(workers, per_design_mb)
        return workers
    cores, total = os.cpu_count() or 1, memory_mb()
    fits = cores if total is None else int(total // (WORKER_MB + max(per_design_mb, 0.0)))
    return max(1, min(cores, fits))


def scheduler_address(flag: str | None) -> str | None:
    """``--scheduler`` if given, else Dask's configuration (``DASK_SCHEDULER_ADDRESS``), else None
    (a local cluster)."""
    if flag:
        return flag
    try:
        import dask.config

        return dask.config.get("scheduler-address", None) or None
    except ImportError:
        return None


def run_designs(evaluator, designs: np.ndarray, values: np.ndarray, on_rows, *, scheduler: str | None = None,
                workers: int | None = None, target_task_s: float = 2.0, progress: bool = True,
                calibrate: int = 2, no_workers_s: float = 60.0) -> Execution:
    """Evaluate ``designs`` (n,) with ``values`` (n, n_parameters) on Dask, calling
    ``on_rows(rows)`` in this process as each task's rows arrive.

    The first ``calibrate`` designs run here first (their rows are results like the others):
    the first one also warms this process up and gives the peak memory of one design, the last
    one the seconds per design that size the tasks.  A cluster that cannot finish the designs
    raises :class:`~compare.casefiles.errors.ClusterError` (compare.studies.design.cluster: within ``no_workers_s``
    without any worker, or at once), the rows already passed to ``on_rows`` kept.
    """
    info = Execution()
    start = time.perf_counter()
    n = len(designs)
    bar = Progress(n, "designs", enabled=progress, rate=True, log_every_s=5.0, redraw_s=0.2)
    head = min(calibrate, n)
    if head < n and scheduler_address(scheduler) is not None:
        from compare.studies.design.cluster import probe

        probe(scheduler_address(scheduler))  # a wrong address is refused before any design runs
    try:
        for k in range(head):
            tracing = k == 0
            if tracing:
                tracemalloc.start()
            t0 = time.perf_counter()
            rows = evaluator.rows(designs[k:k + 1], values[k:k + 1])
            seconds = time.perf_counter() - t0
            if tracing:
                info.calibration_peak_mb = tracemalloc.get_traced_memory()[1] / 2 ** 20
                tracemalloc.stop()
            info.calibration_s_per_design = seconds
            info.poses_per_design = int(rows[0]["poses"]) or info.poses_per_design
            on_rows(rows)
            info.computed += 1
            bar.advance(1)
        if head < n:
            from compare.studies.design.cluster import quiet_logs

            with quiet_logs():
                _distributed(evaluator, designs[head:], values[head:], on_rows, info, bar, scheduler, workers,
                             target_task_s, no_workers_s)
    finally:
        if tracemalloc.is_tracing():
            tracemalloc.stop()
        bar.close()
        info.wall_s = time.perf_counter() - start
    return info


def _distributed(evaluator, designs, values, on_rows, info: Execution, bar: Progress, scheduler, workers,
                 target_task_s, no_workers_s) -> None:
    from compare.studies.design import cluster as clusters

    address = scheduler_address(scheduler)
    cluster = client = None
    try:
        if address is None:
            cluster = local_cluster(local_workers(workers, info.calibration_peak_mb or 0.0))
            client = _local_client(cluster)
            count = len(cluster.workers)
            info.scheduler = f"LocalCluster ({count} worker process{'' if count == 1 else 'es'}, 1 thread each)"
            what = "the local cluster"
        else:
            client = clusters.connect(address)
            info.scheduler = f"Dask scheduler at {clusters.shown(address)}"
            what = f"the scheduler at {clusters.shown(address)}"
        n_workers = clusters.worker_count(client, what)
        info.workers = n_workers
        size = chunk_size(len(designs), n_workers, info.calibration_s_per_design or 1.0, target_task_s)
        info.designs_per_task = size
        futures = []
        for start in range(0, len(designs), size):
            chunk = slice(start, start + size)
            futures.append(client.submit(_run_chunk, evaluator, designs[chunk], values[chunk], pure=False, retries=2,
                                         key=f"designs-{int(designs[start])}-{os.getpid()}-{time.monotonic_ns()}"))
        info.tasks = len(futures)

        def arrived(value) -> None:
            rows, seconds = value
            info.task_s.append(seconds)
            on_rows(rows)
            info.computed += len(rows)
            bar.advance(len(rows))

        clusters.gather(client, futures, arrived, what, no_workers_s)
    finally:
        clusters.close(client, cluster)
        if cluster is not None:
            shutil.rmtree(getattr(cluster, "scratch", ""), ignore_errors=True)


def _local_client(cluster):
    from dask.distributed import Client

    try:
        return Client(cluster, timeout="30s")
    except Exception as exc:  # noqa: BLE001
        raise ClusterError(f"the local Dask cluster does not answer ({_one_line(exc)})") from None


def local_cluster(workers: int | None):
    """A LocalCluster of ``workers`` processes (default: this machine's cores), one thread each,
    no dashboard, quiet logs, its scratch space in a folder of its own (``cluster.scratch``,
    removed by the study when it closes the cluster; Dask's default, ``dask-scratch-space`` in
    the system's temporary folder, is shared and keeps its lock files).  Its worker processes
    ignore SIGINT: a Ctrl-C in the terminal (sent to the whole process group) stops the study
    here, which closes the cluster."""
    import tempfile

    import dask.config
    from dask.distributed import LocalCluster

    n = workers or os.cpu_count() or 1
    # measured (docs/design-studies.md): a design allocates ~70 MB of arrays and frees them;
    # Dask's default MALLOC_TRIM_THRESHOLD_=65536 hands that memory back to the OS after every
    # design and faults it in again (~15 % per design), and its statistical profiler samples
    # the computing thread every 10 ms (~5 %): both off for the workers this process spawns
    dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                     "distributed.worker.profile.enabled": False})
    scratch = tempfile.mkdtemp(prefix="compare-dask-")
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # inherited by the spawned workers
    try:
        # no dashboard; the scheduler's own HTTP endpoint (health, metrics) on a free port, so two
        # studies on one machine do not collide on 8787
        with dask.config.set({"temporary-directory": scratch}):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                   scheduler_kwargs={"dashboard_address": ":0"}, silence_logs=logging.CRITICAL,
                                   local_directory=scratch)
    except Exception as exc:  # noqa: BLE001 -- "Nanny failed to start", a timeout, no memory: one answer
        shutil.rmtree(scratch, ignore_errors=True)
        raise ClusterError(f"the local Dask cluster of {n} workers did not start ({_one_line(exc)})") from None
    finally:
        signal.signal(signal.SIGINT, previous)
    import weakref

    cluster.scratch = scratch
    weakref.finalize(cluster, shutil.rmtree, scratch, True)  # a cluster closed by its owner leaves nothing either
    return cluster
