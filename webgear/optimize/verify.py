"""Verification: the full model, with the Reynolds bearings, at every scenario of every candidate.

``verify(problem, candidates, ...)`` solves each candidate's full-model design
(``problem.design``) at every scenario of the objective (``problem.scenarios``: the band points of
the robust objective, the envelope) through ``webgear.optimize.verify_full.run_full`` -- batched over the
executors, with the ``dynamics.full`` evaluator's own Response -> columns code -- and reduces the
results with ``problem.reduce(std=None)``: the verified objectives and constraints are computed
exactly as the search computed the predicted ones, from full-model values instead of predictions
(the period-1 probability becomes 1.0 for an ok period-1 solve, else 0.0).

The disagreement test, per candidate, for the objective(s) and every learned constraint, on the
reduced values (the value the search optimised: the worst over the band for a robust objective):

    |verified - predicted mean| > z std + bearing effect

with the std of the worst scenario (as ``webgear.optimize.evaluation`` reduces an objective's std; for a
learned constraint the scenario whose predicted mean is worst). The same test at every scenario
is kept beside it (``disagree``, ``disagrees_at_a_scenario``, the csv's rows) as a diagnosis: the
surrogate may be off at a band point that does not decide the objective without the candidate
being misjudged. ``z`` from ``VerificationSpec``, the std the surrogate's calibrated one, the bearing effect
(``bearing_effect``) the learned bearing's own effect on that output: the surrogate was trained
on data made with the bundled bearing surrogate while the verification uses the Reynolds
solver, so a difference the bearing model alone makes is not a failure of the response model
and never triggers refinement on its own. Exact constraints are computed twice, by the batched
``webgear.physics.ring_batch`` path (the search) and per design by ``webgear.physics.summary.ring_summary``
(here), and must agree to 1e-9 relative (they are the same formulas; a difference is a bug).

``verified_feasible``: buildable, every verified constraint met, and every scenario's solve
ended ``ok`` (a failed, diverged or unsettled solve confirms nothing).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from webgear.physics.dynamics.settings import SolverSettings

from .evaluation import DERIVED, EXACT_OBJECTIVES, PERIOD1, Evaluation, from_prediction, with_derived
from .specs import ExecutorSpec, VerificationSpec
from .verify_full import FullRun, run_full, stacked

EXACT_RTOL = 1e-9


def learned_outputs() -> list[str]:
    """The surrogate's learned output names (``webgear.surrogates.response.REGRESSION``)."""
    from webgear.surrogates.response import REGRESSION
    return list(REGRESSION)


def bearing_effect(problem: Any, design: Any, settings: SolverSettings | None = None, executor: Any = None,
                   executor_spec: ExecutorSpec | None = None, all_scenarios: bool = False) -> dict[str, float]:
    """The learned bearing's own effect on every learned output at one design: |full model with
    the bundled bearing surrogate - full model with the Reynolds solver|, the largest over the
    scenarios solved (the design's own uncertain inputs, or with ``all_scenarios`` every
    scenario of ``problem``). The derived maxima (``dlc_max``...) get the larger of their halves'.
    An output null in both runs (the thrust film of a located design) has effect 0; null in one
    only, ``inf`` (unknown: never counted as a disagreement)."""
    scenarios = list(problem.scenarios) if (all_scenarios and problem is not None) else [{}]
    runs = [run_full([design], scenarios, bearing=b, settings=settings, executor=executor,
                     executor_spec=executor_spec) for b in ("surrogate", "reynolds")]
    out: dict[str, float] = {}
    for name in learned_outputs():
        a, b = runs[0].columns[name][0], runs[1].columns[name][0]
        both = np.isnan(a) & np.isnan(b)
        d = np.where(both, 0.0, np.abs(a - b))
        out[name] = float(np.max(np.where(np.isnan(d), np.inf, d)))
    for name, (a, b) in DERIVED.items():
        out[name] = max(out[a], out[b])
    return out


