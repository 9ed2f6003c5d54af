"""The best design's files of a study over a machine of lower mobility (3-PRS, Delta, Tricept):
its map or trajectory as ``python -m compare`` writes it for the machine
(:mod:`compare.studies.lower_sweep`: summary, per-point CSV, the map's figure) in
``<stem>_best/``, and its maps as an :class:`xarray.Dataset` in ``<stem>_best.nc``: over the
grid's two axes (a slice map, m and rad) or a trajectory's points, one variable per quantity
and model -- the deflection (dx .. rz) under the case's wrench, every index of
:mod:`compare.studies.design.lower`, the dependent coordinates the legs set, ``valid`` and
``fem_vs_analytic`` -- NaN where a pose is not valid (the variables of
:mod:`compare.studies.design.netcdf`, with no ``cond_A``: these machines' verdicts are their
own, reach, serial, constraint and parallel singularities)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES


def _unit(name: str) -> str:
    return "rad" if name in ("rx", "ry", "rz") else "m"


def lower_dataset(sweep, title: str = ""):
    """The Dataset of a lower ``sweep`` (compare.studies.lower_sweep.LowerSweep) with a valid pose."""
    import xarray as xr

    from compare.studies.design.lower import UNITS as LOWER_UNITS
    from compare.studies.design.lower import sweep_local
    from compare.studies.indices import UNITS as INDEX_UNITS
    from compare.studies.lower_sweep import differences

    from compare.models.machine import machine_of

    case, study = sweep.case, sweep.case.study
    poses, valid = np.asarray(sweep.poses, dtype=float), sweep.valid
    machine = machine_of(case)
    names = machine.pose_names
    coords: dict = {}
    if study.kind == "workspace":
        dims, shape = tuple(study.grid_names), tuple(len(axis) for axis in study.grid)
        for name, axis in zip(dims, study.grid):
            coords[name] = (name, np.asarray(axis, dtype=float), {"units": _unit(name)})
        for k, name in enumerate(names):  # the coordinate the slice holds fixed
            if name not in dims:
                coords[name] = ((), float(poses[0, k]), {"units": _unit(name)})
    else:
        dims, shape = ("point",), (len(poses),)
        coords["point"] = ("point", np.arange(len(poses), dtype=np.int32), {"units": "-"})
        coords["parameter"] = ("point", np.asarray(study.parameter, dtype=float), {"long_name": study.parameter_label})
        for k, name in enumerate(names):
            coords[name] = ("point", poses[:, k], {"units": _unit(name)})

    def var(values, units: str, long_name: str):
        full = np.full((len(poses),) + np.shape(values)[1:], np.nan)
        full[valid] = values
        return dims, full.reshape(shape), {"units": units, "long_name": long_name}

    data = {"valid": (dims, valid.astype(np.int8).reshape(shape),
                      {"units": "-", "long_name": "1: a valid pose (reachable, not singular)"})}
    for name in machine.dependent_names:
        data[name] = var(sweep.analytic.poses[:, POSE_NAMES[6].index(name)], _unit(name),
                         f"{name} of the platform, set by the legs")
    models = {"analytic": sweep.analytic, **({"fem": sweep.fem} if sweep.fem is not None else {})}
    for model, analysis in models.items():
        for k, name in enumerate(DEFLECTION_NAMES[6]):
            data[f"{name}_{model}"] = var(analysis.displacement[:, k], "rad" if k >= 3 else "m",
                                          f"deflection {name} of P under the case's wrench, {model} model")
    units = {**INDEX_UNITS, **LOWER_UNITS}
    for model, values in sweep_local(sweep).items():
        for name, field in values.items():
            data[f"{name}_{model}"] = var(field, units[name], f"{name}, {model} model")
    diff = differences(sweep)
    if diff is not None:
        data["fem_vs_analytic"] = var(diff["worst"], "-", "largest relative FE - analytic difference")
    attrs = {"title": title or case.name, "source": "pkm-stiffness (python -m compare)", "study": study.kind,
             "machine": machine.description()["kind"],
             "wrench": " ".join(f"{v:.6g}" for v in np.asarray(case.wrench, dtype=float)),
             "wrench_units": "N and N m, in ground axes"}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def write_best(folder: Path, stem: str, case, models, data_files, plot_format: str = "png") -> list[Path]:
    """The best design's files (module docstring) under ``folder``; ``case`` the design's case
    (its path inside ``<stem>_best/``), ``models`` the study's, ``data_files`` the data files
    to write ("netcdf")."""
    from fem.files import atomic_path
    from compare.outputs.jsonout import dumps
    from compare.studies import lower_sweep as sweeps
    from compare.studies.design.lower import lower_sweep

    folder = Path(folder)
    best = folder / f"{stem}_best"
    best.mkdir()
    written: list[Path] = []
    if case.study.kind == "pose":
        return [best]
    sweep = lower_sweep(case, "fem" in models)
    s = sweeps.summary(sweep)
    name = case.path.stem if case.path else "study"
    for suffix, text in {".txt": sweeps.render_text(s), ".json": dumps(s), ".csv": sweeps.points_csv(sweep),
                         ".md": sweeps.render_markdown(s)}.items():
        with atomic_path(best / f"{name}{suffix}") as tmp:
            tmp.write_text(text, encoding="utf-8")
    if case.study.kind == "workspace":
        sweeps.plot_map(best / f"{name}_map.{plot_format}", sweep, plot_format)
    if "netcdf" in data_files and sweep.valid.any():
        path = folder / f"{stem}_best.nc"
        lower_dataset(sweep, case.name).to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
        written.append(path)
    return written + [best]
