"""One interface for evaluating tasks here, in a local process pool, or on a Dask cluster.

``executor.map_unordered(fn, tasks)`` yields ``(task, result)`` pairs as tasks finish, in any
order. A task the machinery itself lost (a worker process that died and could not be replaced,
a Dask task that exhausted its retries) comes back as ``(task, TaskLost(error))`` so the caller
can leave it for a resumed run instead of recording a physics failure.

- ``InProcessExecutor``: sequential, in this process (debugging, tiny runs).
- ``LocalPoolExecutor``: ``concurrent.futures`` over N local processes (the default). Workers
  ignore Ctrl-C so an interrupt reaches only the parent, which cancels what has not started.
- ``DaskExecutor``: a ``dask.distributed`` cluster, given by scheduler address
  (``tcp://host:port``), by a number of local workers (a ``LocalCluster`` is started and closed
  here), or by an existing ``Client``. Dask is the engine when one machine is not enough; when
  a worker dies its tasks are rescheduled on the others, tasks that raise are retried
  (``retries``), and results stream back through ``as_completed``.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing as mp
import os
import signal
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator

from ..errors import InputError, Problem


@dataclass(frozen=True)
class TaskLost:
    """A task the executor could not complete (not a physics failure)."""

    error: str


class InProcessExecutor:
    name = "in-process"
    workers = 1

    def __enter__(self) -> "InProcessExecutor":
        return self

    def __exit__(self, *exc: Any) -> None:
        pass

    def describe(self) -> dict[str, Any]:
        return {"kind": self.name, "workers": 1}

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator[tuple[Any, Any]]:
        for t in tasks:
            yield t, fn(t)


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalPoolExecutor:
    """``workers`` local processes (default: the CPU count)."""

    name = "process-pool"

    def __init__(self, workers: int | None = None):
        n = workers if workers is not None else (os.cpu_count() or 1)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InputError(Problem("workers", workers, "must be an integer >= 1"))
        self.workers = n
        self._pool: cf.ProcessPoolExecutor | None = None

    def __enter__(self) -> "LocalPoolExecutor":
        method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        # fork is avoided: the parent may hold threads (torch, dask) that fork would copy mid-lock
        self._pool = cf.ProcessPoolExecutor(self.workers, mp_context=mp.get_context(method),
                                            initializer=_ignore_sigint)
        return self

    def __exit__(self, exc_type: Any, *exc: Any) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=exc_type is None, cancel_futures=True)
            self._pool = None

    def describe(self) -> dict[str, Any]:
        return {"kind": self.name, "workers": self.workers}

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator[tuple[Any, Any]]:
        if self._pool is None:  # a programming error, not a user's: say how to use it
            raise RuntimeError("LocalPoolExecutor.map_unordered needs the executor opened as a context manager "
                               "('with LocalPoolExecutor(n) as ex: ...')")
        pending: dict[cf.Future, Any] = {}
        queue = iter(tasks)
        window = 4 * self.workers  # bounded in-flight work keeps memory flat on big runs
        try:
            for t in queue:
                pending[self._pool.submit(fn, t)] = t
                if len(pending) >= window:
                    break
            while pending:
                done, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    t = pending.pop(fut)
                    try:
                        yield t, fut.result()
                    except cf.process.BrokenProcessPool as err:
                        yield t, TaskLost(f"BrokenProcessPool: {err}")
                    nxt = next(queue, None)
                    if nxt is not None:
                        try:
                            pending[self._pool.submit(fn, nxt)] = nxt
                        except cf.process.BrokenProcessPool as err:
                            yield nxt, TaskLost(f"BrokenProcessPool: {err}")
                            for rest in queue:
                                yield rest, TaskLost(f"BrokenProcessPool: {err}")
        finally:
            for fut in pending:
                fut.cancel()


class DaskExecutor:
    """Tasks on a Dask distributed cluster.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler, ``tcp://host:port``.
    local_workers : int, optional
        Start a ``LocalCluster`` with this many single-threaded worker processes.
    client : distributed.Client, optional
        An existing client (not closed here).
    retries : int
        Times a task that raised is retried before it is reported lost.
    """

    name = "dask"

    def __init__(self, scheduler: str | None = None, local_workers: int | None = None, client: Any = None,
                 retries: int = 3):
        given = [x is not None for x in (scheduler, local_workers, client)]
        if sum(given) != 1:
            raise InputError(Problem("executor", "dask", "needs exactly one of a scheduler address, "
                                     "a number of local workers or a client"))
        if scheduler is not None and not str(scheduler).startswith(("tcp://", "tls://", "inproc://", "ws://")):
            raise InputError(Problem("scheduler", scheduler, "must be an address like tcp://host:8786"))
        if local_workers is not None and (isinstance(local_workers, bool) or not isinstance(local_workers, int)
                                          or local_workers < 1):
            raise InputError(Problem("dask_local", local_workers, "must be an integer >= 1"))
        self.scheduler, self.local_workers, self.retries = scheduler, local_workers, retries
        self.client, self._own, self._cluster = client, client is None, None

    def __enter__(self) -> "DaskExecutor":
        from dask.distributed import Client, LocalCluster
        if self.client is None:
            if self.local_workers is not None:
                self._cluster = LocalCluster(n_workers=self.local_workers, threads_per_worker=1, processes=True,
                                             dashboard_address=None)
                self.client = Client(self._cluster)
            else:
                try:
                    self.client = Client(self.scheduler, timeout="20s")
                except OSError as err:
                    raise InputError(Problem("scheduler", self.scheduler, f"could not be reached ({err})")) from None
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._own and self.client is not None:
            self.client.close()
            if self._cluster is not None:
                self._cluster.close()
            self.client = self._cluster = None

    @property
    def workers(self) -> int:
        return len(self.client.scheduler_info().get("workers", {})) if self.client is not None else 0

    def describe(self) -> dict[str, Any]:
        where = self.scheduler or (f"LocalCluster({self.local_workers})" if self.local_workers else "client")
        return {"kind": self.name, "scheduler": where, "workers": self.workers, "retries": self.retries}

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator[tuple[Any, Any]]:
        from dask.distributed import as_completed
        tasks = list(tasks)
        if not tasks:
            return
        futures = self.client.map(fn, tasks, retries=self.retries, pure=False)
        owner = {f.key: t for f, t in zip(futures, tasks)}
        try:
            for fut in as_completed(futures):
                t = owner[fut.key]
                try:
                    yield t, fut.result()
                except Exception as err:  # KilledWorker, exhausted retries, lost connection
                    yield t, TaskLost(f"{type(err).__name__}: {err}")
                fut.release()
        finally:
            self.client.cancel([f for f in futures if not f.done()])
