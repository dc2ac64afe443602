"""The cost of batch-independent inference: the shipped fast tier's ``predict_all`` with its
float64 fixed-shape networks against the earlier float32 ones (kept here, not in the package).

    PYTHONPATH=. python benchmarks/response_dtype.py [--n 100000] [--repeat 10]
        -> benchmarks/results/response_dtype.json

One process, one model, the same designs (drawn uniformly from the model's space, seeded): the
two network sets are swapped in turn, ``repeat`` times each, interleaved (the machine may be
shared: the best of each is kept, the load average beside them). Both times: ``n`` designs in one
batch, and one design alone. Beside them, how far a design's prediction alone is from its
prediction in the batch with each (the float32 path: up to ~1e-7 relative; the float64 one: 0).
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


class Float32Ensemble:
    """The earlier forward pass: float32, blocks of 4096 rows (the last one shorter)."""

    BLOCK = 4096

    def __init__(self, net: Any):
        self.weights = [np.ascontiguousarray(w, dtype=np.float32) for w in net.weights]
        self.biases = [np.ascontiguousarray(b, dtype=np.float32) for b in net.biases]
        M, d, h = self.weights[0].shape
        self._w0 = np.ascontiguousarray(self.weights[0].transpose(1, 0, 2).reshape(d, M * h))
        self._b0 = np.ascontiguousarray(self.biases[0].transpose(1, 0, 2).reshape(1, M * h))
        self.members = M

    def __call__(self, F: np.ndarray) -> np.ndarray:
        from concurrent.futures import ThreadPoolExecutor

        from threadpoolctl import threadpool_limits
        F = np.ascontiguousarray(F, dtype=np.float32)
        out = np.empty((self.members, len(F), self.weights[-1].shape[2]), dtype=np.float32)
        starts = range(0, len(F), self.BLOCK)

        def run(i: int) -> None:
            with np.errstate(over="ignore"):
                self._block(F[i:i + self.BLOCK], out[:, i:i + self.BLOCK])

        with threadpool_limits(1, user_api="blas"):
            with ThreadPoolExecutor(min(len(starts), len(os.sched_getaffinity(0))) or 1) as pool:
                list(pool.map(run, starts))
        return out

    def _block(self, x: np.ndarray, out: np.ndarray) -> None:
        M, h, last = self.members, self.weights[0].shape[2], len(self.weights) - 1
        z0 = x @ self._w0
        z0 += self._b0
        _silu32(z0)
        for m in range(M):
            z = z0[:, m * h:(m + 1) * h]
            for j in range(1, last + 1):
                z = z @ self.weights[j][m]
                z += self.biases[j][m]
                if j < last:
                    _silu32(z)
            out[m] = z


def _silu32(x: np.ndarray) -> None:
    t = np.negative(x)
    np.exp(t, out=t)
    t += 1.0
    np.reciprocal(t, out=t)
    x *= t


def _alone_vs_batch(model: Any, X: dict, rows: np.ndarray) -> float:
    """Largest relative difference of the mean between a design alone and in the batch."""
    big = model.predict_all(X).mean
    worst = 0.0
    for i in rows:
        one = model.predict_all({k: v[i:i + 1] for k, v in X.items()}).mean[0]
        ok = np.isfinite(one) & (one != 0)
        if ok.any():
            worst = max(worst, float(np.max(np.abs(one[ok] - big[i][ok]) / np.abs(big[i][ok]))))
    return worst


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=10)
    args = ap.parse_args()
    import webgear
    model = webgear.bundled_response()
    space = model.space
    X = random_points(space, args.n)
    one = {k: v[:1] for k, v in X.items()}
    nets = {"float64": (model.reg_, model.cls_), "float32": (Float32Ensemble(model.reg_), Float32Ensemble(model.cls_))}
    best = {k: {"batch_s": np.inf, "one_design_s": np.inf} for k in nets}
    model.predict_all({k: v[:1000] for k, v in X.items()})  # warm-up: numba's cache, the pools
    load_before = os.getloadavg()
    for _ in range(args.repeat):
        for name, (reg, cls_) in nets.items():
            model.reg_, model.cls_ = reg, cls_
            t = time.perf_counter()
            model.predict_all(X)
            best[name]["batch_s"] = min(best[name]["batch_s"], time.perf_counter() - t)
            t = time.perf_counter()
            for _ in range(20):
                model.predict_all(one)
            best[name]["one_design_s"] = min(best[name]["one_design_s"], (time.perf_counter() - t) / 20)
    load_after = os.getloadavg()
    sample = {k: v[:2000] for k, v in X.items()}
    rows = np.flatnonzero(model.predict_all(sample).feasible)[:50]
    for name, (reg, cls_) in nets.items():
        model.reg_, model.cls_ = reg, cls_
        best[name]["designs_per_s"] = args.n / best[name]["batch_s"]
        best[name]["alone_vs_batch_max_relative"] = _alone_vs_batch(model, sample, rows)
    model.reg_, model.cls_ = nets["float64"]
    write("response_dtype", {
        "designs": args.n, "repeats": args.repeat, "cores": len(os.sched_getaffinity(0)),
        "load_average_before": load_before, "load_average_after": load_after, **best,
        "float64_over_float32_throughput": best["float64"]["designs_per_s"] / best["float32"]["designs_per_s"],
        "target_designs_per_s": 100_000, "target_met": bool(best["float64"]["designs_per_s"] >= 100_000)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
