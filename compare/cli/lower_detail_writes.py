"""The files of a lower-mobility machine's assumption report (``--out``):
:mod:`compare.studies.lower_assumptions` rendered, the tornado chart of
:mod:`compare.studies.assumptions`, and the detailed FE frame of a pose."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from compare.casefiles.case import Case
from compare.models.machine import machine_of
from compare.studies.lower_assumptions import fem_of, reachable, render_csv, render_markdown, render_text


def write_lower_assumption_outputs(out_dir, case: Case, report: dict[str, Any], plot_format: str = "png") -> list[Path]:
    """``<stem>.json/.txt/.csv/.md``, the tornado chart ``<stem>_tornado.<fmt>``
    (:func:`compare.studies.assumptions.plot_tornado`) and, for a pose, the detailed FE frame
    under the wrench ``<stem>_detailed.vtu``."""
    from compare.outputs.frame_vtk import frame_vtk
    from compare.outputs.jsonout import dumps
    from compare.outputs.vtk_fields import wrench_fields
    from compare.studies.assumptions import plot_tornado

    out = Path(out_dir)
    stem = case.path.stem if case.path else "assumptions"
    written = []
    for suffix, text in ((".json", dumps(report)), (".txt", render_text(report)), (".csv", render_csv(report)),
                         (".md", render_markdown(report))):
        path = out / f"{stem}{suffix}"
        path.write_text(text, encoding="utf-8")
        written.append(path)
    written.append(plot_tornado(out / f"{stem}_tornado.{plot_format}", report, plot_format))
    if case.study.kind == "pose":
        model = machine_of(case)
        fem = fem_of(model, reachable(model, np.asarray(case.study.poses, dtype=float), "pose"), case.detail, keep=True)
        vtk = frame_vtk(6)
        written.append(vtk.write_vtu(out / f"{stem}_detailed.vtu", fem.solutions[0], case=vtk.wrench,
                                     field_data=wrench_fields(case, {"model": case.detail.describe()})))
    return written
