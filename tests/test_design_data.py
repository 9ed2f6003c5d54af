"""A finished design study where data tools read it (docs/design-studies.md, "Results as data"):
the rows as Parquet with each column's unit in its metadata, read back by pandas, Dask and
polars; the best design's maps as an xarray Dataset in NetCDF, sliced by coordinate; the
optional extra ``data`` missing: refused when asked for, a note otherwise."""
from __future__ import annotations

import copy
import json
import math
import sys

import numpy as np
import pytest

from compare.casefiles.errors import CaseError
from compare.studies.design import datafiles
from compare.studies.design.spec import parse_design
from compare.studies.design.summary import summarize
from test_design_result_constraints import finished
from test_design_studies import design

pa = pytest.importorskip("pyarrow")
xr = pytest.importorskip("xarray")


@pytest.fixture(scope="module")
def study():
    result = finished(design(objectives={"min_k_trans_min_fem": "max", "moving_mass_kg": "min"},
                             constraints=["moving_mass_kg <= 100"]))
    return result, summarize(result)


@pytest.fixture(scope="module")
def parquet_file(study, tmp_path_factory):
    from compare.studies.design.parquet import write_parquet

    result, summary = study
    return write_parquet(tmp_path_factory.mktemp("parquet") / "study.parquet", result, summary)


def test_parquet_reads_back_every_row_bit_for_bit_in_pandas(study, parquet_file):
    """Every design, every journal column, the same doubles (NaN as a null, read back as NaN)."""
    import pandas as pd

    result, _ = study
    frame = pd.read_parquet(parquet_file)
    assert frame["design"].tolist() == [r["design"] for r in result.rows]
    for column in result.rows[0]:
        for value, row in zip(frame[column].tolist(), result.rows):
            if isinstance(row[column], float) and math.isnan(row[column]):
                assert value is None or math.isnan(value), column
            else:
                assert value == row[column], column


def test_parquet_marks_constraints_and_the_front(study, parquet_file):
    """The 0.004 m^2 designs weigh 132.48 kg by hand (test_design_result_constraints.MASS_KG) and
    break moving_mass_kg <= 100; the front is the summary's."""
    import pandas as pd

    result, summary = study
    frame = pd.read_parquet(parquet_file)
    heavy = frame["area"] == 0.004
    assert (~frame.loc[heavy, "meets_constraints"]).all() and frame.loc[~heavy, "meets_constraints"].all()
    assert set(frame.loc[heavy, "broken_constraints"]) == {"moving_mass_kg <= 100"}
    front = sorted(e["design"] for e in summary["pareto"]["front"])
    assert sorted(frame.loc[frame["on_pareto_front"], "design"]) == front


def test_parquet_carries_each_columns_unit(parquet_file):
    """Units from the case-file conventions (docs/case-files.md, SI): area m^2 and E Pa (the
    parameters' keys), the mass kg, a stiffness N/m, a compliance m/N; text columns none."""
    import pyarrow.parquet as pq

    schema = pq.read_schema(parquet_file)
    unit = {name: (schema.field(name).metadata or {}).get(b"unit", b"").decode() for name in schema.names}
    assert (unit["area"], unit["E"], unit["moving_mass_kg"]) == ("m^2", "Pa", "kg")
    assert (unit["min_k_trans_min_fem"], unit["max_ellipse_major_analytic"], unit["status"]) == ("N/m", "m/N", "")
    meta = json.loads(schema.metadata[b"pkm_stiffness"])
    assert meta["units"]["mean_k_rot_fem"] == "N m/rad"
    assert meta["result_constraints"] == ["moving_mass_kg <= 100"] and meta["study"] == "test study"


def test_dask_and_polars_read_the_same_rows(parquet_file):
    import pandas as pd

    dd = pytest.importorskip("dask.dataframe")
    pd.testing.assert_frame_equal(dd.read_parquet(parquet_file).compute().reset_index(drop=True),
                                  pd.read_parquet(parquet_file), check_dtype=False)  # string dtypes' NA differ
    pl = pytest.importorskip("polars")
    assert pl.read_parquet(parquet_file)["design"].to_list() == pd.read_parquet(parquet_file)["design"].tolist()


@pytest.fixture(scope="module")
def best_sweep(study):
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.sweep import run_sweep

    result, summary = study
    best = summary["best"]["min_k_trans_min_fem"]
    values = [best["parameters"][n] for n in result.study.names]
    return run_sweep(Evaluator.of(result.study).case(values), with_fem=True, progress=False)


def test_netcdf_maps_slice_by_coordinate(best_sweep, tmp_path):
    """The map of a 7 x 3 (y, z) grid: ds.sel(y=..., z=...) is the value of the pose at those
    coordinates (found in the sweep's poses, not by the Dataset's own reshape), in every model;
    coordinates in m, phi fixed at 0 rad."""
    from compare.studies import indices
    from compare.studies.design.netcdf import write_netcdf

    path = write_netcdf(tmp_path / "best.nc", best_sweep, "best")
    with xr.open_dataset(path) as ds:
        assert ds.sizes == {"y": 7, "z": 3}
        assert ds.y.attrs["units"] == "m" and ds.z.attrs["units"] == "m" and float(ds.phi) == 0.0
        local = indices.sweep_local(best_sweep)
        for k in (0, 5, 13, 20):
            y, z = best_sweep.poses[k, :2]
            for model in ("analytic", "fem"):
                got = float(ds[f"k_trans_min_{model}"].sel(y=y, z=z))
                assert got == local[model]["k_trans_min"][k] or (math.isnan(got) and not best_sweep.valid[k])
            assert int(ds.valid.sel(y=y, z=z)) == int(best_sweep.valid[k])
        assert ds.k_trans_min_fem.attrs["units"] == "N/m" and ds.dz_fem.attrs["units"] == "m"
        assert ds.dphi_analytic.attrs["units"] == "rad"
        row = ds.k_trans_min_fem.sel(z=0.3, method="nearest")
        assert row.dims == ("y",) and len(row) == 7


