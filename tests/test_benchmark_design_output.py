"""``python -m benchmarks --design`` prints a table like the plain benchmark; ``--json`` gives JSON.

The studies and the cluster are replaced by fixed results (the measured row of
docs/design-studies.md: 100 designs 13.6 s on 1 worker, 9.2 s on 2 -> 13.6 / 9.2 = 1.48x; 2.9 ms
per empty task against a 3.0 s mean task = 0.097 %), so only the output is tested here, in
milliseconds.
"""
from __future__ import annotations

import json

import pytest

import benchmarks.design as design
from benchmarks.__main__ import main

WALL = {(100, 1): 13.6, (100, 2): 9.2, (1000, 2): 80.4}


def _run(designs, points, workers, regular=False):
    wall = WALL[designs, workers] * (1.5 if regular else 1.0)
    return {"designs": designs, "poses_per_design": points * points, "workers": workers, "wall_s": wall,
            "designs_per_s": round(designs / wall, 2), "fe_poses_per_s": round(designs * points * points / wall),
            "tasks": 53, "designs_per_task": 19, "task_s_mean": 3.0, "calibration": {}}


@pytest.fixture
def fixed_studies(monkeypatch):
    monkeypatch.setattr(design, "run", _run)
    monkeypatch.setattr(design, "scheduler_overhead", lambda: {"workers": 4, "empty_tasks": 1000, "wall_s": 2.9,
                                                               "ms_per_task": 2.9})
    monkeypatch.setattr(design, "per_design", lambda points, repeat: {
        "poses": 10000, "valid_poses": 8200, "repeat": repeat, "cpu_ms": {"fe": 10.0, "analytic": 10.0, "row": 50.0},
        "wall_ms": {"fe": 11.0, "analytic": 11.0, "row": 55.0}, "ratio_cpu": 2.5, "ratio_wall": 2.5})
    monkeypatch.setattr(design, "regular_map", lambda points: {
        "points": points * points, "map_cpu_s": 0.4, "map_wall_s": 0.4, "regular_cpu_s": 0.6, "regular_wall_s": 0.6,
        "evaluations": 500000, "fraction_cpu": 1.5})
    monkeypatch.setattr(design, "spatial_design", lambda: {
        "case": "cases/design_6ups.yaml", "designs": 3, "poses": 25, "valid_poses": 25, "cpu_s_per_design": 0.2,
        "cpu_us_per_pose": 8000.0, "cpu_ms": {"fe": 120.0, "analytic": 4.0, "row": 170.0}, "ratio_cpu": 1.37})
    monkeypatch.setattr(design, "lower_design", lambda: {
        "case": "cases/design_delta.yaml", "designs": 4, "poses": 4, "valid_poses": 4, "cpu_s_per_design": 0.1,
        "cpu_us_per_pose": 25000.0, "cpu_ms": {"fe": 60.0, "analytic": 10.0, "row": 100.0}, "ratio_cpu": 1.43})


def test_design_benchmark_prints_a_table_not_json(fixed_studies, capsys):
    assert main(["--design"]) == 0
    out, err = capsys.readouterr()
    with pytest.raises(json.JSONDecodeError):
        json.loads(out)
    table = err.splitlines()[1:]
    assert table[0].split() == ["study", "designs", "poses", "workers", "wall", "s", "designs/s", "FE", "poses/s",
                                "tasks", "per", "task", "task", "s"]
    assert [line.split()[:5] for line in table[1:]] == [["speed-up", "100", "10000", "1", "13.60"],
                                                        ["speed-up", "100", "10000", "2", "9.20"],
                                                        ["scale", "1000", "10000", "2", "80.40"],
                                                        ["regular", "1000", "10000", "2", "120.60"]]
    assert "13.60 s -> 9.20 s = 1.48x" in out
    assert "2.900 ms per task = 0.10 % of the mean task" in out
    # the goals, from the fixed numbers: 50 / (10 + 10) = 2.5x; 80.4 s > 25 s; 120.6 / 80.4 = 1.5x; 0.6 / 0.4
    assert "row 50.0 ms CPU against the bare FE 10.0 ms + analytic 10.0 ms = 2.50x" in out
    assert "goal <= 2x: goal missed" in out and "(goal <= 1.5x: goal met)" in out
    assert "= 150 % (500000 predicate points; goal <= 20 %: goal missed)" in out
    assert "on 2 workers: goal missed, scaled to 1,000 designs)" in out  # 80.4 s > 25 s
    assert "load average (1 min) before / after:" in out
    assert "lower-mobility design (cases/design_delta.yaml, 4 poses): 0.100 s CPU per design" in out


def test_design_benchmark_json_is_json_with_the_flags_passed_on(fixed_studies, capsys):
    assert main(["--design", "--json", "--designs", "1000", "--points", "100"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows["speedup_ratio"] == 1.48 and rows["scale"]["wall_s"] == 80.4
    assert rows["overhead"]["fraction_of_mean_task"] == pytest.approx(2.9e-3 / 3.0, abs=1e-5)


def test_an_unknown_flag_of_the_plain_benchmark_is_refused(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--designs", "3"])
    assert stop.value.code == 2 and "unrecognized arguments: --designs 3" in capsys.readouterr().err


def test_the_scale_goal_is_not_judged_on_smaller_maps(fixed_studies, capsys):
    """The 1,000 x 10^4 goal says nothing of designs of 2,500 poses: not judged, not "met"."""
    assert main(["--design", "--points", "50"]) == 0
    out = capsys.readouterr().out
    assert "on 2 workers: not judged at 2500 poses per design on 2 workers)" in out
    assert "x off (goal <= 1.5x: not judged at 2500 poses per design)" in out
