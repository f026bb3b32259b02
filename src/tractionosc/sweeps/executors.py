"""Where the cases run: local processes (the default, no extra) or a Dask cluster.

* ``processes`` — a ``ProcessPoolExecutor`` of ``workers`` processes (forked where the platform allows, so
  that they inherit the compiled models of the parent).
* ``local`` — a Dask ``LocalCluster`` of ``workers`` single-threaded worker processes (the ``dist`` extra).
* ``tcp://HOST:PORT`` — the scheduler of an existing Dask cluster (``dask scheduler`` / ``dask worker``):
  the way a study outgrows one machine. The workers need tractionosc installed; they read nothing from this
  machine but the study itself, which travels with each task.

Each yields ``(index, row)`` as cases finish, in any order. A row depends only on the study and the case
number (every case an independent, deterministic run), so the table is the same whatever the executor and
the number of workers. A Dask worker that dies (killed, out of memory) loses only its running cases, which the
scheduler gives to another worker (Dask's ``allowed-failures``, default 3 per task); a case cancelled because
the study scattered to the workers died with one is submitted again (up to ``MAX_ATTEMPTS`` times), the study
scattered anew.
"""

from __future__ import annotations

import multiprocessing as mp
import re
import socket
import struct
import time
import uuid
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any, Iterable, Iterator

from ..errors import UserInputError
from ..processes import end_with_parent
from .study import Study, evaluate_case, warm_up

SCHEDULERS = ("processes", "local", "tcp://HOST:PORT")
MAX_ATTEMPTS = 4  # submissions of one case to Dask after its inputs were lost with a worker


#: ``tcp://HOST:PORT``: a host name or IPv4 address, or an IPv6 address in brackets, and a numeric port — nothing
#: else (no path, no query, no spaces or shell text).
_ADDRESS = re.compile(r"tcp://(?P<host>[A-Za-z0-9](?:[A-Za-z0-9.-]{0,252})|\[[0-9A-Fa-f:.]{2,45}\]):(?P<port>[0-9]{1,5})")
#: Seconds a scheduler has to answer the connection with its handshake.
CONNECT_TIMEOUT = 5.0
#: The largest handshake a scheduler sends (a few hundred bytes; garbage read as a length is refused).
MAX_HANDSHAKE = 1 << 20


def check_scheduler(name: str) -> str:
    """The scheduler name, checked: ``processes``, ``local`` or a ``tcp://HOST:PORT`` address (port 1–65535)."""
    if name in ("processes", "local"):
        return name
    m = _ADDRESS.fullmatch(name) if isinstance(name, str) else None
    if m and 1 <= int(m.group("port")) <= 65535:
        return name
    raise UserInputError(f"unknown scheduler {name[:80]!r}" if not name.startswith("tcp://") else
                         f"not an address: {name[:80]!r}", field="--scheduler", allowed=", ".join(SCHEDULERS) +
                         " (a host name or IP address and a port 1-65535)")


def _read_exactly(sock: socket.socket, n: int, deadline: float) -> bytes:
    data = b""
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError
        sock.settimeout(left)
        chunk = sock.recv(min(n - len(data), 65536))
        if not chunk:
            raise ConnectionError("closed")
        data += chunk
    return data


