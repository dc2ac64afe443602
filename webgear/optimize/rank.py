"""Ranking a verification's candidates on the response surrogate's harmonic tier (``[budget]
rank_pool``): the search's best distinct candidates predicted again by the tier, over every
scenario of the objective, so that the full model verifies the ones the more accurate model
thinks best."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .evaluation import from_prediction
from .results import plain, plain_number


def rank_candidates(problem: Any, surrogate: Any, harmonic: Any, pool: list[dict[str, Any]], k: int,
                    progress: bool = False) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The ``k`` of ``pool`` (distinct candidates, best first on the search's ``surrogate``) to
    verify: re-ranked by the ``harmonic`` tier's objective (several: its Pareto order, as
    ``select_candidates``) where it is trusted in every scenario and feasible, ahead of the rest
    in their search order. Returns them and the ranking record."""
    t0 = time.perf_counter()
    pred = harmonic.predict_all(problem.columns(pool), progress=progress)
    ev = from_prediction(problem, pred, pool)
    fast = problem.evaluate_surrogate(surrogate, pool)
    n, s = len(pool), len(problem.scenarios)
    trusted = np.asarray(pred.trusted, bool).reshape(n, s).all(axis=1)
    good = trusted & np.asarray(ev.feasible, bool) & np.all(np.isfinite(ev.objectives), axis=1)
    idx = np.flatnonzero(good)
    if ev.objectives.shape[1] == 1:
        ranked = idx[np.argsort(ev.objectives[good, 0], kind="stable")]
    else:  # several objectives: the harmonic tier's Pareto front first, spread along it (as select)
        from .select import pareto_order
        ranked = idx[pareto_order(ev.objectives[good])] if idx.size else idx
    order = [int(i) for i in ranked] + [i for i in range(n) if not good[i]]
    chosen = order[:k]
    rows = [{"params": plain({**problem.fixed, **pool[i]}), "search_rank": i,
             "objective_search": plain_number(fast.objectives[i, 0]), "objective_harmonic": plain_number(ev.objectives[i, 0]),
             "objective_harmonic_std": plain_number(ev.objectives_std[i, 0]), "trusted": bool(trusted[i]),
             "feasible_harmonic": bool(ev.feasible[i]), "chosen": i in chosen} for i in range(n)]
    # what the tier is worth where it is trusted, from its own held-out quality record: kept with the
    # ranking, so a report shows the record of the model that ranked, not of one installed later
    gate = (getattr(harmonic, "quality_", None) or {}).get("gate") or {}
    model = {"trusted_headline": (gate.get("trusted") or {}).get("headline"), "n_trusted_test": gate.get("n_trusted"),
             "n_period_1_test": gate.get("n_period_1"),
             "gate_confusion": (gate.get("gate_confusion") or {}).get("counts")}
    return [pool[i] for i in chosen], {"tier": "harmonic", "pool": n, "top_k": k, "seconds": time.perf_counter() - t0,
                                       "trusted": int(trusted.sum()), "candidates": rows, "model": plain(model)}
