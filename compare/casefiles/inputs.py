"""Reading the files a case names: regular files only, capped in size, UTF-8, never echoed.

A FIFO would block ``open``, ``/dev/zero`` would fill the memory, ``/dev/urandom`` would never
end: the file is opened without blocking and refused unless it is a regular file, and no more
than ``cap`` bytes are ever read.
"""
from __future__ import annotations

import os
import stat
from pathlib import Path

from compare.casefiles.errors import CaseError

_KINDS = {stat.S_IFDIR: "a folder", stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device",
          stat.S_IFIFO: "a FIFO (named pipe)", stat.S_IFSOCK: "a socket"}


def read_text(path: str | Path, cap: int, what: str, limit: str) -> str:
    """The UTF-8 text of a regular file of at most ``cap`` bytes (a UTF-8 BOM is dropped).

    Raises :class:`CaseError` naming the file: missing, unreadable, not a regular file, too
    large (with the ``--limit`` that lifts the cap), or not UTF-8 (with the byte offset).
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise CaseError(f"{path}: no such {what}") from None
    except IsADirectoryError:
        raise CaseError(f"{path}: is a folder, not a {what}") from None
    except OSError as exc:
        raise CaseError(f"{path}: cannot open the {what} ({exc.strerror or exc})") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = _KINDS.get(stat.S_IFMT(info.st_mode), "not a regular file")
            raise CaseError(f"{path}: is {kind}; a {what} must be a regular file")
        if info.st_size > cap:
            raise CaseError(f"{path}: the {what} is {info.st_size:,} bytes, above the limit of {cap:,} "
                            f"({limit}; --limit {limit}=N to raise it)")
        os.set_blocking(fd, True)
        chunks, size = [], 0
        while size <= cap:
            chunk = os.read(fd, min(1 << 20, cap + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > cap:
            raise CaseError(f"{path}: the {what} grew beyond the limit of {cap:,} bytes while being read")
    except OSError as exc:
        raise CaseError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise CaseError(f"{path}:{line}: the {what} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                        f"{exc.start})") from None
