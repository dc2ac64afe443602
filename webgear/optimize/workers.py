"""The ask/tell loop every worker of a study runs (``run_trials``).

Any number of ``run_trials`` processes, on one machine (journal file) or many (database), share
one study and stop when it holds exactly ``n_trials`` COMPLETE trials: none lost (a dead
worker's trial is failed and its parameters re-enqueued, as optuna's retry callback does), none
duplicated, none left RUNNING by a live worker. How: see ``webgear.optimize.recovery``.
"""

from __future__ import annotations

import contextlib
import logging
import math
import time
import warnings
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import optuna
from optuna.exceptions import UpdateFinishedTrialError
from optuna.trial import Trial, TrialState

from webgear.optimize import recovery

EvaluateBatch = Callable[[list[Trial]], Sequence[float | Sequence[float]]]
POLL_S = 1.0
"""How long a worker waits when every missing trial is being evaluated by another worker, s."""
ORPHAN_AFTER_S = 60.0
"""Without a claim lock: an unmarked RUNNING trial older than this lost its worker, s."""

_log = logging.getLogger("webgear.optimize")


@dataclass(frozen=True)
class WorkerSummary:
    """What one ``run_trials`` call did."""

    worker_id: str
    completed: int        # trials this worker told COMPLETE
    recovered: int        # trials of dead workers this worker failed and re-enqueued (journal, orphans)
    surplus: int          # trials asked beyond N and failed unevaluated (storages without a claim lock)
    study_complete: int   # COMPLETE trials in the study when this worker stopped


def _ask(study: optuna.Study) -> Trial:
    with warnings.catch_warnings():
        # webgear records the heartbeats itself (recovery.Heartbeat), so optuna's "use
        # Study.optimize" advice does not apply
        warnings.filterwarnings("ignore", message="Heartbeat of storage is supposed")
        return study.ask()


def _claim_batch(study: optuna.Study, n_trials: int, batch_size: int, support: recovery.Support,
                 here: dict[str, Any], asked: list[Trial]) -> tuple[int, int]:
    """Recover dead workers' trials, count, ask at most the missing number and mark them
    (appended to ``asked`` one by one, so that an interruption leaves none unaccounted for).
    Returns (COMPLETE count before asking, recovered count)."""
    recovered = recovery.recover(study, support, here, claimed=support.claim is not None,
                                 orphan_after_s=ORPHAN_AFTER_S)
    trials = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.RUNNING))
    complete = sum(t.state == TrialState.COMPLETE for t in trials)
    missing = n_trials - len(trials)  # WAITING (retried) trials are popped first by ask
    for _ in range(max(min(batch_size, missing), 0)):
        trial = _ask(study)
        asked.append(trial)
        if recovery.heartbeats_enabled(study._storage):
            study._storage.record_heartbeat(trial._trial_id)  # before the mark: marked => beating
        trial.set_user_attr(recovery.OWNER_KEY, here)
    return complete, recovered


def _drop_surplus(study: optuna.Study, asked: list[Trial], n_trials: int) -> list[Trial]:
    """Without a claim lock two workers may both ask the last missing trial: keep the trials
    ranked below N by number among the live ones, fail the others before evaluating them."""
    live = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.RUNNING,
                                                    TrialState.WAITING))
    rank = {t.number: i for i, t in enumerate(sorted(live, key=lambda t: t.number))}
    keep = [t for t in asked if rank.get(t.number, n_trials) < n_trials]
    for trial in asked:
        if trial not in keep:
            trial.set_user_attr("webgear_surplus", True)
            study.tell(trial, state=TrialState.FAIL, skip_if_finished=True)
    return keep


def _values(value: Any, trial: Trial) -> list[float]:
    values = [float(v) for v in value] if isinstance(value, (list, tuple)) else [float(value)]
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"evaluate_batch returned {value!r} for trial {trial.number}: "
                         "objective values must be finite")
    return values


def _tell_all(study: optuna.Study, asked: list[Trial], results: Sequence[Any]) -> int:
    if len(results) != len(asked):
        raise ValueError(f"evaluate_batch returned {len(results)} values for {len(asked)} trials")
    told = 0
    checked = [_values(value, trial) for trial, value in zip(asked, results)]
    for trial, values in zip(asked, checked):
        try:
            study.tell(trial, values if len(values) > 1 else values[0])
            told += 1
        except (UpdateFinishedTrialError, ValueError):
            if _still_running(study, trial):
                raise
            # failed as stale meanwhile (the worker stalled past the grace period); its retry
            # copy is, or will be, evaluated by some worker: telling it too would duplicate it
            _log.warning("trial %d was failed by another worker; its result is dropped", trial.number)
    return told


