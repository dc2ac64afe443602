"""The fast tier as a screen for a campaign that searches on its own balance (``[budget] prescreen``).

Round 0 of a from-scratch campaign searches on its batched harmonic balance with a correction
fitted on a few tens of points. Where the shipped response surrogate's fast tier serves the
campaign (the campaign's space and base design are the surrogate's own), a search of
``budget.trials`` trials on it -- a few seconds -- finds designs that the balance's search of
``balance_trials`` trials, a few ms a design, would reach only late: its ``prescreen`` best
distinct feasible designs (``select.select_candidates``, ``min_distance`` apart) are enqueued as
the balance search's first trials, which the balance and correction then judge like any other.
The fast tier's numbers never reach a verification or a recommendation: it only proposes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import optuna

if TYPE_CHECKING:
    from webgear.surrogates.response import ResponseSurrogate

    from .problem import SearchProblem
    from .specs import CampaignSpec


def prescreen_params(spec: "CampaignSpec", problem: "SearchProblem", fast: "ResponseSurrogate",
                     seed: int) -> list[dict[str, Any]]:
    """The ``spec.budget.prescreen`` best distinct feasible designs of a search of ``spec.budget.trials``
    trials of ``problem`` on the fast tier ``fast`` (an in-memory study, the campaign's sampler seeded by
    ``seed``), best first."""
    from .search import create_study, make_batch_evaluator, run_batches
    from .select import select_candidates
    b = spec.budget
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = create_study(spec, None, "prescreen", problem, seed=seed)
    run_batches(study, b.trials, make_batch_evaluator(problem, fast), b.batch_size)
    return select_candidates(study, problem, b.prescreen, b.min_distance)


def enqueue(study: optuna.Study, params: list[dict[str, Any]]) -> int:
    """Enqueue ``params`` as ``study``'s first trials when it has none yet (a resumed search keeps the ones it
    has); how many were enqueued."""
    if study.get_trials(deepcopy=False):
        return 0
    for p in params:
        study.enqueue_trial(p, skip_if_exists=True)
    return len(params)
