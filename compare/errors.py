"""Errors a user can cause from a case file; the CLI turns them into one line and exit code 2."""


class CaseError(ValueError):
    """A case file that cannot be read or holds a bad value; the message names the key path."""
