"""docs/design-data.md's walk through a finished study runs as written: its ```python blocks,
in order, in one namespace (the cells of one notebook), on the output of a small version of the
shipped study cases/design_2prr-ppr.yaml (the same parameters and the walkthrough's columns; a
7 x 5 map, 2 values per parameter and no regular workspace, so that it takes a second)."""
from __future__ import annotations

import copy

import pytest
from markdown_it import MarkdownIt

from compare.casefiles import yaml12
from conftest import CASES, ROOT
from test_design_result_constraints import finished

pytest.importorskip("pyarrow")
pytest.importorskip("xarray")
pytest.importorskip("dask.dataframe")

PAGE = ROOT / "docs" / "design-data.md"


def cells() -> list[str]:
    tokens = MarkdownIt("commonmark").parse(PAGE.read_text(encoding="utf-8"))
    return [t.content for t in tokens if t.type == "fence" and (t.info.split() or [""])[0] == "python"]


def small_shipped_study() -> dict:
    data = copy.deepcopy(yaml12.load((CASES / "design_2prr-ppr.yaml").read_text()).data)
    data["base"]["workspace"]["y"]["points"] = 7
    data["base"]["workspace"]["z"]["points"] = 5
    data["parameters"]["bar_area"]["points"] = 2
    data["parameters"]["bar_length"]["points"] = 2
    data["parameters"]["rail_distance"]["values"] = [0.4, 0.5]
    del data["objectives"]["circle_radius_m_fem"]  # the regular workspace: most of a design's time
    data["regular_workspace"] = False
    return data


def test_the_walkthrough_runs_in_order_on_a_finished_study(tmp_path, monkeypatch):
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.netcdf import write_netcdf
    from compare.studies.design.parquet import write_parquet
    from compare.studies.design.summary import summarize
    from compare.studies.sweep import run_sweep

    result = finished(small_shipped_study())
    summary = summarize(result)
    out = tmp_path / "out" / "design"
    out.mkdir(parents=True)
    write_parquet(out / "design_2prr-ppr.parquet", result, summary)
    best = summary["best"]["min_k_trans_min_fem"]
    case = Evaluator.of(result.study).case([best["parameters"][n] for n in result.study.names])
    write_netcdf(out / "design_2prr-ppr_best.nc", run_sweep(case, progress=False), "small study")

    code = cells()
    assert len(code) >= 5, "the walkthrough lost its cells"
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "walkthrough"}
    for k, cell in enumerate(code, start=1):
        exec(compile(cell, f"{PAGE.name} cell {k}", "exec"), namespace)
    assert (tmp_path / "pareto.png").stat().st_size > 1000
    assert len(namespace["designs"]) == len(result.study.ids) == 8  # 2 x 2 x 2, all meet bar_length >= a + 0.1
    assert sorted(namespace["front"]["design"]) == sorted(e["design"] for e in summary["pareto"]["front"])
    assert namespace["row"].dims == ("y",)
