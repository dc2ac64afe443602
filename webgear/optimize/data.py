"""A campaign's own full-model data: points where the search looks, their datasets, the surrogate.

A from-scratch campaign, and every refinement round, evaluates the full model (the
``dynamics.full`` evaluator of ``webgear.physics.datagen``: learned bearings, the dataset settings of the
campaign's space spec) at points it chooses itself, stored as ordinary webgear datasets in
``RUN_DIR/data/NAME/`` (resumable chunk by chunk), and trains a response surrogate on all of them.

Where the points lie: a campaign needs accuracy only where it searches (the verification judges
its surrogate, not the global targets of the shipped model), so its points are candidates of the
search itself -- a scrambled Sobol' sample of the searched variables in their search bounds (the
material and the load path as categorical levels of the catalogue, so the network sees the real
materials' properties, not virtual ones) -- each evaluated at every scenario of the objective
(the timing-error band points), which are exactly the inputs the search will ask about. The
points keep the space of the campaign's spec (``datasets/specs/web_design.toml`` by default), so
a campaign's surrogate reads and refuses designs as the shipped one does.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np
import pandas as pd
from scipy.stats import qmc

from webgear.physics.datagen.spec import DatasetSpec
from webgear.physics.errors import InputError, Problem


def unit_to_params(problem: Any, U: np.ndarray) -> list[dict[str, Any]]:
    """Rows of the unit cube (one column per searched variable, in ``problem.distributions()``
    order) as trial parameters: log or linear floats in their bounds, categorical levels by equal
    slices of [0, 1)."""
    import optuna.distributions as od
    dists = problem.distributions()
    out = []
    for row in np.atleast_2d(U):
        p: dict[str, Any] = {}
        for u, (name, d) in zip(row, dists.items()):
            if isinstance(d, od.CategoricalDistribution):
                p[name] = d.choices[min(int(u * len(d.choices)), len(d.choices) - 1)]
            elif isinstance(d, od.FloatDistribution):
                p[name] = _at(d, float(u))
            else:
                raise InputError(Problem(f"search.{name}", type(d).__name__, "is a distribution the campaign data "
                                         "sampler does not know (float or categorical)"))
        out.append(p)
    return out


def sample_params(problem: Any, n: int, seed: int) -> list[dict[str, Any]]:
    """``n`` candidates of ``problem``: a scrambled Sobol' sample of its searched variables."""
    dim = len(problem.distributions())
    if dim == 0:
        raise InputError(Problem("search.variables", [], "leaves nothing to search"))
    # the first n points of a 2^m sample: Sobol' balance needs powers of 2, and its prefixes keep
    # low discrepancy (scipy warns on random(n) for other n)
    U = qmc.Sobol(dim, scramble=True, seed=seed).random_base2(max(0, int(np.ceil(np.log2(max(n, 1))))))[:n]
    return unit_to_params(problem, U)


def points_of(problem: Any, params: list[dict[str, Any]]) -> dict[str, list]:
    """The dataset points of ``params``: every candidate at every scenario (candidate-major),
    as the space's columns (``problem.columns``) in plain lists."""
    cols = problem.columns(params)
    return {k: np.asarray(v).tolist() for k, v in cols.items()}


def generate_points(spec: DatasetSpec, out: Path, executor: Any, progress: bool = True) -> pd.DataFrame:
    """Evaluate ``spec``'s given points into the dataset folder ``out`` (resuming a partial one)."""
    from webgear.physics.datagen.run import generate
    res = generate(spec, out, executor=executor, resume=out.exists(), progress=progress)
    return res.data


def train(frames: list[pd.DataFrame], manifest: dict[str, Any], seed: int, quick: bool,
          on_epoch: Callable[[str, int, float], None] | None = None) -> Any:
    """A response surrogate on every row of ``frames`` (the campaign's datasets, one space)."""
    from webgear.surrogates.response_quality import train_response
    df = pd.concat(frames, ignore_index=True)
    df["point"] = np.arange(len(df))
    params = {"members": 3, "epochs": 300, "patience": 60} if quick else {"members": 5, "epochs": 600, "patience": 100}
    if len(df) < 16:
        raise InputError(Problem("budget.dataset_points", len(df), "gives too few full-model points to train a "
                                 "surrogate: at least 16 are needed"))
    return train_response((df, manifest), seed=seed, on_epoch=on_epoch, **params)


def trust_region(spec: Any, problem: Any, incumbent: Mapping[str, Any], radius: float) -> Any:
    """The campaign ``spec`` narrowed to a box of half-width ``radius`` (unit-cube coordinates of
    each searched variable) around ``incumbent``, with its material and load path held."""
    import optuna.distributions as od
    bounds = dict(spec.search.bounds)
    fixed = dict(spec.search.fixed)
    materials = spec.search.materials
    for name, d in problem.distributions().items():
        if name not in incumbent:
            continue
        if isinstance(d, od.CategoricalDistribution):
            if name == "ring.material":
                materials = (incumbent[name],)
            else:
                fixed[name] = incumbent[name]
            continue
        u = problem.unit_params({name: incumbent[name]})[name]
        lo, hi = max(0.0, u - radius), min(1.0, u + radius)
        bounds[name] = (_at(d, lo), _at(d, hi))
    return replace(spec, search=replace(spec.search, bounds=bounds, fixed=fixed, materials=materials))


def _at(d: Any, u: float) -> float:
    """The value at unit position ``u`` of a float distribution, inside its bounds (exp(log(high))
    can round past high, which the space would refuse)."""
    if d.log:
        x = float(np.exp(np.log(d.low) + u * (np.log(d.high) - np.log(d.low))))
    else:
        x = float(d.low + u * (d.high - d.low))
    return min(max(x, d.low), d.high)
