"""What lets many workers share one study safely: claim locks, trial ownership, and the
recovery of dead workers' trials (used by ``webgear.optimize.workers.run_trials``).

Exactly N needs the count and the ask to be one step: each worker takes a *claim* lock (an
``flock`` on ``optuna.journal.claim`` for the journal, a PostgreSQL advisory lock for the
database; both are released by the kernel or the server when their holder dies), counts
COMPLETE and RUNNING trials, asks at most the missing number, marks the asked trials as its
own, and lets go. Storages without a claim lock (sqlite, an in-memory study) fall back to
ranking trials by number after the ask and failing the surplus ones unevaluated.

Dead workers: on a database, optuna's heartbeat (recorded here by a thread while a batch runs,
since ask/tell gets none from optuna) fails a trial that has not beaten for the grace period;
``fail_stale_trials`` runs before each batch and the storage's retry callback re-enqueues it.
The journal has no heartbeat: each trial records its worker's host, boot and process (pid and
start time, so that a reused pid is not taken for the dead worker) and a worker, or a resumed
run, that finds a RUNNING trial whose process is gone from this host fails and re-enqueues it.
"""

from __future__ import annotations

import contextlib
import copy
import fcntl
import logging
import os
import socket
import threading
import time
import warnings
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import optuna
from optuna.exceptions import ExperimentalWarning, UpdateFinishedTrialError
from optuna.trial import FrozenTrial, TrialState

OWNER_KEY = "webgear_worker"
"""User attribute of a trial: the worker evaluating it (host, boot, pid, start, id)."""

_log = logging.getLogger("webgear.optimize")
_REGISTRY: "weakref.WeakKeyDictionary[Any, Support]" = weakref.WeakKeyDictionary()


class FileClaim:
    """Claim lock on one machine: ``flock`` on ``path`` (released when the holder dies)."""

    def __init__(self, path: str | os.PathLike[str]):
        self.path = Path(path)

    @contextlib.contextmanager
    def __call__(self, study_name: str) -> Iterator[None]:
        with open(self.path, "a") as handle:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


class PgClaim:
    """Claim lock across machines: a PostgreSQL session advisory lock keyed by the study name
    (the server releases it when the holder's connection drops)."""

    def __init__(self, engine: Any):
        self.engine = engine
        self._connection: Any = None

    @contextlib.contextmanager
    def __call__(self, study_name: str) -> Iterator[None]:
        import sqlalchemy

        if self._connection is None or self._connection.closed:
            self._connection = self.engine.connect().execution_options(isolation_level="AUTOCOMMIT")
        key = {"k": f"webgear:{study_name}"}
        self._connection.execute(sqlalchemy.text("SELECT pg_advisory_lock(hashtext(:k))"), key)
        try:
            yield
        finally:
            self._connection.execute(sqlalchemy.text("SELECT pg_advisory_unlock(hashtext(:k))"), key)

    def close(self) -> None:
        """Close the lock's database connection (a new one opens at the next claim)."""
        if self._connection is not None:
            self._connection.close()
            self._connection = None


def claim_for_engine(engine: Any) -> Any:
    """The claim lock for a SQLAlchemy engine's database, or None (surplus fallback)."""
    name = engine.dialect.name
    if name == "postgresql":
        return PgClaim(engine)
    if name == "sqlite" and engine.url.database not in (None, "", ":memory:"):
        return FileClaim(str(engine.url.database) + ".claim")
    return None


class RetryDead:
    """optuna's RetryHeartbeatStaleTrialCallback, minus the dead worker's ownership mark (the
    re-enqueued trial must not look owned by a dead process to the next worker that pops it)."""

    def __init__(self, max_retry: int | None):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ExperimentalWarning)
            self._inner = optuna.storages.RetryHeartbeatStaleTrialCallback(max_retry=max_retry)

    def __call__(self, study: optuna.Study, trial: FrozenTrial) -> None:
        trial = copy.deepcopy(trial)
        trial.user_attrs = {k: v for k, v in trial.user_attrs.items() if k != OWNER_KEY}
        self._inner(study, trial)


@dataclass
class Support:
    """What ``open_storage`` registered for a storage: its claim lock (None: none) and its retry callback."""

    claim: Any
    retry: RetryDead


def register(storage: Any, claim: Any, retry: RetryDead) -> None:
    """Remember the claim lock and retry callback of a storage ``open_storage`` made."""
    _REGISTRY[storage] = Support(claim, retry)


