"""Does the surrogate help? The surrogate-assisted campaign against optuna directly on the full model.

    python benchmarks/optimize.py [--campaign FILE] [--budgets 100,300] [--seeds 3] [--reference-factor 5]
                                  [--methods campaign,tpe,cmaes,random] [--dataset-points 12,32,...]
                                  [--workers 2] [--out NAME|FILE.json] [--resume]

The problem is a campaign's (``--campaign``: a campaign file or a shipped campaign's name; default
``located``, webgear/optimize/campaigns/located.toml): its base design, design space, objective over
its uncertainty bands (the located campaign: the worst imbalance over the +-5 um timing-error band,
3 band points) and its exact and learned limits, all read from the campaign, so the benchmark runs
on any gearbox (e.g. webgear/optimize/campaigns/aero.toml). With the same budget of full-model
evaluations -- every band point of every design counts, and for the campaign also its training
data, its refinement data, the baseline verification and the bearing-effect measurement -- compare
the verified best feasible objective of

- the campaign from scratch (``run_campaign(..., from_scratch=True)`` with ``[budget]
  full_model_evaluations`` the budget: its own dataset, its search model -- the file's
  ``search_model``, by default its own harmonic balance with a learned correction -- the search,
  verification and trust-region rounds until the budget is spent);
- ``shipped`` (the located campaign only): the campaign from the shipped response surrogate
  (``from_scratch=False``), whose 4096 training points are not counted (they were made once, for
  every user of that design);
- ``tpe``: optuna TPE (multivariate, constrained) directly on the full model, trials in batches of
  ``--workers`` evaluated in parallel;
- ``prescreen`` (the located campaign only): the campaign from scratch with ``[budget] prescreen``
  40, round 0's balance search started from the shipped fast tier's 40 best distinct designs;
- ``cmaes``: optuna's CMA-ES directly on the full model, the same way. It searches the continuous
  variables; the categorical ones (the ring material, the load path) are sampled by its
  independent sampler, set to a univariate TPE (optuna's default, random sampling, would leave the
  material to chance). CmaEsSampler has no constraints interface, so a design that violates a
  limit is told the **penalised** value ``objective + 1 + sum of its violations`` (1 + the
  violations for a failed or non-finite solve, 2 + one per limit for a design that cannot be
  built): every infeasible design ranks below every feasible one (the objectives here are load
  fractions, below 1) and among themselves by how far they miss;
- ``random``: optuna's RandomSampler, the same way (the floor any method must beat);
- ``gp``: optuna GPSampler (constrained) directly on the full model, the same way;

over ``--seeds`` seeds each (paired: seed s of every method), plus a reference optimum: a long direct TPE run of
``--reference-factor`` x the larger budget (0: none).

"The full model" is the same for all of them: the 26-DOF model with the learned journal bearing
(the datasets' evaluator, dynamics.full), the campaign verifying with it too
(``verification.bearing = "surrogate"``), so that every method is judged by one model and the
benchmark fits in an hour on 2 cores; the Reynolds solver's own effect is what a campaign's
bearing-effect measurement reports (about 1e-6 in imbalance at the located design). The direct
searches solve at the solver settings the campaign's data are made at (its space file's
``[settings.solver]``, as ``space_spec_of`` resolves them for the campaign).

A direct method runs once per seed at the largest of ``--budgets``; its best at a smaller budget B
is read from that run's history: the best feasible value among the trials whose cumulative
evaluations are <= B. That is the run a budget of B would have made: trials are asked in pairs
(``--workers`` 2) and every pair is told before the next is asked, so trial n sees the same
history in both runs.

``--dataset-points N1,N2,...``: the campaign again at each budget with ``[budget] dataset_points``
N (method ``campaign_dN``), one seed: how small the first full-model dataset can be. A dataset the
budget cannot pay for (with the baseline and the first verification) raises that run's budget by
N minus the default dataset (30 % of the budget), so that the rounds after the dataset get what
the default campaign's get; the run records the budget it was given. The correction needs 8
usable points per output, so the smallest first dataset a campaign accepts is 3 designs at 3 band
points (9 points): a first round on the balance alone, uncorrected, is not offered (its error has
no calibrated std to rank with).

Every run records its wall time, its CPU time (the process and its finished worker processes:
``resource.getrusage``) and the 1-minute load average at its start and end.

Writes benchmarks/results/optimize.json (``--out NAME``: results/NAME.json; ``--out FILE.json``: that
file, e.g. a smoke run's in a temporary folder): the campaign, per method, budget and seed the best
verified feasible objective, the evaluations used and the wall time; the medians; the reference;
and whether the targets hold (campaign median <= both direct medians at each budget, and within
0.002 of the reference). ``--resume`` keeps the finished runs of an interrupted benchmark of the same
campaign and output.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import webgear.optimize  # noqa: F401,E402 -- registers the bundled bearing surrogate for dynamics.full
from _harness import write  # noqa: E402


def problem_of(spec: Any) -> tuple[Any, Any]:
    """The campaign's search problem (its base design, its space, its bands) and the dataset spec of
    its space (whose settings its data are made at), as the campaign itself builds them."""
    from webgear.optimize.campaign_parts import space_spec_of
    from webgear.optimize.problem import SearchProblem
    from webgear.physics.design import load_design
    base = load_design(spec.base_design)
    space_spec = space_spec_of(spec, base)
    return SearchProblem.from_spec(spec, space_spec.space, base), space_spec


def scenarios_of(spec: Any) -> int:
    """Full-model solves per design: the campaign's band (and envelope) points."""
    return len(problem_of(spec)[0].scenarios)


