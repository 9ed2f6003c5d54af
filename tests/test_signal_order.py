"""The first signal to arrive decides the exit code, whatever order CPython runs the handlers in.

Two signals that arrive before the interpreter runs any Python-level handler are handled by
signal number (CPython's ``_PyErr_CheckSignals`` walks 1..NSIG: SIGINT before SIGTERM), so the
handler cannot learn the order from its own calls; CPython's C-level handler writes each signal
number to the wakeup fd the moment it arrives (``signal.set_wakeup_fd``), which keeps the order.
"""
import os
import signal

import pytest

from compare.outputs import interrupts


@pytest.fixture
def installed():
    previous = interrupts.install()
    try:
        yield
    finally:
        interrupts.restore(previous)


def test_sigterm_then_sigint_both_pending_is_a_sigterm_stop(installed):
    """SIGTERM arrived first (the wakeup pipe says 15, 2); CPython runs the SIGINT handler first:
    the stop is SIGTERM's, exit 143, and the handler still raises once."""
    os.write(interrupts._wakeup["write"], bytes([signal.SIGTERM, signal.SIGINT]))
    with pytest.raises(KeyboardInterrupt):
        interrupts._handler(signal.SIGINT, None)
    interrupts._handler(signal.SIGTERM, None)  # the second handler only records
    assert interrupts.first_signal() == signal.SIGTERM
    assert interrupts.report_stop() == 143


def test_without_the_pipe_the_handler_order_decides(installed):
    """Nothing in the pipe (another library took the wakeup fd): the first handler call decides."""
    with pytest.raises(KeyboardInterrupt):
        interrupts._handler(signal.SIGINT, None)
    interrupts._handler(signal.SIGTERM, None)
    assert interrupts.first_signal() == signal.SIGINT


def test_restore_gives_the_wakeup_fd_back(installed):
    """After restore() the process has no wakeup fd of ours left open."""
    fd = interrupts._wakeup["write"]
    assert fd is not None and signal.set_wakeup_fd(fd) == fd  # ours is the one set
    interrupts.restore({})
    assert interrupts._wakeup["write"] is None
    assert signal.set_wakeup_fd(-1) == -1
