"""Global sensitivity of a campaign's objective: Sobol' indices computed on the surrogate.

SALib's Saltelli/Jansen estimators (``SALib.sample.sobol``, ``SALib.analyze.sobol``) -- the
reference implementation the literature checks against, with bootstrap confidence intervals,
rather than a home-grown estimator that would need its own validation. The sample is taken in
the unit cube of the last search's box (log variables uniform in their log, a categorical
variable by level: the cube's coordinate cut into equal parts); the model is the campaign's
reduced objective (e.g. the worst imbalance over the timing-error band) predicted by the
surrogate over the whole box. An unbuildable design (the ring does not fit, a radial-path rule
broken: the exact part says so before any prediction) has no prediction; as the search rejects
it, it counts as the worst buildable point of the sample, so the indices measure what decides
the objective, buildability included (the buildable fraction is reported beside them).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .problem import SearchProblem
from .report_records import SobolRecord
from .results import plain_number

SOBOL_BASE_POINTS = 256
"""Saltelli base sample N (a power of two): N (D + 2) candidates, each at every band scenario."""


def from_unit(u: np.ndarray, dists: dict[str, Any]) -> list[dict[str, Any]]:
    """Candidates from points of the unit cube (one column per distribution)."""
    import optuna.distributions as od
    cols: dict[str, list[Any]] = {}
    for j, (name, d) in enumerate(dists.items()):
        x = np.clip(u[:, j], 0.0, 1.0)
        if isinstance(d, od.CategoricalDistribution):
            idx = np.minimum((x * len(d.choices)).astype(int), len(d.choices) - 1)
            cols[name] = [d.choices[i] for i in idx]
        elif getattr(d, "log", False):
            cols[name] = list(np.exp(math.log(d.low) + x * (math.log(d.high) - math.log(d.low))))
        else:
            v = d.low + x * (d.high - d.low)
            cols[name] = list(np.round(v).astype(int)) if isinstance(d, od.IntDistribution) else list(v)
    n = len(u)
    return [{k: cols[k][i] for k in dists} for i in range(n)]


def sobol_indices(problem: SearchProblem, surrogate: Any, n_base: int = SOBOL_BASE_POINTS,
                  seed: int = 0) -> SobolRecord:
    """First-order and total Sobol' indices (with 95 % confidence half-widths) of the predicted
    objective over the search box (see the module docstring); the same ``seed`` gives the same
    record, bit for bit."""
    import optuna.distributions as od
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample
    dists = {k: d for k, d in problem.distributions().items()
             if not (isinstance(d, od.CategoricalDistribution) and len(d.choices) < 2)}
    names = list(dists)
    salib = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
    u = sample.sample(salib, n_base, calc_second_order=False, scramble=True, seed=seed)
    cands = from_unit(u, dists)
    ev = problem.evaluate_surrogate(surrogate, cands)
    y = np.asarray(ev.objectives[:, 0], float)
    finite = np.isfinite(y)
    if not finite.all():  # an unbuildable design has no prediction: it counts as the worst buildable one
        y = np.where(finite, y, np.max(y[finite]) if finite.any() else 0.0)
    # the bootstrap's seed: SALib takes 0 for "no seed" (the global generator, another interval
    # each run), so the campaign seed is shifted by one: the same run gives the same intervals
    res = analyze.analyze(salib, y, calc_second_order=False, print_to_console=False, seed=seed + 1)
    # an index SALib cannot estimate (a constant objective) is None, never NaN
    arr = {k: tuple(plain_number(x) for x in np.asarray(res[k])) for k in ("S1", "S1_conf", "ST", "ST_conf")}
    return SobolRecord(names=tuple(names), **arr, n_candidates=len(cands), n_scenarios=len(problem.scenarios),
                       buildable_fraction=float(np.mean(ev.buildable)), feasible_fraction=float(np.mean(ev.feasible)),
                       non_finite=int((~finite).sum()), mean=float(np.mean(y)), std=float(np.std(y)))
