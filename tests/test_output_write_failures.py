"""A full disk or a read-only ``--out``: one line naming the folder, exit code 2, the folder as
it was (compare.outputs.outdir) -- and for a design study, the rows written before kept (its journal).

The full disk is a real failed write: RLIMIT_FSIZE makes the kernel refuse a write past N bytes
of a regular file with EFBIG (Python ignores SIGXFSZ), root or not -- a disk that is full for
this process's files.  A read-only folder: chmod 0o500 where the tests do not run as root (root
writes anyway), and EROFS raised where the outputs are moved in."""
from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest

from compare.casefiles.errors import CaseError
from compare.outputs.outdir import OutputSet
from conftest import CASES, ROOT


@contextlib.contextmanager
def file_size_limit(n_bytes: int):
    """Writes past ``n_bytes`` of any regular file fail (EFBIG) inside the block, in this process."""
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (n_bytes, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))


def test_a_full_disk_while_staging_is_one_line_naming_the_folder_and_changes_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.txt").write_text("the last run's report")
    with pytest.raises(CaseError, match=rf"^--out {out}: cannot write there \(File too large\); nothing of this "
                                        r"run was written \(the folder is as it was\)$"):
        with file_size_limit(1000), OutputSet(out) as staged:
            (staged.folder / "report.txt").write_text("x" * 5000)
    assert [p.name for p in out.iterdir()] == ["report.txt"]
    assert (out / "report.txt").read_text() == "the last run's report"


def test_a_read_only_folder_at_the_commit_is_one_line(tmp_path, monkeypatch):
    """EROFS where the staged files are moved in (os.replace): one line, nothing moved."""
    out = tmp_path / "out"

    def read_only(src, dst):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(dst))

    monkeypatch.setattr("compare.outputs.outdir.os.replace", read_only)
    with pytest.raises(CaseError, match=rf"^--out {out}: cannot write there \(Read-only file system\)"):
        with OutputSet(out) as staged:
            (staged.folder / "a.txt").write_text("done")
    assert not out.exists()  # the folder this run created is removed again


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a 0o500 folder")
def test_a_read_only_out_folder_is_one_line(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    out.chmod(0o500)
    try:
        with pytest.raises(CaseError, match=rf"^--out {out}: cannot write there"):
            with OutputSet(out) as staged:
                (staged.folder / "a.txt").write_text("done")
    finally:
        out.chmod(0o700)


def test_the_cli_on_a_full_disk_exits_2_with_one_line(tmp_path):
    """Before: a traceback and exit 1.  case1 (a pose case) with its report files past 2 kB."""
    out = tmp_path / "out"

    def limited():
        resource.setrlimit(resource.RLIMIT_FSIZE, (2000, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))

    proc = subprocess.run([sys.executable, "-m", "compare", str(CASES / "case1.yaml"), "--out", str(out)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120, preexec_fn=limited)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0] == (f"error: --out {out}: cannot write there (File too large); nothing of this run was "
                        "written (the folder is as it was)")
    assert not out.exists()


def test_a_design_study_on_a_full_disk_keeps_the_rows_written_before(tmp_path):
    """The journal: the first row that does not fit is one line naming the folder and the rows
    kept; the file reads back those rows (a torn last line cut); a first row that does not fit
    leaves no file at all."""
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.journal import Journal
    from test_design_studies import design, study_of

    study = study_of(design())
    columns = Evaluator.of(study).columns

    def row(k):
        return {c: math.nan for c in columns} | {"design": k, "area": 0.001, "E": 70e9, "status": "ok",
                                                "min_k_trans_min_fem": 1.0 / 3.0, "poses": 21, "valid_poses": 21}

    journal = Journal(tmp_path, "j", columns, study.fingerprint(), len(study.ids))
    journal.append([row(0)])
    size = (tmp_path / "j_designs.csv").stat().st_size
    with pytest.raises(CaseError, match=rf"^--out {tmp_path}: cannot write there \(File too large\); 1 design "
                                        r"written before is kept in j_designs.csv"):
        with file_size_limit(size + 40):
            journal.append([row(1)])
    again = Journal(tmp_path, "j", columns, study.fingerprint(), len(study.ids))
    assert sorted(again.done) == [0]

    fresh = tmp_path / "fresh"
    with pytest.raises(CaseError, match=rf"^--out {fresh}: cannot write there \(File too large\); no design was "
                                        "written"):
        with file_size_limit(500):
            Journal(fresh, "j", columns, study.fingerprint(), len(study.ids)).append([row(0)])
    assert not fresh.exists()
