"""Which trials go to the full model: the top-k distinct feasible ones.

Distinct: at least ``min_distance`` apart in the encoded space of the searched variables -- the
continuous ones in the unit cube of their distribution (log where the distribution is log,
``SearchProblem.unit_params``), every categorical one (ring material, load path) adding 1 when
the two differ -- Euclidean. Two designs that differ only in material are always distinct.

Single objective: best value first, greedily skipping a trial too close to one already chosen.
Several objectives (minimised): the Pareto front first, spread along it -- its extremes (the best
of each objective), then each time the trial farthest (in objectives scaled to the front's range)
from those chosen -- then the next front, until k are chosen.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np
import optuna


def table_of(study: optuna.Study) -> list[dict[str, Any]]:
    """The COMPLETE trials of ``study`` as a plain table: ``params``, ``values`` (list) and
    ``feasible`` (the ``feasible`` user attribute; else every ``constraints`` entry <= 0; else True)."""
    out = []
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)):
        if "feasible" in t.user_attrs:
            ok = bool(t.user_attrs["feasible"])
        else:
            ok = all(c <= 0 for c in t.user_attrs.get("constraints", ()))
        out.append({"params": dict(t.params), "values": list(t.values), "feasible": ok, "number": t.number})
    return out


def distance(problem: Any, a: Mapping[str, Any], b: Mapping[str, Any]) -> float:
    """Distance of two candidates in the encoded space (module docstring)."""
    ua, ub = problem.unit_params(a), problem.unit_params(b)
    d2 = sum((ua[k] - ub[k]) ** 2 for k in ua)
    for name, dist in problem.distributions().items():
        if isinstance(dist, optuna.distributions.CategoricalDistribution):
            d2 += float(problem.value(name, a) != problem.value(name, b))
    return math.sqrt(d2)


def select_candidates(study_or_table: optuna.Study | Sequence[Mapping[str, Any]], problem: Any, k: int,
                      min_distance: float, avoid: Sequence[Mapping[str, Any]] = ()) -> list[dict[str, Any]]:
    """The params of the top-``k`` distinct feasible trials, best first (module docstring).

    Parameters
    ----------
    study_or_table : optuna.Study or list of dict
        A study, or rows with ``params``, ``values`` (a float or a list: every objective
        minimised) and ``feasible``.
    problem : SearchProblem
        Gives the encoding (``unit_params``, ``distributions``, ``value``).
    k : int
        How many (fewer when fewer distinct feasible trials exist).
    min_distance : float
        Least distance between two chosen candidates (unit-cube units).
    avoid : list of dict
        Designs already verified: a trial closer than ``min_distance`` to one is not chosen.
    """
    rows = table_of(study_or_table) if isinstance(study_or_table, optuna.Study) else list(study_or_table)
    rows = [r for r in rows if r["feasible"]]
    vals = np.array([np.atleast_1d(np.asarray(r["values"], float)) for r in rows]).reshape(len(rows), -1)
    keep = np.all(np.isfinite(vals), axis=1)
    rows, vals = [r for r, ok in zip(rows, keep) if ok], vals[keep]
    order = list(np.argsort(vals[:, 0], kind="stable")) if vals.shape[1] == 1 else pareto_order(vals)
    chosen: list[dict[str, Any]] = []
    for i in order:
        if len(chosen) >= k:
            break
        p = dict(rows[i]["params"])
        if all(distance(problem, p, c) >= min_distance for c in [*chosen, *avoid]):
            chosen.append(p)
    return chosen


def _fronts(vals: np.ndarray) -> list[list[int]]:
    """Non-dominated sorting (minimisation): index lists, the Pareto front first."""
    left = list(range(len(vals)))
    fronts = []
    while left:
        v = vals[left]
        dominated = [bool(np.any(np.all(v <= v[a], axis=1) & np.any(v < v[a], axis=1))) for a in range(len(left))]
        fronts.append([i for i, d in zip(left, dominated) if not d])
        left = [i for i, d in zip(left, dominated) if d]
    return fronts


def pareto_order(vals: np.ndarray) -> list[int]:
    """Trials in the order they are offered: each front spread out, then the next."""
    out: list[int] = []
    for front in _fronts(vals):
        v = vals[front]
        span = np.where(np.ptp(v, axis=0) > 0, np.ptp(v, axis=0), 1.0)
        u = (v - v.min(axis=0)) / span
        picked = list(dict.fromkeys(int(j) for j in np.argmin(v, axis=0)))   # each objective's best
        while len(picked) < len(front):
            d = np.min(np.linalg.norm(u[:, None, :] - u[None, picked, :], axis=2), axis=1)
            d[picked] = -1.0
            picked.append(int(np.argmax(d)))
        out += [front[j] for j in picked]
    return out
