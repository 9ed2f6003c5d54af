"""The ``--out`` files of a lower-mobility machine's trajectory or map beyond its reports
(:func:`compare.cli.lower.lower_study_job`): a trajectory's VTK series of the FE frame, a map's
figure of the stiffness indices."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def write_lower_extras(folder: Path, stem: str, sweep, summary: dict[str, Any], fmt: str = "png") -> list[Path]:
    """A trajectory's ``<stem>_series/`` and ``<stem>.pvd`` (one .vtu of the FE frame under the
    wrench per valid point, its time the path parameter, its field data the full pose x .. rz:
    :func:`compare.cli.writes.write_series`, as a spatial trajectory's); a map's
    ``<stem>_indices.<fmt>`` (:func:`compare.studies.lower_points.plot_indices`).  Nothing
    where no point is valid (or, for the series, where the FE model did not run)."""
    written: list[Path] = []
    if not sweep.valid.any():
        return written
    case = sweep.case
    if case.study.kind == "trajectory" and sweep.fem is not None:
        from compare.cli.writes import write_series
        from compare.studies.lower_points import full_poses
        from compare.studies.lower_sweep import fem_solutions

        written += write_series(folder, stem, fem_solutions(sweep), [int(i) for i in np.flatnonzero(sweep.valid)],
                                case, case.study.parameter, case.study.parameter_label, poses=full_poses(sweep))
    elif case.study.kind == "workspace":
        from compare.studies.lower_points import plot_indices

        written.append(plot_indices(folder / f"{stem}_indices.{fmt}", sweep, summary, fmt))
    return written