def probe_scheduler(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Refuse a ``tcp://`` peer that is not a Dask scheduler before Dask talks to it.

    A Dask server writes its handshake first, framed by an 8-byte little-endian length (``distributed.comm.tcp``):
    a peer that accepts and never writes would hang the client, and one that writes anything else (an HTTP
    server, garbage) has its first bytes read as a length — 450 PiB, allocated. Here: an answer within
    ``timeout``, a length of at most :data:`MAX_HANDSHAKE`, and a handshake that names its pickle protocol."""
    m = _ADDRESS.fullmatch(check_scheduler(address))
    host, port = m.group("host").strip("[]"), int(m.group("port"))
    deadline = time.monotonic() + timeout
    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            (n,) = struct.unpack("<Q", _read_exactly(sock, 8, deadline))
            if not 0 < n <= MAX_HANDSHAKE or b"pickle-protocol" not in _read_exactly(sock, n, deadline):
                raise UserInputError(f"{address} answers, but not as a Dask scheduler", field="--scheduler",
                                     allowed="a running Dask scheduler's tcp://HOST:PORT")
    except TimeoutError:
        raise UserInputError(f"{address} did not answer as a Dask scheduler within {timeout:g} s",
                             field="--scheduler", allowed="a running Dask scheduler's tcp://HOST:PORT") from None
    except OSError as exc:
        raise UserInputError(f"cannot reach the Dask scheduler at {address} ({exc.strerror or type(exc).__name__})",
                             field="--scheduler", allowed="a running Dask scheduler's tcp://HOST:PORT") from None


def run_cases(study: Study, indices: Iterable[int], *, scheduler: str = "processes",
              workers: int = 2) -> Iterator[tuple[int, dict[str, Any]]]:
    """Evaluate ``indices`` of ``study`` on ``scheduler``; yield ``(index, row)`` as each finishes."""
    todo = list(indices)
    if not todo:
        return
    if scheduler == "processes":
        yield from _processes(study, todo, workers)
    else:
        yield from _dask(study, todo, scheduler, workers)


def _processes(study: Study, todo: list[int], workers: int) -> Iterator[tuple[int, dict[str, Any]]]:
    if workers <= 1 or len(todo) == 1:
        for i in todo:
            yield i, evaluate_case(study, i)
        return
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    if ctx.get_start_method() == "fork":
        warm_up(study)
    with ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=ctx, initializer=end_with_parent) as pool:
        pending = {pool.submit(evaluate_case, study, i): i for i in todo}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in finished:
                yield pending.pop(fut), fut.result()


def dask_client(scheduler: str, workers: int):
    """A ``distributed.Client``: a new ``LocalCluster`` (``local``) or one connected to ``tcp://…``."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UserInputError("the Dask schedulers need the dist extra: pip install 'tractionosc[dist]'",
                             field="--scheduler") from None
    if scheduler == "local":
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
        return Client(cluster), cluster
    probe_scheduler(scheduler)
    try:
        return Client(scheduler, timeout="10s"), None
    except (OSError, TimeoutError) as exc:
        raise UserInputError(f"cannot reach the Dask scheduler at {scheduler} ({type(exc).__name__})",
                             field="--scheduler", allowed="a running scheduler's tcp://HOST:PORT") from None


def _dask(study: Study, todo: list[int], scheduler: str, workers: int) -> Iterator[tuple[int, dict[str, Any]]]:
    from distributed import as_completed
    from distributed.client import FutureCancelledError

    client, cluster = dask_client(scheduler, workers)
    try:
        run = uuid.uuid4().hex[:12]  # keys unique to this run: a shared cluster may hold another study's cases
        attempts = dict.fromkeys(todo, 0)
        scattered = client.scatter(study, broadcast=True)

        def submit(i: int):
            attempts[i] += 1
            return client.submit(evaluate_case, scattered, i, key=f"tractionosc-{run}-case-{i}-{attempts[i]}")

        futures = {submit(i): i for i in todo}
        finished = as_completed(futures)
        for fut in finished:
            i = futures.pop(fut)
            try:
                row = fut.result()
            except FutureCancelledError:
                # A dying worker can take the scattered study with it (seen with two replicas: Dask reports the
                # data "can't be recovered" and cancels every case that needs it, even finished ones it would
                # have to recompute). The case is deterministic, so it is simply submitted again.
                if attempts[i] >= MAX_ATTEMPTS:
                    raise
                if scattered.status != "finished":
                    scattered = client.scatter(study, broadcast=True)
                again = submit(i)
                futures[again] = i
                finished.add(again)
                continue
            fut.release()  # a stored row needs no recomputation if its worker dies later
            yield i, row
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
