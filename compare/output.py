"""``--out DIR``: the report files, the VTK files and the PNG of a case, each written atomically."""
from __future__ import annotations

from pathlib import Path

from fem.files import atomic_path
from fem.vtk import write_pvd, write_vtu

from . import report as reports
from .jsonout import dumps
from .robot_model import LOAD_CASES


def write_outputs(out_dir: str | Path, result, report: dict, scale: float | None = None) -> list[Path]:
    """Write ``<stem>.txt/.json/.csv/.md``, ``<stem>.vtu`` (deformed under the wrench),
    ``<stem>.pvd`` (all four load cases) and ``<stem>.png``; returns the paths."""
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
    solution = result.fem.solutions[0]
    written.append(write_vtu(out / f"{stem}.vtu", solution, case=LOAD_CASES.index("wrench")))
    steps = []
    for k, name in enumerate(LOAD_CASES):
        file = write_vtu(out / f"{stem}_{name}.vtu", solution, case=k)
        steps.append((k, file.name))
        written.append(file)
    written.append(write_pvd(out / f"{stem}.pvd", steps))
    from .plots import plot_machine

    png, _ = plot_machine(out / f"{stem}.png", result, scale)
    written.append(png)
    return written


def write_series(out_dir: Path, stem: str, solutions, labels: list[int]) -> list[Path]:
    """One .vtu per FE pose (the wrench load case) in ``<stem>_series/`` and the ``<stem>.pvd``
    that plays them; ``solutions`` is an iterable of :class:`fem.Solution` (consumed one by
    one).  The folder is filled under a temporary name and renamed when complete."""
    import shutil
    import tempfile

    out_dir.mkdir(parents=True, exist_ok=True)
    final = out_dir / f"{stem}_series"
    tmp = Path(tempfile.mkdtemp(prefix=f".{stem}_series.", dir=out_dir))
    try:
        steps = []
        for solution, label in zip(solutions, labels):
            name = f"{stem}_{label:05d}.vtu"
            write_vtu(tmp / name, solution, case=LOAD_CASES.index("wrench"))
            steps.append((label, f"{final.name}/{name}"))
        if final.exists():
            shutil.rmtree(final)
        tmp.rename(final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return [final, write_pvd(out_dir / f"{stem}.pvd", steps)]


def _write_text(path: Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path


def write_study_outputs(out_dir: str | Path, sweep, summary: dict, scale: float | None = None,
                        plot_format: str = "png") -> list[Path]:
    """Files of a trajectory or workspace study (README "Trajectories and workspace maps")."""
    import numpy as np

    from . import trajectory, workspace

    out = Path(out_dir)
    case = sweep.case
    stem = case.path.stem if case.path else "study"
    module = trajectory if case.study.kind == "trajectory" else workspace
    written = [
        _write_text(out / f"{stem}.json", dumps(summary)),
        _write_text(out / f"{stem}.txt", module.render_text(summary)),
        _write_text(out / f"{stem}_points.csv", module.points_csv(sweep)),
    ]
    if case.study.kind == "trajectory":
        path, _ = trajectory.plot_path(out / f"{stem}_path.{plot_format}", sweep, scale or case.study.magnification,
                                       plot_format)
        written.append(path)
        written.append(trajectory.plot_deflections(out / f"{stem}_deflections.{plot_format}", sweep, plot_format))
        if sweep.fem is not None:
            from .progress import Progress
            from .robot_model import iter_fem_solutions

            # the batched path keeps numbers only: rebuild each pose's model for its VTK file,
            # one at a time, trusting the batch's verdict on each pose (decided once, in the sweep)
            with Progress(int(sweep.valid.sum()), "VTK series") as bar:
                def solutions():
                    for _, solution in iter_fem_solutions(case.params, sweep.analytic.config, case.wrench,
                                                          case.fem, check=False):
                        bar.advance()
                        yield solution
                written += write_series(out, stem, solutions(), [int(i) for i in np.flatnonzero(sweep.valid)])
    else:
        written.append(workspace.plot_maps(out / f"{stem}_maps.{plot_format}", sweep, plot_format))
    return written


def _stem(case, default: str) -> str:
    return case.path.stem if case.path else default


def write_assumption_outputs(out_dir: str | Path, case, report: dict, plot_format: str = "png") -> list[Path]:
    """``<stem>.json/.txt/.csv`` and the tornado chart ``<stem>_tornado.<fmt>``."""
    from . import assumptions

    out, stem = Path(out_dir), _stem(case, "assumptions")
    written = [
        _write_text(out / f"{stem}.json", dumps(report)),
        _write_text(out / f"{stem}.txt", assumptions.render_text(report)),
        _write_text(out / f"{stem}.csv", assumptions.render_csv(report)),
        assumptions.plot_tornado(out / f"{stem}_tornado.{plot_format}", report, plot_format),
    ]
    if case.study.kind == "pose":  # the detailed machine itself, for ParaView
        from analytic.kinematics import inverse_kinematics

        from .robot_model import analyze_fem

        config = inverse_kinematics(case.params, case.study.poses, case.branch)
        solution = analyze_fem(case.params, config, case.wrench, case.fem, detail=case.detail).solutions[0]
        written.append(write_vtu(out / f"{stem}_detailed.vtu", solution, case=LOAD_CASES.index("wrench")))
    return written


def write_convergence_outputs(out_dir: str | Path, case, study: dict, plot_format: str = "png") -> list[Path]:
    """``<stem>_convergence.json/.txt/.csv`` and the log-log plot ``<stem>_convergence.<fmt>``."""
    from . import convergence

    out, stem = Path(out_dir), _stem(case, "case") + "_convergence"
    return [
        _write_text(out / f"{stem}.json", dumps(study)),
        _write_text(out / f"{stem}.txt", convergence.render_text(study)),
        _write_text(out / f"{stem}.csv", convergence.render_csv(study)),
        convergence.plot_convergence(out / f"{stem}.{plot_format}", study, plot_format),
    ]