@dataclass
class VerificationResult:
    """Verified against predicted, n candidates x S scenarios. ``table``: one dict per
    (candidate, quantity); ``rows()``: one dict per (candidate, scenario) for verification.csv."""

    candidates: list[dict[str, Any]]
    scenarios: list[dict[str, Any]]
    run: FullRun
    verified: Evaluation
    verified_feasible: np.ndarray
    disagrees: np.ndarray
    table: list[dict[str, Any]]
    disagree: dict[str, np.ndarray]           # quantity -> (n, S) bool, the test at each scenario
    verified_values: dict[str, np.ndarray]    # output (derived included) -> (n, S)
    predicted: Evaluation | None = None       # the search's view: mean + k std constraints
    predicted_mean: dict[str, np.ndarray] = field(default_factory=dict)
    predicted_std: dict[str, np.ndarray] = field(default_factory=dict)
    effect: dict[str, float] = field(default_factory=dict)
    z: float = 2.0
    seconds: float = 0.0

    def rows(self) -> list[dict[str, Any]]:
        """One row per candidate and scenario: the params, the scenario, the run's bearing, status and motion,
        the verified (and predicted, with std) values, and whether any check disagrees there."""
        out = []
        names = [k for k in self.verified_values if k in self.predicted_mean] or list(self.verified_values)
        for i, params in enumerate(self.candidates):
            for j, sc in enumerate(self.scenarios):
                r: dict[str, Any] = {"candidate": i, "scenario": j, **{f"param.{k}": v for k, v in params.items()},
                                     **{f"scenario.{k}": v for k, v in sc.items()},
                                     "bearing": self.run.bearing, "status": self.run.status[i, j],
                                     "motion": self.run.motion[i, j], "error": self.run.error[i, j]}
                for k in names:
                    r[f"verified.{k}"] = float(self.verified_values[k][i, j])
                    if k in self.predicted_mean:
                        r[f"predicted.{k}"] = float(self.predicted_mean[k][i, j])
                        r[f"predicted_std.{k}"] = float(self.predicted_std[k][i, j])
                r["disagrees"] = bool(any(d[i, j] for d in self.disagree.values()))
                out.append(r)
        return out


def verify(problem: Any, candidates: Sequence[Mapping[str, Any]], executor_spec: ExecutorSpec | None = None,
           verification_spec: VerificationSpec | None = None, settings: SolverSettings | None = None,
           progress: bool = True, *, surrogate: Any = None, effect: Mapping[str, float] | None = None,
           executor: Any = None, first: FullRun | None = None) -> VerificationResult:
    """Verify ``candidates`` (params dicts of ``problem``) on the full model (module docstring).

    ``surrogate``: the response surrogate the search used (its predictions are made again here,
    one ``predict_all``); without it only the verified side is filled. ``effect``: the
    ``bearing_effect`` of the campaign (default: none). ``executor``: an open executor to reuse.
    ``first``: the full-model run of the first candidate, already made at these settings (the
    campaign's pre-flight of its base design), reused instead of solving it again.
    """
    t0 = time.perf_counter()
    vs = verification_spec or VerificationSpec()
    candidates = [dict(p) for p in candidates]
    scenarios = [dict(s) for s in problem.scenarios]
    designs = [problem.design(p) for p in candidates]
    rest = designs[1:] if first is not None else designs
    run = run_full(rest, scenarios, bearing=vs.bearing, settings=settings, executor=executor,
                   executor_spec=executor_spec, progress=progress) if rest else None
    if first is not None:
        run = first if run is None else stacked(first, run)
    n = len(candidates)
    outputs = {k: run.columns[k] for k in learned_outputs() if k in run.columns}
    buildable = ~np.any(run.status == "infeasible", axis=1) & np.isfinite(run.exact["ring_max_shear_stress_Pa"])
    reason = np.array([next((str(e) for e, s in zip(run.error[i], run.status[i]) if s == "infeasible"), "")
                       for i in range(n)], dtype=object)
    verified = problem.reduce(outputs, None, run.period1, run.exact, buildable, reason)
    values, _ = with_derived(outputs, None)
    feasible = verified.feasible & np.all(run.ok, axis=1) & np.all(np.isfinite(verified.objectives), axis=1)
    res = VerificationResult(candidates, scenarios, run, verified, feasible, np.zeros(n, bool), [], {}, values,
                             effect=dict(effect or {}), z=vs.z)
    if surrogate is not None:
        compare(res, problem, surrogate)
    res.seconds = time.perf_counter() - t0
    return res


def _quantities(problem: Any) -> list[tuple[str, str]]:
    """(name, kind) of the objective(s) and every constraint of the campaign."""
    out = [(name, "objective") for name in problem.objectives]
    c = problem.spec.constraints
    return out + [(lim.name, "learned") for lim in c.learned]


