"""The results file of a design study: ``<stem>_designs.csv``, one row per design, appended and
flushed as designs finish, read back when the study is run again.

Why CSV and not Parquet: the file is the study's journal.  A row is on disk (flushed and
fsync'ed) the moment its design is done, so a study killed at any point loses only the designs
in flight; a torn last line (killed mid-write) is recognised and cut on the restart.  A Parquet
file cannot be appended; its equivalent here is a folder of part files, one per finished task,
which a reader must list and merge.  The numbers are written with ``repr`` (17 significant
digits), so reading back gives the same doubles bit for bit; the file opens in any tool (pandas,
a spreadsheet, pyarrow.csv) without a new dependency.  At ~80 columns a row is ~1.5 kB: 10^6
designs are ~1.5 GB, where one conversion to Parquet (pandas.read_csv(...).to_parquet) is
cheap beside the study -- and the finished study is written as Parquet too, where pyarrow is
installed (compare.studies.design.parquet).

Beside it, ``<stem>_study.json`` names the study the rows belong to (a fingerprint of the base
case, the parameters and the sample): a changed study in the same folder is refused, not mixed.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path
from typing import Any

from compare.casefiles.errors import CaseError

TEXT_COLUMNS = ("status",)
INT_COLUMNS = ("design", "poses", "valid_poses")


def format_value(value: Any) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (int,)) and not isinstance(value, bool):
        return str(value)
    value = float(value)
    return "" if math.isnan(value) else repr(value)


def parse_value(column: str, text: str) -> Any:
    """A cell back to its value: text, int, or float (an empty cell -- no value -- is NaN; so is
    ``nan``, as files of earlier versions wrote it)."""
    if column in TEXT_COLUMNS:
        return text
    if column in INT_COLUMNS:
        return int(text)
    return float(text) if text.strip() else math.nan


STATUS_KINDS = ("ok", "no valid pose", "invalid", "failed")
"""What a row's ``status`` starts with (compare.studies.design.evaluate writes ``ok`` or ``<kind>: why``)."""


def status_kind(status: str) -> str | None:
    """The kind of a ``status`` cell, or None for a value this tool never writes.

    >>> status_kind("ok"), status_kind("invalid: robot.a: must be > 0"), status_kind("done")
    ('ok', 'invalid', None)
    """
    if status == "ok":
        return "ok"
    kind = status.split(":", 1)[0]
    return kind if kind in STATUS_KINDS[1:] and status.startswith(kind + ":") else None


