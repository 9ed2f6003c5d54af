"""``python -m compare design.yaml``: a design study from the command line.

The results file grows in the output folder (``--out``, default ``<case>_design`` here) as designs
finish; the summary, its figures and the best design's maps are written at the end as one set
(compare.outputs.outdir).  Ctrl-C keeps the finished rows; the same command continues the study.
"""
from __future__ import annotations

from pathlib import Path

from compare.casefiles.errors import CaseError, ClusterError


class StudyInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM during a study, with what it kept."""


def run_design(args, path: Path, doc, limits) -> int:
    from compare.outputs import interrupts
    from compare.casefiles.case import located
    from compare.cli.console import BROKEN_PIPE, Job, Stdout, _check, _render, say
    from compare.outputs.outdir import OutputSet
    from compare.studies.design import summary as summaries
    from compare.studies.design.spec import parse_design
    from compare.studies.design.study import run_study

    for flag, given in (("--bar-model", args.bar_model), ("--modes", args.modes), ("--convergence", args.convergence),
                        ("--scale", args.scale)):
        if given:
            raise CaseError(f"{flag}: does not apply to a design study (it applies to one case; the base case can be "
                            "run on its own)")
    if args.loaded:
        raise CaseError("--loaded: does not apply to a design study (analysis: {loaded: true} in the base case gives "
                        "each design the column buckling_factor_min_analytic)")
    if args.workers is not None:
        from compare.studies.design.execute import check_workers

        check_workers(args.workers)
    study = located(path, doc, lambda: parse_design(doc.data, path, limits))
    stem = path.stem
    out = Path(args.out) if args.out else Path(f"{stem}_design")
    if out.exists() and not out.is_dir():
        raise CaseError(f"--out {out}: exists and is not a folder")
    if not args.quiet:
        say(f"design study: {len(study.ids)} designs ({study.sampled} sampled by {study.method}) x "
            f"{_poses(study)} poses; results in {out / (stem + '_designs.csv')}")
    try:
        result = run_study(study, out, stem, scheduler=args.scheduler, workers=args.workers,
                           progress=not args.quiet)
    except KeyboardInterrupt:
        _report_interrupt(out, stem, len(study.ids))
        return 128 + interrupts.first_signal()
    except ClusterError as exc:
        results = out / f"{stem}_designs.csv"
        kept = _kept(results)
        raise ClusterError(f"{exc}; stopped: {kept} of {len(study.ids)} designs are kept in {results}, run the "
                           "same command again to continue" if kept else f"{exc}; nothing was written") from None
    summary = summaries.summarize(result)
    text = _render(args.format, summary, summaries.render_text, lambda: summaries.render_csv(result),
                   summaries.render_markdown)
    stdout = Stdout()
    stdout.write(text)
    interrupts.outputs["folder"] = str(out)
    from compare.studies.design.datafiles import plan

    data_files, notes = plan(study.outputs, study.base_kind, stem)
    with OutputSet(out, inputs=[path, *( [study.base_path] if study.base_path else [])]) as staged:
        write_outputs(staged.folder, result, summary, stem, args.plot_format, data_files)
    interrupts.outputs["committed"] = staged.committed
    if not args.quiet:
        say(f"wrote {len(staged.committed)} files to {out}: " + ", ".join(p.name for p in staged.committed) +
            f" (and the results, {stem}_designs.csv)")
    for note in notes:
        say(note)
    if stdout.error:
        say(f"error: cannot write the report to standard output: {stdout.error}")
        return 2
    gap = (summary.get("fem_vs_analytic") or {}).get("max")
    code = _check(args, Job(text, None, gap, "no design has both models at a valid pose"))
    return BROKEN_PIPE if code == 0 and stdout.broken else code


def _poses(study) -> str:
    from compare.studies.design.evaluate import Evaluator

    try:
        return str(len(Evaluator.of(study).case(study.values[0]).study.poses))
    except CaseError:
        return "?"


def _report_interrupt(out: Path, stem: str, total: int) -> None:
    from compare.outputs import interrupts
    from compare.cli.console import say

    name = "SIGTERM" if interrupts.first_signal() == 15 else "Ctrl-C"
    results = out / f"{stem}_designs.csv"
    kept = _kept(results)
    say(f"interrupted ({name}): {kept} of {total} designs are kept in {results}; run the same command again to "
        "continue" if kept else f"interrupted ({name}): no design was finished; nothing was written")


def _kept(results: Path) -> int:
    """The rows in a results file (its lines less the header; 0 where there is none)."""
    try:
        return max(sum(1 for _ in results.open("rb")) - 1, 0) if results.exists() else 0
    except OSError:
        return 0


def write_outputs(folder: Path, result, summary: dict, stem: str, plot_format: str = "png",
                  data_files: tuple = ()) -> list[Path]:
    """The summary (JSON, text, Markdown), the Pareto and scatter figures, and the best design's
    workspace (or trajectory) outputs in ``<stem>_best/`` (the first objective's best design);
    ``data_files`` ("parquet", "netcdf"): the rows as ``<stem>.parquet`` and the best design's
    maps as ``<stem>_best.nc`` (compare.studies.design.datafiles)."""
    from compare.outputs.figures import save
    from compare.outputs.jsonout import dumps
    from compare.cli.writes import _write_text, write_study_outputs
    from compare.studies.design import summary as summaries
    from compare.studies.design.plots import figure_pareto, figure_scatter

    folder = Path(folder)
    written = [_write_text(folder / f"{stem}.json", dumps(summary)),
               _write_text(folder / f"{stem}.txt", summaries.render_text(summary)),
               _write_text(folder / f"{stem}.md", summaries.render_markdown(summary))]
    if summary.get("pareto") and summary["pareto"]["front"]:
        written.append(save(figure_pareto(result, summary), folder / f"{stem}_pareto.{plot_format}", plot_format))
    written.append(save(figure_scatter(result, summary), folder / f"{stem}_scatter.{plot_format}", plot_format))
    if "parquet" in data_files:
        from compare.studies.design.parquet import write_parquet

        written.append(write_parquet(folder / f"{stem}.parquet", result, summary))
    first = next(iter(summary["best"].values()), None)
    if first is not None:
        import dataclasses

        from compare.studies.sweep import run_sweep
        from compare.studies.workspace import summary as workspace_summary
        from compare.studies.trajectory import summary as trajectory_summary
        from compare.studies.design.evaluate import Evaluator

        study = result.study
        values = [first["parameters"][n] for n in study.names]
        case = Evaluator.of(study).case(values)
        case = dataclasses.replace(case, name=f"{case.name} -- best design {first['design']} of {study.name}",
                                   path=folder / f"{stem}_best" / f"{stem}_best.yaml")
        if study.lower is not None:  # a 3-PRS, Delta, Tricept: its own sweep and files
            from compare.studies.design.lower_outputs import write_best

            return written + write_best(folder, stem, case, study.models, data_files, plot_format)
        sweep = run_sweep(case, with_fem="fem" in study.models, progress=False)
        best = folder / f"{stem}_best"
        best.mkdir()
        module_summary = trajectory_summary if case.study.kind == "trajectory" else workspace_summary
        if case.study.kind != "pose":
            write_study_outputs(best, sweep, module_summary(sweep), None, plot_format)
            if "netcdf" in data_files and sweep.valid.any():
                from compare.studies.design.netcdf import write_netcdf

                written.append(write_netcdf(folder / f"{stem}_best.nc", sweep, case.name))
        written.append(best)
    return written