PRESCREEN = 40
"""The fast tier's designs the ``prescreen`` method starts round 0's balance search from."""


def campaign_spec(base_spec: Any, seed: int, budget: int, dataset_points: int | None = None,
                  prescreen: int = 0) -> Any:
    """The campaign ``base_spec`` given ``budget`` full-model evaluations in all (``[budget]
    full_model_evaluations``: the campaign derives its parts from it and spends it, as a user's run
    does) and, when given, ``dataset_points``; its other budget fields are the file's."""
    b = dataclasses.replace(base_spec.budget, full_model_evaluations=budget)
    if dataset_points is not None:
        b = dataclasses.replace(b, dataset_points=dataset_points)
    if prescreen:
        b = dataclasses.replace(b, prescreen=prescreen)
    return dataclasses.replace(base_spec, seed=seed, budget=b,
                               verification=dataclasses.replace(base_spec.verification, bearing="surrogate"))


def too_small(spec: Any, budget: int, dataset_points: int | None = None) -> bool:
    """Whether the campaign refuses ``budget`` (its baseline, first dataset and first verification
    exceed it: ``webgear.optimize.campaign_budget.check``)."""
    from webgear.optimize.campaign_budget import check
    from webgear.physics.errors import InputError
    b = campaign_spec(spec, 0, budget, dataset_points).budget
    try:
        check(b, scenarios_of(spec), True, True, b.search_model)
    except InputError:
        return True
    return False


