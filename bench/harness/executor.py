"""The one way the bench runs tasks in parallel: on a Dask (``dask.distributed``) cluster.

``dask_client(scheduler=None, workers=N)`` starts an embedded ``LocalCluster`` of N worker
processes, one thread each (the default, on one machine), or connects to a running
scheduler (``dask scheduler`` / ``dask worker ADDRESS`` on other machines). ``run_unordered``
submits one task per item and yields each item's outcome as it finishes: its result, or the
one-line error it raised. A worker that dies mid-task (killed, out of memory, a lost
machine) is Dask's business: the scheduler reruns its tasks on the other workers, and a task
that kills ``distributed.scheduler.allowed-failures`` + 1 workers (3 + 1 by default) comes
back as a ``KilledWorker`` error outcome, so one bad task never stops the run.

    with dask_client(workers=2) as client:
        for out in run_unordered(client, evaluate, paths, settings):
            print(out.item, out.error or out.result)

``parallel_map`` is the same with the client managed for the caller.
"""

from __future__ import annotations

import logging
import signal
import threading
from collections.abc import Callable, Generator, Hashable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from disk_cover.errors import ParameterError

__all__ = [
    "in_child",
    "Outcome",
    "dask_client",
    "dask_setup",
    "one_line",
    "parallel_map",
    "run_unordered",
    "sigint_flag",
]

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class Outcome(Generic[T, R]):
    """One finished task: ``result`` when it returned, else ``error`` (one line)."""

    item: T
    result: R | None
    error: str | None

    @property
    def ok(self) -> bool:
        return self.error is None


def one_line(exc: BaseException) -> str:
    """``Type: message`` on one line."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


@contextmanager
def dask_client(scheduler: str | None = None, workers: int = 1) -> Iterator[Any]:
    """A ``distributed.Client``: on the running scheduler at ``scheduler`` (an address such
    as ``tcp://10.0.0.5:8786``), else on a new LocalCluster of ``workers`` processes with one
    thread each and no dashboard. Closed (and the cluster shut down) on leaving."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise ParameterError(
                "--scheduler", scheduler, f"cannot connect ({one_line(exc)})"
            ) from None
        with client:
            yield client
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError("workers", workers, "must be an integer >= 1")
    cluster = LocalCluster(
        n_workers=workers,
        processes=True,
        threads_per_worker=1,
        dashboard_address=None,
        silence_logs=logging.ERROR,
        preload=["bench.harness.executor"],  # dask_setup below, in each worker process
    )
    with cluster, Client(cluster) as client:
        yield client


def dask_setup(worker: Any) -> None:
    """Dask's preload hook, run in each local worker process as it starts: ignore SIGINT.
    A Ctrl-C in the terminal reaches the whole process group; the sweep (the client) is the
    one to handle it and shut the cluster down, instead of every worker printing a
    traceback."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _outcome(fut: Any, item: T) -> Outcome[T, Any]:
    """A finished future as an Outcome (its result, or its error in one line), released."""
    if fut.status == "finished":
        out: Outcome[T, Any] = Outcome(item, fut.result(), None)
    else:
        exc = fut.exception()
        out = Outcome(item, None, one_line(exc) if exc is not None else fut.status)
    fut.release()
    return out


POLL_S = 0.25
"""How often the wait for finished tasks looks at the Ctrl-C flag (seconds)."""


@contextmanager
def sigint_flag() -> Iterator[threading.Event]:
    """While inside: Ctrl-C (SIGINT) only sets the returned flag, and ``run_unordered`` turns
    it into a KeyboardInterrupt in the caller's loop. A KeyboardInterrupt raised at a random
    point inside the Dask client's own code can be swallowed there (the run then went on to
    the end); this way it never is. Outside the main thread, a plain event (no handler)."""
    flag = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return
    previous = signal.signal(signal.SIGINT, lambda *_: flag.set())
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)


def run_unordered(
    client: Any,
    fn: Callable[..., R],
    items: Iterable[T],
    *args: Any,
    keys: Callable[[T], Hashable] | None = None,
) -> Generator[Outcome[T, R], None, None]:
    """Submit ``fn(item, *args)`` for each item; yield each Outcome as it finishes (tasks
    that finish together in submission order).

    ``keys(item)`` names a task for the scheduler (the same key is never computed twice at
    once); by default Dask makes a fresh one per call. Ctrl-C raises KeyboardInterrupt here
    (see :func:`sigint_flag`); leaving the loop early (an exception, Ctrl-C, ``break``)
    cancels the tasks not yet finished.
    """
    from distributed import wait

    futures: dict[Any, tuple[int, T]] = {}
    for i, item in enumerate(items):
        kw = {"key": str(keys(item))} if keys is not None else {}
        futures[client.submit(fn, item, *args, pure=False, **kw)] = (i, item)
    pending = set(futures)
    with sigint_flag() as stop:
        try:
            while pending:
                if stop.is_set():
                    raise KeyboardInterrupt
                try:
                    done, _ = wait(list(pending), timeout=POLL_S, return_when="FIRST_COMPLETED")
                except TimeoutError:
                    continue
                for fut in sorted(done, key=lambda f: futures[f][0]):
                    pending.discard(fut)
                    yield _outcome(fut, futures[fut][1])
        finally:
            if pending:
                client.cancel(list(pending))


def parallel_map(
    fn: Callable[..., R],
    items: Sequence[T],
    *args: Any,
    workers: int = 1,
    scheduler: str | None = None,
) -> Iterator[Outcome[T, R]]:
    """``run_unordered`` on a client of its own (``dask_client(scheduler, workers)``)."""
    with dask_client(scheduler, workers) as client:
        yield from run_unordered(client, fn, items, *args)


def _child_call(queue: Any, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
    queue.put(fn(*args))


def in_child(fn: Callable[..., Any], *args: Any) -> Any:
    """``fn(*args)`` in a fresh spawned process, so that a measurement has its own peak
    memory and no state of this one (``fn`` and its result must pickle)."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=_child_call, args=(queue, fn, args))
    proc.start()
    out = queue.get()
    proc.join()
    return out
