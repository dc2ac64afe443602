"""Exact ring quantities + feasibility of a batch (``webgear.physics.ring_batch``) against the per-design
path (``design_of`` + ``analytic_of``/``ring_summary``), for the default spec's variables
(datasets/specs/web_design.toml). One core (numba and BLAS pinned to one thread). Records the
agreement (largest relative difference per quantity, feasible-flag agreement and the reasons) on
``N_AGREE`` sampled points and the throughput of both paths. Writes benchmarks/results/ring_batch.json.

    PYTHONPATH=. python benchmarks/ring_batch.py
"""

from __future__ import annotations

import collections
import math
import os
import sys
import time
from pathlib import Path

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

import webgear  # noqa: E402,F401 -- registers the bearing the spec names
from benchmarks._harness import best_time, write  # noqa: E402
from webgear.physics.datagen.response import analytic_of, design_of  # noqa: E402
from webgear.physics.datagen.sampling import sample  # noqa: E402
from webgear.physics.datagen.spec import load_spec  # noqa: E402
from webgear.physics.design import shipped_design  # noqa: E402
from webgear.physics.errors import InputError  # noqa: E402
from webgear.physics.ring_batch import exact_batch  # noqa: E402
from webgear.physics.summary import ring_summary  # noqa: E402

N_AGREE, N_SPEED, N_PER_DESIGN = 400, 1 << 20, 40


def per_design(base, point):
    try:
        d = design_of(base, point)
    except InputError as err:
        return None, tuple(sorted({p.field for p in err.problems}))
    s = ring_summary(d)
    return {**analytic_of(d), "ring_spline_clearance_rad": math.radians(s["spline_clearance_deg"]),
            "ring_rim_backup_ratio": s["rim_backup_ratio"]}, ()


def main() -> None:
    spec = load_spec(Path(__file__).resolve().parents[1] / "datasets" / "specs" / "web_design.toml")
    base = shipped_design("located")
    X = {k: v for k, v in sample(spec.space, N_AGREE, seed=2024).items() if k != "stratum"}
    q, ok, why = exact_batch(base, X)
    worst: dict = collections.defaultdict(float)
    agree, reasons = 0, collections.Counter()
    for i in range(N_AGREE):
        ref, fields = per_design(base, {k: v[i] for k, v in X.items()})
        agree += ok[i] == (ref is not None)
        if ref is None:
            reasons[", ".join(fields)] += 1
            continue
        for k, v in ref.items():
            key = f"{X['ring.load_path'][i]}/{k}"
            worst[key] = max(worst[key], abs(q[k][i] / v - 1) if k != "ring_shear_stress_margin"
                             else abs(q[k][i] - v) / max(abs(v), 1.0))
    big = {k: np.tile(v, N_SPEED // N_AGREE + 1)[:N_SPEED] for k, v in X.items()}
    t_batch = best_time(lambda: exact_batch(base, big), repeat=3) / N_SPEED
    pts = [{k: v[i] for k, v in X.items()} for i in range(N_PER_DESIGN)]
    t_one = best_time(lambda: [per_design(base, p) for p in pts], repeat=2) / N_PER_DESIGN
    write("ring_batch", {
        "what": "exact ring quantities + feasibility of web_design.toml points, one core",
        "load_average_1min": os.getloadavg()[0],
        "agreement": {"points": N_AGREE, "feasible_flag_agrees": int(agree), "infeasible_reasons": dict(reasons),
                      "max_rel_diff": dict(sorted(worst.items())),
                      "note": "margin: |difference| / max(|margin|, 1)"},
        "batch_rows": N_SPEED, "batch_s_per_design": t_batch, "batch_designs_per_s": 1.0 / t_batch,
        "per_design_s": t_one, "per_design_designs_per_s": 1.0 / t_one, "speedup_vs_per_design": t_one / t_batch})
    print(f"agree {agree}/{N_AGREE}; max rel {max(worst.values()):.2e}; batch {1 / t_batch:.3g}/s; "
          f"per design {1 / t_one:.3g}/s; x{t_one / t_batch:.0f}")


if __name__ == "__main__":
    main()
