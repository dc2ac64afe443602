"""One interface for evaluating tasks here, in a local process pool, or on a Dask cluster.

``executor.map_unordered(fn, tasks)`` yields ``(task, result)`` pairs as tasks finish, in any
order. A task the machinery itself lost (a worker process that died and could not be replaced,
a Dask task that exhausted its retries) comes back as ``(task, TaskLost(error))`` so the caller
can leave it for a resumed run instead of recording a physics failure.

- ``InProcessExecutor``: sequential, in this process (debugging, tiny runs).
- ``LocalPoolExecutor``: ``concurrent.futures`` over N local processes (the default). Workers
  ignore Ctrl-C (they are started with SIGINT blocked and ignore it), so an interrupt reaches
  only the parent. While the pool is open the parent's Ctrl-C is deferred: it is noted, never
  raised inside the pool's own locks and threads (where it could leave the pool's shutdown
  waiting forever), and acted on at the next wait for results; the pool is then stopped
  (queued work cancelled, workers terminated and joined) and the interrupt raised, so the
  caller keeps every result it had and exits at once.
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
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator

from ..errors import InputError, Problem


@dataclass(frozen=True)
class TaskLost:
    """A task the executor could not complete (not a physics failure)."""

    error: str


class InProcessExecutor:
    """Runs every task in this process, in order (the reference executor; no pickling)."""
    name = "in-process"
    workers = 1

    def __enter__(self) -> "InProcessExecutor":
        return self

    def __exit__(self, *exc: Any) -> None:
        pass

    def describe(self) -> dict[str, Any]:
        """What ran the tasks, for the dataset manifest: the kind and the worker count."""
        return {"kind": self.name, "workers": 1}

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator[tuple[Any, Any]]:
        """(task, result) pairs of ``fn`` over ``tasks``, as they finish."""
        for t in tasks:
            yield t, fn(t)


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


_WAIT_S = 0.1  # how often a wait for results looks at a deferred Ctrl-C
_STOP_S = 10.0  # how long a terminated worker gets to exit before it is killed


class _DeferredInterrupt:
    """Ctrl-C noted instead of raised, from ``install`` to ``restore``; ``check`` raises it (with
    the handler that was there before, so the caller sees the exception it would have seen).

    Only in the main thread (the only one Python runs signal handlers in), and only where the
    handler raises (a Python handler such as ``default_int_handler``): an ignored or default
    SIGINT is left as it is."""

    def __init__(self) -> None:
        self.requested = False
        self._previous: object = None  # the handler to put back (None: nothing installed)
        self._raiser: object = signal.default_int_handler  # the handler whose exception check raises
        self._frame: object = None

    def install(self) -> None:
        if threading.current_thread() is not threading.main_thread():
            return
        previous = signal.getsignal(signal.SIGINT)
        if callable(previous):
            self._previous = self._raiser = previous
            signal.signal(signal.SIGINT, self._note)

    def _note(self, signum: int, frame: object) -> None:
        self.requested, self._frame = True, frame

    def restore(self) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)  # type: ignore[arg-type]
            self._previous = None

    def check(self) -> None:
        if self.requested:
            self.raise_now()

    def raise_now(self) -> None:
        self._raiser(signal.SIGINT, self._frame)  # type: ignore[operator]  # raises (KeyboardInterrupt or the caller's subclass of it)
        raise KeyboardInterrupt  # a handler that returned: still an interrupt


@contextmanager
def _sigint_blocked():
    """SIGINT blocked in this thread: processes started inside inherit the mask (across fork and
    exec), so a worker (and the forkserver) never sees the Ctrl-C meant for the parent, not even
    before its initializer ignores it. A signal that arrives meanwhile waits, and is handled
    (deferred) when the block ends."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class LocalPoolExecutor:
    """``workers`` local processes (default: the CPU count)."""

    name = "process-pool"

    def __init__(self, workers: int | None = None):
        n = workers if workers is not None else (os.cpu_count() or 1)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InputError(Problem("workers", workers, "must be an integer >= 1"))
        self.workers = n
        self._pool: cf.ProcessPoolExecutor | None = None
        self._interrupt = _DeferredInterrupt()

    def __enter__(self) -> "LocalPoolExecutor":
        method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        self._interrupt = _DeferredInterrupt()
        self._interrupt.install()
        try:
            # fork is avoided: the parent may hold threads (torch, dask) that fork would copy mid-lock
            with _sigint_blocked():
                self._pool = cf.ProcessPoolExecutor(self.workers, mp_context=mp.get_context(method),
                                                    initializer=_ignore_sigint)
        except BaseException:
            self._interrupt.restore()
            raise
        return self

    def __exit__(self, exc_type: Any, *exc: Any) -> None:
        interrupted = self._interrupt.requested or (exc_type is not None and issubclass(exc_type, KeyboardInterrupt))
        try:
            if self._pool is not None:
                if exc_type is None and not interrupted:
                    self._pool.shutdown(wait=True)
                else:
                    _stop(self._pool)
                self._pool = None
        finally:
            self._interrupt.restore()
        if interrupted and exc_type is None:
            self._interrupt.raise_now()

    def describe(self) -> dict[str, Any]:
        """What ran the tasks, for the dataset manifest: the kind and the worker count."""
        return {"kind": self.name, "workers": self.workers}

    def _submit(self, fn: Callable, task: Any) -> cf.Future:
        assert self._pool is not None
        with _sigint_blocked():  # a submit may start a worker process
            return self._pool.submit(fn, task)

    def _wait(self, pending: dict[cf.Future, Any]) -> set[cf.Future]:
        while True:
            self._interrupt.check()
            done, _ = cf.wait(pending, timeout=_WAIT_S, return_when=cf.FIRST_COMPLETED)
            if done:
                self._interrupt.check()
                return done

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator[tuple[Any, Any]]:
        """(task, result) pairs of ``fn`` over ``tasks``, as they finish."""
        if self._pool is None:  # a programming error, not a user's: say how to use it
            raise RuntimeError("LocalPoolExecutor.map_unordered needs the executor opened as a context manager "
                               "('with LocalPoolExecutor(n) as ex: ...')")
        pending: dict[cf.Future, Any] = {}
        queue = iter(tasks)
        window = 4 * self.workers  # bounded in-flight work keeps memory flat on big runs
        try:
            for t in queue:
                self._interrupt.check()
                pending[self._submit(fn, t)] = t
                if len(pending) >= window:
                    break
            while pending:
                for fut in self._wait(pending):
                    t = pending.pop(fut)
                    try:
                        yield t, fut.result()
                    except cf.process.BrokenProcessPool as err:
                        yield t, TaskLost(f"BrokenProcessPool: {err}")
                    self._interrupt.check()
                    nxt = next(queue, None)
                    if nxt is not None:
                        try:
                            pending[self._submit(fn, nxt)] = nxt
                        except cf.process.BrokenProcessPool as err:
                            yield nxt, TaskLost(f"BrokenProcessPool: {err}")
                            for rest in queue:
                                yield rest, TaskLost(f"BrokenProcessPool: {err}")
        finally:
            for fut in pending:
                fut.cancel()


def _stop(pool: cf.ProcessPoolExecutor) -> None:
    """Stop a pool now: cancel what has not started, terminate the workers (a running task is
    abandoned; its chunk is computed again on --resume), and wait until the workers and the
    pool's manager thread are gone, so that nothing is left behind and interpreter exit does
    not wait on them."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)  # shutdown forgets both
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(_STOP_S)
        if p.is_alive():
            p.kill()
            p.join(_STOP_S)
    if manager is not None:
        manager.join(_STOP_S)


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
        """Workers the scheduler has now (0 without a client)."""
        return len(self.client.scheduler_info().get("workers", {})) if self.client is not None else 0

    def describe(self) -> dict[str, Any]:
        """What ran the tasks, for the dataset manifest: the kind and the worker count."""
        where = self.scheduler or (f"LocalCluster({self.local_workers})" if self.local_workers else "client")
        return {"kind": self.name, "scheduler": where, "workers": self.workers, "retries": self.retries}

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator[tuple[Any, Any]]:
        """(task, result) pairs of ``fn`` over ``tasks``, as they finish."""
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
