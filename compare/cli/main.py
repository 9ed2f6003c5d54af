"""The command line of ``python -m compare`` (entry point: :func:`compare.__main__.main`).

What it guarantees: bad input is one line on stderr and exit code 2 (no traceback); standard
output closed by its reader (``| head -1``) ends quietly with 141; a failing standard output
(closed, ``/dev/full``) is one line and 2; the ``--out`` files are written whatever standard
output does, as one set or not at all (:mod:`compare.outputs.outdir`).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import warnings
from typing import Sequence

from compare.cli.console import BROKEN_PIPE, Job, Stdout, _check, _render, say  # noqa: F401 (BROKEN_PIPE, Stdout: the module's names)

FORMATS = ("text", "json", "csv", "markdown")
PLOT_FORMATS = ("png", "svg", "pdf")


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (usage only on --help), exit code 2."""

    def error(self, message: str):
        say(f"{self.prog}: error: {message} (python -m compare --help for the options)")
        raise SystemExit(2)


DESCRIPTION = """\
Run the finite-element and the analytic (Castigliano) stiffness models of a planar
parallel machine side by side and report their differences: the paper's 2PRR-PPR
(robot:) or any machine described leg by leg (machine:), at a pose, along a
trajectory or over a workspace map -- or run a design study (study: design) over
many such machines.
"""

EPILOG = """\
examples:
  python -m compare case1.yaml                  Example 1 (a bundled case), Table 3 style
  python -m compare cases/example2.yaml --out out/ --check 1e-9
                                                a trajectory, with its files, checked

exit codes:
  0  done                  1  --check failed (or nothing to compare)
  2  bad input: the case, a flag, an unreachable or singular pose, an FE model that is a
     mechanism or ill-conditioned, a failing stdout -- one line on stderr
  130, 143  stopped by Ctrl-C, SIGTERM      141  stdout closed by its reader (| head)
"""


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m compare",
        description=DESCRIPTION,
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("case", nargs="?", help="case file (YAML, SI units; see docs/case-files.md), or the name "
                        "of a bundled case (python -m compare --list)")
    parser.add_argument("--list", action="store_true", help="list the bundled cases with their names and exit")
    parser.add_argument("--format", choices=FORMATS, default="text", help="report format on stdout (default: %(default)s)")
    parser.add_argument("--out", metavar="DIR", help="also write to DIR the report files <case>.txt/.json/.csv/.md, "
                        "the VTK files for ParaView (<case>.vtu: the machine deformed under the wrench; <case>.pvd "
                        "with the unit load cases, the columns of C) and the figures (<case>.png, the study's "
                        "plots); one transaction: all of them or none (docs/cli.md)")
    parser.add_argument("--check", metavar="TOL", type=float,
                        help="exit 1 when FE and analytic differ by more than TOL (relative) in any of dy, dz, "
                        "dphi, the joint forces, C or K -- for your own CI")
    parser.add_argument("--scale", metavar="FACTOR", type=float,
                        help="magnification of the displacements in the plots (default: the case's "
                        "trajectory.magnification, else 10^k drawing the largest displacement at ~8 %% of the "
                        "drawing, one rule for every case; stated on the figure)")
    parser.add_argument("--plot-format", choices=PLOT_FORMATS, default="png",
                        help="format of the trajectory and workspace plots (default: %(default)s)")
    parser.add_argument("--bar-model", choices=("tapered", "mean"),
                        help="override the case's robot.bars.model (tapered: Eq. 15-17 as printed; mean: one "
                        "uniform bar of the mean area, as the paper's tables imply)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--modes", metavar="N", type=int, default=0,
                        help="also the N lowest natural frequencies of both models (the case needs a masses block; "
                        "along a trajectory or over a map: the lowest one per point), and their mode shapes as VTK "
                        "with --out")
    parser.add_argument("--loaded", action="store_true",
                        help="also the stiffness under the case's wrench (loaded mode: the legs' forces turning "
                        "with them; analytic and the FE's second-order tangent at P) beside the linear one, the "
                        "FE's second-order deflection, and a verdict where they differ by more than 1 %% (a pose "
                        "report, a trajectory or a map: per point, with the buckling margins, the count of points "
                        "that fail and, with --out, the figure at 1, 2, 5, 10 times the wrench; JSON key loaded; "
                        "as analysis: {loaded: true}; docs/loaded.md)")
    parser.add_argument("--convergence", action="store_true",
                        help="mesh convergence of the FE result (stepped and exact taper, paper-equivalent and "
                        "the case's detailed model) instead of the report (with --out: table and log-log plot); "
                        "not with --check or --modes")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a design study (study: design) on an existing Dask cluster, e.g. tcp://10.0.0.5:8786 "
                        "(default: DASK_SCHEDULER_ADDRESS if set, else a local cluster of this machine's cores)")
    parser.add_argument("--workers", metavar="N", type=int,
                        help="a design study's local cluster: N worker processes (default: the number of cores)")
    parser.add_argument("--limit", metavar="NAME=N", action="append", default=[],
                        help="raise (or lower) one of the work limits (docs/case-files.md, 'Limits'), e.g. --limit points=1e6; "
                        "repeatable")
    return parser


