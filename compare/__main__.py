"""``python -m compare CASE.yaml``: run a case and print its report."""
from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Sequence

from analytic.errors import PoseError
from fem.errors import MechanismError, ModelError

from .errors import CaseError
from .jsonout import dumps

FORMATS = ("text", "json", "csv", "markdown")
PLOT_FORMATS = ("png", "svg", "pdf")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m compare",
        description="Run the finite-element and Castigliano stiffness models of a 2PRR-PPR case "
        "side by side and report their differences (Table 3 style).",
    )
    parser.add_argument("case", help="case file (YAML, SI units; see README 'Case files')")
    parser.add_argument("--format", choices=FORMATS, default="text", help="report format on stdout (default: text)")
    parser.add_argument("--out", metavar="DIR", help="also write the report files, VTK files (ParaView) and a PNG "
                        "of the deformed machine to DIR")
    parser.add_argument("--check", metavar="TOL", type=float,
                        help="exit 1 when FE and analytic differ by more than TOL (relative) in any of dy, dz, "
                        "dphi, the joint forces, C or K")
    parser.add_argument("--scale", metavar="FACTOR", type=float,
                        help="magnification of the displacements in the plots (default: the case's "
                        "trajectory.magnification, else automatic; stated on the figure)")
    parser.add_argument("--plot-format", choices=PLOT_FORMATS, default="png",
                        help="format of the trajectory and workspace plots (default: png)")
    parser.add_argument("--bar-model", choices=("tapered", "mean"),
                        help="override the case's robot.bars.model (tapered: Eq. 15-17 as printed; mean: one "
                        "uniform bar of the mean area, as the paper's tables imply)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--convergence", action="store_true",
                        help="mesh convergence of the FE result (stepped and exact taper, paper-equivalent and "
                        "the case's detailed model) instead of the report")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 1 ``--check`` failed, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.check is not None and not args.check >= 0:
        parser.error(f"--check: TOL must be >= 0, got {args.check}")
    if args.scale is not None and not args.scale > 0:
        parser.error(f"--scale: FACTOR must be > 0, got {args.scale}")
    try:
        return _run(args)
    except KeyboardInterrupt:
        print("interrupted: no partial output was left behind", file=sys.stderr)
        return 130


def _run(args) -> int:
    from . import report as reports
    from .cases import load_case
    from .run import run_case

    try:
        case = load_case(args.case)
        if args.bar_model:
            case = dataclasses.replace(case, params=dataclasses.replace(case.params, bar_model=args.bar_model))
        if args.convergence:
            return _run_convergence(args, case)
        if case.detail is not None:
            return _run_assumptions(args, case)
        if case.study.kind != "pose":
            return _run_study(args, case)
        result = run_case(case)
    except (CaseError, PoseError, ModelError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except MechanismError as exc:
        print(f"error: the finite-element model of {args.case} is not stable: {exc}", file=sys.stderr)
        return 2
    report = reports.build_report(result)
    if args.format == "json":
        text = dumps(report)
    else:
        text = {"text": reports.render_text, "csv": reports.render_csv, "markdown": reports.render_markdown}[
            args.format
        ](report)
    sys.stdout.write(text)
    if args.out:
        from .output import write_outputs

        if not _write(lambda: write_outputs(args.out, result, report, args.scale), args.out):
            return 2
    return _check(args, report["difference"]["max_relative"])


def _emit(fmt: str, summary: dict, render_text, render_csv) -> None:
    """Print a study's summary: JSON, CSV (``render_csv()``), or its text (fenced for Markdown)."""
    if fmt == "json":
        text = dumps(summary)
    elif fmt == "csv":
        text = render_csv()
    else:
        text = render_text(summary)
        text = f"```\n{text}```\n" if fmt == "markdown" else text
    sys.stdout.write(text)


def _run_study(args, case) -> int:
    """A trajectory or workspace case."""
    from . import trajectory, workspace
    from .sweep import run_sweep

    sweep = run_sweep(case, progress=False if args.quiet else None)
    module = trajectory if case.study.kind == "trajectory" else workspace
    summary = module.summary(sweep)
    _emit(args.format, summary, module.render_text, lambda: module.points_csv(sweep))
    if args.out:
        from .output import write_study_outputs

        if not _write(lambda: write_study_outputs(args.out, sweep, summary, args.scale, args.plot_format), args.out):
            return 2
    worst = summary.get("max_difference", {}).get("relative")
    if worst is None and summary.get("max_difference_relative"):
        worst = summary["max_difference_relative"]["value"]
    return _check(args, worst if worst is not None else 0.0)


def _run_assumptions(args, case) -> int:
    """A case with a ``detail`` block: the assumption report."""
    from . import assumptions

    report = assumptions.run_assumptions(case)
    _emit(args.format, report, assumptions.render_text, lambda: assumptions.render_csv(report))
    if args.out:
        from .output import write_assumption_outputs

        if not _write(lambda: write_assumption_outputs(args.out, case, report, args.plot_format), args.out):
            return 2
    gaps = [v["fem_vs_analytic"] for v in report["variants"] if v["fem_vs_analytic"] is not None]
    return _check(args, max(gaps, default=0.0))


def _run_convergence(args, case) -> int:
    """``--convergence``: FE results against elements per bar/member, with the observed order."""
    from . import convergence

    study = convergence.run_convergence(case)
    text = dumps(study) if args.format == "json" else convergence.render_text(study)
    sys.stdout.write(text)
    if args.out:
        from .output import write_convergence_outputs

        if not _write(lambda: write_convergence_outputs(args.out, case, study, args.plot_format), args.out):
            return 2
    return 0


def _write(job, out) -> bool:
    try:
        written = job()
    except OSError as exc:
        print(f"error: cannot write to {out}: {exc}", file=sys.stderr)
        return False
    print(f"wrote {len(written)} files to {out}: " + ", ".join(p.name for p in written), file=sys.stderr)
    return True


def _check(args, worst: float) -> int:
    if args.check is not None and not worst <= args.check:
        print(f"check failed: FE and analytic differ by {worst:.3e} (relative) > {args.check:g}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