def dataset_budget(spec: Any, budget: int, points: int) -> int:
    """The budget of a dataset-size run (module docstring): ``budget``, or, when it cannot pay for
    ``points``, ``budget`` plus ``points`` minus the default first dataset."""
    from webgear.optimize.campaign_budget import dataset_designs
    if not too_small(spec, budget, points):
        return budget
    S = scenarios_of(spec)
    default = dataset_designs(campaign_spec(spec, 0, budget).budget, S, spec.budget.search_model) * S
    return budget + -(-points // S) * S - default


def _cpu_s() -> float:
    """CPU seconds of this process, of its waited-for children and of its live children with the children
    they waited for (Linux ``/proc``): the worker pools start their workers from a forkserver, a live
    child of this process that reaps them, so their time is in its ``cutime``/``cstime``."""
    import resource
    total = sum(r.ru_utime + r.ru_stime for r in (resource.getrusage(resource.RUSAGE_SELF),
                                                    resource.getrusage(resource.RUSAGE_CHILDREN)))
    me, tick = os.getpid(), os.sysconf("SC_CLK_TCK")
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            f = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue                      # a process that ended meanwhile
        if int(f[1]) == me:               # fields after the name: state, ppid, ..., utime (12), stime, cutime, cstime
            total += sum(int(x) for x in f[11:15]) / tick
    return total


def _costs(t0: float, c0: float, l0: float) -> dict[str, Any]:
    return {"wall_s": round(time.perf_counter() - t0, 1), "cpu_s": round(_cpu_s() - c0, 1),
            "load_1min_start_end": [round(l0, 2), round(os.getloadavg()[0], 2)]}


def run_campaign_once(base_spec: Any, seed: int, budget: int, workers: int, from_scratch: bool = True,
                      dataset_points: int | None = None, prescreen: int = 0) -> dict[str, Any]:
    """One campaign run (from scratch, or from the shipped surrogate) into a temporary folder: its verified
    best, the evaluations it made, why it stopped and what it cost."""
    from webgear.optimize.campaign import run_campaign
    from webgear.optimize.campaign_budget import spent
    spec = campaign_spec(base_spec, seed, budget, dataset_points, prescreen)
    spec = dataclasses.replace(spec, executor=dataclasses.replace(spec.executor, kind="process", workers=workers))
    t0, c0, l0 = time.perf_counter(), _cpu_s(), os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        res = run_campaign(spec, out=Path(tmp) / "run", from_scratch=from_scratch, progress=False)
        evals = spent(res.run_dir, True)     # its datasets' points, verified rows and the bearing effect
    rec = res.summary.get("recommended") or {}
    best = (rec.get("objective") or {}).get("verified")
    params = rec.get("params")
    stop = res.summary.get("budget") or {}
    return {"best": best, "evals": evals, "budget_given": budget, "stopped": stop.get("stopped"), "best_params": params,
            "status": res.status, **_costs(t0, c0, l0)}


PENALISED = ("cmaes",)
"""Direct samplers told a penalised value instead of constraints (module docstring)."""


def penalised(value: float, violations: list[float]) -> float:
    """CMA-ES's value of a design: the objective when every limit holds, else objective + 1 + the sum of
    the violations (1 + the violations for a non-finite objective)."""
    over = sum(max(0.0, x) for x in violations)
    if over <= 0.0 and math.isfinite(value):
        return value
    return (value if math.isfinite(value) else 0.0) + 1.0 + over


def best_at(history: list[tuple[int, float | None]], budget: int) -> float | None:
    """The best feasible value among the trials whose cumulative evaluations are <= ``budget``
    (``history``: per trial in order, its cumulative evaluations and its value when feasible)."""
    vals = [v for e, v in history if e <= budget and v is not None]
    return min(vals) if vals else None


def direct(spec: Any, sampler_name: str, seed: int, budget: int, workers: int,
           time_limit_s: float = math.inf) -> dict[str, Any]:
    """optuna directly on the full model of campaign ``spec`` until ``budget`` evaluations,
    ``workers`` trials at a time (stopping early, and saying so, past ``time_limit_s``: GPSampler's
    own cost grows with the trials and the constraints, seconds per suggestion here). ``history``:
    per trial, its cumulative evaluations and its value when verified feasible (``best_at``)."""
    import optuna
    from webgear.optimize.verify import verify
    from webgear.optimize.verify_full import solver_settings
    from webgear.physics.datagen import LocalPoolExecutor
    problem, space_spec = problem_of(spec)
    scenarios = len(problem.scenarios)
    settings = solver_settings().updated(**(space_spec.settings.get("solver") or {}))
    vspec = dataclasses.replace(spec.verification, bearing="surrogate")

    from webgear.optimize.samplers import make_sampler
    from webgear.optimize.specs import SamplerSpec
    if sampler_name in PENALISED:
        # the campaign refuses CMA-ES with constraints (samplers.py); here its values are penalised
        sampler = optuna.samplers.CmaEsSampler(
            seed=seed, independent_sampler=optuna.samplers.TPESampler(seed=seed), warn_independent_sampling=False)
    else:
        # the campaign's own sampler factory: constraints through Trial.set_constraint (optuna 5)
        sampler = make_sampler(SamplerSpec(sampler_name), False, True, seed)
    penalise = sampler_name in PENALISED
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(sampler=sampler, direction="minimize")
    n_trials = budget // scenarios
    t0, c0, l0 = time.perf_counter(), _cpu_s(), os.getloadavg()[0]
    best = math.inf
    done = 0
    history: list[tuple[int, float | None]] = []
    best_params: dict[str, Any] | None = None
    # the constraints' names, the same for every trial, as the first verification reports them; a
    # design that cannot be built before then waits in ``unbuilt`` (told once they are known)
    names: list[str] | None = None
    unbuilt: list[Any] = []

    def tell_unbuilt() -> None:
        # a design that cannot be built costs no solve: the worst value, every limit violated
        for t in unbuilt:
            if penalise:
                study.tell(t, 2.0 + len(names or ["buildable"]))
                continue
            for name in names or ["buildable"]:
                t.set_constraint(name, 1.0)
            study.tell(t, 1.0)
        unbuilt.clear()

    evals = 0
    stopped = None
    with LocalPoolExecutor(workers) as ex:
        # equal budgets: a design that cannot be built costs no full-model evaluation
        while evals + scenarios <= budget and done < 20 * n_trials:
            if time.perf_counter() - t0 > time_limit_s:
                stopped = f"time limit {time_limit_s:.0f} s after {done} trials"
                break
            k = min(workers, (budget - evals) // scenarios)
            trials = [study.ask() for _ in range(k)]
            params = [problem.suggest(t) for t in trials]
            _, buildable, _ = problem.exact(params)
            ok = [p for p, b in zip(params, buildable) if b]
            res = verify(problem, ok, verification_spec=vspec, settings=settings, progress=False,
                         executor=ex) if ok else None
            if res is not None and names is None:
                names = list(res.verified.constraint_names)
            unbuilt += [t for i, t in enumerate(trials) if not buildable[i]]
            if names is not None:
                tell_unbuilt()
            j = 0
            for i, t in enumerate(trials):
                if not buildable[i]:
                    history.append((evals, None))
                    continue
                evals += scenarios
                v = float(res.verified.objectives[j, 0])
                viol = [float(x) if math.isfinite(x) else 1.0 for x in res.verified.violations[j]]
                if not res.verified_feasible[j] and not any(x > 0 for x in viol):
                    viol = [max(1e-6, x) for x in viol]      # a failed or non-period-1 solve
                feasible = bool(res.verified_feasible[j]) and math.isfinite(v)
                history.append((evals, v if feasible else None))
                if penalise:
                    study.tell(t, penalised(v, viol))
                elif not math.isfinite(v):
                    for name, x in zip(names, viol):
                        t.set_constraint(name, x)
                    study.tell(t, state=optuna.trial.TrialState.FAIL)
                else:
                    for name, x in zip(names, viol):
                        t.set_constraint(name, x)
                    study.tell(t, v)
                if feasible and v < best:
                    best, best_params = v, ok[j]
                j += 1
            done += k
    tell_unbuilt()
    return {"best": None if not math.isfinite(best) else best, "evals": evals, "stopped": stopped,
            "best_params": best_params, "history": history, **_costs(t0, c0, l0)}


DIRECT = ("tpe", "cmaes", "random", "gp")
CAMPAIGNS = ("campaign", "shipped", "prescreen")


def targets_of(runs: list[dict[str, Any]], budgets: list[int]) -> tuple[dict[str, Any], dict[str, bool]]:
    """The medians per method and budget, and the targets: the campaign's median <= 0.7 x the best
    direct method's median, and its worst seed no worse than that median."""
    medians: dict[str, Any] = {}
    for r in runs:
        medians.setdefault(f"{r['method']}@{r['budget']}", []).append(math.inf if r["best"] is None else r["best"])
    worst = {k: max(v) for k, v in medians.items()}
    medians = {k: float(np.median(v)) for k, v in medians.items()}
    targets = {}
    for budget in budgets:
        c = medians.get(f"campaign@{budget}")
        direct_m = [medians[f"{m}@{budget}"] for m in DIRECT if f"{m}@{budget}" in medians]
        if c is None or not direct_m:
            continue
        targets[f"campaign_median_le_0.7x_best_direct@{budget}"] = bool(c <= 0.7 * min(direct_m))
        targets[f"campaign_worst_seed_le_best_direct_median@{budget}"] = bool(worst[f"campaign@{budget}"]
                                                                              <= min(direct_m))
    return medians, targets


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--campaign", default="located",
                    help="campaign file or a shipped campaign's name (default located): its design, space, bands, limits")
    ap.add_argument("--budgets", default="100,300", help="full-model evaluation budgets (default 100,300)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--first-seed", type=int, default=0, help="the first seed (default 0): seeds first .. first+seeds-1")
    ap.add_argument("--reference-factor", type=int, default=5,
                    help="the reference run's budget over the larger budget (default 5; 0: no reference run)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--methods", default="campaign,tpe,cmaes,random",
                    help="of campaign, shipped, tpe, cmaes, random, gp (default campaign,tpe,cmaes,random)")
    ap.add_argument("--dataset-points", default="",
                    help="first-dataset sizes for the campaign_dN runs (one seed, --first-seed), e.g. 12,32,64,128,512")
    ap.add_argument("--gp-time-limit", type=float, default=600.0, help="s per GPSampler run (default 600)")
    ap.add_argument("--gp-seeds", type=int, help="seeds of the GPSampler runs (default --seeds)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the runs of an interrupted benchmark of the same campaign and --out (its partial file)")
    ap.add_argument("--out", default="optimize",
                    help="NAME: results/NAME.json (default optimize); a path ending in .json: that file")
    args = ap.parse_args()
    from webgear.optimize.campaign import load
    spec = load(args.campaign)
    budgets = [int(b) for b in args.budgets.split(",")]
    methods = [m for m in args.methods.split(",") if m.strip()]
    unknown = [m for m in methods if m not in DIRECT + CAMPAIGNS]
    if unknown:
        ap.error(f"--methods {unknown[0]}: must be of {', '.join(CAMPAIGNS + DIRECT)}")
    sizes = [int(n) for n in args.dataset_points.split(",") if n.strip()]
    # the campaign's first dataset gets what the fixed costs leave; a surrogate needs 16 points
    small = [b for b in budgets if "campaign" in methods and too_small(spec, b)]
    if small:
        ap.error(f"--budgets {','.join(map(str, small))}: less than the campaign's baseline, first dataset and "
                 f"first verification take (budget.full_model_evaluations); give a larger budget")
    t_all = time.perf_counter()
    runs: list[dict[str, Any]] = []
    load0 = os.getloadavg()
    ref_budget = args.reference_factor * max(budgets)
    out = Path(args.out).resolve() if args.out.endswith(".json") else None
    key = hashlib.sha256(f"{spec.source or spec.name}|{out or args.out}".encode()).hexdigest()[:12]
    partial = Path(tempfile.gettempdir()) / f"webgear_bench_optimize_{spec.name}_{key}_partial.json"
    if args.resume and partial.exists():
        runs = json.loads(partial.read_text())
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    top = max(budgets)
    plan: list[tuple[str, int, int]] = []
    for m in methods:            # the gp runs last among the methods: the slowest sampler
        if m in CAMPAIGNS:
            plan += [(m, b, s) for b in budgets for s in seeds]
        else:                    # once at the largest budget; the smaller ones read from its history
            n_gp = args.gp_seeds if m == "gp" and args.gp_seeds is not None else args.seeds
            plan += [(m, top, s) for s in range(args.first_seed, args.first_seed + n_gp)]
    plan += [(f"campaign_d{n}", b, args.first_seed) for n in sizes for b in budgets]
    for m, budget, seed in plan:
        if any(r["method"] == m and r["budget"] == budget and r["seed"] == seed for r in runs):
            continue
        if m.startswith("campaign_d"):
            n = int(m[len("campaign_d"):])
            r = {"dataset_points": n, **run_campaign_once(spec, seed, dataset_budget(spec, budget, n), args.workers,
                                                          dataset_points=n)}
        elif m in CAMPAIGNS:
            r = run_campaign_once(spec, seed, budget, args.workers, from_scratch=m != "shipped",
                                  prescreen=PRESCREEN if m == "prescreen" else 0)
        else:
            r = direct(spec, m, seed, budget, args.workers, args.gp_time_limit if m == "gp" else math.inf)
        runs.append({"method": m, "budget": budget, "seed": seed, **r})
        print({k: v for k, v in runs[-1].items() if k != "history"}, flush=True)
        partial.write_text(json.dumps(runs, indent=1))
    # the direct methods' smaller budgets, read from the history of their run at the largest one
    table = [r for r in runs if r["method"] not in DIRECT or r["budget"] == top]
    for r in [r for r in runs if r["method"] in DIRECT and r["budget"] == top]:
        for b in budgets:
            if b < top:
                table.append({"method": r["method"], "budget": b, "seed": r["seed"], "best": best_at(r["history"], b),
                              "evals": max([e for e, _ in r["history"] if e <= b], default=0),
                              "from_history_of": top})
    ref = direct(spec, "tpe", 1000, ref_budget, args.workers) if ref_budget else {"best": None, "skipped": True}
    print({"reference": {k: v for k, v in ref.items() if k != "history"}}, flush=True)
    medians, targets = targets_of([r for r in table if r["method"] in DIRECT + CAMPAIGNS], budgets)
    payload = {"campaign": {"name": spec.name, "file": str(spec.source or args.campaign),
                            "base_design": spec.base_design, "space": spec.space},
               "load_before": load0, "load_after": os.getloadavg(), "budgets": budgets, "seeds": list(seeds),
               "scenarios": scenarios_of(spec), "full_model": "dynamics.full, learned journal bearing (all methods)",
               "runs": sorted(table, key=lambda r: (r["method"], r["budget"], r["seed"])),
               "medians": medians, "reference": {"budget": ref_budget, **ref},
               "targets": targets, "wall_s": round(time.perf_counter() - t_all, 1)}
    write("optimize" if out else args.out, payload, path=out, echo=False)
    print(json.dumps({"medians": medians, "targets": targets}, indent=1))


if __name__ == "__main__":
    main()
