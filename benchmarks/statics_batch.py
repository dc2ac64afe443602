"""Speed of webgear.physics.statics_batch.static_batch against the per-design statics (build_model).

    PYTHONPATH=. python benchmarks/statics_batch.py   -> benchmarks/results/statics_batch.json

One core (BLAS and numba threads 1). The per-design reference is build_model (mesh_reuse, short bearing: the
LTCA basis kept, so the build is mostly the LTCA sweep of the row's bore and load) and
solve_statics alone on an assembled model.
"""

from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import json  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import webgear  # noqa: E402,F401
from webgear.physics.datagen.response import design_of  # noqa: E402
from webgear.physics.datagen.sampling import sample  # noqa: E402
from webgear.physics.datagen.spec import load_spec  # noqa: E402
from webgear.physics.design import shipped_design  # noqa: E402
from webgear.physics.dynamics.model import build_model  # noqa: E402
from webgear.physics.dynamics.settings import ModelOptions  # noqa: E402
from webgear.physics.dynamics.statics import solve_statics  # noqa: E402
from webgear.physics.statics_batch import static_assembly, static_batch  # noqa: E402
from webgear.physics.statics_table import space_table  # noqa: E402


def main(n: int = 2 ** 16, n_ref: int = 40) -> dict:
    base = shipped_design("located")
    opt = ModelOptions(mesh_reuse=True, bearing="short")
    spec = load_spec("datasets/specs/web_design.toml")
    low = {v.name: v.low for v in spec.space.continuous}
    high = {v.name: v.high for v in spec.space.continuous}
    t = time.perf_counter()
    table = space_table(base, opt, low, high)
    t_table = time.perf_counter() - t
    X = {k: v for k, v in sample(spec.space, n, seed=5).items() if k != "stratum"}
    a = static_assembly(base, opt)
    static_batch(base, {k: v[:1000] for k, v in X.items()}, table, options=opt, assembly=a)
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        r = static_batch(base, X, table, options=opt, assembly=a)
        best = min(best, time.perf_counter() - t)
    built, t_build, t_solve = 0, 0.0, 0.0
    for i in range(n_ref):
        if not r["static_ok"][i]:
            continue
        d = design_of(base, {k: v[i] for k, v in X.items()})
        t = time.perf_counter()
        m = build_model(d, options=opt)
        t_build += time.perf_counter() - t
        t = time.perf_counter()
        solve_statics(m)
        t_solve += time.perf_counter() - t
        built += 1
    per_batch = best / n
    return {"rows": n, "feasible_rows": int(r["static_ok"].sum()), "batch_s": best,
            "designs_per_s": n / best, "table_build_s": t_table,
            "build_model_s_per_design": t_build / built, "solve_statics_s_per_design": t_solve / built,
            "speedup_vs_build_model": (t_build / built) / per_batch,
            "speedup_vs_solve_statics": (t_solve / built) / per_batch,
            "note": "one core, machine shared with other jobs; per-design times over the feasible rows of the first "
                    f"{n_ref}"}


if __name__ == "__main__":
    out = main()
    path = Path(__file__).parent / "results" / "statics_batch.json"
    with tempfile.NamedTemporaryFile("w", dir=path.parent, delete=False, suffix=".tmp") as f:
        json.dump(out, f, indent=2)
    os.replace(f.name, path)
    print(json.dumps(out, indent=2))