def _check_args(parser: argparse.ArgumentParser, args) -> None:
    if args.case is None and not args.list:
        parser.error("give a case file (or --list for the bundled cases)")
    if args.check is not None and not (math.isfinite(args.check) and args.check >= 0):
        parser.error(f"--check: TOL must be a finite number >= 0, got {args.check}")
    if args.modes < 0 or args.modes > 1000:
        parser.error(f"--modes: N must be between 1 and 1000 (0: no modes), got {args.modes}")
    if args.modes and args.convergence:
        parser.error("--modes does not apply to --convergence")
    if args.check is not None and args.convergence:
        parser.error("--check does not apply to --convergence (it compares FE with analytic; the "
                     "convergence study compares meshes)")
    if args.scale is not None and not (math.isfinite(args.scale) and args.scale > 0):
        parser.error(f"--scale: FACTOR must be a finite number > 0, got {args.scale}")
    if args.workers is not None and args.workers < 1:  # the upper bound: this machine's cores and memory
        parser.error(f"--workers: N must be at least 1, got {args.workers}")
    if args.workers is not None and args.scheduler:
        parser.error("--workers sizes the local cluster; with --scheduler the cluster has its own workers")
    if args.out is not None and not args.out.strip():
        parser.error("--out: give a folder name (an empty one would write into the current folder)")


def run(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    _check_args(parser, args)
    import numpy as np

    from analytic.errors import PoseError
    from fem.errors import IllConditionedError, MechanismError, ModelError, SolveError

    from compare.casefiles.errors import CaseError, ClusterError

    if args.list:
        from compare.casefiles.bundled import listing

        Stdout().write(listing())
        return 0
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)  # every undefined value is reported as such
            return _run(args)
    except (CaseError, PoseError, ModelError, ValueError, ClusterError) as exc:
        say(f"error: {exc}")
    except (MechanismError, IllConditionedError) as exc:  # the message names the pose and the DOFs
        say(f"error: {exc}")
    except SolveError as exc:
        say(f"error: the finite-element solve of {args.case} failed: {exc}")
    except ArithmeticError as exc:  # a safety net: an overflow no check foresaw is bad input, not a crash
        say(f"error: {args.case}: a value leaves double precision ({type(exc).__name__}: {str(exc)[:80]}); check "
            "the magnitudes of the lengths, sections, drives and the wrench")
    except MemoryError:
        say(f"error: {args.case} asks for more memory than this machine has: lower the points or elements "
            "(docs/case-files.md, 'Limits')")
    return 2


