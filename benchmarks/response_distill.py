"""Can a fast network learn the harmonic balance? The data a distilled fast tier would need.

    PYTHONPATH=. python benchmarks/response_distill.py --train datasets/out/web_design \\
        --test datasets/out/web_design_holdout [--points 65536] [--sizes 1000,2000,4000,9000,18000,36000] \\
        [--hidden 64,64] [--batch-size 128] [--balance-only]
    -> benchmarks/results/response_distill.json (response_distill_h<widths>_b<batch>.json for other networks)

The harmonic tier is accurate because each design's linear harmonic balance is an input, and slow
for the same reason (tens of designs a second). A fast tier that met the accuracy targets at
100,000 designs a second would have to learn the balance itself. This measures how fast a network
of the fast tier's shape (``ResponseSurrogate``: encoded design, exact ring quantities and static
split as inputs, 5 x 64-64 members) learns the balance's own DLC, LSC, RMS acceleration and
imbalance as the training set grows:

1. ``--points`` fresh Sobol' points of the training dataset's space (seed ``--seed``), their exact
   feasibility, and the balance of every buildable one (``harmonic_columns``, the datasets'
   settings; stored in ``--work`` block by block and reused, ``--balance-only`` to stop there);
2. the network (``--hidden``, ``--batch-size``) trained on the first n trusted ones (both spline
   stops free in the balance) for each n of ``--sizes``, its outputs being the balance's, with its
   training time (the shipped model must train in under 5 minutes on 2 cores);
3. p95 errors against the balance on the held-out dataset's trusted designs (DLC, LSC and RMS as
   the quality record measures them, the worse half's p95, and the stricter p95 of each design's
   worse half beside them), and each measure's log-log slope over the sizes with the training-set
   size at which it would reach the accuracy target if that slope held (an extrapolation, not a
   measurement).

What the network misses here adds to what the harmonic tier misses against the full model.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
RELATIVE = (("dlc_rel_p95", "dlc_{}"), ("lsc_rel_p95", "lsc_{}"),
            ("rms_acceleration_rel_p95", "rms_acceleration_{}_m_per_s2"))
"""The relative measures: their quality-record key and the output of each half."""
BLOCK = 8192
"""Candidates per cached block: an interrupted run keeps every finished block."""


def balance_points(man: dict, space, base, n: int, seed: int, work: Path, workers: int):
    """The buildable points of ``n`` Sobol' points of a dataset's ``space`` (its manifest ``man``
    and base design ``base``, as ``response_frame`` reads them) with their balance.

    Computed in blocks of ``BLOCK`` candidates, each stored in ``work`` as it finishes
    (``hb_sobol_<seed>_<start>-<end>.parquet``, its timing beside it) and reused: the scrambled
    Sobol' sequence of a seed is a prefix sequence, so a larger ``n`` only computes the new blocks
    and an interrupted run resumes at the first missing one. Returns the frame and the timing
    summed over the blocks (each as it was measured when computed)."""
    import json

    import pandas as pd

    from webgear.physics.datagen import sample
    from webgear.surrogates.response_encoding import ResponseEncoder
    from webgear.surrogates.response_exact import exact_columns
    from webgear.surrogates.response_harmonic import HB_COLUMNS, _plain, harmonic_columns
    if n % BLOCK:
        raise SystemExit(f"--points = {n}: must be a multiple of {BLOCK}")
    cand = sample(space, n, seed)
    cand.pop("stratum")
    cols = ResponseEncoder(space, base).columns({k: np.asarray(cand[k]) for k in space.names})
    _, feasible, _ = exact_columns(base, cols, "ltca")
    work.mkdir(parents=True, exist_ok=True)
    frames, timing = [], {"designs": 0, "s": 0.0, "workers": workers, "blocks": 0}
    for start in range(0, n, BLOCK):
        path = work / f"hb_sobol_{seed}_{start}-{start + BLOCK}.parquet"
        timing_file = path.with_suffix(".timing.json")
        if not path.exists():
            idx = start + np.flatnonzero(feasible[start:start + BLOCK])
            rows = [{k: _plain(cand[k][i]) for k in space.names} for i in idx]
            t = time.perf_counter()
            H = harmonic_columns(man["evaluator"]["settings"], rows, workers=workers, progress=True)
            dt = time.perf_counter() - t
            df = pd.DataFrame({k: np.asarray(cand[k])[idx] for k in space.names})
            for j, c in enumerate(HB_COLUMNS):
                df[c] = H[:, j]
            df.to_parquet(path.with_suffix(".tmp"))
            path.with_suffix(".tmp").replace(path)
            timing_file.write_text(json.dumps({"designs": len(rows), "s": dt, "workers": workers}))
        frames.append(pd.read_parquet(path))
        if timing_file.exists():
            t = json.loads(timing_file.read_text())
            timing["designs"] += t["designs"]
            timing["s"] += t["s"]
            timing["blocks"] += 1
    timing["designs_per_s"] = timing["designs"] / timing["s"] if timing["s"] else None
    return pd.concat(frames, ignore_index=True), timing


def as_responses(df, names):
    """The trusted rows of a frame with the balance's columns, the balance's values as the outputs."""
    from webgear.surrogates.response_harmonic import HB_COLUMNS
    ok = df[list(HB_COLUMNS)].notna().all(axis=1) & (np.fmax(df["hb_reach_1"], df["hb_reach_2"]) <= 1)
    d = df[ok].reset_index(drop=True).copy()
    for i in (1, 2):
        d[f"dlc_{i}"], d[f"lsc_{i}"] = d[f"hb_dlc_{i}"], d[f"hb_lsc_{i}"]
        d[f"rms_acceleration_{i}_m_per_s2"] = d[f"hb_rms_{i}"]
    d["imbalance"], d["status"], d["motion"] = d["hb_imbalance"], "ok", "period-1"
    outs = [f"{k}_{i}" for i in (1, 2) for k in ("dlc", "lsc")] + [f"rms_acceleration_{i}_m_per_s2" for i in (1, 2)]
    return d[list(names) + outs + ["imbalance", "status", "motion"]]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", required=True)
    ap.add_argument("--test", required=True)
    ap.add_argument("--points", type=int, default=65536)
    ap.add_argument("--seed", type=int, default=777)
    ap.add_argument("--sizes", default="1000,2000,4000,9000,18000,36000")
    ap.add_argument("--hidden", default="64,64", help="hidden widths of the networks (the fast tier's: 64,64)")
    ap.add_argument("--batch-size", type=int, default=128, help="training batch (the fast tier's: 128)")
    ap.add_argument("--balance-only", action="store_true", help="compute and store the balances, train nothing")
    ap.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--work", default=str(ROOT / "datasets" / "out" / "response_study"))
    args = ap.parse_args()
    import webgear  # noqa: F401
    from webgear.surrogates.response import ResponseSurrogate
    from webgear.surrogates.response_harmonic import with_harmonic
    from webgear.surrogates.response_quality import TARGETS, response_frame, slim_manifest

    _, man, space, base = response_frame(args.train)
    big, timing = balance_points(man, space, base, args.points, args.seed, Path(args.work), args.workers)
    if args.balance_only:
        print(timing)
        return 0
    hidden = tuple(int(x) for x in args.hidden.split(","))
    test, _ = with_harmonic(args.test, workers=args.workers, progress=False)
    train = as_responses(big, space.names)
    held = as_responses(test[test["status"] != "infeasible"], space.names)
    p95 = lambda e: float(np.percentile(e, 95))  # noqa: E731
    curve = []
    for n in [int(x) for x in args.sizes.split(",") if int(x) <= len(train)]:
        part = train.iloc[:n]
        m = ResponseSurrogate(space, base, hidden=hidden, batch_size=args.batch_size)
        m.fit(part, part, manifest=slim_manifest(man))
        p = m.predict_all(held)
        o = {k: p.mean[:, p.outputs.index(k)] for k in p.outputs}

        def errors(k: str) -> list[np.ndarray]:
            return [np.abs(o[k.format(i)] / held[k.format(i)].to_numpy() - 1) for i in (1, 2)]

        def rel(k: str) -> float:  # the quality record's measure: the worse half's p95
            return max(p95(e) for e in errors(k))

        def rel_design(k: str) -> float:  # stricter: the p95 of each design's worse half
            return p95(np.maximum(*errors(k)))
        curve.append({"n_train": n, "train_s": m.train_info_["train_s"],
                      "imbalance_abs_p95": p95(np.abs(o["imbalance"] - held["imbalance"].to_numpy())),
                      **{k: rel(f) for k, f in RELATIVE},
                      "per_design_worse_half": {k: rel_design(f) for k, f in RELATIVE}})
        print("n", n, {k: (round(v, 5) if isinstance(v, float) else v) for k, v in curve[-1].items()}, flush=True)
    extrapolation: dict[str, Any] = {}
    if len(curve) >= 2:
        ns = np.log([c["n_train"] for c in curve])
        for key in ("imbalance_abs_p95", *(k for k, _ in RELATIVE)):
            target = TARGETS[key]
            slope, icpt = np.polyfit(ns, np.log([c[key] for c in curve]), 1)
            extrapolation[key] = {"slope": float(slope), "target": target,
                                  "n_at_target": float(np.exp((np.log(target) - icpt) / slope)) if slope < 0 else None}
    default = hidden == (64, 64) and args.batch_size == 128
    name = "response_distill" + ("" if default else f"_h{'x'.join(map(str, hidden))}_b{args.batch_size}")
    write(name, {"hidden": list(hidden), "batch_size": args.batch_size, "train_space_of": man.get("name"),
                 "test": "trusted designs of " + str(args.test), "n_test": int(len(held)), "points": args.points,
                 "seed": args.seed,
                 "trusted_training_designs": int(len(train)), "balance_timing": timing,
                 "curve": curve, "extrapolation": extrapolation})
    return 0


if __name__ == "__main__":
    sys.exit(main())
