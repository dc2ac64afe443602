"""Does the surrogate help? The surrogate-assisted campaign against optuna directly on the full model.

    python benchmarks/optimize.py [--campaign FILE] [--budgets 100,300] [--seeds 3] [--reference-factor 5]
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
- optuna TPE (multivariate, constrained) directly on the full model, trials in batches of
  ``--workers`` evaluated in parallel;
- optuna GPSampler (constrained) directly on the full model, the same way;

over ``--seeds`` seeds each, plus a reference optimum: a long direct TPE run of
``--reference-factor`` x the larger budget (0: none).

"The full model" is the same for all of them: the 26-DOF model with the learned journal bearing
(the datasets' evaluator, dynamics.full), the campaign verifying with it too
(``verification.bearing = "surrogate"``), so that every method is judged by one model and the
benchmark fits in an hour on 2 cores; the Reynolds solver's own effect is what a campaign's
bearing-effect measurement reports (about 1e-6 in imbalance at the located design). The direct
searches solve at the solver settings the campaign's data are made at (its space file's
``[settings.solver]``, as ``space_spec_of`` resolves them for the campaign).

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


def campaign_spec(base_spec: Any, seed: int, budget: int) -> Any:
    """The campaign ``base_spec`` given ``budget`` full-model evaluations in all (``[budget]
    full_model_evaluations``: the campaign derives its parts from it and spends it, as a user's run
    does); its other budget fields are the file's."""
    b = dataclasses.replace(base_spec.budget, full_model_evaluations=budget)
    return dataclasses.replace(base_spec, seed=seed, budget=b,
                               verification=dataclasses.replace(base_spec.verification, bearing="surrogate"))


def too_small(spec: Any, budget: int) -> bool:
    """Whether the campaign refuses ``budget`` (its baseline, first dataset and first verification
    exceed it: ``webgear.optimize.campaign_budget.check``)."""
    from webgear.optimize.campaign_budget import check
    from webgear.physics.errors import InputError
    b = campaign_spec(spec, 0, budget).budget
    try:
        check(b, scenarios_of(spec), True, True, b.search_model)
    except InputError:
        return True
    return False


def run_campaign_once(base_spec: Any, seed: int, budget: int, workers: int) -> dict[str, Any]:
    from webgear.optimize.campaign import run_campaign
    spec = campaign_spec(base_spec, seed, budget)
    spec = dataclasses.replace(spec, executor=dataclasses.replace(spec.executor, kind="process", workers=workers))
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        res = run_campaign(spec, out=Path(tmp) / "run", from_scratch=True, progress=False)
        evals = _campaign_evals(res.run_dir)
    rec = res.summary.get("recommended") or {}
    best = (rec.get("objective") or {}).get("verified")
    return {"best": best, "evals": evals, "wall_s": round(time.perf_counter() - t0, 1), "status": res.status}


def _campaign_evals(run_dir: Path) -> int:
    """Full-model evaluations a campaign made: its datasets' points, its verified rows, and the
    two solves of the bearing-effect measurement."""
    import csv
    import json
    n = 2
    for m in (run_dir / "data").glob("*/manifest.json"):
        n += int(json.loads(m.read_text())["counts"]["points"])
    for f in (run_dir / "verification").glob("*.csv"):
        with open(f, newline="") as fh:
            n += sum(1 for _ in csv.DictReader(fh))
    return n