def _run(args) -> int:
    from compare.outputs import interrupts
    from compare.casefiles.errors import CaseError
    from compare.casefiles.limits import parse_limit_flags
    from compare.outputs.outdir import OutputSet

    from compare.casefiles.bundled import resolve

    from compare.casefiles.case import located, parse_case, read_document
    from compare.studies.design.spec import is_design

    limits = parse_limit_flags(args.limit)
    path = resolve(args.case)
    doc = read_document(path, limits)
    if is_design(doc.data):
        from compare.cli.design import run_design

        return run_design(args, path, doc, limits)
    for flag in ("scheduler", "workers"):
        if getattr(args, flag) is not None:
            raise CaseError(f"--{flag}: applies to a design study (a case with study: design)")
    case = located(path, doc, lambda: parse_case(doc.data, path, limits))
    _warn_units(path, doc)
    if args.bar_model:
        if case.machine is not None:
            raise CaseError("--bar-model: applies to the 2PRR-PPR (robot:); a machine: case gives each leg's bar "
                            "itself (for the paper's mean-area bar, give the mean area as the bar's area)")
        case = dataclasses.replace(case, params=dataclasses.replace(case.params, bar_model=args.bar_model))
    if case.loaded and not args.loaded:  # analysis: {loaded: true} in the case: as --loaded
        args.loaded, flag = True, "analysis.loaded"
    else:
        flag = "--loaded"
    if args.loaded and (args.convergence or case.detail is not None):
        raise CaseError(f"{flag}: applies to a pose report, a trajectory or a map (no detail:); the assumptions "
                        "and convergence studies do not take it yet")
    if args.loaded and not any(float(v) != 0.0 for v in case.wrench):  # nothing to be stiffer or softer under: 0 / 0
        raise CaseError(f"wrench: {flag} gives the stiffness under the case's wrench, and this one is zero: "
                        "give the load the machine carries", "wrench")
    if args.modes and case.detail is not None:  # the assumption report has no frequencies: said, not dropped
        raise CaseError("--modes: applies to a pose report, a trajectory or a map; the assumption study (a case "
                        "with detail:) does not take it")
    if args.convergence:
        job = _convergence(args, case)
    elif case.detail is not None:
        job = _assumptions(args, case)
    elif case.study.kind != "pose":
        job = _study(args, case)
    else:
        job = _pose(args, case)
    stdout = Stdout()
    stdout.write(job.text)
    if args.out:
        interrupts.outputs["folder"] = args.out
        with OutputSet(args.out, inputs=case.inputs) as staged:
            job.write(staged.folder)
        interrupts.outputs["committed"] = staged.committed
        say(f"wrote {len(staged.committed)} files to {args.out}: " + ", ".join(p.name for p in staged.committed))
    if stdout.error:
        say(f"error: cannot write the report to standard output: {stdout.error}")
        return 2
    code = _check(args, job)
    return BROKEN_PIPE if code == 0 and stdout.broken else code


def _warn_units(path, doc) -> None:
    """One warning line on stderr per value no machine can have (compare.casefiles.plausibility)."""
    from compare.casefiles.case import locate_key
    from compare.casefiles.plausibility import unit_warnings
    for key, text in unit_warnings(doc.data):
        say(f"warning: {locate_key(path, doc, key)}: {key if len(key) <= 80 else key[:80] + '...'}: {text}")


