"""The study's side of a Dask cluster, bounded in time: reaching a scheduler, watching the tasks,
and every way a cluster can fail turned into one :class:`~compare.casefiles.errors.ClusterError`.

The times (docs/design-studies.md, "When the cluster fails"):

- a ``--scheduler`` address is probed first, on a plain socket: the TCP connection within
  ``CONNECT_S``, then the scheduler's greeting (a Dask scheduler speaks first: the size of its
  handshake message) within ``GREETING_S``.  Something that answers otherwise (an HTTP server,
  any other service) or not at all is refused by that probe, before Dask reads a byte from it;
- the results are gathered in one place (:func:`gather`), polled every ``POLL_S``: a task that
  failed (a worker killed while running it ``distributed.scheduler.allowed-failures`` times:
  ``KilledWorker``), a cancelled one (the scheduler lost) or a scheduler that does not answer a
  question within ``QUERY_S`` stops the study at once;
- no worker, and so no design finished, for ``no_workers_s`` seconds (the case's
  ``execution.no_workers_timeout_s``, default 60 s) stops it too.
"""
from __future__ import annotations

import socket
import struct
import time

from compare.casefiles.errors import ClusterError

CONNECT_S = 5.0
GREETING_S = 5.0
POLL_S = 0.5
QUERY_S = 5.0
CLOSE_S = 5.0
SHOWN = 80


def shown(address: str) -> str:
    """An address as messages print it: at most ``SHOWN`` characters.

    >>> shown("tcp://10.0.0.5:8786")
    'tcp://10.0.0.5:8786'
    >>> shown("tcp://" + "a" * 5000)[-30:]
    'aaaaaa... (5006 characters)'
    """
    address = str(address)
    return address if len(address) <= SHOWN else f"{address[:SHOWN - 20]}... ({len(address)} characters)"


def _host_port(address: str) -> tuple[str, str, int]:
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location, default_port=8786)
    except (ValueError, TypeError) as exc:
        raise ClusterError(f"--scheduler {shown(address)}: not an address such as tcp://HOST:8786 "
                           f"({str(exc)[:80]})") from None
    return scheme, host, int(port)


def probe(address: str) -> None:
    """Refuse an address where no Dask scheduler answers, within ``connect_s + greeting_s``.

    A scheduler writes its handshake first on every new connection (distributed.comm.core:
    ``Listener.on_connection``), framed as a uint64 total size, then a uint64 count of frames
    and their sizes (distributed.comm.tcp).  The probe reads those 16 bytes without sending
    any and checks that they are a plausible handshake: a few frames, under 1 MB.
    """
    connect_s, greeting_s = CONNECT_S, GREETING_S
    scheme, host, port = _host_port(address)
    if scheme != "tcp":
        return  # tls://, ws://, inproc://: Dask's own connect (bounded by the Client's timeout)
    where = f"--scheduler {shown(address)}"
    try:
        sock = socket.create_connection((host, port), timeout=connect_s)
    except socket.timeout:
        raise ClusterError(f"{where}: no TCP connection within {connect_s:g} s") from None
    except OSError as exc:
        raise ClusterError(f"{where}: cannot reach a Dask scheduler there ({exc.strerror or exc})") from None
    except ValueError as exc:  # UnicodeError: a host name no resolver takes (a label over 63 characters, ...)
        raise ClusterError(f"{where}: not a host name ({_one_line(exc)})") from None
    with sock:
        sock.settimeout(greeting_s)
        data = b""
        deadline = time.monotonic() + greeting_s
        try:
            while len(data) < 16 and time.monotonic() < deadline:
                chunk = sock.recv(16 - len(data))
                if not chunk:
                    break
                data += chunk
        except socket.timeout:
            pass
        except OSError as exc:
            raise ClusterError(f"{where}: the connection failed ({exc.strerror or exc})") from None
    if not data:
        raise ClusterError(f"{where}: accepts connections but sends nothing within {greeting_s:g} s (a Dask "
                           "scheduler greets first; an HTTP server, such as its dashboard, waits for a request): not "
                           "a Dask scheduler, or one that hangs")
    total, frames = struct.unpack("<QQ", data) if len(data) == 16 else (0, 0)
    if not (16 <= total <= 2 ** 20 and 1 <= frames <= 64):
        text = data[:16].decode("ascii", errors="replace").split("\r")[0].split("\n")[0]
        raise ClusterError(f"{where}: answers, but not as a Dask scheduler (it sent {text!r}); the scheduler's "
                           "address is the tcp:// one it prints, port 8786 by default, not its dashboard")


def connect(address: str, timeout_s: float = 10.0):
    """A :class:`distributed.Client` of the scheduler at ``address``, after :func:`probe`."""
    from distributed import Client

    probe(address)
    try:
        return Client(address, timeout=f"{timeout_s}s")
    except Exception as exc:  # noqa: BLE001 -- whatever Dask raises on connecting is the same answer
        raise ClusterError(f"--scheduler {shown(address)}: cannot connect to a Dask scheduler there "
                           f"({_one_line(exc)})") from None