def test_netcdf_of_a_trajectory_runs_along_its_points(tmp_path):
    """A trajectory base: the variables along ``point``, the pose coordinates beside it; the
    circle of radius 0.15 m about (0, 0.3) m (cases/example2.yaml) at the points' y and z."""
    from compare.casefiles.case import parse_case
    from compare.studies.design.netcdf import write_netcdf
    from compare.studies.sweep import run_sweep

    base = {k: v for k, v in design()["base"].items() if k != "workspace"}
    base["trajectory"] = {"circle": {"centre": [0.0, 0.3], "radius": 0.15, "points": 8}, "phi_deg": 0.0}
    sweep = run_sweep(parse_case(base, None), progress=False)
    with xr.open_dataset(write_netcdf(tmp_path / "t.nc", sweep)) as ds:
        assert ds.sizes == {"point": 8} and ds.k_trans_min_fem.dims == ("point",)
        assert np.allclose(np.hypot(ds.y, ds.z - 0.3), 0.15, rtol=1e-12) and ds.y.attrs["units"] == "m"


def test_a_requested_file_without_its_library_is_refused_at_once(monkeypatch):
    """outputs.parquet: true where pyarrow does not import: one line naming the key, the missing
    module and the extra, before any design runs."""
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    with pytest.raises(CaseError, match=r'outputs\.parquet: needs pyarrow, not installed here \(the extra "data": '
                                        r'pip install -e "\.\[data\]" in the checkout') as info:
        parse_design(design(outputs={"parquet": True}), None)
    assert info.value.path == "outputs.parquet"


def test_the_cli_exits_2_and_writes_nothing_when_a_requested_library_is_missing(monkeypatch, tmp_path, capsys):
    from compare.cli.main import run

    monkeypatch.setitem(sys.modules, "xarray", None)
    path = tmp_path / "d.yaml"
    path.write_text(json.dumps(design(outputs={"netcdf": True})))
    assert run([str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "outputs.netcdf: needs xarray" in err[0]
    assert not (tmp_path / "out").exists()


def test_by_default_a_missing_library_is_a_note_and_the_csv_still_written(monkeypatch):
    """No outputs key: the Parquet file is left out with a note (the journal is written as always)."""
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    write, notes = datafiles.plan({"parquet": None, "netcdf": None}, "workspace", "st")
    assert write == ["netcdf"]
    assert notes == ['note: no st.parquet: pyarrow not installed (the extra "data": pip install -e ".[data]" in the '
                     'checkout, or pip install pyarrow xarray); the rows are in st_designs.csv']
    assert datafiles.plan({"parquet": False, "netcdf": None}, "pose", "st") == ([], [])


def test_outputs_is_checked():
    for bad, pattern in (({"parquet": "yes"}, r"outputs\.parquet: must be true or false"),
                         ({"parqet": True}, r"outputs\.parqet: unknown key \(did you mean 'parquet'\?\)")):
        with pytest.raises(CaseError, match=pattern):
            parse_design(design(outputs=copy.deepcopy(bad)), None)
    base = design()["base"]
    pose = {k: v for k, v in base.items() if k != "workspace"} | {"pose": {"y": 0.0, "z": 0.3, "phi_deg": 0.0}}
    with pytest.raises(CaseError, match=r"outputs\.netcdf: the base case is one pose"):
        parse_design(design(base=pose, outputs={"netcdf": True}, regular_workspace=False), None)


@pytest.mark.slow
def test_the_cli_writes_both_files_of_a_saltelli_study_with_a_result_constraint(tmp_path):
    """End to end (``python -m compare design.yaml --out``, a local cluster of one worker): 16
    Saltelli designs, a mass cap, outputs asked for -- the Parquet file holds every design of the
    CSV journal, the NetCDF file the best design's 7 x 3 map, the JSON summary the Sobol' block."""
    import subprocess

    import pandas as pd

    from conftest import ROOT
    from test_design_sobol import saltelli_study

    data = saltelli_study(4) | {"constraints": ["moving_mass_kg <= 90"], "outputs": {"parquet": True, "netcdf": True}}
    path = tmp_path / "salt.yaml"
    path.write_text(json.dumps(data))
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "compare", str(path), "--out", str(out), "--workers", "1", "--quiet"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    frame = pd.read_parquet(out / "salt.parquet")
    journal = pd.read_csv(out / "salt_designs.csv")
    assert frame["design"].tolist() == sorted(journal["design"]) == list(range(16))
    assert (frame["moving_mass_kg"] > 90).sum() == (~frame["meets_constraints"]).sum() > 0
    with xr.open_dataset(out / "salt_best.nc") as ds:
        assert ds.sizes == {"y": 7, "z": 3}
    summary = json.loads((out / "salt.json").read_text())
    assert summary["sobol"]["values"]["moving_mass_kg"]["E"] == {"S1": 0.0, "ST": 0.0}
