"""Run a design study: the designs the results file lacks, on Dask, into the results file.

A study run again with the same file continues: the rows on disk are read back and only the
missing designs run (none twice, none lost).  Rows are buffered until the first design with a
valid pose arrives, so a study in which no design reaches any pose is refused (exit 2) without
leaving a file of empty rows behind.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from compare.casefiles.errors import CaseError
from compare.studies.design.evaluate import STATUS_OK, Evaluator
from compare.studies.design.execute import Execution, run_designs
from compare.studies.design.journal import Journal
from compare.studies.design.spec import DesignStudy


@dataclass
class StudyResult:
    study: DesignStudy
    rows: list            # every design's row, design order
    execution: Execution
    journal: Path | None


def pending(study: DesignStudy, done: dict) -> tuple[np.ndarray, np.ndarray]:
    """The designs (ids, values) that have no row yet, in sample order."""
    keep = np.array([int(d) not in done for d in study.ids], dtype=bool)
    return study.ids[keep], study.values[keep]


def run_study(study: DesignStudy, folder: Path, stem: str, *, scheduler: str | None = None,
              workers: int | None = None, progress: bool = True) -> StudyResult:
    evaluator = Evaluator.of(study)
    now, *older = study.fingerprints
    journal = Journal(folder, stem, evaluator.columns, now, len(study.ids), tuple(older))
    extra = set(journal.done) - set(int(d) for d in study.ids)
    if extra:
        raise CaseError(f"{journal.path}: holds design {min(extra)}, which this study's sample does not have")
    journal.lock_now()
    buffered: list[dict] = []
    # a results file exists only once a valid design was in it: rows read back need no buffering
    state = {"ok": bool(journal.done)}

    def on_rows(rows: list[dict]) -> None:
        if not state["ok"]:
            buffered.extend(rows)
            if not any(r["status"] == STATUS_OK for r in rows):
                return
            state["ok"] = True
            rows, buffered[:] = list(buffered), []
        journal.append(rows)

    read_back = len(journal.done)
    ids, values = pending(study, journal.done)
    try:
        if len(ids):
            execution = run_designs(evaluator, ids, values, on_rows, scheduler=scheduler, workers=workers,
                                    target_task_s=study.target_task_s, progress=progress,
                                    no_workers_s=study.no_workers_s)
        else:
            execution = Execution()
    finally:
        journal.close()
    execution.read_back = read_back
    rows = [journal.done[int(d)] if int(d) in journal.done else None for d in study.ids]
    if buffered or not any(r is not None and r["status"] == STATUS_OK for r in rows):
        reasons = [r["status"] for r in buffered or rows if r is not None]
        raise CaseError(f"no design of the study has a valid pose (every design: {_common(reasons)}); check the "
                        "parameters' ranges against the base case's workspace", "parameters")
    return StudyResult(study, rows, execution, journal.path)


def _common(reasons: list[str]) -> str:
    if not reasons:
        return "none computed"
    first = reasons[0]
    same = sum(r == first for r in reasons)
    return first if same == len(reasons) else f"{first} ({same} of {len(reasons)}; others differ)"
