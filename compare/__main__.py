"""``python -m compare CASE.yaml``: run a case and print its report."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Sequence

from analytic.errors import PoseError

from .errors import CaseError

FORMATS = ("text", "json", "csv", "markdown")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m compare",
        description="Run the finite-element and Castigliano stiffness models of a 2PRR-PPR case "
        "side by side and report their differences (Table 3 style).",
    )
    parser.add_argument("case", help="case file (YAML, SI units; see README 'Case files')")
    parser.add_argument("--format", choices=FORMATS, default="text", help="report format on stdout (default: text)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 2 bad input)."""
    args = build_parser().parse_args(argv)
    from . import report as reports
    from .cases import load_case
    from .run import run_case

    try:
        case = load_case(args.case)
        result = run_case(case)
    except (CaseError, PoseError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    report = reports.build_report(result)
    if args.format == "json":
        text = json.dumps(report, indent=2) + "\n"
    else:
        text = {"text": reports.render_text, "csv": reports.render_csv, "markdown": reports.render_markdown}[
            args.format
        ](report)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
