"""Design studies (docs/design-studies.md): the sample, the known best design, the mass by hand,
the distributed result equal to the serial one, a killed worker retried, a killed or interrupted
study continued without a design lost or computed twice, bad input refused."""
from __future__ import annotations

import copy
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from compare.casefiles import yaml12
from compare.studies.design.evaluate import Evaluator
from compare.studies.design.spec import parse_design
from compare.studies.design.study import run_study
from compare.casefiles.errors import CaseError
from conftest import ROOT

pytest.importorskip("distributed")

BASE = {
    "name": "Table 1 machine, a small map",
    "robot": {"a": 0.5, "platform": {"h1": 0.1, "h2": 0.1, "h3": 0.1732}, "offsets": {"d1": 0.15, "d2": 0.15, "d3": 0.1},
              "bars": {"length": 0.8, "count": 2, "E": 200.0e9, "area": {"start": 0.00356, "end": 0.001632},
                       "model": "tapered"},
              "drives": {"lead": 0.01, "gear_ratio": 2, "k_tor": 3.0e4}},
    "workspace": {"y": {"start": -0.3, "stop": 0.3, "points": 7}, "z": {"start": 0.1, "stop": 0.5, "points": 3},
                  "phi_deg": 0.0},
    "wrench": {"fy": 0.0, "fz": 500.0, "mx": 0.0},
    "masses": {"platform": {"m": 20.0, "J": 0.15}, "carriages": 4.0, "bar_density": 7850.0},
}


def design(**changes) -> dict:
    data = {"name": "test study", "study": "design", "base": copy.deepcopy(BASE),
            "parameters": {"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"],
                                    "values": [0.001, 0.002, 0.004]},
                           "E": {"key": "robot.bars.E", "values": [70.0e9, 200.0e9]}},
            "sampling": {"method": "grid"}, "regular_workspace": False}
    data.update(changes)
    return data


def study_of(data: dict, path: Path | None = None):
    return parse_design(copy.deepcopy(data), path)


def same_rows(a: list[dict], b: list[dict]) -> None:
    """Bit-for-bit equal rows (NaN equal to NaN)."""
    assert len(a) == len(b)
    for ra, rb in zip(a, b):
        assert ra.keys() == rb.keys()
        for k in ra:
            va, vb = ra[k], rb[k]
            if isinstance(va, float) and math.isnan(va):
                assert isinstance(vb, float) and math.isnan(vb), k
            else:
                assert va == vb, (k, va, vb)


@pytest.fixture(scope="module")
def cluster():
    from compare.studies.design.execute import local_cluster

    c = local_cluster(2)
    yield c
    c.close()


def test_grid_study_finds_the_best_design_known_by_construction(tmp_path, cluster):
    """The compliance of the Table 1 machine is a sum of positive terms, each 1/(E A) of a bar or
    1/k of a drive: the stiffest design of every grid over a uniform bar area and E is the one
    with the largest E A, and the lightest the one with the smallest area (the mass does not
    depend on E).  Hand calculation of the mass (Table 1, rho = 7850 kg/m^3): two chains of two
    bars of 0.8 m and 0.004 m^2, 20 kg platform, three 4 kg carriages: 7850 * 2 * 2 * 0.8 * 0.004
    + 20 + 12 = 132.48 kg."""
    data = design(objectives={"min_k_trans_min_fem": "max", "moving_mass_kg": "min"})
    study = study_of(data)
    assert len(study.ids) == 6
    result = run_study(study, tmp_path, "grid", scheduler=cluster.scheduler_address, progress=False)
    from compare.studies.design.summary import summarize

    s = summarize(result)
    assert s["best"]["min_k_trans_min_fem"]["parameters"] == {"area": 0.004, "E": 200.0e9}
    assert s["best"]["moving_mass_kg"]["parameters"]["area"] == 0.001
    heaviest = max(r["moving_mass_kg"] for r in result.rows)
    assert heaviest == pytest.approx(7850 * 2 * 2 * 0.8 * 0.004 + 20 + 12, rel=1e-14)
    # the Pareto front of (mass min, stiffness max): for each area the E = 200 GPa design only
    front = s["pareto"]["front"]
    assert [e["parameters"] for e in front] == [{"area": a, "E": 200.0e9} for a in (0.001, 0.002, 0.004)]
    # the stiffness grows with the area and E: Spearman's rho of area > 0, of E > 0
    rho = s["sensitivity"]["values"]["min_k_trans_min_fem"]
    assert rho["area"] > 0 and rho["E"] > 0
    assert s["fem_vs_analytic"]["max"] < 1e-9


