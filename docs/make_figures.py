"""Regenerate every PNG under docs/ from the current code: each one is what
``python -m compare CASE [FLAGS] --out DIR`` writes for a shipped case, copied to its place.

    python docs/make_figures.py                 every figure, into docs/ (a few minutes: the
                                                design study is the long one)
    python docs/make_figures.py --quick DIR     the quick subset (QUICK: one single-pose
                                                figure, about 2 s), into DIR
    python docs/make_figures.py --paraview      also the two ParaView screenshots
                                                (docs/paraview/screenshots.py; needs
                                                xvfb-run and pvbatch, a local check)

Every PNG under docs/ is either in :data:`FIGURES` or in :data:`PARAVIEW` (tested), so a new
figure cannot be added without a way to make it again.
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent


@dataclass(frozen=True)
class Figure:
    """``target`` (under docs/) is the file ``produced`` of ``python -m compare case *flags --out DIR``."""

    target: str
    case: str
    produced: str
    flags: tuple[str, ...] = ()


FIGURES = (
    Figure("case1.png", "cases/case1.yaml", "case1.png"),
    Figure("example2_path.png", "cases/example2.yaml", "example2_path.png"),
    Figure("example2_deflections.png", "cases/example2.yaml", "example2_deflections.png"),
    Figure("workspace_maps.png", "cases/workspace.yaml", "workspace_maps.png"),
    Figure("workspace_singular_maps.png", "cases/workspace_singular.yaml", "workspace_singular_maps.png"),
    Figure("indices_map.png", "cases/indices.yaml", "indices_indices.png"),
    Figure("modes_workspace.png", "cases/modes_workspace.yaml", "modes_workspace_modes.png", ("--modes", "1")),
    Figure("assumptions_tornado.png", "cases/assumptions.yaml", "assumptions_tornado.png"),
    Figure("assumptions_convergence.png", "cases/assumptions.yaml", "assumptions_convergence.png",
           ("--convergence",)),
    Figure("design_pareto.png", "cases/design_2prr-ppr.yaml", "design_2prr-ppr_pareto.png"),
    Figure("design_scatter.png", "cases/design_2prr-ppr.yaml", "design_2prr-ppr_scatter.png"),
    *(Figure(f"machines/{m}.png", f"cases/machines/{m}.yaml", f"{m}.png")
      for m in ("2prr-ppr", "3rpr", "3prr", "3rrr", "five-bar", "biglide",
                "6ups-cubic", "6ups-gough", "6pus-hexaglide", "6rus",
                "3prs", "delta", "orthoglide", "tricept")),
    *(Figure(f"machines/{m}_workspace_{kind}.png", f"cases/machines/{m}_workspace.yaml", f"{m}_workspace_{kind}.png")
      for m in ("3rpr", "3prr", "3rrr", "five-bar", "biglide") for kind in ("maps", "indices")),
)
"""Every matplotlib figure of the docs and the run that makes it."""

PARAVIEW = ("case1_paraview.png", "assumptions_paraview.png")
"""The ParaView screenshots (docs/paraview/screenshots.py), made only with --paraview."""

QUICK = ("machines/3rpr.png",)
"""The quick subset (the test's): one single-pose machine figure, about 2 s of CPU."""


def _runs(figures) -> dict[tuple[str, tuple[str, ...]], list[Figure]]:
    """The figures grouped by the run (case, flags) that makes them: each run once."""
    out: dict[tuple[str, tuple[str, ...]], list[Figure]] = {}
    for figure in figures:
        out.setdefault((figure.case, figure.flags), []).append(figure)
    return out


def make(into: Path, targets=None, work: Path | None = None, say=print) -> list[Path]:
    """Run the cases of ``targets`` (names of :data:`FIGURES`; all by default) and copy their
    figures under ``into``.  Returns the paths written; raises RuntimeError naming the run
    that failed (nothing is copied for it)."""
    from compare.cli.main import run

    chosen = [f for f in FIGURES if targets is None or f.target in targets]
    unknown = set(targets or ()) - {f.target for f in FIGURES}
    if unknown:
        raise ValueError(f"not a figure of docs/make_figures.py: {', '.join(sorted(unknown))}")
    written = []
    with tempfile.TemporaryDirectory(prefix="make_figures_", dir=work) as scratch:
        for n, ((case, flags), figures) in enumerate(_runs(chosen).items()):
            out = Path(scratch) / f"run{n}"
            argv = [str(ROOT / case), *flags, "--quiet", "--out", str(out)]
            say(f"python -m compare {case} {' '.join(flags)} --out ...".replace("  ", " "))
            with open(Path(scratch) / "stdout.txt", "w") as sink:
                saved, sys.stdout = sys.stdout, sink  # the report itself is not wanted here
                try:
                    code = run(argv)
                finally:
                    sys.stdout = saved
            if code != 0:
                raise RuntimeError(f"python -m compare {case} {' '.join(flags)} ended with exit code {code}")
            for figure in figures:
                source = out / figure.produced
                if not source.is_file():
                    raise RuntimeError(f"{case} {' '.join(flags)} wrote no {figure.produced}")
                target = into / figure.target
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(source, target)
                written.append(target)
    return written


def paraview(into: Path) -> list[Path]:
    """The ParaView screenshots: the .vtu of case1 and assumptions, then pvbatch (into docs/)."""
    from compare.cli.main import run

    if not (shutil.which("pvbatch") and shutil.which("xvfb-run")):
        raise RuntimeError("--paraview needs pvbatch (ParaView) and xvfb-run on the PATH")
    with tempfile.TemporaryDirectory(prefix="make_figures_pv_") as scratch:
        for case in ("cases/case1.yaml", "cases/assumptions.yaml"):
            if run([str(ROOT / case), "--quiet", "--out", scratch]) != 0:
                raise RuntimeError(f"python -m compare {case} failed")
        subprocess.run(["xvfb-run", "-a", "pvbatch", str(DOCS / "paraview" / "screenshots.py"), scratch], check=True)
    return [into / name for name in PARAVIEW]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python docs/make_figures.py", description=__doc__.split("\n")[0])
    parser.add_argument("--quick", metavar="DIR", help="only the quick subset, into DIR (not docs/)")
    parser.add_argument("--paraview", action="store_true", help="also the ParaView screenshots (into docs/)")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    try:
        if args.quick:
            written = make(Path(args.quick), QUICK)
        else:
            written = make(DOCS)
            if args.paraview:
                written += paraview(DOCS)
    except (RuntimeError, ValueError, subprocess.CalledProcessError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {len(written)} figures under {args.quick or DOCS}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
