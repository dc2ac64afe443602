"""Response surrogate: accuracy on a dataset, baselines, learning curve, training time, batch speed.

    python benchmarks/surrogate_response.py DATASET [--test DATASET] [--out benchmarks/results/surrogate_response.json]

1. accuracy: a model with the default hyper-parameters trained on DATASET (less a 20 % hold-out
   when --test is absent), its quality record on the held-out points (against the accuracy targets);
2. baselines: HistGradientBoosting and a Gaussian process on the same split (``baselines``);
3. learning curve: held-out errors against the number of training points (prefixes of DATASET);
4. training time of a 5-member model on ~5000 points: DATASET's buildable points replicated with
   1 % jitter of their unit coordinates (the responses are copied, so this measures time, not
   accuracy), on this machine's cores;
5. batch prediction: 100,000 designs drawn uniformly from the space through ``predict_all``
   (encoding, range check, exact ring quantities and feasibility, both ensembles), wall and CPU
   time, with the load average beside it (the machine is shared: CPU time is the steadier
   figure, designs per CPU-second times the cores is what 2 idle cores would give).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks._harness import random_points  # noqa: E402


def _speed(model, space, n: int = 100_000, repeats: int = 3) -> dict:
    X = random_points(space, n)
    model.predict_all({k: v[:1000] for k, v in X.items()})  # warm-up
    best_wall, best_cpu = np.inf, np.inf
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        p = model.predict_all(X)
        best_wall, best_cpu = min(best_wall, time.perf_counter() - t), min(best_cpu, time.process_time() - c)
    return {"n": n, "wall_s": best_wall, "cpu_s": best_cpu, "designs_per_s": n / best_wall,
            "designs_per_cpu_s": n / best_cpu, "feasible_fraction": float(p.feasible.mean()),
            "load_average": os.getloadavg(), "cores": len(os.sched_getaffinity(0))}


def _scaled(df, space, n: int, seed: int = 0):
    """``n`` rows resampled from the buildable rows of ``df``, unit coordinates jittered by 1 %."""
    import pandas as pd
    ok = df[df["status"] != "infeasible"].reset_index(drop=True)
    rng = np.random.default_rng(seed)
    rows = ok.iloc[rng.integers(0, len(ok), n)].reset_index(drop=True).copy()
    for v in space.continuous:
        u = np.clip(v.to_unit(rows[v.name].to_numpy(float)) + rng.normal(0, 0.01, n), 0, 1)
        rows[v.name] = v.from_unit(u)
    return pd.DataFrame(rows)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("data")
    ap.add_argument("--test")
    ap.add_argument("--out", default=str(ROOT / "benchmarks/results/surrogate_response.json"))
    ap.add_argument("--scaled-points", type=int, default=5000)
    args = ap.parse_args()
    import torch

    from webgear.physics.fileio import atomic_output
    from webgear.surrogates.response_quality import (assess_response, baselines, holdout_rows, learning_curve,
                                             response_frame, train_response)
    df, manifest, space, base = response_frame(args.data)
    hold = None if args.test else holdout_rows(len(df), 0.2, 0)
    test = args.test or (df.iloc[hold].reset_index(drop=True), manifest)
    result: dict = {"command": " ".join(sys.argv), "machine": {"platform": platform.platform(),
                    "python": platform.python_version(), "torch": torch.__version__, "cores": os.cpu_count()},
                    "data": manifest.get("name"), "n_points": len(df), "status_counts":
                    df["status"].value_counts().to_dict(), "motion_counts": df["motion"].value_counts().to_dict()}
    models = {}
    for hidden in ((64, 64), (32, 32)):
        t = time.perf_counter()
        m = train_response((df, manifest), exclude=hold, hidden=hidden)
        rec = assess_response(m, test)
        rec.pop("parity")
        models[hidden] = m
        result[f"accuracy_hidden_{hidden[0]}x{len(hidden)}"] = {"train_wall_s": time.perf_counter() - t,
                                                                "train": m.train_info_, "quality": rec}
        result[f"speed_hidden_{hidden[0]}x{len(hidden)}"] = _speed(m, space)
        print(hidden, json.dumps(rec["headline"]), result[f"speed_hidden_{hidden[0]}x{len(hidden)}"], flush=True)
    result["baselines"] = baselines(models[(64, 64)], (df, manifest), test, exclude=hold)
    train_rows = np.setdiff1d(np.arange(len(df)), hold) if hold is not None else np.arange(len(df))
    sizes = [s for s in (96, 192, len(train_rows)) if s <= len(train_rows)]
    result["learning_curve"] = learning_curve((df.iloc[train_rows].reset_index(drop=True), manifest), test, sizes)
    big = _scaled(df, space, args.scaled_points)
    t = time.perf_counter()
    m = train_response((big, manifest))
    result["training_time_scaled"] = {"n_points": args.scaled_points, "members": 5, "wall_s": time.perf_counter() - t,
                                      "regression_epochs": m.train_info_["regression"]["epochs_run"],
                                      "classifier_epochs": m.train_info_["classifier"]["epochs_run"],
                                      "load_average": os.getloadavg()}
    print("training", result["training_time_scaled"], flush=True)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_output(out, overwrite=True) as tmp:
        tmp.write_text(json.dumps(result, indent=2, default=str) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
