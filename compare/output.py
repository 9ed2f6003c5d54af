"""``--out DIR``: the report files, the VTK files and the PNG of a case, each written atomically."""
from __future__ import annotations

import json
from pathlib import Path

from fem.files import atomic_path
from fem.vtk import write_pvd, write_vtu

from . import report as reports
from .robot_model import LOAD_CASES


def write_outputs(out_dir: str | Path, result, report: dict, scale: float | None = None) -> list[Path]:
    """Write ``<stem>.txt/.json/.csv/.md``, ``<stem>.vtu`` (deformed under the wrench),
    ``<stem>.pvd`` (all four load cases) and ``<stem>.png``; returns the paths."""
    out = Path(out_dir)
    stem = result.case.path.stem if result.case.path else "case"
    written = []
    texts = {
        ".txt": reports.render_text(report),
        ".json": json.dumps(report, indent=2) + "\n",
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
