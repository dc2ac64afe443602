"""``webgear dataset generate|check|info|harmonic``: build datasets from specs, inspect them, and
add the harmonic balance's columns the response surrogate's harmonic tier learns from."""

from __future__ import annotations

import argparse
import os
import platform
import sys
from pathlib import Path
from typing import Any

import numpy as np

from webgear.physics.errors import InputError, Problem

from ._progress import note_cold_kernels
from .common import Output, Refusals, add_force_arg, check_outputs, emit_json, flags_named, print_table, wrote

# webgear.physics.datagen (scipy.stats, pyarrow) is imported inside the commands to keep every other
# webgear command quick to start


def _option_problems(args: argparse.Namespace) -> None:
    """Contradictory or out-of-range options of ``generate``, refused before the spec is read."""
    r = Refusals()
    chosen = [n for n, v in (("--workers", args.workers), ("--dask-local", args.dask_local),
                             ("--scheduler", args.scheduler), ("--in-process", args.in_process or None))
              if v is not None]
    if len(chosen) > 1:
        r.add(chosen[1], "given with " + chosen[0], "choose one way to run the evaluations")
    r.integer("--workers", args.workers, 1, 4096)
    r.integer("--dask-local", args.dask_local, 1, 4096)
    r.integer("--retries", args.retries, 0, 100)
    r.needs("--retries", args.retries is not None and args.dask_local is None and args.scheduler is None,
            "--dask-local or --scheduler", "the local pool and --in-process do not retry")
    r.conflict("--resume", "--force", args.resume and args.force,
               "--resume continues the folder, --force replaces it")
    r.done()


def _executor(args: argparse.Namespace) -> Any:
    from webgear.physics.datagen import DaskExecutor, InProcessExecutor, LocalPoolExecutor
    retries = 3 if args.retries is None else args.retries
    with flags_named({"workers": "--workers", "dask_local": "--dask-local", "scheduler": "--scheduler"}):
        if args.in_process:
            return InProcessExecutor()
        if args.scheduler is not None:
            return DaskExecutor(scheduler=args.scheduler, retries=retries)
        if args.dask_local is not None:
            return DaskExecutor(local_workers=args.dask_local, retries=retries)
        return LocalPoolExecutor(args.workers)


def default_out(name: str) -> Path:
    """``datasets/out/<name>``, refused unless it stays inside ``datasets/out`` (the spec's name
    check already allows only plain names; this is the second lock on the same door)."""
    root = (Path("datasets") / "out").resolve()
    out = (root / name).resolve()
    if out.parent != root:
        raise InputError(Problem("dataset.name", name, "must name a folder inside datasets/out"))
    return Path("datasets") / "out" / name


def _generate(args: argparse.Namespace) -> int:
    from webgear.physics.datagen import generate, load_spec
    _option_problems(args)
    with flags_named({"file": "spec"}):
        spec = load_spec(args.spec)  # every problem of the spec is reported before any work
    out = Path(args.out) if args.out else default_out(spec.name)
    check_outputs(args.force, Output("--out", out, folder=True, reuse=args.resume))
    executor = _executor(args)
    if spec.evaluator.startswith("dynamics."):
        note_cold_kernels()
    with flags_named({"resume": "--resume", "output": "--out", "scheduler": "--scheduler"}):
        res = generate(spec, out, executor, resume=args.resume, overwrite=args.force, progress=not args.json)
    wrote(res.path, "dataset folder")
    counts = {str(k): int(v) for k, v in res.data["status"].value_counts().items()}
    summary = {"path": str(res.path), "points": res.n_points, "computed_chunks": res.computed_chunks,
               "skipped_chunks": res.skipped_chunks, "failed_points": res.failed_points, "status_counts": counts,
               "elapsed_s": res.elapsed_s}
    statuses = ", ".join(f"{v} {k}" for k, v in sorted(counts.items(), key=lambda kv: (kv[0] != "ok", kv[0])))
    if args.json:
        emit_json(summary)
    else:
        print(f"dataset '{spec.name}': {res.n_points} points in {res.path} ({res.computed_chunks} chunks computed, "
              f"{res.skipped_chunks} already stored; {statuses}) in {res.elapsed_s:.1f} s")
    if res.n_points and not counts.get("ok"):
        print(f"webgear: error: no point of '{spec.name}' is ok ({statuses}): the dataset in {res.path} holds "
              "no result to learn from; 'webgear dataset info' lists the reasons", file=sys.stderr)
        return 1
    return 0


