"""The surrogate search: an optuna study over a ``SearchProblem``, trials evaluated in batches.

``create_study`` makes (or joins) the study with the campaign's directions and sampler;
``make_batch_evaluator(problem, surrogate)`` gives the ``evaluate_batch(trials) -> values`` that
``webgear.optimize.workers.run_trials`` calls: it samples each trial's parameters through
``trial.suggest_*`` (``SearchProblem.suggest``), evaluates the whole batch with one surrogate
call (``SearchProblem.evaluate_surrogate``) and records on each trial:

- ``Trial.set_constraint(name, violation)`` for every constraint (optuna's convention, <= 0
  feasible; the samplers read these), and the same list as the user attr ``constraints``;
- user attrs ``feasible``, ``buildable``, ``reason``, ``objective_std`` (list, one per
  objective) and ``predicted`` (every constraint's predicted value: mean + k std, worst over
  the scenarios, for the learned ones).

A design that cannot be built has no prediction; it is told a finite penalty (optuna needs a
finite value) with user attr ``penalised``: per objective, the larger of the worst buildable
value of its batch and the base design's own value. It stays on the objective's scale (a huge
constant would dominate the GP sampler's standardisation of the values), is worse than every
buildable design of its batch (CMA-ES ranks it last), and the constraint-aware samplers rank it
by its violation anyway. ``pareto_front(study)`` lists the feasible non-dominated trials.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import numpy as np
import optuna
from optuna.trial import FrozenTrial, TrialState

from .problem import SearchProblem
from .samplers import make_sampler
from .specs import CampaignSpec


def constrained(spec: CampaignSpec) -> bool:
    """Whether the campaign sets any constraint (an exact limit on, or a learned one)."""
    from .config import constrained as any_limit
    return any_limit(spec.constraints)


def create_study(spec: CampaignSpec, storage: Any, name: str, problem: SearchProblem,
                 seed: int | None = None) -> optuna.Study:
    """The campaign's study on ``storage`` (an optuna storage or None for memory), created or
    joined (``load_if_exists``); minimises every objective of ``problem``. ``seed`` defaults to
    the campaign's (a second worker should pass its own, or it samples what the first does)."""
    sampler = make_sampler(spec.sampler, spec.objective.multi, constrained(spec), spec.seed if seed is None else seed)
    study = optuna.create_study(storage=storage, study_name=name, sampler=sampler,
                                directions=["minimize"] * len(problem.objectives), load_if_exists=True)
    if "objectives" not in study.user_attrs:
        study.set_user_attr("objectives", list(problem.objectives))
        study.set_user_attr("objective_kind", spec.objective.kind)
    return study


def plain(x: float) -> float | None:
    """``x`` as a float, None when it is not finite (a JSON user attribute)."""
    return float(x) if math.isfinite(x) else None


def _base_value(problem: SearchProblem, surrogate: Any) -> np.ndarray:
    """The base design's objectives (NaN where the base is not a candidate of this search)."""
    from webgear.physics.errors import InputError
    try:
        return problem.evaluate_surrogate(surrogate, [{}]).objectives[0]
    except InputError:      # e.g. the base's material is not in the campaign's catalogue
        return np.full(len(problem.objectives), np.nan)


def make_batch_evaluator(problem: SearchProblem, surrogate: Any) -> Callable[[list[optuna.Trial]], list]:
    """``evaluate_batch(trials) -> values`` (a float per trial, a list when multi-objective)."""
    base_value = _base_value(problem, surrogate)
    multi = len(problem.objectives) > 1

    def evaluate_batch(trials: list[optuna.Trial]) -> list:
        params = [problem.suggest(t) for t in trials]
        ev = problem.evaluate_surrogate(surrogate, params)
        good = ev.buildable & np.all(np.isfinite(ev.objectives), axis=1)
        pool = np.vstack([ev.objectives[good], base_value[None, :]])
        have = np.isfinite(pool).any(axis=0)
        worst = np.where(have, np.nanmax(np.where(np.isfinite(pool), pool, -np.inf), axis=0), 1.0)
        out = []
        for i, t in enumerate(trials):
            # CmaEsSampler runs only without campaign constraints and warns on any set_constraint
            if not isinstance(t.study.sampler, optuna.samplers.CmaEsSampler):
                for j, name in enumerate(ev.constraint_names):
                    t.set_constraint(name, float(ev.violations[i, j]))
            values = ev.objectives[i] if good[i] else worst
            t.set_user_attr("constraints", [float(v) for v in ev.violations[i]])
            t.set_user_attr("feasible", bool(ev.feasible[i]))
            t.set_user_attr("buildable", bool(ev.buildable[i]))
            t.set_user_attr("reason", str(ev.reason[i]))
            t.set_user_attr("objective_std", [plain(v) for v in ev.objectives_std[i]])
            t.set_user_attr("predicted", {c.name: plain(c.value[i]) for c in ev.constraints.values()})
            if not good[i]:
                t.set_user_attr("penalised", True)
            out.append([float(v) for v in values] if multi else float(values[0]))
        return out

    return evaluate_batch


def feasible_trials(study: optuna.Study) -> list[FrozenTrial]:
    """The complete trials that are feasible and not penalised (every objective finite and buildable)."""
    return [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
            if t.user_attrs.get("feasible") and not t.user_attrs.get("penalised")]


def pareto_front(study: optuna.Study) -> list[FrozenTrial]:
    """The feasible trials no other feasible trial dominates (all objectives minimised), sorted
    by the first objective; single-objective: the best feasible trial (ties: all)."""
    trials = feasible_trials(study)
    if not trials:
        return []
    V = np.array([t.values for t in trials], dtype=float)
    keep = []
    for i in range(len(V)):
        dominated = np.any(np.all(V <= V[i], axis=1) & np.any(V < V[i], axis=1))
        if not dominated:
            keep.append(i)
    return sorted((trials[i] for i in keep), key=lambda t: (t.values[0], t.number))


def run_batches(study: optuna.Study, n_trials: int, evaluate_batch: Callable[[list], Sequence], batch_size: int) -> None:
    """A plain single-process ask/tell loop (tests and quick use; ``webgear.optimize.workers.run_trials``
    is the loop of the campaign's workers, with recovery of dead workers)."""
    done = 0
    while done < n_trials:
        trials = [study.ask() for _ in range(min(batch_size, n_trials - done))]
        for t, v in zip(trials, evaluate_batch(trials)):
            study.tell(t, v)
        done += len(trials)
