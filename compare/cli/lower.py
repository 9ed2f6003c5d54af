"""The command line's jobs for a spatial machine of lower mobility (3-PRS, Delta, Tricept): its
pose report (:mod:`compare.studies.lower_report`) and its trajectories and maps
(:mod:`compare.studies.lower_sweep`) -- each a :class:`~compare.cli.console.Job`: the text in
``--format``, the ``--out`` files, the FE - analytic difference ``--check`` judges."""
from __future__ import annotations

from pathlib import Path

from compare.casefiles.case import Case
from compare.casefiles.errors import CaseError
from compare.cli.console import Job, _render

NOT_YET = "not run for a machine of lower mobility (3-PRS, Delta, Tricept) yet"


def _refuse_flags(args, flags) -> None:
    for flag in flags:
        if getattr(args, flag, None):
            raise CaseError(f"--{flag}: {NOT_YET}")


def write_texts(folder, stem: str, texts: dict[str, str]) -> list[Path]:
    """``<stem><suffix>`` for each suffix and text, atomically; returns the paths."""
    from fem.files import atomic_path

    written = []
    for suffix, body in texts.items():
        with atomic_path(Path(folder) / f"{stem}{suffix}") as tmp:
            tmp.write_text(body, encoding="utf-8")
        written.append(Path(folder) / f"{stem}{suffix}")
    return written


def lower_pose_job(args, case: Case) -> Job:
    """The pose report; ``--out``: its four files, the FE frame's VTK files (the wrench and the
    six unit wrenches) and the figure of the deformed frame."""
    from compare.outputs.jsonout import dumps
    from compare.studies import lower_dynamics as dynamics
    from compare.studies import lower_report as reports

    if args.modes:
        dynamics.require_masses(case)
    if args.loaded:
        from compare.studies.lower_loaded import check_loaded

        check_loaded(case)
    result = reports.run_lower(case, views=bool(args.out))
    report = reports.build_lower_report(result)
    if args.modes:
        report["modes"] = dynamics.pose_modes(result, args.modes)
    if args.loaded:  # the stiffness under the case's wrench (compare.studies.lower_loaded)
        from compare.studies.lower_loaded import pose_lower_loaded, with_loaded_text

        report["loaded"] = pose_lower_loaded(result)
        reports = with_loaded_text(reports)
    render_text, render_csv, render_markdown = dynamics.pose_renderers(reports)
    text = _render(args.format, report, render_text, lambda: render_csv(report), render_markdown)

    def write(folder):
        from compare.cli.writes import write_load_cases
        from compare.outputs.lower_figure import plot_lower_frame

        stem = case.path.stem if case.path else "case"
        written = write_texts(folder, stem, {".txt": render_text(report), ".json": dumps(report),
                                             ".csv": render_csv(report), ".md": render_markdown(report)})
        if args.modes:
            written += dynamics.write_pose_modes(folder, result, args.modes, stem)
        if result.fem is not None:
            frame, solution = result.fem.frames[0], result.fem.solutions[0]
            written += write_load_cases(Path(folder), stem, case, solution, 6, result.analytic.poses[0])
            written.append(plot_lower_frame(Path(folder) / f"{stem}.png", case, frame, solution,
                                            result.fem.displacement[0], args.scale)[0])
        return written

    worst = None if report["difference"] is None else report["difference"]["max_relative"]
    return Job(text, write, worst, reports.FE_MISSING)


def lower_study_job(args, case: Case) -> Job:
    """A trajectory or slice map; ``--out``: its summary, the per-point CSV and, for a map, its
    figure."""
    from compare.cli.lower_writes import write_lower_extras
    from compare.outputs.jsonout import dumps
    from compare.studies import lower_dynamics as dynamics
    from compare.studies import lower_sweep as sweeps

    if args.modes:
        dynamics.require_masses(case)
    if args.loaded:
        from compare.studies.lower_loaded import check_loaded

        check_loaded(case)
    if args.out and case.study.kind == "trajectory":
        case.limits.refuse("vtk_frames", len(case.study.poses), "the VTK series --out writes (one frame per point)",
                           "trajectory")
    sweep = sweeps.run_lower_sweep(case)
    s = sweeps.summary(sweep)
    if args.modes:
        from compare.outputs.progress import Progress

        with Progress(int(sweep.valid.sum()), "FE modes", enabled=False if args.quiet else None) as bar:
            s["modes"] = dynamics.sweep_lowest(sweep, bar.advance)
    if args.loaded and sweep.valid.any():  # the stiffness under the case's wrench, per point
        from compare.studies.lower_loaded_maps import study_lower_loaded, with_loaded_outputs

        s["loaded"], loaded = study_lower_loaded(sweep, progress=False if args.quiet else None)
        sweeps = with_loaded_outputs(sweeps, sweep, s["loaded"], loaded, args)
    render_text, render_csv, render_markdown = dynamics.sweep_renderers(sweeps, sweep)
    text = _render(args.format, s, render_text, lambda: render_csv(s), render_markdown)

    def write(folder):
        stem = case.path.stem if case.path else "case"
        written = write_texts(folder, stem, {".txt": render_text(s), ".json": dumps(s),
                                             ".csv": render_csv(s), ".md": render_markdown(s)})
        if case.study.kind == "workspace":
            written.append(sweeps.plot_map(Path(folder) / f"{stem}_map.{args.plot_format}", sweep, args.plot_format))
        written += write_lower_extras(Path(folder), stem, sweep, s, args.plot_format)
        if s.get("modes") and sweep.valid.any():
            from compare.outputs.figures import save
            from compare.studies.dynamics import figure_modes

            written.append(save(figure_modes(sweep, s["modes"]), Path(folder) / f"{stem}_modes.{args.plot_format}",
                                args.plot_format))
        if "loaded" in s:  # --loaded: the figure at 1, 2, 5, 10 times the wrench
            written += sweeps.loaded_figures(folder)
        return written

    why = sweeps.FE_MISSING if sweep.fem is None and sweep.analytic is not None else \
        "no valid point to compare FE and analytic on (every point is out of reach or singular)"
    return Job(text, write, s.get("max_difference", {}).get("relative"), why)


def lower_convergence_job(args, case: Case) -> Job:
    """``--convergence``: the FE deflection and C against elements per member, the analytic model
    the reference (:mod:`compare.studies.lower_convergence`); ``--out``: its four files and figure."""
    from compare.outputs.jsonout import dumps
    from compare.studies import lower_convergence as study_of
    from compare.studies.convergence import plot_convergence

    study = study_of.run_lower_convergence(case)
    text = _render(args.format, study, study_of.render_text, lambda: study_of.render_csv(study),
                   study_of.render_markdown)

    def write(folder):
        stem = (case.path.stem if case.path else "case") + "_convergence"
        written = write_texts(folder, stem, {".json": dumps(study), ".txt": study_of.render_text(study),
                                             ".csv": study_of.render_csv(study), ".md": study_of.render_markdown(study)})
        return written + [plot_convergence(Path(folder) / f"{stem}.{args.plot_format}", study, args.plot_format)]

    return Job(text, write, study["worst_error"])
