"""Active learning for the response surrogate, against Sobol' at equal full-model runs: either tier.

    PYTHONPATH=. python benchmarks/response_active.py --tier harmonic --train datasets/out/web_design \
        --test datasets/out/web_design_holdout [--initial 256,512] [--rounds 2] [--candidates 2048]
    PYTHONPATH=. python benchmarks/response_active.py --tier fast --train ... --test ... \
        --initial 1024 --batch 1024 --candidates 16384
    -> benchmarks/results/response_active_{tier}.json

For each starting size N0 (``--initial``): ``webgear.surrogates.active.run_active`` starts from the first
N0 Sobol' points of the training set and adds ``--rounds`` batches of ``--batch`` points (default
N0 / 2), each chosen from ``--candidates`` fresh Sobol' candidates by the tier's own spread (half
where the ensemble disagrees most, half weighted by the chance of a low-imbalance period-1 design;
the harmonic tier: among the candidates it trusts); the new points are solved by the full model
(``dynamics.full``, the training set's spec) into ``--work`` (the harmonic tier: with their
harmonic balance, ``with_harmonic``). The comparison is the shortest prefix of the same Sobol'
training set with as many full-model runs (an infeasible point, refused by the exact geometry
check, costs none; every actively chosen point is buildable), or the whole set when it has fewer.
Both final models are trained with each of ``--seeds`` and scored on the held-out set: the
harmonic tier on its trusted ok period-1 designs (``gate_record``), the fast tier on every ok
period-1 design (``assess_response``), p95 errors as in the learning curves.

The harmonic tier's candidates need their balance (about 30 designs/s on 2 cores): 2048 of them
a round instead of the fast tier's 16,384. Rounds are resumable (``run_active``).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", required=True)
    ap.add_argument("--test", required=True)
    ap.add_argument("--tier", choices=["harmonic", "fast"], default="harmonic")
    ap.add_argument("--initial", default="256,512", help="comma-separated starting sizes N0")
    ap.add_argument("--batch", type=int, default=None, help="points a round (default N0 / 2)")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--candidates", type=int, default=2048)
    ap.add_argument("--seeds", default="0,1", help="training seeds of the compared models")
    ap.add_argument("--members", type=int, default=5)
    ap.add_argument("--samples", type=int, default=96)
    ap.add_argument("--parametric", type=int, default=8)
    ap.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--work", default=str(ROOT / "datasets" / "out" / "response_study"))
    args = ap.parse_args()
    import webgear  # noqa: F401
    from webgear.physics.datagen import LocalPoolExecutor, load_spec
    from webgear.surrogates.active import run_active
    from webgear.surrogates.response import ResponseSurrogate
    from webgear.surrogates.response_harmonic import HarmonicResponseSurrogate, with_harmonic
    from webgear.surrogates.response_quality import gate_record
    from webgear.surrogates.response_quality import assess_response, response_frame, slim_manifest

    hb_kw = {"samples": args.samples, "parametric": args.parametric}
    harmonic = args.tier == "harmonic"
    if harmonic:
        train, man_tr = with_harmonic(args.train, workers=args.workers, progress=False, **hb_kw)
        test = with_harmonic(args.test, workers=args.workers, progress=False, **hb_kw)
    else:
        train, man_tr, _, _ = response_frame(args.train)
        test = response_frame(args.test)[:2]
    _, _, space, base = response_frame(args.train)
    spec = load_spec(str(ROOT / "datasets" / "specs" / "web_design.toml"))
    slim = slim_manifest(man_tr)
    seeds = [int(s) for s in args.seeds.split(",")]

    def fit(data, seed=0):
        if harmonic:
            return HarmonicResponseSurrogate(space, base, members=args.members, seed=seed, workers=args.workers,
                                             **hb_kw).fit(data, data, manifest=slim)
        return ResponseSurrogate(space, base, members=args.members, seed=seed).fit(data, data, manifest=slim)

    def scored(data) -> list[dict[str, Any]]:
        out = []
        for s in seeds:
            m = fit(data, s)
            if harmonic:
                g = gate_record(m, test)
                out.append({"seed": s, "trusted": g["trusted"]["headline"], "n_trusted": g["n_trusted"]})
            else:
                r = assess_response(m, test, parity_points=0)
                out.append({"seed": s, "period_1": r["headline"], "n_period_1": r["period_1"]["n"]})
        return out

    frame_of = (lambda folder: with_harmonic(folder, workers=args.workers, progress=False, **hb_kw)[0]) \
        if harmonic else None
    result: dict[str, Any] = {"tier": args.tier, "train": man_tr.get("name"), "test": test[1].get("name"),
                              "harmonic_settings": hb_kw if harmonic else None,
                              "candidates": args.candidates, "rounds": args.rounds, "comparisons": []}
    for n0 in [int(x) for x in args.initial.split(",")]:
        batch = args.batch or n0 // 2
        budget = n0 + args.rounds * batch
        t = time.perf_counter()
        act = run_active(spec, train.iloc[:n0].reset_index(drop=True), fit,
                         Path(args.work) / f"active_{args.tier}_{n0}_{batch}x{args.rounds}",
                         batch=batch, rounds=args.rounds, n_candidates=args.candidates, seed=23,
                         executor_factory=lambda: LocalPoolExecutor(args.workers), progress=False,
                         frame_of=frame_of)
        al_s = time.perf_counter() - t
        added = act.data.iloc[n0:]
        # equal budget in full-model runs (an infeasible point costs none): the Sobol' prefix with
        # as many buildable points as the actively grown data
        runs = int((act.data["status"] != "infeasible").sum())
        buildable = (train["status"] != "infeasible").cumsum().to_numpy()
        n_sobol = int(min(len(train), 1 + (buildable < runs).sum()))
        entry = {"initial": n0, "batch": batch, "points": budget, "full_model_runs": runs, "sobol_points": n_sobol,
                 "rounds": act.rounds, "wall_s": al_s,
                 "added": int(len(added)), "added_status": added["status"].value_counts().to_dict(),
                 "added_trusted": (int((added[["hb_reach_1", "hb_reach_2"]].max(axis=1) <= 1).sum())
                                   if harmonic else None),
                 "active": scored(act.data), "sobol": scored(train.iloc[:n_sobol].reset_index(drop=True))}
        result["comparisons"].append(entry)
        print("runs", runs, {k: entry[k] for k in ("active", "sobol")}, flush=True)
    write(f"response_active_{args.tier}", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
