"""``--out DIR``: the report files, the VTK files and the PNG of a case, each written atomically."""
from __future__ import annotations

from pathlib import Path

from fem.files import atomic_path
from fem.vtk import write_pvd

from compare.studies import report as reports
from compare.outputs.jsonout import dumps
from compare.outputs.frame_vtk import frame_vtk
from compare.outputs.vtk_fields import case_fields, pose_key, unit_load_text, units, wrench_fields


def write_outputs(out_dir: str | Path, result, report: dict, scale: float | None = None) -> list[Path]:
    """Write ``<stem>.txt/.json/.csv/.md``, ``<stem>.vtu`` (deformed under the wrench),
    ``<stem>.pvd`` with ``<stem>_unit_*.vtu`` (the unit load cases, the columns of C: fy, fz, mx
    for a planar machine, fx .. mz for a spatial one, as their own series) and ``<stem>.png``
    (the deformed machine; in 3D for a spatial one); returns the paths."""
    from compare.models.machine import machine_of

    out = Path(out_dir)
    stem = result.case.path.stem if result.case.path else "case"
    written = []
    texts = {
        ".txt": reports.render_text(report),
        ".json": dumps(report),
        ".csv": reports.render_csv(report),
        ".md": reports.render_markdown(report),
    }
    for suffix, text in texts.items():
        with atomic_path(out / f"{stem}{suffix}") as tmp:
            tmp.write_text(text, encoding="utf-8")
        written.append(out / f"{stem}{suffix}")
    n_dof = machine_of(result.case).n_dof  # 2 for a point platform: (y, z), no unit moment; 6 in space
    written += write_load_cases(out, stem, result.case, result.fem.solutions[0], n_dof)
    png, _ = _machine_figure(n_dof)(out / f"{stem}.png", result, scale)
    written.append(png)
    return written


def _machine_figure(n_dof: int):
    """The figure of the deformed machine: in the plane, or in 3D for a spatial machine."""
    if n_dof == 6:
        from compare.outputs.spatial_figure import plot_spatial_machine

        return plot_spatial_machine
    from compare.outputs.machine_figure import plot_machine

    return plot_machine


def write_load_cases(out: Path, stem: str, case, solution, n_dof: int, full_pose=None) -> list[Path]:
    """``<stem>.vtu`` (the wrench), one ``<stem>_<unit case>.vtu`` per unit wrench and the
    ``<stem>.pvd`` that plays them (time k: unit case k), through the frame's writer.
    ``full_pose``: the pose's ``n_dof`` coordinates where the case sets fewer (a machine of
    lower mobility), else the case's pose."""
    vtk = frame_vtk(n_dof)
    pose = {pose_key(n_dof): [float(v) for v in (case.pose if full_pose is None else full_pose)][:n_dof]}
    written = [vtk.write_vtu(out / f"{stem}.vtu", solution, case=vtk.wrench, field_data=wrench_fields(case, pose))]
    steps = []
    for k, name in enumerate(vtk.unit_cases):
        file = vtk.write_vtu(out / f"{stem}_{name}.vtu", solution, case=k, field_data=case_fields(case, {
            "load_case": unit_load_text(name), "units": units(n_dof).replace(" m,", " m per N (or per N m),", 1),
            **pose}))
        steps.append((k, file.name))
        written.append(file)
    words = ", ".join("unit " + unit_load_text(name).split()[2] for name in vtk.unit_cases)
    note = f"time = {', '.join(str(k) for k in range(n_dof))}: {words} at P (FieldData load_case)"
    written.append(write_pvd(out / f"{stem}.pvd", steps, note=note))
    return written