def encode(columns: list[str], rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    for row in rows:
        writer.writerow([format_value(row[c]) for c in columns])
    return buffer.getvalue()


class Journal:
    """The results file of one study in ``folder``, open for appending.

    ``Journal(folder, stem, columns, fingerprint)`` reads back what an earlier run of the same
    study left (``done``: design -> row), cuts a torn last line, refuses a file of another study,
    and from then on :meth:`append` writes rows as they come.  The file is created only when
    the first row is appended (a run that stops before leaves no empty file behind), and held
    with an exclusive lock (a second run on the same folder is refused, not interleaved).
    """

    def __init__(self, folder: Path, stem: str, columns: list[str], fingerprint: str, designs: int,
                 older: tuple[str, ...] = ()):
        self.folder, self.columns, self.fingerprint, self.designs = Path(folder), list(columns), fingerprint, designs
        self.older = tuple(older)  # fingerprints of the same study as an older version made them
        self._renew = False
        self.path = self.folder / f"{stem}_designs.csv"
        self.manifest = self.folder / f"{stem}_study.json"
        self.done: dict[int, dict] = {}
        self.stream = None
        self.lock = None
        self.created_folder = False
        self._read_back()

    # -- reading back ------------------------------------------------------------------------
    def _read_back(self) -> None:
        if not self.path.exists():
            return
        if not self.path.is_file():
            raise CaseError(f"--out {self.folder}: {self.path.name} is not a regular file")
        try:
            meta = json.loads(self.manifest.read_text())
        except (OSError, ValueError):
            meta = None
        known = (self.fingerprint,) + self.older
        if not isinstance(meta, dict) or meta.get("fingerprint") not in known or meta.get("columns") != self.columns:
            raise CaseError(f"--out {self.folder}: {self.path.name} holds the results of another study (its base case, "
                            "parameters, sample or options differ from this file's): write to another folder, or "
                            f"remove {self.path.name} to start this study afresh")
        data = self.path.read_bytes()
        keep = data.rfind(b"\n") + 1  # a torn last line (no newline) is a design in flight: cut
        lines = []
        for number, raw in enumerate(data[:keep].splitlines(), start=1):
            try:
                lines.append(raw.decode("utf-8", errors="strict"))
            except UnicodeDecodeError:
                raise CaseError(f"{self.path}:{number}: not UTF-8 text (the file was edited?)") from None
        if not lines or next(csv.reader([lines[0]])) != self.columns:
            raise CaseError(f"--out {self.folder}: {self.path.name} has a header other than this study's columns")
        for number, values in enumerate(csv.reader(lines[1:]), start=2):
            if len(values) != len(self.columns):
                raise CaseError(f"{self.path}:{number}: {len(values)} fields, expected {len(self.columns)} (the file "
                                "was edited?)")
            try:
                row = {c: parse_value(c, v) for c, v in zip(self.columns, values)}
            except ValueError:
                raise CaseError(f"{self.path}:{number}: not a row this tool wrote (a number does not read)") from None
            if status_kind(row["status"]) is None:
                raise CaseError(f"{self.path}:{number}: status {row['status'][:40]!r} is not one this tool writes "
                                "(ok, or no valid pose: / invalid: / failed: and the reason; the file was edited?)")
            if row["design"] in self.done:
                raise CaseError(f"{self.path}:{number}: design {row['design']} appears twice (the file was edited?)")
            self.done[row["design"]] = row
        self._torn = len(data) - keep
        self._renew = meta.get("fingerprint") != self.fingerprint  # an older fingerprint: the manifest gets today's

    # -- appending ---------------------------------------------------------------------------
    def _open(self) -> None:
        import fcntl

        if not self.folder.exists():
            self.folder.mkdir(parents=True)
            self.created_folder = True
        fresh = not self.path.exists()
        try:
            if fresh or self._renew:
                tmp = self.manifest.with_name(self.manifest.name + ".tmp")
                try:
                    tmp.write_text(json.dumps({"fingerprint": self.fingerprint, "designs": self.designs,
                                               "columns": self.columns}, indent=1) + "\n")
                    os.replace(tmp, self.manifest)
                finally:
                    tmp.unlink(missing_ok=True)
            self.stream = open(self.path, "a+b")
            try:
                fcntl.flock(self.stream.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                self.stream.close()
                self.stream = None
                raise CaseError(f"--out {self.folder}: another run is writing {self.path.name} now") from None
            if fresh:
                self._write(encode(self.columns, [dict(zip(self.columns, self.columns))]))
            elif getattr(self, "_torn", 0):
                self.stream.truncate(self.path.stat().st_size - self._torn)
        except OSError:
            if fresh:
                self._discard()
            raise
        self.created_file = fresh

    def _discard(self) -> None:
        """Remove what this run created before any row was on disk: a failed start leaves nothing."""
        self.close()
        for file in (self.path, self.manifest):
            file.unlink(missing_ok=True)
        if self.created_folder:
            _remove_empty(self.folder)

    def lock_now(self) -> None:
        """Take the lock (and create the file) before any design runs, where rows exist already."""
        if self.stream is None and self.path.exists():
            try:
                self._open()
            except OSError as exc:
                self._refuse(exc)

    def append(self, rows: list[dict]) -> None:
        if not rows:
            return
        try:
            if self.stream is None:
                self._open()
            self._write(encode(self.columns, rows))
        except OSError as exc:
            self._refuse(exc)
        for row in rows:
            self.done[row["design"]] = row

    def _refuse(self, exc: OSError):
        """A failed write (a full disk, a read-only folder): one line, the rows before it kept."""
        from compare.outputs.outdir import write_error

        n = len(self.done)
        kept = (f"{n} {'design' if n == 1 else 'designs'} written before {'is' if n == 1 else 'are'} kept in "
                f"{self.path.name}; the same command continues the study" if n else "no design was written")
        error = write_error(self.folder, exc, kept)
        if error is None:
            raise exc
        if self.done:
            self.close()
        elif getattr(self, "created_file", False):
            self._discard()
        raise error from None

    def _write(self, text: str) -> None:
        self.stream.seek(0, os.SEEK_END)
        self.stream.write(text.encode("utf-8"))
        self.stream.flush()
        os.fsync(self.stream.fileno())

    def close(self) -> None:
        if self.stream is not None:
            stream, self.stream = self.stream, None
            try:
                stream.close()
            except OSError:  # the unwritten rest of a failed write: the rows flushed before are on disk
                pass


def _remove_empty(folder: Path) -> None:
    try:
        folder.rmdir()
    except OSError:
        pass
