"""Batch prediction of the shipped response surrogate: designs per second (target: >= 100,000/s).

    PYTHONPATH=. python benchmarks/response_batch.py [--n 100000]   -> benchmarks/results/response_batch.json

100,000 designs drawn uniformly from the model's space (seeded) go through ``predict_all``:
encoding and range check, the exact ring quantities and feasibility (``webgear.physics.ring_batch``), the
batched exact statics (``webgear.physics.statics_batch``), both ensembles. Best of 5, wall and CPU time,
the load average beside them (the machine may be shared).

Baseline in the same run: the statics' earlier state iteration, stacked numpy matrices and
``numpy.linalg.solve`` in blocks on a thread pool (kept here, not in the package), patched in for
the same 100,000 designs; the predictions of both paths are compared (they agree to round-off:
the two LU solves round differently).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import random_points, write  # noqa: E402


def _lapack_solve(a: Any, params: np.ndarray, force: np.ndarray, block: int = 4096) -> np.ndarray:
    m = a.K_fixed.shape[0]
    P = a.patterns.reshape(len(a.patterns), m * m)
    u = np.empty_like(force)

    def run(s: int) -> None:
        p = params[s:s + block]
        K = (p @ P).reshape(-1, m, m)
        K += a.K_fixed
        d = 1.0 / np.sqrt(np.einsum("nii->ni", K))
        K *= d[:, :, None]
        K *= d[:, None, :]
        u[s:s + block] = d * np.linalg.solve(K, (force[s:s + block] * d)[..., None])[..., 0]

    from concurrent.futures import ThreadPoolExecutor

    from threadpoolctl import threadpool_limits
    with threadpool_limits(1, user_api="blas"), ThreadPoolExecutor(len(os.sched_getaffinity(0))) as pool:
        list(pool.map(run, range(0, len(force), block)))
    return u


def lapack_iterate_states(a, k_spring, km, e, t_in, clearance, spline, max_iter: int = 20):
    """The earlier ``webgear.physics.statics_solve.iterate_states``: all rows at once, re-solving the rows
    whose states changed."""
    from webgear.physics.statics_solve import _outputs
    n, b, ks = len(t_in), a.half_backlash_m, a.spline_k_Nm_per_rad
    contact = np.ones((n, 2), np.int8)
    engaged = np.zeros((n, 2), np.int8)
    u = np.zeros((n, a.K_fixed.shape[0]))
    status = np.zeros(n, np.int8)
    active = np.arange(n)
    for _ in range(max_iter):
        dead = np.all(contact[active] == 0, axis=1)
        status[active[dead]] = 3
        active = active[~dead]
        if active.size == 0:
            break
        c, s = contact[active], engaged[active]
        on = c != 0
        params = np.concatenate([k_spring[active], km[active] * on, ks * (s != 0)], axis=1)
        f = a.f_fixed + t_in[active, None] * a.f_per_torque
        f = f + ((km[active] * on * (e[active] + c * b)) @ a.h)
        f = f + ((s * (ks * clearance[active])[:, None]) @ a.spline_vec)
        ua = _lapack_solve(a, params, f)
        u[active] = ua
        x = ua @ a.h.T - e[active]
        nc = np.where(x > b, 1, np.where(x < -b, -1, 0)).astype(np.int8)
        w = ua[:, a.windup[:, 0]] - ua[:, a.windup[:, 1]]
        cl = clearance[active, None]
        ne = (np.where(w > cl, 1, np.where(w < -cl, -1, 0)) if spline else np.zeros_like(w)).astype(np.int8)
        changed = np.any(nc != c, axis=1) | np.any(ne != s, axis=1)
        contact[active], engaged[active] = nc, ne
        active = active[changed]
    else:
        status[active] = 4
    return _outputs(a, u, contact, engaged, status, km, e)


def _timed(fn, repeat: int) -> tuple[float, float, Any]:
    best_wall, best_cpu, out = np.inf, np.inf, None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        best_wall, best_cpu = min(best_wall, time.perf_counter() - t), min(best_cpu, time.process_time() - c)
    return best_wall, best_cpu, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    import webgear.physics.statics_batch as sb
    import webgear
    from webgear.surrogates.response_exact import exact_columns

    model = webgear.bundled_response()
    space = model.space
    X = random_points(space, args.n)
    model.predict_all({k: v[:1000] for k, v in X.items()})  # warm-up: numba's cache, the pools
    load_before = os.getloadavg()
    wall, cpu, p = _timed(lambda: model.predict_all(X), args.repeat)
    cols = model.values(X)
    exact, feasible, _ = exact_columns(model.base, cols, model.mesh)
    stages = {"exact_s": _timed(lambda: exact_columns(model.base, cols, model.mesh), args.repeat)[0],
              "statics_s": _timed(lambda: model.statics(cols, exact, feasible), args.repeat)[0]}
    st = model.statics(cols, exact, feasible)
    F = model.features(cols, exact, st, checked=True)[feasible]
    stages["regression_ensemble_s"] = _timed(lambda: model._mean_std(F, model.offsets(st)[feasible]), args.repeat)[0]
    stages["classifier_ensemble_s"] = _timed(lambda: model._proba(F), args.repeat)[0]
    current = sb.iterate_states
    try:
        sb.iterate_states = lapack_iterate_states
        b_wall, b_cpu, pb = _timed(lambda: model.predict_all(X), args.repeat)
        b_statics = _timed(lambda: model.statics(cols, exact, feasible), args.repeat)[0]
    finally:
        sb.iterate_states = current
    ok = np.isfinite(p.mean) & np.isfinite(pb.mean)
    d = np.abs(p.mean - pb.mean)
    diff = {"max_absolute": float(np.max(d[ok])),
            "max_relative_where_above_1e-3": float(np.max((d / np.abs(pb.mean))[ok & (np.abs(pb.mean) > 1e-3)])),
            "probabilities_max_absolute": float(np.nanmax(np.abs(p.proba - pb.proba)))}
    write("response_batch", {
        "designs": args.n, "feasible_fraction": float(p.feasible.mean()),
        "cores": len(os.sched_getaffinity(0)), "load_average_before": load_before, "load_average_after": os.getloadavg(),
        "predict_all": {"wall_s": wall, "cpu_s": cpu, "designs_per_s": args.n / wall},
        "stages": stages,
        "baseline_lapack_statics": {"wall_s": b_wall, "cpu_s": b_cpu, "designs_per_s": args.n / b_wall,
                                    "statics_s": b_statics},
        "speedup_vs_baseline": b_wall / wall, "statics_speedup_vs_baseline": b_statics / stages["statics_s"],
        "difference_of_predictions": diff,
        "target_designs_per_s": 100_000, "target_met": bool(args.n / wall >= 100_000)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
