"""``generate``: sample a spec's design space, fan the chunks out, store the results.

The points are a pure function of the spec (space, sampler, seed, n_points), so a resumed run
regenerates the same points, skips every chunk that has a stored part and evaluates the rest:
no point is computed twice by the store and none is lost. Chunks are written as they arrive,
in whatever order the executor returns them; the finished dataset is sorted by point, so it
does not depend on the executor, the number of workers or interruptions.
"""

from __future__ import annotations

import os
import platform
import time
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pandas as pd

from ..errors import InputError, Problem, SolverError
from ..space import Categorical
from .executors import LocalPoolExecutor, TaskLost
from .sampling import given_strata, sample
from .spec import DatasetSpec
from .store import Store, load_dataset
from .worker import Chunk, evaluate_chunk


@dataclass(frozen=True)
class GenerateResult:
    """What a ``generate`` call did."""

    path: Path
    n_points: int
    computed_chunks: int
    skipped_chunks: int
    failed_points: int
    elapsed_s: float
    data: pd.DataFrame


def make_chunks(spec: DatasetSpec) -> tuple[list[Chunk], np.ndarray]:
    """All chunks of the spec, and the stratum of every point (its given points, if it has them)."""
    if spec.points is None:
        pts = sample(spec.space, spec.n_points, spec.seed, spec.sampler)
        stratum = pts.pop("stratum")
    else:
        pts = {k: np.asarray(v, dtype=object if isinstance(spec.space[k], Categorical) else float)
               for k, v in spec.points.items()}
        stratum = given_strata(spec.space, pts)
    ev = spec.build_evaluator()
    chunks = []
    for cid, start in enumerate(range(0, spec.n_points, spec.chunk_size)):
        idx = np.arange(start, min(start + spec.chunk_size, spec.n_points))
        settings = dict(spec.settings if ev.task_settings is None else ev.task_settings)
        chunks.append(Chunk(cid, ev.name, settings, idx, {k: v[idx] for k, v in pts.items()}))
    return chunks, stratum


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def generate(spec: DatasetSpec, out: str | Path, executor: Any = None, resume: bool = False,
             overwrite: bool = False, progress: bool = True,
             on_chunk: Callable[[dict[str, Any]], None] | None = None, check_first_chunk: bool = True) -> GenerateResult:
    """Evaluate every point of ``spec`` and store the dataset in folder ``out``.

    Parameters
    ----------
    spec : DatasetSpec
    out : path
        Dataset folder. An existing one is an error unless ``resume`` (continue it; its spec must
        be the same) or ``overwrite`` (replace it).
    executor : executor, optional
        ``InProcessExecutor``, ``LocalPoolExecutor`` (default, one worker per CPU) or
        ``DaskExecutor``; used as a context manager here.
    progress : bool
        Show a progress bar (tqdm, on stderr).
    on_chunk : callable, optional
        Called with each stored chunk's result (monitoring; an exception raised here stops the
        run like an interrupt, leaving it resumable).
    check_first_chunk : bool
        Stop a new dataset of more than one chunk whose first stored chunk has no ok point because
        the solver failed (``first_chunk_problem``: an ``InputError`` naming its status counts and
        first failure; the chunk is kept), before it spends the rest of its full-model time. False:
        evaluate every chunk whatever they give (a spec made to fail, in a test).
    """
    t0 = time.perf_counter()
    ev = spec.build_evaluator()
    chunks, stratum = make_chunks(spec)
    store = Store(out)
    manifest = _resumed(store, spec) if resume else None
    if manifest is None:
        store.check_new(overwrite)   # refused here: nothing is touched before the executor is up
    elif store.complete():
        data = load_dataset(store.path)[0]   # read back whole, and checked against the manifest
        return GenerateResult(store.path, spec.n_points, 0, len(chunks), int((data["status"] != "ok").sum()),
                              time.perf_counter() - t0, data)
    executor = executor if executor is not None else LocalPoolExecutor()
    with executor:
        # the executor is up (a scheduler reached, a pool started): only now is an old dataset replaced
        if manifest is None:
            manifest = store.create(spec, ev, len(chunks), overwrite=overwrite)
        return _evaluate(spec, store, manifest, chunks, stratum, executor, progress, on_chunk, t0,
                         check_first_chunk)


def _resumed(store: Store, spec: DatasetSpec) -> dict[str, Any]:
    """The manifest of the dataset a resumed run continues; nothing to resume is refused."""
    if not store.path.exists() or (store.path.is_dir() and not any(store.path.iterdir())):
        raise InputError(Problem("resume", str(store.path), "there is nothing to resume: the folder "
                                 f"{'does not exist' if not store.path.exists() else 'is empty'}; run without "
                                 "resume (--resume) to start the dataset"))
    manifest = store.manifest()
    if manifest.get("spec_digest") != spec.digest():
        raise InputError(Problem("spec", spec.name, f"differs from the spec of the dataset in {store.path} "
                                 "(a resumed run must use the same spec); use --force to start over"))
    return manifest