def test_distributed_result_equals_the_serial_result_exactly(tmp_path, cluster):
    """A Latin-hypercube study on the 2-worker cluster and the same designs evaluated one by one
    in this process: the same rows, bit for bit (the results file round-trips every double)."""
    data = design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"], "min": 0.001,
                                       "max": 0.005, "log": True},
                              "a": {"key": "robot.a", "min": 0.4, "max": 0.6}},
                  sampling={"method": "latin", "samples": 12, "seed": 7})
    study = study_of(data)
    result = run_study(study, tmp_path, "lhs", scheduler=cluster.scheduler_address, progress=False)
    assert result.execution.tasks >= 2
    serial = Evaluator.of(study).rows(study.ids, study.values)
    same_rows(result.rows, serial)
    # and read back from the file, in a second run that computes nothing
    again = run_study(study, tmp_path, "lhs", scheduler=cluster.scheduler_address, progress=False)
    assert again.execution.computed == 0 and again.execution.read_back == 12
    same_rows(again.rows, serial)


def test_sampling_is_reproducible_from_the_seed():
    """The same seed gives the same designs; another seed others.  A Latin hypercube of n
    samples puts exactly one sample in each of the n equal strata of every parameter (McKay,
    Beckman & Conover 1979), in log for a log parameter."""
    data = design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"], "min": 0.001,
                                       "max": 0.004, "log": True},
                              "a": {"key": "robot.a", "min": 0.4, "max": 0.6}},
                  sampling={"method": "latin", "samples": 10, "seed": 3})
    one, two = study_of(data), study_of(data)
    np.testing.assert_array_equal(one.values, two.values)
    other = copy.deepcopy(data)
    other["sampling"]["seed"] = 4
    assert not np.array_equal(study_of(other).values, one.values)
    area, a = one.values[:, 0], one.values[:, 1]
    strata = np.floor(np.log(area / 0.001) / np.log(4.0) * 10).astype(int)
    assert sorted(strata.tolist()) == list(range(10))
    assert sorted(np.floor((a - 0.4) / 0.2 * 10).astype(int).tolist()) == list(range(10))
    sobol = copy.deepcopy(data)
    sobol["sampling"] = {"method": "sobol", "samples": 8, "seed": 3}
    np.testing.assert_array_equal(study_of(sobol).values, study_of(sobol).values)


def test_constraints_keep_the_designs_that_meet_them():
    """A grid of 3 x 3 with "E * area >= 3e8": the pairs (E, area) whose product (hand) reaches
    3e8 N -- 200 GPa with 0.002 and 0.004 m^2, 100 GPa with 0.004 -- are kept, in grid order."""
    data = design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"],
                                       "values": [0.001, 0.002, 0.004]},
                              "E": {"key": "robot.bars.E", "values": [70.0e9, 100.0e9, 200.0e9]}},
                  constraints=["E * area >= 3e8"])
    study = study_of(data)
    assert study.sampled == 9
    assert study.values.tolist() == [[0.002, 200.0e9], [0.004, 100.0e9], [0.004, 200.0e9]]
    assert study.ids.tolist() == [5, 7, 8]


def _rows_in(path: Path) -> list[int]:
    if not path.exists():
        return []
    lines = path.read_text().splitlines()[1:]
    return [int(line.split(",", 1)[0]) for line in lines if line]


def _slow_study(tmp_path: Path, n: int = 40) -> Path:
    data = design(parameters={"area": {"keys": ["robot.bars.area.start", "robot.bars.area.end"], "min": 0.001,
                                       "max": 0.005},
                              "a": {"key": "robot.a", "min": 0.45, "max": 0.55}},
                  sampling={"method": "latin", "samples": n, "seed": 1},
                  execution={"target_task_s": 0.2})
    data["base"]["workspace"]["y"]["points"] = 41
    data["base"]["workspace"]["z"]["points"] = 11
    path = tmp_path / "slow.yaml"
    path.write_text(json.dumps(data))
    return path


def _start(path: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "compare", str(path), "--out", str(out), "--quiet", "--workers", "2",
                             "--format", "json"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def _wait_rows(results: Path, proc: subprocess.Popen, at_least: int, timeout: float = 90.0) -> None:
    deadline = time.monotonic() + timeout
    while len(_rows_in(results)) < at_least:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no rows appeared"
        time.sleep(0.05)


@pytest.mark.slow
def test_a_study_stopped_at_any_point_continues_without_losing_or_repeating_a_design(tmp_path):
    """Ctrl-C (to the whole process group, as a terminal sends it) keeps the finished rows and
    says so (exit 130); SIGKILL of the study and its workers in the middle of the rerun keeps
    every row flushed before it; the third run computes exactly the designs still missing."""
    path = _slow_study(tmp_path)
    out = tmp_path / "out"
    results = out / "slow_designs.csv"
    proc = _start(path, out)
    _wait_rows(results, proc, 5)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    kept = _rows_in(results)
    assert f"{len(kept)} of 40 designs are kept" in err.strip().splitlines()[-1]

    proc = _start(path, out)
    _wait_rows(results, proc, len(kept) + 5)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=60)
    before = _rows_in(results)  # a torn last line, if any, is not a row yet
    assert len(before) == len(set(before)) and set(kept) <= set(before)

    proc = _start(path, out)
    stdout, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    summary = json.loads(stdout)
    done = _rows_in(results)
    assert sorted(done) == list(range(40))  # every design once
    assert summary["execution"]["designs_read_back"] == len(set(before))
    assert summary["execution"]["designs_computed"] == 40 - len(set(before))
    # the rows equal a serial evaluation of the same designs
    study = parse_design(yaml12.load(path.read_text()).data, path)
    serial = {r["design"]: r for r in Evaluator.of(study).rows(study.ids[:3], study.values[:3])}
    from compare.studies.design.journal import Journal

    journal = Journal(out, "slow", Evaluator.of(study).columns, study.fingerprint(), 40)
    same_rows([journal.done[d] for d in sorted(serial)], [serial[d] for d in sorted(serial)])


