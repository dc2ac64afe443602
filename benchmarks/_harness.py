"""Shared benchmark plumbing: machine description, best-of timing, atomic JSON output
(``webgear.physics.fileio.atomic_output``, stamped with ``webgear.physics.fileio.git_revision``)."""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any, Callable

from webgear.physics.fileio import atomic_output, git_revision

RESULTS = Path(__file__).resolve().parent / "results"


def machine() -> dict[str, Any]:
    info: dict[str, Any] = {"python": sys.version.split()[0], "platform": platform.platform(),
                            "processor": platform.processor() or platform.machine(), "cpus": os.cpu_count()}
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    info["cpu_model"] = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info["git_revision"] = git_revision()
    return info


def best_time(fn: Callable[[], Any], repeat: int = 5, number: int = 1) -> float:
    """Best wall time of ``number`` calls, over ``repeat`` trials, per call (s)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def write(name: str, payload: dict[str, Any], echo: bool = True, path: Path | None = None) -> Path:
    """Write ``payload`` (with the machine and the command) to ``results/<name>.json`` (or ``path``)
    atomically."""
    path = RESULTS / f"{name}.json" if path is None else Path(path)
    payload = {"benchmark": name, "machine": machine(), "command": " ".join([sys.executable, *sys.argv]), **payload}
    with atomic_output(path, overwrite=True) as tmp:
        tmp.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    if echo:
        print(json.dumps(payload, indent=2))
    return path


def random_points(space: Any, n: int, seed: int = 0) -> dict[str, Any]:
    """``n`` uniform points of a design space (its continuous variables from the unit cube on their
    scales, a uniform level for each categorical one), the same for a seed: the batches the
    surrogate benchmarks time."""
    import numpy as np
    rng = np.random.default_rng(seed)
    return space.from_unit(rng.random((n, len(space.continuous))),
                           {v.name: rng.integers(0, len(v.levels), n) for v in space.categorical})
