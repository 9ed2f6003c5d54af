"""``python -m compare CASE.yaml``: run a case and print its report.

Only the standard library is imported here; everything heavy (numpy, scipy, the models) is
imported inside :func:`main`, after SIGINT and SIGTERM are routed to a clean stop, so Ctrl-C at
any moment -- during the imports too -- ends with exit code 130 (143 for SIGTERM) and one line.
"""
from __future__ import annotations

import sys
from typing import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 1 ``--check`` failed, 2 bad input, 130/143
    interrupted, 141 standard output closed by its reader)."""
    from . import interrupts

    interrupts.install()
    try:
        from .cli import run

        return run(argv)
    except KeyboardInterrupt:
        return interrupts.report_stop()


if __name__ == "__main__":
    sys.exit(main())
