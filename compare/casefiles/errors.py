"""Errors a user can cause from a case file; the CLI turns them into one line and exit code 2."""
from __future__ import annotations


class CaseError(ValueError):
    """A case file that cannot be read or holds a bad value; the message names the key path.

    Attributes
    ----------
    path : str or None
        The key path the error is about (``robot.bars.E``), for the loader to add
        ``file:line:column``.
    at_key : bool
        The position of the key itself (an unknown key) rather than of its value.
    """

    def __init__(self, message: str, path: str | None = None, at_key: bool = False):
        super().__init__(message)
        self.path, self.at_key = path, at_key


class ClusterError(RuntimeError):
    """A design study's Dask cluster cannot finish it: no scheduler at the address, a lost
    scheduler, no worker for too long, a task that kills its workers.  The CLI prints it as one
    line (with the rows kept) and exits 2."""