def _check(args: argparse.Namespace) -> int:
    from webgear.physics.datagen import load_spec
    from webgear.physics.datagen.spec import memory_bytes
    with flags_named({"file": "spec"}):
        spec = load_spec(args.spec)
    ev = spec.build_evaluator()
    info = {"valid": True, "name": spec.name, "evaluator": ev.name, "settings": ev.settings,
            "n_points": spec.n_points, "memory_bytes": memory_bytes(spec, ev), "variables": spec.space.to_dict(),
            "outputs": ev.outputs}
    if args.json:
        emit_json(info)
    else:
        print(f"{args.spec}: valid spec '{spec.name}', {spec.n_points} points of {ev.name} over "
              f"{', '.join(spec.space.names)} (about {info['memory_bytes'] / 2**20:.3g} MiB of memory to generate)")
    return 0


def dataset_info(path: str | Path) -> dict[str, Any]:
    """Counts, column ranges, failures and the manifest of a dataset folder."""
    from webgear.physics.datagen import Store, load_dataset
    df, manifest = load_dataset(path, complete=False)
    folder = Path(path).parent if Path(path).is_file() else Path(path)
    damage = Store(folder).damage(manifest)
    ok = df[df["status"] == "ok"] if len(df) else df
    ranges: dict[str, Any] = {}
    for name, meta in manifest["columns"].items():
        if meta["role"] not in ("input", "output") or name not in df:
            continue
        col = ok[name] if meta["role"] == "output" else df[name]
        if meta["dtype"] == "string":
            ranges[name] = {"unit": meta["unit"], "counts": {str(k): int(v) for k, v in col.value_counts().items()}}
        elif len(col):
            v = col.to_numpy(dtype=float)
            ranges[name] = {"unit": meta["unit"], "min": float(np.min(v)), "max": float(np.max(v))}
    failed = df[df["status"] != "ok"] if len(df) else df
    return {"path": str(path), "name": manifest["name"], "status": damage or run_status(manifest),
            "points": int(manifest["n_points"]), "stored": int(len(df)), "ok": int(len(ok)), "failed": int(len(failed)),
            "failures": [{"point": int(r.point), "error": r.error} for r in failed.head(10).itertuples()],
            "ranges": ranges, "manifest": {k: v for k, v in manifest.items() if k not in ("columns", "failures")}}


def run_status(manifest: dict[str, Any]) -> str:
    """The manifest's status, except that a run recorded as "running" whose process is gone (killed,
    machine restarted) is "interrupted": only a live process on this host is called running."""
    status = manifest.get("status", "unknown")
    if status != "running":
        return status
    run = (manifest.get("runs") or [manifest.get("created_by") or {}])[-1]
    pid, host = run.get("pid"), run.get("host")
    if pid is None:
        return "running or interrupted (no process recorded)"
    if host != platform.node():
        return f"running on {host} (pid {pid}), or interrupted"
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return "interrupted (its process is gone; continue with --resume)"
    except PermissionError:  # alive, owned by someone else
        pass
    return "running"


def _info(args: argparse.Namespace) -> int:
    with flags_named({"dataset": "path"}):
        info = dataset_info(args.path)
    if args.json:
        emit_json(info)
        return 0
    m = info["manifest"]
    print(f"dataset '{info['name']}' ({info['path']}): {info['status']}, {info['stored']} of {info['points']} "
          f"points stored, {info['ok']} ok, {info['failed']} failed")
    print(f"  evaluator {m['evaluator']['name']}, settings {m['evaluator']['settings']}")
    print(f"  sampler {m['sampler']}, seed {m['seed']}, webgear {m['webgear_version']}, git {m['git_revision']}")
    t = m.get("timing") or {}
    if t.get("eval_s_per_point"):
        print(f"  {len(m['runs'])} run(s), {t['elapsed_s']:.1f} s wall, {t['eval_s_per_point'] * 1e3:.3g} ms of "
              "evaluation per point")
    rows = []
    for name, r in info["ranges"].items():
        if "counts" in r:
            rows.append([name, ", ".join(f"{k}: {v}" for k, v in r["counts"].items()), "", r["unit"]])
        else:
            rows.append([name, r["min"], r["max"], r["unit"]])
    print_table(["column", "min", "max", "unit"], rows)
    for f in info["failures"]:
        print(f"  failed point {f['point']}: {f['error']}")
    return 0


