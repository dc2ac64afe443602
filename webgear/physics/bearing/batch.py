"""Many journal bearings' static equilibria in lockstep: one model call per Newton step for all.

``journal_coefficients_many(queries, model)`` answers what ``journal.journal_coefficients`` answers
for each query (bearing, load, speed, direction, rotation) with the same ``BearingModel``, for a
model that only has ``dimensionless`` (a learned surrogate: every equilibrium search is a few
evaluations of one point, whose per-call cost is the whole cost). Each query runs its own
``equilibrium.sommerfeld_search`` -- the same start (``initial_guess``), the same steps, the same
stopping rule as alone -- and at every step the eccentricities every search asks for are evaluated
in one ``dimensionless`` call. A model whose answer at a point does not depend on the points
queried with it (the bundled surrogate, ``test_response_batch_invariance``) so gives every query
the bits ``journal_coefficients`` gives it alone (tested through the model build,
``tests/unit/test_harmonic_build.py``).

A query this path does not take -- a zero load, a load outside the checks of
``journal_coefficients``, a load too light for the model's range (``LightLoad``: the light-load
solution), a load too heavy, a search that fails, a point the model refuses (a step of many with such a
point is asked again point by point) -- is ``None`` in the answer: the caller asks
``journal_coefficients`` for it alone, which gives its answer or its error. So does every query of
a model with its own ``equilibrium`` (the short bearing) or of the Reynolds solver (``model`` None:
its warm starts make each answer depend on the ones before).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Sequence

import numpy as np

from ..errors import WebgearError
from .analytic import ocvirk
from .equilibrium import DEFAULT_RANGE, sommerfeld_search, sommerfeld_slope
from .journal import JournalBearing, check_operating, dimensional_coefficients
from .protocol import BearingModel, DimensionlessCoefficients
from .threads import blas_single

__all__ = ["journal_coefficients_many", "batched_model"]


def batched_model(model: Any) -> bool:
    """Whether ``journal_coefficients_many`` solves ``model``'s equilibria in lockstep (a
    ``BearingModel`` with ``dimensionless`` only; not None, the Reynolds solver's default)."""
    return model is not None and isinstance(model, BearingModel) and not hasattr(model, "equilibrium")


@lru_cache(maxsize=16)
def _guess_curve(ld: float, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """``equilibrium.initial_guess``'s grid and its negated Sommerfeld curve (the same arrays)."""
    grid = np.linspace(lo, hi, 400)
    s = ocvirk(grid, ld).sommerfeld * np.exp(0.27 * ld ** 1.5 - 0.74 * ld ** 0.55 * np.log1p(-grid))
    return grid, -s


def _guess(ld: float, sommerfeld: float, lo: float, hi: float) -> float:
    """``equilibrium.initial_guess`` with its curve computed once per L/D (the same value)."""
    grid, neg = _guess_curve(ld, lo, hi)
    i = int(np.clip(np.searchsorted(neg, -sommerfeld), 1, grid.size - 1))
    return float(np.clip(grid[i], lo + 1e-3, hi - 1e-3))


def _row(dc: DimensionlessCoefficients, k: int) -> DimensionlessCoefficients:
    """Point ``k`` of a batched answer, as ``equilibrium.scalar_coefficients`` makes one point."""
    std = None if dc.std is None else {key: np.asarray(v)[k] for key, v in dc.std.items()}
    return DimensionlessCoefficients(
        ld=dc.ld[k], eccentricity=dc.eccentricity[k], sommerfeld=dc.sommerfeld[k], attitude_rad=dc.attitude_rad[k],
        K=dc.K[k], C=dc.C[k], cavitation=dc.cavitation, std=std,
        from_solver=None if dc.from_solver is None else np.asarray(dc.from_solver)[k])


@blas_single
def journal_coefficients_many(queries: Sequence[tuple[JournalBearing, float, float, float, int]],
                              model: Any, rtol: float = 1e-8) -> list:
    """``journal_coefficients(bearing, load_N, speed_rpm, load_angle_rad, rotation, model)`` of
    every query (load N, speed rpm, load direction rad from straight down, rotation +-1), or None
    where the caller must ask that function alone (see the module docstring)."""
    out: list = [None] * len(queries)
    if not batched_model(model):
        return out
    lo, hi = getattr(model, "eccentricity_range", DEFAULT_RANGE)
    searches: dict[int, tuple[Any, float, str]] = {}
    asked: dict[int, float] = {}
    for i, (bearing, load_N, speed_rpm, angle, rotation) in enumerate(queries):
        try:
            check_operating(load_N, speed_rpm, angle, rotation, bearing)
        except WebgearError:
            continue
        if load_N == 0.0:
            continue
        r = 0.5 * bearing.diameter_m
        ld = bearing.length_m / bearing.diameter_m
        somm = (bearing.viscosity_Pa_s * speed_rpm / 60.0 * bearing.length_m * bearing.diameter_m
                * (r / bearing.radial_clearance_m) ** 2 / load_N)
        try:
            search = sommerfeld_search(somm, lo, hi, _guess(ld, somm, lo, hi), rtol)
            asked[i] = next(search)
        except WebgearError:
            continue
        searches[i] = (search, ld, bearing.cavitation)
    while asked:
        groups: dict[tuple[float, str], list[int]] = {}
        for i in asked:
            groups.setdefault((searches[i][1], searches[i][2]), []).append(i)
        nxt: dict[int, float] = {}
        for (ld, cav), idx in groups.items():
            try:
                answers = [(idx, model.dimensionless(np.full(len(idx), ld), np.array([asked[i] for i in idx]), cav))]
            except WebgearError:  # a point the model refuses (outside a surrogate's range): each point alone
                answers = []
                for i in idx:
                    try:
                        answers.append(([i], model.dimensionless(np.full(1, ld), np.array([asked[i]]), cav)))
                    except WebgearError:  # this search is left to the single path, which says why
                        pass
            for rows, dc in answers:
                for k, i in enumerate(rows):
                    point = _row(dc, k)
                    try:
                        nxt[i] = searches[i][0].send((float(point.sommerfeld), sommerfeld_slope(point), point))
                    except StopIteration as done:
                        bearing, load_N, speed_rpm, angle, rotation = queries[i]
                        out[i] = dimensional_coefficients(bearing, done.value[1], speed_rpm, angle, rotation,
                                                          model.name)
                    except WebgearError:  # too light (the light-load path), too heavy, not converged: alone
                        pass
        asked = nxt
    return out

