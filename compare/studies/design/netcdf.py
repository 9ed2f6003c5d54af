"""The maps of a study's best design as an :class:`xarray.Dataset`, written as NetCDF: one
variable per quantity and model (``k_trans_min_fem``, ``dz_analytic``, ...), each with its
``units``, over the workspace grid's axes as coordinates (``y``, ``z`` in m; a spatial
machine's ``x``, ``rz``, ... in m and rad) -- or, along a trajectory, over its points.

In a notebook: ``ds = xarray.open_dataset(path)``, then ``ds.k_trans_min_fem.sel(z=0.3,
method="nearest")`` or ``ds.k_trans_min_fem.plot()``.  A pose that is not valid (out of reach,
singular, a failed FE model) is NaN in every quantity and 0 in ``valid``.  The file is NetCDF3
(64-bit offsets), written with scipy's engine: no HDF5 library needed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, ROTATIONS


def _pose_unit(name: str) -> str:
    return "rad" if name in ("phi", "rx", "ry", "rz") else "m"


def maps_dataset(sweep, title: str = ""):
    """The Dataset of a workspace or trajectory ``sweep`` (compare.studies.sweep.SweepResult)."""
    import xarray as xr

    from compare.models.machine import machine_of
    from compare.studies import indices as stiffness_indices
    from compare.studies.difference import study_differences

    case, study = sweep.case, sweep.case.study
    n_dof = machine_of(case).n_dof
    pose_names = POSE_NAMES[n_dof]
    poses = np.asarray(sweep.poses, dtype=float)
    coords: dict = {}
    if study.kind == "workspace":
        dims = tuple(study.grid_names)
        shape = tuple(len(axis) for axis in study.grid)
        for name, axis in zip(dims, study.grid):
            coords[name] = (name, np.asarray(axis, dtype=float), {"units": _pose_unit(name)})
        for k, name in enumerate(pose_names):  # the pose coordinates the grid holds fixed (phi of a planar map)
            if name not in dims and np.ptp(poses[:, k]) == 0:
                coords[name] = ((), float(poses[0, k]), {"units": _pose_unit(name)})
    else:
        dims, shape = ("point",), (len(poses),)
        coords["point"] = ("point", np.arange(len(poses), dtype=np.int32), {"units": "-"})
        coords["parameter"] = ("point", np.asarray(study.parameter, dtype=float), {"long_name": study.parameter_label})
        for k, name in enumerate(pose_names):
            coords[name] = ("point", poses[:, k], {"units": _pose_unit(name)})

    def var(values, units: str, long_name: str):
        return dims, np.asarray(values, dtype=float).reshape(shape), {"units": units, "long_name": long_name}

    data = {"valid": (dims, sweep.valid.astype(np.int8).reshape(shape),
                      {"units": "-", "long_name": "1: a valid pose (reachable, conditioned, FE solved)"}),
            "cond_A": var(sweep.condition, "-", "condition number of the Jacobian A (NaN: out of reach)")}
    analyses = {"analytic": sweep.analytic, **({"fem": sweep.fem} if sweep.fem is not None else {})}
    rotations = ROTATIONS[n_dof]
    for model, analysis in analyses.items():
        d = sweep.full(analysis.displacement)
        for k, name in enumerate(DEFLECTION_NAMES[n_dof]):
            data[f"{name}_{model}"] = var(d[:, k], "rad" if k in rotations else "m",
                                          f"deflection {name} of P under the case's wrench, {model} model")
    for model, values in stiffness_indices.sweep_local(sweep).items():
        for name, field in values.items():
            data[f"{name}_{model}"] = var(field, stiffness_indices.UNITS[name], f"{name}, {model} model")
    if sweep.fem is not None:
        rel = study_differences(sweep.analytic, sweep.fem, machine_of(case).length_scale)
        data["fem_vs_analytic"] = var(sweep.full(rel["worst"]), "-", "largest relative FE - analytic difference")
    attrs = {"title": title or case.name, "source": "pkm-stiffness (python -m compare)", "study": study.kind,
             "wrench": " ".join(f"{v:.6g}" for v in np.asarray(case.wrench, dtype=float)),
             "wrench_units": "N and N m, in ground axes"}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def write_netcdf(path: Path, sweep, title: str = "") -> Path:
    """Write :func:`maps_dataset` to ``path`` (NetCDF3 through scipy) and return it."""
    maps_dataset(sweep, title).to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
    return Path(path)
