"""Throughput of the response data generation (dynamics.full over datasets/specs/web_design.toml).

    python benchmarks/datagen_response.py [--points 512] [--workers 2] [--designs 8]

1. End to end: ``generate`` on a process pool (sampling, design updates, model building,
   solving, storing) for the first N points of the default spec, in points and in buildable
   designs per second, with today's defaults (the LTCA reuse of ``webgear.physics.mesh.reuse`` and the
   NumPy forward of the bearing surrogate) and, in the same run, the old path (``mesh_reuse =
   false`` and the surrogate through torch, ``webgear.surrogates.bearing:bundled_torch``). The figure
   before either, 0.34 points/s, was measured at commit 990c5cf (32 points).
2. In this process, on a few buildable designs of the same spec: where a design's time goes
   (model building with and without the reuse and with either bearing engine; the solve), and
   what the Lyapunov estimate, the runouts and an operating envelope over power cost, with and
   without the reuse; the reuse's error against the direct LTCA (mesh stiffness, transmission
   error, DLC, LSC, imbalance).

The machine's load (``os.getloadavg``) is recorded before and after: on a shared 2-core
machine every figure scales with it. Writes benchmarks/results/datagen_response.json.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import webgear  # noqa: F401,E402 -- registers the bundled bearing surrogate
from _harness import machine, write  # noqa: E402
from webgear.physics.datagen import LocalPoolExecutor, generate, load_spec, sample  # noqa: E402
from webgear.physics.datagen.response import design_of, resolve_settings  # noqa: E402
from webgear.physics.dynamics.integrate import solve  # noqa: E402
from webgear.physics.dynamics.model import build_model  # noqa: E402
from webgear.physics.mesh.stiffness import mesh_excitation  # noqa: E402
from webgear.physics.plugins import load_target  # noqa: E402

SPEC = Path(__file__).resolve().parents[1] / "datasets" / "specs" / "web_design.toml"
OLD = {"options": {"mesh_reuse": False}, "bearing_loader": "webgear.surrogates.bearing:bundled_torch"}
BEFORE = {"points_per_s": 0.338, "commit": "990c5cf", "points": 32, "workers": 2}


def _end_to_end(spec, workers: int, extra: dict) -> dict:
    spec = type(spec)(**{**spec.__dict__, "settings": {**spec.settings, **extra}})
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        res = generate(spec, Path(tmp) / "ds", LocalPoolExecutor(workers), progress=False)
        wall = time.perf_counter() - t
        counts = res.data["status"].value_counts().to_dict()
    built = spec.n_points - counts.get("infeasible", 0)
    return {"wall_s": wall, "points_per_s": spec.n_points / wall, "built_designs_per_s": built / wall,
            "status_counts": counts, "settings": extra or "defaults"}


def _feasible(base, pts, n):
    out = []
    for i in range(len(pts["stratum"])):
        try:
            out.append(design_of(base, {k: v[i] for k, v in pts.items() if k != "stratum"}))
        except webgear.InputError:
            continue
        if len(out) == n:
            break
    return out


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def _per_design(spec, n: int) -> dict:
    resolved, base, opts, sol = resolve_settings(spec.settings)
    fast = opts.updated(bearing=load_target(resolved["bearing_loader"]))
    old = fast.updated(mesh_reuse=False, bearing=load_target(OLD["bearing_loader"]))
    designs = _feasible(base, sample(spec.space, 4 * n, spec.seed + 1), n)
    solve([build_model(designs[0], options=fast)], sol)  # compile, load, build the reuse basis
    per: dict = {"designs": len(designs)}
    models, t = _timed(lambda: [build_model(d, options=fast) for d in designs])
    per["build_s"] = t / n
    _, t = _timed(lambda: [build_model(d, options=fast.updated(mesh_reuse=False)) for d in designs])
    per["build_without_reuse_s"] = t / n
    old_models, t = _timed(lambda: [build_model(d, options=old) for d in designs])
    per["build_old_path_s"] = t / n   # no reuse, torch bearing
    _, t = _timed(lambda: [mesh_excitation(d, reuse=True) for d in
                           [d.updated({"operating.power_kW": 77.7}) for d in designs]])
    per["ltca_reuse_s"] = t / n
    _, t = _timed(lambda: [mesh_excitation(d) for d in [d.updated({"operating.power_kW": 77.7}) for d in designs]])
    per["ltca_direct_s"] = t / n
    r, t = _timed(lambda: solve(models, sol))
    per["solve_s"] = t / n
    per["mean_transient_periods"] = float(r.transient_periods.mean())
    per["mean_window_periods"] = float(r.window_periods.mean())
    _, t = _timed(lambda: solve(models, sol.updated(lyapunov=True)))
    per["solve_with_lyapunov_s"] = t / n
    no_runout = [d.updated({"gear_pair.errors.runout_pinion_m": 0.0, "gear_pair.errors.runout_gear_m": 0.0})
                 for d in designs]
    nr = [build_model(d, options=fast) for d in no_runout]
    r_nr, t = _timed(lambda: solve(nr, sol))
    per["solve_without_runout_s"] = t / n
    per["window_periods_without_runout"] = float(r_nr.window_periods.mean())
    powers = (60.0, 80.0, 120.0, 140.0)
    same = designs[0]
    for name, o in (("reuse", fast), ("direct", fast.updated(mesh_reuse=False))):
        _, t = _timed(lambda: [build_model(same.updated({"operating.power_kW": p}), options=o) for p in powers])
        per[f"envelope_build_per_power_{name}_s"] = t / len(powers)
    # the reuse's error against the direct LTCA, on these designs
    ro = solve(old_models, sol)
    k_err = te_err = 0.0
    for a, b in zip(models, old_models):
        for x, y in zip(a.meshes, b.meshes):
            phi = np.linspace(0, 2 * np.pi, 257)
            k_err = max(k_err, float(np.max(np.abs(x.stiffness(phi) / y.stiffness(phi) - 1))))
            te_err = max(te_err, float(np.max(np.abs(x.te(phi) - y.te(phi)))))
    per["reuse_and_numpy_bearing_error"] = {
        "note": "these designs built with the defaults vs the old path (direct LTCA, torch bearing), same solver",
        "mesh_stiffness_max_rel": k_err, "unloaded_te_max_abs_m": te_err,
        "dlc_max_rel": float(np.max(np.abs(r.dlc / ro.dlc - 1))), "lsc_max_rel": float(np.max(np.abs(r.lsc / ro.lsc - 1))),
        "imbalance_max_abs": float(np.max(np.abs(r.imbalance - ro.imbalance))),
        "same_status": bool(list(r.status) == list(ro.status))}
    return per


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=512)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--designs", type=int, default=8)
    a = ap.parse_args()
    spec = load_spec(SPEC)
    spec = type(spec)(**{**spec.__dict__, "n_points": a.points, "chunk_size": max(1, a.points // (4 * a.workers))})
    out = {"machine": machine(), "load_average_before": os.getloadavg(), "points": a.points, "workers": a.workers,
           "before": BEFORE,
           "note": "end to end includes the pool start, the imports, the kernel cache load and the surrogate "
                   "load in each worker; the old path is measured with torch on one thread per worker"}
    out["end_to_end"] = _end_to_end(spec, a.workers, {})
    out["end_to_end_old_path"] = _end_to_end(spec, a.workers, OLD)
    out["speedup_vs_old_path"] = out["end_to_end"]["points_per_s"] / out["end_to_end_old_path"]["points_per_s"]
    out["per_design_in_process"] = _per_design(spec, a.designs)
    out["load_average_after"] = os.getloadavg()
    write("datagen_response", out)


if __name__ == "__main__":
    main()