def compare(res: VerificationResult, problem: Any, surrogate: Any) -> None:
    """(Re)make the predictions of the candidates, the disagreement test and the table from
    ``res.effect`` and ``res.z`` (module docstring); no full-model solve."""
    n, s = len(res.candidates), len(res.scenarios)
    res.table, res.disagree = [], {}
    pred = surrogate.predict_all(problem.columns(res.candidates))
    mean = {k: pred.mean[:, j].reshape(n, s) for j, k in enumerate(pred.outputs)}
    std = {k: pred.std[:, j].reshape(n, s) for j, k in enumerate(pred.outputs)}
    res.predicted = from_prediction(problem, pred, res.candidates)
    res.predicted_mean, res.predicted_std = with_derived(mean, std)
    exact_pred, _, _ = problem.exact(res.candidates)
    plain = problem.reduce(mean, None, pred.proba[:, 0].reshape(n, s), exact_pred, res.predicted.buildable)
    z, eff = res.z, res.effect
    for name, _kind in _quantities(problem):
        if name in EXACT_OBJECTIVES or name == PERIOD1 or name not in res.predicted_mean:
            continue
        v, m, sd = res.verified_values[name], res.predicted_mean[name], res.predicted_std[name]
        with np.errstate(invalid="ignore"):
            res.disagree[name] = np.isfinite(v) & np.isfinite(m) & (np.abs(v - m) > z * sd + eff.get(name, 0.0))
    ver, prd = res.verified, res.predicted
    for i in range(n):
        for j, name in enumerate(problem.objectives):
            m, sd, v = prd.objectives[i, j], prd.objectives_std[i, j], ver.objectives[i, j]
            res.table.append(_row(i, name, "objective", m, sd, v, None, None, None,
                                  _beyond(v, m, sd, z, eff.get(name, 0.0)), _flag(res, name, i)))
        for name, cv in ver.constraints.items():
            if name == "buildable":
                continue
            pc = prd.constraints[name]
            if cv.exact:
                m, sd = pc.value[i], None
                flag = not (np.isclose(m, cv.value[i], rtol=EXACT_RTOL, atol=0)
                            or not (np.isfinite(m) or np.isfinite(cv.value[i])))
            elif name in res.predicted_mean:
                m, sd = _worst(res.predicted_mean[name][i], res.predicted_std[name][i], cv.sense)
                flag = _beyond(cv.value[i], m, sd, z, eff.get(name, 0.0))
            else:   # the period-1 probability: a class, no std; the verified feasibility judges it
                m, sd, flag = plain.constraints[name].value[i], None, False
            row = _row(i, name, "exact" if cv.exact else "learned", m, sd, cv.value[i], cv.limit, cv.sense,
                       (bool(pc.satisfied[i]), bool(cv.satisfied[i])), flag, _flag(res, name, i))
            row["predicted_pessimistic"] = float(pc.value[i])   # what the search was told (mean -/+ k std)
            res.table.append(row)
    res.disagrees = np.array([any(r["disagrees"] for r in res.table if r["candidate"] == i) for i in range(n)])


def _worst(mean: np.ndarray, std: np.ndarray, sense: str) -> tuple[float, float]:
    """The reduced predicted value of a learned constraint (the worst scenario's mean: max for
    "<=", min for ">=") and that scenario's std (as the search reduces an objective's std)."""
    if not np.any(np.isfinite(mean)):
        return math.nan, math.nan
    j = int(np.nanargmax(mean) if sense == "<=" else np.nanargmin(mean))
    return float(mean[j]), float(std[j])


def _beyond(verified: float, predicted: float, std: float, z: float, effect: float) -> bool:
    """The disagreement test: |verified - predicted| > z std + bearing effect (False where either is NaN)."""
    if not (np.isfinite(verified) and np.isfinite(predicted)):
        return False
    return bool(abs(verified - predicted) > z * std + effect)


def _flag(res: VerificationResult, name: str, i: int) -> bool:
    d = res.disagree.get(name)
    return bool(d is not None and d[i].any())


def _row(i: int, name: str, kind: str, predicted: float, std: float | None, verified: float, limit: float | None,
         sense: str | None, satisfied: tuple[bool, bool] | None, disagrees: bool,
         at_a_scenario: bool) -> dict[str, Any]:
    return {"candidate": i, "quantity": name, "kind": kind, "predicted": float(predicted),
            "predicted_std": None if std is None else float(std), "verified": float(verified), "limit": limit,
            "sense": sense, "satisfied_predicted": None if satisfied is None else satisfied[0],
            "satisfied_verified": None if satisfied is None else satisfied[1], "disagrees": bool(disagrees),
            "disagrees_at_a_scenario": bool(at_a_scenario)}
