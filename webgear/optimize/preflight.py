"""The campaign's pre-flight: the base design solved once on the full model, at the campaign's
solver settings and the verification's bearing, at every scenario of the objective, before any
stage spends full-model time (a dataset, a search). It is the first part of the baseline stage,
which reuses the run instead of solving the base design again.

A base design that does not solve ``ok`` there is refused (an ``InputError``: exit 2, one line
naming the status, the scenario and the solver's message): a campaign at settings that cannot
solve its own design point would verify nothing.
"""

from __future__ import annotations

from typing import Any

from webgear.physics.errors import InputError, Problem

from .solver import changed, data_settings
from .verify_full import FullRun, run_full


def preflight(problem: Any, base_params: dict[str, Any], spec: Any, progress: bool = False) -> FullRun:
    """The full model at the base design (``problem.design(base_params)``) and every scenario of
    ``problem``, at ``spec``'s solver settings and verification bearing; an ``InputError`` naming
    ``campaign.base_design`` when a scenario does not end ok."""
    run = run_full([problem.design(base_params)], list(problem.scenarios), bearing=spec.verification.bearing,
                   settings=data_settings(spec.solver), executor_spec=spec.executor, progress=False)
    check_solved(run, list(problem.scenarios), spec)
    return run


def check_solved(run: FullRun, scenarios: list[dict[str, Any]], spec: Any) -> None:
    """Refuse ``run`` (one candidate) unless every scenario ended ok: the status, where, how many
    scenarios and the solver's message in one problem."""
    bad = [j for j, s in enumerate(run.status[0]) if s != "ok"]
    if not bad:
        return
    j = bad[0]
    where = ", ".join(f"{k} = {v:g}" for k, v in scenarios[j].items()) or "its own operating point"
    settings = changed(spec.solver)
    shown = ("solver settings " + ", ".join(f"{k} = {v}" for k, v in settings.items()) if settings
             else "default solver settings")
    message = str(run.error[0, j] or "no message").strip().replace("\n", " ")
    raise InputError(Problem(
        "campaign.base_design", spec.base_design,
        f"does not solve ok on the full model ({spec.verification.bearing} bearings, {shown}): "
        f"{run.status[0, j]} at {where} ({len(bad)} of {len(scenarios)} scenarios): {message}",
        hint="give settings that solve it in [solver] (e.g. max_transient_periods, steady_tol) or fix the "
             "design; no stage was run"))