@pytest.mark.slow
def test_a_killed_worker_costs_only_its_task(tmp_path):
    """A worker process of a 2-worker local cluster killed (SIGKILL) while the study runs: the
    scheduler runs its task again on a worker, and every design arrives once, equal to the
    serial rows."""
    from dask.distributed import Client

    from compare.studies.design.execute import local_cluster

    data = json.loads(_slow_study(tmp_path, 24).read_text())
    study = study_of(data)
    cluster = local_cluster(2)
    try:
        client = Client(cluster)
        pids = list(client.run(os.getpid).values())
        results = tmp_path / "k" / "kill_designs.csv"
        killed = []

        def killer():
            deadline = time.monotonic() + 60
            while len(_rows_in(results)) < 4 and time.monotonic() < deadline:
                time.sleep(0.02)
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

        thread = threading.Thread(target=killer)
        thread.start()
        result = run_study(study, tmp_path / "k", "kill", scheduler=cluster.scheduler_address, progress=False)
        thread.join()
        assert killed and pids[0] not in client.run(os.getpid).values()
        client.close()
    finally:
        cluster.close()
    assert sorted(_rows_in(results)) == sorted(study.ids.tolist())
    same_rows(result.rows, Evaluator.of(study).rows(study.ids, study.values))


def _cli(path: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "compare", str(path), "--quiet", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("change, pattern", [
    ({"parameters": {"E": {"key": "robot.bars.EE", "values": [1e9]}}},
     r"parameters\.E\.key: robot\.bars\.EE: robot\.bars has no key 'EE' \(did you mean 'E'\?\)"),
    ({"parameters": {"E": {"key": "robot.bars.E", "min": 1e9, "max": 1e9}}}, r"parameters\.E: an empty range"),
    ({"parameters": {"E": {"key": "robot.bars.E", "values": []}}}, r"parameters\.E\.values: must be a non-empty list"),
    ({"parameters": {"E": {"key": "robot.bars.E", "values": [-1.0, 1e9]}}},
     r"parameters\.E: at -1: robot\.bars\.E: must be > 0"),
    ({"constraints": ["__import__('os').system('true') > 0"]}, r"constraints\[0\]: cannot read|constraints\[0\]: "),
    ({"constraints": ["area > width"]}, r"constraints\[0\]: 'width' is not a parameter"),
    ({"constraints": ["area > 1"]}, r"constraints\[0\]: no design of the sample meets"),
    ({"objectives": {"k_max": "max"}}, r"objectives\.k_max: not a result column"),
    ({"sampling": {"method": "latin"}}, r"sampling\.samples: missing"),
    ({"parameters": {"a": {"key": "robot.a", "values": [5.0, 6.0]}}}, r"no design of the study has a valid pose"),
])
def test_bad_design_input_is_one_line_exit_2_nothing_written(tmp_path, change, pattern):
    import re

    data = design(**change)
    path = tmp_path / "bad.yaml"
    path.write_text(json.dumps(data))
    out = tmp_path / "out"
    proc = _cli(path, "--out", str(out), "--workers", "1")
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert re.search(pattern, lines[0]), lines[0]
    assert not out.exists()


def test_the_shipped_design_case_parses_and_its_flags_are_checked(tmp_path):
    """cases/design_2prr-ppr.yaml: 36 grid designs, 32 after its constraint (bar_length >=
    rail_distance + 0.1 drops (0.6 m bars, 0.6 m rails) for each of the 4 areas); --scheduler
    on an ordinary case and --modes on a design study are refused."""
    path = ROOT / "cases" / "design_2prr-ppr.yaml"
    study = parse_design(yaml12.load(path.read_text()).data, path)
    assert (study.sampled, len(study.ids)) == (36, 32)
    one_line = _cli(ROOT / "cases" / "case1.yaml", "--scheduler", "tcp://127.0.0.1:1")
    assert one_line.returncode == 2 and "--scheduler: applies to a design study" in one_line.stderr
    modes = _cli(path, "--modes", "2")
    assert modes.returncode == 2 and "--modes: does not apply to a design study" in modes.stderr
    with pytest.raises(CaseError, match="holds the results of another study"):
        other = study_of(design())
        (tmp_path / "x_designs.csv").write_text("design\n")
        (tmp_path / "x_study.json").write_text("{}")
        run_study(other, tmp_path, "x", progress=False)