def write_series(out_dir: Path, stem: str, solutions, labels: list[int], case=None, parameter=None,
                 parameter_label: str = "point", poses=None) -> list[Path]:
    """One .vtu per FE pose (the wrench load case) in ``<stem>_series/`` and the ``<stem>.pvd``
    that plays them, its time the path parameter (``parameter[label]``, else the point index);
    each file's field data names the point, its pose, the wrench and the units.  ``solutions``
    is an iterable of :class:`fem.Solution` or, for a spatial machine, of
    :class:`fem.space.solution.SpaceSolution` (consumed one by one; the case's machine picks the
    writer).  ``poses``: each point's full pose (n, n_dof) where the case sets fewer coordinates
    (a machine of lower mobility), else the case's.  The folder is filled under a temporary name
    and renamed when complete."""
    import shutil
    import tempfile

    from compare.models.machine import machine_of

    n_dof = machine_of(case).n_dof if case is not None else 3
    vtk = frame_vtk(n_dof)
    out_dir.mkdir(parents=True, exist_ok=True)
    final = out_dir / f"{stem}_series"
    tmp = Path(tempfile.mkdtemp(prefix=f".{stem}_series.", dir=out_dir))
    try:
        steps = []
        for solution, label in zip(solutions, labels):
            name = f"{stem}_{label:05d}.vtu"
            time = float(parameter[label]) if parameter is not None else float(label)
            fields = {"point_index": int(label), parameter_label: time}
            if case is not None:
                pose = [float(v) for v in (case.study.poses if poses is None else poses)[label][:n_dof]]
                fields = wrench_fields(case, {**fields, pose_key(n_dof): pose})
            vtk.write_vtu(tmp / name, solution, case=vtk.wrench, field_data=fields)
            steps.append((time, f"{final.name}/{name}"))
        if final.exists():
            shutil.rmtree(final)
        tmp.rename(final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    keys = "pose_x_y_z_rx_ry_rz" if n_dof == 6 else "pose_y_z_phi or pose_y_z"
    note = f"time = {parameter_label} of each point (FieldData point_index, {keys})"
    return [final, write_pvd(out_dir / f"{stem}.pvd", steps, note=note)]


def _write_text(path: Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path


def write_study_outputs(out_dir: str | Path, sweep, summary: dict, scale: float | None = None,
                        plot_format: str = "png") -> list[Path]:
    """Files of a trajectory or workspace study (docs/reading-results.md)."""
    import numpy as np

    from compare.studies import trajectory
    from compare.studies import workspace
    from compare.studies.dynamics import with_mode_columns
    from compare.studies.loaded_maps import with_loaded_columns

    out = Path(out_dir)
    case = sweep.case
    stem = case.path.stem if case.path else "study"
    module = trajectory if case.study.kind == "trajectory" else workspace
    written = [
        _write_text(out / f"{stem}.json", dumps(summary)),
        _write_text(out / f"{stem}.txt", module.render_text(summary)),
        _write_text(out / f"{stem}_points.csv", with_loaded_columns(with_mode_columns(module.points_csv(sweep),
                                                                                     summary.get("modes")),
                                                                   summary.get("loaded"))),
    ]
    if case.study.kind == "trajectory":
        path, _ = trajectory.plot_path(out / f"{stem}_path.{plot_format}", sweep, scale or case.study.magnification,
                                       plot_format)
        written.append(path)
        written.append(trajectory.plot_deflections(out / f"{stem}_deflections.{plot_format}", sweep, plot_format))
        if sweep.fem is not None:
            from compare.models.machine import machine_of
            from compare.outputs.progress import Progress

            # the batched path keeps numbers only: rebuild each pose's model for its VTK file,
            # one at a time, trusting the batch's verdict on each pose (decided once, in the sweep)
            with Progress(int(sweep.valid.sum()), "VTK series") as bar:
                def solutions():
                    for solution in machine_of(case).iter_solutions(sweep.analytic.config, check=False):
                        bar.advance()
                        yield solution
                written += write_series(out, stem, solutions(), [int(i) for i in np.flatnonzero(sweep.valid)], case,
                                        case.study.parameter, case.study.parameter_label)
    else:
        written.append(workspace.plot_maps(out / f"{stem}_maps.{plot_format}", sweep, plot_format))
        if case.spatial and tuple(case.study.grid_names) == ("x", "y", "z"):  # a 3D grid: its fields for ParaView
            from compare.studies.spatial_workspace import write_grid_vti

            written.append(write_grid_vti(out / f"{stem}_grid.vti", sweep))
    if summary.get("modes") and sweep.valid.any():
        from compare.studies.dynamics import figure_modes
        from compare.outputs.figures import save

        written.append(save(figure_modes(sweep, summary["modes"]), out / f"{stem}_modes.{plot_format}", plot_format))
    if sweep.valid.any():  # the stiffness indices: their figure and their VTK points (a spatial
        # machine's by compare.studies.spatial_indices_figures: never the planar figure of a 6 x 6 C)
        from compare.studies.indices_figures import plot_indices, write_indices_vtu

        written.append(plot_indices(out / f"{stem}_indices.{plot_format}", sweep, summary, plot_format))
        written.append(write_indices_vtu(out / f"{stem}_indices.vtu", sweep, case_fields(case)))
    return written


def _stem(case, default: str) -> str:
    return case.path.stem if case.path else default


def write_assumption_outputs(out_dir: str | Path, case, report: dict, plot_format: str = "png") -> list[Path]:
    """``<stem>.json/.txt/.csv`` and the tornado chart ``<stem>_tornado.<fmt>``."""
    from compare.studies import assumptions

    out, stem = Path(out_dir), _stem(case, "assumptions")
    written = [
        _write_text(out / f"{stem}.json", dumps(report)),
        _write_text(out / f"{stem}.txt", assumptions.render_text(report)),
        _write_text(out / f"{stem}.csv", assumptions.render_csv(report)),
        assumptions.plot_tornado(out / f"{stem}_tornado.{plot_format}", report, plot_format),
    ]
    if case.study.kind == "pose":  # the detailed machine itself, for ParaView
        from compare.models.machine import machine_of

        machine = machine_of(case)
        config = machine.analyze(case.study.poses).config
        solution = machine.fem_single(config, detail=case.detail, check=True).solutions[0]
        vtk = frame_vtk(machine.n_dof)
        written.append(vtk.write_vtu(out / f"{stem}_detailed.vtu", solution, case=vtk.wrench,
                                     field_data=wrench_fields(case, {"model": case.detail.describe()})))
    return written


def write_convergence_outputs(out_dir: str | Path, case, study: dict, plot_format: str = "png") -> list[Path]:
    """``<stem>_convergence.json/.txt/.csv`` and the log-log plot ``<stem>_convergence.<fmt>``."""
    from compare.studies import convergence

    out, stem = Path(out_dir), _stem(case, "case") + "_convergence"
    return [
        _write_text(out / f"{stem}.json", dumps(study)),
        _write_text(out / f"{stem}.txt", convergence.render_text(study)),
        _write_text(out / f"{stem}.csv", convergence.render_csv(study)),
        convergence.plot_convergence(out / f"{stem}.{plot_format}", study, plot_format),
    ]