def direct(spec: Any, sampler_name: str, seed: int, budget: int, workers: int,
           time_limit_s: float = math.inf) -> dict[str, Any]:
    """optuna directly on the full model of campaign ``spec`` until ``budget`` evaluations,
    ``workers`` trials at a time (stopping early, and saying so, past ``time_limit_s``: GPSampler's
    own cost grows with the trials and the constraints, seconds per suggestion here)."""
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
    # the campaign's own sampler factory: constraints through Trial.set_constraint (optuna 5)
    sampler = make_sampler(SamplerSpec(sampler_name), False, True, seed)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(sampler=sampler, direction="minimize")
    n_trials = budget // scenarios
    t0 = time.perf_counter()
    best = math.inf
    done = 0
    # the constraints' names, the same for every trial, as the first verification reports them; a
    # design that cannot be built before then waits in ``unbuilt`` (told once they are known)
    names: list[str] | None = None
    unbuilt: list[Any] = []

    def tell_unbuilt() -> None:
        # a design that cannot be built costs no solve: the worst value, every limit violated
        for t in unbuilt:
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
                    continue
                v = float(res.verified.objectives[j, 0])
                viol = [float(x) if math.isfinite(x) else 1.0 for x in res.verified.violations[j]]
                if not res.verified_feasible[j] and not any(x > 0 for x in viol):
                    viol = [max(1e-6, x) for x in viol]      # a failed or non-period-1 solve
                for name, x in zip(names, viol):
                    t.set_constraint(name, x)
                if not math.isfinite(v):
                    study.tell(t, state=optuna.trial.TrialState.FAIL)
                else:
                    study.tell(t, v)
                    if res.verified_feasible[j]:
                        best = min(best, v)
                j += 1
            done += k
            evals += scenarios * int(sum(buildable))
    tell_unbuilt()
    return {"best": None if not math.isfinite(best) else best, "evals": evals,
            "wall_s": round(time.perf_counter() - t0, 1), "stopped": stopped}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--campaign", default="located",
                    help="campaign file or a shipped campaign's name (default located): its design, space, bands, limits")
    ap.add_argument("--budgets", default="100,300", help="full-model evaluation budgets (default 100,300)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--reference-factor", type=int, default=5,
                    help="the reference run's budget over the larger budget (default 5; 0: no reference run)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--methods", default="campaign,tpe,gp")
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
    methods = args.methods.split(",")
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
        runs = [r for r in json.loads(partial.read_text()) if r["budget"] in budgets and r["seed"] < args.seeds]
    for m in methods:            # the gp runs last among the methods: the slowest sampler
        for budget in budgets:
            for seed in range(args.gp_seeds if m == "gp" and args.gp_seeds is not None else args.seeds):
                if any(r["method"] == m and r["budget"] == budget and r["seed"] == seed for r in runs):
                    continue
                r = run_campaign_once(spec, seed, budget, args.workers) if m == "campaign" else \
                    direct(spec, m, seed, budget, args.workers, args.gp_time_limit if m == "gp" else math.inf)
                runs.append({"method": m, "budget": budget, "seed": seed, **r})
                print(runs[-1], flush=True)
                partial.write_text(json.dumps(runs, indent=1))
    ref = direct(spec, "tpe", 1000, ref_budget, args.workers) if ref_budget else {"best": None, "skipped": True}
    print({"reference": ref}, flush=True)
    medians = {}
    for budget in budgets:
        for m in methods:
            vals = [r["best"] for r in runs if r["method"] == m and r["budget"] == budget]
            vals = [v if v is not None else math.inf for v in vals]
            medians[f"{m}@{budget}"] = float(np.median(vals)) if vals else None
    targets = {}
    ref_best = ref["best"] if ref["best"] is not None else math.inf
    for budget in budgets:
        c = medians.get(f"campaign@{budget}")
        targets[f"campaign_at_least_as_good_as_direct@{budget}"] = bool(
            c is not None and all(c <= medians[f"{m}@{budget}"] for m in methods if m != "campaign"))
        if ref_budget:
            targets[f"campaign_within_0.002_of_reference@{budget}"] = bool(c is not None and c - ref_best <= 0.002)
    payload = {"campaign": {"name": spec.name, "file": str(spec.source or args.campaign),
                            "base_design": spec.base_design, "space": spec.space},
               "load_before": load0, "load_after": os.getloadavg(), "budgets": budgets, "seeds": args.seeds,
               "scenarios": scenarios_of(spec), "full_model": "dynamics.full, learned journal bearing (all methods)",
               "runs": runs, "medians": medians, "reference": {"budget": ref_budget, **ref},
               "targets": targets, "wall_s": round(time.perf_counter() - t_all, 1)}
    write("optimize" if out else args.out, payload, path=out)


if __name__ == "__main__":
    main()