def _pose(args, case) -> Job:
    from compare.studies import report as reports
    from compare.casefiles.errors import CaseError
    from compare.studies.pose import run_case

    if getattr(case.machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept: its own report
        from compare.cli.lower import lower_pose_job

        return lower_pose_job(args, case)
    result = run_case(case, views=bool(args.out))  # the element fields only for the files --out writes
    report = reports.build_report(result)
    if args.loaded:
        from compare.studies.loaded import pose_loaded

        report["loaded"] = pose_loaded(result)
    if args.modes:
        from compare.studies.dynamics import pose_modes

        if case.masses is None:
            raise CaseError("--modes: the case has no masses block (masses: {platform: {m, J}, ...}; "
                            "docs/dynamics.md)", "masses")

        report["modes"] = pose_modes(result, args.modes)
        if report["modes"]["fem_note"]:  # fewer modes than asked: said here, in the report and the JSON
            say(f"note: --modes {args.modes}: the FE model gives {report['modes']['fem_note']}")
    elif case.masses is not None:  # the self-weight deflection, whenever masses are given
        from compare.studies.dynamics import self_weight

        report["self_weight"] = self_weight(case, result.analytic.config, result.analytic.compliance[0], case.masses)
    text = _render(args.format, report, reports.render_text, lambda: reports.render_csv(report),
                   reports.render_markdown)
    def write(folder):
        from compare.cli.writes import write_outputs  # VTK, figures: imported only for --out

        written = write_outputs(folder, result, report, args.scale)
        if args.modes:
            from compare.studies.dynamics import write_mode_shapes

            written += write_mode_shapes(folder, result, args.modes, case.path.stem if case.path else "case")
        return written

    return Job(text, write, report["difference"]["max_relative"])


def _study(args, case) -> Job:
    """A trajectory or workspace case."""
    from compare.studies import trajectory
    from compare.studies import workspace
    from compare.casefiles.errors import CaseError
    from compare.cli.writes import write_study_outputs
    from compare.studies.sweep import run_sweep

    if getattr(case.machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept: its own study
        from compare.cli.lower import lower_study_job

        return lower_study_job(args, case)
    if args.out and case.study.kind == "trajectory":
        case.limits.refuse("vtk_frames", len(case.study.poses), "the VTK series --out writes (one frame per point)",
                           "trajectory")
    sweep = run_sweep(case, progress=False if args.quiet else None)
    module = trajectory if case.study.kind == "trajectory" else workspace
    summary = module.summary(sweep)
    if args.modes:
        from compare.studies.dynamics import sweep_lowest
        from compare.outputs.progress import Progress

        if case.masses is None:
            raise CaseError("--modes: the case has no masses block (masses: {platform: {m, J}, ...}; "
                            "docs/dynamics.md)", "masses")

        with Progress(int(sweep.valid.sum()), "FE modes", enabled=False if args.quiet else None) as bar:
            summary["modes"] = sweep_lowest(sweep, bar.advance)
    from compare.studies.dynamics import with_mode_columns

    loaded = None
    if args.loaded and sweep.valid.any():  # the stiffness under the case's wrench, per point
        from compare.studies.loaded_maps import study_loaded

        summary["loaded"], *loaded = study_loaded(sweep, progress=False if args.quiet else None)
    from compare.studies.loaded_maps import with_loaded_columns

    text = _render(args.format, summary, module.render_text,
                   lambda: with_loaded_columns(with_mode_columns(module.points_csv(sweep), summary.get("modes")),
                                               summary.get("loaded")), module.render_markdown)
    worst = summary.get("max_difference", {}).get("relative")
    if worst is None and summary.get("max_difference_relative"):
        worst = summary["max_difference_relative"]["value"]

    def write(folder):
        written = write_study_outputs(folder, sweep, summary, args.scale, args.plot_format)
        if loaded:
            from compare.studies.loaded_figure import write_loaded_figures

            written += write_loaded_figures(folder, sweep, *loaded, args.plot_format)
        return written

    return Job(text, write, worst, "no valid point to compare FE and analytic on (every point is out of reach or "
               "singular)")


def _assumptions(args, case) -> Job:
    """A case with a ``detail`` block: the assumption report."""
    from compare.studies import assumptions
    from compare.cli.writes import write_assumption_outputs

    if getattr(case.machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept
        from compare.cli.lower_detail_writes import write_lower_assumption_outputs
        from compare.studies.lower_assumptions import run_lower_assumptions

        report, write = run_lower_assumptions(case), write_lower_assumption_outputs
    else:
        report, write = assumptions.run_assumptions(case), write_assumption_outputs
    text = _render(args.format, report, assumptions.render_text, lambda: assumptions.render_csv(report),
                   assumptions.render_markdown)
    gaps = [v["fem_vs_analytic"] for v in report["variants"] if v["fem_vs_analytic"] is not None]
    return Job(text, lambda folder: write(folder, case, report, args.plot_format),
               max(gaps) if gaps else None, "no variant of the assumption report has an analytic counterpart")


def _convergence(args, case) -> Job:
    """``--convergence``: FE results against elements per bar/member, with the observed order."""
    from compare.studies import convergence
    from compare.cli.writes import write_convergence_outputs

    if getattr(case.machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept: the analytic model the reference
        from compare.cli.lower import lower_convergence_job

        return lower_convergence_job(args, case)

    study = convergence.run_convergence(case)
    text = _render(args.format, study, convergence.render_text, lambda: convergence.render_csv(study),
                   convergence.render_markdown)
    return Job(text, lambda folder: write_convergence_outputs(folder, case, study, args.plot_format), None)


