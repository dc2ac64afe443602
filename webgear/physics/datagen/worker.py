"""The unit of work sent to an executor: evaluate one chunk of points.

A chunk is evaluated as one batch; if the batch raises, its points are evaluated one by one so
that a single bad point fails alone. A failed point keeps its inputs, gets ``status =
"failed"`` and the error text, and null outputs: it is recorded, never dropped. Non-finite
outputs count as failures (a NaN never enters a dataset as a value).

An evaluator that declares ``labels`` or ``nullable`` outputs (``dynamics.full``) reports a status
and an error text per point itself (``infeasible``, ``not_steady``, ``diverged``...); they are
kept as they are, and only a point with a result status (ok, not_steady) and a non-finite output
that must exist is turned into ``failed``.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from typing import Any

import numpy as np

from .evaluators import get_evaluator


@dataclass(frozen=True)
class Chunk:
    """Plain data describing one task: which points, their input values, which physics."""

    chunk_id: int
    evaluator: str
    settings: dict[str, Any]
    points: np.ndarray                 # global point indices
    values: dict[str, np.ndarray]      # input name -> values


def _error_text(err: BaseException) -> str:
    last = traceback.extract_tb(err.__traceback__)[-1:] if err.__traceback__ else []
    where = f" [{last[0].filename.rsplit('/', 1)[-1]}:{last[0].lineno}]" if last else ""
    return f"{type(err).__name__}: {err}{where}"


def _one(ev, values: dict[str, np.ndarray], outputs: list[str]) -> tuple[dict[str, np.ndarray], str | None]:
    try:
        res = ev(values)
        arr = {k: np.asarray(res[k], dtype=float).reshape(-1) for k in outputs}
    except Exception as err:  # a physics failure is data: record it with its message
        return {}, _error_text(err)
    bad = [k for k in outputs if not np.all(np.isfinite(arr[k]))]
    if bad:
        return arr, f"non-finite output: {', '.join(bad)}"
    return arr, None


# statuses whose outputs are results (the rest -- infeasible, diverged, failed -- may be null)
RESULT_STATUSES = ("ok", "not_steady")


def _per_point(ev, res: dict[str, Any], outputs: list[str], n: int) -> tuple[dict, np.ndarray, np.ndarray, dict]:
    """Columns of an evaluator that reports a status and an error per point (``dynamics.full``):
    its statuses are kept; a point with a result status but a non-finite output that must exist
    becomes ``failed``, naming the outputs."""
    cols = {k: np.asarray(res[k], dtype=float).reshape(-1).copy() for k in outputs}
    status = np.asarray(res["status"], dtype=object).reshape(-1).copy()
    error = np.asarray(res["error"], dtype=object).reshape(-1).copy()
    labels = {k: np.asarray(res[k], dtype=object).reshape(-1) for k in ev.labels}
    for i in range(n):
        if status[i] in RESULT_STATUSES:
            bad = [k for k in outputs if k not in ev.nullable and not np.isfinite(cols[k][i])]
            if bad:
                status[i], error[i] = "failed", f"non-finite output: {', '.join(bad)}"
    return cols, status, error, labels


def evaluate_chunk(chunk: Chunk) -> dict[str, Any]:
    """Evaluate ``chunk``; returns columns (inputs, outputs, ``status``, ``error``) and timing."""
    t0 = time.perf_counter()
    # a fresh evaluator per chunk: solvers that warm-start from their previous call would
    # otherwise make a chunk's values depend on what its worker evaluated before, i.e. on the
    # scheduling; this way a dataset is bit-identical whatever the executor or interruptions
    ev = get_evaluator(chunk.evaluator, chunk.settings, fresh=True)
    outputs = list(ev.outputs)
    n = len(chunk.points)
    if ev.labels or ev.nullable:  # an evaluator with statuses of its own never raises for a point
        cols, status, error, labels = _per_point(ev, ev(chunk.values), outputs, n)
        return {"chunk_id": chunk.chunk_id, "point": chunk.points, "values": chunk.values, "outputs": cols,
                "labels": labels, "status": status, "error": error, "elapsed_s": time.perf_counter() - t0}
    cols = {k: np.full(n, np.nan) for k in outputs}
    status = np.array(["ok"] * n, dtype=object)
    error = np.array([None] * n, dtype=object)
    res, err = _one(ev, chunk.values, outputs)
    if err is None:
        cols = res
    else:
        for i in range(n):  # isolate the failing points
            r, e = _one(ev, {k: v[i:i + 1] for k, v in chunk.values.items()}, outputs)
            if e is None:
                for k in outputs:
                    cols[k][i] = r[k][0]
            else:
                status[i], error[i] = "failed", e
    return {"chunk_id": chunk.chunk_id, "point": chunk.points, "values": chunk.values, "outputs": cols,
            "status": status, "error": error, "elapsed_s": time.perf_counter() - t0}
