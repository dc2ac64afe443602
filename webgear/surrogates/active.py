"""Active learning for the response surrogate: add full-model points where they teach most.

A round trains a ``ResponseSurrogate`` on the data so far, predicts a fresh scrambled Sobol'
candidate set of the space (``n_candidates`` points, its own seed per round), and picks a batch
of buildable candidates (``feasibility`` is exact, so no full-model run is spent on a ring that
cannot be built) in two halves:

* **disagreement** -- the largest ensemble spread, averaged over the key outputs (imbalance,
  DLC and LSC of each half) with each output's spread divided by its median over the candidates:
  where the model knows least, anywhere (global accuracy);
* **where an optimiser looks** -- the spread weighted by the probability that the design is a
  low-imbalance one, ``Phi((q - mu) / sigma)`` with ``q`` the 10 % quantile of the predicted
  imbalance over the buildable candidates, times the probability of period-1 motion: the
  campaigns search there, and that is the tenth of the space where the accuracy target is
  stated separately.

A model with a gate (the harmonic tier's ``trusted``: both spline stops free in its balance)
is taught only where it answers: its flagged candidates go to the full model at prediction time,
so no point is spent on them.

Each half is chosen greedily with a minimum distance in the unit cube of the space (a batch of
near-copies teaches as much as one point). The batch is evaluated by ``webgear.physics.datagen.generate``
on given points (``DatasetSpec.with_points``) into ``OUT/round_K``: chunked, on any executor, and
resumable -- training is deterministic for a seed, so a rerun proposes the same batch and
continues its dataset.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pandas as pd
from scipy.stats import norm

from webgear.physics.datagen import generate, sample
from webgear.physics.errors import InputError, Problem
from webgear.physics.space import Categorical, DesignSpace

KEY_OUTPUTS = ("imbalance", "dlc_1", "dlc_2", "lsc_1", "lsc_2")
LOW_QUANTILE = 0.10


def unit_coordinates(space: DesignSpace, values: dict[str, np.ndarray]) -> np.ndarray:
    """Each point in the unit cube of the space (a categorical variable: its level index / (k-1))."""
    cols = []
    for v in space.variables:
        a = np.asarray(values[v.name])
        if isinstance(v, Categorical):
            idx = np.array([v.levels.index(x) for x in a.tolist()], dtype=float)
            cols.append(idx / max(1, len(v.levels) - 1))
        else:
            cols.append(np.asarray(v.to_unit(a.astype(float)), dtype=float))
    return np.column_stack(cols)


def scores(pred: Any) -> tuple[np.ndarray, np.ndarray]:
    """(disagreement, optimiser interest x disagreement) of each candidate; -inf where infeasible
    (and, for a gated model, where the prediction is not trusted)."""
    outs = [o for o in KEY_OUTPUTS if o in pred.outputs]
    ok = np.asarray(pred.feasible, bool)
    if not ok.any():
        raise InputError(Problem("candidates", 0, "hold no buildable design: widen the space or add candidates"))
    trusted = getattr(pred, "trusted", None)
    if trusted is not None:
        ok = ok & np.asarray(trusted, bool)
        if not ok.any():
            raise InputError(Problem("candidates", 0, "hold no design the model trusts: add candidates"))
    spread = np.zeros(len(ok))
    for o in outs:
        s = pred.std[:, pred.outputs.index(o)]
        spread += s / max(np.median(s[ok]), 1e-300)
    spread /= len(outs)
    j = pred.outputs.index("imbalance")
    mu, sd = pred.mean[:, j], np.maximum(pred.std[:, j], 1e-12)
    q = np.quantile(mu[ok], LOW_QUANTILE)
    interest = norm.cdf((q - mu) / sd) * pred.proba[:, 0]
    d = np.where(ok, spread, -np.inf)
    return d, np.where(ok, spread * interest, -np.inf)


def greedy_diverse(score: np.ndarray, U: np.ndarray, k: int, min_distance: float,
                   taken: np.ndarray | None = None) -> list[int]:
    """Up to ``k`` indices of the highest ``score``, each at least ``min_distance`` (unit cube,
    Euclidean) from every index already chosen and from ``taken``; -inf scores are never chosen."""
    order = np.argsort(-score, kind="stable")
    chosen: list[int] = []
    ref = np.empty((0, U.shape[1])) if taken is None else U[taken]
    for i in order:
        if len(chosen) == k or not np.isfinite(score[i]):
            break
        if len(ref) and np.min(np.linalg.norm(ref - U[i], axis=1)) < min_distance:
            continue
        chosen.append(int(i))
        ref = np.vstack([ref, U[i]])
    return chosen


def propose(model: Any, space: DesignSpace, batch: int, n_candidates: int, seed: int,
            min_distance: float = 0.05) -> dict[str, np.ndarray]:
    """The next batch (half disagreement, half where an optimiser looks; see the module docstring)."""
    cand = sample(space, n_candidates, seed)
    cand.pop("stratum")
    pred = model.predict_all(cand)
    d, w = scores(pred)
    U = unit_coordinates(space, cand)
    first = greedy_diverse(w, U, batch // 2, min_distance)
    second = greedy_diverse(np.where(np.isin(np.arange(len(d)), first), -np.inf, d), U, batch - len(first),
                            min_distance, taken=np.array(first, dtype=int))
    idx = np.array(first + second, dtype=int)
    return {k: v[idx] for k, v in cand.items()}


@dataclass
class ActiveResult:
    """The data an active-learning run ends with and what each round added."""

    data: pd.DataFrame
    rounds: list[dict[str, Any]] = field(default_factory=list)
    model: Any = None


def run_active(spec: Any, initial: pd.DataFrame, fit: Callable[[pd.DataFrame], Any], out: str | Path, *,
               batch: int, rounds: int, n_candidates: int = 16384, seed: int = 0, executor_factory: Callable[[], Any],
               progress: bool = True, on_round: Callable[[int, Any, pd.DataFrame], None] | None = None,
               frame_of: Callable[[Path], pd.DataFrame] | None = None) -> ActiveResult:
    """Grow ``initial`` (a dataset frame of ``spec``'s evaluator) by ``rounds`` batches of ``batch``.

    Parameters
    ----------
    spec : DatasetSpec
        The space, evaluator and settings the new points are evaluated with.
    initial : DataFrame
        The starting data (e.g. the first points of a Sobol' dataset of ``spec``).
    fit : callable
        ``fit(data) -> fitted ResponseSurrogate`` (the same training as the comparison uses).
    out : path
        Folder of the rounds' datasets (``round_1``, ...); an existing round is resumed.
    executor_factory : callable
        A new executor for each round (``webgear.physics.datagen`` executors are context managers).
    on_round : callable, optional
        Called with (round, model trained before it, data after it).
    frame_of : callable, optional
        ``frame_of(folder) -> DataFrame``: a round's rows as ``fit`` needs them (the harmonic
        tier: ``with_harmonic(folder)[0]``, the balance's columns computed and stored beside the
        round's data); default the generated data as they are.
    """
    if batch < 2 or rounds < 0:
        raise InputError([Problem("batch", batch, "must be >= 2")] if batch < 2 else
                         [Problem("rounds", rounds, "must be >= 0")])
    out = Path(out)
    data = initial.copy()
    log: list[dict[str, Any]] = []
    model = None
    for r in range(1, rounds + 1):
        model = fit(data)
        pts = propose(model, spec.space, batch, n_candidates, seed + 7919 * r)
        folder = out / f"round_{r}"
        rspec = spec.with_points(pts, name=f"{spec.name}_active_{r}")
        res = generate(rspec, folder, executor_factory(), resume=folder.exists(), progress=progress)
        new = (res.data if frame_of is None else frame_of(folder)).copy()
        new["point"] = new["point"] + int(data["point"].max()) + 1
        new["source"] = f"active round {r}"
        data = pd.concat([data, new], ignore_index=True)
        log.append({"round": r, "added": int(len(new)), "status_counts": new["status"].value_counts().to_dict(),
                    "folder": str(folder)})
        if on_round is not None:
            on_round(r, model, data)
    return ActiveResult(data, log, model)