def _evaluate(spec: DatasetSpec, store: Store, manifest: dict[str, Any], chunks: list[Chunk], stratum: np.ndarray,
              executor: Any, progress: bool, on_chunk: Any, t0: float, check_first_chunk: bool = True
              ) -> GenerateResult:
    """Evaluate the chunks without a stored part on the open ``executor``; see ``generate``."""
    columns = manifest["columns"]
    done = store.done_chunks()
    todo = [c for c in chunks if c.chunk_id not in done]
    run = {"started": _now(), "executor": executor.describe(), "chunks_before": len(done), "chunks_computed": 0,
           "points_computed": 0, "eval_s": 0.0, "lost": [], "status": "running",
           "pid": os.getpid(), "host": platform.node()}  # lets a reader tell a live run from a killed one
    manifest.setdefault("runs", []).append(run)
    bar = _bar(progress, spec.n_points, sum(len(chunks[c].points) for c in done if c < len(chunks)))
    stopped = None
    try:
        store.save_manifest(manifest)
        for chunk, res in executor.map_unordered(evaluate_chunk, todo):
            if isinstance(res, TaskLost):
                run["lost"].append({"chunk": chunk.chunk_id, "error": res.error})
                continue
            if store.write_chunk(res, stratum[chunk.points], columns):
                run["chunks_computed"] += 1
                run["points_computed"] += len(chunk.points)
                run["eval_s"] += float(res["elapsed_s"])
            bar.update(len(chunk.points))
            if on_chunk is not None:
                on_chunk(res)
            if check_first_chunk and not done and len(todo) > 1 and run["chunks_computed"] == 1:
                stopped = first_chunk_problem(spec, res, store.path)
                if stopped is not None:
                    raise stopped
    except BaseException:
        why = "stopped" if stopped is not None else "interrupted"
        run["status"] = why
        _close_run(store, manifest, run, t0, why)
        raise
    finally:
        bar.close()
    if run["lost"]:
        _close_run(store, manifest, run, t0, "incomplete")
        raise SolverError(f"{len(run['lost'])} chunk(s) of {spec.name} were lost by the executor "
                          f"(first: {run['lost'][0]['error']}); the rest is stored in {store.path}: "
                          "run again with --resume")
    data = store.finish(spec.n_points)
    run["status"] = "complete"
    failed = data[data["status"] != "ok"]
    manifest["counts"] = {"points": int(len(data)), "ok": int(len(data) - len(failed)), "failed": int(len(failed))}
    # "failed" counts every point that is not ok; this says which status each has
    manifest["status_counts"] = {str(k): int(v) for k, v in data["status"].value_counts().items()}
    manifest["failures"] = [{"point": int(r.point), "status": r.status, "error": r.error}
                            for r in failed.head(50).itertuples()]
    _close_run(store, manifest, run, t0, "complete")
    return GenerateResult(store.path, spec.n_points, run["chunks_computed"], len(done), len(failed),
                          time.perf_counter() - t0, data)


def first_chunk_problem(spec: DatasetSpec, res: dict[str, Any], path: Path) -> InputError | None:
    """The error that stops a new dataset whose first stored chunk ``res`` has no ok point because
    the solver failed (a point that is not ``infeasible``: geometry that cannot be built is a
    legitimate answer), naming the chunk's status counts and its first failure's message; None when
    the chunk has an ok point or only infeasible ones."""
    status = [str(s) for s in np.asarray(res["status"], dtype=object).reshape(-1)]
    error = list(np.asarray(res["error"], dtype=object).reshape(-1))
    if "ok" in status or all(s == "infeasible" for s in status):
        return None
    counts = {k: status.count(k) for k in sorted(set(status))}
    i = next(i for i, s in enumerate(status) if s != "infeasible")
    message = str(error[i] or "no message").strip().replace("\n", " ")
    shown = ", ".join(f"{v} {k}" for k, v in counts.items())
    return InputError(Problem(
        f"dataset {spec.name}", shown,
        f"its first chunk ({len(status)} points) has no ok point: the solver failed on every buildable one "
        f"(first: {status[i]}: {message}); it is kept in {path}",
        hint="the solver settings ([settings.solver], a campaign's [solver]) cannot solve these designs: change "
             "them and start again (--force)"))


def _close_run(store: Store, manifest: dict[str, Any], run: dict[str, Any], t0: float, status: str) -> None:
    run["finished"] = _now()
    run["elapsed_s"] = time.perf_counter() - t0
    run["status"] = status
    manifest["status"] = status
    runs = manifest["runs"]
    points = sum(r.get("points_computed", 0) for r in runs)
    manifest["timing"] = {"elapsed_s": sum(r.get("elapsed_s", 0.0) for r in runs),
                          "eval_s": sum(r.get("eval_s", 0.0) for r in runs),
                          "eval_s_per_point": (sum(r.get("eval_s", 0.0) for r in runs) / points) if points else None}
    store.save_manifest(manifest)


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _bar(progress: bool, total: int, initial: int) -> Any:
    if not progress:
        return _NoBar()
    from tqdm import tqdm
    return tqdm(total=total, initial=initial, unit="pt", desc="evaluating", smoothing=0.1)
