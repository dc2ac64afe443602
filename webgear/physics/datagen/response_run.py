"""The batch step of ``dynamics.full``: points -> designs -> models -> one solve -> columns.

Each point is built on its own (an unbuildable design is ``infeasible``, a model that raises is
``failed``, both with the error text); the buildable models are solved together in one batch
(the compiled kernel runs the batch in one call); should the batch raise, each model is solved
alone so that one bad model fails alone. Returns the output columns plus ``status``, ``error``
and the ``motion`` label, one entry per point (see ``webgear.physics.datagen.worker``).
"""

from __future__ import annotations

import math
import multiprocessing
import sys
from typing import Any, Mapping

import numpy as np

from ..errors import InputError, WebgearError
from ..space import DesignSpace
from .evaluator import Evaluator
from .response import (ANALYTIC_OUTPUTS, DOMAIN, GROUPS, LABELS, NULLABLE, RESPONSE_OUTPUTS, analytic_of,
                       design_of, material_problems, resolve_settings, response_columns)


def _text(err: BaseException) -> str:
    return f"{type(err).__name__}: {err}"


def evaluate_points(base: Any, values: Mapping[str, np.ndarray], options: Any, settings: Any,
                    outputs: Mapping[str, str]) -> dict[str, np.ndarray]:
    """Evaluate every point of ``values`` (input name -> array) on ``base``; see module docstring."""
    from ..dynamics.integrate import solve
    from ..dynamics.model import build_model
    n = len(next(iter(values.values())))
    cols = {k: np.full(n, np.nan) for k in outputs}
    status = np.array(["ok"] * n, dtype=object)
    error = np.array([None] * n, dtype=object)
    motion = np.array([None] * n, dtype=object)
    models, where = [], []
    for i in range(n):
        try:
            design = design_of(base, {k: v[i] for k, v in values.items()})
        except InputError as err:  # DesignError included: geometry that cannot be built
            status[i], error[i] = "infeasible", _text(err)
            continue
        try:
            for k, v in analytic_of(design).items():
                cols[k][i] = v
            models.append(build_model(design, options=options))
            where.append(i)
        except InputError as err:  # e.g. a ring that reaches the root circle of the LTCA body
            status[i], error[i] = "infeasible", _text(err)
        except (WebgearError, ArithmeticError, np.linalg.LinAlgError) as err:
            status[i], error[i] = "failed", _text(err)
    if models:
        _solve_into(models, where, settings, solve, cols, status, error, motion)
    return {**cols, "status": status, "error": error, "motion": motion}


def _solve_into(models: list, where: list[int], settings: Any, solve: Any, cols: dict, status: np.ndarray,
                error: np.ndarray, motion: np.ndarray) -> None:
    try:
        batches = [(where, solve(models, settings))]
    except (WebgearError, ArithmeticError, np.linalg.LinAlgError):
        batches = []
        for m, i in zip(models, where):
            try:
                batches.append(([i], solve([m], settings)))
            except (WebgearError, ArithmeticError, np.linalg.LinAlgError) as err:
                status[i], error[i] = "failed", _text(err)
    for idx, r in batches:
        res = response_columns(r)
        for j, i in enumerate(idx):
            for k in RESPONSE_OUTPUTS:
                cols[k][i] = res[k][j]
            status[i] = str(r.status[j])
            motion[i] = r.motion[j]
            msg = r.message[j] if r.message else ""
            error[i] = msg or None
            if status[i] == "ok" and not math.isfinite(res["dlc_1"][j]):
                status[i], error[i] = "failed", "non-finite output of an ok solve: dlc_1"


def single_threaded() -> None:
    """In a worker process of a pool the pool is the parallelism: one numba thread each (two
    workers with two kernel threads each would fight over 2 cores), and one torch thread when a
    learned bearing brought torch in (its fast path is NumPy, but any torch call stays serial)."""
    if multiprocessing.parent_process() is not None:
        import numba
        numba.set_num_threads(1)
        torch = sys.modules.get("torch")
        if torch is not None and torch.get_num_threads() != 1:
            torch.set_num_threads(1)


def make_full(settings: Mapping[str, Any]) -> Any:
    """The ``dynamics.full`` evaluator for ``settings`` (see ``webgear.physics.datagen.response``'s
    module docstring)."""
    resolved, base, opts, sol = resolve_settings(settings)
    if resolved["bearing"] == "surrogate":
        from ..plugins import load_target
        target = resolved["bearing_loader"]
        opts_of = lambda: opts.updated(bearing=load_target(target))  # noqa: E731 -- loaded on first use
    else:
        opts_of = lambda: opts.updated(bearing=resolved["bearing"])  # noqa: E731
    outputs = {**RESPONSE_OUTPUTS, **ANALYTIC_OUTPUTS}

    def run(values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        options = opts_of()   # first: loading a learned bearing imports torch
        single_threaded()
        return evaluate_points(base, values, options, sol, outputs)

    return Evaluator("dynamics.full", DesignSpace(DOMAIN), outputs, resolved, run, GROUPS,
                     f"full dynamic model (webgear.physics.evaluate) of '{resolved['base_design']}' with the "
                     f"{resolved['bearing']} bearing", required=(), check_space=material_problems,
                     labels=dict(LABELS), nullable=NULLABLE, task_settings=resolved)