def _still_running(study: optuna.Study, trial: Trial) -> bool:
    return study._storage.get_trial(trial._trial_id).state == TrialState.RUNNING


def _abandon(study: optuna.Study, asked: list[Trial], support: recovery.Support,
             interrupted: bool) -> None:
    """Fail the trials of a batch that did not finish; re-enqueue them when interrupted, so that
    a resumed run evaluates the same parameters (an evaluator error would only repeat)."""
    for trial in asked:
        if not _still_running(study, trial):
            continue  # told already, or failed by another worker (which re-enqueued it)
        with contextlib.suppress(UpdateFinishedTrialError):
            frozen = study.tell(trial, state=TrialState.FAIL)
            if interrupted:
                support.retry(study, frozen)


def run_trials(study: optuna.Study, n_trials: int, evaluate_batch: EvaluateBatch, batch_size: int,
               *, progress: bool = True, worker_id: str | None = None,
               poll_s: float = POLL_S) -> WorkerSummary:
    """Ask, evaluate and tell batches until ``study`` holds ``n_trials`` COMPLETE trials.

    Parameters
    ----------
    study : optuna.Study
        A study on a storage from ``webgear.optimize.storage.open_storage`` (others work, without the
        claim lock: see ``webgear.optimize.recovery``).
    n_trials : int
        COMPLETE trials the study must hold in the end, counted over all its workers.
    evaluate_batch : callable
        ``evaluate_batch(trials) -> values``: one finite float (or a list, multi-objective) per
        trial, in order; it suggests the parameters and may set user attributes.
    batch_size : int
        Trials asked and evaluated together (fewer near the end).
    progress : bool
        A progress bar of the study's COMPLETE trials on stderr.
    worker_id : str, optional
        A name for logs and the trials' owner mark (default ``host:pid``).
    poll_s : float
        Wait between looks at the study while other workers hold every missing trial, s.
    """
    if n_trials < 0 or batch_size < 1:
        raise ValueError(f"n_trials must be >= 0 and batch_size >= 1, not {n_trials}, {batch_size}")
    from tqdm import tqdm

    worker = _Worker(study, n_trials, evaluate_batch, batch_size, worker_id)
    bar = tqdm(total=n_trials, unit="trial", desc="search", disable=not progress)
    try:
        while not worker.step(poll_s):
            bar.update(worker.complete - bar.n)
        bar.update(worker.complete - bar.n)
    finally:
        bar.close()
        close = getattr(worker.support.claim, "close", None)
        if close is not None:
            close()
    return WorkerSummary(worker.here["id"], worker.completed, worker.recovered, worker.surplus,
                         worker.complete)


class _Worker:
    """The state of one ``run_trials`` call; ``step`` is one claim + batch."""

    def __init__(self, study: optuna.Study, n_trials: int, evaluate_batch: EvaluateBatch,
                 batch_size: int, worker_id: str | None):
        self.study, self.n_trials, self.batch_size = study, n_trials, batch_size
        self.evaluate_batch = evaluate_batch
        self.support = recovery.support_of(study._storage)
        self.here = recovery.owner_mark(worker_id)
        self.completed = self.recovered = self.surplus = self.complete = 0

    def step(self, poll_s: float = POLL_S) -> bool:
        """One claim and, if it got trials, one evaluated batch; True when the study is done."""
        asked: list[Trial] = []
        try:
            claim = self.support.claim
            with claim(self.study.study_name) if claim else contextlib.nullcontext():
                self.complete, found = _claim_batch(self.study, self.n_trials, self.batch_size,
                                                    self.support, self.here, asked)
            self.recovered += found
            if self.complete >= self.n_trials:
                return True
            if claim is None and asked:
                kept = _drop_surplus(self.study, asked, self.n_trials)
                self.surplus += len(asked) - len(kept)
                asked[:] = kept
            if not asked:
                time.sleep(poll_s)
                return False
            with recovery.Heartbeat(self.study._storage, [t._trial_id for t in asked]):
                results = self.evaluate_batch(asked)
            self.completed += _tell_all(self.study, asked, results)
            return False
        except BaseException as err:
            try:
                _abandon(self.study, asked, self.support, isinstance(err, (KeyboardInterrupt, SystemExit)))
            except Exception as second:  # the storage itself failed: report the first error
                _log.warning("could not fail the unfinished trials: %s", type(second).__name__)
            raise
