"""``--out DIR`` as one transaction: a run replaces its set of outputs whole, or leaves DIR as it was.

Every file of a run is written into a private staging folder inside DIR (``.compare-*``); only
when all of them are complete are they moved into place, with SIGINT/SIGTERM held off and an
exclusive lock on DIR (two runs into one folder commit one after the other, never interleaved).
A failed or interrupted run removes its staging folder and changes nothing.  An output that
would replace one of the run's own inputs (the case file, its trajectory CSV) is refused before
anything moves.
"""
from __future__ import annotations

import errno
import os
import shutil
import tempfile
from pathlib import Path

from compare.outputs import interrupts
from compare.casefiles.errors import CaseError


WRITE_ERRNOS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EFBIG, errno.EACCES, errno.EPERM, errno.EIO})
"""What a write into a full, read-only or forbidden folder fails with (ENOSPC, EDQUOT, EROFS,
EFBIG: a file-size limit, EACCES, EPERM, EIO)."""


def write_error(folder: Path, exc: OSError, kept: str) -> CaseError | None:
    """The one-line error of a write into ``folder`` that failed with ``exc`` (None where
    ``exc`` is not one of :data:`WRITE_ERRNOS`); ``kept`` says what is left as it was."""
    if exc.errno not in WRITE_ERRNOS:
        return None
    return CaseError(f"--out {folder}: cannot write there ({exc.strerror or os.strerror(exc.errno)}); {kept}")


def _usual_mode(path: Path, directory: bool) -> None:
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, (0o777 if directory else 0o666) & ~umask)


class OutputSet:
    """Staged outputs of one run into ``out_dir``.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> with OutputSet(out) as staged:
    ...     _ = (staged.folder / "a.txt").write_text("done")
    >>> [p.name for p in out.iterdir()], [p.name for p in staged.committed]
    (['a.txt'], ['a.txt'])
    """

    def __init__(self, out_dir: str | Path, inputs=()):
        self.out = Path(out_dir)
        self.inputs = [Path(p) for p in inputs if p is not None]
        self.folder: Path | None = None
        self.committed: list[Path] = []

    def __enter__(self) -> "OutputSet":
        if self.out.exists() and not self.out.is_dir():
            raise CaseError(f"--out {self.out}: exists and is not a folder")
        interrupts.outputs["committed"] = self.committed  # what an interrupt message reports
        self.created = [p for p in (self.out, *self.out.parents) if not p.exists()]
        try:
            self.out.mkdir(parents=True, exist_ok=True)
            self.folder = Path(tempfile.mkdtemp(prefix=".compare-", dir=self.out))
        except OSError as exc:
            raise CaseError(f"--out {self.out}: cannot write there ({exc.strerror or exc})") from None
        return self

    def __exit__(self, kind, value, traceback) -> None:
        try:
            if kind is None:
                self._commit()
        except OSError as exc:  # a move of the commit: nothing left the staging folder, or some did
            error = write_error(self.out, exc, self._what_is_left())
            if error is None:
                raise
            raise error from None
        finally:
            self._clean_up()
        if isinstance(value, OSError):  # a file of the run failed to write in the staging folder
            error = write_error(self.out, value, self._what_is_left())
            if error is not None:
                raise error from None

    def _what_is_left(self) -> str:
        if not self.committed:
            return "nothing of this run was written (the folder is as it was)"
        return f"{len(self.committed)} outputs of this run were moved in before the failure"

    def _clean_up(self) -> None:
        if self.folder is not None:
            shutil.rmtree(self.folder, ignore_errors=True)
        if not self.committed:  # nothing landed: remove the folders this run created
            for folder in self.created:
                try:
                    folder.rmdir()
                except OSError:
                    break

    def _commit(self) -> None:
        entries = sorted(self.folder.iterdir())
        for entry in entries:  # everything that could stop the commit is checked before it starts
            target = self.out / entry.name
            for source in self.inputs:
                if _same(target, source) or (entry.is_dir() and _inside(source, target)):
                    raise CaseError(f"--out {self.out}: {entry.name} would replace the input {source}; "
                                    "write the outputs to another folder")
            if target.exists() and not target.is_symlink() and target.is_dir() != entry.is_dir():
                what = "a folder" if target.is_dir() else "a file"
                raise CaseError(f"--out {self.out}: {entry.name} exists there as {what}; move it away or write "
                                "the outputs to another folder")
        with interrupts.deferred(), _locked(self.out):
            for entry in entries:
                target = self.out / entry.name
                _usual_mode(entry, entry.is_dir())
                if entry.is_dir():
                    self._replace_folder(entry, target)
                else:
                    os.replace(entry, target)
                self.committed.append(target)

    def _replace_folder(self, entry: Path, target: Path) -> None:
        """Swap a staged folder in: the old one is renamed aside first, then removed."""
        old = None
        if target.exists() or target.is_symlink():
            old = Path(tempfile.mkdtemp(prefix=".compare-old-", dir=self.out)) / target.name
            os.replace(target, old)
        os.replace(entry, target)
        if old is not None:
            shutil.rmtree(old.parent, ignore_errors=True)


def _same(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _inside(path: Path, folder: Path) -> bool:
    try:
        return folder.exists() and Path(path).resolve().is_relative_to(folder.resolve())
    except OSError:
        return False


class _locked:
    """An exclusive flock on a folder (where the platform has fcntl)."""

    def __init__(self, folder: Path):
        self.folder, self.fd = folder, None

    def __enter__(self):
        try:
            import fcntl

            self.fd = os.open(self.folder, os.O_RDONLY)
            fcntl.flock(self.fd, fcntl.LOCK_EX)
        except (ImportError, OSError):
            if self.fd is not None:
                os.close(self.fd)
            self.fd = None
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)  # closing releases the lock