def _harmonic(args: argparse.Namespace) -> int:
    import time

    from webgear.surrogates.response_harmonic import harmonic_dataset, harmonic_file
    if args.workers is not None and args.workers < 1:
        raise InputError(Problem("--workers", args.workers, "must be an integer >= 1"))
    with flags_named({"dataset": "path", "data": "path"}):
        from webgear.surrogates.response_quality import response_frame
        df, _, _, _ = response_frame(args.path)
    target = harmonic_file(args.path)
    existed = target.exists()
    t = time.perf_counter()
    out = harmonic_dataset(args.path, workers=args.workers, progress=not args.json)
    if not existed:
        wrote(out, "harmonic-balance columns")
    from webgear.physics.fileio import read_parquet
    hb = read_parquet(out, "path", f"delete {out} and run 'webgear dataset harmonic {args.path}' again")
    n_ok = int(hb["hb_dlc_1"].notna().sum())
    info = {"dataset": str(args.path), "file": str(out), "designs": len(hb), "computed": n_ok,
            "refused": len(hb) - n_ok, "infeasible_points": int(len(df) - len(hb)), "reused": existed,
            "elapsed_s": time.perf_counter() - t}
    if args.json:
        emit_json(info)
        return 0
    print(f"{out}: the harmonic balance of {n_ok} buildable designs ({info['refused']} refused by the model, "
          f"{info['infeasible_points']} infeasible points skipped)" + (", already there" if existed else
                                                                     f", {info['elapsed_s']:.0f} s"))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear dataset`` and its subcommands to the command parser."""
    p = sub.add_parser("dataset", help="generate datasets from specs and inspect them")
    s = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    g = s.add_parser("generate", help="evaluate a dataset spec into a Parquet dataset (resumable)",
                     description="Sample the spec's design space (scrambled Sobol' or Latin hypercube, stratified "
                                 "over categorical variables, seeded), evaluate the points in chunks on a local "
                                 "process pool (default), in this process, or on a Dask cluster, and store them as "
                                 "Parquet with a JSON manifest. An interrupted run continues with --resume; no "
                                 "stored point is computed again. Failed points are kept with their error.")
    g.add_argument("spec", help="dataset spec TOML (see datasets/specs/)")
    g.add_argument("--out", help="dataset folder (default datasets/out/<name>; a missing parent is created)")
    g.add_argument("--workers", type=int, help="local worker processes (default: one per CPU)")
    g.add_argument("--dask-local", type=int, metavar="N", help="start a Dask LocalCluster with N workers")
    g.add_argument("--scheduler", metavar="URL", help="use a running Dask scheduler, e.g. tcp://host:8786")
    g.add_argument("--in-process", action="store_true", help="evaluate sequentially in this process")
    g.add_argument("--retries", type=int, help="Dask retries of a task that raised (default 3; Dask only)")
    g.add_argument("--resume", action="store_true", help="continue an interrupted run in the same folder")
    add_force_arg(g, "an existing dataset folder (not with --resume)")
    g.add_argument("--json", action="store_true", help="machine-readable summary (no progress bar)")
    g.set_defaults(func=_generate)
    c = s.add_parser("check", help="check a dataset spec without evaluating anything",
                     description="Report every problem of a spec (unknown keys, empty or reversed ranges, variables "
                                 "the physics does not know or needs, a name that is not a plain folder name, a size that does "
                                 "not fit in this machine's memory) without evaluating a point.")
    c.add_argument("spec", help="dataset spec TOML")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.set_defaults(func=_check)
    i = s.add_parser("info", help="counts, ranges, failures and manifest of a dataset",
                     description="Summarise a dataset folder (complete or interrupted): points stored, failed, the "
                                 "range of every column with its unit, the first failures, and the manifest.")
    i.add_argument("path", help="dataset folder")
    i.add_argument("--json", action="store_true", help="machine-readable output")
    i.set_defaults(func=_info)
    h = s.add_parser("harmonic", help="add the harmonic balance of every buildable point (for train response --harmonic)",
                     description="Solve the linear harmonic balance (webgear.physics.dynamics.harmonic: the model linearised at "
                                 "its static solution, Hill's method over 8 mesh harmonics, 96 samples a mesh cycle) "
                                 "of every buildable point of a dynamics.full dataset, with the dataset's own settings, "
                                 "and store its outputs beside the data (harmonic_s96_p8.parquet). The response "
                                 "surrogate's harmonic tier (webgear train response --harmonic) learns from them. "
                                 "Resumable: chunks of 512 points are kept as they finish, and an interrupted run "
                                 "continues where it stopped. About 30 ms a design per worker.")
    h.add_argument("path", help="dataset folder (evaluator dynamics.full)")
    h.add_argument("--workers", type=int, help="worker processes (default: one per CPU)")
    h.add_argument("--json", action="store_true", help="machine-readable summary (no progress bar)")
    h.set_defaults(func=_harmonic)
