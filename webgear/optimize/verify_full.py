"""The full model over candidates x scenarios, batched over the executors of webgear.physics.datagen.

Each candidate is one task: its nominal design (plain data: ``Design.to_dict``) and the columns
of its scenarios (the uncertain inputs, e.g. ``gear_pair.errors.timing_error_m`` in m,
``operating.speed_rpm`` in rpm). A worker solves the scenarios of one candidate in one batch
through ``webgear.physics.datagen.response_run.evaluate_points`` -- the ``dynamics.full`` evaluator's
own points -> designs -> one solve -> columns code (``response_columns``), so a verified row
holds exactly what a dataset row holds, with the same status per point (ok / not_steady /
diverged / failed / infeasible) and the same single-thread rule inside a process pool.

Solver settings: those of the datasets (``webgear.physics.datagen.response``: ``lyapunov = False``,
``record_series = False``, options ``mesh_reuse = True``). The Lyapunov estimate integrates a
shadow trajectory after the analysis window, so it cannot change the window's metrics;
measured on the located design at timing errors -5, 0, +5 um (Reynolds bearings): DLC, LSC,
imbalance, RMS accelerations, contact loss, mean mesh forces and the transient and window
lengths are bit for bit the same with and without it, and the batch of 3 takes 3.6-3.9 s
instead of 4.2-4.9 s (2-core machine, shared). ``mesh_reuse`` changes them by < 3e-14 relative.
A design verified this way therefore matches ``webgear simulate`` at its default settings (the
Lyapunov estimate on, no mesh reuse) to round-off; tests/unit/test_optimize_verify.py checks it.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from webgear.physics.datagen.executors import DaskExecutor, InProcessExecutor, LocalPoolExecutor, TaskLost
from webgear.physics.datagen.response import ANALYTIC_OUTPUTS, OPTIONS_DEFAULTS, RESPONSE_OUTPUTS, SOLVER_DEFAULTS
from webgear.physics.dynamics.settings import SolverSettings
from webgear.physics.errors import InputError, Problem
from webgear.physics.plugins import bearing_target

from .specs import ExecutorSpec

OUTPUTS = {**RESPONSE_OUTPUTS, **ANALYTIC_OUTPUTS}
BEARINGS = {"reynolds": "reynolds", "short": "short", "surrogate": bearing_target("surrogate")}
"""Verification bearing name -> what ``ModelOptions.bearing`` gets (a name, or the import target
of the bundled learned bearing as webgear/__init__.py registers it, loaded once per worker by
``webgear.physics.plugins.load_target``)."""


def make_executor(spec: ExecutorSpec | None) -> Any:
    """The executor of ``spec`` (not yet opened: use it as a context manager)."""
    spec = spec or ExecutorSpec()
    if spec.kind == "serial":
        return InProcessExecutor()
    if spec.kind == "process":
        return LocalPoolExecutor(spec.workers)
    if spec.kind == "dask":
        if spec.address:
            return DaskExecutor(scheduler=spec.address)
        return DaskExecutor(local_workers=spec.workers or 1)
    raise InputError(Problem("executor.kind", spec.kind, "must be one of serial, process, dask"))


def solver_settings(settings: SolverSettings | None = None) -> SolverSettings:
    """The verification's solver settings: ``settings`` or the datasets' defaults."""
    return settings if settings is not None else SolverSettings(**SOLVER_DEFAULTS)


def exact_of_design(design: Any) -> dict[str, float]:
    """The exact ring quantities of ``design`` at its design torque, under the names of
    ``webgear.physics.ring_batch.EXACT_OUTPUTS``, from ``webgear.physics.summary.ring_summary`` (the per-design
    path, independent of the batched one the surrogate uses) and ``web_mass_kg``
    (``webgear.physics.bodies.web_node``). NaN ring quantities for a rigid ring."""
    from webgear.physics.bodies import web_node
    from webgear.physics.summary import ring_summary
    r = ring_summary(design)
    mass = {"web_mass_kg": web_node(design).mass_kg}
    if r["rigid"]:
        return {**{k: math.nan for k in _EXACT_FROM}, **mass}
    return {**{k: (math.radians(r[src]) if src.endswith("_deg") else float(r[src])) for k, src in _EXACT_FROM.items()},
            **mass}


_EXACT_FROM = {
    "ring_axial_stiffness_N_per_m": "axial_stiffness_N_per_m",
    "ring_torsional_stiffness_Nm_per_rad": "torsional_stiffness_Nm_per_rad",
    "ring_lateral_stiffness_N_per_m": "lateral_stiffness_N_per_m",
    "ring_static_windup_rad": "static_windup_deg", "ring_max_shear_stress_Pa": "max_shear_stress_Pa",
    "ring_shear_stress_margin": "shear_stress_margin", "ring_allowable_shear_stress_Pa": "allowable_shear_stress_Pa",
    "ring_spline_clearance_rad": "spline_clearance_deg", "ring_outer_diameter_m": "outer_diameter_m",
    "ring_rim_backup_ratio": "rim_backup_ratio", "ring_torque_Nm": "torque_Nm",
}


def scenario_columns(design: Any, scenarios: Sequence[Mapping[str, Any]]) -> dict[str, list]:
    """Columns of the scenarios (one entry each). A scenario that leaves a key out takes the
    design's own value; no key at all (the nominal scenario alone) becomes the design's own
    timing error, so every task has a column to count its points by."""
    keys: list[str] = []
    for s in scenarios:
        keys += [k for k in s if k not in keys]
    if not keys:
        keys = ["gear_pair.errors.timing_error_m"]
    own = {k: _value_of(design, k) for k in keys}
    return {k: [float(s.get(k, own[k])) for s in scenarios] for k in keys}


def _value_of(design: Any, dotted: str) -> float:
    node = design
    for part in dotted.split("."):
        node = getattr(node, part)
    return float(node)


def solve_task(task: Mapping[str, Any]) -> dict[str, Any]:
    """Worker side: one candidate's scenarios in one batch (plain data in and out)."""
    from webgear.physics.datagen.response_run import single_threaded
    from webgear.physics.datagen.response_run import evaluate_points
    from webgear.physics.design import Design
    from webgear.physics.dynamics.settings import ModelOptions
    from webgear.physics.plugins import load_target
    bearing = BEARINGS[task["bearing"]]
    options = ModelOptions(**{**OPTIONS_DEFAULTS, **task["options"]})
    options = options.updated(bearing=load_target(bearing) if ":" in bearing else bearing)
    single_threaded()   # after loading a learned bearing: it imports torch
    design = Design.from_dict(task["design"])
    values = {k: np.asarray(v) for k, v in task["columns"].items()}
    out = evaluate_points(design, values, options, SolverSettings(**task["solver"]), OUTPUTS)
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in out.items()}