def support_of(storage: Any) -> Support:
    """The claim lock and retry callback registered for ``storage`` (or the backend optuna wraps), else no
    claim and a callback without a retry limit."""
    for candidate in (storage, getattr(storage, "_backend", None)):  # optuna wraps RDBStorage
        if candidate is not None and candidate in _REGISTRY:
            return _REGISTRY[candidate]
    return Support(None, RetryDead(None))


def _proc_stat(pid: int) -> list[str] | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rsplit(")", 1)[1].split()  # fields from 3 (state) on; the name may hold spaces


def _boot_id() -> str:
    try:
        return Path("/proc/sys/kernel/random/boot_id").read_text().strip()
    except OSError:
        return ""


def owner_mark(worker_id: str | None = None) -> dict[str, Any]:
    """This process as a trial's owner: host, boot id, pid and start time (clock ticks)."""
    stat = _proc_stat(os.getpid())
    pid = os.getpid()
    host = socket.gethostname()
    return {"host": host, "boot": _boot_id(), "pid": pid,
            "start": stat[19] if stat else None, "id": worker_id or f"{host}:{pid}"}


def owner_alive(owner: dict[str, Any], here: dict[str, Any]) -> bool | None:
    """Whether the process of ``owner`` still runs: None when it is on another host (unknown)."""
    if owner.get("host") != here["host"]:
        return None
    if owner.get("boot") and here["boot"] and owner["boot"] != here["boot"]:
        return False  # the machine rebooted since
    if Path("/proc").is_dir():
        stat = _proc_stat(int(owner["pid"]))
        if stat is None or stat[0] in ("Z", "X"):  # gone, or a zombie nobody reaped yet
            return False
        return owner.get("start") is None or stat[19] == owner["start"]
    try:
        os.kill(int(owner["pid"]), 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def heartbeats_enabled(storage: Any) -> bool:
    """Whether the storage has optuna's trial heartbeats on."""
    return optuna.storages._heartbeat.is_heartbeat_enabled(storage)


def _fail_and_retry(study: optuna.Study, trial: FrozenTrial, support: Support, why: str) -> bool:
    storage = study._storage
    try:
        if not storage.set_trial_state_values(trial._trial_id, state=TrialState.FAIL):
            return False
    except UpdateFinishedTrialError:
        return False  # another worker got there first
    _log.warning("trial %d failed: %s; its parameters are re-enqueued", trial.number, why)
    support.retry(study, storage.get_trial(trial._trial_id))
    return True


def recover(study: optuna.Study, support: Support, here: dict[str, Any], claimed: bool,
            orphan_after_s: float) -> int:
    """Fail and re-enqueue the trials of dead workers; return how many this call failed
    outside the heartbeat (orphans, dead local processes)."""
    storage = study._storage
    count = 0
    if heartbeats_enabled(storage):  # the storage's retry callback re-enqueues what this fails
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ExperimentalWarning)
            optuna.storages.fail_stale_trials(study)
    now = time.time()
    for trial in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        owner = trial.user_attrs.get(OWNER_KEY)
        if owner is None:
            # Inside the claim every webgear worker's trial is already marked: an unmarked one
            # lost its worker between the ask and the mark. Without a claim, give it time.
            started = trial.datetime_start.timestamp() if trial.datetime_start else now
            if claimed or now - started > orphan_after_s:
                count += _fail_and_retry(study, trial, support, "its worker died before marking it")
        elif not heartbeats_enabled(storage) and owner_alive(owner, here) is False:
            count += _fail_and_retry(study, trial, support, f"worker {owner.get('id')} is gone")
    return count


class Heartbeat:
    """Records the heartbeat of the trials of a batch every interval, in a thread."""

    def __init__(self, storage: Any, trial_ids: list[int]):
        self.storage, self.trial_ids = storage, trial_ids
        self.interval = storage.get_heartbeat_interval() if heartbeats_enabled(storage) else None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="webgear-heartbeat", daemon=True)

    def _run(self) -> None:
        while not self._stop.wait(self.interval):
            for trial_id in self.trial_ids:
                try:
                    self.storage.record_heartbeat(trial_id)
                except Exception as err:  # a missed beat is not fatal; the grace period covers it
                    _log.warning("heartbeat of trial id %d not recorded: %s", trial_id, type(err).__name__)

    def __enter__(self) -> "Heartbeat":
        if self.interval is not None:
            self._thread.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join()
