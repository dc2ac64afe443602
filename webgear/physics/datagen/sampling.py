"""Space-filling samples of a design space, stratified over its categorical variables.

Each combination of categorical levels is a stratum with its own scrambled Sobol' sequence
(default) or Latin hypercube over the continuous variables, seeded from one
``numpy.random.SeedSequence`` so the same seed gives the same points. Points are interleaved
round-robin across strata (point ``i`` belongs to stratum ``i mod k``), so any prefix of the
point list is balanced across strata and, for Sobol', each stratum's prefix is a prefix of its
low-discrepancy sequence: a learning curve can train on the first n points of one dataset.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy.stats import qmc

from ..errors import InputError, Problem
from ..space import DesignSpace

SAMPLERS = ("sobol", "lhs")


def strata(space: DesignSpace) -> list[dict[str, int]]:
    """Every combination of categorical level indices, in a fixed order."""
    cats = space.categorical
    combos = itertools.product(*(range(len(c.levels)) for c in cats))
    return [dict(zip((c.name for c in cats), combo)) for combo in combos]


def _unit_points(method: str, d: int, n: int, seed: np.random.SeedSequence) -> np.ndarray:
    if d == 0:
        return np.empty((n, 0))
    rng = np.random.default_rng(seed)
    if method == "sobol":
        # draw a power of two and keep the prefix: balanced and free of scipy's warning
        m = max(0, math.ceil(math.log2(max(n, 1))))
        return qmc.Sobol(d, scramble=True, seed=rng).random_base2(m)[:n]
    return qmc.LatinHypercube(d, seed=rng).random(n)


def sample(space: DesignSpace, n: int, seed: int, method: str = "sobol") -> dict[str, np.ndarray]:
    """``n`` points of ``space``: a dict of value arrays plus ``stratum`` (int array).

    Parameters
    ----------
    space : DesignSpace
    n : int
        Number of points, >= 1.
    seed : int
        Seed of the scrambling (same seed, same points).
    method : {"sobol", "lhs"}
        Scrambled Sobol' (default) or Latin hypercube within each stratum.
    """
    if method not in SAMPLERS:
        raise InputError(Problem("sampler", method, "must be one of " + ", ".join(SAMPLERS)))
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise InputError(Problem("n_points", n, "must be an integer >= 1"))
    groups = strata(space)
    k = len(groups)
    stratum = np.arange(n) % k
    within = np.arange(n) // k
    d = len(space.continuous)
    seeds = np.random.SeedSequence(seed).spawn(k)
    U = np.empty((n, d))
    for s in range(k):
        mask = stratum == s
        U[mask] = _unit_points(method, d, int(mask.sum()), seeds[s])[within[mask]]
    levels = {c.name: np.array([groups[s][c.name] for s in stratum], dtype=int) for c in space.categorical}
    out = space.from_unit(U, levels)
    out["stratum"] = stratum
    return out


def given_strata(space: DesignSpace, points: dict[str, np.ndarray]) -> np.ndarray:
    """The stratum index (``strata`` order) of each of the given points."""
    groups = strata(space)
    n = len(next(iter(points.values()))) if points else 0
    if not space.categorical:
        return np.zeros(n, dtype=int)
    key = {tuple(g[c.name] for c in space.categorical): s for s, g in enumerate(groups)}
    idx = [[c.levels.index(x) for x in points[c.name]] for c in space.categorical]
    return np.array([key[tuple(t)] for t in zip(*idx)], dtype=int)