@dataclass
class FullRun:
    """Full-model results of n candidates x s scenarios: ``columns`` (name -> (n, s) float),
    ``status``/``motion``/``error`` ((n, s) object), ``exact`` (name -> (n,), the nominal
    design's), the bearing, the solver settings and the wall time."""

    columns: dict[str, np.ndarray]
    status: np.ndarray
    motion: np.ndarray
    error: np.ndarray
    exact: dict[str, np.ndarray]
    bearing: str
    settings: dict[str, Any]
    seconds: float = 0.0
    executor: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> np.ndarray:
        """Where the solve ended ok ((n, s) bool)."""
        return self.status == "ok"

    @property
    def period1(self) -> np.ndarray:
        """1.0 where the solve ended ok with period-1 motion, 0.0 elsewhere (the verified
        counterpart of the classifier's period-1 probability)."""
        return (self.ok & (self.motion == "period-1")).astype(float)


def stacked(a: FullRun, b: FullRun) -> FullRun:
    """The candidates of ``a`` then those of ``b`` (the same scenarios, bearing and settings) as one run."""
    cat = np.concatenate
    return FullRun({k: cat([a.columns[k], b.columns[k]]) for k in a.columns}, cat([a.status, b.status]),
                   cat([a.motion, b.motion]), cat([a.error, b.error]), {k: cat([a.exact[k], b.exact[k]]) for k in a.exact},
                   a.bearing, a.settings, a.seconds + b.seconds, b.executor or a.executor)


def run_full(designs: Sequence[Any], scenarios: Sequence[Mapping[str, Any]], bearing: str = "reynolds",
             settings: SolverSettings | None = None, executor: Any = None, executor_spec: ExecutorSpec | None = None,
             options: Mapping[str, Any] | None = None, progress: bool = False) -> FullRun:
    """The full model at every scenario of every design (see the module docstring).

    Parameters
    ----------
    designs : list of Design
        One nominal design per candidate.
    scenarios : list of dict
        Uncertain-input values per scenario (dotted design keys, the design's units: m, rpm, kW).
    bearing : str
        'reynolds' (the verification default), 'short', or 'surrogate' (the bundled learned bearing).
    settings : SolverSettings, optional
        Default: the datasets' (``solver_settings``).
    executor : an open executor, optional
        Reused as is; otherwise one is made from ``executor_spec`` (default: a process pool) and closed.
    options : dict, optional
        ModelOptions fields other than the bearing (default ``mesh_reuse = True``).
    """
    if bearing not in BEARINGS:
        raise InputError(Problem("verification.bearing", bearing, "must be one of " + ", ".join(BEARINGS)))
    sol = solver_settings(settings)
    n, s = len(designs), len(scenarios)
    tasks = [{"index": i, "design": d.to_dict(), "columns": scenario_columns(d, scenarios), "bearing": bearing,
              "options": dict(options or {}), "solver": asdict(sol)} for i, d in enumerate(designs)]
    cols = {k: np.full((n, s), np.nan) for k in OUTPUTS}
    labels = {k: np.full((n, s), None, dtype=object) for k in ("status", "motion", "error")}
    t0 = time.perf_counter()
    own = executor is None
    ex = make_executor(executor_spec) if own else executor
    described: dict[str, Any] = {}
    try:
        if own:
            ex.__enter__()
        described = ex.describe()
        for task, res in _progress(ex.map_unordered(solve_task, tasks), len(tasks), progress):
            i = task["index"]
            if isinstance(res, TaskLost):
                labels["status"][i, :], labels["error"][i, :] = "lost", res.error
                continue
            for k in OUTPUTS:
                cols[k][i] = np.asarray(res[k], dtype=float)
            for k in labels:
                labels[k][i] = np.asarray(res[k], dtype=object)
    finally:
        if own:
            ex.__exit__(None, None, None)
    per = [exact_of_design(d) for d in designs]
    exact = {k: np.array([e[k] for e in per], dtype=float) for k in per[0]} if per else {}
    return FullRun(cols, labels["status"], labels["motion"], labels["error"], exact, bearing,
                   {"bearing": bearing, "solver": asdict(sol), "options": {**OPTIONS_DEFAULTS, **(options or {})}},
                   time.perf_counter() - t0, described)


def _progress(it: Iterable, total: int, show: bool) -> Iterable:
    if not show:
        return it
    from tqdm import tqdm
    return tqdm(it, total=total, unit="design", desc="verifying")