def worker_count(client, what: str) -> int:
    """The workers the scheduler knows now (a question answered within ``QUERY_S``, or the
    scheduler is taken as lost)."""
    try:
        info = client.sync(client.scheduler.identity, n_workers=-1, callback_timeout=QUERY_S)
        return len(info.get("workers", {}))
    except Exception as exc:  # noqa: BLE001 -- a lost scheduler raises any of OSError, TimeoutError, CommClosed...
        raise ClusterError(f"lost the Dask scheduler ({what}): it did not answer within {QUERY_S:g} s "
                           f"({_one_line(exc)})") from None


def gather(client, futures: list, on_result, what: str, no_workers_s: float) -> None:
    """Call ``on_result(value)`` for each future's value as it finishes, here, in this process;
    stop with :class:`ClusterError` when the cluster cannot finish them (see the module)."""
    from distributed import CancelledError, wait

    pending = list(futures)
    idle_since = None
    while pending:
        try:
            with client.as_current():
                done, _ = wait(pending, timeout=POLL_S, return_when="FIRST_COMPLETED")
        except TimeoutError:
            done = set()
        except CancelledError:  # FuturesCancelledError: the client lost its connection and gave the tasks up
            raise ClusterError(f"lost the Dask scheduler ({what}): the connection broke and its tasks were "
                               "cancelled") from None
        except Exception as exc:  # noqa: BLE001 -- CommClosedError, OSError, ...: the scheduler is gone
            raise ClusterError(f"lost the Dask scheduler ({what}): {_one_line(exc)}") from None
        arrived = [f for f in pending if f in done]
        for future in arrived:
            value = _value(future, what)
            if value is _NOT_YET:  # its worker died after it finished: the scheduler computes it again
                continue
            on_result(value)
            future.release()
            pending.remove(future)
            idle_since = None
        if arrived:
            continue
        if client.status not in ("running", "newly-created"):
            raise ClusterError(f"lost the Dask scheduler ({what}): the client is {client.status}")
        if worker_count(client, what) > 0:
            idle_since = None
            continue
        idle_since = idle_since if idle_since is not None else time.monotonic()
        if time.monotonic() - idle_since >= no_workers_s:
            raise ClusterError(f"no Dask worker for {no_workers_s:g} s ({what}): every worker is gone (killed, out "
                               "of memory, or none joined); execution.no_workers_timeout_s sets the wait")


_NOT_YET = object()


def _value(future, what: str):
    """A finished future's value, ``_NOT_YET`` where it cannot be fetched within ``QUERY_S``,
    or the one line that says why there is none."""
    from distributed import CancelledError
    from distributed.scheduler import KilledWorker

    try:
        return future.result(timeout=QUERY_S)
    except TimeoutError:
        return _NOT_YET
    except KilledWorker:
        raise ClusterError(f"a task of the study killed the workers that ran it, one after the other ({what}; "
                           "Dask gave up on it, distributed.scheduler.allowed-failures): out of memory? see the "
                           "workers' logs") from None
    except CancelledError:
        raise ClusterError(f"lost the Dask scheduler ({what}): its tasks were cancelled") from None
    except OSError as exc:  # CommClosedError: the connection broke while the result came back
        raise ClusterError(f"lost the Dask scheduler ({what}): {_one_line(exc)}") from None
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 -- the task itself catches every error of a design
        raise ClusterError(f"a task of the study failed on the cluster ({what}): {_one_line(exc)}") from None


def _one_line(exc: BaseException) -> str:
    """An exception as at most 120 characters of one line."""
    return " ".join(f"{type(exc).__name__}: {exc}".split())[:120]


class quiet_logs:
    """Dask's and asyncio's loggers at CRITICAL inside the block: a cluster that fails says so in
    one line (the study's), not in the reconnection notes and tracebacks Dask logs meanwhile."""

    NAMES = ("distributed", "asyncio", "tornado")

    def __enter__(self):
        import logging

        names = [n for n in logging.root.manager.loggerDict if n.split(".")[0] in self.NAMES]
        self.levels = {name: logging.getLogger(name).level for name in {*self.NAMES, *names}}
        for name in self.levels:  # the children too: Dask gives distributed.client a level of its own
            logging.getLogger(name).setLevel(logging.CRITICAL)
        return self

    def __exit__(self, *exc):
        import logging

        for name, level in self.levels.items():
            logging.getLogger(name).setLevel(level)


def close(client, cluster) -> None:
    """Close the client and the local cluster, each within ``CLOSE_S`` (a lost scheduler is not
    waited for)."""
    for thing in (client, cluster):
        if thing is None:
            continue
        try:
            thing.close(timeout=CLOSE_S)
        except Exception:  # noqa: BLE001 -- closing a cluster that lost workers may complain; it is closed
            pass
